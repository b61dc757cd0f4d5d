floor_plan: {image: /dev/zero, size_m: [6, 6]}
arena: {width_m: 6, height_m: 6}
home: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 6}
robots: [{name: r0, x_m: 3, y_m: 3}]

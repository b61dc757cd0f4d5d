floor_plan: {image: /proc/self/cmdline, size_m: [6, 6]}
home: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 6}

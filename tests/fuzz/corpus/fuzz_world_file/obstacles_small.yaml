name: small
arena: {width_m: 6, height_m: 6}
home: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 6}
homes: [{x_min_m: 5, x_max_m: 6, y_min_m: 0, y_max_m: 1}]
obstacles:
  - &u {polygon: [[2, 2], [4, 2], [4, 4], [3.5, 4], [3.5, 2.5], [2.5, 2.5], [2.5, 4], [2, 4]]}
  - {circle: [4.8, 4.8], radius_m: 0.2}
object_kinds:
  - {name: crate, shape: box, size_m: [0.4, 0.3], mass_kg: 2, colour: 0x00FFFF}
  - {name: ball, shape: disc, radius_m: 0.1, mass_kg: 0.5, friction: 0.1, floor_damping_per_s: 1}
objects:
  - {kind: crate, x_m: 1.5, y_m: 1.5, heading_deg: 30}
  - {kind: ball, x_m: 3, y_m: 3.2}
pucks: {list: [{x_m: 3, y_m: 5, colour: red}, {x_m: 5.5, y_m: 3, colour: blue}]}
robots:
  - {name: a, x_m: 1.5, y_m: 3, heading_deg: 0}
  - {name: b, x_m: 4.5, y_m: 1.5, heading_deg: 90}

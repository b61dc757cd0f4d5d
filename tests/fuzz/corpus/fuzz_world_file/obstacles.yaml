# An arena of one's own: environment 1's room, pucks and team, with static
# obstacles (polygons, convex or not, and circles), movable crates and barrels
# the robots push, and a second home in the lower right corner
# (docs/WORLDS.md "Obstacles, objects and homes").
name: obstacles
time_step_s: 0.1
time_limit_s: 43200
arena: {width_m: 8.75, height_m: 8.75}
home: {x_min_m: 0.0, x_max_m: 1.25, y_min_m: 0.0, y_max_m: 8.75}
homes:
  - {x_min_m: 7.25, x_max_m: 8.75, y_min_m: 0.0, y_max_m: 1.5}
pucks:
  grid: {x_min_m: 2.5, x_max_m: 6.25, y_min_m: 2.75, y_max_m: 6.0, columns: 6, rows: 4}
  counts: {red: 8, green: 8, blue: 8}
  shuffle_seed: 11
obstacles:
  - {polygon: [[3.0, 0.9], [4.4, 0.9], [3.7, 1.9]]}                                   # a triangle below the pucks
  - {polygon: [[3.0, 7.2], [5.2, 7.2], [5.2, 7.5], [3.35, 7.5], [3.35, 8.2], [3.0, 8.2]]}  # an L above them
  - {circle: [6.9, 7.4], radius_m: 0.35}
  - {circle: [2.0, 1.5], radius_m: 0.25}
object_kinds:
  - {name: crate, shape: box, size_m: [0.4, 0.3], mass_kg: 3.0, friction: 0.4, floor_damping_per_s: 4, colour: 0xFFFF00}
  - {name: barrel, shape: disc, radius_m: 0.18, mass_kg: 2.0}
objects:
  - {kind: crate, x_m: 7.1, y_m: 3.3, heading_deg: 0}
  - {kind: crate, x_m: 7.1, y_m: 5.45, heading_deg: 20}
  - {kind: crate, x_m: 5.5, y_m: 2.2, heading_deg: 45}
  - {kind: barrel, x_m: 7.2, y_m: 4.35}
  - {kind: barrel, x_m: 1.9, y_m: 6.5}
robots:
  - {name: robot0, x_m: 8.0, y_m: 2.75, heading_deg: 180}
  - {name: robot1, x_m: 8.0, y_m: 3.8333, heading_deg: 180}
  - {name: robot2, x_m: 8.0, y_m: 4.9167, heading_deg: 180}
  - {name: robot3, x_m: 8.0, y_m: 6.0, heading_deg: 180}

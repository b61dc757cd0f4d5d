# An arena of one's own: environment 1's room and pucks, with static
# obstacles (polygons, convex or not, and circles), movable crates and barrels,
# and a second home in the lower right corner (docs/WORLDS.md "Obstacles,
# objects and homes"). Two robots are the study's (a laser sees an object well
# before the body could touch it, so they steer round crates); two carry no
# laser and find obstacles by touch, with a ring of bumpers, as small robots
# do (docs/CONTROLLERS.md, "Rangers and bumpers"): they bump into crates and
# barrels and push them about.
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
  - {name: crate, shape: box, size_m: [0.4, 0.3], mass_kg: 1.0, friction: 0.4, floor_damping_per_s: 2, colour: 0xFFFF00}
  - {name: barrel, shape: disc, radius_m: 0.18, mass_kg: 0.5, floor_damping_per_s: 1.5}
objects:   # away from the pucks' grid and their way home: a puck left against one is hard to take (the laser sees the object)
  - {kind: crate, x_m: 5.9, y_m: 8.3, heading_deg: 0}
  - {kind: crate, x_m: 8.3, y_m: 8.2, heading_deg: 90}
  - {kind: crate, x_m: 5.4, y_m: 0.5, heading_deg: 30}
  - {kind: barrel, x_m: 8.2, y_m: 7.0}
  - {kind: barrel, x_m: 6.3, y_m: 1.2}
robot_models:
  # The study's body, camera and gripper, with bumpers instead of a laser.
  - name: bumper_bot
    devices:
      - {type: bumper, segments: [[-90, -30], [-30, 30], [30, 90]]}   # the front half: a touch there turns the robot
      - {type: blobfinder}
      - {type: gripper}
robots:
  - {name: robot0, x_m: 8.0, y_m: 2.75, heading_deg: 180}
  - {name: robot1, x_m: 8.0, y_m: 3.8333, heading_deg: 180, model: bumper_bot}
  - {name: robot2, x_m: 8.0, y_m: 4.9167, heading_deg: 180, model: bumper_bot}
  - {name: robot3, x_m: 8.0, y_m: 6.0, heading_deg: 180}

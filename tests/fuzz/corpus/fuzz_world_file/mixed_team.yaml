# A mixed team: two Pioneer-like robots (the study's body, its laser, camera
# and gripper, and a ring of 16 sonars) and two small robots (a Khepera-sized
# body with 8 short infrared rangers, a bumper, a camera and a small gripper),
# foraging the pucks of env1's arena in the study's order. The algorithms'
# Obstacle Detected reads the laser on the Pioneers and the infrared ring and
# bumper on the small robots (docs/CONTROLLERS.md, "Rangers and bumpers");
# every robot runs the same algorithm and parameters.
name: mixed_team
time_step_s: 0.1
time_limit_s: 43200   # the safety net only: a trial runs until every puck is home
arena: {width_m: 8.75, height_m: 8.75}
home: {x_min_m: 0.0, x_max_m: 1.25, y_min_m: 0.0, y_max_m: 8.75}
pucks:
  grid: {x_min_m: 2.5, x_max_m: 6.25, y_min_m: 2.75, y_max_m: 6.0, columns: 6, rows: 4}
  counts: {red: 8, green: 8, blue: 8}
  shuffle_seed: 11
robot_models:
  # Pioneer 2DX-like: the study's body and devices, plus its 16-sonar ring
  # (Pioneer sonars: about 15 degree cones, 0.1 to 5 m).
  - name: pioneer
    radius_m: 0.15
    mass_kg: 9
    max_speed_mps: 0.5
    max_turn_rate_dps: 90
    devices:
      - {type: laser, samples: 181, fov_deg: 180, max_range_m: 8}
      - {type: ranger, ring: {count: 16, radius_m: 0.15, first_deg: 0}, fov_deg: 15, min_range_m: 0.1, max_range_m: 5, rays_per_beam: 5}
      - {type: blobfinder, fov_deg: 45, max_range_m: 1.2}
      - {type: gripper}
  # A small robot (Khepera IV-sized, 14 cm across, with a gripper a little
  # wider than a puck): 8 infrared proximity sensors within 25 cm, a bumper of four
  # segments, a camera and a gripper. The infrared ring sits above the pucks'
  # 6 cm, as the Pioneer's laser does: the study's controllers take whatever a
  # range sensor sees for an obstacle, and a ring that saw pucks would turn the
  # robot away from every one (docs/DEVICES.md, ranger: sees_pucks).
  - name: small
    radius_m: 0.07
    mass_kg: 0.54
    max_speed_mps: 0.25
    max_turn_rate_dps: 180
    devices:
      - {type: ranger, ring: {bearings_deg: [-150, -90, -45, -15, 15, 45, 90, 150], radius_m: 0.07}, fov_deg: 20, max_range_m: 0.25, rays_per_beam: 3}
      - {type: bumper, count: 4}
      - {type: blobfinder, pose: [0.05, 0, 0], fov_deg: 56, max_range_m: 1.2, height_m: 0.1}
      - {type: gripper, reach_m: 0.1, width_m: 0.12}
robots:
  - {name: pioneer0, model: pioneer, x_m: 8.0, y_m: 2.75, heading_deg: 180}
  - {name: pioneer1, model: pioneer, x_m: 8.0, y_m: 6.0, heading_deg: 180}
  - {name: small0, model: small, x_m: 8.0, y_m: 3.8333, heading_deg: 180}
  - {name: small1, model: small, x_m: 8.0, y_m: 4.9167, heading_deg: 180}

# A small mixed team for the ranger and bumper tests (docs/DEVICES.md):
# two Pioneer-like robots with the study's laser and a 16-sonar ring, and two
# small robots with no laser at all: an 8-beam infrared ring, a bumper, a
# blobfinder and a small gripper. The small robots avoid obstacles with the
# ring and the bumper alone (docs/CONTROLLERS.md, "Rangers and bumpers").
name: rangers_bumpers
time_step_s: 0.1
time_limit_s: 3600
arena: {width_m: 5.0, height_m: 5.0}
home: {x_min_m: 0.0, x_max_m: 1.0, y_min_m: 0.0, y_max_m: 5.0}
pucks:
  grid: {x_min_m: 1.75, x_max_m: 3.75, y_min_m: 1.25, y_max_m: 3.75, columns: 4, rows: 3}
  counts: {red: 4, green: 4, blue: 4}
  shuffle_seed: 3
robot_models:
  # A Pioneer 2DX: the study's body, laser, camera and gripper, plus its sonar
  # ring at 20 cm above the floor (it sees over the 6 cm pucks).
  - name: pioneer
    devices:
      - {type: laser}
      - {type: blobfinder}
      - {type: gripper}
      - {type: ranger, ring: {count: 16, radius_m: 0.14}, fov_deg: 15, min_range_m: 0.02, max_range_m: 5.0, noise_sd_m: 0.01}
  # A small robot, 12 cm across: infrared ring of 8 short beams at its edge,
  # four bumper arcs, a camera, and a gripper sized to it. Its IR ring sits
  # low enough to see pucks, but the controllers would then take a puck it
  # drives to for an obstacle: the ring is declared as one that looks over
  # them (sees_pucks: false) and the camera finds pucks.
  - name: small
    radius_m: 0.06
    mass_kg: 0.5
    max_speed_mps: 0.3
    max_turn_rate_dps: 120
    devices:
      - {type: ranger, ring: {count: 8, radius_m: 0.06, first_deg: 0}, fov_deg: 20, rays_per_beam: 3, max_range_m: 0.25, noise_sd_m: 0.005}
      - {type: bumper, count: 4}
      - {type: blobfinder, pose: [0.05, 0, 0]}
      - {type: gripper, reach_m: 0.08, width_m: 0.12}
robots:
  - {name: pioneer0, x_m: 4.5, y_m: 1.5, heading_deg: 180, model: pioneer}
  - {name: pioneer1, x_m: 4.5, y_m: 3.5, heading_deg: 180, model: pioneer}
  - {name: small0, x_m: 4.5, y_m: 2.2, heading_deg: 180, model: small}
  - {name: small1, x_m: 4.5, y_m: 2.8, heading_deg: 180, model: small}

name: beacons
arena: {width_m: 6, height_m: 6}
home: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 6}
robot_models:
  - name: scout
    devices:
      - {type: fiducial, pose: [0.1, 0, 0], min_range_m: 0.2, max_range_m: 4, fov_deg: 120, occlusion: false, range_noise_sd_m: 0.01, bearing_noise_sd_deg: 1}
      - {type: fiducial, pose: [0, 0, 180], fov_deg: 360}
robots:
  - {name: s0, model: scout, x_m: 2, y_m: 2, fiducial_id: 40}
  - {name: r1, x_m: 4, y_m: 2}
beacons:
  - {id: 7, x_m: 5.5, y_m: 1}
  - {id: 3, x_m: 0, y_m: 6}

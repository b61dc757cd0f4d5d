# Environment 1 of the study (SPEC section 6): base case.
# Arena 8.75 x 8.75 m; 24 pucks (8 red, 8 green, 8 blue).
# Reading: the puck grid, the home strip and the robots' start line scale with
# the arena, so a larger arena has sparser pucks, not a tight block in an empty room.
name: env1
time_step_s: 0.1
time_limit_s: 43200   # the safety net only: a trial runs until every puck is home (SPEC section 6)
arena: {width_m: 8.75, height_m: 8.75}
# The home region: a strip along the left wall, behind the line x = 1.25 m.
home: {x_min_m: 0.0, x_max_m: 1.25, y_min_m: 0.0, y_max_m: 8.75}
pucks:
  # 6 x 4 evenly spaced cells in the middle of the arena; colours shuffled
  # once with shuffle_seed, so every trial and algorithm starts alike.
  grid: {x_min_m: 2.5, x_max_m: 6.25, y_min_m: 2.75, y_max_m: 6.0, columns: 6, rows: 4}
  counts: {red: 8, green: 8, blue: 8}
  shuffle_seed: 11
# Four robots lined up on the right side, facing the pucks.
robots:
  - {name: robot0, x_m: 8.0, y_m: 2.75, heading_deg: 180}
  - {name: robot1, x_m: 8.0, y_m: 3.8333, heading_deg: 180}
  - {name: robot2, x_m: 8.0, y_m: 4.9167, heading_deg: 180}
  - {name: robot3, x_m: 8.0, y_m: 6.0, heading_deg: 180}

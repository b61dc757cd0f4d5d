# Environment 4 of the study (SPEC section 6): four times the area.
# Arena 17.5 x 17.5 m; 24 pucks (8 red, 8 green, 8 blue).
# Reading: the puck grid, the home strip and the robots' start line scale with
# the arena, so a larger arena has sparser pucks, not a tight block in an empty room.
name: env4
time_step_s: 0.1
time_limit_s: 43200   # the safety net only: a trial runs until every puck is home (SPEC section 6)
arena: {width_m: 17.5, height_m: 17.5}
# The home region: a strip along the left wall, behind the line x = 2.5 m.
home: {x_min_m: 0.0, x_max_m: 2.5, y_min_m: 0.0, y_max_m: 17.5}
pucks:
  # 6 x 4 evenly spaced cells in the middle of the arena; colours shuffled
  # once with shuffle_seed, so every trial and algorithm starts alike.
  grid: {x_min_m: 5.0, x_max_m: 12.5, y_min_m: 5.5, y_max_m: 12.0, columns: 6, rows: 4}
  counts: {red: 8, green: 8, blue: 8}
  shuffle_seed: 14
# Four robots lined up on the right side, facing the pucks.
robots:
  - {name: robot0, x_m: 16.0, y_m: 5.5, heading_deg: 180}
  - {name: robot1, x_m: 16.0, y_m: 7.6666, heading_deg: 180}
  - {name: robot2, x_m: 16.0, y_m: 9.8334, heading_deg: 180}
  - {name: robot3, x_m: 16.0, y_m: 12.0, heading_deg: 180}

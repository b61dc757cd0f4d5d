random_walk: {forward_mps: 0.3, turn_rate_max_dps: 20, redraw_steps: 20}
collision_avoidance: {obstacle_range_m: 0.6, obstacle_in: path, path_half_width_m: 0.2, turn_rate_min_dps: 20, turn_rate_max_dps: 40, steps: 15}
visual_servo: {detect_range_m: 1.2, forward_mps: 0.15, gain_per_s: 1.5, max_turn_rate_dps: 60}
homing: {forward_mps: 0.3, gain_per_s: 1.5, max_turn_rate_dps: 60, turn_in_place_deg: 80}
drop_puck: {back_off_steps: 10, back_off_mps: 0.2, turn_away_steps: 12, turn_away_dps: 90}
timer: {alarm_steps: {red: 0, green: 750, blue: 1500}}
probabilistic: {p_ignore: {red: 0.0, green: 0.065, blue: 0.12}, p_drop: {red: 0.0, green: 0.065, blue: 0.12}}
home: {x_min_m: 0, x_max_m: 1.25, y_min_m: 0, y_max_m: 8.75}

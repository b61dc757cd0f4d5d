# How robust are the study's conclusions (docs/READINGS.md)? Every environment
# and algorithm under troupe's readings (default) and under one alternative
# at a time, each on the world's own puck layout and ten other colour
# shuffles of its grid, three trials each: 33 trials per cell, 2,772 in all.
# Readings and layouts share their seeds, so each compares on the same draws.
#   build/bin/troupe-run experiment tools/experiments/readings.yaml --engine inprocess
#   tools/readings_report.py results/readings --out docs
name: readings
worlds: [../../worlds/env1.yaml, ../../worlds/env2.yaml, ../../worlds/env3.yaml, ../../worlds/env4.yaml]
algorithms: [standard, timer, probabilistic]
trials: 3
base_seed: 2007
layouts: [own, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
readings:
  # troupe's readings, as docs/CONTROLLERS.md and docs/WORLDS.md give them.
  - name: default
  # Cruising and homing at 0.2 m/s, or 0.45 m/s, instead of 0.3 (the study names no speed).
  - name: slow_cruise
    set: {random_walk.forward_mps: 0.2, homing.forward_mps: 0.2}
  - name: fast_cruise
    set: {random_walk.forward_mps: 0.45, homing.forward_mps: 0.45}
  # The gripper's paddles and lift take 1 s each instead of 0.3 s.
  - name: slow_gripper
    set: {gripper.paddle_time_s: 1.0, gripper.lift_time_s: 1.0}
  # After a drop, no reversing and no turning away: the robot drives on.
  - name: no_back_off
    set: {drop_puck.back_off_steps: 0, drop_puck.turn_away_steps: 0}
  # Collision avoidance turns at 40 to 80 deg/s instead of the study's 20 to 40.
  - name: fast_avoidance_turn
    set: {collision_avoidance.turn_rate_min_dps: 40, collision_avoidance.turn_rate_max_dps: 80}
  # The older trial end: every trial stops at 3600 s, scored with what is home by then.
  - name: horizon_3600s
    set: {time_limit_s: 3600}

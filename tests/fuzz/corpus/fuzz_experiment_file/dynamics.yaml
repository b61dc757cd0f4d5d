# A world that does not hold still (SPEC section 1): env1 and env4, each
# algorithm, five trials, under four conditions. Conditions share their seeds,
# so each compares with the undisturbed baseline on the same random draws.
#   build/bin/troupe-run experiment tools/experiments/dynamics.yaml [--engine inprocess]
name: dynamics
worlds: [../../worlds/env1.yaml, ../../worlds/env4.yaml]
algorithms: [standard, timer, probabilistic]
trials: 5
base_seed: 2007
conditions:
  - name: baseline
  # Two of the four robots fail at 300 s (motors off, each drops its puck where it is).
  - name: two_fail
    events:
      - {at_s: 300, event: robot_fail, robot: robot1, mode: stop}
      - {at_s: 300, event: robot_fail, robot: robot3, mode: stop}
  # Four more robots join at 600 s, on the start line.
  - name: four_join
    events:
      - {at_s: 600, event: robot_join, robot: robot4, to: start_line}
      - {at_s: 600, event: robot_join, robot: robot5, to: start_line}
      - {at_s: 600, event: robot_join, robot: robot6, to: start_line}
      - {at_s: 600, event: robot_join, robot: robot7, to: start_line}
  # At 400 s every puck still out (on the floor or in a gripper) goes to a random free place.
  - name: pucks_moved
    events:
      - {at_s: 400, event: puck_move, pucks: all, to: random}

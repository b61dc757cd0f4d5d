# A small experiment for trying the runner: 2 algorithms x 2 trials in env1, 300 s each.
name: smoke
worlds: [../../worlds/env1.yaml]
algorithms: [standard, timer]
trials: 2
base_seed: 1
time_limit_s: 300

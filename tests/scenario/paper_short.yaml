# The study's experiment (tools/experiments/paper.yaml) cut short for the Slurm
# test (tests/scenario/slurm.sh): the same four environments and three
# algorithms, one trial per cell instead of five, each stopped at 300 simulated
# seconds (most are then truncated) instead of running until every puck is home.
name: paper_short
worlds:
  - ../../worlds/env1.yaml
  - ../../worlds/env2.yaml
  - ../../worlds/env3.yaml
  - ../../worlds/env4.yaml
algorithms: [standard, timer, probabilistic]
params: [default]
trials: 1
base_seed: 2007
time_limit_s: 300

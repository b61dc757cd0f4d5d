# The question the study left open: how does the size of the team change
# each algorithm's performance? env1 and env4 with 1 to 16 robots on the
# start line, three trials per cell.
#   build/bin/troupe-run experiment tools/experiments/team_size.yaml
name: team_size
worlds: [../../worlds/env1.yaml, ../../worlds/env4.yaml]
algorithms: [standard, timer, probabilistic]
robots: [1, 2, 4, 8, 16]
trials: 3
base_seed: 2007

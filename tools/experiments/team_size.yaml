# The question the study left open: how does the size of the team change
# each algorithm's performance? env1 and env4 with 1 to 32 robots on the
# start line, three trials per cell. team_size_lcm.yaml runs its 4- and
# 16-robot cells over LCM: the same trials, so the same results.
#   build/bin/troupe-run experiment tools/experiments/team_size.yaml
name: team_size
worlds: [../../worlds/env1.yaml, ../../worlds/env4.yaml]
algorithms: [standard, timer, probabilistic]
robots: [1, 2, 4, 8, 16, 32]
trials: 3
base_seed: 2007

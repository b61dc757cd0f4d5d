# The 4- and 16-robot cells of team_size.yaml over LCM (a troupe-server and one
# troupe-robot process per robot, each on its own data lane): the same cells and
# base seed give the same trial seeds, so each trial must end as it does in process.
#   build/bin/troupe-run experiment tools/experiments/team_size_lcm.yaml
name: team_size_lcm
worlds: [../../worlds/env1.yaml, ../../worlds/env4.yaml]
algorithms: [standard, timer, probabilistic]
robots: [4, 16]
trials: 3
base_seed: 2007

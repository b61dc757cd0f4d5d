# The evidence for the reading of Obstacle Detected (docs/CONTROLLERS.md,
# "The jam"; docs/RESULTS.md, "Stalls"): 200 seeds of every environment x
# algorithm, in process, under troupe's reading (default) and the literal one.
# Every trial runs until every puck is home, or to the 43,200 s safety net.
#   build/bin/troupe-run experiment tools/experiments/census.yaml --engine inprocess --no-plots
name: census
worlds: [../../worlds/env1.yaml, ../../worlds/env2.yaml, ../../worlds/env3.yaml, ../../worlds/env4.yaml]
algorithms: [standard, timer, probabilistic]
params: [default, params/obstacle_in_field_of_view.yaml]
trials: 200
base_seed: 2007

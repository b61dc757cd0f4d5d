# Response-threshold foraging (docs/CONTROLLERS.md) through the study's
# experiment: the environments, trials and seed scheme of paper.yaml (a
# trial's seed names its world, algorithm, parameter file and number, so these
# are the trials paper.yaml would run had it listed the algorithm), with the
# algorithm's default keys, set from the model's literature before any run.
# Run it with:
#   build/bin/troupe-run experiment tools/experiments/response_threshold.yaml --out results/response_threshold
name: response_threshold
worlds:
  - ../../worlds/env1.yaml
  - ../../worlds/env2.yaml
  - ../../worlds/env3.yaml
  - ../../worlds/env4.yaml
algorithms: [response_threshold]
params: [default]
trials: 5
base_seed: 2007

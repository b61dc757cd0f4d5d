# The study's experiment (SPEC section 8): every environment x every
# algorithm, five trials each, four robots, parameters as tuned in the study
# (the controllers' defaults). Run it with: tools/troupe paper
name: paper
worlds:
  - ../../worlds/env1.yaml
  - ../../worlds/env2.yaml
  - ../../worlds/env3.yaml
  - ../../worlds/env4.yaml
algorithms: [standard, timer, probabilistic]
params: [default]
trials: 5
base_seed: 2007

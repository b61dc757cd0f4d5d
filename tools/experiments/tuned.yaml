# The paper's experiment with the parameter files troupe-tune found
# (docs/TUNING.md; tools/tune/protocol.sh made them) beside the study's own.
# Each file holds both algorithms' keys, so one params axis serves both.
#   build/bin/troupe-run experiment tools/experiments/tuned.yaml --engine inprocess
name: tuned
worlds: [../../worlds/env1.yaml, ../../worlds/env2.yaml, ../../worlds/env3.yaml, ../../worlds/env4.yaml]
algorithms: [timer, probabilistic]
params:
  - default
  - params/tuned/env1-final.yaml   # env1, Util_Final
  - params/tuned/env1-3600.yaml    # env1, Util at 3600 s
  - params/tuned/all-3600.yaml     # env1-4 at once, Util at 3600 s
  - params/tuned/env2-3600.yaml    # each alone, Util at 3600 s
  - params/tuned/env3-3600.yaml
  - params/tuned/env4-3600.yaml
trials: 5
base_seed: 2007

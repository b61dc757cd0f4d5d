#!/usr/bin/env bash
# The study's tuning protocol, automated (docs/TUNING.md):
#   tools/tune/protocol.sh BUILD_DIR [OUT]     (default OUT: results/tuning)
# 1. Timer-based and Probabilistic tuned on env1, for Util_Final (the study's
#    metric, every trial run until every puck is home) and for Util at 3600 s
#    (trials cut there: order and speed together);
# 2. for Util at 3600 s also on all four environments at once and on each alone;
# 3. the paper's experiment (env1-4, five trials) with every tuned parameter file
#    beside the study's, in process.
# Every step resumes: run it again after a stop and it does only the rest.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${1:?usage: protocol.sh BUILD_DIR [OUT]}
out=${2:-results/tuning}
jobs=${TROUPE_JOBS:-2}
mkdir -p "$out/params"
w() { echo "$root/worlds/$1.yaml"; }
tune() {  # tune NAME ALGORITHM BUDGET SEEDS OBJECTIVE TIME_LIMIT WORLD...
  local name=$1 algorithm=$2 budget=$3 seeds=$4 objective=$5 limit=$6; shift 6
  local worlds=()
  for e in "$@"; do worlds+=(--world "$(w "$e")"); done
  echo "protocol: $name ($algorithm, $objective, ${*})" >&2
  /usr/bin/python3 "$here/troupe_tune.py" --bin "$build/bin" --algorithm "$algorithm" "${worlds[@]}" --budget "$budget" \
    --seeds "$seeds" --objective "$objective" --time-limit-s "$limit" --jobs "$jobs" --out "$out/$name-$algorithm"
}
for a in timer probabilistic; do
  tune env1-final "$a" $([[ $a == timer ]] && echo 2000 || echo 600) 5 util_final 0 env1
  tune env1-3600 "$a" 2000 5 util_at:3600 3600 env1
  tune all-3600 "$a" 1200 3 util_at:3600 3600 env1 env2 env3 env4
  for e in env2 env3 env4; do tune "$e-3600" "$a" 600 3 util_at:3600 3600 "$e"; done
done
# One parameter file per tuning, both algorithms' keys (their sections do not overlap).
names=(env1-final env1-3600 all-3600 env2-3600 env3-3600 env4-3600)
params_list="default"
for n in "${names[@]}"; do
  cat "$out/$n-timer/best.yaml" "$out/$n-probabilistic/best.yaml" >"$out/params/$n.yaml"
  params_list+=", params/$n.yaml"
done
cat >"$out/tuned.yaml" <<YAML
# The paper's experiment with every tuned parameter file beside the study's (default).
name: tuned
worlds: [$(w env1), $(w env2), $(w env3), $(w env4)]
algorithms: [timer, probabilistic]
params: [$params_list]
trials: 5
base_seed: 2007
YAML
"$build/bin/troupe-run" experiment "$out/tuned.yaml" --engine inprocess --jobs "$jobs" --out "$out/paper"

#!/usr/bin/env bash
# The tuner's speed: a troupe-tune search on env1 with two jobs, as key: value lines.
#   tools/bench/tune_bench.sh BUILD_DIR ALGORITHM BUDGET
# Probabilistic is scored at 3600 s (trials stop there); Timer-based by Util_Final.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=$1 algorithm=$2 budget=$3
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
extra=()
[[ $algorithm == probabilistic ]] && extra=(--objective util_at:3600 --time-limit-s 3600)
/usr/bin/python3 "$root/tools/tune/troupe_tune.py" --bin "$build/bin" --algorithm "$algorithm" --budget "$budget" --jobs 2 \
  --eval-seeds 0 --no-plot --out "$out/study" "${extra[@]}" 2>"$out/log"
tr '\r' '\n' <"$out/log" | sed -n 's/^troupe-tune: \([0-9]*\) trials in \([0-9]*\) s with 2 jobs: \([0-9]*\) trials per 10 minutes$/tune_env1_'"$algorithm"'_trials: \1\ntune_env1_'"$algorithm"'_wall_s: \2\ntune_env1_'"$algorithm"'_trials_per_10_min: \3/p'

#!/usr/bin/env bash
# The main job: the study's experiment (SPEC section 8), 4 environments x 3
# algorithms x 5 trials, four troupe-robot processes per trial, lock-step over
# LCM, trials side by side. Resumes: finished trials are not run again.
#   tools/troupe paper [troupe-run experiment options, e.g. --jobs 1]
set -euo pipefail
build=$1; shift
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
start=$(date +%s)
"$build/bin/troupe-run" experiment tools/experiments/paper.yaml --out results/paper "$@"
echo "troupe paper: done in $(( $(date +%s) - start )) s; table: results/paper/summary.md, figures: results/paper/figures/"

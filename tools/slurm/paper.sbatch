#!/bin/bash
# The study's experiment (tools/experiments/paper.yaml, SPEC section 8) as a
# Slurm job array: array task K of N runs shard K/N of the experiment's trials
# on its node and writes it to RESULTS-shard-K; `troupe-run merge` then joins
# the shards into the table of one run on one machine, bit for bit
# (docs/EXPERIMENTS.md, "Shards, job arrays, merging"). Submit it from the
# checkout (a shared file system: every node sees the same paths):
#
#   sbatch --wait tools/slurm/paper.sbatch
#   build/bin/troupe-run merge results/paper-shard-* --out results/paper
#
# The number of shards is the array's size, so `sbatch --array=1-30 ...` runs
# 30 shards of the same trials. A shard that is submitted again does only the
# trials it has not finished (troupe-run experiment resumes).
#
# Settings, from the environment of sbatch (all optional):
#   TROUPE_ROOT        the checkout (default: the folder sbatch was run in)
#   TROUPE_BIN         where troupe-run is (default: TROUPE_ROOT/build/bin)
#   TROUPE_EXPERIMENT  the experiment file (default: TROUPE_ROOT/tools/experiments/paper.yaml)
#   TROUPE_RESULTS     the shards go to TROUPE_RESULTS-shard-K (default: TROUPE_ROOT/results/paper)
#   TROUPE_ENGINE      lcm (server and robot processes, as deployed; the default) or inprocess
#   TROUPE_RUN_ARGS    more options for troupe-run experiment, e.g. "--timeout-s 7200"
#   TROUPE_PORT_BASE   the task's first LCM port (default: one of its own, below)
# Each task runs as many trials side by side as it has CPUs (--cpus-per-task). Where
# troupe-run may not give each trial a network namespace of its own (not root), tasks that
# share a node must not share ports: task K's trial slots take the 259 ports each from
# 7700 + 259 (K-1) J on (J slots a task), wrapping below the kernel's ephemeral ports (32768),
# so up to 96 trial slots of a node's tasks are kept apart.
#SBATCH --job-name=troupe-paper
#SBATCH --array=1-12
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=2
#SBATCH --time=00:30:00
set -euo pipefail

root=${TROUPE_ROOT:-${SLURM_SUBMIT_DIR:-$PWD}}
bin=${TROUPE_BIN:-$root/build/bin}
experiment=${TROUPE_EXPERIMENT:-$root/tools/experiments/paper.yaml}
results=${TROUPE_RESULTS:-$root/results/paper}
engine=${TROUPE_ENGINE:-lcm}

say() { printf 'paper.sbatch: %s\n' "$*" >&2; }
if [[ -z ${SLURM_ARRAY_TASK_ID:-} || -z ${SLURM_ARRAY_TASK_COUNT:-} ]]; then
  say "not an array task: submit this file with sbatch (its --array gives the shards)"; exit 2
fi
# Shard K of N needs the tasks numbered 1..N, with no gaps.
if [[ ${SLURM_ARRAY_TASK_MIN:-1} != 1 || ${SLURM_ARRAY_TASK_MAX:-$SLURM_ARRAY_TASK_COUNT} != "$SLURM_ARRAY_TASK_COUNT" ]]; then
  say "the array must be 1-N with no gaps or steps (got ${SLURM_ARRAY_TASK_MIN:-?}-${SLURM_ARRAY_TASK_MAX:-?}, $SLURM_ARRAY_TASK_COUNT tasks)"
  exit 2
fi
[[ -x $bin/troupe-run ]] || { say "no troupe-run in $bin (build first: tools/troupe build, or set TROUPE_BIN)"; exit 2; }
[[ -f $experiment ]] || { say "no experiment file $experiment (set TROUPE_EXPERIMENT)"; exit 2; }

shard=$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT
jobs=${SLURM_CPUS_PER_TASK:-1}
slots=$(((32768 - 7700) / 259))
((jobs <= slots)) || { say "--cpus-per-task $jobs: at most $slots trials side by side"; exit 2; }
port_base=${TROUPE_PORT_BASE:-$((7700 + 259 * (((SLURM_ARRAY_TASK_ID - 1) * jobs) % (slots - jobs + 1))))}
say "shard $shard of $experiment on $(hostname) with $jobs CPUs, LCM ports from $port_base, into $results-shard-$SLURM_ARRAY_TASK_ID"
# shellcheck disable=SC2086  # TROUPE_RUN_ARGS is a list of options
exec "$bin/troupe-run" --no-plots experiment "$experiment" --engine "$engine" --jobs "$jobs" --port-base "$port_base" \
  --shard "$shard" --out "$results-shard-$SLURM_ARRAY_TASK_ID" ${TROUPE_RUN_ARGS:-}

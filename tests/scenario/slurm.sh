#!/usr/bin/env bash
# troupe on a real Slurm cluster: Debian's slurm-wlm and munge, a cluster of
# this machine (tests/scenario/slurm_cluster.sh) started for the case and
# stopped at its end, whatever happens.
#   slurm.sh BIN_DIR SOURCE_DIR CASE
# CASE:
#   shards    one node with the machine's cores; tools/slurm/paper.sbatch, the
#             study's job array, submitted as it ships on a short experiment of
#             the study's shape (tests/scenario/paper_short.yaml: every
#             environment and algorithm, one trial each, 300 s) as 3 shards;
#             merged, the table and every trial's state equal one run of the
#             same file on one machine, bit for bit.
#   tune      one node; a study begun without Slurm and killed, resumed with
#             --slurm under salloc (its workers job steps through srun), killed
#             again and resumed to its end: it ends exactly as the same study
#             run unbroken without Slurm.
#   launcher  two nodes (two namespaces joined by a veth pair); one lock-step
#             trial with its robot processes on both nodes through
#             `srun -w {host}` as troupe-run's launcher equals the same trial
#             on one host, bit for bit.
set -euo pipefail
bin=$(cd "$1" && pwd) root=$(cd "$2" && pwd) case=$3
source "$root/tests/scenario/slurm_cluster.sh"
dir=$(mktemp -d /tmp/troupe-slurm-XXXXXX)
# Long commands run as background jobs the script waits for (run_waited), so that a signal
# to the script is acted on at once, and the job is ended before the cluster is stopped.
# "on_node N CMD" is run as node N's nsenter line (slurm_cluster.sh), so that the job's pid is
# CMD's own; each job dies with the script, should the script be killed outright.
waited=
as_command() {
  if [[ $1 == on_node ]]; then node_enter_line "$2"; set -- "${node_enter[@]}" "${@:3}"; fi
  command=(setpriv --pdeathsig KILL "$@")
}
run_waited() {
  as_command "$@"
  "${command[@]}" &
  waited=$!
  local status=0
  wait $waited || status=$?
  waited=
  return $status
}
cleanup() {
  set +e
  if [[ -n $waited ]]; then
    kill "$waited" 2>/dev/null
    wait "$waited" 2>/dev/null
  fi
  cluster_stop
  rm -rf "$dir"
}
trap cleanup EXIT
trap 'exit 130' INT TERM
fail() {
  echo "slurm $case: FAIL: $*" >&2
  for f in "$dir"/slurm-*.out "$dir"/cluster/log/*; do [[ -s $f ]] && { echo "== $f"; tail -15 "$f"; } >&2; done
  exit 1
}
started=$SECONDS

# Processes named $1 that run as job steps of the cluster (their environment names a Slurm step),
# counted per node namespace: prints "node1count node2count".
steps_per_node() {
  local want=$1 counts=() n pid env net
  for ((n = 1; n <= cluster_nodes; n++)); do counts+=(0); done
  local nets=()
  for pid in "${cluster_holders[@]}"; do nets+=("$(readlink "/proc/$pid/ns/net")"); done
  for comm in /proc/[0-9]*/comm; do
    [[ $(cat "$comm" 2>/dev/null) == "$want" ]] || continue
    pid=${comm%/comm}
    env=$( { tr '\0' '\n' <"$pid/environ"; } 2>/dev/null) || continue
    grep -q '^SLURM_STEP_ID=' <<<"$env" || continue
    net=$(readlink "$pid/ns/net" 2>/dev/null) || continue
    for ((n = 0; n < cluster_nodes; n++)); do [[ $net == "${nets[$n]}" ]] && counts[n]=$((counts[n] + 1)); done
  done
  echo "${counts[*]}"
}

case $case in
shards)
  cluster_start "$dir/cluster" 1 "$(nproc)" || fail "the cluster did not start"
  experiment=$root/tests/scenario/paper_short.yaml
  # The script as users submit it; only its settings and the array's size are given here. Its trials
  # run on the node's network, as for a user who may not make network namespaces (not root): the
  # tasks side by side on the node are kept apart by the ports the script gives each.
  export TROUPE_ROOT=$root TROUPE_BIN=$bin TROUPE_EXPERIMENT=$experiment TROUPE_RESULTS=$dir/paper TROUPE_NO_NETNS=1
  run_waited on_node 1 timeout 600 sbatch --wait --quiet --array=1-3 --cpus-per-task=1 --chdir="$dir" \
    --output="$dir/slurm-%A_%a.out" "$root/tools/slurm/paper.sbatch" || fail "the job array failed"
  for k in 1 2 3; do
    grep -q "shard $k/3 of $experiment on node1 with 1 CPUs, LCM ports from $((7700 + 259 * (k - 1)))," "$dir"/slurm-*_"$k".out ||
      fail "array task $k did not run shard $k/3 on node1 on ports of its own: $(cat "$dir"/slurm-*_"$k".out)"
  done
  run_waited "$bin/troupe-run" --no-plots merge "$dir"/paper-shard-{1,2,3} --out "$dir/merged" >"$dir/merge.out" 2>&1 ||
    fail "merge failed: $(cat "$dir/merge.out")"
  # The same file on one machine, without Slurm.
  unset TROUPE_NO_NETNS
  run_waited "$root/tools/in_netns.sh" "$bin/troupe-run" --no-plots experiment "$experiment" --jobs 2 --out "$dir/one" >"$dir/one.out" 2>&1 ||
    fail "the one-machine run failed: $(tail -5 "$dir/one.out")"
  /usr/bin/python3 - "$dir" <<'PY' || fail "the merged shards differ from the one-machine run"
import csv, json, os, sys
d = sys.argv[1]
shards = [sorted(os.listdir(f"{d}/paper-shard-{k}/trials")) for k in (1, 2, 3)]
assert all(shards), f"a shard ran no trial: {[len(s) for s in shards]}"
assert sum(map(len, shards)) == len(set(sum(shards, []))) == 12, f"the shards hold {[len(s) for s in shards]} trials, not 12 apart"
one_summary, merged_summary = (open(f"{d}/{r}/summary.csv", "rb").read() for r in ("one", "merged"))
assert one_summary == merged_summary, "summary.csv differs"
def table(run):  # trials.csv without the wall-clock column, the one a run on another machine changes
    rows = list(csv.reader(open(f"{d}/{run}/trials.csv")))
    wall = rows[0].index("wall_time_s")
    return [r[:wall] + r[wall + 1:] for r in rows]
one, merged = table("one"), table("merged")
assert len(one) == 13, f"{len(one) - 1} trials in the one-machine table"
assert one == merged, "trials.csv differs:\n" + "\n".join(f"{a}\n{b}" for a, b in zip(one, merged) if a != b)
keys = sorted(os.listdir(f"{d}/one/trials"))
assert keys == sorted(os.listdir(f"{d}/merged/trials")), "other trial keys"
for key in keys:
    a, b = (json.load(open(f"{d}/{r}/trials/{key}/results.json")) for r in ("one", "merged"))
    assert a["state_hash"] == b["state_hash"], f"{key}: state {a['state_hash']} vs {b['state_hash']}"
    assert a["util_final"] == b["util_final"] and a["steps"] == b["steps"], key
print(f"slurm shards: 3 array tasks, {len(keys)} trials merged, summary.csv, trials.csv and every state hash equal one machine's")
PY
  ;;

tune)
  cluster_start "$dir/cluster" 1 "$(nproc)" || fail "the cluster did not start"
  tune=(/usr/bin/python3 "$root/tools/tune/troupe_tune.py" --bin "$bin" --algorithm timer --budget 60 --seeds 3
        --eval-seeds 3 --no-plot)
  run_waited timeout 600 "${tune[@]}" --jobs 2 --out "$dir/local" 2>"$dir/local.err" || fail "the local study failed: $(tail -5 "$dir/local.err")"
  whole=$(wc -l <"$dir/local/evaluations.jsonl")
  log=$dir/slurm/evaluations.jsonl most=0
  # Runs the tuner (through the command before it, if any) until its log holds $1 trials, then kills it
  # with SIGKILL, no chance to tidy up; meanwhile counts its workers that run as job steps (most).
  until_killed() {
    local lines=$1 label=$2; shift 2
    as_command "$@"
    "${command[@]}" bash -c 'echo $$ >"$1/tuner.pid"; shift; exec "$@"' tuner "$dir" "${tune[@]}" --out "$dir/slurm" \
      ${label:+--slurm} 2>"$dir/tuner-$lines.err" &
    local pid=$! deadline=$((SECONDS + 300)) n
    waited=$pid
    while (( $(cat "$log" 2>/dev/null | wc -l) < lines )); do
      kill -0 $pid 2>/dev/null || fail "the tuner ended before $lines trials: $(tail -5 "$dir/tuner-$lines.err")"
      ((SECONDS < deadline)) || fail "the tuner ran fewer than $lines trials in 300 s"
      n=$(steps_per_node troupe-run)
      ((n > most)) && most=$n
      sleep 0.1
    done
    kill -9 "$(cat "$dir/tuner.pid")"
    wait $pid 2>/dev/null || true
    waited=
  }
  # Begun on this machine without Slurm, killed; resumed on the allocation (the tuner where salloc runs
  # it, its two workers job steps), killed again; resumed on a new allocation to the end.
  until_killed 15 "" on_node 1
  ((most == 0)) || fail "a worker of the tuner without --slurm ran as a job step"
  until_killed 40 slurm on_node 1 salloc --quiet --ntasks=2
  done_before=$(wc -l <"$log")
  ((most == 2)) || fail "expected 2 troupe-run score workers as job steps of the allocation, saw at most $most"
  ((done_before < whole)) || fail "the tuner was not killed part way ($done_before of $whole trials)"
  run_waited on_node 1 timeout 600 salloc --quiet --ntasks=2 "${tune[@]}" --slurm --out "$dir/slurm" 2>"$dir/slurm-last.err" ||
    fail "the resumed tuner on Slurm failed: $(tail -5 "$dir/slurm-last.err")"
  (( $(wc -l <"$log") == whole )) || fail "the resumed study ran $(wc -l <"$log") trials in all, the local one $whole"
  /usr/bin/python3 - "$dir/local/tune.json" "$dir/slurm/tune.json" <<'PY' || fail "the study on Slurm differs from the local one"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for k in ("values", "tuned", "fresh", "best_value", "best_candidate"):
    assert a[k] == b[k], f"{k}: {a[k]!r:.200} vs {b[k]!r:.200}"
print(f"slurm tune: begun locally, resumed on allocations, {len(a['values'])} candidates, best {a['best_value']:.2f}, as the unbroken local study")
PY
  echo "slurm tune: killed after 15 or more trials (locally) and $done_before of $whole (on Slurm)"
  ;;

launcher)
  cluster_start "$dir/cluster" 2 2 || fail "the cluster did not start"
  url="udpm://239.255.76.67:7800?ttl=1"
  trial=(trial "$root/worlds/env1.yaml" --algorithm timer --seed 5 --time-limit-s 600 --lcm-url "$url" --timeout-s 120)
  # troupe-run and the server on node1, where salloc runs; robot process k on node k mod 2 + 1, each a job step.
  # Each robot notes the node and the job step it runs as, and its network namespace, before it starts (a
  # trial of a second leaves no time to watch the processes).
  note='echo "$SLURMD_NODENAME $SLURM_JOB_ID.$SLURM_STEP_ID $(readlink /proc/self/ns/net)" >>'"$dir/robot_steps"'; exec "$0" "$@"'
  node_enter_line 1
  setpriv --pdeathsig KILL "${node_enter[@]}" timeout 300 salloc --quiet --nodes=2 --ntasks-per-node=2 "$bin/troupe-run" --no-plots "${trial[@]}" --out "$dir/two" \
    --launcher "srun --nodes=1 --ntasks=1 --exclusive --quiet -w {host} sh -c '$note' {command}" --hosts node1,node2 >"$dir/two.out" 2>&1 &
  runner=$! waited=$!
  wait $runner || fail "the trial with robots on two Slurm nodes failed: $(tail -20 "$dir/two.out")"
  waited=
  nets=()
  for pid in "${cluster_holders[@]}"; do nets+=("$(readlink "/proc/$pid/ns/net")"); done
  for n in 1 2; do
    on=$(awk -v node="node$n" -v net="${nets[$((n - 1))]}" '$1 == node && $3 == net && $2 ~ /^[0-9]+\.[0-9]+$/ { k++ } END { print k + 0 }' "$dir/robot_steps" 2>/dev/null || echo 0)
    ((on == 2)) || fail "expected 2 troupe-robot job steps on node$n (in its namespace), found $on: $(cat "$dir/robot_steps" 2>/dev/null)"
  done
  (( $(cut -d' ' -f2 "$dir/robot_steps" | sort -u | wc -l) == 4 )) || fail "expected 4 job steps, one a robot: $(cat "$dir/robot_steps")"
  grep -q '"status": "ok"' "$dir/two/trial.json" || fail "trial.json does not say ok"
  # The same trial with every process on node1, no Slurm.
  run_waited on_node 1 "$bin/troupe-run" --no-plots "${trial[@]}" --out "$dir/one" >"$dir/one.out" 2>&1 ||
    fail "the one-host trial failed: $(tail -20 "$dir/one.out")"
  /usr/bin/python3 "$root/tests/scenario/same_trial.py" "$dir/one/results.json" "$dir/two/results.json" \
    "slurm launcher: robots on two Slurm nodes and on one host" || fail "the results differ"
  ;;

*) echo "slurm.sh: unknown case '$case' (shards, tune or launcher)" >&2; exit 2 ;;
esac
echo "slurm $case: passed in $((SECONDS - started)) s"

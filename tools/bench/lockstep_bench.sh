#!/usr/bin/env bash
# The full client-server path: troupe-server in lock-step on env1 with four
# robot processes over real LCM, in a private network namespace when allowed.
# ROBOT is "scripted" (troupe-scripted-robot, wander) or an algorithm of
# troupe-robot. Each process hears its DATA on its own data lane; with LANES
# "off" every process is on the one URL (the protocol without lanes). With SECRET
# "on" every process has a trial secret: each command, MAC'd and checked. A
# troupe-robot sends no STATE (--no-state), as troupe-run starts robots for a
# trial it does not record; with STATE "on" each sends one a step, as for a
# recording or a watcher. With SPIN (µs, default 0) the server waits for each round's
# commands that long without sleeping (troupe-server --spin-us) and the keys are *_spin_*.
# Prints lockstep_<ROBOT>_* figures from the results file (lockstep_onegroup_* with LANES off, *_secret_* with SECRET on,
# *_state_* with STATE on), and where a round's time went (the server's --round-times): *_round_<phase>_us_p50 and _p90
# for prepare (what came in between rounds), readings_out, await (until the last command), step and the whole round.
#   lockstep_bench.sh BUILD STEPS [ROBOT [LANES [SECRET [STATE [SPIN]]]]]
set -euo pipefail
build=$1 steps=$2 kind=${3:-scripted} lanes=${4:-on} secret=${5:-off} state=${6:-off} spin=${7:-0}
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
if [[ ${TROUPE_IN_NETNS:-0} != 1 ]]; then
  TROUPE_IN_NETNS=1 exec "$root/tools/in_netns.sh" "$0" "$@"
fi
dir=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$dir"' EXIT
# env1 with its time limit set to the step count asked for.
sed "s/^time_limit_s:.*/time_limit_s: $(awk "BEGIN{print $steps/10}")/" "$root/worlds/env1.yaml" >"$dir/world.yaml"
url="udpm://239.255.76.67:7450?ttl=0"
auth=()
if [[ $secret == on ]]; then (umask 077; head -c 32 /dev/urandom | od -An -tx1 | tr -d ' \n' >"$dir/secret"); auth=(--secret-file "$dir/secret"); fi
"$build/bin/troupe-server" "$dir/world.yaml" --lcm-url "$url" --results "$dir/r.json" --quiet --snapshot-every 0 --status-every 100 --seed 1 --round-times --spin-us "$spin" "${auth[@]}" &
server=$!
for i in 0 1 2 3; do
  lane=(); [[ $lanes == on ]] && lane=(--data-lane $i)
  if [[ $kind == scripted ]]; then
    "$build/bin/troupe-scripted-robot" --robot robot$i --mode wander --turn 0.$i --lcm-url "$url" "${lane[@]}" "${auth[@]}" &
  else
    quiet=(--no-state); [[ $state == on ]] && quiet=()
    "$build/bin/troupe-robot" --robot robot$i --algorithm "$kind" --seed 1 --lcm-url "$url" "${lane[@]}" "${auth[@]}" "${quiet[@]}" &
  fi
done
wait $server
/usr/bin/python3 - "$dir/r.json" "$kind" "$lanes" "$secret" "$state" "$spin" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
k = "lockstep_" + sys.argv[2] + ("" if sys.argv[3] == "on" else "_onegroup") + ("_secret" if sys.argv[4] == "on" else "") + ("_state" if sys.argv[5] == "on" else "") + ("_spin" if int(sys.argv[6]) > 0 else "")
wall = r["stepping_wall_time_s"]
print(f"{k}_robots: {r['team_size']}")
print(f"{k}_steps: {r['steps']}")
print(f"{k}_steps_per_s: {r['steps'] / wall:.0f}")
print(f"{k}_robot_steps_per_s: {r['steps'] * r['team_size'] / wall:.0f}")
print(f"{k}_realtime_factor: {r['sim_time_s'] / wall:.0f}")
print(f"{k}_deadline_detaches: {r['counters']['detaches_deadline']}")
for phase in ("prepare", "readings_out", "await", "step", "round"):
    t = r["round_times_us"][phase]
    print(f"{k}_round_{phase}_us_p50: {t['p50']:.1f}")
    print(f"{k}_round_{phase}_us_p90: {t['p90']:.1f}")
if sys.argv[2] != "scripted":
    print(f"{k}_util_final: {r['util_final']:.1f}")
    print(f"{k}_end_reason: {r['end_reason']}")
PY

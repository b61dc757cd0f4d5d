#!/usr/bin/env bash
# The main job: the study's experiments. The behaviour-based controllers and
# the experiment runner are not built yet, so this runs what exists, and says
# so: each of the study's four worlds through the real lock-step server with
# four scripted (not study) robot processes over LCM, one short trial each,
# printing what the results files report.
set -euo pipefail
build=$1
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
if [[ ${TROUPE_IN_NETNS:-0} != 1 ]]; then
  TROUPE_IN_NETNS=1 exec "$root/tests/scenario/in_netns.sh" "$0" "$@"
fi
out="$root/results/smoke"
mkdir -p "$out"
echo "troupe paper: the Standard, Timer-based and Probabilistic controllers and the experiment"
echo "runner are not implemented yet. Running each study world for 120 simulated seconds with"
echo "four scripted wander robots (not the study's algorithms) through the lock-step server."
printf '\n%-6s %8s %10s %8s %10s  %s\n' world steps wall_s steps/s util_final results
for env in 1 2 3 4; do
  world="$out/env$env.yaml"
  sed "s/^time_limit_s:.*/time_limit_s: 120/" "$root/worlds/env$env.yaml" >"$world"
  url="udpm://239.255.76.67:$((7460 + env))?ttl=0"
  "$build/bin/troupe-server" "$world" --lcm-url "$url" --results "$out/env$env.json" --quiet --seed $env &
  server=$!
  for i in 0 1 2 3; do
    "$build/bin/troupe-scripted-robot" --robot robot$i --mode wander --turn 0.$i --lcm-url "$url" &
  done
  wait $server
  wait
  python3 - "$out/env$env.json" "env$env" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
w = r["stepping_wall_time_s"]
print(f"{sys.argv[2]:<6} {r['steps']:>8} {w:>10.2f} {r['steps']/w:>8.0f} {r['util_final']:>10.1f}  {sys.argv[1]}")
PY
done

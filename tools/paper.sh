#!/usr/bin/env bash
# The main job: the study's experiments. The experiment runner (five trials
# per cell, summary tables, figures) is not built yet, so this runs what
# exists, and says so: one lock-step trial of each algorithm in each of the
# four study worlds, four troupe-robot processes each, over real LCM.
set -euo pipefail
build=$1
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
if [[ ${TROUPE_IN_NETNS:-0} != 1 ]]; then
  TROUPE_IN_NETNS=1 exec "$root/tests/scenario/in_netns.sh" "$0" "$@"
fi
out="$root/results/paper-single"
mkdir -p "$out"
echo "troupe paper: the experiment runner is not implemented yet; running ONE trial (seed 1) of each"
echo "algorithm in each study world through the lock-step server with four troupe-robot processes."
echo "The study's protocol is five trials per cell with means and standard deviations."
printf '\n%-5s %-14s %7s %8s %6s %6s %6s %10s\n' world algorithm steps wall_s red green blue util_final
port=7460
for env in 1 2 3 4; do
  for alg in standard timer probabilistic; do
    port=$((port + 1))
    url="udpm://239.255.76.67:$port?ttl=0"
    res="$out/env$env-$alg.json"
    "$build/bin/troupe-server" "$root/worlds/env$env.yaml" --lcm-url "$url" --results "$res" --quiet --seed 1 &
    server=$!
    for i in 0 1 2 3; do
      "$build/bin/troupe-robot" --robot robot$i --algorithm $alg --seed 1 --lcm-url "$url" --no-state &
    done
    wait $server
    wait
    python3 - "$res" "env$env" "$alg" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
c = r["colours"]
home = lambda k: f"{c[k]['home']}/{c[k]['total']}"
print(f"{sys.argv[2]:<5} {sys.argv[3]:<14} {r['steps']:>7} {r['stepping_wall_time_s']:>8.1f} "
      f"{home('red'):>6} {home('green'):>6} {home('blue'):>6} {r['util_final']:>10.1f}")
PY
  done
done
echo
echo "results files: $out"

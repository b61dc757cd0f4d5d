#!/usr/bin/env bash
# Lock-step over real LCM at scale: a troupe-server with ROBOTS Standard
# robots (tools/bench/scale_world.py: env1's area per robot) in PROCESSES
# troupe-robot processes (--robots, consecutive names), in a private network
# namespace when allowed. LANES "on" (default): each process hears its DATA on
# its own data lane; "off": everything on the one URL. Prints
# lcm_<ROBOTS>r_<PROCESSES>p_* figures (lcm_onegroup_... with LANES off),
# the server's peak memory among them. BUNDLE "on": each process asks for its
# robots' readings bundled (troupe-robot --bundle; lanes only), the figures
# then named lcm_bundled_<ROBOTS>r_<PROCESSES>p_*.
#   scale_lcm_bench.sh BUILD ROBOTS PROCESSES STEPS [LANES [BUNDLE]]
set -euo pipefail
build=$1 robots=$2 procs=$3 steps=$4 lanes=${5:-on} bundle=${6:-off}
if [[ $bundle == on && $lanes != on ]]; then echo "scale_lcm_bench.sh: BUNDLE on needs LANES on" >&2; exit 2; fi
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
if [[ ${TROUPE_IN_NETNS:-0} != 1 ]]; then
  TROUPE_IN_NETNS=1 exec "$root/tools/in_netns.sh" "$0" "$@"
fi
dir=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$dir"' EXIT
/usr/bin/python3 "$root/tools/bench/scale_world.py" "$robots" "$dir/world.yaml" --time-limit-s "$(awk "BEGIN{print $steps/10}")"
url="udpm://239.255.76.67:7470?ttl=0"
"$build/bin/troupe-server" "$dir/world.yaml" --lcm-url "$url" --results "$dir/r.json" --quiet \
  --snapshot-every 0 --status-every 100 --seed 1 --start-wait-ms 30000 --deadline-ms 5000 &
server=$!
per=$(( (robots + procs - 1) / procs ))
for (( p = 0; p < procs; ++p )); do
  names=""
  for (( i = p * per; i < (p + 1) * per && i < robots; ++i )); do names+="${names:+,}robot$i"; done
  [[ -z $names ]] && continue
  lane=(); [[ $lanes == on ]] && lane=(--data-lane $p)
  [[ $bundle == on ]] && lane+=(--bundle)
  "$build/bin/troupe-robot" --robots "$names" --algorithm standard --seed 1 --lcm-url "$url" --no-state "${lane[@]}" &
done
peak_kib=0
while kill -0 $server 2>/dev/null; do
  hwm=$(awk '/VmHWM/ {print $2}' /proc/$server/status 2>/dev/null || echo 0)
  (( ${hwm:-0} > peak_kib )) && peak_kib=$hwm
  sleep 0.2
done
wait $server
/usr/bin/python3 - "$dir/r.json" "$robots" "$procs" "$lanes" "$peak_kib" "$bundle" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
k = f"lcm_{'' if sys.argv[4] == 'on' else 'onegroup_'}{'bundled_' if sys.argv[6] == 'on' else ''}{sys.argv[2]}r_{sys.argv[3]}p"
wall = r["stepping_wall_time_s"]
print(f"{k}_steps: {r['steps']}")
print(f"{k}_steps_per_s: {r['steps'] / wall:.0f}")
print(f"{k}_robot_steps_per_s: {r['steps'] * r['team_size'] / wall:.0f}")
print(f"{k}_server_peak_rss_mib: {int(sys.argv[5]) / 1024:.1f}")
print(f"{k}_deadline_detaches: {r['counters']['detaches_deadline']}")
print(f"{k}_resent: {r['counters']['resent']}")
print(f"{k}_repeated: {r['counters']['repeated']}")
PY

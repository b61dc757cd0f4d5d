#!/usr/bin/env bash
# What watching costs a lock-step trial: env1, 4 scripted robot processes,
# STEPS steps, run PAIRS times each way in turn (A B A B ...) in a private
# network namespace: B unwatched (the server's defaults), A watched (the
# server also publishes geometry, a snapshot at most 60 times a second and
# its status on a monitor URL, where troupe-view listens; with "page", a
# headless Chromium shows the page too). Prints each pair's steps/s and the
# median of the pairs' ratios A/B.
#   viewer_bench.sh BUILD STEPS PAIRS [page]
# VIEWER_SETUP=group puts troupe-view in the trial's own multicast group
# instead (no monitor URL); VIEWER_SETUP=snapshots only has the server publish
# a snapshot every step, with nobody watching.
set -euo pipefail
build=$1 steps=$2 pairs=$3 page=${4:-}
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
if [[ ${TROUPE_IN_NETNS:-0} != 1 ]]; then
  TROUPE_IN_NETNS=1 exec "$root/tools/in_netns.sh" "$0" "$@"
fi
bin=$build/bin
dir=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$dir"' EXIT
sed "s/^time_limit_s:.*/time_limit_s: $(awk "BEGIN{print $steps/10}")/" "$root/worlds/env1.yaml" >"$dir/world.yaml"
url="udpm://239.255.76.67:7460?ttl=0"
monitor="udpm://239.255.76.68:7461?ttl=0"

trial() {  # prints steps/s; $@: extra server options
  "$bin/troupe-server" "$dir/world.yaml" --lcm-url "$url" --results "$dir/r.json" --quiet --status-every 100 --seed 1 "$@" &
  local server=$!
  for i in 0 1 2 3; do "$bin/troupe-scripted-robot" --robot robot$i --mode wander --turn 0.$i --lcm-url "$url" & done
  wait $server
  wait
  /usr/bin/python3 -c "import json,sys; r=json.load(open(sys.argv[1])); print(round(r['steps'] / r['stepping_wall_time_s']))" "$dir/r.json"
}

ratios=()
for ((k = 0; k < pairs; k++)); do
  setup=${VIEWER_SETUP:-monitor}
  watched=(--snapshot-hz 60 --monitor-url "$monitor")
  viewer=
  case $setup in
    monitor) "$bin/troupe-view" --lcm-url "$monitor" --inspect-url "$url" --port 8460 >/dev/null 2>&1 & viewer=$! ;;
    group) "$bin/troupe-view" --lcm-url "$url" --port 8460 >/dev/null 2>&1 & viewer=$!; watched=(--snapshot-hz 60) ;;
    snapshots) watched=(--snapshot-every 1) ;;
  esac
  browser=
  if [[ $page == page ]]; then
    chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking \
      --disable-component-update --disable-sync --user-data-dir="$dir/chromium" --window-size=1200,800 \
      http://127.0.0.1:8460/ >/dev/null 2>&1 &
    browser=$!
    sleep 3
  fi
  sleep 0.5
  a=$(trial "${watched[@]}")
  kill $viewer $browser 2>/dev/null || true
  wait $viewer $browser 2>/dev/null || true
  b=$(trial)
  ratios+=("$(awk "BEGIN{print $a/$b}")")
  echo "viewer_pair_$k: watched $a steps/s, unwatched $b steps/s"
done
tag=viewer${page:+_page}${VIEWER_SETUP:+_$VIEWER_SETUP}
printf '%s\n' "${ratios[@]}" | sort -n | awk -v tag="$tag" '{r[NR]=$1} END {m = NR % 2 ? r[(NR+1)/2] : (r[NR/2] + r[NR/2+1]) / 2;
  printf "%s_watched_over_unwatched_median: %.3f\n%s_slowdown_percent: %.1f\n", tag, m, tag, 100 * (1 - m)}'

#!/usr/bin/env bash
# lcm-spy, started the way users start it (tools/troupe spy) under a virtual
# display, must report finding every troupe type: one per .lcm file.
set -u
troupe=$1 build=$2
src=$(cd "$(dirname "$troupe")/.." && pwd)
want=$(ls "$src"/proto_lcm/*.lcm | wc -l)
log=$(mktemp)
trap 'rm -f "$log"' EXIT
# The jar must hold a class per type.
have=$(jar tf "$build/share/troupe_lcm.jar" | grep -c '^troupe_lcm/[a-z0-9_]*_t\.class$')
if ((have != want)); then echo "troupe_lcm.jar holds $have types, the .lcm files define $want"; exit 1; fi
TROUPE_BUILD_DIR=$build timeout -s KILL 60 xvfb-run -a "$troupe" spy --lcm-url "udpm://239.255.76.67:7993?ttl=0" >"$log" 2>&1 &
pid=$!
for _ in $(seq 1 300); do
  grep -q "Found [0-9]* LCM types" "$log" && break
  sleep 0.1
done
pkill -KILL -f "lcm.spy.Spy -l udpm://239.255.76.67:7993" 2>/dev/null
kill -KILL $pid 2>/dev/null; wait $pid 2>/dev/null
cat "$log"
found=$(sed -n 's/.*Found \([0-9]*\) LCM types.*/\1/p' "$log" | head -1)
if [[ "$found" != "$want" ]]; then echo "lcm-spy found '${found:-no}' LCM types; expected $want"; exit 1; fi
echo "lcm-spy found all $want troupe types"

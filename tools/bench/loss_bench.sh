#!/usr/bin/env bash
# Lock-step on a network that loses datagrams: env1 with four Timer-based
# troupe-robot processes, each on its own data lane, in a private network
# namespace where an nftables rule drops a random share of the trial's UDP
# datagrams as they arrive (every port from the trial's URL to its lanes). The
# same seeded trial runs loss-free and then at each share, in TROUPE_LOSS_ROUNDS
# rounds (default 3) so that a ratio compares runs minutes apart at most (the
# machine's speed moves); each lossy run must end in the loss-free state hash.
#   loss_bench.sh BUILD STEPS [PERCENT ...]     (default: 1 5 20; fractions allowed, e.g. 0.5)
# Extra troupe-server options (e.g. --resend-min-ms 2) in TROUPE_LOSS_SERVER_ARGS, troupe-robot ones in
# TROUPE_LOSS_ROBOT_ARGS. Prints, for each share P (as given, "." as "_"):
#   lockstep_loss_<P>pct_steps_per_s (median), _ratio (median over rounds of steps/s to the same round's
#   loss-free steps/s; _ratio_min the lowest), _same_state (1: every run ended in the loss-free state),
#   _resent, _repeated, _deadline_detaches, _dropped (datagrams the rule dropped; sums over rounds)
set -euo pipefail
build=$1 steps=$2
shift 2
shares=("$@")
((${#shares[@]})) || shares=(1 5 20)
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
if [[ ${TROUPE_IN_NETNS:-0} != 1 ]]; then
  command -v nft >/dev/null || { echo "loss_bench.sh: needs nft (Debian package nftables; tools/troupe setup installs it)" >&2; exit 2; }
  TROUPE_IN_NETNS=1 exec "$root/tools/in_netns.sh" "$0" "$build" "$steps" "${shares[@]}"
fi
# Dropping datagrams on the machine's own loopback would hit everything else on it: only in a namespace.
if [[ $(ip -o link show | wc -l) -ne 1 ]]; then
  echo "loss_bench.sh: not in a private network namespace (needs root and unshare); refusing to drop datagrams here" >&2
  exit 2
fi
dir=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; nft delete table inet troupe_loss 2>/dev/null || true; rm -rf "$dir"' EXIT
sed "s/^time_limit_s:.*/time_limit_s: $(awk "BEGIN{print $steps/10}")/" "$root/worlds/env1.yaml" >"$dir/world.yaml"
port=7450
url="udpm://239.255.76.67:$port?ttl=0"
read -r -a server_extra <<<"${TROUPE_LOSS_SERVER_ARGS:-}"
read -r -a robot_extra <<<"${TROUPE_LOSS_ROBOT_ARGS:-}"

# The rule: datagrams to the trial's ports (URL, data, command and state lanes), dropped at random.
set_loss() {
  nft delete table inet troupe_loss 2>/dev/null || true
  local per_mille
  per_mille=$(awk "BEGIN{printf \"%d\", $1 * 10 + 0.5}")
  ((per_mille > 0)) || return 0
  nft -f - <<EOF
table inet troupe_loss {
  counter dropped {}
  chain in {
    type filter hook input priority 0;
    udp dport $port-$((port + 20)) numgen random mod 1000 < $per_mille counter name dropped drop
  }
}
EOF
}
dropped() { nft list counter inet troupe_loss dropped 2>/dev/null | awk '/packets/ {print $2; exit}' || true; }

run() {  # run SHARE ROUND -> results in $dir/r-SHARE-ROUND.json
  local share=$1 round=$2
  set_loss "$share"
  "$build/bin/troupe-server" "$dir/world.yaml" --lcm-url "$url" --results "$dir/r-$share-$round.json" --quiet \
    --snapshot-every 0 --status-every 100 --seed 1 "${server_extra[@]}" &
  local server=$!
  local robots=()
  for i in 0 1 2 3; do
    "$build/bin/troupe-robot" --robot robot$i --algorithm timer --seed 1 --lcm-url "$url" --data-lane $i "${robot_extra[@]}" &
    robots+=($!)
  done
  wait $server
  local d; d=$(dropped); echo "${d:-0}" >"$dir/dropped-$share-$round"
  for p in "${robots[@]}"; do wait "$p" 2>/dev/null || true; done
  nft delete table inet troupe_loss 2>/dev/null || true
}

rounds=${TROUPE_LOSS_ROUNDS:-3}
for ((k = 0; k < rounds; ++k)); do
  run 0 $k
  for s in "${shares[@]}"; do [[ $s == 0 ]] || run "$s" $k; done
done
/usr/bin/python3 - "$dir" "$rounds" "${shares[@]}" <<'PY'
import json, statistics, sys
d, rounds, shares = sys.argv[1], int(sys.argv[2]), [s for s in sys.argv[3:] if s != "0"]
def load(s, k):
    return json.load(open(f"{d}/r-{s}-{k}.json"))
def rate(r):
    return r["steps"] / r["stepping_wall_time_s"]
base = [load("0", k) for k in range(rounds)]
ref = base[0]
same0 = all(b["state_hash"] == ref["state_hash"] and b["steps"] == ref["steps"] for b in base)
print(f"lockstep_loss_rounds: {rounds}")
print(f"lockstep_loss_0pct_steps_per_s: {statistics.median(rate(b) for b in base):.0f}")
print(f"lockstep_loss_0pct_resent: {sum(b['counters']['resent'] for b in base)}")
print(f"lockstep_loss_0pct_same_state: {int(same0)}")
for s in shares:
    runs = [load(s, k) for k in range(rounds)]
    k = "lockstep_loss_" + s.replace(".", "_") + "pct"
    ratios = [rate(r) / rate(b) for r, b in zip(runs, base)]
    same = all(r["state_hash"] == ref["state_hash"] and r["steps"] == ref["steps"] for r in runs)
    print(f"{k}_steps_per_s: {statistics.median(rate(r) for r in runs):.0f}")
    print(f"{k}_ratio: {statistics.median(ratios):.3f}")
    print(f"{k}_ratio_min: {min(ratios):.3f}")
    print(f"{k}_same_state: {int(same)}")
    for c in ("resent", "repeated"):
        print(f"{k}_{c}: {sum(r['counters'][c] for r in runs)}")
    print(f"{k}_deadline_detaches: {sum(r['counters']['detaches_deadline'] for r in runs)}")
    print(f"{k}_dropped: {sum(int(open(f'{d}/dropped-{s}-{i}').read().strip() or 0) for i in range(rounds))}")
PY

#!/usr/bin/env bash
# Robots on another machine, with two network namespaces joined by a veth pair
# standing in for two hosts on one LAN (multicast over the link, ttl=1): the
# server in one, the four robot processes in the other, started by troupe-run
# through a launcher template. The trial completes and its results equal the
# same trial on one host, bit for bit.
#   two_hosts.sh BIN_DIR SOURCE_DIR
set -euo pipefail
bin=$1 root=$2
dir=$(mktemp -d)
# Each "host" is a network namespace held open by a sleeping process (no named
# namespaces: those need mount operations a chroot does not allow).
unshare -n sleep 600 & a=$!
unshare -n sleep 600 & b=$!
cleanup() { kill $a $b 2>/dev/null || true; rm -rf "$dir"; }
trap cleanup EXIT
fail() { echo "two_hosts: FAIL: $*" >&2; for f in "$dir"/*/trial.log; do [[ -f $f ]] && { echo "== $f"; tail -20 "$f"; } >&2; done; exit 1; }
in_ns() { local pid=$1; shift; nsenter -t "$pid" -n "$@"; }
sleep 0.2
in_ns $a ip link add va type veth peer name vb netns $b || fail "cannot create the veth pair (needs root)"
in_ns $a ip addr add 10.77.0.1/24 dev va
in_ns $b ip addr add 10.77.0.2/24 dev vb
for ns in $a $b; do in_ns $ns ip link set lo up; done
in_ns $a ip link set va up
in_ns $b ip link set vb up
in_ns $a ip route add 224.0.0.0/4 dev va
in_ns $b ip route add 224.0.0.0/4 dev vb

url="udpm://239.255.76.67:7800?ttl=1"
trial=(trial "$root/worlds/env1.yaml" --algorithm timer --seed 5 --time-limit-s 600 --lcm-url "$url" --timeout-s 120)

# The robots on "host" b, through the launcher; each notes the network namespace it runs in, so
# that where they ran is known for certain (a trial of a second leaves no time to watch them).
launcher="nsenter -t {host} -n sh -c 'readlink /proc/self/ns/net >>\"$dir/robot_ns\"; exec \"\$0\" \"\$@\"' {command}"
in_ns $a "$bin/troupe-run" --no-plots "${trial[@]}" --out "$dir/two" --launcher "$launcher" --hosts "$b" >"$dir/two.out" 2>&1 ||
  fail "the trial with robots on the other host failed: $(cat "$dir/two.out")"
b_net=$(readlink /proc/$b/ns/net)
robots_in_b=$(grep -cxF "$b_net" "$dir/robot_ns" 2>/dev/null || true)
(( robots_in_b == 4 )) || fail "expected 4 troupe-robot processes in the other namespace, $robots_in_b noted it: $(cat "$dir/robot_ns" 2>/dev/null)"
(( $(wc -l <"$dir/robot_ns") == 4 )) || fail "expected 4 robot processes, $(wc -l <"$dir/robot_ns") started"
grep -q '"status": "ok"' "$dir/two/trial.json" || fail "trial.json does not say ok"

# The same trial with every process on one host.
in_ns $a "$bin/troupe-run" --no-plots "${trial[@]}" --out "$dir/one" >"$dir/one.out" 2>&1 ||
  fail "the single-host trial failed: $(cat "$dir/one.out")"

/usr/bin/python3 "$root/tests/scenario/same_trial.py" "$dir/one/results.json" "$dir/two/results.json" \
  "two_hosts: same trial on two hosts and on one" || fail "the results differ"

#!/usr/bin/env bash
# Prints every benchmark figure as "key: value" (keys: docs/PERFORMANCE.md).
#   tools/troupe bench [--quick]
set -euo pipefail
build=$1; shift || true
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
quick=0; [[ ${1:-} == --quick ]] && quick=1
bin=$build/bin

echo "machine_cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
echo "machine_cores: $(nproc)"

# 1. The core in-process on env1 with 4 scripted robots.
steps=$(( quick ? 5000 : 40000 ))
"$bin/troupe-bench-core" --world "$root/worlds/env1.yaml" --steps $steps

# 2. The core with 16 .. 1024 robots in proportionally larger arenas (one process each: peak memory is its own).
for n in 16 64 256 1024; do
  s=$(( quick ? 50 : (n <= 64 ? 5000 : (n == 256 ? 1000 : 300)) ))
  "$bin/troupe-bench-core" --robots $n --steps $s | sed "s/^core_scale_/core_${n}_/"
done

# 3. The controllers: decision cost, and whole in-process env1 trials.
"$bin/troupe-bench-controllers" --world "$root/worlds/env1.yaml" --trials $(( quick ? 1 : 3 ))

# 4. The full lock-step path over LCM: a troupe-server and 4 robot processes,
#    scripted, then each study algorithm (a whole env1 trial, to its end).
"$root/tools/bench/lockstep_bench.sh" "$build" $(( quick ? 2000 : 20000 )) scripted
for a in standard timer probabilistic; do
  "$root/tools/bench/lockstep_bench.sh" "$build" $(( quick ? 3000 : 18000 )) $a
done

# 5. The study's whole experiment (60 trials, each to its end) through the
#    in-process engine, two trials side by side: what a sweep of seeds costs.
out=$(mktemp -d)
t0=$(date +%s.%N)
"$bin/troupe-run" --no-plots experiment "$root/tools/experiments/paper.yaml" --engine inprocess --jobs 2 --out "$out" >/dev/null 2>&1
t1=$(date +%s.%N)
/usr/bin/python3 - "$out/trials.csv" "$t0" "$t1" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
wall = float(sys.argv[3]) - float(sys.argv[2])
steps = sum(int(r["steps"]) for r in rows)
print(f"paper_inprocess_trials: {len(rows)}")
print(f"paper_inprocess_truncated: {sum(r['status'] == 'truncated' for r in rows)}")
print(f"paper_inprocess_wall_s: {wall:.1f}")
print(f"paper_inprocess_steps: {steps}")
print(f"paper_inprocess_steps_per_s: {steps / wall:.0f}")
PY
rm -rf "$out"

# 6. A long in-process sweep with random world events: no leak, no slowing down.
"$bin/troupe-bench-soak" --world "$root/worlds/env1.yaml" --trials $(( quick ? 100 : 1000 ))

# 7. The viewer: what watching costs a full-speed lock-step trial (through the
#    server's monitor URL), and how fluid the page is with 256 robots.
"$root/tools/bench/viewer_bench.sh" "$build" $(( quick ? 10000 : 30000 )) $(( quick ? 2 : 8 )) | grep -v '^viewer_pair_'
"$root/tools/in_netns.sh" /usr/bin/python3 "$root/tools/bench/viewer_fps.py" "$build" 256 $(( quick ? 2 : 5 ))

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

# 1. The core in-process on env1 with 4 scripted robots, on one thread; then its
#    step's time by phase (--profile, one thread: each device timed).
steps=$(( quick ? 5000 : 40000 ))
"$bin/troupe-bench-core" --world "$root/worlds/env1.yaml" --steps $steps
"$bin/troupe-bench-core" --world "$root/worlds/env1.yaml" --steps $steps --profile | grep _phase_ |
  sed "s/^core_world_phase_/core_world_profile_/"

# 2. The core with 16 .. 1024 robots in proportionally larger arenas (one process each: peak memory is its own),
#    on one thread and on every core (core_N_t<T>_*), and the profile at 64 and 1,024.
cores=$(nproc)
for n in 16 64 256 1024; do
  s=$(( quick ? 50 : (n <= 64 ? 5000 : (n == 256 ? 1000 : 300)) ))
  "$bin/troupe-bench-core" --robots $n --steps $s | sed "s/^core_scale_/core_${n}_/"
  for t in $(seq 2 "$cores"); do
    "$bin/troupe-bench-core" --robots $n --steps $s --threads $t | grep -E '_steps_per_s|_robot_steps_per_s' |
      sed "s/^core_scale_/core_${n}_t${t}_/"
  done
  if [[ $n == 64 || $n == 1024 ]]; then
    "$bin/troupe-bench-core" --robots $n --steps $s --profile | grep _phase_ | sed "s/^core_scale_phase_/core_${n}_profile_/"
  fi
done

# 3. The controllers: decision cost, and whole in-process env1 trials.
"$bin/troupe-bench-controllers" --world "$root/worlds/env1.yaml" --trials $(( quick ? 1 : 3 ))

# 4. The full lock-step path over LCM: a troupe-server and 4 robot processes,
#    scripted, then each study algorithm (a whole env1 trial, to its end), each
#    process on its own data lane; the scripted run again on one URL; and the
#    floor: LCM's own round (one message out to each process, one reply back),
#    on lanes, on one URL, and on lanes read directly as troupe reads them.
"$root/tools/bench/lockstep_bench.sh" "$build" $(( quick ? 2000 : 20000 )) scripted
"$root/tools/bench/lockstep_bench.sh" "$build" $(( quick ? 2000 : 20000 )) scripted off
for a in standard timer probabilistic; do
  "$root/tools/bench/lockstep_bench.sh" "$build" $(( quick ? 3000 : 18000 )) $a
done
# The Timer-based trial again with each robot sending its STATE (as when a trial is recorded or watched).
"$root/tools/bench/lockstep_bench.sh" "$build" $(( quick ? 3000 : 18000 )) timer on off on
# And with the server spinning for each round's commands (troupe-server --spin-us 200), beside the floor spinning
# the same (docs/PERFORMANCE.md, "Spinning for the commands").
"$root/tools/bench/lockstep_bench.sh" "$build" $(( quick ? 3000 : 18000 )) timer on off off 200
"$root/tools/in_netns.sh" "$bin/troupe-bench-lcm-floor" --processes 4 --rounds $(( quick ? 2000 : 20000 )) --lanes direct --spin-us 200 | grep -v lost_rounds
# Lost datagrams: the same Timer-based trial with 1, 5 and 20 % of the trial's datagrams dropped (nftables in a
# private namespace), as ratios to the loss-free run of the same round (docs/PERFORMANCE.md, "Lost datagrams").
"$root/tools/bench/loss_bench.sh" "$build" $(( quick ? 1000 : 3000 )) 1 5 20
for p in 4 16; do
  for l in on off direct; do
    "$root/tools/in_netns.sh" "$bin/troupe-bench-lcm-floor" --processes $p --rounds $(( quick ? 2000 : 20000 )) --lanes $l | grep -v lost_rounds
  done
done

# 5. Scale over LCM: Standard robots in several processes, each on its own data lane
#    (tools/bench/scale_lcm_bench.sh), and the server's own work in one round (Google Benchmark).
for rp in "16 16 5000" "64 8 3000" "256 16 1000" "1024 16 300"; do
  read -r n p s <<<"$rp"
  "$root/tools/bench/scale_lcm_bench.sh" "$build" $n $p $(( quick ? s / 5 : s )) | grep -v -e '_resent:' -e '_repeated:'
done
# The same with each process's readings bundled (docs/PROTOCOL.md, "Bundled readings").
for rp in "64 1 3000" "64 8 3000" "256 4 1000" "256 16 1000" "1024 16 300"; do
  read -r n p s <<<"$rp"
  "$root/tools/bench/scale_lcm_bench.sh" "$build" $n $p $(( quick ? s / 5 : s )) on on | grep -v -e '_resent:' -e '_repeated:'
done
"$bin/troupe-bench-round" --benchmark_min_time=$([[ $quick == 1 ]] && echo 0.1 || echo 1) 2>/dev/null |
  awk '/^(LockStepRound|LinearLookup)\// { split($1, a, "/"); print "round_" tolower(a[1]) "_" a[2] "_us: " $2 }
       /^CommandMac / { print "round_command_mac_sign_and_verify_us: " $2 }
       /^DataMac\/0 / { plain = $2 }
       /^DataMac\/1 / { print "round_data_mac_sign_and_verify_us: " $2 - plain }'

# 6. The study's whole experiment (60 trials, each to its end) through the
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

# 7. A long in-process sweep with random world events: no leak, no slowing down.
"$bin/troupe-bench-soak" --world "$root/worlds/env1.yaml" --trials $(( quick ? 100 : 1000 ))

# 8. The viewer: what watching costs a full-speed lock-step trial (through the
#    server's monitor URL), and how fluid the page is with 256 robots.
"$root/tools/bench/viewer_bench.sh" "$build" $(( quick ? 10000 : 30000 )) $(( quick ? 2 : 8 )) | grep -v '^viewer_pair_'
"$root/tools/in_netns.sh" /usr/bin/python3 "$root/tools/bench/viewer_fps.py" "$build" 256 $(( quick ? 2 : 5 ))
# troupe-tune's search speed (target: 2,000 env1 trials per 10 minutes on 2 cores).
for a in timer probabilistic; do "$root/tools/bench/tune_bench.sh" "$build" $a $(( quick ? 100 : 1000 )); done

# 9. Recordings: bytes a step of an env1 trial each way, the index of a 60,000-step compact
#    recording, and what --record --record-format compact costs a trial (interleaved pairs).
"$root/tools/bench/record_bench.sh" "$build" $(( quick ? 2 : 5 ))

# 10. Floor plans: the shipped building (1000 x 800 px) and a 1000 x 1000 px variant drawn for the
#    bench: load and build times, shapes, and steps per second against the same walls as YAML segments.
"$bin/troupe-bench-floor-plan" --world "$root/worlds/building.yaml" --steps $(( quick ? 200 : 2000 )) --tag plan_building
plan_dir=$(mktemp -d)
/usr/bin/python3 "$root/tools/worlds/draw_building.py" --height-m 50 --out-dir "$plan_dir"
"$bin/troupe-bench-floor-plan" --world "$plan_dir/building.yaml" --steps $(( quick ? 200 : 2000 )) --tag plan_1000px
rm -rf "$plan_dir"

# 11. Python in process (troupe.engine, troupe.envs): the SDK's example forager in process against over
#    LCM, and the PettingZoo environment and a batch with a random policy at 4, 64 and 1,024 robots.
#    (Side by side with VMAS on the CPU: tools/bench/vmas_compare.sh, which installs PyTorch.)
"$root/tools/in_netns.sh" "$root/.venv/bin/python" "$root/tools/bench/python_engine_bench.py" "$build" \
  --sizes 4,64,1024 --batch 8 --min-s $(( quick ? 1 : 3 ))

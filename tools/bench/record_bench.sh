#!/usr/bin/env bash
# Recordings (docs/VIEWER.md "Recording and replay"): bytes a step of an env1
# trial of four Timer robots recorded each way, in process and over LCM; the
# index time of a 60,000-step compact recording, and of a 69,724-step
# re-simulation recording with the time of a seek to its end; and what
# --record costs a trial, as the median of PAIRS interleaved pairs (recorded /
# not recorded stepping time, the same trial): compact and resim, in process
# and over LCM in lock-step.
#   record_bench.sh BUILD [PAIRS]
set -euo pipefail
build=$1 pairs=${2:-5}
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bin=$build/bin
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
trial() {  # trial ENGINE OUT [record args...]
  local engine=$1 out=$2; shift 2
  "$bin/troupe-run" trial "$root/worlds/env1.yaml" --algorithm timer --seed 7 --engine "$engine" --out "$out" "$@" >/dev/null 2>&1
}
per_step() { /usr/bin/python3 -c "import json,os,sys; r=json.load(open(sys.argv[1]+'/results.json')); print(round(os.path.getsize(sys.argv[1]+'/'+sys.argv[2])/r['steps']))" "$1" "$2"; }
trial inprocess "$dir/ip_plain" --record
trial inprocess "$dir/ip_compact" --record --record-format compact
trial inprocess "$dir/ip_resim" --record --record-format resim
trial lcm "$dir/lcm_compact" --record --record-format compact
trial lcm "$dir/lcm_resim" --record --record-format resim
echo "record_env1_lcmlog_bytes_per_step: $(per_step "$dir/ip_plain" trial.lcmlog)"
echo "record_env1_bytes_per_step: $(per_step "$dir/ip_compact" trial.tlog)"
echo "record_env1_lcm_bytes_per_step: $(per_step "$dir/lcm_compact" trial.tlog)"
echo "record_env1_resim_bytes_per_step: $(per_step "$dir/ip_resim" trial.trec)"
echo "record_env1_lcm_resim_bytes_per_step: $(per_step "$dir/lcm_resim" trial.trec)"
# The index of a 60,000-step compact recording (the unit test writes one from an env1 trial's events).
"$bin/troupe_unit_tests" --gtest_filter='CompactRecording.A60000StepRecordingIsIndexedWithinASecond' 2>/dev/null |
  awk '/^indexed 60,000 steps in/ { print "record_index_60k_s: " $5 }'
# The unit test records env3 Probabilistic seed 2 for re-simulation, indexes it and seeks to its end.
"$bin/troupe_unit_tests" --gtest_filter='ResimRecording.ALongTrialIsIndexedFromItsTablesAndSeeksToItsEndByReSimulating' 2>/dev/null |
  awk '/^indexed [0-9]+ steps in/ { print "record_resim_index_" $2 "_s: " $5; print "record_resim_seek_end_" $2 "_s: " $12 }'
for case in inprocess:compact inprocess:resim lcm:compact lcm:resim; do
  engine=${case%%:*} format=${case##*:}
  ratios=()
  for ((i = 0; i < pairs; i++)); do
    trial $engine "$dir/a" --record --record-format $format
    trial $engine "$dir/b"
    ratios+=("$(/usr/bin/python3 -c "import json,sys; a,b=(json.load(open(p+'/results.json'))['stepping_wall_time_s'] for p in sys.argv[1:]); print(a/b)" "$dir/a" "$dir/b")")
  done
  key=record_slowdown_percent
  [[ $engine == lcm ]] && key=record_lockstep_slowdown_percent
  [[ $format == resim ]] && key=${key/record_/record_resim_}
  /usr/bin/python3 -c "import statistics,sys; r=[float(x) for x in sys.argv[2:]]; print(f'{sys.argv[1]}: {100*(statistics.median(r)-1):.0f}'); print(f'{sys.argv[1]}_range: {100*(min(r)-1):.0f}..{100*(max(r)-1):.0f}')" $key "${ratios[@]}"
done

#!/usr/bin/env bash
# troupe in process against VMAS on the CPU, measured in one run: the same team sizes
# (4, 64, 1,024 robots in arenas of the same area per robot), one environment and a
# batch, a random policy, env.step timed on each side. Interleaved: each size runs
# troupe, then VMAS, then troupe again, so a machine that slows down mid-run shows.
#   tools/bench/vmas_compare.sh BUILD_DIR [--quick]
# Installs VMAS and PyTorch into .venv-vmas on first use (tools/bench/vmas_setup.sh).
# Prints key: value lines; docs/PERFORMANCE.md ("Python in process") names them.
set -euo pipefail
build=$1; shift || true
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
quick=0; [[ ${1:-} == --quick ]] && quick=1
min_s=$(( quick ? 1 : 3 ))
"$root/tools/bench/vmas_setup.sh" >&2
echo "machine_cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
echo "machine_cores: $(nproc)"
for n in 4 64 1024; do
  b=32; (( n == 1024 )) && b=8
  for pass in 1 2; do
    "$root/.venv/bin/python" "$root/tools/bench/python_engine_bench.py" "$build" --skip-lcm --skip-forager --sizes $n \
      --batch $b --min-s $min_s | grep -E '^py_(env|batch)_' | sed "s/^/pass${pass}_/"
    if (( pass == 1 )); then
      "$root/.venv-vmas/bin/python" "$root/tools/bench/vmas_bench.py" --robots $n --batch $b --min-seconds $min_s |
        grep -E '^vmas_' || echo "vmas_${n}r: failed"
    fi
  done
done

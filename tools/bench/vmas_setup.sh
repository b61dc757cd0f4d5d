#!/usr/bin/env bash
# The venv for tools/bench/vmas_bench.py: VMAS (PyPI `vmas`) and PyTorch in .venv-vmas/ at
# the repository's root, apart from the project's own .venv/ (torch is several GB and
# the project does not need it). Idempotent: what is already installed is left alone.
# PyPI's torch wheel for Linux x86-64 is the CUDA build and pulls the NVIDIA runtime
# wheels (about 3 GB to download, 5.6 GB installed); it runs on the CPU all the same.
# PyPI has no CPU-only build, and no other index is reachable here; a torch installed
# without its dependencies (--no-deps) does not import: it loads the CUDA libraries then.
#   tools/bench/vmas_setup.sh          then  .venv-vmas/bin/python tools/bench/vmas_bench.py
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
venv="$root/.venv-vmas"
say() { echo "vmas_setup: $*"; }

if [[ -x "$venv/bin/python" ]]; then
  say "venv $venv exists"
else
  say "creating venv $venv with $(python3 --version 2>&1)"
  python3 -m venv "$venv" || { say "python3 -m venv failed (Debian: apt-get install python3-venv)"; exit 2; }
fi

have() { "$venv/bin/python" -c "import $1" >/dev/null 2>&1; }
pip=("$venv/bin/python" -m pip install --disable-pip-version-check)

if have torch; then
  say "torch $("$venv/bin/python" -c 'import torch; print(torch.__version__)') already installed"
else
  say "installing torch from PyPI (several GB with its CUDA wheels; a few minutes)"
  start=$(date +%s)
  "${pip[@]}" torch || { say "pip install torch failed"; exit 2; }
  say "torch installed in $(( $(date +%s) - start )) s"
fi

if have vmas; then
  say "vmas $("$venv/bin/python" -m pip show vmas 2>/dev/null | sed -n 's/^Version: //p') already installed"
else
  say "installing vmas from PyPI"
  "${pip[@]}" vmas || { say "pip install vmas failed"; exit 2; }
fi

say "venv size: $(du -sh "$venv" | cut -f1)"
"$venv/bin/python" -c 'import torch, vmas; print("vmas_setup: ready: torch", torch.__version__, "(CUDA available:", torch.cuda.is_available(), ") vmas", vmas.__version__)'

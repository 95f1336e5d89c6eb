#!/usr/bin/env bash
# One command for a fresh machine: installs the Debian packages vrths needs,
# builds it optimized (without NDEBUG, see CMakeLists.txt) and runs the
# default study with the embedded defaults (the paper's values). Installs
# the Python module vrths into the system Python's site directory, so
# `python3 -c "import vrths"` works afterwards (docs/PYTHON.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
if [ -n "$(ls build/python/vrths.*.so 2>/dev/null)" ]; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO cmake --install build --component python
fi
./build/apps/vrths study --out runs/study
echo "setup: done; the study (runs, figures, report.md) is in runs/study"

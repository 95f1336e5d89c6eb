#!/usr/bin/env bash
# One command for a fresh machine: installs the Debian packages vrths needs,
# builds it optimized (without NDEBUG, see CMakeLists.txt) and runs the
# default job with the embedded defaults (the paper's values).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
./build/apps/vrths chirp --out runs/chirp
echo "setup: done; outputs in runs/chirp (timeseries.csv, metrics.json, config.ini)"

#!/usr/bin/env bash
# One command for a fresh machine: installs the Debian packages vrths needs,
# builds it optimized (without NDEBUG, see CMakeLists.txt) and runs the
# default study with the embedded defaults (the paper's values).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
./build/apps/vrths study --out runs/study
echo "setup: done; the study (runs, figures, report.md) is in runs/study"

#!/usr/bin/env bash
# Builds vrths and runs its test suite (GoogleTest under CTest). Installs the
# Debian packages first if any is missing.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
cd build && ctest --output-on-failure -j"$(nproc)"

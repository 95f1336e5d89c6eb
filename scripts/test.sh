#!/usr/bin/env bash
# Builds vrths and runs its whole test suite (GoogleTest under CTest: the
# unit, integration and cli labels, and the install test). Installs the
# Debian packages first if any is missing. VRTHS_WERROR=ON (as CI sets it)
# makes a warning in vrths's own code fail the build.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DVRTHS_WERROR="${VRTHS_WERROR:-OFF}"
cmake --build build -j"$(nproc)"
cd build && ctest --output-on-failure -j"$(nproc)"

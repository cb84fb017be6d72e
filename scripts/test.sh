#!/usr/bin/env bash
# Runs the whole test suite: installs what is missing, builds everything,
# and runs ctest (unit, paper-number, golden, round-trip and CLI tests).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j "$(nproc)"
ctest --test-dir build --output-on-failure -j "$(nproc)"

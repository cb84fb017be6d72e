#!/usr/bin/env bash
# One command for a fresh Debian 12 machine: install the packages, build ambc,
# and compile the bundled example spec (specs/radial8.yaml -> out/radial8/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build --target ambc -j "$(nproc)"
echo
./build/ambc compile specs/radial8.yaml -o out

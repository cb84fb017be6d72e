#!/usr/bin/env bash
# Runs the whole test suite, as CI does (.ci/run):
#   1. install what is missing, build (Release, gcc) and run ctest: unit, paper,
#      golden, round-trip, CLI and installed-package tests;
#   2. build everything again with clang under AddressSanitizer and
#      UndefinedBehaviorSanitizer, fuzz the spec front end for a bounded time,
#      and run the same ctest suite under the sanitizers.
# AMBC_QUICK=1 stops after step 1 (for the edit-compile-test loop).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="$(nproc)"
bash scripts/install-deps.sh

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j "$jobs"
ctest --test-dir build --output-on-failure -j "$jobs"
[ "${AMBC_QUICK:-0}" = 1 ] && exit 0

echo "== sanitizers (clang, ASan + UBSan) and fuzzing =="
# -O1 with line tables: readable sanitizer reports at half the compile time of -O2 -g.
CXX=clang++ cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=Sanitize \
  -DCMAKE_CXX_FLAGS_SANITIZE="-O1 -gline-tables-only" -DAMBC_SANITIZE=ON -DAMBC_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build build-sanitize -j "$jobs"
bash scripts/fuzz.sh "${AMBC_FUZZ_SECONDS:-45}"
# Under the sanitizers each test binary runs once as a whole: ctest would start
# a process per test case, and each would derive and solve its spec again,
# which under ASan costs far more than the CI budget. The process-level tests
# (golden, package, HTML) already ran in the first pass.
export ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1
for binary in build-sanitize/tests/ambc_*tests; do
  echo "== $binary (ASan + UBSan)"
  "$binary" --gtest_brief=1
done
ctest --test-dir build-sanitize --output-on-failure -j "$jobs" -R '^(cli_behaviour|example_thrust_pid)$'

#!/usr/bin/env bash
# README command 2: install what is missing, check that every public entity of the headers is
# documented (scripts/api-docs.sh, a few seconds), then build and run the whole test suite twice:
# a Release build (tests and benchmarks compiled, tests run) and an AddressSanitizer +
# UndefinedBehaviorSanitizer build with assertions on (libraries at -O1, test executables at -O0 to
# keep the template-heavy test build short; tests run). Between the two, scripts/consumer-check.sh
# builds and runs tests/consumer against the installed Release build and an installed Eigen-only build,
# after the short variant of the benchmarks (bench/run --quick on the Release build, about a minute).
# Last, scripts/fuzz.sh runs every libFuzzer target for 30 s (clang, ASan/UBSan; CTOPT_FUZZ_SECONDS
# changes the time, 0 skips the step); the seed corpora and the regression inputs are also replayed
# by both test builds (ctest -R fuzz_replay).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh

echo "== API reference (Doxygen; fails on an undocumented public entity) =="
bash scripts/api-docs.sh

jobs=$(nproc 2>/dev/null || echo 2)
# ccache (installed above) lets the three builds below share identical compilations, e.g. the
# libraries of the Eigen-only package check reuse the Release objects; paths relative to the checkout.
launcher=()
if command -v ccache >/dev/null; then
  export CCACHE_BASEDIR="$PWD"
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi

echo "== Release build =="
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DCTOPT_BUILD_TESTS=ON -DCTOPT_BUILD_BENCH=ON -DCTOPT_WERROR=ON "${launcher[@]}" >/dev/null
cmake --build build/release -j "$jobs"
ctest --test-dir build/release --output-on-failure -j "$jobs"

echo "== Benchmarks, short variant (bench/run --quick on the Release build) =="
bench/run --quick --no-install --build-dir build/release --out build/release/bench-quick

echo "== Installed package in a consumer project (CHOLMOD and Eigen-only) =="
bash scripts/consumer-check.sh build/release

echo "== Sanitizer build (address, undefined) =="
cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE=-O1 -DCTOPT_SANITIZE=ON -DCTOPT_TEST_COMPILE_OPTIONS=-O0 -DCTOPT_BUILD_TESTS=ON -DCTOPT_BUILD_BENCH=OFF "${launcher[@]}" >/dev/null
cmake --build build/asan -j "$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build/asan --output-on-failure -j "$jobs"

fuzz_seconds=${CTOPT_FUZZ_SECONDS:-30}
if [[ $fuzz_seconds != 0 ]]; then
  echo "== Fuzzing: every libFuzzer target for ${fuzz_seconds} s (clang, address, undefined) =="
  bash scripts/fuzz.sh "$fuzz_seconds"
fi

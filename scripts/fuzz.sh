#!/usr/bin/env bash
# Runs every libFuzzer target (tests/fuzz) for SECONDS each (default 60) under ASan/UBSan.
# Usage: scripts/fuzz.sh [SECONDS]. Builds with clang in build/fuzz (CTOPT_BUILD_FUZZERS=ON), seeds
# each run with tests/fuzz/corpus/<target>/ (copied into build/fuzz/corpus/<target>/, which keeps
# what the fuzzer finds between runs) and writes crash, timeout and leak files to
# build/fuzz/artifacts/. Exits 1 if any target found something, naming the file to turn into a
# regression test. Work in progress (issue 13): not yet run by the test command.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
if ! [[ $seconds =~ ^[0-9]+$ ]] || ((seconds < 1)); then
  echo "fuzz.sh: SECONDS '$seconds': expected a whole number of seconds >= 1" >&2
  exit 2
fi
jobs=$(nproc 2>/dev/null || echo 2)
launcher=()
if command -v ccache >/dev/null; then export CCACHE_BASEDIR="$PWD"; launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
CC=clang CXX=clang++ cmake -S . -B build/fuzz -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g" \
  -DCTOPT_SANITIZE=ON -DCTOPT_BUILD_FUZZERS=ON -DCTOPT_BUILD_TESTS=OFF -DCTOPT_BUILD_BENCH=OFF \
  -DCTOPT_BUILD_EXAMPLES=OFF "${launcher[@]}" >/dev/null
targets=(json spline_file imu_csv)
cmake --build build/fuzz -j "$jobs" --target "${targets[@]/#/fuzz_}"
mkdir -p build/fuzz/artifacts
failed=0
for t in "${targets[@]}"; do
  corpus=build/fuzz/corpus/$t
  mkdir -p "$corpus"
  cp -n tests/fuzz/corpus/$t/* "$corpus"/ 2>/dev/null || true
  echo "== fuzz_$t for ${seconds} s =="
  if ! ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
       "build/fuzz/tests/fuzz/fuzz_$t" "$corpus" -max_total_time="$seconds" -max_len=8192 -timeout=10 \
       -artifact_prefix="build/fuzz/artifacts/${t}-" -print_final_stats=1 2>"build/fuzz/$t.log"; then
    echo "fuzz_$t: FOUND a failure, see build/fuzz/$t.log and build/fuzz/artifacts/${t}-*" >&2
    failed=1
  fi
  grep -E "^stat::number_of_executed_units|^Done" "build/fuzz/$t.log" || true
done
exit $failed

#!/usr/bin/env bash
# README command 2: install what is missing, then check and test everything, in phases:
#   1. api-docs   every public entity of the headers documented (scripts/api-docs.sh, seconds)
#   2. release    Release build of everything (g++, Ninja: libraries, problems, app, tests, benchmarks,
#                 examples; the estimators' tests at -O1, the other test executables at -Og; g++
#                 collecting its garbage less often, scripts/build-env.sh) and all its tests (ctest)
#   3. bench      the short variant of the benchmarks on that build (bench/run --quick, about a minute)
#   4. consumer   tests/consumer against the installed Release build and an installed Eigen-only
#                 build (scripts/consumer-check.sh)
#   5. sanitize   one clang build with AddressSanitizer + UndefinedBehaviorSanitizer and libFuzzer's
#                 coverage instrumentation (libraries at -O2, the estimators' tests at -O1, the other
#                 test executables at -O0; no debug information: reports name each frame's function,
#                 CTOPT_SANITIZE_LINE_TABLES=1 adds file and line, -gline-tables-only, for about 10 %
#                 more compile time; no benchmarks or examples, which the Release build runs):
#                 every test run again under the sanitizers, each test executable as one CTest test
#                 (CTOPT_TEST_PER_EXECUTABLE), and the same build's fuzz targets
#   6. fuzz       every libFuzzer target for 30 s on that build (CTOPT_FUZZ_SECONDS changes the time,
#                 0 skips the phase); the seed corpora and the regression inputs are also replayed by
#                 both test builds (ctest -R fuzz_replay)
# and a table of each phase's wall time at the end (docs/BUILDING.md has the measured figures).
#
#   bash scripts/test.sh            # everything (what CI runs)
#   bash scripts/test.sh --quick    # phase 2 only: the Release build and its tests, for a fast loop
set -euo pipefail
cd "$(dirname "$0")/.."

quick=0
for arg in "$@"; do
  case "$arg" in
    --quick) quick=1 ;;
    -h|--help)
      awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "$0"
      exit 0 ;;
    *) echo "test.sh: unknown argument '$arg', expected --quick or --help" >&2; exit 2 ;;
  esac
done

case ${CTOPT_SANITIZE_LINE_TABLES:-0} in
  0) sanitize_flags="-O2" ;;
  1) sanitize_flags="-O2 -gline-tables-only" ;;
  *) echo "test.sh: CTOPT_SANITIZE_LINE_TABLES='$CTOPT_SANITIZE_LINE_TABLES', expected 0 or 1" >&2; exit 2 ;;
esac

bash scripts/install-deps.sh

jobs=$(nproc 2>/dev/null || echo 2)
source scripts/build-env.sh
ctopt_use_ninja build/release build/sanitize build/eigen-only

phase_names=()
phase_seconds=()
# phase NAME COMMAND...: runs COMMAND with a header, records its wall time.
phase() {
  local name=$1 start=$SECONDS
  shift
  echo "== $name =="
  "$@"
  phase_names+=("$name")
  phase_seconds+=($((SECONDS - start)))
}
report() {
  echo "== phase times (wall, s) =="
  local i total=0
  for i in "${!phase_names[@]}"; do
    printf '  %-40s %6d\n' "${phase_names[$i]}" "${phase_seconds[$i]}"
    total=$((total + phase_seconds[i]))
  done
  printf '  %-40s %6d\n' "total" "$total"
}

release_configure() {
  cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DCTOPT_BUILD_TESTS=ON -DCTOPT_BUILD_BENCH=ON \
    -DCTOPT_TEST_COMPILE_OPTIONS=-Og -DCTOPT_LONG_TEST_COMPILE_OPTIONS=-O1 -DCTOPT_WERROR=ON \
    "${ctopt_gcc_cmake_args[@]}" "${ctopt_cmake_args[@]}" >/dev/null
}
sanitize_configure() {
  # No debug information by default: the sanitizers' stack traces still name each frame's function
  # (from the symbol table), and the line tables cost about 10 % of the build's compile time
  # (docs/BUILDING.md, "The sanitizer build without line tables"). With them
  # (CTOPT_SANITIZE_LINE_TABLES=1) ccache must not hash the build folder into the key, or no other
  # checkout would reuse the objects.
  CC=clang CXX=clang++ CCACHE_NOHASHDIR=1 cmake -S . -B build/sanitize -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_CXX_FLAGS_RELEASE="$sanitize_flags" -DCTOPT_TEST_COMPILE_OPTIONS=-O0 \
    -DCTOPT_LONG_TEST_COMPILE_OPTIONS=-O1 \
    -DCTOPT_SANITIZE=ON -DCTOPT_BUILD_FUZZERS=ON -DCTOPT_BUILD_TESTS=ON -DCTOPT_BUILD_BENCH=OFF \
    -DCTOPT_BUILD_EXAMPLES=OFF -DCTOPT_TEST_PER_EXECUTABLE=ON \
    "${ctopt_cmake_args[@]}" >/dev/null
}
sanitize_build() { CCACHE_NOHASHDIR=1 cmake --build build/sanitize -j "$jobs"; }
sanitize_tests() {
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build/sanitize --output-on-failure -j "$jobs"
}

if ((!quick)); then
  phase "api-docs (Doxygen; fails on an undocumented public entity)" bash scripts/api-docs.sh
fi
phase "release: configure" release_configure
phase "release: build" cmake --build build/release -j "$jobs"
release_tests() {
  # The real recordings of docs/IMU.md ("Real recordings") where this machine has them: the CTest
  # imu.real_recordings then checks issue 23's accuracy bounds on them (skipped without the data).
  if [[ -z ${CTOPT_IMU_REAL_DIR:-} ]]; then
    for d in ../shared/imu-real /work/shared/imu-real; do
      if compgen -G "$d/*.truth.csv" >/dev/null; then export CTOPT_IMU_REAL_DIR=$(cd "$d" && pwd); break; fi
    done
  fi
  ctest --test-dir build/release --output-on-failure -j "$jobs"
}
phase "release: tests" release_tests
if ((quick)); then
  report
  exit 0
fi
phase "bench: bench/run --quick on the Release build" \
  bench/run --quick --no-install --build-dir build/release --out build/release/bench-quick
phase "consumer: installed package, CHOLMOD and Eigen-only" bash scripts/consumer-check.sh build/release
phase "sanitize: configure (clang, address, undefined, fuzzer-no-link)" sanitize_configure
phase "sanitize: build" sanitize_build
phase "sanitize: tests" sanitize_tests
fuzz_seconds=${CTOPT_FUZZ_SECONDS:-30}
if [[ $fuzz_seconds != 0 ]]; then
  phase "fuzz: every libFuzzer target for ${fuzz_seconds} s" \
    bash scripts/fuzz.sh --build-dir build/sanitize "$fuzz_seconds"
fi
report

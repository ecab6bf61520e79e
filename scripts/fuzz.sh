#!/usr/bin/env bash
# Runs every libFuzzer target (tests/fuzz) for SECONDS each (default 60) under ASan/UBSan.
# Usage: scripts/fuzz.sh [--build-dir DIR] [SECONDS] [TARGET...]   (targets without the fuzz_ prefix;
# default: all)
#
# Without --build-dir it configures and builds with clang in build/fuzz (CTOPT_BUILD_FUZZERS=ON, every
# library instrumented for coverage and built with ASan/UBSan). --build-dir DIR uses an existing
# build of that kind instead (configured with clang, CTOPT_SANITIZE=ON and CTOPT_BUILD_FUZZERS=ON, as
# scripts/test.sh's sanitizer build build/sanitize is) and only builds the fuzz targets in it.
# Each run is seeded with tests/fuzz/corpus/<target>/ (copied into DIR/corpus/<target>/, which keeps
# what the fuzzer finds between runs); the command-line targets get a dictionary of the command's
# flags taken from its --help; crash, timeout and leak files go to DIR/artifacts/. Exits 1 if any
# target found something, naming the file; once the bug is fixed, copy that file to
# tests/fuzz/regressions/<target>/, where every test build replays it (ctest -R fuzz_replay).
# The CI (scripts/test.sh) runs this with 30 s on its sanitizer build.
set -euo pipefail
cd "$(dirname "$0")/.."
build=build/fuzz
configure=1
if [[ ${1:-} == --build-dir ]]; then
  if [[ $# -lt 2 || -z $2 ]]; then
    echo "fuzz.sh: --build-dir needs a folder" >&2
    exit 2
  fi
  build=$2
  configure=0
  shift 2
  if ! grep -q '^CTOPT_BUILD_FUZZERS:BOOL=ON$' "$build/CMakeCache.txt" 2>/dev/null; then
    echo "fuzz.sh: --build-dir '$build': expected a configured build with CTOPT_BUILD_FUZZERS=ON (clang, CTOPT_SANITIZE=ON)" >&2
    exit 2
  fi
fi
seconds=${1:-60}
if ! [[ $seconds =~ ^[0-9]+$ ]] || ((seconds < 1)); then
  echo "fuzz.sh: SECONDS '$seconds': expected a whole number of seconds >= 1" >&2
  exit 2
fi
shift || true
all=(json spline_file imu_csv readings_file times cli_eval cli_attitude cli_imu)
targets=("$@")
((${#targets[@]})) || targets=("${all[@]}")
for t in "${targets[@]}"; do
  if [[ ! " ${all[*]} " =~ " $t " ]]; then
    echo "fuzz.sh: unknown target '$t', expected one of: ${all[*]}" >&2
    exit 2
  fi
done
for tool in clang clang++; do
  if ! command -v "$tool" >/dev/null; then
    echo "fuzz.sh: $tool not found: run scripts/install-deps.sh (Debian's clang and libclang-rt-14-dev)" >&2
    exit 1
  fi
done
jobs=$(nproc 2>/dev/null || echo 2)
# ccache and lld as in the README commands (scripts/build-env.sh). Line tables only (enough for the
# sanitizers' stack traces, cheaper to compile than -g); ccache then must not hash the build directory
# into the key, or no other checkout would reuse the objects.
source scripts/build-env.sh
export CCACHE_NOHASHDIR=1
if ((configure)); then
  CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O2 -gline-tables-only" \
    -DCTOPT_SANITIZE=ON -DCTOPT_BUILD_FUZZERS=ON -DCTOPT_BUILD_TESTS=OFF -DCTOPT_BUILD_BENCH=OFF \
    -DCTOPT_BUILD_EXAMPLES=OFF "${ctopt_cmake_args[@]}" >/dev/null
fi
cmake --build "$build" -j "$jobs" --target "${targets[@]/#/fuzz_}" ctopt_cli
mkdir -p "$build/artifacts" "$build/dict"
build_abs=$(cd "$build" && pwd)
# One target: its dictionary (command-line targets), then libFuzzer for $seconds; the exit status says
# whether it found something. Up to $jobs targets run at once, each on one core.
run_target() {
  # Absolute paths: the command-line targets work in a sandbox directory of their own.
  local t=$1 corpus=$build_abs/corpus/$1 dict=()
  mkdir -p "$corpus"
  cp -n tests/fuzz/corpus/$t/* "$corpus"/ 2>/dev/null || true
  [ -d tests/fuzz/regressions/$t ] && cp -n tests/fuzz/regressions/$t/* "$corpus"/ 2>/dev/null || true
  if [[ $t == cli_* ]]; then
    # Every flag of the command's help (and its subcommands'), some values, the argument separator.
    local command=${t#cli_}
    {
      echo '"\x0a"'
      for sub in "" merge plot approximation; do
        [[ $command != attitude && -n $sub ]] && continue
        "$build/app/ctopt" "$command" $sub --help 2>/dev/null | grep -oE -- '--[a-z][a-z-]*' || true
      done | sort -u | sed 's/.*/"&"/'
      printf '"%s"\n' spline.json times.txt imu.csv out.json out.csv default fig5 fig16 merge plot approximation \
        gyro,sun,tam sun,tam spl4 spl6,MEKF splVan batch madgwick huber cauchy value,omega_body nan inf -1 0 1e308
    } >"$build/dict/$t.dict"
    dict=(-dict="$build_abs/dict/$t.dict")
  fi
  local rc=0
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$build/tests/fuzz/fuzz_$t" "$corpus" "${dict[@]}" -max_total_time="$seconds" -max_len=4096 -timeout=10 \
    -rss_limit_mb=2048 -artifact_prefix="$build_abs/artifacts/${t}-" -print_final_stats=1 >"$build/$t.log" 2>&1 || rc=$?
  echo $rc >"$build/$t.rc"
}

echo "fuzz.sh: ${#targets[@]} targets for ${seconds} s each, $jobs at a time (logs in $build/<target>.log)"
for t in "${targets[@]}"; do
  rm -f "$build/$t.rc"
  while (($(jobs -rp | wc -l) >= jobs)); do wait -n || true; done
  run_target "$t" &
done
wait
failed=0
for t in "${targets[@]}"; do
  if [[ $(cat "$build/$t.rc" 2>/dev/null) == 0 ]]; then
    echo "fuzz_$t: no failure in ${seconds} s, $(grep -E '^stat::number_of_executed_units' "$build/$t.log" | awk '{print $2}') inputs"
  else
    echo "fuzz_$t: FOUND a failure, see $build/$t.log and $build/artifacts/${t}-*" >&2
    tail -40 "$build/$t.log" >&2
    failed=1
  fi
done
exit $failed

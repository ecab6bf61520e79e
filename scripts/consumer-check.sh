#!/usr/bin/env bash
# Checks that ctopt works as an installed package in someone else's CMake project (tests/consumer/):
#   1. the CHOLMOD build: `cmake --install` of an existing build directory (default build/release) into
#      a prefix in build/consumer-check/ (emptied first), then tests/consumer configured against it
#      with find_package(ctopt CONFIG), built and run;
#   2. the Eigen-only build: ctopt configured with -DCTOPT_WITH_CHOLMOD=OFF (libraries only:
#      CTOPT_BUILD_PROBLEMS/TESTS/BENCH=OFF) in build/eigen-only, installed into a second prefix, and
#      the same consumer built and run against it; its executable must not link libcholmod.
# Usage: scripts/consumer-check.sh [CTOPT_BUILD_DIR]. Exits non-zero on the first failure.
# Called by scripts/test.sh after the Release tests; needs what scripts/install-deps.sh installs.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
jobs=$(nproc 2>/dev/null || echo 2)
# The README commands' build environment (Ninja, ccache with paths relative to the checkout, lld, and
# g++'s flags): the Eigen-only libraries then reuse the Release build's objects.
source scripts/build-env.sh
ctopt_use_ninja build/eigen-only
# A fixed folder inside the checkout, emptied first: the consumer's compilations then have the same
# (relative) paths in every run and clone, so that ccache reuses them.
work=$PWD/build/consumer-check
rm -rf "$work"
mkdir -p "$work"

run_consumer() {  # $1 = install prefix, $2 = label, $3 = "cholmod" or "eigen"
  local prefix=$1 label=$2 backend=$3
  echo "-- consumer against the $label install ($prefix)"
  cmake -S tests/consumer -B "$work/consumer-$backend" -DCMAKE_BUILD_TYPE=Release \
        -DCMAKE_PREFIX_PATH="$prefix" "${ctopt_cmake_args[@]}" | grep -E "ctopt|Error" || true
  cmake --build "$work/consumer-$backend" -j "$jobs" >/dev/null
  "$work/consumer-$backend/consumer"
  # ldd's whole output first, then the match: `ldd … | grep -q` under pipefail fails at random when
  # grep exits on the first match and ldd, still writing, dies of SIGPIPE (seen in CI on a busy host).
  local libraries
  libraries=$(ldd "$work/consumer-$backend/consumer")
  if [[ $backend == eigen && $libraries == *libcholmod* ]]; then
    echo "FAIL: the Eigen-only consumer links libcholmod:" >&2
    grep libcholmod <<<"$libraries" >&2
    exit 1
  fi
  if [[ $backend == cholmod && $libraries != *libcholmod* ]]; then
    echo "FAIL: the CHOLMOD consumer does not link libcholmod; ldd printed:" >&2
    echo "$libraries" >&2
    exit 1
  fi
}

if [[ ! -f $build/CMakeCache.txt ]]; then
  echo "consumer-check: $build is not a configured ctopt build directory (run scripts/test.sh or cmake first)" >&2
  exit 2
fi
echo "== Installed-package check: CHOLMOD build ($build) =="
cmake --install "$build" --prefix "$work/prefix-cholmod" >/dev/null
run_consumer "$work/prefix-cholmod" "CHOLMOD" cholmod

echo "== Installed-package check: Eigen-only build (build/eigen-only) =="
cmake -S . -B build/eigen-only -DCMAKE_BUILD_TYPE=Release -DCTOPT_WITH_CHOLMOD=OFF -DCTOPT_BUILD_PROBLEMS=OFF \
      -DCTOPT_BUILD_TESTS=OFF -DCTOPT_BUILD_BENCH=OFF -DCTOPT_BUILD_EXAMPLES=OFF -DCTOPT_WERROR=ON \
      "${ctopt_gcc_cmake_args[@]}" "${ctopt_cmake_args[@]}" >/dev/null
cmake --build build/eigen-only -j "$jobs" >/dev/null
cmake --install build/eigen-only --prefix "$work/prefix-eigen" >/dev/null
run_consumer "$work/prefix-eigen" "Eigen-only" eigen
echo "consumer-check: both installed packages build and run the consumer"

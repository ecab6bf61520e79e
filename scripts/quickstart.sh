#!/usr/bin/env bash
# README command 1: install what is missing, build ctopt (Release) and run the main job: the paper's
# default spacecraft experiment (spl2, spl4, spl6, splVan, MEKF from a prior 120 deg off) on 5 seeds,
# in parallel.
# Arguments, if any, replace the experiment's flags: bash scripts/quickstart.sh --preset sun-tam --seeds 3
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc 2>/dev/null || echo 2)
source scripts/build-env.sh
ctopt_use_ninja build/release
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DCTOPT_BUILD_TESTS=OFF -DCTOPT_BUILD_BENCH=OFF \
  "${ctopt_cmake_args[@]}" >/dev/null
cmake --build build/release --target ctopt_cli -j "$jobs"
echo
if (($#)); then
  ./build/release/app/ctopt attitude "$@"
else
  echo "Spacecraft attitude estimation (seed paper, Section IV): 5 simulated 0.2 h runs with gyro, sun"
  echo "sensor and magnetometer; B-spline estimators of orders 2, 4, 6, Vandersteen's linear spline (splVan)"
  echo "and a multiplicative EKF (MEKF) start from a prior 120 deg off."
  echo "MADE(100 s) = mean angle between estimated and true attitude over the last 100 s, in degrees."
  echo
  ./build/release/app/ctopt attitude --preset default --seeds 5 --threads "$jobs"
fi

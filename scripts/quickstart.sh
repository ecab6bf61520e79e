#!/usr/bin/env bash
# README command 1: install what is missing, build ctopt (Release) and run the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DCTOPT_BUILD_TESTS=OFF -DCTOPT_BUILD_BENCH=OFF >/dev/null
cmake --build build/release --target ctopt_cli -j "$jobs"
echo
./build/release/app/ctopt demo "$@"

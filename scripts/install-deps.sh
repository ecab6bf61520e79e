#!/usr/bin/env bash
# Installs, with apt-get, every Debian package ctopt needs to build and test.
# Does nothing when all are present, so it is cheap to call before every build.
#
#   bash scripts/install-deps.sh           # build and test dependencies
#   bash scripts/install-deps.sh --bench   # also what bench/run needs: Ceres (ceres_bench) and perf
set -euo pipefail

bench=0
for arg in "$@"; do
  case "$arg" in
    --bench) bench=1 ;;
    -h|--help) echo "usage: bash scripts/install-deps.sh [--bench]  (--bench: also libceres-dev and linux-perf)"; exit 0 ;;
    *) echo "install-deps: unknown argument '$arg', expected --bench or --help" >&2; exit 2 ;;
  esac
done

packages=(
  g++ cmake make ninja-build pkg-config
  ccache               # compiler cache: the test command's builds share the library objects
  libeigen3-dev        # Eigen
  libsuitesparse-dev   # CHOLMOD
  libboost-dev         # Boost.Hana (header-only)
  libcli11-dev         # CLI11, the ctopt program's option parser (header-only)
  libgtest-dev googletest
  libbenchmark-dev
  python3-matplotlib   # ctopt attitude plot (scripts/plot_results.py)
  doxygen              # API reference and its documentation check (scripts/api-docs.sh)
  clang libclang-rt-14-dev  # libFuzzer and clang's sanitizer runtimes (scripts/fuzz.sh, tests/fuzz)
  lld                  # LLVM's linker, for both builds (scripts/build-env.sh: faster links than GNU ld)
  # The Python package ctopt (python/, docs/PYTHON.md; CMake option CTOPT_BUILD_PYTHON): the module's
  # headers, numpy, pybind11 and the pytest suite; venv, setuptools and wheel for
  # `pip install --no-build-isolation ./python` in a virtual environment.
  python3-dev python3-numpy pybind11-dev python3-pytest
  python3-venv python3-setuptools python3-wheel
)

if ((bench)); then
  packages+=(
    libceres-dev       # Ceres Solver 2.1, the peer of bench/ceres_bench
    linux-perf         # perf record / perf stat for profiling the benchmarks
  )
fi

missing=()
for p in "${packages[@]}"; do
  # The status as a whole, not piped into grep -q (under pipefail that can fail at random on SIGPIPE).
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  if [[ $status != *"install ok installed"* ]]; then
    missing+=("$p")
  fi
done

if ((${#missing[@]})); then
  echo "install-deps: installing ${missing[*]}"
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "install-deps: all packages present"
fi

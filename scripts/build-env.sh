# Sourced by scripts/quickstart.sh and scripts/test.sh: the build environment both README commands
# share, so that the second reuses what the first compiled; also by the scripts test.sh calls that
# configure builds of their own (scripts/consumer-check.sh, scripts/fuzz.sh).
#   - every build with Ninja (Debian's ninja-build; CMAKE_GENERATOR is read by every cmake -S -B here
#     and in the helper scripts);
#   - ccache as the compiler launcher when it is installed, with paths relative to the checkout so
#     that another clone hits the same cache entries, in depend mode (no preprocessor run on a miss);
#   - LLVM's linker lld (Debian's lld) for every executable and library when it is installed: it links
#     the test executables about twice as fast as GNU ld (docs/BUILDING.md, "Linking with lld");
#   - ctopt_cmake_args holds the cmake arguments of both, for every configure of the two commands;
#   - ctopt_gcc_cmake_args: for builds with g++ (the default c++, or $CXX), CMAKE_CXX_FLAGS with the
#     user's CXXFLAGS and g++ collecting its garbage less often (--param ggc-min-expand /
#     ggc-min-heapsize): about 4 % less compile time for about 20 % more memory per compile, 1.4 GB
#     for the heaviest objects at -O3 (docs/BUILDING.md, "g++'s garbage collector"); empty for another
#     compiler, whose option parser would reject them. Builds that are to share objects in ccache
#     must all pass it, or none;
#   - ctopt_use_ninja DIR...: a build folder configured earlier with another generator (Make, before
#     these scripts used Ninja) cannot be reconfigured with Ninja, so its CMake cache is removed (the
#     objects are still in ccache).
export CMAKE_GENERATOR=Ninja
ctopt_cmake_args=()
if command -v ccache >/dev/null; then
  export CCACHE_BASEDIR="$PWD"
  # Depend mode: on a miss ccache takes the headers from the compiler's own -MD file (CMake's Ninja
  # generator asks for one on every compile) instead of running the preprocessor first, which cost
  # about 0.3 s per object on a cold build (docs/BUILDING.md, "ccache without the preprocessor").
  # Hits are direct-mode hits as before, and entries written without it are still found.
  export CCACHE_DEPEND=1
  ctopt_cmake_args+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
if command -v ld.lld >/dev/null; then
  ctopt_cmake_args+=(-DCMAKE_EXE_LINKER_FLAGS=-fuse-ld=lld -DCMAKE_SHARED_LINKER_FLAGS=-fuse-ld=lld
                     -DCMAKE_MODULE_LINKER_FLAGS=-fuse-ld=lld)
fi
ctopt_gcc_cmake_args=()
if "${CXX:-c++}" --version 2>/dev/null | head -n 1 | grep -Eq '^(c|g)\+\+'; then
  ctopt_gcc_cmake_args=(-DCMAKE_CXX_FLAGS="${CXXFLAGS:+$CXXFLAGS }--param=ggc-min-expand=400 --param=ggc-min-heapsize=1048576")
fi
ctopt_use_ninja() {
  local dir
  for dir in "$@"; do
    if [[ -f $dir/CMakeCache.txt ]] && ! grep -q '^CMAKE_GENERATOR:INTERNAL=Ninja$' "$dir/CMakeCache.txt"; then
      echo "$(basename "$0"): $dir was configured with another generator; removing its CMake cache"
      rm -rf "$dir/CMakeCache.txt" "$dir/CMakeFiles"
    fi
  done
}

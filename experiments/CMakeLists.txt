# Experiment harnesses: layers above the problem modules that run a problem many times (seeds,
# sweeps, presets) and write results; nothing in lib/ or problems/ depends on them.
add_compile_options(${CTOPT_NUMERIC_COVERAGE_OPTIONS})  # fuzzer builds: no trace-cmp here (CMakeLists.txt)
add_subdirectory(spacecraft)

# Benchmarks of ctopt::spacecraft (add_executable + benchmark::benchmark_main).
# spacecraft_bench: Fig. 13 of the seed paper (time per LM iteration over knot spacing per order,
# dynamics model, sun + TAM, 720 readings), the scaling of the gyro-based problem to 24 h at 1 and
# 10 Hz (time per iteration, build time, peak RSS and a memory breakdown; one size per process for
# the RSS, see bench/run) and 1 vs 2 threads with a bit-identity check. Support code in spacecraft/.
add_executable(spacecraft_bench
  ${CMAKE_CURRENT_SOURCE_DIR}/spacecraft_fig13_bench.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/spacecraft_scaling_bench.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/spacecraft_threads_bench.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/spacecraft/fixed_iteration_solve.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/spacecraft/problem_storage.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/spacecraft/process_memory.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/spacecraft/solve_counters.cc)
# problem_storage.cc builds the solver's internal structures (lib/solver/src) to measure them.
target_include_directories(spacecraft_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/lib/solver/src)
target_link_libraries(spacecraft_bench PRIVATE ctopt::spacecraft_experiments benchmark::benchmark_main)

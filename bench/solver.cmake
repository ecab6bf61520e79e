# Benchmarks of ctopt::solver (add_executable + benchmark::benchmark_main).
add_executable(solver_bench ${CMAKE_CURRENT_SOURCE_DIR}/solver_bench.cc)
target_link_libraries(solver_bench PRIVATE ctopt::solver benchmark::benchmark_main)

# Benchmarks of ctopt::solver (add_executable + benchmark::benchmark_main).
add_executable(solver_bench ${CMAKE_CURRENT_SOURCE_DIR}/solver_bench.cc
                            ${CMAKE_CURRENT_SOURCE_DIR}/band_factorization_bench.cc)
target_link_libraries(solver_bench PRIVATE ctopt::solver Eigen3::Eigen benchmark::benchmark_main)

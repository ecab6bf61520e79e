# Benchmarks of ctopt::expr (add_executable + benchmark::benchmark_main).
# expr_bench: Eq. (44) bearing and Eq. (47) gyro residuals, expression vs hand-fused, orders 2/4/6/8.
add_executable(expr_bench ${CMAKE_CURRENT_SOURCE_DIR}/expr_bench.cc)
target_link_libraries(expr_bench PRIVATE ctopt::expr benchmark::benchmark_main)

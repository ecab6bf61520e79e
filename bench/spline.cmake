# Benchmarks of ctopt::spline (add_executable + benchmark::benchmark_main).
# spline_bench: S3 value, ω/α Jacobians (Eq. 41/42 vs SegmentKernel) and d³q/dt³ Jacobians, O = 2 … 16.
add_executable(spline_bench ${CMAKE_CURRENT_SOURCE_DIR}/spline_bench.cc)
target_link_libraries(spline_bench PRIVATE ctopt::spline benchmark::benchmark_main)

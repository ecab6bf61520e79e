# Benchmarks of ctopt::spline (add_executable + benchmark::benchmark_main).

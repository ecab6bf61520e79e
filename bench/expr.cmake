# Benchmarks of ctopt::expr (add_executable + benchmark::benchmark_main).

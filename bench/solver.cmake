# Benchmarks of ctopt::solver (add_executable + benchmark::benchmark_main).

find_package(benchmark REQUIRED)
# Benchmarks are added per module by later issues (bench/<module>_*.cc).

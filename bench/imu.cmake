# Benchmarks of ctopt::imu (add_executable + benchmark::benchmark_main).
# imu_bench: estimate_orientation with the defaults on synthetic recordings of 3 min at 100 Hz and
# 1 h at 200 Hz (the run-time requirement of docs/IMU.md), with the orientation error as counters.
add_executable(imu_bench ${CMAKE_CURRENT_SOURCE_DIR}/imu_bench.cc)
target_link_libraries(imu_bench PRIVATE ctopt::imu benchmark::benchmark_main)

find_package(benchmark REQUIRED)
# One file per module; each adds its benchmark executables.
include(${CMAKE_CURRENT_SOURCE_DIR}/spline.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/solver.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/expr.cmake)
if(TARGET ctopt_imu)  # CTOPT_BUILD_PROBLEMS
  include(${CMAKE_CURRENT_SOURCE_DIR}/imu.cmake)
endif()
if(TARGET ctopt_spacecraft)  # CTOPT_BUILD_PROBLEMS
  # spacecraft_bench: Fig. 13, scaling to 24 h, threads; ceres_bench: the Ceres side-by-side (optional).
  include(${CMAKE_CURRENT_SOURCE_DIR}/spacecraft.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/ceres.cmake)
endif()

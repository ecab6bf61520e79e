find_package(benchmark REQUIRED)
# One file per module; each adds its benchmark executables.
include(${CMAKE_CURRENT_SOURCE_DIR}/spline.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/solver.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/expr.cmake)
if(TARGET ctopt_imu)  # CTOPT_BUILD_PROBLEMS
  include(${CMAKE_CURRENT_SOURCE_DIR}/imu.cmake)
endif()

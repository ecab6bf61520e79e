# examples/ — three short programs showing how to use ctopt from your own code. Each one links only
# the umbrella target ctopt::ctopt and includes only <ctopt/...> headers, exactly as a project
# outside this repository would after find_package(ctopt CONFIG REQUIRED) (docs/GUIDE.md).
#
#   fit_quaternion_spline   fit an S3 spline to noisy orientation samples, query attitude and ω_b
#   custom_residual         a new residual (star tracker with an unknown mounting rotation, plus a
#                           gyro with a constant bias) written as an expression, solved
#   position_and_attitude   an R³ position spline and an S3 attitude spline in one problem: GPS
#                           fixes, accelerometer a = C(q)(p̈ − g) and gyro readings
#
# Every program prints its inputs, its results and a check against the simulated truth, and exits
# with a non-zero status if the check fails; each is a CTest test (ctest -R example).
#
# This file works in two ways: from the top-level CMakeLists.txt (option CTOPT_BUILD_EXAMPLES), where
# ctopt::ctopt is the in-tree umbrella target, and as a project of its own against an installed
# ctopt (cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<install prefix>).
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.20)
  project(ctopt_examples LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  find_package(ctopt CONFIG REQUIRED)
  enable_testing()
endif()

foreach(example IN ITEMS fit_quaternion_spline custom_residual position_and_attitude)
  add_executable(example_${example} ${example}.cc)
  target_link_libraries(example_${example} PRIVATE ctopt::ctopt)
  add_test(NAME example.${example} COMMAND example_${example})
  set_tests_properties(example.${example} PROPERTIES LABELS example TIMEOUT 120)
endforeach()

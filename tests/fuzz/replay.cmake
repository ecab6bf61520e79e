# The fuzz targets as ordinary test programs (included from tests/CMakeLists.txt, any compiler):
# each target's LLVMFuzzerTestOneInput linked with replay_main.cc and run by CTest on its seed
# corpus (corpus/<name>/) and on every input a fuzzing run once broke it with (regressions/<name>/:
# a crash file from scripts/fuzz.sh is copied there when the bug is fixed, and stays a test).
# In a build with the libFuzzer targets (CTOPT_BUILD_FUZZERS, tests/fuzz/CMakeLists.txt) the target
# itself replays: `fuzz_<name> -runs=0 DIR...` runs every input of the folders once and stops, under
# the same sanitizers, so the build compiles no second copy of the target.
if(NOT CTOPT_BUILD_FUZZERS)
  # replay_main.cc includes only the standard library: compiled once for all of them.
  add_library(ctopt_fuzz_replay_main OBJECT ${CMAKE_CURRENT_LIST_DIR}/replay_main.cc)
endif()
function(ctopt_add_fuzz_replay name source)
  set(dirs ${CMAKE_CURRENT_LIST_DIR}/corpus/${name})
  if(EXISTS ${CMAKE_CURRENT_LIST_DIR}/regressions/${name})
    list(APPEND dirs ${CMAKE_CURRENT_LIST_DIR}/regressions/${name})
  endif()
  if(CTOPT_BUILD_FUZZERS)
    add_test(NAME fuzz_replay.${name} COMMAND fuzz_${name} -runs=0 ${dirs})
    return()
  endif()
  set(exe fuzz_replay_${name})
  add_executable(${exe} $<TARGET_OBJECTS:ctopt_fuzz_replay_main> ${CMAKE_CURRENT_LIST_DIR}/${source})
  target_link_libraries(${exe} PRIVATE ${ARGN})
  target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_LIST_DIR})
  add_test(NAME fuzz_replay.${name} COMMAND ${exe} ${dirs})
endfunction()
ctopt_add_fuzz_replay(json json_fuzz.cc ctopt::core)
ctopt_add_fuzz_replay(spline_file spline_file_fuzz.cc ctopt::spline)
if(CTOPT_BUILD_PROBLEMS)
  ctopt_add_fuzz_replay(imu_csv imu_csv_fuzz.cc ctopt::imu)
  ctopt_add_fuzz_replay(readings_file readings_file_fuzz.cc ctopt::spacecraft)
  ctopt_add_fuzz_replay(times times_fuzz.cc ctopt_app_commands)
  ctopt_add_fuzz_replay(cli_eval cli_eval_fuzz.cc ctopt_app_commands)
  ctopt_add_fuzz_replay(cli_attitude cli_attitude_fuzz.cc ctopt_app_commands)
  ctopt_add_fuzz_replay(cli_imu cli_imu_fuzz.cc ctopt_app_commands)
endif()

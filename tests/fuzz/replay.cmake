# The fuzz targets as ordinary test programs (included from tests/CMakeLists.txt, any compiler):
# each target's LLVMFuzzerTestOneInput linked with replay_main.cc and run by CTest on its seed
# corpus (corpus/<name>/) and on every input a fuzzing run once broke it with (regressions/<name>/:
# a crash file from scripts/fuzz.sh is copied there when the bug is fixed, and stays a test).
function(ctopt_add_fuzz_replay name source)
  set(exe fuzz_replay_${name})
  add_executable(${exe} ${CMAKE_CURRENT_LIST_DIR}/replay_main.cc ${CMAKE_CURRENT_LIST_DIR}/${source})
  target_link_libraries(${exe} PRIVATE ${ARGN})
  target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_LIST_DIR})
  set(dirs ${CMAKE_CURRENT_LIST_DIR}/corpus/${name})
  if(EXISTS ${CMAKE_CURRENT_LIST_DIR}/regressions/${name})
    list(APPEND dirs ${CMAKE_CURRENT_LIST_DIR}/regressions/${name})
  endif()
  add_test(NAME fuzz_replay.${name} COMMAND ${exe} ${dirs})
endfunction()
ctopt_add_fuzz_replay(json json_fuzz.cc ctopt::core)
ctopt_add_fuzz_replay(spline_file spline_file_fuzz.cc ctopt::spline)
if(CTOPT_BUILD_PROBLEMS)
  ctopt_add_fuzz_replay(imu_csv imu_csv_fuzz.cc ctopt::imu)
  ctopt_add_fuzz_replay(times times_fuzz.cc ctopt_app_commands)
  ctopt_add_fuzz_replay(cli_eval cli_eval_fuzz.cc ctopt_app_commands)
  ctopt_add_fuzz_replay(cli_attitude cli_attitude_fuzz.cc ctopt_app_commands)
  ctopt_add_fuzz_replay(cli_imu cli_imu_fuzz.cc ctopt_app_commands)
endif()

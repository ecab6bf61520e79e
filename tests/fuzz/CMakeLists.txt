# libFuzzer targets for every parser (issue 13): built only with -DCTOPT_BUILD_FUZZERS=ON and clang
# (scripts/fuzz.sh configures such a build in build/fuzz; the top-level CMakeLists.txt then adds
# -fsanitize=fuzzer-no-link to every library, so the fuzzer sees coverage inside them).
# Each target asserts what must hold for its parser: an input either parses and round-trips through
# the matching writer, or throws the documented ctopt::ParseError naming the source and position;
# a command line exits 0, 1 or 2 with a message. Any other exception, a crash, a hang or a
# sanitizer report is a finding. Seed corpora live in corpus/<target>/ (target name without fuzz_).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "CTOPT_BUILD_FUZZERS needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
function(ctopt_add_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_link_libraries(${name} PRIVATE ${F_DEPS})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()
ctopt_add_fuzzer(fuzz_json SOURCES json_fuzz.cc DEPS ctopt::core)
ctopt_add_fuzzer(fuzz_spline_file SOURCES spline_file_fuzz.cc DEPS ctopt::spline)
if(CTOPT_BUILD_PROBLEMS)
  ctopt_add_fuzzer(fuzz_imu_csv SOURCES imu_csv_fuzz.cc DEPS ctopt::imu)
  ctopt_add_fuzzer(fuzz_readings_file SOURCES readings_file_fuzz.cc DEPS ctopt::spacecraft)
  # The times file and the command lines live in the ctopt program's internal library (app/).
  ctopt_add_fuzzer(fuzz_times SOURCES times_fuzz.cc DEPS ctopt_app_commands)
  ctopt_add_fuzzer(fuzz_cli_eval SOURCES cli_eval_fuzz.cc DEPS ctopt_app_commands)
  ctopt_add_fuzzer(fuzz_cli_attitude SOURCES cli_attitude_fuzz.cc DEPS ctopt_app_commands)
  ctopt_add_fuzzer(fuzz_cli_imu SOURCES cli_imu_fuzz.cc DEPS ctopt_app_commands)
endif()

# libFuzzer targets for every parser (issue 13, work in progress): built only with
# -DCTOPT_BUILD_FUZZERS=ON and clang (scripts/fuzz.sh configures such a build in build/fuzz).
# Each target asserts what must hold for its parser: an input either parses and round-trips through
# the matching writer, or throws the documented ctopt::ParseError; any other exception, a crash, a
# hang or a sanitizer report is a finding. Seed corpora live in corpus/<target>/.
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
# The parsers' own sources are compiled into their targets instead of linking ctopt::spline /
# ctopt::imu: clang 14 cannot compile lib/spline's explicit instantiations (it instantiates the
# S3-only members of LieSpline<SO3, O>, whose `requires` clauses C++20 says to skip), and a parser
# needs none of them.
ctopt_add_fuzzer(fuzz_spline_file SOURCES spline_file_fuzz.cc ${PROJECT_SOURCE_DIR}/lib/spline/src/spline_file.cc
                 ${PROJECT_SOURCE_DIR}/lib/spline/src/knot_sequence.cc
                 DEPS ctopt::lie ctopt::core)
target_include_directories(fuzz_spline_file PRIVATE ${PROJECT_SOURCE_DIR}/lib/spline/include)
ctopt_add_fuzzer(fuzz_imu_csv SOURCES imu_csv_fuzz.cc ${PROJECT_SOURCE_DIR}/problems/imu_orientation/src/csv.cc
                 ${PROJECT_SOURCE_DIR}/problems/imu_orientation/src/recording.cc DEPS ctopt::lie ctopt::core)
target_include_directories(fuzz_imu_csv PRIVATE ${PROJECT_SOURCE_DIR}/problems/imu_orientation/include)

# ctopt_add_module(NAME <name> [SOURCES ...] [DEPS ...])
#   Creates target ctopt_<name> with alias ctopt::<name>. Public headers live in
#   lib/<name>/include/ctopt/<name>/ and install as <ctopt/<name>/...>. Without SOURCES the
#   module is an INTERFACE (header-only) library.
function(ctopt_add_module)
  cmake_parse_arguments(M "" "NAME" "SOURCES;DEPS" ${ARGN})
  set(tgt ctopt_${M_NAME})
  if(M_SOURCES)
    add_library(${tgt} STATIC ${M_SOURCES})
    target_include_directories(${tgt} PUBLIC
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(${tgt} PUBLIC ${M_DEPS})
    set_target_properties(${tgt} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  else()
    add_library(${tgt} INTERFACE)
    target_include_directories(${tgt} INTERFACE
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(${tgt} INTERFACE ${M_DEPS})
  endif()
  if(M_SOURCES)
    target_compile_features(${tgt} PUBLIC cxx_std_20)
  else()
    target_compile_features(${tgt} INTERFACE cxx_std_20)
  endif()
  set_target_properties(${tgt} PROPERTIES EXPORT_NAME ${M_NAME})
  add_library(ctopt::${M_NAME} ALIAS ${tgt})
  install(TARGETS ${tgt} EXPORT ctoptTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# ctopt_add_test(<name> SOURCES ... [DEPS ...] [COST <seconds>])
#   One GoogleTest executable registered with CTest (tests discovered per TEST()). The options in
#   CTOPT_TEST_COMPILE_OPTIONS are added to test executables only (-O1 by default in optimized
#   builds, -O0 in scripts/test.sh's sanitizer build: the tests are template-heavy and run briefly,
#   the libraries they test keep the build type's flags; docs/BUILDING.md).
#   Each GoogleTest test is one CTest test (gtest_discover_tests), or, with CTOPT_TEST_PER_EXECUTABLE,
#   the whole executable is one.
#   COST: about the seconds of the executable's longest test under the sanitizers; every test of the
#   executable gets it as CTest's COST, so that `ctest -j` starts the long ones first in a build
#   folder that has no timings yet (CTest then uses the measured times in Testing/Temporary/).
function(ctopt_add_test name)
  cmake_parse_arguments(T "" "COST" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  # CTOPT_TESTS_RUN_LONG: set by the calling directory (the tests of whole estimators; CMakeLists.txt).
  if(CTOPT_TESTS_RUN_LONG AND CTOPT_LONG_TEST_COMPILE_OPTIONS)
    target_compile_options(${name} PRIVATE ${CTOPT_LONG_TEST_COMPILE_OPTIONS})
  elseif(CTOPT_TEST_COMPILE_OPTIONS)
    target_compile_options(${name} PRIVATE ${CTOPT_TEST_COMPILE_OPTIONS})
  endif()
  target_link_libraries(${name} PRIVATE ${T_DEPS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  if(CTOPT_TEST_PER_EXECUTABLE)
    # One CTest test runs all the executable's tests in one process (CMakeLists.txt says when).
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES TIMEOUT 1800)
    if(T_COST)
      set_tests_properties(${name} PROPERTIES COST ${T_COST})
    endif()
  elseif(T_COST)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 COST ${T_COST})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endfunction()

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

# _ctopt_test_executable_options(<target> <compile_bound> <deps>...): what every test executable
# gets: the test compile options (CTOPT_LONG_TEST_COMPILE_OPTIONS where the calling directory sets
# CTOPT_TESTS_RUN_LONG for the tests of whole estimators, unless <compile_bound> is true;
# CMakeLists.txt), GoogleTest with its main, and tests/ on the include path.
function(_ctopt_test_executable_options target compile_bound)
  if(CTOPT_TESTS_RUN_LONG AND NOT compile_bound AND CTOPT_LONG_TEST_COMPILE_OPTIONS)
    target_compile_options(${target} PRIVATE ${CTOPT_LONG_TEST_COMPILE_OPTIONS})
  elseif(CTOPT_TEST_COMPILE_OPTIONS)
    target_compile_options(${target} PRIVATE ${CTOPT_TEST_COMPILE_OPTIONS})
  endif()
  target_link_libraries(${target} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
endfunction()

# ctopt_add_test(<name> SOURCES ... [DEPS ...] [COST <seconds>] [COMPILE_BOUND])
#   One GoogleTest executable registered with CTest (tests discovered per TEST()). The options in
#   CTOPT_TEST_COMPILE_OPTIONS are added to test executables only (-Og by default in optimized
#   builds, -O0 in scripts/test.sh's sanitizer build: the tests are template-heavy and run briefly,
#   the libraries they test keep the build type's flags; docs/BUILDING.md), those in
#   CTOPT_LONG_TEST_COMPILE_OPTIONS instead in the directories of whole estimators
#   (CTOPT_TESTS_RUN_LONG).
#   COMPILE_BOUND: the test spends its time compiling, not running (a Jacobian check, or tests of
#   small problems, in an estimator's directory): CTOPT_TEST_COMPILE_OPTIONS even where
#   CTOPT_TESTS_RUN_LONG is set. For the tests whose run under the sanitizers at -O0 costs less CPU
#   than the -O1 compile it saves (docs/BUILDING.md, "Small problems' tests at the template tests'
#   options").
#   Each GoogleTest test is one CTest test (gtest_discover_tests), or, with CTOPT_TEST_PER_EXECUTABLE,
#   the whole executable is one.
#   COST: about the seconds of the executable's longest test under the sanitizers; every test of the
#   executable gets it as CTest's COST, so that `ctest -j` starts the long ones first in a build
#   folder that has no timings yet (CTest then uses the measured times in Testing/Temporary/).
function(ctopt_add_test name)
  cmake_parse_arguments(T "COMPILE_BOUND" "COST" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  _ctopt_test_executable_options(${name} "${T_COMPILE_BOUND}" ${T_DEPS})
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

# ctopt_add_test_batch(<executable> [DEPS ...] [COMPILE_BOUND]
#                      TEST <name> <source>... [COST <seconds>]
#                      TEST <name> <source>... [COST <seconds>] ...)
#   The tests of several small test files in one GoogleTest executable, compiled four files to a
#   translation unit: most of a small test object's compile time is the headers every test file
#   shares (GoogleTest, Eigen, the problem modules), so files in batches of four compile in about
#   60 % (g++) to 80 % (clang with the sanitizers) of the time they take apart (docs/BUILDING.md,
#   "Small test files in batches").
#   Each TEST is what ctopt_add_test(<name> SOURCES <source>... COST ...) was: its tests keep their
#   names and their COST, and with CTOPT_TEST_PER_EXECUTABLE they are one CTest test named <name>
#   that runs only them (--gtest_filter with the suites of its files, read from their TEST, TEST_F,
#   TEST_P, TYPED_TEST and INSTANTIATE_TYPED_TEST_SUITE_P lines). A last filter,
#   <executable>.unlisted, runs every test that no TEST's filter names, so that a test the parser
#   misses still runs (it runs none when all are listed).
#   The batch sources are generated in the build folder and include the test files by their path
#   relative to the checkout (not CMake's UNITY_BUILD, whose files name the absolute path and so
#   never come from ccache in another clone). Names at namespace scope must be unique across the
#   files of one executable. COMPILE_BOUND as for ctopt_add_test, for the whole executable.
function(ctopt_add_test_batch executable)
  set(compile_bound OFF)
  set(deps "")
  set(names "")
  set(mode "")
  set(current "")
  foreach(arg IN LISTS ARGN)
    if(arg STREQUAL "COMPILE_BOUND")
      set(compile_bound ON)
      set(mode "")
    elseif(arg STREQUAL "DEPS" OR arg STREQUAL "TEST" OR arg STREQUAL "COST")
      set(mode ${arg})
      if(arg STREQUAL "TEST")
        set(current "")
      endif()
    elseif(mode STREQUAL "DEPS")
      list(APPEND deps ${arg})
    elseif(mode STREQUAL "TEST" AND current STREQUAL "")
      set(current ${arg})
      list(APPEND names ${arg})
      set(_sources_${arg} "")
      set(_cost_${arg} "")
      set(mode SOURCES)
    elseif(mode STREQUAL "SOURCES")
      list(APPEND _sources_${current} ${arg})
    elseif(mode STREQUAL "COST")
      set(_cost_${current} ${arg})
    else()
      message(FATAL_ERROR "ctopt_add_test_batch(${executable}): unexpected argument '${arg}', expected "
                          "DEPS <targets>, COMPILE_BOUND, TEST <name> <sources> [COST <seconds>]")
    endif()
  endforeach()
  if(names STREQUAL "")
    message(FATAL_ERROR "ctopt_add_test_batch(${executable}): no TEST given, expected TEST <name> <sources>")
  endif()

  # The batch translation units, four test files each, in the order given.
  file(RELATIVE_PATH rel_dir ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  set(all_sources "")
  foreach(name IN LISTS names)
    list(APPEND all_sources ${_sources_${name}})
  endforeach()
  list(LENGTH all_sources count)
  math(EXPR last "${count} - 1")
  set(batch_sources "")
  foreach(first RANGE 0 ${last} 4)
    list(SUBLIST all_sources ${first} 4 chunk)
    set(content "// Generated by ctopt_add_test_batch (cmake/CtoptHelpers.cmake): test files of ${executable}.\n")
    foreach(source IN LISTS chunk)
      string(APPEND content "#include \"${rel_dir}/${source}\"\n")
    endforeach()
    math(EXPR batch "${first} / 4")
    set(out ${CMAKE_CURRENT_BINARY_DIR}/${executable}_batch_${batch}.cc)
    file(CONFIGURE OUTPUT ${out} CONTENT "${content}")
    list(APPEND batch_sources ${out})
  endforeach()

  add_executable(${executable} ${batch_sources})
  _ctopt_test_executable_options(${executable} ${compile_bound} ${deps})
  # The checkout root for the batches' #include lines, the test folder for the files' own includes.
  target_include_directories(${executable} PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})

  # One filter per TEST: the suites of its files.
  set(all_patterns "")
  foreach(name IN LISTS names)
    set(patterns "")
    foreach(source IN LISTS _sources_${name})
      set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${source})
      # TEST / TEST_F: Suite.Name; TEST_P: Instantiation/Suite.Name/Index; TYPED_TEST: Suite/Index.Name;
      # INSTANTIATE_TYPED_TEST_SUITE_P(Prefix, Suite, ...) of a TYPED_TEST_P suite: Prefix/Suite/Index.Name.
      set(kinds "TEST|TEST_F|TEST_P|TYPED_TEST|INSTANTIATE_TYPED_TEST_SUITE_P")
      file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/${source} lines
           REGEX "^[ \t]*(${kinds})\\([A-Za-z0-9_]+,")
      foreach(line IN LISTS lines)
        string(REGEX REPLACE "^[ \t]*(${kinds})\\(([A-Za-z0-9_]+),[ \t]*([A-Za-z0-9_]*).*$" "\\1;\\2;\\3"
               parts "${line}")
        list(GET parts 0 kind)
        list(GET parts 1 suite)
        if(kind STREQUAL "TEST_P")
          list(APPEND patterns "*/${suite}.*")
        elseif(kind STREQUAL "TYPED_TEST")
          list(APPEND patterns "${suite}/*")
        elseif(kind STREQUAL "INSTANTIATE_TYPED_TEST_SUITE_P")
          list(GET parts 2 typed_suite)
          list(APPEND patterns "${suite}/${typed_suite}/*")
        else()
          list(APPEND patterns "${suite}.*")
        endif()
      endforeach()
    endforeach()
    list(REMOVE_DUPLICATES patterns)
    if(patterns STREQUAL "")
      message(FATAL_ERROR "ctopt_add_test_batch(${executable}): no TEST, TEST_F, TEST_P, TYPED_TEST or "
                          "INSTANTIATE_TYPED_TEST_SUITE_P line in the sources of ${name} (${_sources_${name}})")
    endif()
    list(APPEND all_patterns ${patterns})
    string(JOIN ":" filter ${patterns})
    set(cost_property "")
    if(NOT _cost_${name} STREQUAL "")
      set(cost_property COST ${_cost_${name}})
    endif()
    if(CTOPT_TEST_PER_EXECUTABLE)
      add_test(NAME ${name} COMMAND ${executable} --gtest_filter=${filter})
      set_tests_properties(${name} PROPERTIES TIMEOUT 1800 ${cost_property})
    else()
      gtest_discover_tests(${executable} TEST_FILTER ${filter} DISCOVERY_TIMEOUT 60
                           PROPERTIES TIMEOUT 600 ${cost_property})
    endif()
  endforeach()
  string(JOIN ":" unlisted ${all_patterns})
  if(CTOPT_TEST_PER_EXECUTABLE)
    add_test(NAME ${executable}.unlisted COMMAND ${executable} --gtest_filter=-${unlisted})
    set_tests_properties(${executable}.unlisted PROPERTIES TIMEOUT 1800)
  else()
    gtest_discover_tests(${executable} TEST_FILTER -${unlisted} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endfunction()

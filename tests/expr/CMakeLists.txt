# Tests of ctopt::expr.
# The small test files in one executable, four to a translation unit (ctopt_add_test_batch); the
# typed leaf tests, which instantiate every order of a group (two groups to a file where a group's
# cases are small: they share the headers; docs/BUILDING.md), and the allocation test, which replaces
# operator new, on their own.
ctopt_add_test_batch(expr_tests DEPS ctopt::expr
  TEST expr_nodes_test nodes_test.cc
  TEST expr_residual_test residual_test.cc
  TEST expr_spline_test spline_test.cc
  TEST expr_integral_test integral_test.cc
  TEST expr_shared_test shared_test.cc
  TEST expr_segment_cache_test segment_cache_test.cc
  TEST expr_segment_test segment_test.cc
  TEST expr_parameters_test parameters_test.cc)

# Compile-fail tests: each snippet must be rejected by the compiler with the named static_assert
# message (the control case ok.cc must compile with the same command line).
get_target_property(_expr_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
set(_expr_cf_flags -std=c++20 -fsyntax-only)
foreach(_dir ${PROJECT_SOURCE_DIR}/lib/core/include ${PROJECT_SOURCE_DIR}/lib/lie/include
        ${PROJECT_SOURCE_DIR}/lib/spline/include ${PROJECT_SOURCE_DIR}/lib/solver/include
        ${PROJECT_SOURCE_DIR}/lib/expr/include ${_expr_eigen_inc} ${Boost_INCLUDE_DIRS})
  list(APPEND _expr_cf_flags -I${_dir})
endforeach()
add_test(NAME expr_compile_ok COMMAND ${CMAKE_CXX_COMPILER} ${_expr_cf_flags}
         ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/ok.cc)
# The message is matched in g++'s form ("static assertion failed: MESSAGE") and in clang's
# ("static_assert failed due to requirement '...' "MESSAGE""), so that both the Release build (g++)
# and the sanitizer build (clang) run these tests.
function(expr_compile_fail name message)
  add_test(NAME expr_compile_fail_${name} COMMAND ${CMAKE_CXX_COMPILER} ${_expr_cf_flags}
           ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/${name}.cc)
  set_tests_properties(expr_compile_fail_${name} PROPERTIES
    PASS_REGULAR_EXPRESSION "(static assertion failed: |static_assert failed.*\")${message}")
endfunction()
expr_compile_fail(sum_dimension "ctopt::expr: operands of \\+ must have the same dimensions")
expr_compile_fail(matrix_vector_dimension "ctopt::expr: matrix \\* vector needs matrix columns == vector rows")
expr_compile_fail(cross_dimension "ctopt::expr: cross\\(a, b\\) needs two 3-vectors")
expr_compile_fail(rotate_dimension "ctopt::expr: rotate\\(q, x\\) needs a 3-vector x")
expr_compile_fail(group_plus "ctopt::expr: operator\\+ is not defined for group elements")
expr_compile_fail(vector_times_vector "ctopt::expr: vector \\* vector is ambiguous")
expr_compile_fail(group_spline_derivative_order "ctopt::expr: group-spline derivative<K> supports K = 1 .* 3 \\(K = 0: value\\(t\\)\\)")
expr_compile_fail(omega_needs_rotation "ctopt::expr: angular velocity/acceleration leaves need an S3 or SO3 spline")
ctopt_add_test(expr_spline_leaf_s3_test SOURCES spline_leaf_s3_test.cc DEPS ctopt::expr)
ctopt_add_test(expr_spline_leaf_so3_se3_test SOURCES spline_leaf_so3_se3_test.cc DEPS ctopt::expr)
ctopt_add_test(expr_spline_leaf_r3_s1_test SOURCES spline_leaf_r3_s1_test.cc DEPS ctopt::expr)
ctopt_add_test(expr_allocation_test SOURCES allocation_test.cc DEPS ctopt::expr)

# Tests of ctopt::spline.
# The small test files in one executable, four to a translation unit (ctopt_add_test_batch); the
# typed property and kernel tests, which instantiate every order, on their own, two or three groups
# to a file where one group's cases are small (they share the headers; docs/BUILDING.md).
ctopt_add_test_batch(spline_tests DEPS ctopt::spline
  TEST spline_knot_sequence_test knot_sequence_test.cc
  TEST spline_basis_test basis_test.cc
  TEST spline_association_test association_test.cc
  TEST spline_file_test spline_file_test.cc
  TEST spline_fit_test fit_test.cc
  TEST spline_lie_spline_test lie_spline_test.cc
  TEST spline_order_dispatch_test order_dispatch_test.cc
  TEST spline_segment_cache_test segment_cache_test.cc)
ctopt_add_test(spline_property_s3_test SOURCES lie_spline_property_s3_o2_13_test.cc DEPS ctopt::spline)
ctopt_add_test(spline_property_r3_so3_se3_test SOURCES lie_spline_property_r3_so3_se3_o2_13_test.cc DEPS ctopt::spline)
ctopt_add_test(spline_segment_kernel_s3_test SOURCES segment_kernel_s3_test.cc DEPS ctopt::spline)
ctopt_add_test(spline_segment_kernel_so3_se3_test SOURCES segment_kernel_so3_se3_test.cc DEPS ctopt::spline)
ctopt_add_test(spline_segment_kernel_r3_s1_test SOURCES segment_kernel_r3_s1_test.cc DEPS ctopt::spline)

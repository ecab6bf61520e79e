# Tests of ctopt::spline (one ctopt_add_test per test file).
ctopt_add_test(spline_knot_sequence_test SOURCES knot_sequence_test.cc DEPS ctopt::spline)
ctopt_add_test(spline_basis_test SOURCES basis_test.cc DEPS ctopt::spline)
ctopt_add_test(spline_association_test SOURCES association_test.cc DEPS ctopt::spline)
ctopt_add_test(spline_file_test SOURCES spline_file_test.cc DEPS ctopt::spline)
ctopt_add_test(spline_property_s3_o2_7_test SOURCES lie_spline_property_s3_o2_7_test.cc DEPS ctopt::spline)
ctopt_add_test(spline_property_s3_o8_13_test SOURCES lie_spline_property_s3_o8_13_test.cc DEPS ctopt::spline)
ctopt_add_test(spline_fit_test SOURCES fit_test.cc DEPS ctopt::spline)

# Tests of ctopt::lie.
ctopt_add_test(lie_s3_test SOURCES s3_test.cc DEPS ctopt::lie)
ctopt_add_test(lie_so3_test SOURCES so3_test.cc DEPS ctopt::lie)
ctopt_add_test(lie_se3_test SOURCES se3_test.cc DEPS ctopt::lie)
ctopt_add_test(lie_rn_s1_test SOURCES rn_s1_test.cc DEPS ctopt::lie)
ctopt_add_test(lie_errors_test SOURCES errors_test.cc DEPS ctopt::lie)
# The typed property tests of lie_group_property.hpp, one instantiation per translation unit.
ctopt_add_test(lie_group_property_test
  SOURCES
    property_s3_test.cc
    property_so3_test.cc
    property_se3_test.cc
    property_rn_test.cc
    property_s1_test.cc
  DEPS ctopt::lie)

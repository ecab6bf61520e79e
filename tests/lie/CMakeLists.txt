# Tests of ctopt::lie.
# The groups' own tests in one executable, four files to a translation unit (ctopt_add_test_batch).
ctopt_add_test_batch(lie_tests DEPS ctopt::lie
  TEST lie_s3_test s3_test.cc
  TEST lie_so3_test so3_test.cc
  TEST lie_se3_test se3_test.cc
  TEST lie_errors_test errors_test.cc
  TEST lie_rn_s1_test rn_s1_test.cc
  TEST lie_group_property_test property_s3_test.cc property_so3_test.cc property_se3_test.cc property_rn_test.cc
                               property_s1_test.cc)

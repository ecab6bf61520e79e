// Group-spline leaves of R3 splines at orders 2, 4, 7 (spline_leaf_property.hpp); one group per
// test executable, so that the groups compile in parallel (docs/BUILDING.md).
#include "spline_leaf_property.hpp"

#define CTOPT_LEAF_CASES                                                                                      \
  ::testing::Types<ctopt::test::SplineCase<ctopt::R3, 2>, ctopt::test::SplineCase<ctopt::R3, 4>,              \
                   ctopt::test::SplineCase<ctopt::R3, 7>>
#include "spline_leaf_suite.hpp"

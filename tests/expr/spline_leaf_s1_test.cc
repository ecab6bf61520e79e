// Group-spline leaves of S1 splines at orders 2, 4, 7 (spline_leaf_property.hpp); one group per
// test executable, so that the groups compile in parallel (docs/BUILDING.md).
#include "spline_leaf_property.hpp"

#define CTOPT_LEAF_CASES                                                                                      \
  ::testing::Types<ctopt::test::SplineCase<ctopt::S1, 2>, ctopt::test::SplineCase<ctopt::S1, 4>,              \
                   ctopt::test::SplineCase<ctopt::S1, 7>>
#include "spline_leaf_suite.hpp"

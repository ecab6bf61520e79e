// Group-spline leaves of SO3 and SE3 splines at orders 2, 4, 7 (spline_leaf_property.hpp); two groups
// to a translation unit, which share its headers (docs/BUILDING.md, "The typed suites two groups to a
// file").
#include "spline_leaf_property.hpp"

#define CTOPT_LEAF_CASES                                                                                      \
  ::testing::Types<ctopt::test::SplineCase<ctopt::SO3, 2>, ctopt::test::SplineCase<ctopt::SO3, 4>,              \
                   ctopt::test::SplineCase<ctopt::SO3, 7>, ctopt::test::SplineCase<ctopt::SE3, 2>,              \
                   ctopt::test::SplineCase<ctopt::SE3, 4>, ctopt::test::SplineCase<ctopt::SE3, 7>>
#include "spline_leaf_suite.hpp"

// Group-spline leaves of R3 and S1 splines at orders 2, 4, 7 (spline_leaf_property.hpp); two groups
// to a translation unit, which share its headers (docs/BUILDING.md, "The typed suites two groups to a
// file").
#include "spline_leaf_property.hpp"

#define CTOPT_LEAF_CASES ::testing::Types<CTOPT_LEAF_ORDERS(ctopt::R3), CTOPT_LEAF_ORDERS(ctopt::S1)>
#include "spline_leaf_suite.hpp"

// The typed group-spline leaf suite: include once per test executable after defining
// CTOPT_LEAF_CASES (a ::testing::Types<ctopt::test::SplineCase<G, O>...> list).
#pragma once

#include "spline_leaf_property.hpp"

namespace ctopt::expr {
namespace {

template <class Case>
class GroupSplineLeaf : public ::testing::Test {};
TYPED_TEST_SUITE(GroupSplineLeaf, CTOPT_LEAF_CASES);

TYPED_TEST(GroupSplineLeaf, ValuesDerivativesAndJacobians) {
  testing::check_group_spline_leaves<typename TypeParam::G, TypeParam::O>();
}

}  // namespace
}  // namespace ctopt::expr

// The typed property suite of LieSpline: include once per test executable after defining
// CTOPT_SPLINE_CASES (a ::testing::Types<SplineCase<G, O>...> list) and CTOPT_SPLINE_SUITE_NAME.
#pragma once

#include "lie_spline_property.hpp"

namespace ctopt::test {
namespace {

template <class Case>
class LieSplineProperty : public ::testing::Test {};

TYPED_TEST_SUITE(LieSplineProperty, CTOPT_SPLINE_CASES);

TYPED_TEST(LieSplineProperty, JacobiansMatchFiniteDifferences) {
  check_jacobians<typename TypeParam::G, TypeParam::O>(1000 + TypeParam::O);
}

TYPED_TEST(LieSplineProperty, TimeDerivativesMatchFiniteDifferences) {
  check_time_derivatives<typename TypeParam::G, TypeParam::O>(2000 + TypeParam::O);
}

TYPED_TEST(LieSplineProperty, Biequivariance) {
  check_biequivariance<typename TypeParam::G, TypeParam::O>(3000 + TypeParam::O);
}

}  // namespace
}  // namespace ctopt::test

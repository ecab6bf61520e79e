// LieSpline property tests (Jacobians, time derivatives, biequivariance) for SO3, orders 2 … 13.
#include "ctopt/lie/so3.hpp"

#include "lie_spline_property.hpp"

#define CTOPT_SPLINE_CASES ::testing::Types<ctopt::test::SplineCase<ctopt::SO3, 2>, ctopt::test::SplineCase<ctopt::SO3, 3>, ctopt::test::SplineCase<ctopt::SO3, 4>, ctopt::test::SplineCase<ctopt::SO3, 5>, ctopt::test::SplineCase<ctopt::SO3, 6>, ctopt::test::SplineCase<ctopt::SO3, 7>, ctopt::test::SplineCase<ctopt::SO3, 8>, ctopt::test::SplineCase<ctopt::SO3, 9>, ctopt::test::SplineCase<ctopt::SO3, 10>, ctopt::test::SplineCase<ctopt::SO3, 11>, ctopt::test::SplineCase<ctopt::SO3, 12>, ctopt::test::SplineCase<ctopt::SO3, 13>>
#include "lie_spline_property_suite.hpp"

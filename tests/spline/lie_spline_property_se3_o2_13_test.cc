// LieSpline property tests (Jacobians, time derivatives, biequivariance) for SE3, orders 2 … 13.
#include "ctopt/lie/se3.hpp"

#include "lie_spline_property.hpp"

#define CTOPT_SPLINE_CASES ::testing::Types<ctopt::test::SplineCase<ctopt::SE3, 2>, ctopt::test::SplineCase<ctopt::SE3, 3>, ctopt::test::SplineCase<ctopt::SE3, 4>, ctopt::test::SplineCase<ctopt::SE3, 5>, ctopt::test::SplineCase<ctopt::SE3, 6>, ctopt::test::SplineCase<ctopt::SE3, 7>, ctopt::test::SplineCase<ctopt::SE3, 8>, ctopt::test::SplineCase<ctopt::SE3, 9>, ctopt::test::SplineCase<ctopt::SE3, 10>, ctopt::test::SplineCase<ctopt::SE3, 11>, ctopt::test::SplineCase<ctopt::SE3, 12>, ctopt::test::SplineCase<ctopt::SE3, 13>>
#include "lie_spline_property_suite.hpp"

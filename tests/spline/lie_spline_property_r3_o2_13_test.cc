// LieSpline property tests (Jacobians, time derivatives, biequivariance) for R3, orders 2 … 13.
#include "ctopt/lie/rn.hpp"

#include "lie_spline_property.hpp"

#define CTOPT_SPLINE_CASES ::testing::Types<ctopt::test::SplineCase<ctopt::R3, 2>, ctopt::test::SplineCase<ctopt::R3, 3>, ctopt::test::SplineCase<ctopt::R3, 4>, ctopt::test::SplineCase<ctopt::R3, 5>, ctopt::test::SplineCase<ctopt::R3, 6>, ctopt::test::SplineCase<ctopt::R3, 7>, ctopt::test::SplineCase<ctopt::R3, 8>, ctopt::test::SplineCase<ctopt::R3, 9>, ctopt::test::SplineCase<ctopt::R3, 10>, ctopt::test::SplineCase<ctopt::R3, 11>, ctopt::test::SplineCase<ctopt::R3, 12>, ctopt::test::SplineCase<ctopt::R3, 13>>
#include "lie_spline_property_suite.hpp"

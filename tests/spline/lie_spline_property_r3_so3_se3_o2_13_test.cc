// LieSpline property tests (Jacobians, time derivatives, biequivariance) for R3, SO3 and SE3, orders
// 2 … 13; the three groups in one translation unit, which share its headers (docs/BUILDING.md, "The
// typed suites two groups to a file").
#include "ctopt/lie/rn.hpp"
#include "ctopt/lie/se3.hpp"
#include "ctopt/lie/so3.hpp"

#include "lie_spline_property.hpp"

#define CTOPT_SPLINE_CASES ::testing::Types<ctopt::test::SplineCase<ctopt::R3, 2>, ctopt::test::SplineCase<ctopt::R3, 3>, ctopt::test::SplineCase<ctopt::R3, 4>, ctopt::test::SplineCase<ctopt::R3, 5>, ctopt::test::SplineCase<ctopt::R3, 6>, ctopt::test::SplineCase<ctopt::R3, 7>, ctopt::test::SplineCase<ctopt::R3, 8>, ctopt::test::SplineCase<ctopt::R3, 9>, ctopt::test::SplineCase<ctopt::R3, 10>, ctopt::test::SplineCase<ctopt::R3, 11>, ctopt::test::SplineCase<ctopt::R3, 12>, ctopt::test::SplineCase<ctopt::R3, 13>, ctopt::test::SplineCase<ctopt::SO3, 2>, ctopt::test::SplineCase<ctopt::SO3, 3>, ctopt::test::SplineCase<ctopt::SO3, 4>, ctopt::test::SplineCase<ctopt::SO3, 5>, ctopt::test::SplineCase<ctopt::SO3, 6>, ctopt::test::SplineCase<ctopt::SO3, 7>, ctopt::test::SplineCase<ctopt::SO3, 8>, ctopt::test::SplineCase<ctopt::SO3, 9>, ctopt::test::SplineCase<ctopt::SO3, 10>, ctopt::test::SplineCase<ctopt::SO3, 11>, ctopt::test::SplineCase<ctopt::SO3, 12>, ctopt::test::SplineCase<ctopt::SO3, 13>, ctopt::test::SplineCase<ctopt::SE3, 2>, ctopt::test::SplineCase<ctopt::SE3, 3>, ctopt::test::SplineCase<ctopt::SE3, 4>, ctopt::test::SplineCase<ctopt::SE3, 5>, ctopt::test::SplineCase<ctopt::SE3, 6>, ctopt::test::SplineCase<ctopt::SE3, 7>, ctopt::test::SplineCase<ctopt::SE3, 8>, ctopt::test::SplineCase<ctopt::SE3, 9>, ctopt::test::SplineCase<ctopt::SE3, 10>, ctopt::test::SplineCase<ctopt::SE3, 11>, ctopt::test::SplineCase<ctopt::SE3, 12>, ctopt::test::SplineCase<ctopt::SE3, 13>>
#include "lie_spline_property_suite.hpp"

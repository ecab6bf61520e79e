// LieSpline property tests (Jacobians, time derivatives, biequivariance) for S3, orders 2 … 13.
#include "ctopt/lie/s3.hpp"

#include "lie_spline_property.hpp"

#define CTOPT_SPLINE_CASES ::testing::Types<ctopt::test::SplineCase<ctopt::S3, 2>, ctopt::test::SplineCase<ctopt::S3, 3>, ctopt::test::SplineCase<ctopt::S3, 4>, ctopt::test::SplineCase<ctopt::S3, 5>, ctopt::test::SplineCase<ctopt::S3, 6>, ctopt::test::SplineCase<ctopt::S3, 7>, ctopt::test::SplineCase<ctopt::S3, 8>, ctopt::test::SplineCase<ctopt::S3, 9>, ctopt::test::SplineCase<ctopt::S3, 10>, ctopt::test::SplineCase<ctopt::S3, 11>, ctopt::test::SplineCase<ctopt::S3, 12>, ctopt::test::SplineCase<ctopt::S3, 13>>
#include "lie_spline_property_suite.hpp"

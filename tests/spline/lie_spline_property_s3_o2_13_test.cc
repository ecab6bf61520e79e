// LieSpline property tests (Jacobians, time derivatives, biequivariance) for S3, orders 2 … 13.
#include "ctopt/lie/s3.hpp"

#include "lie_spline_property.hpp"

#define CTOPT_SPLINE_CASES ::testing::Types<CTOPT_SPLINE_ORDERS_2_13(ctopt::S3)>
#include "lie_spline_property_suite.hpp"

// LieSpline property tests (Jacobians, time derivatives, biequivariance) for R3, SO3 and SE3, orders
// 2 … 13; the three groups in one translation unit, which share its headers (docs/BUILDING.md, "The
// typed suites two groups to a file").
#include "ctopt/lie/rn.hpp"
#include "ctopt/lie/se3.hpp"
#include "ctopt/lie/so3.hpp"

#include "lie_spline_property.hpp"

#define CTOPT_SPLINE_CASES ::testing::Types<CTOPT_SPLINE_ORDERS_2_13(ctopt::R3), CTOPT_SPLINE_ORDERS_2_13(ctopt::SO3), CTOPT_SPLINE_ORDERS_2_13(ctopt::SE3)>
#include "lie_spline_property_suite.hpp"

// Tests of the loss functions ρ(s) (ctopt/solver/loss_function.hpp): ρ' and ρ'' against finite
// differences, the values beyond the threshold, and the messages for bad parameters.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "ctopt/core/error.hpp"
#include "ctopt/solver/loss_function.hpp"
#include "test_residuals.hpp"

namespace ctopt {
namespace {

using test::expect_throw_with;

TEST(LossFunction, DerivativesMatchFiniteDifferences) {
  const HuberLoss huber(0.7);
  const CauchyLoss cauchy(1.3);
  const TrivialLoss trivial;
  for (const LossFunction* loss : {static_cast<const LossFunction*>(&huber), static_cast<const LossFunction*>(&cauchy),
                                   static_cast<const LossFunction*>(&trivial)}) {
    double rho0[3];
    loss->evaluate(0.0, rho0);
    EXPECT_EQ(rho0[0], 0.0);
    EXPECT_EQ(rho0[1], 1.0);
    for (double s : {0.1, 0.3, 0.8, 2.0, 5.0}) {
      const double h = 1e-6;
      double r[3], rp[3], rm[3];
      loss->evaluate(s, r);
      loss->evaluate(s + h, rp);
      loss->evaluate(s - h, rm);
      EXPECT_NEAR(r[1], (rp[0] - rm[0]) / (2 * h), 1e-7) << "s = " << s;
      EXPECT_NEAR(r[2], (rp[1] - rm[1]) / (2 * h), 1e-6) << "s = " << s;
    }
  }
  double r[3];
  huber.evaluate(4.0, r);  // |r| = 2 > 0.7
  EXPECT_DOUBLE_EQ(r[0], 2 * 0.7 * 2 - 0.49);
  cauchy.evaluate(4.0, r);
  EXPECT_DOUBLE_EQ(r[0], 1.69 * std::log1p(4.0 / 1.69));
  expect_throw_with<InvalidArgument>([] { HuberLoss l(0.0); }, "threshold a = 0 must be finite and > 0");
  expect_throw_with<InvalidArgument>([] { CauchyLoss l(-1.0); }, "scale b = -1 must be finite and > 0");
  expect_throw_with<InvalidArgument>([] { CauchyLoss l(std::numeric_limits<double>::quiet_NaN()); }, "scale b = nan");
}

}  // namespace
}  // namespace ctopt

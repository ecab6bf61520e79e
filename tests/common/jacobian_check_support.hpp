// tests/common/jacobian_check_support.hpp — the finite-difference check every residual test runs: an
// expression (lib/expr) made into its residual block, its analytic Jacobians compared with central
// differences in the charts of its variables (expr::check_jacobians), and its value returned.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "ctopt/expr/jacobian_checker.hpp"
#include "ctopt/expr/residual.hpp"

namespace ctopt::test_support {

/// Expects the Jacobians of `e` to match central differences within the tolerances (a failure names
/// `what` and prints the checker's report); returns the residual at the variables' current values.
template <class E>
Eigen::VectorXd expect_jacobians_match_fd(const E& e, const std::string& what, double absolute_tolerance = 1e-7,
                                          double relative_tolerance = 1e-5) {
  const expr::ResidualBlock block = expr::make_residual_block(e);
  std::vector<const double*> params;
  std::vector<std::shared_ptr<const Manifold>> charts;
  for (const expr::VariableSlot& v : block.variables) {
    params.push_back(v.data);
    charts.push_back(std::make_shared<expr::ChartManifold>(v));
  }
  expr::JacobianCheckOptions o;
  o.relative_tolerance = relative_tolerance;
  o.absolute_tolerance = absolute_tolerance;
  const expr::JacobianCheckResult res = expr::check_jacobians(*block.function, params, charts, o);
  EXPECT_TRUE(res.ok) << what << ": " << res.report();
  Eigen::VectorXd r(block.function->residual_dim());
  EXPECT_TRUE(block.function->evaluate(params.data(), r.data(), nullptr)) << what;
  return r;
}

}  // namespace ctopt::test_support

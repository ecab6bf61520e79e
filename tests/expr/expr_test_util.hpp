// Test helpers for ctopt::expr: central finite differences through an expression in the local charts.
#pragma once

#include <random>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "ctopt/expr.hpp"

namespace ctopt::expr::testing {

/// The tangent difference a ⊖ b of two values of an expression: a - b (vectorized) for scalars,
/// vectors and matrices, log(a b⁻¹) for group elements (left chart).
template <class V>
Eigen::VectorXd value_minus(const V& a, const V& b) {
  if constexpr (std::is_same_v<V, double>) {
    return Eigen::VectorXd::Constant(1, a - b);
  } else if constexpr (LieGroup<V>) {
    return (a * b.inverse()).log();
  } else {
    const V d = a - b;
    return Eigen::Map<const Eigen::VectorXd>(d.data(), d.size());
  }
}

/// Central differences of `e` w.r.t. each distinct variable in its chart (perturbs the variables'
/// memory and restores it).
template <Expression E>
std::vector<Eigen::MatrixXd> numeric_jacobians(const E& e, double h = 1e-6) {
  constexpr int D = std::remove_cvref_t<E>::kTangentDim;
  auto copy = e;
  const std::vector<VariableSlot> vars = bind_variables(copy);
  const auto f0 = evaluate(e);
  std::vector<Eigen::MatrixXd> out;
  for (const VariableSlot& v : vars) {
    Eigen::MatrixXd j(D, v.tangent_size);
    const std::vector<double> saved(v.data, v.data + v.ambient_size);
    for (int k = 0; k < v.tangent_size; ++k) {
      Eigen::VectorXd delta = Eigen::VectorXd::Zero(v.tangent_size);
      delta(k) = h;
      v.plus(saved.data(), delta.data(), v.data);
      const auto fp = evaluate(e);
      delta(k) = -h;
      v.plus(saved.data(), delta.data(), v.data);
      const auto fm = evaluate(e);
      std::copy(saved.begin(), saved.end(), v.data);
      // Element-wise: the vectorized column assignment makes GCC 12 warn (-Warray-bounds, a false
      // positive) for 1-dimensional values such as S1 rates.
      const Eigen::VectorXd dp = value_minus(fp, f0), dm = value_minus(fm, f0);
      for (int r = 0; r < D; ++r) j(r, k) = (dp(r) - dm(r)) / (2.0 * h);
    }
    out.push_back(j);
  }
  return out;
}

/// Expects the analytic Jacobians of `e` to match central differences within `tol` (max abs entry).
template <Expression E>
void expect_jacobians_match_fd(const E& e, double tol = 1e-7) {
  const auto lin = linearize(e);
  const auto num = numeric_jacobians(e);
  ASSERT_EQ(lin.jacobians.size(), num.size());
  for (std::size_t i = 0; i < num.size(); ++i) {
    const double err = (lin.jacobians[i] - num[i]).cwiseAbs().maxCoeff();
    EXPECT_LT(err, tol) << "variable " << i << " (" << lin.variables[i].kind << ") of " << to_string(e)
                        << "\nanalytic:\n" << lin.jacobians[i] << "\nnumeric:\n" << num[i];
  }
}

/// A random unit quaternion (coefficients) from a fixed-seed generator.
inline Eigen::Vector4d random_quaternion(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector4d q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized();
}

/// A random vector with entries in [-1, 1].
template <int N>
Eigen::Matrix<double, N, 1> random_vector(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v(i) = u(rng);
  return v;
}

}  // namespace ctopt::expr::testing

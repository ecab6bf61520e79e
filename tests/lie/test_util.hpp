// Small helpers shared by the lie tests.
#pragma once

#include <random>
#include <string>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "common/expect_error.hpp"

namespace ctopt::lie_test {

/// max |a − b| over all coefficients.
template <class A, class B>
double max_diff(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

/// A random vector with independent N(0, 1) entries.
template <int N>
Eigen::Matrix<double, N, 1> gaussian(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v(i) = n(rng);
  return v;
}

using test_support::expect_throw_with;

}  // namespace ctopt::lie_test

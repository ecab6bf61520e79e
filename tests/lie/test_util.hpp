// Small helpers shared by the lie tests.
#pragma once

#include <random>
#include <string>

#include <Eigen/Core>
#include <gtest/gtest.h>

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

/// Runs f, expects it to throw E, and checks that the message contains every given substring.
template <class E, class F>
void expect_throw_with(F&& f, std::initializer_list<std::string> parts) {
  try {
    f();
    ADD_FAILURE() << "expected an exception";
  } catch (const E& e) {
    const std::string msg = e.what();
    for (const std::string& p : parts) {
      EXPECT_NE(msg.find(p), std::string::npos) << "message \"" << msg << "\" lacks \"" << p << "\"";
    }
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type, message: " << e.what();
  }
}

}  // namespace ctopt::lie_test

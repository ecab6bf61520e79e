// Residual functions shared by the solver tests.
#pragma once

#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "common/expect_error.hpp"

#include "ctopt/solver/residual_function.hpp"

namespace ctopt::test {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// r = Σ_k A_k x_k − b (linear; Euclidean blocks).
class LinearResidual final : public ResidualFunction {
 public:
  LinearResidual(std::vector<Eigen::MatrixXd> a, Eigen::VectorXd b) : a_(std::move(a)), b_(std::move(b)) {}
  int residual_dim() const override { return static_cast<int>(b_.size()); }
  bool evaluate(const double* const* p, double* r, double* const* j) const override {
    Eigen::Map<Eigen::VectorXd> rv(r, b_.size());
    rv = -b_;
    for (std::size_t k = 0; k < a_.size(); ++k) {
      rv += a_[k] * Eigen::Map<const Eigen::VectorXd>(p[k], a_[k].cols());
      if (j && j[k]) Eigen::Map<RowMatrix>(j[k], a_[k].rows(), a_[k].cols()) = a_[k];
    }
    return true;
  }
  std::vector<ParameterBlockSize> parameter_block_sizes() const override {
    std::vector<ParameterBlockSize> s;
    for (const auto& a : a_) s.push_back({static_cast<int>(a.cols()), static_cast<int>(a.cols())});
    return s;
  }

 private:
  std::vector<Eigen::MatrixXd> a_;
  Eigen::VectorXd b_;
};

/// A scalar residual given by lambdas on one Euclidean block of size n (value and gradient).
class LambdaResidual final : public ResidualFunction {
 public:
  using Fn = std::function<bool(const double* x, double* r, double* jac)>;
  LambdaResidual(int m, int n, Fn fn) : m_(m), n_(n), fn_(std::move(fn)) {}
  int residual_dim() const override { return m_; }
  bool evaluate(const double* const* p, double* r, double* const* j) const override {
    return fn_(p[0], r, j ? j[0] : nullptr);
  }
  std::vector<ParameterBlockSize> parameter_block_sizes() const override { return {{n_, n_}}; }

 private:
  int m_, n_;
  Fn fn_;
};

/// Central finite-difference Jacobian of f: R^n → R^m.
inline Eigen::MatrixXd numeric_jacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                                        const Eigen::VectorXd& x, double h = 1e-6) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd j(f0.size(), x.size());
  for (Eigen::Index c = 0; c < x.size(); ++c) {
    Eigen::VectorXd xp = x, xm = x;
    xp(c) += h;
    xm(c) -= h;
    j.col(c) = (f(xp) - f(xm)) / (2 * h);
  }
  return j;
}

using test_support::expect_throw_with;

}  // namespace ctopt::test

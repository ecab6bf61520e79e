/// \file
/// ctopt/expr/integral.hpp — integral error terms (seed paper Section III.H) as residual blocks.
///
///     J(γ) = ∫_{t0}^{t1} f(γ(t))ᵀ W(t) f(γ(t)) dt  ≈  Σ_i w_i f(γ(ξ_i))ᵀ W(ξ_i) f(γ(ξ_i))
///
/// with a non-adaptive quadrature (w_i, ξ_i): the composite trapezoid rule (n ≥ 2 equally spaced
/// points, weights h/2, h, …, h, h/2) or the composite Simpson rule (n odd ≥ 3, weights
/// h/3 · (1, 4, 2, 4, …, 2, 4, 1)), h = (t1 − t0)/(n − 1). Each quadrature node becomes one residual
/// block r_i = f(ξ_i) with square-root information sqrt(w_i) · S(ξ_i), where W(t) = S(t)ᵀ S(t), so
/// Σ_i |S_i r_i|² is the quadrature of J. (The solver minimizes ½ Σ |S r|², i.e. ½ J, which is the
/// normalization of Eq. 50/55.)
///
///     auto blocks = integral_residual_blocks([&](double t) { return dynamics_error(t); },
///                                            0.0, T, 2 * num_knots + 1, QuadratureRule::kSimpson,
///                                            [&](double) { return sqrt_Qd_inverse; });
///
/// Errors (ctopt::InvalidArgument naming the value): non-finite or empty interval, a point count the
/// rule does not accept, an S(t) of the wrong size.
#pragma once

#include <cmath>
#include <concepts>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/expr/residual.hpp"

namespace ctopt::expr {

/// The non-adaptive quadrature rules of integral_residual_blocks.
enum class QuadratureRule { kTrapezoid, kSimpson };

/// One quadrature node: time ξ_i and weight w_i.
struct QuadraturePoint {
  double t = 0.0;       ///< time ξ_i, s
  double weight = 0.0;  ///< weight w_i, s
};

/// The n nodes and weights of `rule` on [t0, t1] (see header).
inline std::vector<QuadraturePoint> quadrature_points(double t0, double t1, int n, QuadratureRule rule) {
  if (!std::isfinite(t0) || !std::isfinite(t1) || !(t1 > t0)) {
    throw InvalidArgument("quadrature_points: interval [" + format_double(t0) + ", " + format_double(t1) +
                          "], expected finite t0 < t1");
  }
  if (rule == QuadratureRule::kTrapezoid && n < 2) {
    throw InvalidArgument("quadrature_points: trapezoid rule with " + std::to_string(n) +
                          " points, expected at least 2");
  }
  if (rule == QuadratureRule::kSimpson && (n < 3 || n % 2 == 0)) {
    throw InvalidArgument("quadrature_points: Simpson rule with " + std::to_string(n) +
                          " points, expected an odd number >= 3");
  }
  const double h = (t1 - t0) / (n - 1);
  std::vector<QuadraturePoint> points(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    QuadraturePoint& p = points[static_cast<std::size_t>(i)];
    p.t = i == n - 1 ? t1 : t0 + i * h;
    if (rule == QuadratureRule::kTrapezoid) {
      p.weight = (i == 0 || i == n - 1) ? 0.5 * h : h;
    } else {
      p.weight = (i == 0 || i == n - 1) ? h / 3.0 : (i % 2 == 1 ? 4.0 * h / 3.0 : 2.0 * h / 3.0);
    }
  }
  return points;
}

/// One residual block per quadrature node for J = ∫ fᵀ W f dt (see header). `factory(t)` returns
/// the error expression f at time t; `sqrt_weight(t)` returns S(t) with W = Sᵀ S (m × m).
template <class Factory, class SqrtWeight>
  requires(std::invocable<SqrtWeight&, double> &&
           !std::is_base_of_v<Eigen::EigenBase<std::remove_cvref_t<SqrtWeight>>, std::remove_cvref_t<SqrtWeight>>)
std::vector<ResidualBlock> integral_residual_blocks(Factory&& factory, double t0, double t1, int n,
                                                    QuadratureRule rule, SqrtWeight&& sqrt_weight,
                                                    std::shared_ptr<const LossFunction> loss = nullptr) {
  std::vector<ResidualBlock> blocks;
  for (const QuadraturePoint& p : quadrature_points(t0, t1, n, rule)) {
    auto error = factory(p.t);
    constexpr int m = std::remove_cvref_t<decltype(error)>::kTangentDim;
    const Eigen::MatrixXd s = sqrt_weight(p.t);
    if (s.rows() != m || s.cols() != m) {
      throw InvalidArgument("integral_residual_blocks: sqrt weight at t = " + format_double(p.t) + " is " +
                            std::to_string(s.rows()) + " x " + std::to_string(s.cols()) + ", expected " +
                            std::to_string(m) + " x " + std::to_string(m));
    }
    blocks.push_back(make_residual_block(std::move(error), std::sqrt(p.weight) * s, loss));
  }
  return blocks;
}

/// Same with a constant S (W = Sᵀ S).
template <class Factory>
std::vector<ResidualBlock> integral_residual_blocks(Factory&& factory, double t0, double t1, int n,
                                                    QuadratureRule rule, const Eigen::MatrixXd& sqrt_weight,
                                                    std::shared_ptr<const LossFunction> loss = nullptr) {
  return integral_residual_blocks(std::forward<Factory>(factory), t0, t1, n, rule,
                                  [&sqrt_weight](double) { return sqrt_weight; }, std::move(loss));
}

/// Names quadrature node i (the key) of the n nodes of quadrature_points(t0, t1, n, ·), as a lazy
/// residual-block name (ctopt/solver/residual_block_name.hpp):
/// "<kind> at t = 12.5 s (quadrature node 25 of 101)".
class QuadratureNodeNamer final : public ResidualBlockNamer {
 public:
  /// The nodes of [t0, t1] (n ≥ 2), named after `kind`.
  QuadratureNodeNamer(std::string kind, double t0, double t1, int n)
      : kind_(std::move(kind)), t0_(t0), t1_(t1), n_(n) {}
  /// The name of node `i` (its time as quadrature_points computes it).
  std::string name(std::int64_t i) const override {
    const double t = i == n_ - 1 ? t1_ : t0_ + static_cast<double>(i) * ((t1_ - t0_) / (n_ - 1));
    return kind_ + " at t = " + format_double(t) + " s (quadrature node " + std::to_string(i) + " of " +
           std::to_string(n_) + ")";
  }

 private:
  std::string kind_;
  double t0_, t1_;
  int n_;
};

/// Σ_i |S_i r_i|² of residual blocks at their variables' current memory (the quadrature of J for
/// integral blocks); throws ctopt::DomainError if a block cannot be evaluated.
inline double weighted_squared_norm(const std::vector<ResidualBlock>& blocks) {
  double sum = 0.0;
  for (const ResidualBlock& b : blocks) {
    std::vector<const double*> params;
    for (const VariableSlot& v : b.variables) params.push_back(v.data);
    Eigen::VectorXd r(b.function->residual_dim());
    if (!b.function->evaluate(params.data(), r.data(), nullptr)) {
      throw DomainError("weighted_squared_norm: residual block '" + b.description() + "' cannot be evaluated");
    }
    sum += (b.sqrt_information.size() ? Eigen::VectorXd(b.sqrt_information * r) : r).squaredNorm();
  }
  return sum;
}

}  // namespace ctopt::expr

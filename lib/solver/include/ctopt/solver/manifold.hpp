/// \file
/// ctopt/solver/manifold.hpp — how a parameter block is updated by a tangent-space step.
///
/// Every parameter block of a ctopt::Problem is a vector of `ambient_size()` doubles owned by the
/// user. The solver never changes those numbers directly: it computes a step δ of `tangent_size()`
/// numbers in the block's local chart and calls `plus(x, δ, x_plus)`. All Jacobians a
/// ResidualFunction reports are taken in that same chart at δ = 0, i.e. they are
///
///     ∂ r(plus(x, δ)) / ∂δ  at δ = 0       (residual_dim × tangent_size, row-major),
///
/// never the Jacobian with respect to the ambient coordinates.
///
///  * EuclideanManifold(n): x_plus = x + δ (ambient = tangent = n). A block added without a
///    manifold behaves exactly like this.
///  * LieGroupManifold<G> (ctopt/solver/lie_group_manifold.hpp): the left update
///    ḡ ← exp(δ) ḡ of the seed paper (Section III.D, Algorithm 1 line 7).
///
/// Implementations must be thread-safe for concurrent const calls and must be deterministic
/// (the same inputs give the same bits).
#pragma once

namespace ctopt {

/// The update rule of a parameter block: ambient coordinates x, tangent step δ.
class Manifold {
 public:
  virtual ~Manifold() = default;
  /// Number of doubles stored for the block (its ambient coordinates).
  virtual int ambient_size() const = 0;
  /// Number of degrees of freedom (size of the step δ and of the Jacobian's columns).
  virtual int tangent_size() const = 0;
  /// x_plus = x ⊞ δ. x and x_plus have ambient_size() entries, delta tangent_size(); x_plus may
  /// alias x. Must give x_plus == x bit for bit when δ = 0 is not required.
  virtual void plus(const double* x, const double* delta, double* x_plus) const = 0;
};

/// Rⁿ with the ordinary addition: x_plus = x + δ.
class EuclideanManifold final : public Manifold {
 public:
  /// n ≥ 1 coordinates; throws ctopt::InvalidArgument naming n otherwise.
  explicit EuclideanManifold(int n);
  int ambient_size() const override { return n_; }
  int tangent_size() const override { return n_; }
  void plus(const double* x, const double* delta, double* x_plus) const override;

 private:
  int n_;
};

}  // namespace ctopt

/// \file
/// ctopt/solver/residual_function.hpp — the interface a residual block implements.
///
/// A residual block r(x_1, …, x_k) ∈ R^m touches k parameter blocks. The solver minimizes
///
///     ½ Σ_blocks ρ( |S r(x)|² )
///
/// where S is the block's square-root information matrix (identity by default) and ρ its loss
/// (identity by default), see ctopt/solver/problem.hpp and loss_function.hpp.
///
/// evaluate(parameters, residual, jacobians):
///  * parameters[i] points at the ambient coordinates of the i-th block of the residual (in the
///    order given to Problem::add_residual_block);
///  * residual receives the m = residual_dim() values of r (unweighted: the solver applies S);
///  * jacobians == nullptr: only the residual is wanted. Otherwise jacobians[i] is either nullptr
///    (that block's Jacobian is not needed, e.g. it is constant) or points at a ROW-MAJOR
///    m × tangent_size(i) buffer to fill with ∂r/∂δ_i, the Jacobian in the block's LOCAL CHART
///    (the tangent step of its Manifold at δ = 0; for a group-valued block the left chart
///    exp(δ) ḡ), not the Jacobian with respect to the ambient coordinates;
///  * returns false if r cannot be evaluated at these parameters. The solver treats false exactly
///    like a non-finite residual or Jacobian (LM rejects the step, GN stops, at the initial point
///    the solve stops with a message naming the block).
///
/// evaluate() is called concurrently from several threads (for different residual blocks, which
/// may share one ResidualFunction object), so it must be thread-safe and must not depend on
/// mutable shared state; it must be deterministic.
#pragma once

#include <vector>

namespace ctopt {

/// Sizes of one parameter block as a residual function expects them.
struct ParameterBlockSize {
  int ambient = 0;  ///< number of stored coordinates
  int tangent = 0;  ///< number of Jacobian columns (degrees of freedom)
  /// Equal if both sizes are equal.
  friend bool operator==(const ParameterBlockSize&, const ParameterBlockSize&) = default;
};

/// A residual r(x_1, …, x_k) with Jacobians in the local charts of its parameter blocks.
class ResidualFunction {
 public:
  virtual ~ResidualFunction() = default;
  /// m, the number of residual components (≥ 1).
  virtual int residual_dim() const = 0;
  /// Computes r and (optionally) the local-chart Jacobians; see the header comment. Returns
  /// false if it cannot evaluate.
  virtual bool evaluate(const double* const* parameters, double* residual,
                        double* const* jacobians) const = 0;
  /// Optional: the sizes of the blocks the function expects, in order. If not empty,
  /// Problem::add_residual_block checks the number of blocks and each block's ambient and
  /// tangent size against it and throws ctopt::InvalidArgument on a mismatch. Empty (the
  /// default) means unchecked.
  virtual std::vector<ParameterBlockSize> parameter_block_sizes() const { return {}; }
};

}  // namespace ctopt

/// \file
/// ctopt/expr/jacobian_checker.hpp — compare a residual block's analytic Jacobians with finite
/// differences in the local charts (like Ceres's GradientChecker).
///
///     JacobianCheckResult r = check_jacobians(function, parameters, manifolds, options);
///     if (!r.ok) std::cerr << r.report();
///
/// For block i and tangent direction k the numeric column is the central difference
///
///     (r(x_i ⊞ h e_k) − r(x_i ⊞ −h e_k)) / (2h)
///
/// with ⊞ the block's Manifold::plus (nullptr = Euclidean), i.e. the same chart the solver uses
/// (left chart exp(δ) ḡ for LieGroupManifold blocks). An entry passes if
///
///     |analytic − numeric| ≤ absolute_tolerance + relative_tolerance · max(|analytic|, |numeric|).
///
/// The result lists every Jacobian, the largest errors and the worst entries (block, row, column).
/// check_jacobians also accepts a plain callable with the ResidualFunction::evaluate signature.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ctopt/solver/manifold.hpp"
#include "ctopt/solver/residual_function.hpp"

namespace ctopt::expr {

/// Options of check_jacobians.
struct JacobianCheckOptions {
  double step = 1e-6;                ///< finite-difference step h in the tangent coordinates
  double relative_tolerance = 1e-6;  ///< see header
  double absolute_tolerance = 1e-8;  ///< see header
  int max_reported_entries = 10;     ///< how many worst entries the report lists
};

/// One Jacobian entry that was compared.
struct JacobianEntryError {
  /// @{ Parameter block index, and row and column within its Jacobian block.
  int block = 0, row = 0, col = 0;
  /// @}
  /// @{ The analytic entry and its central-difference estimate.
  double analytic = 0.0, numeric = 0.0;
  /// @}
  /// @{ |analytic − numeric| and that error relative to the entry's magnitude.
  double abs_error = 0.0, rel_error = 0.0;
  /// @}
  double excess = 0.0;  ///< abs_error − allowed error (> 0: failed)
};

/// The outcome of check_jacobians.
struct JacobianCheckResult {
  bool ok = true;                          ///< every entry within tolerance
  double max_abs_error = 0.0;              ///< over all entries
  double max_rel_error = 0.0;              ///< over all entries
  std::vector<Eigen::MatrixXd> analytic;   ///< per block, residual_dim × tangent_size
  std::vector<Eigen::MatrixXd> numeric;    ///< per block
  std::vector<JacobianEntryError> worst;   ///< the worst entries (largest excess first)
  std::string message;                     ///< why the check could not run (empty if it ran)
  /// Human-readable report: verdict, maxima and the worst entries.
  std::string report() const;
};

/// The evaluate() signature of ResidualFunction as a callable.
using ResidualEvaluator = std::function<bool(const double* const*, double*, double* const*)>;

/// Checks the Jacobians of `evaluate` (residual_dim rows) at `parameters` (one pointer per block)
/// with the given charts (nullptr = Euclidean; then block_ambient_sizes give the size). Throws
/// ctopt::InvalidArgument for inconsistent sizes or counts.
JacobianCheckResult check_jacobians(const ResidualEvaluator& evaluate, int residual_dim,
                                    const std::vector<const double*>& parameters,
                                    const std::vector<int>& block_ambient_sizes,
                                    const std::vector<std::shared_ptr<const Manifold>>& manifolds,
                                    const JacobianCheckOptions& options = {});

/// Checks a ResidualFunction; block sizes come from manifolds (nullptr entries need
/// function.parameter_block_sizes()).
JacobianCheckResult check_jacobians(const ResidualFunction& function, const std::vector<const double*>& parameters,
                                    const std::vector<std::shared_ptr<const Manifold>>& manifolds,
                                    const JacobianCheckOptions& options = {});

}  // namespace ctopt::expr

/// \file
/// ctopt/solver/covariance.hpp — marginal covariances of selected parameter blocks.
///
/// At the current parameter values (normally the solution), the Gauss–Newton Hessian
/// H = Σ J̃ᵀ J̃ (weighted, robustified exactly as in solve()) over the variable blocks is factorized
/// and the columns of H⁻¹ belonging to the selected blocks are obtained by solving H X = E (E the
/// matching unit columns). For a least-squares problem with Gaussian noise whose sqrt_information
/// matrices are the true ones, H⁻¹ is the (Laplace/Cramér–Rao) covariance of the estimate.
/// Covariances are in the blocks' TANGENT spaces (local chart; for a group-valued block the
/// covariance of φ in exp(φ) ḡ). Constant blocks have no tangent variables and are rejected.
///
/// compute_linear_map_covariances: the covariance A_i H⁻¹ A_iᵀ of linear functions y_i = A_i δx of
/// the tangent coordinates (e.g. the attitude of a spline at time t through the Jacobian of its
/// value with respect to its O active control vertices): one factorization and, per function, one
/// solve per row of A_i, whatever the number of blocks it touches (no joint covariance is formed).
#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "ctopt/solver/linear_solver.hpp"
#include "ctopt/solver/problem.hpp"

namespace ctopt {

/// Options of compute_covariance().
struct CovarianceOptions {
  /// Sparse Cholesky backend for the factorization.
  LinearSolverType linear_solver = default_linear_solver_type();
  int num_threads = 1;  ///< threads for evaluating and assembling H
};

/// The joint covariance of the selected blocks.
class Covariance {
 public:
  /// The joint covariance `joint` of `blocks`; block i has rows and columns offsets[i] … offsets[i+1] − 1.
  Covariance(std::vector<ParameterBlockId> blocks, std::vector<int> offsets, Eigen::MatrixXd joint);
  /// Cov(x_a, x_b) (tangent_size(a) × tangent_size(b)); throws if a or b was not selected.
  Eigen::MatrixXd block(ParameterBlockId a, ParameterBlockId b) const;
  /// Cov(x_a) = block(a, a).
  Eigen::MatrixXd block(ParameterBlockId a) const { return block(a, a); }
  /// The joint covariance of the selected blocks, stacked in the order they were given.
  const Eigen::MatrixXd& joint() const { return joint_; }
  /// The selected blocks, in the order they were given.
  const std::vector<ParameterBlockId>& blocks() const { return blocks_; }

 private:
  int position(ParameterBlockId id) const;
  std::vector<ParameterBlockId> blocks_;
  std::vector<int> offsets_;
  Eigen::MatrixXd joint_;
};

/// Computes the covariance of `blocks` (see the header comment). Throws ctopt::InvalidArgument for
/// an unknown, repeated or constant block, or a block no residual touches, and ctopt::DomainError
/// if a residual cannot be evaluated or H is not positive definite (the problem is not fully
/// constrained, e.g. a gauge freedom).
Covariance compute_covariance(const Problem& problem, const std::vector<ParameterBlockId>& blocks,
                              const CovarianceOptions& options = {});

/// A linear function y = Σ_k A_k δx_{b_k} (rows × 1) of the tangent coordinates of variable blocks.
struct TangentLinearMap {
  int rows = 0;  ///< dimension of y
  /// (block b_k, A_k): rows × tangent_size(b_k) each; a block may appear once.
  std::vector<std::pair<ParameterBlockId, Eigen::MatrixXd>> terms;
};

/// Cov(y_i) = A_i H⁻¹ A_iᵀ (rows_i × rows_i) for every map, H as in compute_covariance (see the
/// header). Throws ctopt::InvalidArgument for a map without terms or rows < 1, a term whose matrix
/// is not rows × tangent_size or not finite, or whose block is unknown, repeated in the map,
/// constant or touched by no residual; ctopt::DomainError as compute_covariance.
std::vector<Eigen::MatrixXd> compute_linear_map_covariances(const Problem& problem,
                                                            const std::vector<TangentLinearMap>& maps,
                                                            const CovarianceOptions& options = {});

}  // namespace ctopt

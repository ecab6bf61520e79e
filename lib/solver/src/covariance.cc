#include "ctopt/solver/covariance.hpp"

#include <algorithm>
#include <string>

#include "ctopt/core/error.hpp"
#include "normal_equations.hpp"
#include "program.hpp"
#include "thread_pool.hpp"

namespace ctopt {

namespace {

/// H = Σ J̃ᵀ J̃ at the problem's current values, factorized (see the header); throws DomainError.
std::unique_ptr<LinearSolver> factorize_hessian(detail::Program& program, const CovarianceOptions& options) {
  if (options.num_threads < 1) {
    throw InvalidArgument("compute_covariance: num_threads = " + std::to_string(options.num_threads) + " is not >= 1");
  }
  detail::ThreadPool pool(options.num_threads);
  detail::NormalEquations normal(program);
  const detail::EvaluationResult eval = program.evaluate(&normal, pool);
  if (!eval.ok) throw DomainError("compute_covariance: " + eval.failure + " at the current parameters");
  normal.reduce(pool);
  std::unique_ptr<LinearSolver> solver = make_linear_solver(options.linear_solver);
  std::string message;
  if (solver->analyze(normal.matrix(), &message) != FactorizationStatus::kSuccess) {
    throw DomainError("compute_covariance: " + message);
  }
  if (solver->factorize(normal.matrix(), &message) != FactorizationStatus::kSuccess) {
    throw DomainError("compute_covariance: the Hessian is not positive definite (" + message +
                      "); the covariance is undefined (unconstrained directions, e.g. a gauge freedom)");
  }
  return solver;
}

}  // namespace

Covariance::Covariance(std::vector<ParameterBlockId> blocks, std::vector<int> offsets, Eigen::MatrixXd joint)
    : blocks_(std::move(blocks)), offsets_(std::move(offsets)), joint_(std::move(joint)) {}

int Covariance::position(ParameterBlockId id) const {
  for (std::size_t k = 0; k < blocks_.size(); ++k) {
    if (blocks_[k] == id) return static_cast<int>(k);
  }
  throw InvalidArgument("Covariance: parameter block " + std::to_string(id.index) +
                        " was not among the blocks the covariance was computed for");
}

Eigen::MatrixXd Covariance::block(ParameterBlockId a, ParameterBlockId b) const {
  const int pa = position(a), pb = position(b);
  const int ra = offsets_[static_cast<std::size_t>(pa)], na = offsets_[static_cast<std::size_t>(pa) + 1] - ra;
  const int rb = offsets_[static_cast<std::size_t>(pb)], nb = offsets_[static_cast<std::size_t>(pb) + 1] - rb;
  return joint_.block(ra, rb, na, nb);
}

Covariance compute_covariance(const Problem& problem, const std::vector<ParameterBlockId>& blocks,
                              const CovarianceOptions& options) {
  problem.check_parameters_finite();
  detail::Program program(problem);
  std::vector<int> offsets{0};
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    const ParameterBlockId id = blocks[k];
    const int tangent = problem.parameter_block_tangent_size(id);  // throws on an unknown id
    if (std::find(blocks.begin(), blocks.begin() + static_cast<std::ptrdiff_t>(k), id) != blocks.begin() + static_cast<std::ptrdiff_t>(k)) {
      throw InvalidArgument("compute_covariance: parameter block " + std::to_string(id.index) + " is listed twice");
    }
    if (problem.is_parameter_block_constant(id)) {
      throw InvalidArgument("compute_covariance: parameter block " + std::to_string(id.index) +
                            " is constant (it has no covariance)");
    }
    if (program.var_of_param(id.index) < 0) {
      throw InvalidArgument("compute_covariance: parameter block " + std::to_string(id.index) +
                            " is not touched by any residual block");
    }
    offsets.push_back(offsets.back() + tangent);
  }
  const std::unique_ptr<LinearSolver> solver = factorize_hessian(program, options);
  std::string message;
  const int n = program.num_tangent();
  const int k = offsets.back();
  Eigen::MatrixXd joint(k, k);
  Eigen::VectorXd e = Eigen::VectorXd::Zero(n), x(n);
  for (std::size_t a = 0; a < blocks.size(); ++a) {
    const int va = program.var_of_param(blocks[a].index);
    for (int ca = 0; ca < offsets[a + 1] - offsets[a]; ++ca) {
      const int col = program.var_tangent_offset(va) + ca;
      e(col) = 1.0;
      if (!solver->solve(e.data(), x.data(), &message)) throw DomainError("compute_covariance: " + message);
      e(col) = 0.0;
      for (std::size_t b = 0; b < blocks.size(); ++b) {
        const int vb = program.var_of_param(blocks[b].index);
        for (int cb = 0; cb < offsets[b + 1] - offsets[b]; ++cb) {
          joint(offsets[b] + cb, offsets[a] + ca) = x(program.var_tangent_offset(vb) + cb);
        }
      }
    }
  }
  joint = (0.5 * (joint + joint.transpose())).eval();  // exact symmetry
  return Covariance(blocks, std::move(offsets), std::move(joint));
}

std::vector<Eigen::MatrixXd> compute_linear_map_covariances(const Problem& problem,
                                                            const std::vector<TangentLinearMap>& maps,
                                                            const CovarianceOptions& options) {
  const std::string who = "compute_linear_map_covariances: ";
  problem.check_parameters_finite();
  detail::Program program(problem);
  for (std::size_t i = 0; i < maps.size(); ++i) {
    const TangentLinearMap& m = maps[i];
    const std::string which = who + "map " + std::to_string(i) + ": ";
    if (m.rows < 1) throw InvalidArgument(which + "rows = " + std::to_string(m.rows) + ", expected at least 1");
    if (m.terms.empty()) throw InvalidArgument(which + "no terms, expected at least one block");
    for (std::size_t k = 0; k < m.terms.size(); ++k) {
      const auto& [id, a] = m.terms[k];
      const int tangent = problem.parameter_block_tangent_size(id);  // throws on an unknown id
      const std::string block = "parameter block " + std::to_string(id.index);
      if (a.rows() != m.rows || a.cols() != tangent) {
        throw InvalidArgument(which + "the matrix of " + block + " is " + std::to_string(a.rows()) + " x " +
                              std::to_string(a.cols()) + ", expected " + std::to_string(m.rows) + " x " +
                              std::to_string(tangent));
      }
      if (!a.allFinite()) throw InvalidArgument(which + "the matrix of " + block + " is not finite");
      for (std::size_t j = 0; j < k; ++j)
        if (m.terms[j].first == id) throw InvalidArgument(which + block + " is listed twice");
      if (problem.is_parameter_block_constant(id))
        throw InvalidArgument(which + block + " is constant (it has no covariance)");
      if (program.var_of_param(id.index) < 0)
        throw InvalidArgument(which + block + " is not touched by any residual block");
    }
  }
  const std::unique_ptr<LinearSolver> solver = factorize_hessian(program, options);
  std::string message;
  const int n = program.num_tangent();
  std::vector<Eigen::MatrixXd> out;
  out.reserve(maps.size());
  Eigen::VectorXd e(n), x(n);
  for (const TangentLinearMap& m : maps) {
    // Column r of H⁻¹ Aᵀ is the solve with the r-th row of A spread over the blocks' coordinates.
    Eigen::MatrixXd h_inv_at(n, m.rows);
    for (int r = 0; r < m.rows; ++r) {
      e.setZero();
      for (const auto& [id, a] : m.terms) {
        const int offset = program.var_tangent_offset(program.var_of_param(id.index));
        e.segment(offset, a.cols()) = a.row(r).transpose();
      }
      if (!solver->solve(e.data(), x.data(), &message)) throw DomainError(who + message);
      h_inv_at.col(r) = x;
    }
    Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(m.rows, m.rows);
    for (const auto& [id, a] : m.terms) {
      const int offset = program.var_tangent_offset(program.var_of_param(id.index));
      cov += a * h_inv_at.middleRows(offset, a.cols());
    }
    out.push_back(0.5 * (cov + cov.transpose()));  // exact symmetry
  }
  return out;
}

}  // namespace ctopt

#include "ctopt/solver/covariance.hpp"

#include <algorithm>
#include <string>

#include "ctopt/core/error.hpp"
#include "normal_equations.hpp"
#include "program.hpp"
#include "thread_pool.hpp"

namespace ctopt {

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
  if (options.num_threads < 1) {
    throw InvalidArgument("compute_covariance: num_threads = " + std::to_string(options.num_threads) + " is not >= 1");
  }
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

}  // namespace ctopt

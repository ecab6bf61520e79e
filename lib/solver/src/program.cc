#include "program.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <Eigen/Core>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>

#include "ctopt/core/format.hpp"
#include "ctopt/solver/robust_correction.hpp"

namespace ctopt::detail {
namespace {

using RowMajorMap = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;
constexpr int kResidualsPerChunk = 256;

bool finite_range(const double* p, std::int64_t n) {
  for (std::int64_t i = 0; i < n; ++i) {
    if (!std::isfinite(p[i])) return false;
  }
  return true;
}

/// AMD ordering of the variable blocks (deterministic); returns the old variable index of each
/// new position.
std::vector<int> fill_reducing_block_order(const Problem& problem, const std::vector<int>& var_of_param, int nv) {
  std::vector<int> order(static_cast<std::size_t>(nv));
  for (int v = 0; v < nv; ++v) order[static_cast<std::size_t>(v)] = v;
  if (nv <= 2) return order;
  std::vector<Eigen::Triplet<double, int>> entries;
  std::vector<int> vars;
  for (int r = 0; r < problem.num_residual_blocks(); ++r) {
    vars.clear();
    for (const ParameterBlockId b : problem.residual_block_parameters(ResidualBlockId{r})) {
      const int v = var_of_param[static_cast<std::size_t>(b.index)];
      if (v >= 0) vars.push_back(v);
    }
    for (const int a : vars) {
      for (const int c : vars) entries.emplace_back(a, c, 1.0);
    }
  }
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> pattern(nv, nv);
  pattern.setFromTriplets(entries.begin(), entries.end());
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> perm;
  Eigen::AMDOrdering<int> amd;
  amd(pattern, perm);
  // Eigen's orderings return P⁻¹ (SimplicialCholesky factorizes A(P⁻¹, P⁻¹)): perm.indices()(k) is
  // the old index of the variable placed at position k.
  for (int k = 0; k < nv; ++k) order[static_cast<std::size_t>(k)] = perm.indices()(k);
  return order;
}

/// s if m = s · 1 exactly (s != 0), 0 for an empty m, NaN otherwise (see information_scale_).
double scaled_identity_factor(const Eigen::MatrixXd& m) {
  if (m.size() == 0) return 0.0;
  const double s = m(0, 0);
  if (s == 0.0) return std::nan("");
  for (Eigen::Index c = 0; c < m.cols(); ++c) {
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
      if (m(r, c) != (r == c ? s : 0.0)) return std::nan("");
    }
  }
  return s;
}

}  // namespace

Program::Program(const Problem& problem) : problem_(&problem) {
  const int np = problem.num_parameter_blocks();
  var_of_param_.assign(static_cast<std::size_t>(np), -1);
  // 1. The variable blocks, first in parameter order.
  std::vector<int> candidates;
  for (int p = 0; p < np; ++p) {
    const ParameterBlockId id{p};
    if (problem.is_parameter_block_constant(id) || problem.parameter_block_num_residuals(id) == 0) continue;
    var_of_param_[static_cast<std::size_t>(p)] = static_cast<int>(candidates.size());
    candidates.push_back(p);
  }
  // 2. Fill-reducing order of the variable blocks: AMD on the block graph (blocks adjacent if a
  //    residual touches both). H is laid out in this order, so the linear solver can use the
  //    natural ordering and factorize the assembled arrays in place without a permuted copy.
  const std::vector<int> order = fill_reducing_block_order(problem, var_of_param_, static_cast<int>(candidates.size()));
  var_tangent_offset_.push_back(0);
  var_ambient_offset_.push_back(0);
  for (const int old_var : order) {
    const int p = candidates[static_cast<std::size_t>(old_var)];
    const ParameterBlockId id{p};
    param_of_var_.push_back(p);
    var_tangent_offset_.push_back(var_tangent_offset_.back() + problem.parameter_block_tangent_size(id));
    var_ambient_offset_.push_back(var_ambient_offset_.back() + problem.parameter_block_ambient_size(id));
  }
  for (std::size_t v = 0; v < param_of_var_.size(); ++v) var_of_param_[static_cast<std::size_t>(param_of_var_[v])] = static_cast<int>(v);
  num_tangent_ = var_tangent_offset_.back();

  const int nr = problem.num_residual_blocks();
  residuals_.resize(static_cast<std::size_t>(nr));
  for (int r = 0; r < nr; ++r) {
    const ResidualBlockId rid{r};
    ResidualLayout& lay = residuals_[static_cast<std::size_t>(r)];
    lay.dim = problem.residual_block_dim(rid);
    lay.first = static_cast<int>(parameter_pointers_.size());
    const auto blocks = problem.residual_block_parameters(rid);
    lay.num_blocks = static_cast<int>(blocks.size());
    lay.residual_offset = residual_storage_;
    residual_storage_ += lay.dim;
    int max_t = 0;
    for (const ParameterBlockId b : blocks) {
      parameter_pointers_.push_back(problem.parameter_block_values(b));
      const int v = var_of_param_[static_cast<std::size_t>(b.index)];
      const int t = problem.parameter_block_tangent_size(b);
      block_var_.push_back(v);
      block_tangent_.push_back(t);
      max_t = std::max(max_t, t);
      if (v >= 0) {
        jacobian_offset_.push_back(jacobian_storage_);
        jacobian_storage_ += static_cast<std::int64_t>(lay.dim) * t;
      } else {
        jacobian_offset_.push_back(-1);
      }
    }
    max_scratch_ = std::max(max_scratch_, lay.dim * std::max(1, max_t));
    information_scale_.push_back(scaled_identity_factor(problem.residual_block_sqrt_information(rid)));
  }
  num_chunks_ = std::max(1, (nr + kResidualsPerChunk - 1) / kResidualsPerChunk);
}

void Program::init_buffer(EvaluationBuffer& buffer) const {
  buffer.residuals.assign(static_cast<std::size_t>(residual_storage_), 0.0);
  buffer.jacobians.assign(static_cast<std::size_t>(jacobian_storage_), 0.0);
  buffer.cost.assign(residuals_.size(), 0.0);
  buffer.status.assign(residuals_.size(), EvalStatus::kOk);
  buffer.jacobian_pointers.assign(jacobian_offset_.size(), nullptr);
  for (std::size_t k = 0; k < jacobian_offset_.size(); ++k) {
    if (jacobian_offset_[k] >= 0) buffer.jacobian_pointers[k] = buffer.jacobians.data() + jacobian_offset_[k];
  }
}

void Program::evaluate_residual(int r, EvaluationBuffer& buffer, bool with_jacobians, double* scratch) const {
  const ResidualLayout& lay = residuals_[static_cast<std::size_t>(r)];
  const ResidualBlockId rid{r};
  const int m = lay.dim;
  double* res = buffer.residuals.data() + lay.residual_offset;
  double* const* jac = with_jacobians ? buffer.jacobian_pointers.data() + lay.first : nullptr;
  EvalStatus& status = buffer.status[static_cast<std::size_t>(r)];
  buffer.cost[static_cast<std::size_t>(r)] = 0.0;
  if (!problem_->residual_block_function(rid).evaluate(parameter_pointers_.data() + lay.first, res, jac)) {
    status = EvalStatus::kReturnedFalse;
    return;
  }
  if (!finite_range(res, m)) {
    status = EvalStatus::kNonFiniteResidual;
    return;
  }
  if (with_jacobians) {
    for (int k = 0; k < lay.num_blocks; ++k) {
      if (jac[k] && !finite_range(jac[k], static_cast<std::int64_t>(m) * block_tangent_[static_cast<std::size_t>(lay.first + k)])) {
        status = EvalStatus::kNonFiniteJacobian;
        return;
      }
    }
  }
  // Weighting by S: r ← S r, J ← S J (coefficient-based products, no allocation).
  const double scale = information_scale_[static_cast<std::size_t>(r)];
  if (scale != 0.0 && !std::isnan(scale)) {
    // S = s · 1: the same values as the product below (the zero terms add exactly nothing).
    for (int i = 0; i < m; ++i) res[i] *= scale;
    if (with_jacobians) {
      for (int k = 0; k < lay.num_blocks; ++k) {
        if (!jac[k]) continue;
        const std::int64_t n = static_cast<std::int64_t>(m) * block_tangent_[static_cast<std::size_t>(lay.first + k)];
        for (std::int64_t e = 0; e < n; ++e) jac[k][e] *= scale;
      }
    }
  } else if (std::isnan(scale)) {
    const Eigen::MatrixXd& s_info = problem_->residual_block_sqrt_information(rid);
    Eigen::Map<Eigen::VectorXd> rv(res, m);
    Eigen::Map<Eigen::VectorXd> tmp(scratch, m);
    tmp = rv;
    rv = s_info.lazyProduct(tmp);
    if (with_jacobians) {
      for (int k = 0; k < lay.num_blocks; ++k) {
        if (!jac[k]) continue;
        const int t = block_tangent_[static_cast<std::size_t>(lay.first + k)];
        RowMajorMap jm(jac[k], m, t);
        RowMajorMap jt(scratch, m, t);
        jt = jm;
        jm = s_info.lazyProduct(jt);
      }
    }
  }
  double sq = 0.0;
  for (int i = 0; i < m; ++i) sq += res[i] * res[i];
  const LossFunction* loss = problem_->residual_block_loss(rid);
  if (loss) {
    double rho[3];
    loss->evaluate(sq, rho);
    const RobustCorrection corr(sq, rho);
    if (with_jacobians) {
      for (int k = 0; k < lay.num_blocks; ++k) {
        if (jac[k]) corr.correct_jacobian(m, block_tangent_[static_cast<std::size_t>(lay.first + k)], res, jac[k]);
      }
    }
    corr.correct_residual(m, res);
    buffer.cost[static_cast<std::size_t>(r)] = 0.5 * rho[0];
  } else {
    buffer.cost[static_cast<std::size_t>(r)] = 0.5 * sq;
  }
  status = std::isfinite(buffer.cost[static_cast<std::size_t>(r)]) ? EvalStatus::kOk : EvalStatus::kNonFiniteCost;
}

std::string at_iteration(int iteration) {
  if (iteration < 0) return {};
  if (iteration == 0) return " at the initial point (iteration 0)";
  return " at iteration " + std::to_string(iteration);
}

EvaluationResult Program::evaluate(EvaluationBuffer& buffer, bool with_jacobians, ThreadPool& pool, int iteration) {
  if (static_cast<int>(scratch_.size()) < pool.num_threads()) {
    scratch_.assign(static_cast<std::size_t>(pool.num_threads()),
                    std::vector<double>(static_cast<std::size_t>(std::max(1, max_scratch_))));
  }
  problem_->prepare_for_evaluation(with_jacobians);  // EvaluationCallback: per-state work, this thread
  const int nr = num_residual_blocks();
  pool.parallel_for(num_chunks_, [&](int chunk, int thread) {
    const int begin = chunk * kResidualsPerChunk;
    const int end = std::min(nr, begin + kResidualsPerChunk);
    double* scratch = scratch_[static_cast<std::size_t>(thread)].data();
    for (int r = begin; r < end; ++r) evaluate_residual(r, buffer, with_jacobians, scratch);
  });
  EvaluationResult result;
  for (int r = 0; r < nr; ++r) {
    if (buffer.status[static_cast<std::size_t>(r)] != EvalStatus::kOk) {
      result.ok = false;
      result.failed_residual = r;
      const ResidualLayout& lay = residuals_[static_cast<std::size_t>(r)];
      const double* res = buffer.residuals.data() + lay.residual_offset;
      std::string what = problem_->describe_residual_block(ResidualBlockId{r});
      switch (buffer.status[static_cast<std::size_t>(r)]) {
        case EvalStatus::kReturnedFalse: what += ": evaluate() returned false"; break;
        case EvalStatus::kNonFiniteResidual: {
          int i = 0;
          while (i < lay.dim && std::isfinite(res[i])) ++i;
          what += ": residual[" + std::to_string(i) + "] = " + format_double(res[i]) + " is not finite";
          break;
        }
        case EvalStatus::kNonFiniteJacobian: {
          what += ": non-finite Jacobian";
          for (int k = 0; k < lay.num_blocks; ++k) {
            const double* j = buffer.jacobian_pointers[static_cast<std::size_t>(lay.first + k)];
            const std::int64_t n = static_cast<std::int64_t>(lay.dim) * block_tangent_[static_cast<std::size_t>(lay.first + k)];
            if (!j) continue;
            for (std::int64_t e = 0; e < n; ++e) {
              if (!std::isfinite(j[e])) {
                what += " (block " + std::to_string(k) + ", entry " + std::to_string(e) + " = " +
                        format_double(j[e]) + ")";
                k = lay.num_blocks;
                break;
              }
            }
          }
          break;
        }
        case EvalStatus::kNonFiniteCost:
          what += ": robust cost " + format_double(2.0 * buffer.cost[static_cast<std::size_t>(r)]) + " is not finite";
          break;
        case EvalStatus::kOk: break;
      }
      result.failure = what + at_iteration(iteration);
      return result;
    }
    result.cost += buffer.cost[static_cast<std::size_t>(r)];
  }
  if (!std::isfinite(result.cost)) {
    result.ok = false;
    result.failure = "total cost " + format_double(result.cost) + " is not finite (overflow)" + at_iteration(iteration);
  }
  return result;
}

void Program::save_state(std::vector<double>& backup) const {
  backup.resize(static_cast<std::size_t>(var_ambient_offset_.back()));
  for (int v = 0; v < num_variables(); ++v) {
    const ParameterBlockId id{param_of_var_[static_cast<std::size_t>(v)]};
    const std::int64_t off = var_ambient_offset_[static_cast<std::size_t>(v)];
    std::memcpy(backup.data() + off, problem_->parameter_block_values(id),
                sizeof(double) * static_cast<std::size_t>(var_ambient_offset_[static_cast<std::size_t>(v) + 1] - off));
  }
}

void Program::restore_state(const std::vector<double>& backup) const {
  for (int v = 0; v < num_variables(); ++v) {
    const ParameterBlockId id{param_of_var_[static_cast<std::size_t>(v)]};
    const std::int64_t off = var_ambient_offset_[static_cast<std::size_t>(v)];
    std::memcpy(problem_->parameter_block_values(id), backup.data() + off,
                sizeof(double) * static_cast<std::size_t>(var_ambient_offset_[static_cast<std::size_t>(v) + 1] - off));
  }
}

void Program::apply_step(const double* delta) const {
  for (int v = 0; v < num_variables(); ++v) {
    const ParameterBlockId id{param_of_var_[static_cast<std::size_t>(v)]};
    double* x = problem_->parameter_block_values(id);
    const double* d = delta + var_tangent_offset_[static_cast<std::size_t>(v)];
    if (const Manifold* m = problem_->parameter_block_manifold(id)) {
      m->plus(x, d, x);
    } else {
      const int n = problem_->parameter_block_ambient_size(id);
      for (int i = 0; i < n; ++i) x[i] += d[i];
    }
  }
}

double Program::state_norm() const {
  double sq = 0.0;
  for (int v = 0; v < num_variables(); ++v) {
    const ParameterBlockId id{param_of_var_[static_cast<std::size_t>(v)]};
    const double* x = problem_->parameter_block_values(id);
    const int n = problem_->parameter_block_ambient_size(id);
    for (int i = 0; i < n; ++i) sq += x[i] * x[i];
  }
  return std::sqrt(sq);
}

}  // namespace ctopt::detail

#include "program.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>

#include <Eigen/Core>

#include "ctopt/core/format.hpp"
#include "ctopt/solver/robust_correction.hpp"
#include "normal_equations.hpp"
#include "ordering.hpp"

namespace ctopt::detail {
namespace {

using RowMajorMap = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;
using Clock = std::chrono::steady_clock;

/// True if p[0 … n) are all finite. A double is not finite iff its exponent field is all ones;
/// adding 1 to that field then carries into the sign bit, so one integer add, and, or per value
/// (vectorized, no branch per value) tells it for the whole range.
bool finite_range(const double* p, std::int64_t n) {
  constexpr std::uint64_t kExponent = 0x7ff0000000000000ull;
  constexpr std::uint64_t kExponentOne = 0x0010000000000000ull;
  std::uint64_t carry = 0;
  for (std::int64_t i = 0; i < n; ++i) {
    std::uint64_t bits;
    std::memcpy(&bits, p + i, sizeof bits);
    carry |= (bits & kExponent) + kExponentOne;
  }
  return (carry >> 63) == 0;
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

void Program::chunk_pairs(int c, std::vector<std::int64_t>& keys) const {
  const std::int64_t nvc = chunk_num_vars(c);
  keys.clear();
  std::vector<int> tuple, previous;  // set-up only: allocating here is fine
  for (int q = chunk_begin(c); q < chunk_end(c); ++q) {
    const int r = chunk_residual(q);
    tuple.clear();
    for (int k = 0; k < residual_num_blocks(r); ++k) {
      if (block_local_var(r, k) >= 0) tuple.push_back(block_local_var(r, k));
    }
    if (tuple == previous) continue;  // consecutive blocks on the same variables add no pair
    for (const int a : tuple) {
      for (const int b : tuple) {
        if (a <= b) keys.push_back(a * nvc + b);
      }
    }
    previous.swap(tuple);
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
}

void Program::build_chunks() {
  const Problem& problem = *problem_;
  block_local_var_.assign(static_cast<std::size_t>(reference_ptr_.back()), -1);
  chunk_var_ptr_.assign(1, 0);
  chunk_var_ptr_.reserve(static_cast<std::size_t>(num_chunks_) + 1);
  chunk_vars_.clear();
  std::vector<int> vars;
  for (int c = 0; c < num_chunks_; ++c) {
    vars.clear();
    for (int q = chunk_begin(c); q < chunk_end(c); ++q) {
      for (const ParameterBlockId b : problem.residual_block_parameters(ResidualBlockId{chunk_residual(q)})) {
        const int v = var_of_param_[static_cast<std::size_t>(b.index)];
        if (v >= 0) vars.push_back(v);
      }
    }
    std::sort(vars.begin(), vars.end());
    vars.erase(std::unique(vars.begin(), vars.end()), vars.end());
    chunk_vars_.insert(chunk_vars_.end(), vars.begin(), vars.end());
    chunk_var_ptr_.push_back(static_cast<int>(chunk_vars_.size()));
    for (int q = chunk_begin(c); q < chunk_end(c); ++q) {
      const int r = chunk_residual(q);
      const auto blocks = problem.residual_block_parameters(ResidualBlockId{r});
      for (std::size_t k = 0; k < blocks.size(); ++k) {
        const int v = var_of_param_[static_cast<std::size_t>(blocks[k].index)];
        if (v < 0) continue;
        block_local_var_[static_cast<std::size_t>(reference_ptr_[static_cast<std::size_t>(r)]) + k] =
            static_cast<int>(std::lower_bound(vars.begin(), vars.end(), v) - vars.begin());
      }
    }
  }
  chunk_vars_.shrink_to_fit();
}

Program::Program(const Problem& problem) : problem_(&problem) {
  const std::vector<int> variable_params = collect_variable_blocks();
  index_references();
  build_chunks();  // in residual order and the numbering of variable_params, for the block order
  number_variables(variable_params, fill_reducing_block_order(*this, static_cast<int>(variable_params.size())));
  evaluation_order_ = band_order(problem, var_of_param_, num_variables());
  build_chunks();
  size_scratch();
}

std::vector<int> Program::collect_variable_blocks() {
  const Problem& problem = *problem_;
  const int np = problem.num_parameter_blocks();
  var_of_param_.assign(static_cast<std::size_t>(np), -1);
  param_values_.resize(static_cast<std::size_t>(np));
  for (int p = 0; p < np; ++p) param_values_[static_cast<std::size_t>(p)] = problem.parameter_block_values(ParameterBlockId{p});
  std::vector<int> variable_params;
  for (int p = 0; p < np; ++p) {
    const ParameterBlockId id{p};
    if (problem.is_parameter_block_constant(id) || problem.parameter_block_num_residuals(id) == 0) continue;
    var_of_param_[static_cast<std::size_t>(p)] = static_cast<int>(variable_params.size());
    variable_params.push_back(p);
  }
  return variable_params;
}

void Program::index_references() {
  const Problem& problem = *problem_;
  const int nr = problem.num_residual_blocks();
  num_chunks_ = std::max(1, (nr + kResidualsPerChunk - 1) / kResidualsPerChunk);
  reference_ptr_.reserve(static_cast<std::size_t>(nr) + 1);
  reference_ptr_.push_back(0);
  for (int r = 0; r < nr; ++r) {
    const int nb = static_cast<int>(problem.residual_block_parameters(ResidualBlockId{r}).size());
    reference_ptr_.push_back(reference_ptr_.back() + nb);
    max_blocks_ = std::max(max_blocks_, nb);
  }
  evaluation_order_.resize(static_cast<std::size_t>(nr));
  for (int r = 0; r < nr; ++r) evaluation_order_[static_cast<std::size_t>(r)] = r;
}

void Program::number_variables(const std::vector<int>& variable_params, const std::vector<int>& block_order) {
  const Problem& problem = *problem_;
  var_tangent_offset_.push_back(0);
  var_ambient_offset_.push_back(0);
  for (const int old_var : block_order) {
    const int p = variable_params[static_cast<std::size_t>(old_var)];
    const ParameterBlockId id{p};
    param_of_var_.push_back(p);
    var_tangent_offset_.push_back(var_tangent_offset_.back() + problem.parameter_block_tangent_size(id));
    var_ambient_offset_.push_back(var_ambient_offset_.back() + problem.parameter_block_ambient_size(id));
  }
  for (std::size_t v = 0; v < param_of_var_.size(); ++v) var_of_param_[static_cast<std::size_t>(param_of_var_[v])] = static_cast<int>(v);
  num_tangent_ = var_tangent_offset_.back();
}

void Program::size_scratch() {
  const Problem& problem = *problem_;
  information_scale_.assign(static_cast<std::size_t>(num_residual_blocks()), 0.0);
  for (int c = 0; c < num_chunks_; ++c) {
    std::int64_t res = 0, jac = 0;
    for (int q = chunk_begin(c); q < chunk_end(c); ++q) {
      const int r = chunk_residual(q);
      const ResidualBlockId rid{r};
      const int m = problem.residual_block_dim(rid);
      res += m;
      int max_t = 0;
      for (int k = 0; k < residual_num_blocks(r); ++k) {
        const int local = block_local_var(r, k);
        if (local < 0) continue;
        const int v = chunk_var(c, local);
        jac += static_cast<std::int64_t>(m) * var_tangent_size(v);
        max_t = std::max(max_t, var_tangent_size(v));
      }
      max_product_ = std::max(max_product_, m * std::max(1, max_t));
      information_scale_[static_cast<std::size_t>(r)] = scaled_identity_factor(problem.residual_block_sqrt_information(rid));
    }
    const std::int64_t nvc = chunk_num_vars(c);
    if (nvc <= kDenseSlotTableVars) max_slot_table_ = std::max(max_slot_table_, nvc * nvc);
    max_chunk_residuals_ = std::max(max_chunk_residuals_, res);
    max_chunk_jacobians_ = std::max(max_chunk_jacobians_, jac);
  }
  outcomes_.resize(static_cast<std::size_t>(num_chunks_));
}

Program::Status Program::evaluate_residual(int r, int m, double* res, double* const* jac, ChunkScratch& scratch,
                                           double& cost) const {
  const ResidualBlockId rid{r};
  const int nb = residual_num_blocks(r);
  const int* tangents = scratch.tangents.data();
  cost = 0.0;
  if (!problem_->residual_block_function(rid).evaluate(scratch.parameters.data(), res, jac)) return Status::kReturnedFalse;
  if (!finite_range(res, m)) return Status::kNonFiniteResidual;
  if (jac) {
    for (int k = 0; k < nb; ++k) {
      if (jac[k] && !finite_range(jac[k], static_cast<std::int64_t>(m) * tangents[k])) return Status::kNonFiniteJacobian;
    }
  }
  // Weighting by S: r ← S r, J ← S J (coefficient-based products, no allocation).
  const double scale = information_scale_[static_cast<std::size_t>(r)];
  if (scale != 0.0 && !std::isnan(scale)) {
    // S = s · 1: the same values as the product below (the zero terms add exactly nothing).
    for (int i = 0; i < m; ++i) res[i] *= scale;
    if (jac) {
      for (int k = 0; k < nb; ++k) {
        if (!jac[k]) continue;
        const std::int64_t n = static_cast<std::int64_t>(m) * tangents[k];
        for (std::int64_t e = 0; e < n; ++e) jac[k][e] *= scale;
      }
    }
  } else if (std::isnan(scale)) {
    const Eigen::MatrixXd& s_info = problem_->residual_block_sqrt_information(rid);
    Eigen::Map<Eigen::VectorXd> rv(res, m);
    Eigen::Map<Eigen::VectorXd> tmp(scratch.product.data(), m);
    tmp = rv;
    rv = s_info.lazyProduct(tmp);
    if (jac) {
      for (int k = 0; k < nb; ++k) {
        if (!jac[k]) continue;
        RowMajorMap jm(jac[k], m, tangents[k]);
        RowMajorMap jt(scratch.product.data(), m, tangents[k]);
        jt = jm;
        jm = s_info.lazyProduct(jt);
      }
    }
  }
  double sq = 0.0;
  for (int i = 0; i < m; ++i) sq += res[i] * res[i];
  if (const LossFunction* loss = problem_->residual_block_loss(rid)) {
    double rho[3];
    loss->evaluate(sq, rho);
    const RobustCorrection corr(sq, rho);
    if (jac) {
      for (int k = 0; k < nb; ++k) {
        if (jac[k]) corr.correct_jacobian(m, tangents[k], res, jac[k]);
      }
    }
    corr.correct_residual(m, res);
    cost = 0.5 * rho[0];
  } else {
    cost = 0.5 * sq;
  }
  return std::isfinite(cost) ? Status::kOk : Status::kNonFiniteCost;
}

std::string Program::describe_failure(int r, Status status, const double* res, double* const* jac, double cost) const {
  const ResidualBlockId rid{r};
  const int m = problem_->residual_block_dim(rid);
  std::string what = problem_->describe_residual_block(rid);
  switch (status) {
    case Status::kReturnedFalse: what += ": evaluate() returned false"; break;
    case Status::kNonFiniteResidual: {
      int i = 0;
      while (i < m && std::isfinite(res[i])) ++i;
      what += ": residual[" + std::to_string(i) + "] = " + format_double(res[i]) + " is not finite";
      break;
    }
    case Status::kNonFiniteJacobian: {
      what += ": non-finite Jacobian";
      const auto blocks = problem_->residual_block_parameters(rid);
      for (std::size_t k = 0; k < blocks.size(); ++k) {
        if (!jac[k]) continue;
        const std::int64_t n = static_cast<std::int64_t>(m) * problem_->parameter_block_tangent_size(blocks[k]);
        const std::int64_t e = std::find_if(jac[k], jac[k] + n, [](double x) { return !std::isfinite(x); }) - jac[k];
        if (e < n) {
          what += " (block " + std::to_string(k) + ", entry " + std::to_string(e) + " = " + format_double(jac[k][e]) + ")";
          break;
        }
      }
      break;
    }
    case Status::kNonFiniteCost: what += ": robust cost " + format_double(2.0 * cost) + " is not finite"; break;
    case Status::kOk: break;
  }
  return what;
}

void Program::evaluate_chunk(int c, NormalEquations* normal, ChunkScratch& scratch, ChunkOutcome& outcome) const {
  const auto t0 = Clock::now();
  outcome.cost = 0.0;
  outcome.failed_residual = -1;
  outcome.accumulation_seconds = 0.0;
  double* res = scratch.residuals.data();
  double* jac = scratch.jacobians.data();
  for (int q = chunk_begin(c); q < chunk_end(c); ++q) {
    const int r = chunk_residual(q);
    const ResidualBlockId rid{r};
    const int m = problem_->residual_block_dim(rid);
    scratch.dims[static_cast<std::size_t>(q - chunk_begin(c))] = m;
    const auto blocks = problem_->residual_block_parameters(rid);
    for (std::size_t k = 0; k < blocks.size(); ++k) {
      scratch.parameters[k] = param_values_[static_cast<std::size_t>(blocks[k].index)];
      const int local = block_local_var(r, static_cast<int>(k));
      const int t = local < 0 ? 0 : var_tangent_size(chunk_var(c, local));
      scratch.tangents[k] = t;
      if (normal && t > 0) {
        scratch.jacobian_pointers[k] = jac;
        jac += static_cast<std::int64_t>(m) * t;
      } else {
        scratch.jacobian_pointers[k] = nullptr;
      }
    }
    double* const* jp = normal ? scratch.jacobian_pointers.data() : nullptr;
    double cost = 0.0;
    const Status status = evaluate_residual(r, m, res, jp, scratch, cost);
    if (status != Status::kOk) {
      // The chunk is not in index order: go on to find its failing block of lowest index.
      if (outcome.failed_residual < 0 || r < outcome.failed_residual) {
        outcome.failed_residual = r;
        outcome.failure = describe_failure(r, status, res, jp, cost);
      }
    } else {
      outcome.cost += cost;
    }
    res += m;
  }
  const auto t1 = Clock::now();
  outcome.evaluation_seconds = std::chrono::duration<double>(t1 - t0).count();
  if (normal && outcome.failed_residual < 0) {
    normal->accumulate_chunk(c, scratch);
    outcome.accumulation_seconds = std::chrono::duration<double>(Clock::now() - t1).count();
  }
}

std::string Program::describe_tangent_column(int c) const {
  for (int v = 0; v < num_variables(); ++v) {
    if (c < var_tangent_offset(v) + var_tangent_size(v)) {
      return "tangent coordinate " + std::to_string(c - var_tangent_offset(v)) + " of parameter block " +
             std::to_string(param_of_var(v));
    }
  }
  return "column " + std::to_string(c);
}

std::string at_iteration(int iteration) {
  if (iteration < 0) return {};
  if (iteration == 0) return " at the initial point (iteration 0)";
  return " at iteration " + std::to_string(iteration);
}

EvaluationResult Program::evaluate(NormalEquations* normal, ThreadPool& pool, int iteration) {
  if (static_cast<int>(scratch_.size()) < pool.num_threads()) {
    scratch_.resize(static_cast<std::size_t>(pool.num_threads()));
    for (ChunkScratch& s : scratch_) {
      s.residuals.resize(static_cast<std::size_t>(std::max<std::int64_t>(1, max_chunk_residuals_)));
      s.jacobians.resize(static_cast<std::size_t>(std::max<std::int64_t>(1, max_chunk_jacobians_)));
      s.parameters.resize(static_cast<std::size_t>(max_blocks_));
      s.jacobian_pointers.resize(static_cast<std::size_t>(max_blocks_));
      s.tangents.resize(static_cast<std::size_t>(max_blocks_));
      s.product.resize(static_cast<std::size_t>(max_product_));
      s.pair_slots.resize(static_cast<std::size_t>(max_blocks_) * static_cast<std::size_t>(max_blocks_));
      s.pair_locals.resize(static_cast<std::size_t>(max_blocks_));
      s.locals.resize(static_cast<std::size_t>(max_blocks_));
      s.block_offsets.resize(static_cast<std::size_t>(max_blocks_));
      s.dims.resize(static_cast<std::size_t>(kResidualsPerChunk));
      s.slot_table.resize(static_cast<std::size_t>(max_slot_table_));
    }
  }
  if (normal) {
    const auto need = static_cast<std::size_t>(normal->scratch_block_size());
    for (ChunkScratch& s : scratch_) {
      if (s.chunk_blocks.size() < need) s.chunk_blocks.resize(need);  // once per solve
    }
  }
  problem_->prepare_for_evaluation(normal != nullptr);  // EvaluationCallback: per-state work, this thread
  pool.parallel_for(num_chunks_, [&](int chunk, int thread) {
    evaluate_chunk(chunk, normal, scratch_[static_cast<std::size_t>(thread)], outcomes_[static_cast<std::size_t>(chunk)]);
  });
  EvaluationResult result;
  const ChunkOutcome* failed = nullptr;  // the failing block of lowest index
  for (const ChunkOutcome& o : outcomes_) {
    result.evaluation_cpu_seconds += o.evaluation_seconds;
    result.accumulation_cpu_seconds += o.accumulation_seconds;
    if (o.failed_residual >= 0 && (!failed || o.failed_residual < failed->failed_residual)) failed = &o;
    result.cost += o.cost;
  }
  if (failed) {
    result.ok = false;
    result.failed_residual = failed->failed_residual;
    result.failure = failed->failure + at_iteration(iteration);
    return result;
  }
  if (!std::isfinite(result.cost)) {
    result.ok = false;
    result.failure = "total cost " + format_double(result.cost) + " is not finite (overflow)" + at_iteration(iteration);
  }
  return result;
}

std::int64_t Program::storage_bytes() const {
  std::int64_t bytes = capacity_bytes(param_values_) + capacity_bytes(var_of_param_) + capacity_bytes(param_of_var_) +
                       capacity_bytes(var_tangent_offset_) + capacity_bytes(var_ambient_offset_) +
                       capacity_bytes(reference_ptr_) + capacity_bytes(evaluation_order_) + capacity_bytes(block_local_var_) +
                       capacity_bytes(chunk_var_ptr_) + capacity_bytes(chunk_vars_) +
                       capacity_bytes(information_scale_) + capacity_bytes(outcomes_) + capacity_bytes(scratch_);
  for (const ChunkScratch& s : scratch_) {
    bytes += capacity_bytes(s.residuals) + capacity_bytes(s.jacobians) + capacity_bytes(s.parameters) +
             capacity_bytes(s.jacobian_pointers) + capacity_bytes(s.tangents) + capacity_bytes(s.locals) +
             capacity_bytes(s.block_offsets) + capacity_bytes(s.dims) +
             capacity_bytes(s.product) + capacity_bytes(s.pair_slots) + capacity_bytes(s.pair_locals) +
             capacity_bytes(s.slot_table) + capacity_bytes(s.chunk_blocks);
  }
  return bytes;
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

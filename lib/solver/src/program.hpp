// Internal: the fixed layout of one solve and the parallel residual evaluator.
//
// Program is built once from a Problem. Variable blocks (not constant, touched by a residual)
// are numbered 0 … num_variables − 1 in a fill-reducing order (AMD on the block graph, so the
// linear solver can factorize H as laid out) and get contiguous tangent
// offsets (the columns of J and of H) and ambient offsets (the backup copy used to restore a
// rejected step). Each residual block gets its own slice of an EvaluationBuffer: m residual
// values and one row-major m × t Jacobian block per VARIABLE block it touches (constant blocks get
// a nullptr Jacobian). Evaluation writes only the residual's own slices, so it runs in parallel
// over fixed chunks and the results are bit-identical for any thread count.
//
// After evaluate(), each slice holds the CORRECTED weighted residual r̃ and Jacobian J̃
// (sqrt-information applied, then the robust correction), and cost[r] = ½ ρ(|S r|²).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ctopt/solver/problem.hpp"
#include "thread_pool.hpp"

namespace ctopt::detail {

/// Why a residual block failed to evaluate.
enum class EvalStatus : std::uint8_t { kOk, kReturnedFalse, kNonFiniteResidual, kNonFiniteJacobian, kNonFiniteCost };

struct EvaluationBuffer {
  std::vector<double> residuals;
  std::vector<double> jacobians;
  std::vector<double> cost;                 // per residual block
  std::vector<EvalStatus> status;           // per residual block
  std::vector<double*> jacobian_pointers;   // flat, per (residual, block); nullptr for constants
};

/// Result of evaluating all residual blocks.
struct EvaluationResult {
  bool ok = true;
  int failed_residual = -1;     // first failing residual block (lowest index)
  std::string failure;          // description naming the block and the bad value
  double cost = 0.0;            // Σ cost[r] in residual order
};

/// " at iteration N" / " at the initial point (iteration 0)" / "" for N < 0.
std::string at_iteration(int iteration);

class Program {
 public:
  explicit Program(const Problem& problem);

  const Problem& problem() const { return *problem_; }
  int num_variables() const { return static_cast<int>(param_of_var_.size()); }
  int num_tangent() const { return num_tangent_; }
  int num_residual_blocks() const { return static_cast<int>(residuals_.size()); }

  int var_tangent_offset(int v) const { return var_tangent_offset_[static_cast<std::size_t>(v)]; }
  int var_tangent_size(int v) const {
    return var_tangent_offset_[static_cast<std::size_t>(v) + 1] - var_tangent_offset_[static_cast<std::size_t>(v)];
  }
  int param_of_var(int v) const { return param_of_var_[static_cast<std::size_t>(v)]; }
  /// Variable index of a parameter block, −1 if constant or untouched.
  int var_of_param(int p) const { return var_of_param_[static_cast<std::size_t>(p)]; }

  struct ResidualLayout {
    int dim = 0;
    int first = 0;        // into the flat per-(residual, block) arrays
    int num_blocks = 0;
    std::int64_t residual_offset = 0;
  };
  const ResidualLayout& residual(int r) const { return residuals_[static_cast<std::size_t>(r)]; }
  /// Variable index of the k-th block of residual r (−1 if constant).
  int block_var(int r, int k) const { return block_var_[static_cast<std::size_t>(residual(r).first + k)]; }
  /// Offset of the k-th block's Jacobian in EvaluationBuffer::jacobians (−1 if constant).
  std::int64_t block_jacobian_offset(int r, int k) const {
    return jacobian_offset_[static_cast<std::size_t>(residual(r).first + k)];
  }

  /// Allocates a buffer for this layout (once per solve).
  void init_buffer(EvaluationBuffer& buffer) const;
  /// Evaluates all residual blocks at the current parameter values into buffer (Jacobians only if
  /// with_jacobians). Parallel over fixed chunks; deterministic. A failure message names the
  /// first failing block by index and name (Problem::describe_residual_block), the bad value, and
  /// ends with " at iteration N" (" at the initial point (iteration 0)" for 0; nothing if N < 0).
  EvaluationResult evaluate(EvaluationBuffer& buffer, bool with_jacobians, ThreadPool& pool, int iteration = -1);

  /// Copies the ambient values of all variable blocks into / back from `backup`.
  void save_state(std::vector<double>& backup) const;
  void restore_state(const std::vector<double>& backup) const;
  /// Applies x_v ← x_v ⊞ δ_v to every variable block (δ stacked by tangent offsets).
  void apply_step(const double* delta) const;
  /// |x|₂ over the ambient values of the variable blocks.
  double state_norm() const;

 private:
  void evaluate_residual(int r, EvaluationBuffer& buffer, bool with_jacobians, double* scratch) const;

  const Problem* problem_;
  std::vector<int> var_of_param_;
  std::vector<int> param_of_var_;
  std::vector<int> var_tangent_offset_;  // num_variables + 1
  std::vector<std::int64_t> var_ambient_offset_;  // num_variables + 1
  int num_tangent_ = 0;
  std::vector<ResidualLayout> residuals_;
  std::vector<const double*> parameter_pointers_;  // flat per (residual, block)
  std::vector<int> block_var_;
  std::vector<int> block_tangent_;
  std::vector<std::int64_t> jacobian_offset_;
  // Per residual block: s if its sqrt-information is s · 1 (applied as a scale, bit-identical to the
  // product), 0 if it is empty (identity), NaN for a general matrix (applied as a product).
  std::vector<double> information_scale_;
  std::int64_t residual_storage_ = 0;
  std::int64_t jacobian_storage_ = 0;
  int max_scratch_ = 0;
  std::vector<std::vector<double>> scratch_;  // per thread
  int num_chunks_ = 1;
};

}  // namespace ctopt::detail

// Internal: the fixed layout of one solve and the parallel residual evaluator.
//
// Program is built once from a Problem. Variable blocks (not constant, touched by a residual)
// are numbered 0 … num_variables − 1 in a fill-reducing order (AMD on the block graph, so the
// linear solver can factorize H as laid out; ordering.hpp) and get contiguous tangent offsets (the
// columns of J and of H) and ambient offsets (the backup copy used to restore a rejected step).
//
// The residual blocks, in band order (ordering.hpp: sorted by the first variable block they
// touch), are split into fixed chunks of kResidualsPerChunk consecutive blocks. Each
// chunk knows the sorted list of the variable blocks its residual blocks touch, and each (residual,
// parameter block) reference stores only its LOCAL index in that list (−1 for a constant block).
// Evaluation streams: a thread evaluates one chunk into its own scratch (residual values and
// row-major m × t Jacobian blocks of that chunk only), and — when Jacobians are wanted — hands the
// chunk to NormalEquations::accumulate_chunk, which adds its J̃ᵀJ̃ and J̃ᵀr̃ to the blocks of H the
// chunk alone touches and to its own partials of the others. Nothing per residual block is stored
// between evaluations: no Jacobians, no residual vectors, no scatter lists. Every chunk writes only
// its own outputs and the partial sums are reduced in chunk order, so the results are
// bit-identical for any thread count.
//
// In the scratch, each residual is the CORRECTED weighted residual r̃ with Jacobian J̃
// (sqrt-information applied, then the robust correction), and its cost is ½ ρ(|S r|²).
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "capacity_bytes.hpp"
#include "ctopt/solver/problem.hpp"
#include "thread_pool.hpp"

namespace ctopt::detail {

class NormalEquations;

/// Residual blocks per evaluation chunk (fixed: the chunking never depends on the thread count).
inline constexpr int kResidualsPerChunk = 256;


/// Result of evaluating all residual blocks.
struct EvaluationResult {
  bool ok = true;
  int failed_residual = -1;     // first failing residual block (lowest index)
  std::string failure;          // description naming the block and the bad value
  double cost = 0.0;            // Σ over chunks (in chunk order) of Σ cost[r] in residual order
  /// CPU seconds, summed over chunks, spent evaluating residual blocks and spent adding their
  /// J̃ᵀJ̃, J̃ᵀr̃ to the chunk partials (the assembly share of the fused pass).
  double evaluation_cpu_seconds = 0.0;
  double accumulation_cpu_seconds = 0.0;
};

/// One thread's scratch for one chunk: residual values and Jacobian blocks of the chunk, stored in
/// residual order (residual r's values, then its variable blocks' m × t blocks, in block order).
struct ChunkScratch {
  std::vector<double> residuals;
  std::vector<double> jacobians;
  std::vector<const double*> parameters;  // one residual's parameter pointers
  std::vector<double*> jacobian_pointers;  // one residual's Jacobian pointers
  std::vector<int> tangents;              // one residual's (in accumulation: one group's) blocks' tangent sizes (0: constant)
  std::vector<int> locals;                // NormalEquations: one residual's local variable indices
  std::vector<int> block_offsets;         // NormalEquations: their column offsets in its Jacobian
  std::vector<int> dims;                  // the chunk's residual dimensions, in evaluation order
  std::vector<double> product;            // S·r, S·J for a general sqrt-information
  std::vector<std::int64_t> pair_slots;    // NormalEquations: slots of one residual's block pairs
  std::vector<int> pair_locals;           // NormalEquations: the local indices they were found for
  std::vector<std::int32_t> slot_table;   // NormalEquations: a chunk's slots by (local i, local j)
  std::vector<double> chunk_blocks;       // NormalEquations: a chunk's slot blocks while it accumulates
};

/// Chunks touching up to this many variable blocks look their slots up in a dense table.
inline constexpr int kDenseSlotTableVars = 512;

/// " at iteration N" / " at the initial point (iteration 0)" / "" for N < 0.
std::string at_iteration(int iteration);

class Program {
 public:
  explicit Program(const Problem& problem);

  const Problem& problem() const { return *problem_; }
  int num_variables() const { return static_cast<int>(param_of_var_.size()); }
  int num_tangent() const { return num_tangent_; }
  int num_residual_blocks() const { return static_cast<int>(reference_ptr_.size()) - 1; }
  int num_chunks() const { return num_chunks_; }
  int max_blocks_per_residual() const { return max_blocks_; }

  int var_tangent_offset(int v) const { return var_tangent_offset_[static_cast<std::size_t>(v)]; }
  int var_tangent_size(int v) const {
    return var_tangent_offset_[static_cast<std::size_t>(v) + 1] - var_tangent_offset_[static_cast<std::size_t>(v)];
  }
  int param_of_var(int v) const { return param_of_var_[static_cast<std::size_t>(v)]; }
  /// Variable index of a parameter block, −1 if constant or untouched.
  int var_of_param(int p) const { return var_of_param_[static_cast<std::size_t>(p)]; }
  /// "tangent coordinate k of parameter block p" for column c of H, "column c" if out of range
  /// (for messages; a linear search).
  std::string describe_tangent_column(int c) const;

  /// Chunk c is formed by the residual blocks chunk_residual(q), q in [chunk_begin(c), chunk_end(c)),
  /// evaluated in that order (the evaluation order: sorted by the first variable block touched).
  int chunk_begin(int c) const { return c * kResidualsPerChunk; }
  int chunk_end(int c) const { return std::min(num_residual_blocks(), (c + 1) * kResidualsPerChunk); }
  int chunk_residual(int q) const { return evaluation_order_[static_cast<std::size_t>(q)]; }
  /// The sorted variable blocks touched by chunk c: chunk_var(c, 0 … chunk_num_vars(c) − 1).
  int chunk_num_vars(int c) const {
    return chunk_var_ptr_[static_cast<std::size_t>(c) + 1] - chunk_var_ptr_[static_cast<std::size_t>(c)];
  }
  int chunk_var(int c, int local) const {
    return chunk_vars_[static_cast<std::size_t>(chunk_var_ptr_[static_cast<std::size_t>(c)] + local)];
  }
  /// Position of chunk c's first variable in the flat list of all chunks' variables.
  int chunk_var_base(int c) const { return chunk_var_ptr_[static_cast<std::size_t>(c)]; }
  int total_chunk_vars() const { return chunk_var_ptr_.back(); }
  /// The distinct pairs (local i ≤ local j) of chunk c's variable blocks that one of its residual
  /// blocks touches together, as sorted keys i · chunk_num_vars(c) + j (set-up only; allocates).
  void chunk_pairs(int c, std::vector<std::int64_t>& keys) const;
  /// Residual dimension and number of parameter blocks of residual block r.
  int residual_dim(int r) const { return problem_->residual_block_dim(ResidualBlockId{r}); }
  int residual_num_blocks(int r) const {
    return reference_ptr_[static_cast<std::size_t>(r) + 1] - reference_ptr_[static_cast<std::size_t>(r)];
  }
  /// Local index (in its chunk's variable list) of the k-th block of residual r, −1 if constant.
  int block_local_var(int r, int k) const {
    return block_local_var_[static_cast<std::size_t>(reference_ptr_[static_cast<std::size_t>(r)] + k)];
  }

  /// Evaluates all residual blocks at the current parameter values, in parallel over the fixed
  /// chunks; deterministic. With `normal` (not null), Jacobians are evaluated too and every chunk
  /// is added to normal's chunk partials (NormalEquations::accumulate_chunk; call reduce() after
  /// a successful evaluation); without, only the cost. A failure message names the first failing
  /// block by index and name (Problem::describe_residual_block), the bad value, and ends with
  /// " at iteration N" (" at the initial point (iteration 0)" for 0; nothing if N < 0).
  EvaluationResult evaluate(NormalEquations* normal, ThreadPool& pool, int iteration = -1);

  /// Copies the ambient values of all variable blocks into / back from `backup`.
  void save_state(std::vector<double>& backup) const;
  void restore_state(const std::vector<double>& backup) const;
  /// Applies x_v ← x_v ⊞ δ_v to every variable block (δ stacked by tangent offsets).
  void apply_step(const double* delta) const;
  /// |x|₂ over the ambient values of the variable blocks.
  double state_norm() const;

  /// Bytes held by the layout tables and the per-thread scratch (capacity of the vectors).
  std::int64_t storage_bytes() const;

 private:
  /// Status of one residual evaluation; kOk or why it failed.
  enum class Status : std::uint8_t { kOk, kReturnedFalse, kNonFiniteResidual, kNonFiniteJacobian, kNonFiniteCost };
  struct ChunkOutcome {
    double cost = 0.0;
    double evaluation_seconds = 0.0;
    double accumulation_seconds = 0.0;
    int failed_residual = -1;
    std::string failure;  // assigned only on failure
  };
  /// Evaluates residual r into res / jac (jac null: no Jacobians); returns the status and its cost.
  Status evaluate_residual(int r, int m, double* res, double* const* jac, ChunkScratch& scratch, double& cost) const;
  std::string describe_failure(int r, Status status, const double* res, double* const* jac, double cost) const;
  void evaluate_chunk(int c, NormalEquations* normal, ChunkScratch& scratch, ChunkOutcome& outcome) const;
  // The phases of the constructor, in order.
  /// The variable blocks (not constant, touched by a residual block): var_of_param_ numbers them
  /// in parameter order; returns their parameter blocks in that order.
  std::vector<int> collect_variable_blocks();
  /// reference_ptr_ (each residual block's range of (residual, parameter block) references),
  /// max_blocks_, the chunk count, and the identity as the evaluation order.
  void index_references();
  /// Builds the chunks' variable lists and the local indices from evaluation_order_ and
  /// var_of_param_ (run twice: for the block order in the first numbering, then for good).
  void build_chunks();
  /// Numbers the variable blocks in `block_order` (block_order[k]: the variable, in the numbering
  /// of collect_variable_blocks, placed at position k) and gives them their tangent and ambient offsets.
  void number_variables(const std::vector<int>& variable_params, const std::vector<int>& block_order);
  /// The scratch sizes per thread and the kind of every residual block's sqrt-information.
  void size_scratch();

  const Problem* problem_;
  std::vector<double*> param_values_;  // per parameter block: its values (Problem::parameter_block_values)
  std::vector<int> var_of_param_;
  std::vector<int> param_of_var_;
  std::vector<int> var_tangent_offset_;  // num_variables + 1
  std::vector<std::int64_t> var_ambient_offset_;  // num_variables + 1
  int num_tangent_ = 0;
  std::vector<int> reference_ptr_;     // per residual block + 1: its first reference
  std::vector<int> evaluation_order_;  // the residual blocks in band order (ordering.hpp)
  std::vector<int> block_local_var_;   // per (residual, block) reference
  std::vector<int> chunk_var_ptr_;     // per chunk + 1
  std::vector<int> chunk_vars_;        // sorted variable blocks of each chunk
  // Per residual block: s if its sqrt-information is s · 1 (applied as a scale, bit-identical to the
  // product), 0 if it is empty (identity), NaN for a general matrix (applied as a product).
  std::vector<double> information_scale_;
  int max_blocks_ = 1;
  std::int64_t max_chunk_residuals_ = 0;
  std::int64_t max_chunk_jacobians_ = 0;
  int max_product_ = 1;
  std::int64_t max_slot_table_ = 1;
  int num_chunks_ = 1;
  std::vector<ChunkScratch> scratch_;      // per thread
  std::vector<ChunkOutcome> outcomes_;     // per chunk
};

}  // namespace ctopt::detail

/// \file
/// ctopt/solver/problem.hpp — a sparse nonlinear least-squares problem over parameter blocks.
///
/// The problem is
///
///     minimize  F(x) = ½ Σ_r ρ_r( |S_r r_r(x_{r,1}, …, x_{r,k})|² )
///
/// over the variable (non-constant) parameter blocks x_j, where each residual block r has a
/// ResidualFunction r_r, a square-root information matrix S_r (m × m; the residual's covariance is
/// (S_rᵀ S_r)⁻¹; empty = identity, i.e. plain least squares) and an optional robust loss ρ_r.
///
/// Parameter blocks (design variables):
///  * the user owns the memory (like Ceres): `values` must outlive the Problem and every solve;
///    the solver reads and writes it in place;
///  * each block has a dense index (ParameterBlockId::index = 0, 1, 2, … in order of addition)
///    and a Manifold defining its update (nullptr = Euclidean). Group-valued blocks use
///    LieGroupManifold<G> (left chart, ctopt/solver/lie_group_manifold.hpp);
///  * any block can be held constant; a block no residual touches is left untouched by solve().
/// Residual blocks get dense indices too (ResidualBlockId::index), and an optional name (e.g.
/// "sun reading at t = 17 s", given to add_residual_block or set_residual_block_name): every failure
/// message of solve() that names a residual block says "residual block 17 ('sun reading at t = 17 s')"
/// (just "residual block 17" for an unnamed one). A name is a string or a lazy one, a shared namer
/// and a key per block that make the string only when a message needs it
/// (ctopt/solver/residual_block_name.hpp); nothing is allocated or formatted per evaluation.
///
/// Per residual block the Problem keeps a 48-byte record (the function, its dimension, where its
/// parameter ids are, and indices into tables shared by runs of consecutive blocks: S and ρ, and
/// the namer) and 4 bytes per parameter id; a block whose S and ρ equal those of one of the last
/// few runs of blocks shares their stored copy (a sensor's readings usually do, and a quadrature
/// rule's alternating weights). storage_bytes() reports it.
///
/// Everything is validated when it is added; errors throw ctopt::InvalidArgument with a message
/// naming the offending value (unknown block id, size mismatches, duplicated blocks in one
/// residual, non-square or non-finite sqrt_information, non-finite parameter values, …).
/// Adding blocks is O(1) amortized (plus O(k) for a residual touching k blocks), so problems
/// with hundreds of thousands of blocks are cheap to build.
///
/// The Problem is not thread-safe for modification; solve() only reads its structure.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "ctopt/solver/evaluation_callback.hpp"
#include "ctopt/solver/loss_function.hpp"
#include "ctopt/solver/manifold.hpp"
#include "ctopt/solver/residual_block_name.hpp"
#include "ctopt/solver/residual_function.hpp"

namespace ctopt {

/// Dense index of a parameter block in its Problem (0, 1, 2, … in order of addition).
struct ParameterBlockId {
  int index = -1;  ///< position in order of addition; -1 = invalid
  /// Ordered by index.
  friend auto operator<=>(const ParameterBlockId&, const ParameterBlockId&) = default;
};

/// Dense index of a residual block in its Problem (0, 1, 2, … in order of addition).
struct ResidualBlockId {
  int index = -1;  ///< position in order of addition; -1 = invalid
  /// Ordered by index.
  friend auto operator<=>(const ResidualBlockId&, const ResidualBlockId&) = default;
};

/// A sparse nonlinear least-squares problem; see the header comment.
class Problem {
 public:
  Problem();
  ~Problem();
  /// Moves the blocks; the user memory they point to is not touched.
  Problem(Problem&&) noexcept;
  /// Move assignment, as the move constructor.
  Problem& operator=(Problem&&) noexcept;
  Problem(const Problem&) = delete;
  Problem& operator=(const Problem&) = delete;

  /// Adds a parameter block of `ambient_size` doubles at `values` (user-owned, must stay valid)
  /// with update rule `manifold` (nullptr = Euclidean of that size). Throws ctopt::InvalidArgument
  /// if values is null, ambient_size < 1, the manifold's ambient size differs from ambient_size,
  /// its tangent size is < 1, a value is not finite, or the same pointer was already added.
  ParameterBlockId add_parameter_block(double* values, int ambient_size,
                                       std::shared_ptr<const Manifold> manifold = nullptr);

  /// The block added at `values`, or std::nullopt if no block was added there (the lookup
  /// add_parameter_block uses to reject a pointer added twice).
  std::optional<ParameterBlockId> find_parameter_block(const double* values) const;

  /// Holds the block at its current value during solve(). Throws on an unknown id.
  void set_parameter_block_constant(ParameterBlockId id);
  /// Lets the block vary again (the default). Throws on an unknown id.
  void set_parameter_block_variable(ParameterBlockId id);
  /// True if the block is held constant. Throws on an unknown id.
  bool is_parameter_block_constant(ParameterBlockId id) const;

  /// Adds the residual block ρ(|S r(x_blocks…)|²). `blocks` are the touched parameter blocks in
  /// the order `function` expects them; `sqrt_information` is S (m × m, m = residual_dim(); empty =
  /// identity); `loss` is ρ (nullptr = trivial). Throws ctopt::InvalidArgument for a null function,
  /// residual_dim() < 1, no blocks, an unknown or repeated block id, a count or size mismatch with
  /// function->parameter_block_sizes(), or a non-square, wrongly sized or non-finite S.
  /// `name` (optional, empty = unnamed) is the block's name in failure messages (see the header
  /// comment): a string, e.g. "gyro reading at t = 12 s", or ResidualBlockName::lazy(namer, key).
  ResidualBlockId add_residual_block(std::shared_ptr<const ResidualFunction> function,
                                     std::vector<ParameterBlockId> blocks,
                                     Eigen::MatrixXd sqrt_information = {},
                                     std::shared_ptr<const LossFunction> loss = nullptr,
                                     ResidualBlockName name = {});

  /// Sets (or, with an empty name, clears) the name of a residual block. Throws on an unknown id.
  void set_residual_block_name(ResidualBlockId id, ResidualBlockName name);
  /// The name of a residual block ("" if unnamed; a lazy name is made now). Throws on an unknown id.
  std::string residual_block_name(ResidualBlockId id) const;
  /// "residual block 17 ('sun reading at t = 17 s')", or "residual block 17" if unnamed: how
  /// failure messages refer to the block. Throws on an unknown id.
  std::string describe_residual_block(ResidualBlockId id) const;

  // ---- read access (used by the solver and by adapters) -----------------------------------
  /// Number of parameter blocks added.
  int num_parameter_blocks() const { return static_cast<int>(parameters_.size()); }
  /// Number of residual blocks added.
  int num_residual_blocks() const { return static_cast<int>(residuals_.size()); }
  /// Σ residual_dim over all residual blocks.
  std::int64_t num_residuals() const { return num_residuals_; }

  /// The user memory of the block (ambient coordinates).
  double* parameter_block_values(ParameterBlockId id) const { return parameter(id).values; }
  /// Doubles of the block's ambient coordinates.
  int parameter_block_ambient_size(ParameterBlockId id) const { return parameter(id).ambient_size; }
  /// Dimension of the block's tangent space (columns of its Jacobian blocks).
  int parameter_block_tangent_size(ParameterBlockId id) const { return parameter(id).tangent_size; }
  /// The block's manifold, or nullptr for a Euclidean block.
  const Manifold* parameter_block_manifold(ParameterBlockId id) const {
    return parameter(id).manifold.get();
  }
  /// Number of residual blocks touching the block.
  int parameter_block_num_residuals(ParameterBlockId id) const { return parameter(id).num_residuals; }

  /// The residual function r of a residual block.
  const ResidualFunction& residual_block_function(ResidualBlockId id) const {
    return *residual(id).function;
  }
  /// Dimension m of a residual block's residual.
  int residual_block_dim(ResidualBlockId id) const { return residual(id).dim; }
  /// The parameter blocks of a residual block, in evaluation order.
  std::span<const ParameterBlockId> residual_block_parameters(ResidualBlockId id) const {
    const ResidualInfo& r = residual(id);
    return {block_ids_.data() + r.first_block, static_cast<std::size_t>(r.num_blocks)};
  }
  /// S of the block (empty matrix = identity). Blocks with an equal S share one stored copy (see
  /// the header comment).
  const Eigen::MatrixXd& residual_block_sqrt_information(ResidualBlockId id) const {
    const std::shared_ptr<const Eigen::MatrixXd>& s = weighting(id).sqrt_information;
    return s ? *s : identity_sqrt_information();
  }
  /// ρ of the block, or nullptr for the trivial loss.
  const LossFunction* residual_block_loss(ResidualBlockId id) const { return weighting(id).loss.get(); }

  /// Registers work done once before each pass over all residual blocks (see
  /// ctopt/solver/evaluation_callback.hpp); callbacks run in the order added. Throws
  /// ctopt::InvalidArgument for a null callback.
  void add_evaluation_callback(std::shared_ptr<EvaluationCallback> callback);
  /// The registered evaluation callbacks.
  const std::vector<std::shared_ptr<EvaluationCallback>>& evaluation_callbacks() const { return callbacks_; }
  /// Calls prepare_for_evaluation(jacobians) of every registered callback, in order.
  void prepare_for_evaluation(bool jacobians) const {
    for (const std::shared_ptr<EvaluationCallback>& c : callbacks_) c->prepare_for_evaluation(jacobians);
  }

  /// F(x) = ½ Σ ρ(|S r|²) at the current parameter values (single-threaded), or std::nullopt if
  /// some residual block cannot be evaluated or is not finite.
  std::optional<double> evaluate_cost() const;

  /// Throws ctopt::InvalidArgument naming the block and coordinate if some parameter value is
  /// not finite (solve() calls it before starting).
  void check_parameters_finite() const;

  /// Bytes of the Problem's own tables (capacities): the per-block records, the parameter-id lists,
  /// the parameter blocks' records and pointer index, the stored S matrices, the namer table and
  /// the stored name strings (name_storage_bytes). Not counted: the residual functions, losses,
  /// manifolds and namers it shares with the caller.
  std::int64_t storage_bytes() const;
  /// The part of storage_bytes() that is name strings given as text (a lazy name stores none).
  std::int64_t name_storage_bytes() const;

 private:
  struct ParameterInfo {
    double* values = nullptr;
    int ambient_size = 0;
    int tangent_size = 0;
    bool constant = false;
    int num_residuals = 0;
    std::shared_ptr<const Manifold> manifold;
  };
  /// S and ρ of a run of consecutive residual blocks.
  struct Weighting {
    std::shared_ptr<const Eigen::MatrixXd> sqrt_information;  // null = identity
    std::shared_ptr<const LossFunction> loss;                 // null = trivial
  };
  /// The per-residual-block record (48 bytes).
  struct ResidualInfo {
    std::shared_ptr<const ResidualFunction> function;
    std::int64_t name_key = 0;  // the lazy name's key, or the index in names_ of a text name
    int name_source = kNoName;  // kNoName, kTextName, or the index of the namer in namers_
    int weighting = 0;          // index in weightings_
    int dim = 0;
    int first_block = 0;
    int num_blocks = 0;
  };
  static constexpr int kNoName = -1;
  static constexpr int kTextName = -2;
  /// How many of the last stored S/ρ pairs a new block's is compared with.
  static constexpr std::size_t kWeightingLookBack = 4;
  const ParameterInfo& parameter(ParameterBlockId id) const;
  ParameterInfo& parameter(ParameterBlockId id);
  const ResidualInfo& residual(ResidualBlockId id) const;
  const Weighting& weighting(ResidualBlockId id) const {
    return weightings_[static_cast<std::size_t>(residual(id).weighting)];
  }
  /// "Problem::add_residual_block (would be residual block N)", for its error messages.
  std::string residual_block_context() const;
  /// add_residual_block's checks, in order: the block list (not empty, valid ids, no duplicate),
  /// the block sizes the function expects, the sqrt-information's size and values.
  void check_block_list(const std::vector<ParameterBlockId>& blocks) const;
  void check_block_sizes(const ResidualFunction& function, const std::vector<ParameterBlockId>& blocks) const;
  void check_sqrt_information(const Eigen::MatrixXd& sqrt_information, int dim) const;
  /// The index in weightings_ of (S, ρ): one of the last kWeightingLookBack entries if equal
  /// (sharing the stored S of an equal one with another ρ), else a new entry, into which S and ρ
  /// are moved.
  int share_weighting(Eigen::MatrixXd& sqrt_information, std::shared_ptr<const LossFunction>& loss);
  /// Sets the name fields of `info` from `name` (a text name is appended to names_).
  void store_name(ResidualInfo& info, ResidualBlockName name);
  /// The empty matrix standing for S = identity.
  static const Eigen::MatrixXd& identity_sqrt_information();

  std::vector<ParameterInfo> parameters_;
  std::vector<ResidualInfo> residuals_;
  std::vector<Weighting> weightings_;  // shared by runs of consecutive blocks
  std::vector<std::shared_ptr<const ResidualBlockNamer>> namers_;  // shared by runs of blocks
  std::vector<std::string> names_;     // names given as text
  std::vector<ParameterBlockId> block_ids_;  // flattened parameter lists of all residuals
  std::unordered_map<const double*, int> index_of_pointer_;
  std::int64_t num_residuals_ = 0;
  std::vector<std::shared_ptr<EvaluationCallback>> callbacks_;
};

}  // namespace ctopt

/// \file
/// ctopt/expr/node.hpp — the machinery every expression node is built on.
///
/// An expression is a tree of small value types (nodes). Every node type E declares
///
///     using Value = ...;                       double (scalar), Eigen::Matrix<double, N, 1> (vector),
///                                              Eigen::Matrix<double, R, C> with C > 1 (matrix), or a
///                                              ctopt::LieGroup (group element);
///     static constexpr int kTangentDim;        1, N, R*C (column-major vectorization) or G::kDof;
///     static constexpr bool kDependsOnVariables;  false for constant subtrees (their backward is skipped);
///     struct Cache;                            what the backward pass needs (child caches, values);
///     Value forward(const EvalContext&, Cache&) const;
///     template <int R> void backward(const Cache&, const Adjoint<R, kTangentDim>&, const JacobianSink&) const;
///     void visit_variables(F&&) [const];       calls f(VariableSlot&) for every design-variable use;
///     void print(std::ostream&) const;         infix text (see ctopt/expr/print.hpp).
///
/// Tangent convention (the same as ctopt/lie/lie_group.hpp): a group-valued node with value g is
/// perturbed on the left, g(δ) = exp(δ) g; vector, scalar and matrix nodes are perturbed additively
/// (a matrix by its column-major vectorization). The Jacobian of a node with respect to its inputs is
/// always taken in these coordinates.
///
/// Reverse chaining. The root receives the identity as adjoint (R × R, R = residual dimension). A node
/// with adjoint A (R × kTangentDim) hands A · J_node_child to each child that depends on design variables,
/// exactly once per child; leaves add their adjoint into the Jacobian block of their design variable
/// (JacobianSink), so a variable used several times gets the sum of all contributions. All adjoints are
/// fixed-size Eigen matrices: evaluating a fixed-size expression allocates no heap memory.
///
/// Storage. Operators and factory functions store their operands by value (decayed copies), so
/// `auto e = a * b;` never dangles. Copying an expression copies the tree; only share() nodes
/// (ctopt/expr/shared.hpp) keep common state between copies.
#pragma once

#include <concepts>
#include <cstdint>
#include <ostream>
#include <string>
#include <type_traits>

#include <Eigen/Core>
#include <boost/hana.hpp>

#include "ctopt/lie/lie_group.hpp"

namespace ctopt::expr {

namespace hana = boost::hana;

/// Empty base of every expression node; the Expression concept tests for it.
struct ExpressionTag {};

/// A type is an expression if it (after removing references and cv) derives from ExpressionTag.
template <class E>
concept Expression = std::derived_from<std::remove_cvref_t<E>, ExpressionTag>;

/// The kind of value an expression produces.
enum class ValueKind { kScalar, kVector, kMatrix, kGroup };

/// Compile-time facts about a value type: kind and tangent dimension.
template <class V>
struct ValueTraits {
  static constexpr bool kSupported = false;  ///< false: V cannot be the value of an expression
};
/// A scalar: 1 × 1, tangent dimension 1.
template <>
struct ValueTraits<double> {
  static constexpr bool kSupported = true;                ///< double is a value type
  static constexpr ValueKind kKind = ValueKind::kScalar;  ///< kScalar
  /// @{ Rows, columns and tangent dimension (all 1).
  static constexpr int kRows = 1, kCols = 1, kTangentDim = 1;
  /// @}
};
/// An R × C matrix (a vector if C = 1), perturbed additively in its column-major vectorization.
template <int R, int C, int Opt, int MR, int MC>
  requires(R > 0 && C > 0)
struct ValueTraits<Eigen::Matrix<double, R, C, Opt, MR, MC>> {
  static constexpr bool kSupported = true;  ///< fixed-size double matrices are value types
  static constexpr ValueKind kKind = C == 1 ? ValueKind::kVector : ValueKind::kMatrix;  ///< kVector or kMatrix
  /// @{ Rows R, columns C and tangent dimension R·C.
  static constexpr int kRows = R, kCols = C, kTangentDim = R * C;
  /// @}
};
/// A group element, perturbed on the left (exp(δ) g): tangent dimension G::kDof.
template <LieGroup G>
struct ValueTraits<G> {
  static constexpr bool kSupported = true;               ///< every LieGroup is a value type
  static constexpr ValueKind kKind = ValueKind::kGroup;  ///< kGroup
  /// @{ Ambient dimension (as rows), 1 column, tangent dimension G::kDof.
  static constexpr int kRows = G::kAmbientDim, kCols = 1, kTangentDim = G::kDof;
  /// @}
};

/// The value type of an expression type.
template <Expression E>
using value_t = typename std::remove_cvref_t<E>::Value;
/// The tangent dimension of an expression type.
template <Expression E>
inline constexpr int tangent_dim_v = std::remove_cvref_t<E>::kTangentDim;
/// The value kind of an expression type.
template <Expression E>
inline constexpr ValueKind kind_v = ValueTraits<value_t<E>>::kKind;
/// True if the expression's value is a scalar.
template <Expression E>
inline constexpr bool is_scalar_v = kind_v<E> == ValueKind::kScalar;
/// True if the expression's value is a column vector.
template <Expression E>
inline constexpr bool is_vector_v = kind_v<E> == ValueKind::kVector;
/// True if the expression's value is a matrix with more than one column.
template <Expression E>
inline constexpr bool is_matrix_v = kind_v<E> == ValueKind::kMatrix;
/// True if the expression's value is a Lie group element.
template <Expression E>
inline constexpr bool is_group_v = kind_v<E> == ValueKind::kGroup;
/// Rows of a scalar/vector/matrix expression (the ambient dimension for groups).
template <Expression E>
inline constexpr int rows_v = ValueTraits<value_t<E>>::kRows;
/// Columns of a scalar/vector/matrix expression.
template <Expression E>
inline constexpr int cols_v = ValueTraits<value_t<E>>::kCols;

/// A fixed-size matrix.
template <int R, int C>
using Mat = Eigen::Matrix<double, R, C>;
/// The adjoint a node receives: residual rows × the node's tangent dimension.
template <int R, int D>
using Adjoint = Eigen::Matrix<double, R, D>;
/// Row-major R × C storage (Eigen requires column vectors to be column-major; the layout is the same).
template <int R, int C>
using RowMajorMat = Eigen::Matrix<double, R, C, (C == 1 && R != 1) ? Eigen::ColMajor : Eigen::RowMajor>;

/// Signature of a chart update x ⊕ δ on raw ambient coordinates.
using PlusFunction = void (*)(const double* x, const double* delta, double* x_plus_delta);

/// One use of a design variable inside an expression: the variable's memory (its identity), its
/// dimensions and chart, and the slot it was bound to (its index in the residual block's parameter
/// list; -1 while unbound).
struct VariableSlot {
  double* data = nullptr;     ///< ambient coordinates; identifies the variable
  int ambient_size = 0;       ///< number of doubles at data
  int tangent_size = 0;       ///< columns of its Jacobian block
  PlusFunction plus = nullptr;  ///< local chart (left chart exp(δ) g for groups, x + δ otherwise)
  const char* kind = "";      ///< "R3", "S3", ... for messages
  int slot = -1;              ///< index into EvalContext::parameters / JacobianSink::jacobians
};

/// Where leaves read their design variables during a forward pass. Without parameters (nullptr) a
/// leaf reads its own bound memory; the solver adapter passes the solver's parameter pointers, which
/// may differ from the bound memory (trial points).
struct EvalContext {
  /// A context reading `parameters` (nullptr: the variables' own memory). The shared-node registry
  /// is deliberately left uninitialized (only num_shared entries are ever read).
  explicit EvalContext(const double* const* params = nullptr, bool jacobians_wanted = true)
      : parameters(params), want_jacobians(jacobians_wanted) {}

  const double* const* parameters = nullptr;  ///< the solver's parameter pointers by slot, or nullptr
  /// False when only the value is wanted: leaves with costly Jacobians (splines) may skip them.
  bool want_jacobians = true;

  /// Per-evaluation registry of share() nodes: the first use of a shared subexpression registers
  /// its cache under the identity of the share() state, later uses find it (ctopt/expr/shared.hpp).
  /// Lives in the evaluating thread's context, so evaluation stays thread-safe.
  static constexpr int kMaxShared = 16;
  /// One registered share() node.
  struct SharedEntry {
    const void* id;  ///< the identity of the share() state
    void* cache;     ///< the cache of its first use in this evaluation
  };
  mutable SharedEntry shared[kMaxShared];  ///< the registry (entries 0 … num_shared − 1 are valid)
  mutable int num_shared = 0;              ///< registered share() nodes

  /// The ambient coordinates to use for a variable.
  const double* read(const VariableSlot& v) const {
    return (parameters != nullptr && v.slot >= 0) ? parameters[v.slot] : v.data;
  }
};

/// Where leaves accumulate their Jacobian blocks: jacobians[slot] is a row-major
/// residual_dim × tangent_size matrix (nullptr = not requested). The root zeroes the blocks first.
struct JacobianSink {
  double* const* jacobians = nullptr;  ///< the Jacobian blocks by slot (nullptr: none requested)
  /// Slots below 64 that already received a contribution in this backward pass: the first
  /// contribution is assigned, later ones are added, so blocks need no zeroing beforehand
  /// (the root zeroes the blocks that received nothing, and blocks of slots ≥ 64 up front).
  mutable std::uint64_t written = 0;

  /// Adds an R × D adjoint into the block of `v` (no-op if unbound or not requested).
  template <int R, int D, class Derived>
  void add(const VariableSlot& v, const Eigen::MatrixBase<Derived>& adjoint) const {
    add<R, D>(v.slot, adjoint);
  }
  /// Adds an R × D adjoint into the block of slot `slot` (no-op if −1 = unbound, or not requested).
  template <int R, int D, class Derived>
  void add(int slot, const Eigen::MatrixBase<Derived>& adjoint) const {
    if (jacobians == nullptr || slot < 0 || jacobians[slot] == nullptr) return;
    Eigen::Map<RowMajorMat<R, D>> block(jacobians[slot]);
    if (slot < 64) {
      const std::uint64_t bit = std::uint64_t{1} << slot;
      if ((written & bit) == 0) {
        written |= bit;
        block = adjoint;
        return;
      }
    }
    block += adjoint;
  }
};

/// Hands `adjoint` (an Eigen expression, R × child's tangent dim) to a child if the child depends on
/// design variables; constant children are skipped and the adjoint expression is never evaluated.
template <int R, class Child, class AdjointExpr>
inline void propagate(const Child& child, const typename Child::Cache& cache, const AdjointExpr& adjoint,
                      const JacobianSink& sink) {
  if constexpr (Child::kDependsOnVariables) {
    const Adjoint<R, Child::kTangentDim> a = adjoint;
    child.template backward<R>(cache, a, sink);
  }
}

/// Base of nodes with children: stores them in a Boost.Hana tuple and implements the traversals
/// (visit_variables) and the constant-subtree flag for all of them.
template <class... Children>
class NodeBase : public ExpressionTag {
 public:
  /// True if any child depends on a design variable.
  static constexpr bool kDependsOnVariables = (false || ... || Children::kDependsOnVariables);

  /// Calls f(VariableSlot&) for every design-variable use in the subtree (binding).
  template <class F>
  void visit_variables(F&& f) {
    hana::for_each(children_, [&f](auto& c) { c.visit_variables(f); });
  }
  /// Calls f(const VariableSlot&) for every design-variable use in the subtree.
  template <class F>
  void visit_variables(F&& f) const {
    hana::for_each(children_, [&f](const auto& c) { c.visit_variables(f); });
  }

 protected:
  /// Stores the children by value.
  explicit NodeBase(Children... children) : children_(std::move(children)...) {}
  /// The I-th child.
  template <std::size_t I>
  const auto& child() const {
    return hana::at_c<I>(children_);
  }

 private:
  hana::tuple<Children...> children_;
};

/// Base of leaves without design variables.
class ConstantLeafBase : public ExpressionTag {
 public:
  /// True if the subtree uses a design variable (otherwise backward() is skipped).
  static constexpr bool kDependsOnVariables = false;
  /// Calls f(const VariableSlot&) for every design-variable use in the subtree.
  template <class F>
  void visit_variables(F&&) const {}
};

}  // namespace ctopt::expr

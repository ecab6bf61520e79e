/// \file
/// ctopt/expr/variable.hpp — design-variable leaves bound to raw ambient memory.
///
/// A design variable is identified by the address of its ambient coordinates (like a Ceres parameter
/// block): the user owns the memory and registers the same pointer with the solver's Problem.
///   * vector_variable<N>(double* x)  an N-vector, chart x + δ, Jacobian block R × N;
///   * scalar_variable(double* s)     a scalar (value type double), chart s + δ;
///   * group_variable<G>(double* g)   a group element stored as its G::kAmbientDim coordinates
///                                    (S3: [ε; η]), left chart exp(δ) ḡ (Section III.D), block R × G::kDof.
/// When a residual block is built (ctopt/expr/residual.hpp, ctopt/expr/linearize.hpp) every use of a
/// variable is bound to a slot; all uses of the same memory share the slot and their Jacobian
/// contributions are summed. Unbound leaves read their own memory.
#pragma once

#include <ostream>
#include <string>
#include <utility>

#include "ctopt/expr/node.hpp"

namespace ctopt::expr {

/// The chart x ⊕ δ = x + δ of an N-vector.
template <int N>
void euclidean_plus(const double* x, const double* delta, double* out) {
  for (int i = 0; i < N; ++i) out[i] = x[i] + delta[i];
}

/// The left chart g ⊕ δ = exp(δ) g of a group element given by its ambient coordinates (the result is
/// re-projected onto the group, as the solver's LieGroupManifold does).
template <LieGroup G>
void group_left_plus(const double* x, const double* delta, double* out) {
  const G g = G::project(Eigen::Map<const typename G::Ambient>(x));
  const G r = G::exp(Eigen::Map<const typename G::Tangent>(delta)) * g;
  Eigen::Map<typename G::Ambient> result(out);
  result = G::project(r.coeffs()).coeffs();
}

/// A design-variable N-vector (N ≥ 1), read from `data` (or from the solver's parameter pointer).
template <int N>
class VectorVariable : public ExpressionTag {
  static_assert(N >= 1, "ctopt::expr::VectorVariable: dimension must be at least 1");

 public:
  using Value = Mat<N, 1>;               ///< the type of the value this node produces
  static constexpr int kTangentDim = N;  ///< dimension of the value's tangent space (columns of the adjoint)
  /// True if the subtree uses a design variable (otherwise backward() is skipped).
  static constexpr bool kDependsOnVariables = true;
  struct Cache {};

  /// Binds to N doubles at `data` (not owned), printed as `name`.
  VectorVariable(double* data, std::string name)
      : slot_{data, N, N, &euclidean_plus<N>, kinds[N < 10 ? N : 0], -1}, name_(std::move(name)) {}

  /// The current value.
  Value forward(const EvalContext& ctx, Cache&) const { return Eigen::Map<const Value>(ctx.read(slot_)); }
  /// Adds the adjoint (R × N) into the variable's Jacobian block.
  template <int R>
  void backward(const Cache&, const Adjoint<R, N>& adjoint, const JacobianSink& sink) const {
    sink.template add<R, N>(slot_, adjoint);
  }
  /// Calls f(VariableSlot&) for every design-variable use in the subtree (binding).
  template <class F>
  void visit_variables(F&& f) {
    f(slot_);
  }
  /// Calls f(const VariableSlot&) for every design-variable use in the subtree.
  template <class F>
  void visit_variables(F&& f) const {
    f(slot_);
  }
  /// Writes the node as infix text (ctopt/expr/print.hpp).
  void print(std::ostream& os) const { os << name_; }

 private:
  static constexpr const char* kinds[10] = {"Rn", "R1", "R2", "R3", "R4", "R5", "R6", "R7", "R8", "R9"};
  VariableSlot slot_;
  std::string name_;
};

/// A design-variable group element of G, stored as G::kAmbientDim coordinates at `data`.
template <LieGroup G>
class GroupVariable : public ExpressionTag {
 public:
  using Value = G;  ///< the type of the value this node produces
  /// Dimension of the value's tangent space (columns of the adjoint).
  static constexpr int kTangentDim = G::kDof;
  /// True if the subtree uses a design variable (otherwise backward() is skipped).
  static constexpr bool kDependsOnVariables = true;
  struct Cache {};

  /// Binds to the ambient coordinates at `data` (not owned), printed as `name`.
  GroupVariable(double* data, std::string name)
      : slot_{data, G::kAmbientDim, G::kDof, &group_left_plus<G>, G::kName.data(), -1},
        name_(std::move(name)) {}

  /// The current value (checked: throws ctopt::InvalidArgument if the coordinates are not in G).
  Value forward(const EvalContext& ctx, Cache&) const {
    return G::from_coeffs(Eigen::Map<const typename G::Ambient>(ctx.read(slot_)));
  }
  /// Adds the adjoint (R × kDof, left chart) into the variable's Jacobian block.
  template <int R>
  void backward(const Cache&, const Adjoint<R, kTangentDim>& adjoint, const JacobianSink& sink) const {
    sink.template add<R, kTangentDim>(slot_, adjoint);
  }
  /// Calls f(VariableSlot&) for every design-variable use in the subtree (binding).
  template <class F>
  void visit_variables(F&& f) {
    f(slot_);
  }
  /// Calls f(const VariableSlot&) for every design-variable use in the subtree.
  template <class F>
  void visit_variables(F&& f) const {
    f(slot_);
  }
  /// Writes the node as infix text (ctopt/expr/print.hpp).
  void print(std::ostream& os) const { os << name_; }

 private:
  VariableSlot slot_;
  std::string name_;
};

/// A design-variable scalar (one double at `data`, chart x + δ).
class ScalarVariable : public ExpressionTag {
 public:
  using Value = double;                  ///< the type of the value this node produces
  static constexpr int kTangentDim = 1;  ///< dimension of the value's tangent space (columns of the adjoint)
  /// True if the subtree uses a design variable (otherwise backward() is skipped).
  static constexpr bool kDependsOnVariables = true;
  struct Cache {};

  /// Binds to one double at `data` (not owned), printed as `name`.
  ScalarVariable(double* data, std::string name) : slot_{data, 1, 1, &euclidean_plus<1>, "R", -1}, name_(std::move(name)) {}

  /// The current value.
  Value forward(const EvalContext& ctx, Cache&) const { return *ctx.read(slot_); }
  /// Adds the adjoint (R × 1) into the variable's Jacobian block.
  template <int R>
  void backward(const Cache&, const Adjoint<R, 1>& adjoint, const JacobianSink& sink) const {
    sink.template add<R, 1>(slot_, adjoint);
  }
  /// Calls f(VariableSlot&) for every design-variable use in the subtree (binding).
  template <class F>
  void visit_variables(F&& f) {
    f(slot_);
  }
  /// Calls f(const VariableSlot&) for every design-variable use in the subtree.
  template <class F>
  void visit_variables(F&& f) const {
    f(slot_);
  }
  /// Writes the node as infix text (ctopt/expr/print.hpp).
  void print(std::ostream& os) const { os << name_; }

 private:
  VariableSlot slot_;
  std::string name_;
};

/// A scalar design variable at `data`.
inline ScalarVariable scalar_variable(double* data, std::string name = "s") {
  return ScalarVariable(data, std::move(name));
}

/// An N-vector design variable at `data` (N doubles, owned by the caller).
template <int N>
VectorVariable<N> vector_variable(double* data, std::string name = "x") {
  return VectorVariable<N>(data, std::move(name));
}
/// An N-vector design variable bound to an Eigen vector (which must outlive the expression).
template <int N>
VectorVariable<N> vector_variable(Eigen::Matrix<double, N, 1>& x, std::string name = "x") {
  return VectorVariable<N>(x.data(), std::move(name));
}
/// A group-valued design variable at `data` (G::kAmbientDim doubles, owned by the caller).
template <LieGroup G>
GroupVariable<G> group_variable(double* data, std::string name = "g") {
  return GroupVariable<G>(data, std::move(name));
}
/// A group-valued design variable bound to an Eigen vector of ambient coordinates.
template <LieGroup G>
GroupVariable<G> group_variable(typename G::Ambient& coeffs, std::string name = "g") {
  return GroupVariable<G>(coeffs.data(), std::move(name));
}

}  // namespace ctopt::expr

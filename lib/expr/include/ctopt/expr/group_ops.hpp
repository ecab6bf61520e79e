/// \file
/// ctopt/expr/group_ops.hpp — group operations on group-valued expressions.
///
/// Group-valued nodes use the left tangent chart g(δ) = exp(δ) g (ctopt/lie/lie_group.hpp), so:
///
///     a * b = compose(a, b)   J_a = 1,            J_b = C(a)       (C = adjoint, Eq. 23);
///     inverse(g)              J = -C(g⁻¹);
///     between(a, b) = a⁻¹ b   (composed of the two above);
///     log(g)                  J = L(g) = S(log g)⁻¹ (Eq. 40, left-chart sign);
///     exp<G>(φ)               J = S(φ) (Eq. 21/39, left-chart sign);
///     rotate(q, x) = Rot_q(x) (Eq. 31) J_x = C(q), J_q = −2 (C x)^× for S3 (rotation angle = 2|φ|);
///     rotation_matrix(q)      C(q) (Eq. 32) as a 3 × 3 matrix expression, d vec(C) column j = −2 (C e_j)^× δ.
///
/// rotate and rotation_matrix are defined for groups with a RotationTraits specialization (S3, and
/// SO3 with J_q = −(C x)^× since its tangent coordinates are the rotation vector).
#pragma once

#include <ostream>
#include <utility>

#include "ctopt/expr/constant.hpp"
#include "ctopt/expr/node.hpp"
#include "ctopt/lie/s3.hpp"
#include "ctopt/lie/skew.hpp"
#include "ctopt/lie/so3.hpp"

namespace ctopt::expr {

/// Rotation action of a group on R³ (specialize for groups that rotate vectors).
template <class G>
struct RotationTraits {
  static constexpr bool kSupported = false;  ///< false: G does not act on R³ (rotate(g, x) does not compile)
};

/// S3 acts on R³ by Rot_q (Eq. 31); exp(δ) rotates by the angle 2|δ|.
template <>
struct RotationTraits<S3> {
  static constexpr bool kSupported = true;  ///< S3 rotates vectors
  /// Rot_q(x).
  static Eigen::Vector3d act(const S3& q, const Eigen::Vector3d& x) { return q.act(x); }
  /// C(q) (Eq. 32).
  static Eigen::Matrix3d matrix(const S3& q) { return q.rotation_matrix(); }
  /// ∂ Rot_{exp(δ) q}(x) / ∂δ at 0, given y = Rot_q(x): −2 y^×.
  static Eigen::Matrix3d J_act_g(const Eigen::Vector3d& y) { return -2.0 * skew(y); }
};

/// SO(3) acts on R³ by its matrix; its tangent coordinates are the rotation vector.
template <>
struct RotationTraits<SO3> {
  static constexpr bool kSupported = true;  ///< SO(3) rotates vectors
  /// R x.
  static Eigen::Vector3d act(const SO3& r, const Eigen::Vector3d& x) { return r.act(x); }
  /// The rotation matrix R itself.
  static Eigen::Matrix3d matrix(const SO3& r) { return r.rotation_matrix(); }
  /// ∂ (exp(δ) R x) / ∂δ at 0, given y = R x: −y^×.
  static Eigen::Matrix3d J_act_g(const Eigen::Vector3d& y) { return -skew(y); }
};

/// a · b, the group product (left chart: J_a = 1, J_b = C(a)).
template <Expression A, Expression B>
class Compose : public NodeBase<A, B> {
  static_assert(is_group_v<A> && std::is_same_v<value_t<A>, value_t<B>>,
                "ctopt::expr: compose(a, b) needs two elements of the same group");

 public:
  using Value = value_t<A>;  ///< the type of the value this node produces
  /// Dimension of the value's tangent space (columns of the adjoint).
  static constexpr int kTangentDim = Value::kDof;
  /// What backward() needs from forward(): the children's caches and the values it uses.
  struct Cache {
    typename A::Cache a;  ///< cache of the child a
    typename B::Cache b;  ///< cache of the child b
    Value a_value;        ///< value of a at the current point
  };
  /// The node of its operands (stored by value); normally made by the factory function below.
  Compose(A a, B b) : NodeBase<A, B>(std::move(a), std::move(b)) {}
  /// Forward pass: the node's value at the current point; fills the cache for backward().
  Value forward(const EvalContext& ctx, Cache& c) const {
    c.a_value = this->template child<0>().forward(ctx, c.a);
    return c.a_value * this->template child<1>().forward(ctx, c.b);
  }
  /// Backward pass: hands adj to a and adj C(a) to b (left chart: J_a = 1, J_b = C(a), Eq. 23).
  template <int R>
  void backward(const Cache& c, const Adjoint<R, kTangentDim>& adj, const JacobianSink& sink) const {
    propagate<R>(this->template child<0>(), c.a, adj, sink);
    if constexpr (B::kDependsOnVariables) {
      propagate<R>(this->template child<1>(), c.b, adj * c.a_value.adjoint(), sink);
    }
  }
  /// Writes the node as infix text (ctopt/expr/print.hpp).
  void print(std::ostream& os) const {
    os << "(";
    this->template child<0>().print(os);
    os << " * ";
    this->template child<1>().print(os);
    os << ")";
  }
};

/// g⁻¹ (left chart: J = −C(g⁻¹)).
template <Expression A>
class Inverse : public NodeBase<A> {
  static_assert(is_group_v<A>, "ctopt::expr: inverse(g) needs a group element");

 public:
  using Value = value_t<A>;  ///< the type of the value this node produces
  /// Dimension of the value's tangent space (columns of the adjoint).
  static constexpr int kTangentDim = Value::kDof;
  /// What backward() needs from forward(): the children's caches and the values it uses.
  struct Cache {
    typename A::Cache a;  ///< cache of the child a
    Value inv;            ///< the value a⁻¹
  };
  /// The node of its operands (stored by value); normally made by the factory function below.
  explicit Inverse(A a) : NodeBase<A>(std::move(a)) {}
  /// Forward pass: the node's value at the current point; fills the cache for backward().
  Value forward(const EvalContext& ctx, Cache& c) const {
    c.inv = this->template child<0>().forward(ctx, c.a).inverse();
    return c.inv;
  }
  /// Backward pass: hands −adj C(g⁻¹) to the child (J = −C(g⁻¹)).
  template <int R>
  void backward(const Cache& c, const Adjoint<R, kTangentDim>& adj, const JacobianSink& sink) const {
    propagate<R>(this->template child<0>(), c.a, -adj * c.inv.adjoint(), sink);
  }
  /// Writes the node as infix text (ctopt/expr/print.hpp).
  void print(std::ostream& os) const {
    os << "inverse(";
    this->template child<0>().print(os);
    os << ")";
  }
};

/// log(g) ∈ R^kDof (J = L(g)); throws ctopt::DomainError where log is undefined (S3: q = −1).
template <Expression A>
class Log : public NodeBase<A> {
  static_assert(is_group_v<A>, "ctopt::expr: log(g) needs a group element");
  using G = value_t<A>;

 public:
  using Value = Mat<G::kDof, 1>;  ///< the type of the value this node produces
  /// Dimension of the value's tangent space (columns of the adjoint).
  static constexpr int kTangentDim = G::kDof;
  /// What backward() needs from forward(): the children's caches and the values it uses.
  struct Cache {
    typename A::Cache a;  ///< cache of the child a
    Value phi;            ///< the value log(a)
  };
  /// The node of its operands (stored by value); normally made by the factory function below.
  explicit Log(A a) : NodeBase<A>(std::move(a)) {}
  /// Forward pass: the node's value at the current point; fills the cache for backward().
  Value forward(const EvalContext& ctx, Cache& c) const {
    c.phi = this->template child<0>().forward(ctx, c.a).log();
    return c.phi;
  }
  /// Backward pass: hands adj L(g) to the child (J = L(g) = S(log g)⁻¹, Eq. 40 in the left chart).
  template <int R>
  void backward(const Cache& c, const Adjoint<R, kTangentDim>& adj, const JacobianSink& sink) const {
    if constexpr (requires { G::exp_jacobian_inverse(c.phi); }) {
      propagate<R>(this->template child<0>(), c.a, adj * G::exp_jacobian_inverse(c.phi), sink);
    } else {
      propagate<R>(this->template child<0>(), c.a, adj * G::exp_jacobian(c.phi).inverse(), sink);
    }
  }
  /// Writes the node as infix text (ctopt/expr/print.hpp).
  void print(std::ostream& os) const {
    os << "log(";
    this->template child<0>().print(os);
    os << ")";
  }
};

/// exp(φ) ∈ G for a vector expression φ of dimension G::kDof (J = S(φ)).
template <LieGroup G, Expression A>
class Exp : public NodeBase<A> {
  static_assert(is_vector_v<A> && rows_v<A> == G::kDof,
                "ctopt::expr: exp<G>(phi) needs a vector of dimension G::kDof");

 public:
  using Value = G;  ///< the type of the value this node produces
  /// Dimension of the value's tangent space (columns of the adjoint).
  static constexpr int kTangentDim = G::kDof;
  /// What backward() needs from forward(): the children's caches and the values it uses.
  struct Cache {
    typename A::Cache a;      ///< cache of the child a
    typename G::Tangent phi;  ///< the exponent φ at the current point
  };
  /// The node of its operands (stored by value); normally made by the factory function below.
  explicit Exp(A a) : NodeBase<A>(std::move(a)) {}
  /// Forward pass: the node's value at the current point; fills the cache for backward().
  Value forward(const EvalContext& ctx, Cache& c) const {
    c.phi = this->template child<0>().forward(ctx, c.a);
    return G::exp(c.phi);
  }
  /// Backward pass: hands adj S(φ) to the child (J = S(φ), Eq. 21 in the left chart).
  template <int R>
  void backward(const Cache& c, const Adjoint<R, kTangentDim>& adj, const JacobianSink& sink) const {
    propagate<R>(this->template child<0>(), c.a, adj * G::exp_jacobian(c.phi), sink);
  }
  /// Writes the node as infix text (ctopt/expr/print.hpp).
  void print(std::ostream& os) const {
    os << "exp(";
    this->template child<0>().print(os);
    os << ")";
  }
};

/// Rot_g(x) (Eq. 31): J_x = C(g), J_g = RotationTraits<G>::J_act_g(Rot_g(x)).
template <Expression Q, Expression X>
class Rotate : public NodeBase<Q, X> {
  static_assert(is_group_v<Q> && RotationTraits<value_t<Q>>::kSupported,
                "ctopt::expr: rotate(q, x) needs a rotation group element (S3, SO3) as first argument");
  static_assert(is_vector_v<X> && rows_v<X> == 3, "ctopt::expr: rotate(q, x) needs a 3-vector x");
  using G = value_t<Q>;
  using Traits = RotationTraits<G>;

 public:
  using Value = Mat<3, 1>;               ///< the type of the value this node produces
  static constexpr int kTangentDim = 3;  ///< dimension of the value's tangent space (columns of the adjoint)
  /// What backward() needs from forward(): the children's caches and the values it uses.
  struct Cache {
    typename Q::Cache q;  ///< cache of the child q
    typename X::Cache x;  ///< cache of the child x
    Eigen::Matrix3d C;    ///< C(q), the rotation matrix of q
    Value y;              ///< the value Rot_q(x)
  };
  /// The node of its operands (stored by value); normally made by the factory function below.
  Rotate(Q q, X x) : NodeBase<Q, X>(std::move(q), std::move(x)) {}
  /// Forward pass: the node's value at the current point; fills the cache for backward().
  Value forward(const EvalContext& ctx, Cache& c) const {
    const G q = this->template child<0>().forward(ctx, c.q);
    const Value x = this->template child<1>().forward(ctx, c.x);
    if constexpr (X::kDependsOnVariables) {
      c.C = Traits::matrix(q);
      c.y = c.C * x;
    } else {
      c.y = Traits::act(q, x);
    }
    return c.y;
  }
  /// Backward pass: hands adj J_act_g(y) to q and adj C to x (Eq. 31; y = Rot_q(x)).
  template <int R>
  void backward(const Cache& c, const Adjoint<R, 3>& adj, const JacobianSink& sink) const {
    if constexpr (Q::kDependsOnVariables) propagate<R>(this->template child<0>(), c.q, adj * Traits::J_act_g(c.y), sink);
    if constexpr (X::kDependsOnVariables) propagate<R>(this->template child<1>(), c.x, adj * c.C, sink);
  }
  /// Writes the node as infix text (ctopt/expr/print.hpp).
  void print(std::ostream& os) const {
    os << "rotate(";
    this->template child<0>().print(os);
    os << ", ";
    this->template child<1>().print(os);
    os << ")";
  }
};

/// C(g) (Eq. 32) as a 3 × 3 matrix expression; d vec(C) column block j = J_act_g(C e_j).
template <Expression Q>
class RotationMatrix : public NodeBase<Q> {
  static_assert(is_group_v<Q> && RotationTraits<value_t<Q>>::kSupported,
                "ctopt::expr: rotation_matrix(q) needs a rotation group element (S3)");
  using G = value_t<Q>;
  using Traits = RotationTraits<G>;

 public:
  using Value = Eigen::Matrix3d;         ///< the type of the value this node produces
  static constexpr int kTangentDim = 9;  ///< dimension of the value's tangent space (columns of the adjoint)
  /// What backward() needs from forward(): the children's caches and the values it uses.
  struct Cache {
    typename Q::Cache q;  ///< cache of the child q
    Eigen::Matrix3d C;    ///< the value C(q)
  };
  /// The node of its operands (stored by value); normally made by the factory function below.
  explicit RotationMatrix(Q q) : NodeBase<Q>(std::move(q)) {}
  /// Forward pass: the node's value at the current point; fills the cache for backward().
  Value forward(const EvalContext& ctx, Cache& c) const {
    c.C = Traits::matrix(this->template child<0>().forward(ctx, c.q));
    return c.C;
  }
  /// Backward pass: hands adj ∂vec(C)/∂δ to q; the block of column j of C is J_act_g(C e_j).
  template <int R>
  void backward(const Cache& c, const Adjoint<R, 9>& adj, const JacobianSink& sink) const {
    Adjoint<R, 3> a = Adjoint<R, 3>::Zero();
    for (int j = 0; j < 3; ++j) a += adj.template middleCols<3>(3 * j) * Traits::J_act_g(c.C.col(j));
    propagate<R>(this->template child<0>(), c.q, a, sink);
  }
  /// Writes the node as infix text (ctopt/expr/print.hpp).
  void print(std::ostream& os) const {
    os << "C(";
    this->template child<0>().print(os);
    os << ")";
  }
};

/// The group product a · b (also written a * b).
template <Operand A, Operand B>
auto compose(A&& a, B&& b) {
  return Compose<as_expression_t<A>, as_expression_t<B>>(as_expression(std::forward<A>(a)),
                                                         as_expression(std::forward<B>(b)));
}
/// g⁻¹.
template <Expression A>
auto inverse(A&& a) {
  return Inverse<std::remove_cvref_t<A>>(std::forward<A>(a));
}
/// a⁻¹ · b (Eq. 12b's left fraction).
template <Operand A, Operand B>
auto between(A&& a, B&& b) {
  return compose(inverse(as_expression(std::forward<A>(a))), as_expression(std::forward<B>(b)));
}
/// log(g) (DomainError where undefined).
template <Expression A>
auto log(A&& a) {
  return Log<std::remove_cvref_t<A>>(std::forward<A>(a));
}
/// exp(φ) in the group G.
template <LieGroup G, Expression A>
auto exp(A&& phi) {
  return Exp<G, std::remove_cvref_t<A>>(std::forward<A>(phi));
}
/// Rot_q(x) (Eq. 31).
template <Operand Q, Operand X>
  requires(Expression<Q> || Expression<X>)
auto rotate(Q&& q, X&& x) {
  return Rotate<as_expression_t<Q>, as_expression_t<X>>(as_expression(std::forward<Q>(q)),
                                                        as_expression(std::forward<X>(x)));
}
/// C(q) (Eq. 32).
template <Expression Q>
auto rotation_matrix(Q&& q) {
  return RotationMatrix<std::remove_cvref_t<Q>>(std::forward<Q>(q));
}

}  // namespace ctopt::expr

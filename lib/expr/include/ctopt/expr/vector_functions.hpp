/// \file
/// ctopt/expr/vector_functions.hpp — cross and dot products, norms, normalization, element-wise functions.
///
///     cross(a, b)        3-vectors: d(a × b) = -b^× da + a^× db;
///     dot(a, b)          scalar aᵀb: d = bᵀ da + aᵀ db;
///     squared_norm(a)    scalar |a|²: d = 2 aᵀ da;   norm(a): d = aᵀ/|a| da (DomainError at a = 0);
///     normalize(a)       a/|a|: d = (1 - u uᵀ)/|a| da (DomainError at a = 0) — the bearing model h of Eq. (43)
///                        for a sun sensor;
///     cwise_product(a, b) element-wise product: d = diag(b) da + diag(a) db;
///     sin, cos, exp, sqrt, square, reciprocal (element-wise on scalars and vectors); a / s = a * reciprocal(s).
///
/// Errors are thrown as ctopt::DomainError naming the value; the solver adapter turns them into a
/// failed evaluation (ResidualFunction::evaluate returns false).
#pragma once

#include <cmath>
#include <ostream>
#include <utility>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/expr/arithmetic.hpp"
#include "ctopt/expr/constant.hpp"
#include "ctopt/expr/node.hpp"
#include "ctopt/lie/skew.hpp"

namespace ctopt::expr {

/// a × b for 3-vector expressions.
template <Expression A, Expression B>
class Cross : public NodeBase<A, B> {
  static_assert(is_vector_v<A> && is_vector_v<B> && rows_v<A> == 3 && rows_v<B> == 3,
                "ctopt::expr: cross(a, b) needs two 3-vectors");

 public:
  using Value = Mat<3, 1>;               ///< the type of the value this node produces
  static constexpr int kTangentDim = 3;  ///< dimension of the value's tangent space (columns of the adjoint)
  /// What backward() needs from forward(): the children's caches and the values it uses.
  struct Cache {
    typename A::Cache a;  ///< cache of the child a
    typename B::Cache b;  ///< cache of the child b
    /// @{ The values of the two operands at the current point.
    Value a_value, b_value;
    /// @}
  };
  /// The node of its operands (stored by value); normally made by the factory function below.
  Cross(A a, B b) : NodeBase<A, B>(std::move(a), std::move(b)) {}
  /// Forward pass: the node's value at the current point; fills the cache for backward().
  Value forward(const EvalContext& ctx, Cache& c) const {
    c.a_value = this->template child<0>().forward(ctx, c.a);
    c.b_value = this->template child<1>().forward(ctx, c.b);
    return c.a_value.cross(c.b_value);
  }
  /// Backward pass: hands −adj b^× to a and adj a^× to b (d(a × b) = −b^× da + a^× db).
  template <int R>
  void backward(const Cache& c, const Adjoint<R, 3>& adj, const JacobianSink& sink) const {
    if constexpr (A::kDependsOnVariables) propagate<R>(this->template child<0>(), c.a, -adj * skew(c.b_value), sink);
    if constexpr (B::kDependsOnVariables) propagate<R>(this->template child<1>(), c.b, adj * skew(c.a_value), sink);
  }
  /// Writes the node as infix text (ctopt/expr/print.hpp).
  void print(std::ostream& os) const {
    os << "cross(";
    this->template child<0>().print(os);
    os << ", ";
    this->template child<1>().print(os);
    os << ")";
  }
};

/// aᵀ b for two vector expressions of the same dimension.
template <Expression A, Expression B>
class Dot : public NodeBase<A, B> {
  static_assert(is_vector_v<A> && is_vector_v<B>, "ctopt::expr: dot(a, b) needs two vectors");
  static_assert(rows_v<A> == rows_v<B>, "ctopt::expr: dot(a, b) needs vectors of the same dimension");
  static constexpr int kN = rows_v<A>;

 public:
  using Value = double;                  ///< the type of the value this node produces
  static constexpr int kTangentDim = 1;  ///< dimension of the value's tangent space (columns of the adjoint)
  /// What backward() needs from forward(): the children's caches and the values it uses.
  struct Cache {
    typename A::Cache a;  ///< cache of the child a
    typename B::Cache b;  ///< cache of the child b
    /// @{ The values of the two operands at the current point.
    Mat<kN, 1> a_value, b_value;
    /// @}
  };
  /// The node of its operands (stored by value); normally made by the factory function below.
  Dot(A a, B b) : NodeBase<A, B>(std::move(a), std::move(b)) {}
  /// Forward pass: the node's value at the current point; fills the cache for backward().
  Value forward(const EvalContext& ctx, Cache& c) const {
    c.a_value = this->template child<0>().forward(ctx, c.a);
    c.b_value = this->template child<1>().forward(ctx, c.b);
    return c.a_value.dot(c.b_value);
  }
  /// Backward pass: hands adj bᵀ to a and adj aᵀ to b.
  template <int R>
  void backward(const Cache& c, const Adjoint<R, 1>& adj, const JacobianSink& sink) const {
    propagate<R>(this->template child<0>(), c.a, adj * c.b_value.transpose(), sink);
    propagate<R>(this->template child<1>(), c.b, adj * c.a_value.transpose(), sink);
  }
  /// Writes the node as infix text (ctopt/expr/print.hpp).
  void print(std::ostream& os) const {
    os << "dot(";
    this->template child<0>().print(os);
    os << ", ";
    this->template child<1>().print(os);
    os << ")";
  }
};

/// The norm-like functions of one vector: |a|², |a| and a/|a|.
enum class NormKind { kSquaredNorm, kNorm, kNormalize };

/// |a|², |a| or a/|a| of a vector expression.
template <NormKind K, Expression A>
class NormNode : public NodeBase<A> {
  static_assert(is_vector_v<A>, "ctopt::expr: norm, squared_norm and normalize need a vector");
  static constexpr int kN = rows_v<A>;

 public:
  /// The type of the value this node produces.
  using Value = std::conditional_t<K == NormKind::kNormalize, Mat<kN, 1>, double>;
  /// Dimension of the value's tangent space (columns of the adjoint).
  static constexpr int kTangentDim = K == NormKind::kNormalize ? kN : 1;
  /// What backward() needs from forward(): the children's caches and the values it uses.
  struct Cache {
    typename A::Cache a;  ///< cache of the child a
    Mat<kN, 1> a_value;   ///< value of a at the current point
    double norm;          ///< |a| at the current point (0 for squared_norm)
  };
  /// The node of its operands (stored by value); normally made by the factory function below.
  explicit NormNode(A a) : NodeBase<A>(std::move(a)) {}
  /// Forward pass: the node's value at the current point; fills the cache for backward().
  Value forward(const EvalContext& ctx, Cache& c) const {
    c.a_value = this->template child<0>().forward(ctx, c.a);
    if constexpr (K == NormKind::kSquaredNorm) {
      c.norm = 0.0;
      return c.a_value.squaredNorm();
    } else {
      c.norm = c.a_value.norm();
      if (!(c.norm > 0.0)) {
        throw DomainError(std::string(K == NormKind::kNorm ? "ctopt::expr::norm" : "ctopt::expr::normalize") +
                          ": vector " + format_values(c.a_value) + " has norm " + format_double(c.norm) +
                          ", expected a positive finite norm");
      }
      if constexpr (K == NormKind::kNorm) {
        return c.norm;
      } else {
        return c.a_value / c.norm;
      }
    }
  }
  /// Backward pass: hands adj times 2aᵀ (|a|²), aᵀ/|a| (|a|) or (1 − u uᵀ)/|a| (a/|a|) to a.
  template <int R>
  void backward(const Cache& c, const Adjoint<R, kTangentDim>& adj, const JacobianSink& sink) const {
    if constexpr (K == NormKind::kSquaredNorm) {
      propagate<R>(this->template child<0>(), c.a, 2.0 * adj * c.a_value.transpose(), sink);
    } else if constexpr (K == NormKind::kNorm) {
      propagate<R>(this->template child<0>(), c.a, adj * (c.a_value.transpose() / c.norm), sink);
    } else {
      const Mat<kN, 1> u = c.a_value / c.norm;
      // adj (1 - u uᵀ)/|a| without forming the N × N matrix.
      propagate<R>(this->template child<0>(), c.a, (adj - (adj * u) * u.transpose()) / c.norm, sink);
    }
  }
  /// Writes the node as infix text (ctopt/expr/print.hpp).
  void print(std::ostream& os) const {
    os << (K == NormKind::kSquaredNorm ? "squared_norm(" : K == NormKind::kNorm ? "norm(" : "normalize(");
    this->template child<0>().print(os);
    os << ")";
  }
};

/// Element-wise product of two same-sized vectors.
template <Expression A, Expression B>
class CwiseProduct : public NodeBase<A, B> {
  static_assert(is_vector_v<A> && is_vector_v<B> && rows_v<A> == rows_v<B>,
                "ctopt::expr: cwise_product(a, b) needs two vectors of the same dimension");
  static constexpr int kN = rows_v<A>;

 public:
  using Value = Mat<kN, 1>;               ///< the type of the value this node produces
  static constexpr int kTangentDim = kN;  ///< dimension of the value's tangent space (columns of the adjoint)
  /// What backward() needs from forward(): the children's caches and the values it uses.
  struct Cache {
    typename A::Cache a;  ///< cache of the child a
    typename B::Cache b;  ///< cache of the child b
    /// @{ The values of the two operands at the current point.
    Value a_value, b_value;
    /// @}
  };
  /// The node of its operands (stored by value); normally made by the factory function below.
  CwiseProduct(A a, B b) : NodeBase<A, B>(std::move(a), std::move(b)) {}
  /// Forward pass: the node's value at the current point; fills the cache for backward().
  Value forward(const EvalContext& ctx, Cache& c) const {
    c.a_value = this->template child<0>().forward(ctx, c.a);
    c.b_value = this->template child<1>().forward(ctx, c.b);
    return c.a_value.cwiseProduct(c.b_value);
  }
  /// Backward pass: hands adj diag(b) to a and adj diag(a) to b.
  template <int R>
  void backward(const Cache& c, const Adjoint<R, kN>& adj, const JacobianSink& sink) const {
    propagate<R>(this->template child<0>(), c.a, adj * c.b_value.asDiagonal(), sink);
    propagate<R>(this->template child<1>(), c.b, adj * c.a_value.asDiagonal(), sink);
  }
  /// Writes the node as infix text (ctopt/expr/print.hpp).
  void print(std::ostream& os) const {
    os << "cwise_product(";
    this->template child<0>().print(os);
    os << ", ";
    this->template child<1>().print(os);
    os << ")";
  }
};

/// Element-wise scalar functions: f and its derivative df.
namespace fn {
/// f(x) = sin x and its derivative, for sin().
struct Sin {
  static constexpr const char* kName = "sin";  ///< name in printed expressions
  /// f(x) = sin x.
  static double f(double x) { return std::sin(x); }
  /// f′(x) = cos x.
  static double df(double x) { return std::cos(x); }
};
/// f(x) = cos x and its derivative, for cos().
struct Cos {
  static constexpr const char* kName = "cos";  ///< name in printed expressions
  /// f(x) = cos x.
  static double f(double x) { return std::cos(x); }
  /// f′(x) = −sin x.
  static double df(double x) { return -std::sin(x); }
};
/// f(x) = eˣ and its derivative, for cwise_exp().
struct Exp {
  static constexpr const char* kName = "exp";  ///< name in printed expressions
  /// f(x) = eˣ.
  static double f(double x) { return std::exp(x); }
  /// f′(x) = eˣ.
  static double df(double x) { return std::exp(x); }
};
/// f(x) = x² and its derivative, for square().
struct Square {
  static constexpr const char* kName = "square";  ///< name in printed expressions
  /// f(x) = x².
  static double f(double x) { return x * x; }
  /// f′(x) = 2x.
  static double df(double x) { return 2.0 * x; }
};
/// f(x) = √x and its derivative, for sqrt().
struct Sqrt {
  static constexpr const char* kName = "sqrt";  ///< name in printed expressions
  /// f(x) = √x (DomainError for x ≤ 0).
  static double f(double x) {
    if (!(x > 0.0)) {
      throw DomainError("ctopt::expr::sqrt: argument " + format_double(x) +
                        " is not positive (the derivative exists only for x > 0)");
    }
    return std::sqrt(x);
  }
  /// f′(x) = 1 / (2√x).
  static double df(double x) { return 0.5 / std::sqrt(x); }
};
/// f(x) = 1/x and its derivative, for reciprocal().
struct Reciprocal {
  static constexpr const char* kName = "reciprocal";  ///< name in printed expressions
  /// f(x) = 1/x (DomainError at 0).
  static double f(double x) {
    if (!(x != 0.0)) {
      throw DomainError("ctopt::expr::reciprocal: argument " + format_double(x) + " is not a nonzero number");
    }
    return 1.0 / x;
  }
  /// f′(x) = −1/x².
  static double df(double x) { return -1.0 / (x * x); }
};
}  // namespace fn

/// F applied element-wise to a scalar or vector expression.
template <class F, Expression A>
class Elementwise : public NodeBase<A> {
  static_assert(is_scalar_v<A> || is_vector_v<A>, "ctopt::expr: element-wise functions need a scalar or a vector");

 public:
  using Value = value_t<A>;  ///< the type of the value this node produces
  /// Dimension of the value's tangent space (columns of the adjoint).
  static constexpr int kTangentDim = tangent_dim_v<A>;
  /// What backward() needs from forward(): the children's caches and the values it uses.
  struct Cache {
    typename A::Cache a;  ///< cache of the child a
    Value a_value;        ///< value of a at the current point
  };
  /// The node of its operands (stored by value); normally made by the factory function below.
  explicit Elementwise(A a) : NodeBase<A>(std::move(a)) {}
  /// Forward pass: the node's value at the current point; fills the cache for backward().
  Value forward(const EvalContext& ctx, Cache& c) const {
    c.a_value = this->template child<0>().forward(ctx, c.a);
    if constexpr (is_scalar_v<A>) {
      return F::f(c.a_value);
    } else {
      Value r;
      for (int i = 0; i < kTangentDim; ++i) r(i) = F::f(c.a_value(i));
      return r;
    }
  }
  /// Backward pass: hands adj diag(F::df(a)) to the child.
  template <int R>
  void backward(const Cache& c, const Adjoint<R, kTangentDim>& adj, const JacobianSink& sink) const {
    if constexpr (is_scalar_v<A>) {
      propagate<R>(this->template child<0>(), c.a, F::df(c.a_value) * adj, sink);
    } else {
      Mat<kTangentDim, 1> d;
      for (int i = 0; i < kTangentDim; ++i) d(i) = F::df(c.a_value(i));
      propagate<R>(this->template child<0>(), c.a, adj * d.asDiagonal(), sink);
    }
  }
  /// Writes the node as infix text (ctopt/expr/print.hpp).
  void print(std::ostream& os) const {
    os << F::kName << "(";
    this->template child<0>().print(os);
    os << ")";
  }
};

/// a × b (Eq. 28 notation a^× b) for 3-vectors.
template <Operand A, Operand B>
auto cross(A&& a, B&& b) {
  return Cross<as_expression_t<A>, as_expression_t<B>>(as_expression(std::forward<A>(a)),
                                                       as_expression(std::forward<B>(b)));
}
/// aᵀ b.
template <Operand A, Operand B>
auto dot(A&& a, B&& b) {
  return Dot<as_expression_t<A>, as_expression_t<B>>(as_expression(std::forward<A>(a)),
                                                     as_expression(std::forward<B>(b)));
}
/// |a|².
template <Expression A>
auto squared_norm(A&& a) {
  return NormNode<NormKind::kSquaredNorm, std::remove_cvref_t<A>>(std::forward<A>(a));
}
/// |a| (DomainError at a = 0).
template <Expression A>
auto norm(A&& a) {
  return NormNode<NormKind::kNorm, std::remove_cvref_t<A>>(std::forward<A>(a));
}
/// a / |a| (DomainError at a = 0).
template <Expression A>
auto normalize(A&& a) {
  return NormNode<NormKind::kNormalize, std::remove_cvref_t<A>>(std::forward<A>(a));
}
/// Element-wise product.
template <Operand A, Operand B>
auto cwise_product(A&& a, B&& b) {
  return CwiseProduct<as_expression_t<A>, as_expression_t<B>>(as_expression(std::forward<A>(a)),
                                                              as_expression(std::forward<B>(b)));
}
/// Element-wise sin.
template <Expression A>
auto sin(A&& a) {
  return Elementwise<fn::Sin, std::remove_cvref_t<A>>(std::forward<A>(a));
}
/// Element-wise cos.
template <Expression A>
auto cos(A&& a) {
  return Elementwise<fn::Cos, std::remove_cvref_t<A>>(std::forward<A>(a));
}
/// Element-wise exp (of scalars and vectors; for the group exponential see exp<G>(φ)).
template <Expression A>
  requires(!is_group_v<A>)
auto cwise_exp(A&& a) {
  return Elementwise<fn::Exp, std::remove_cvref_t<A>>(std::forward<A>(a));
}
/// Element-wise square.
template <Expression A>
auto square(A&& a) {
  return Elementwise<fn::Square, std::remove_cvref_t<A>>(std::forward<A>(a));
}
/// Element-wise sqrt (DomainError for arguments ≤ 0).
template <Expression A>
auto sqrt(A&& a) {
  return Elementwise<fn::Sqrt, std::remove_cvref_t<A>>(std::forward<A>(a));
}
/// Element-wise 1/x (DomainError at 0).
template <Expression A>
auto reciprocal(A&& a) {
  return Elementwise<fn::Reciprocal, std::remove_cvref_t<A>>(std::forward<A>(a));
}
/// x / s = x * reciprocal(s) for a scalar s (expression or plain value).
template <Operand A, Operand S>
  requires(Expression<A> || Expression<S>)
auto operator/(A&& a, S&& s) {
  static_assert(is_scalar_v<as_expression_t<S>>, "ctopt::expr: x / s needs a scalar divisor");
  return std::forward<A>(a) * reciprocal(as_expression(std::forward<S>(s)));
}

}  // namespace ctopt::expr

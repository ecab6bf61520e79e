/// \file
/// ctopt/expr/arithmetic.hpp — sums, differences, negation and products of scalar, vector and matrix
/// expressions.
///
///     a + b, a - b, -a      same-shaped scalars, vectors or matrices (J = ±1);
///     s * x, x * s          scalar times scalar/vector/matrix: d(s x) = ds x + s dx;
///     M * x                 matrix times vector: d(M x) = dM x + M dx (dM by its column-major vec);
///     A * B                 matrix times matrix: d(A B) = dA B + A dB;
///     g * h                 group product, see ctopt/expr/group_ops.hpp.
///
/// Either operand may be a plain value (double, fixed-size Eigen object), which becomes a constant.
/// Shape mismatches fail to compile with a static_assert naming the operator and the rule.
#pragma once

#include <ostream>
#include <utility>

#include "ctopt/expr/constant.hpp"
#include "ctopt/expr/node.hpp"

namespace ctopt::expr {

namespace detail {
/// The column-major vectorization of a scalar/vector/matrix value as a fixed-size column.
template <class V>
auto vec(const V& v) {
  if constexpr (std::is_same_v<V, double>) {
    return Mat<1, 1>::Constant(v);
  } else {
    return Eigen::Map<const Mat<ValueTraits<V>::kTangentDim, 1>>(v.data());
  }
}
}  // namespace detail

/// a + b for same-shaped scalars, vectors or matrices.
template <Expression A, Expression B>
class Sum : public NodeBase<A, B> {
  static_assert(!is_group_v<A> && !is_group_v<B>,
                "ctopt::expr: operator+ is not defined for group elements (use a * b for the group product)");
  static_assert(rows_v<A> == rows_v<B> && cols_v<A> == cols_v<B>,
                "ctopt::expr: operands of + must have the same dimensions");

 public:
  using Value = value_t<A>;  ///< the type of the value this node produces
  /// Dimension of the value's tangent space (columns of the adjoint).
  static constexpr int kTangentDim = tangent_dim_v<A>;
  /// What backward() needs from forward(): the children's caches and the values it uses.
  struct Cache {
    typename A::Cache a;  ///< cache of the child a
    typename B::Cache b;  ///< cache of the child b
  };
  /// The node of its operands (stored by value); normally made by the factory function below.
  Sum(A a, B b) : NodeBase<A, B>(std::move(a), std::move(b)) {}
  /// Forward pass: the node's value at the current point; fills the cache for backward().
  Value forward(const EvalContext& ctx, Cache& c) const {
    return Value(this->template child<0>().forward(ctx, c.a) + this->template child<1>().forward(ctx, c.b));
  }
  /// Backward pass: hands adj to both children (J_a = J_b = 1).
  template <int R>
  void backward(const Cache& c, const Adjoint<R, kTangentDim>& adj, const JacobianSink& sink) const {
    propagate<R>(this->template child<0>(), c.a, adj, sink);
    propagate<R>(this->template child<1>(), c.b, adj, sink);
  }
  /// Writes the node as infix text (ctopt/expr/print.hpp).
  void print(std::ostream& os) const {
    os << "(";
    this->template child<0>().print(os);
    os << " + ";
    this->template child<1>().print(os);
    os << ")";
  }
};

/// a - b for same-shaped scalars, vectors or matrices.
template <Expression A, Expression B>
class Difference : public NodeBase<A, B> {
  static_assert(!is_group_v<A> && !is_group_v<B>,
                "ctopt::expr: operator- is not defined for group elements (use log(between(a, b)))");
  static_assert(rows_v<A> == rows_v<B> && cols_v<A> == cols_v<B>,
                "ctopt::expr: operands of - must have the same dimensions");

 public:
  using Value = value_t<A>;  ///< the type of the value this node produces
  /// Dimension of the value's tangent space (columns of the adjoint).
  static constexpr int kTangentDim = tangent_dim_v<A>;
  /// What backward() needs from forward(): the children's caches and the values it uses.
  struct Cache {
    typename A::Cache a;  ///< cache of the child a
    typename B::Cache b;  ///< cache of the child b
  };
  /// The node of its operands (stored by value); normally made by the factory function below.
  Difference(A a, B b) : NodeBase<A, B>(std::move(a), std::move(b)) {}
  /// Forward pass: the node's value at the current point; fills the cache for backward().
  Value forward(const EvalContext& ctx, Cache& c) const {
    return Value(this->template child<0>().forward(ctx, c.a) - this->template child<1>().forward(ctx, c.b));
  }
  /// Backward pass: hands adj to a and −adj to b (J_a = 1, J_b = −1).
  template <int R>
  void backward(const Cache& c, const Adjoint<R, kTangentDim>& adj, const JacobianSink& sink) const {
    propagate<R>(this->template child<0>(), c.a, adj, sink);
    propagate<R>(this->template child<1>(), c.b, -adj, sink);
  }
  /// Writes the node as infix text (ctopt/expr/print.hpp).
  void print(std::ostream& os) const {
    os << "(";
    this->template child<0>().print(os);
    os << " - ";
    this->template child<1>().print(os);
    os << ")";
  }
};

/// -a for scalars, vectors or matrices.
template <Expression A>
class Negation : public NodeBase<A> {
  static_assert(!is_group_v<A>, "ctopt::expr: unary - is not defined for group elements (use inverse(g))");

 public:
  using Value = value_t<A>;  ///< the type of the value this node produces
  /// Dimension of the value's tangent space (columns of the adjoint).
  static constexpr int kTangentDim = tangent_dim_v<A>;
  /// What backward() needs from forward(): the children's caches and the values it uses.
  struct Cache {
    typename A::Cache a;  ///< cache of the child a
  };
  /// The node of its operands (stored by value); normally made by the factory function below.
  explicit Negation(A a) : NodeBase<A>(std::move(a)) {}
  /// Forward pass: the node's value at the current point; fills the cache for backward().
  Value forward(const EvalContext& ctx, Cache& c) const {
    return Value(-this->template child<0>().forward(ctx, c.a));
  }
  /// Backward pass: hands −adj to the child (J = −1).
  template <int R>
  void backward(const Cache& c, const Adjoint<R, kTangentDim>& adj, const JacobianSink& sink) const {
    propagate<R>(this->template child<0>(), c.a, -adj, sink);
  }
  /// Writes the node as infix text (ctopt/expr/print.hpp).
  void print(std::ostream& os) const {
    os << "-";
    this->template child<0>().print(os);
  }
};

/// s * x: a scalar expression times a scalar, vector or matrix expression.
template <Expression S, Expression X>
class Scaled : public NodeBase<S, X> {
  static_assert(is_scalar_v<S>, "ctopt::expr: Scaled needs a scalar first operand");
  static_assert(!is_group_v<X>, "ctopt::expr: a group element cannot be scaled (use exp(s * log(g)))");

 public:
  using Value = value_t<X>;  ///< the type of the value this node produces
  /// Dimension of the value's tangent space (columns of the adjoint).
  static constexpr int kTangentDim = tangent_dim_v<X>;
  /// What backward() needs from forward(): the children's caches and the values it uses.
  struct Cache {
    typename S::Cache s;  ///< cache of the child s
    typename X::Cache x;  ///< cache of the child x
    double s_value;       ///< value of s at the current point
    Value x_value;        ///< value of x at the current point
  };
  /// The node of its operands (stored by value); normally made by the factory function below.
  Scaled(S s, X x) : NodeBase<S, X>(std::move(s), std::move(x)) {}
  /// Forward pass: the node's value at the current point; fills the cache for backward().
  Value forward(const EvalContext& ctx, Cache& c) const {
    c.s_value = this->template child<0>().forward(ctx, c.s);
    c.x_value = this->template child<1>().forward(ctx, c.x);
    return Value(c.s_value * c.x_value);
  }
  /// Backward pass: hands adj vec(x) to s and s adj to x (d(s x) = ds x + s dx).
  template <int R>
  void backward(const Cache& c, const Adjoint<R, kTangentDim>& adj, const JacobianSink& sink) const {
    if constexpr (S::kDependsOnVariables) {
      propagate<R>(this->template child<0>(), c.s, adj * detail::vec(c.x_value), sink);
    }
    propagate<R>(this->template child<1>(), c.x, c.s_value * adj, sink);
  }
  /// Writes the node as infix text (ctopt/expr/print.hpp).
  void print(std::ostream& os) const {
    this->template child<0>().print(os);
    os << " * ";
    this->template child<1>().print(os);
  }
};

/// M * x: an R × C matrix expression times a C-vector expression.
template <Expression M, Expression X>
class MatrixVectorProduct : public NodeBase<M, X> {
  static constexpr int kR = rows_v<M>, kC = cols_v<M>;
  static_assert(is_vector_v<X> && !is_group_v<M>, "ctopt::expr: MatrixVectorProduct needs a matrix and a vector");
  static_assert(kC == rows_v<X>, "ctopt::expr: matrix * vector needs matrix columns == vector rows");

 public:
  using Value = Mat<kR, 1>;               ///< the type of the value this node produces
  static constexpr int kTangentDim = kR;  ///< dimension of the value's tangent space (columns of the adjoint)
  /// True if M is a constant leaf: its value is then not cached (read from the leaf in backward()).
  static constexpr bool kConstantMatrix = requires { M::kIsConstantLeaf; };
  struct Empty {};  ///< placeholder for a cache entry that is not needed
  /// What backward() needs from forward(): the children's caches and the values it uses.
  struct Cache {
    typename M::Cache m;  ///< cache of the child m
    typename X::Cache x;  ///< cache of the child x
    /// Value of m at the current point.
    [[no_unique_address]] std::conditional_t<kConstantMatrix, Empty, Mat<kR, kC>> m_value;
    /// Value of x at the current point.
    [[no_unique_address]] std::conditional_t<M::kDependsOnVariables, Mat<kC, 1>, Empty> x_value;
  };
  /// The node of its operands (stored by value); normally made by the factory function below.
  MatrixVectorProduct(M m, X x) : NodeBase<M, X>(std::move(m), std::move(x)) {}
  /// Forward pass: the node's value at the current point; fills the cache for backward().
  Value forward(const EvalContext& ctx, Cache& c) const {
    const Mat<kC, 1> x = this->template child<1>().forward(ctx, c.x);
    if constexpr (M::kDependsOnVariables) c.x_value = x;
    if constexpr (kConstantMatrix) {
      return this->template child<0>().value() * x;
    } else {
      c.m_value = this->template child<0>().forward(ctx, c.m);
      return c.m_value * x;
    }
  }
  /// Backward pass: hands adj (xᵀ ⊗ 1) to M and adj M to x (d(M x) = dM x + M dx).
  template <int R>
  void backward(const Cache& c, const Adjoint<R, kTangentDim>& adj, const JacobianSink& sink) const {
    if constexpr (M::kDependsOnVariables) {
      Adjoint<R, kR * kC> am;  // d(Mx)/d vec(M) = xᵀ ⊗ 1
      for (int j = 0; j < kC; ++j) am.template middleCols<kR>(j * kR) = c.x_value(j) * adj;
      propagate<R>(this->template child<0>(), c.m, am, sink);
    }
    if constexpr (kConstantMatrix) {
      propagate<R>(this->template child<1>(), c.x, adj * this->template child<0>().value(), sink);
    } else {
      propagate<R>(this->template child<1>(), c.x, adj * c.m_value, sink);
    }
  }
  /// Writes the node as infix text (ctopt/expr/print.hpp).
  void print(std::ostream& os) const {
    this->template child<0>().print(os);
    os << " * ";
    this->template child<1>().print(os);
  }
};

/// A * B: an R × K matrix expression times a K × C matrix expression (C > 1).
template <Expression A, Expression B>
class MatrixProduct : public NodeBase<A, B> {
  static constexpr int kR = rows_v<A>, kK = cols_v<A>, kC = cols_v<B>;
  static_assert(kK == rows_v<B>, "ctopt::expr: matrix * matrix needs left columns == right rows");

 public:
  using Value = Mat<kR, kC>;  ///< the type of the value this node produces
  /// Dimension of the value's tangent space (columns of the adjoint).
  static constexpr int kTangentDim = kR * kC;
  /// What backward() needs from forward(): the children's caches and the values it uses.
  struct Cache {
    typename A::Cache a;  ///< cache of the child a
    typename B::Cache b;  ///< cache of the child b
    Mat<kR, kK> a_value;  ///< value of a at the current point
    Mat<kK, kC> b_value;  ///< value of b at the current point
  };
  /// The node of its operands (stored by value); normally made by the factory function below.
  MatrixProduct(A a, B b) : NodeBase<A, B>(std::move(a), std::move(b)) {}
  /// Forward pass: the node's value at the current point; fills the cache for backward().
  Value forward(const EvalContext& ctx, Cache& c) const {
    c.a_value = this->template child<0>().forward(ctx, c.a);
    c.b_value = this->template child<1>().forward(ctx, c.b);
    return c.a_value * c.b_value;
  }
  /// Backward pass: each adjoint row G (reshaped R × C) pulls back to G Bᵀ for A and Aᵀ G for B.
  template <int R>
  void backward(const Cache& c, const Adjoint<R, kTangentDim>& adj, const JacobianSink& sink) const {
    // Row n of the adjoint, reshaped to G (R × C), pulls back to G Bᵀ for A and Aᵀ G for B.
    if constexpr (A::kDependsOnVariables) {
      Adjoint<R, kR * kK> aa;
      for (int n = 0; n < R; ++n) {
        const Mat<1, kTangentDim> row = adj.row(n);
        const Eigen::Map<const Mat<kR, kC>> g(row.data());
        const Mat<kR, kK> pulled = g * c.b_value.transpose();
        aa.row(n) = Eigen::Map<const Mat<1, kR * kK>>(pulled.data());
      }
      propagate<R>(this->template child<0>(), c.a, aa, sink);
    }
    if constexpr (B::kDependsOnVariables) {
      Adjoint<R, kK * kC> ab;
      for (int n = 0; n < R; ++n) {
        const Mat<1, kTangentDim> row = adj.row(n);
        const Eigen::Map<const Mat<kR, kC>> g(row.data());
        const Mat<kK, kC> pulled = c.a_value.transpose() * g;
        ab.row(n) = Eigen::Map<const Mat<1, kK * kC>>(pulled.data());
      }
      propagate<R>(this->template child<1>(), c.b, ab, sink);
    }
  }
  /// Writes the node as infix text (ctopt/expr/print.hpp).
  void print(std::ostream& os) const {
    this->template child<0>().print(os);
    os << " * ";
    this->template child<1>().print(os);
  }
};

/// a + b (scalars, vectors or matrices of the same shape; plain values become constants).
template <Operand A, Operand B>
  requires(Expression<A> || Expression<B>)
auto operator+(A&& a, B&& b) {
  return Sum<as_expression_t<A>, as_expression_t<B>>(as_expression(std::forward<A>(a)),
                                                     as_expression(std::forward<B>(b)));
}

/// a - b (scalars, vectors or matrices of the same shape; plain values become constants).
template <Operand A, Operand B>
  requires(Expression<A> || Expression<B>)
auto operator-(A&& a, B&& b) {
  return Difference<as_expression_t<A>, as_expression_t<B>>(as_expression(std::forward<A>(a)),
                                                            as_expression(std::forward<B>(b)));
}

/// -a.
template <Expression A>
auto operator-(A&& a) {
  return Negation<std::remove_cvref_t<A>>(std::forward<A>(a));
}

template <Expression A, Expression B>
class Compose;  // group product, ctopt/expr/group_ops.hpp

/// Products: scalar * x, x * scalar, matrix * vector, matrix * matrix, group * group.
template <Operand A, Operand B>
  requires(Expression<A> || Expression<B>)
auto operator*(A&& a, B&& b) {
  using EA = as_expression_t<A>;
  using EB = as_expression_t<B>;
  constexpr ValueKind ka = kind_v<EA>, kb = kind_v<EB>;
  if constexpr (ka == ValueKind::kGroup || kb == ValueKind::kGroup) {
    static_assert(ka == kb, "ctopt::expr: group * non-group is not defined; use rotate(q, x) to rotate a vector");
    static_assert(std::is_same_v<value_t<EA>, value_t<EB>>,
                  "ctopt::expr: group product needs the same group on both sides");
    return Compose<EA, EB>(as_expression(std::forward<A>(a)), as_expression(std::forward<B>(b)));
  } else if constexpr (ka == ValueKind::kScalar) {
    return Scaled<EA, EB>(as_expression(std::forward<A>(a)), as_expression(std::forward<B>(b)));
  } else if constexpr (kb == ValueKind::kScalar) {
    return Scaled<EB, EA>(as_expression(std::forward<B>(b)), as_expression(std::forward<A>(a)));
  } else if constexpr (kb == ValueKind::kVector) {
    static_assert(ka == ValueKind::kMatrix,
                  "ctopt::expr: vector * vector is ambiguous; use dot(a, b), cross(a, b) or cwise_product(a, b)");
    static_assert(cols_v<EA> == rows_v<EB>, "ctopt::expr: matrix * vector needs matrix columns == vector rows");
    return MatrixVectorProduct<EA, EB>(as_expression(std::forward<A>(a)), as_expression(std::forward<B>(b)));
  } else {
    static_assert(ka == ValueKind::kMatrix && cols_v<EA> == rows_v<EB>,
                  "ctopt::expr: matrix * matrix needs left columns == right rows");
    return MatrixProduct<EA, EB>(as_expression(std::forward<A>(a)), as_expression(std::forward<B>(b)));
  }
}

}  // namespace ctopt::expr

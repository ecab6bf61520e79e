/// \file
/// ctopt/expr/segment.hpp — a contiguous part of a vector expression: segment<Start, Len>(v),
/// head<Len>(v), tail<Len>(v) (as Eigen's v.segment, v.head, v.tail).
///
/// With a stacked quantity shared by several uses — `auto k = share(q.angular_velocity_and_acceleration_body(t));
/// auto w = head<3>(k); auto alpha = tail<3>(k);` — one spline kernel serves both parts. The
/// Jacobian of a segment is the selection of its rows: the backward pass hands the child an adjoint
/// that is zero except in columns Start … Start + Len − 1, where it is the segment's adjoint.
/// The bounds are checked at compile time (static_assert).
#pragma once

#include <ostream>
#include <utility>

#include "ctopt/expr/constant.hpp"
#include "ctopt/expr/node.hpp"

namespace ctopt::expr {

/// Rows Start … Start + Len − 1 of a vector expression.
template <int Start, int Len, Expression A>
class Segment : public NodeBase<A> {
  static_assert(is_vector_v<A>, "ctopt::expr: segment/head/tail need a vector expression");
  static constexpr int kN = rows_v<A>;
  static_assert(Start >= 0 && Len >= 1 && Start + Len <= kN, "ctopt::expr: segment out of the vector's range");

 public:
  using Value = Mat<Len, 1>;               ///< the type of the value this node produces
  static constexpr int kTangentDim = Len;  ///< dimension of the value's tangent space (columns of the adjoint)
  /// What backward() needs from forward(): the child's cache.
  struct Cache {
    typename A::Cache a;  ///< cache of the child
  };
  /// The node of its operand (stored by value); normally made by segment/head/tail below.
  explicit Segment(A a) : NodeBase<A>(std::move(a)) {}
  /// Forward pass: the child's rows Start … Start + Len − 1.
  Value forward(const EvalContext& ctx, Cache& c) const {
    return this->template child<0>().forward(ctx, c.a).template segment<Len>(Start);
  }
  /// Backward pass: the adjoint placed in the segment's columns of the child's adjoint.
  template <int R>
  void backward(const Cache& c, const Adjoint<R, kTangentDim>& adj, const JacobianSink& sink) const {
    if constexpr (A::kDependsOnVariables) {
      Adjoint<R, kN> full = Adjoint<R, kN>::Zero();
      full.template middleCols<Len>(Start) = adj;
      this->template child<0>().template backward<R>(c.a, full, sink);
    }
  }
  /// Writes the node as infix text (ctopt/expr/print.hpp): head<Len>(a), tail<Len>(a) or segment<Start, Len>(a).
  void print(std::ostream& os) const {
    if constexpr (Start == 0) {
      os << "head<" << Len << ">(";
    } else if constexpr (Start + Len == kN) {
      os << "tail<" << Len << ">(";
    } else {
      os << "segment<" << Start << ", " << Len << ">(";
    }
    this->template child<0>().print(os);
    os << ")";
  }
};

/// Rows Start … Start + Len − 1 of the vector expression a.
template <int Start, int Len, Expression A>
auto segment(A&& a) {
  return Segment<Start, Len, std::remove_cvref_t<A>>(std::forward<A>(a));
}
/// The first Len rows of a.
template <int Len, Expression A>
auto head(A&& a) {
  return segment<0, Len>(std::forward<A>(a));
}
/// The last Len rows of a.
template <int Len, Expression A>
auto tail(A&& a) {
  return segment<rows_v<A> - Len, Len>(std::forward<A>(a));
}

}  // namespace ctopt::expr

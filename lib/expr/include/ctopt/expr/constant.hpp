/// \file
/// ctopt/expr/constant.hpp — constant leaves and the wrapping of plain values into expressions.
///
/// A constant holds a fixed value (a double, a fixed-size Eigen vector/matrix or a group element) and
/// depends on no design variable, so the backward pass skips it. Operators accept plain values next
/// to expressions and wrap them with as_expression(), e.g. `y - h(x)` with y an Eigen::Vector3d or
/// `I * omega` with I an Eigen::Matrix3d. A constant can carry a name used when printing.
#pragma once

#include <memory>
#include <ostream>
#include <string>
#include <type_traits>
#include <utility>

#include "ctopt/core/format.hpp"
#include "ctopt/expr/node.hpp"

namespace ctopt::expr {

namespace detail {
/// The plain value type a non-expression operand is stored as (double, fixed Eigen matrix, group).
template <class T, class = void>
struct PlainValue {
  using type = void;
};
template <class T>
  requires std::is_arithmetic_v<T>
struct PlainValue<T> {
  using type = double;
};
template <class T>
  requires std::derived_from<T, Eigen::MatrixBase<T>>
struct PlainValue<T> {
  using type = typename T::PlainObject;
};
template <class T>
  requires LieGroup<T>
struct PlainValue<T> {
  using type = T;
};

/// Prints a value: doubles and Eigen objects via format_double / format_values, groups by name.
template <class V>
void print_value(std::ostream& os, const V& v) {
  if constexpr (std::is_same_v<V, double>) {
    os << format_double(v);
  } else if constexpr (LieGroup<V>) {
    os << V::kName << format_values(v.coeffs());
  } else {
    os << format_values(v);
  }
}
}  // namespace detail

/// A value that is not an expression but can be wrapped into a Constant.
template <class T>
concept PlainOperand = !Expression<T> &&
                       !std::is_void_v<typename detail::PlainValue<std::remove_cvref_t<T>>::type>;

/// Anything an operator accepts: an expression or a plain value.
template <class T>
concept Operand = Expression<T> || PlainOperand<T>;

/// A constant value (no design variables).
template <class V>
class Constant : public ConstantLeafBase {
  static_assert(ValueTraits<V>::kSupported,
                "ctopt::expr::Constant: value must be double, a fixed-size Eigen matrix or a LieGroup");

 public:
  using Value = V;  ///< the type of the value this node produces
  /// Dimension of the value's tangent space (columns of the adjoint).
  static constexpr int kTangentDim = ValueTraits<V>::kTangentDim;
  static constexpr bool kIsConstantLeaf = true;  ///< parents may read value() instead of caching it
  struct Cache {};

  /// A constant with an optional name (printed instead of the value when given).
  explicit Constant(V value, std::string name = {})
      : value_(std::move(value)), name_(name.empty() ? nullptr : std::make_shared<const std::string>(std::move(name))) {}

  /// The stored value.
  const V& value() const { return value_; }
  /// Returns the stored value.
  Value forward(const EvalContext&, Cache&) const { return value_; }
  /// Constants have no design variables: never reached (propagate skips constant children).
  template <int R>
  void backward(const Cache&, const Adjoint<R, kTangentDim>&, const JacobianSink&) const {}
  /// Prints the name, or the value if unnamed.
  void print(std::ostream& os) const {
    if (name_) {
      os << *name_;
    } else {
      detail::print_value(os, value_);
    }
  }

 private:
  V value_;
  std::shared_ptr<const std::string> name_;  // null: unnamed (copies of a named constant share the name)
};

/// A named or unnamed constant from a plain value (double, fixed-size Eigen object, group element).
template <PlainOperand T>
auto constant(T&& value, std::string name = {}) {
  using V = typename detail::PlainValue<std::remove_cvref_t<T>>::type;
  if constexpr (!std::is_same_v<V, double> && !LieGroup<V>) {
    static_assert(V::RowsAtCompileTime != Eigen::Dynamic && V::ColsAtCompileTime != Eigen::Dynamic,
                  "ctopt::expr: constants must have a size known at compile time");
  }
  return Constant<V>(V(std::forward<T>(value)), std::move(name));
}

/// An expression from an operand: expressions are copied (or moved), plain values become constants.
template <Operand T>
auto as_expression(T&& t) {
  if constexpr (Expression<T>) {
    return std::remove_cvref_t<T>(std::forward<T>(t));
  } else {
    return constant(std::forward<T>(t));
  }
}

/// The expression type an operand is stored as.
template <Operand T>
using as_expression_t = decltype(as_expression(std::declval<T>()));

}  // namespace ctopt::expr

/// \file
/// ctopt/spline/any_spline.hpp — a Lie-group spline whose order is chosen at run time.
///
/// AnySpline<G> holds one LieSpline<G, O> for O in kMinOrder … kMaxOrder (2 … 16) in a std::variant
/// and forwards value / derivative / angular rates to it. It is what file loading and `ctopt eval`
/// use; code that needs speed or Jacobians should get the typed spline with visit() or get<O>().
///
///     AnySpline<S3> s(knots, vertices);              // order = knots.order(), checked to be 2 … 16
///     s.value(t); s.derivative(t, 2); s.angular_velocity_body(t);
///     s.visit([](const auto& typed) { ... typed is LieSpline<S3, O> ... });
#pragma once

#include <concepts>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "ctopt/core/error.hpp"
#include "ctopt/lie/s3.hpp"
#include "ctopt/spline/lie_spline.hpp"
#include "ctopt/spline/order_dispatch.hpp"

namespace ctopt {

namespace detail {
template <LieGroup G, class Sequence>
struct SplineVariantImpl;
template <LieGroup G, int... I>
struct SplineVariantImpl<G, std::integer_sequence<int, I...>> {
  using type = std::variant<LieSpline<G, kMinOrder + I>...>;
};
}  // namespace detail

/// A LieSpline<G, O> with the order O ∈ 2 … 16 chosen at run time.
template <LieGroup G>
class AnySpline {
 public:
  using Ambient = typename G::Ambient;  ///< coordinates of an element in the ambient algebra A (kAmbientDim)
  /// std::variant over LieSpline<G, 2> … LieSpline<G, 16>.
  using Variant = typename detail::SplineVariantImpl<
      G, std::make_integer_sequence<int, kMaxOrder - kMinOrder + 1>>::type;

  /// Builds LieSpline<G, knots.order()>; throws ctopt::InvalidArgument for an order outside
  /// 2 … 16 and for everything LieSpline's constructor rejects.
  AnySpline(KnotSequence knots, std::vector<G> control_vertices)
      : spline_(make(std::move(knots), std::move(control_vertices))) {}

  /// Wraps a typed spline.
  template <int Order>
  AnySpline(LieSpline<G, Order> spline)  // NOLINT(google-explicit-constructor): a widening
      : spline_(std::move(spline)) {}

  /// The order O.
  int order() const { return static_cast<int>(spline_.index()) + kMinOrder; }
  /// The knot sequence.
  const KnotSequence& knots() const {
    return visit([](const auto& s) -> const KnotSequence& { return s.knots(); });
  }
  /// All K control vertices.
  const std::vector<G>& control_vertices() const {
    return visit([](const auto& s) -> const std::vector<G>& { return s.control_vertices(); });
  }
  /// K.
  int num_control_vertices() const { return static_cast<int>(control_vertices().size()); }
  /// Start of the valid range.
  double t_min() const { return knots().t_min(); }
  /// End of the valid range (accepted).
  double t_max() const { return knots().t_max(); }

  /// g(t) (Eq. 12).
  G value(double t) const {
    return visit([t](const auto& s) { return s.value(t); });
  }
  /// d^k g/dt^k (ambient), k = 0 … 3 (Eq. 15–17).
  Ambient derivative(double t, int k) const {
    return visit([t, k](const auto& s) { return Ambient(s.derivative(t, k)); });
  }
  /// S3: ω_b (Eq. 36).
  Eigen::Vector3d angular_velocity_body(double t) const requires std::same_as<G, S3> {
    return visit([t](const auto& s) { return s.angular_velocity_body(t); });
  }
  /// S3: ω_a (Eq. 35).
  Eigen::Vector3d angular_velocity_inertial(double t) const requires std::same_as<G, S3> {
    return visit([t](const auto& s) { return s.angular_velocity_inertial(t); });
  }
  /// S3: α_b (Eq. 37).
  Eigen::Vector3d angular_acceleration_body(double t) const requires std::same_as<G, S3> {
    return visit([t](const auto& s) { return s.angular_acceleration_body(t); });
  }

  /// Calls f(const LieSpline<G, O>&) and returns its result (all alternatives must agree).
  template <class F>
  decltype(auto) visit(F&& f) const {
    return std::visit(std::forward<F>(f), spline_);
  }
  /// Calls f(LieSpline<G, O>&) for modification.
  template <class F>
  decltype(auto) visit_mutable(F&& f) {
    return std::visit(std::forward<F>(f), spline_);
  }
  /// The typed spline; throws ctopt::InvalidArgument if the order is not Order.
  template <int Order>
  const LieSpline<G, Order>& get() const {
    if (order() != Order) {
      throw InvalidArgument("AnySpline::get: the spline has order " + std::to_string(order()) +
                            ", expected order " + std::to_string(Order));
    }
    return std::get<LieSpline<G, Order>>(spline_);
  }
  /// The variant itself.
  const Variant& variant() const { return spline_; }

 private:
  static Variant make(KnotSequence knots, std::vector<G> vertices) {
    const int order = knots.order();
    return dispatch_order(order, [&](auto o) -> Variant {
      return Variant(LieSpline<G, decltype(o)::value>(std::move(knots), std::move(vertices)));
    });
  }

  Variant spline_;
};

}  // namespace ctopt

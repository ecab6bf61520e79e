// Tests of dispatch_order and AnySpline<G> (runtime order).
#include "ctopt/spline/order_dispatch.hpp"

#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/expect_error.hpp"

#include "ctopt/core/error.hpp"
#include "ctopt/lie/rn.hpp"
#include "ctopt/lie/s3.hpp"
#include "ctopt/spline/any_spline.hpp"
#include "lie_spline_property.hpp"

namespace ctopt {
namespace {

using test_support::expect_invalid;

TEST(OrderDispatch, CallsTheMatchingOrder) {
  for (int order = kMinOrder; order <= kMaxOrder; ++order) {
    EXPECT_EQ(dispatch_order(order, [](auto o) { return decltype(o)::value; }), order);
    int seen = 0;
    dispatch_order(order, [&](auto o) { seen = decltype(o)::value; });
    EXPECT_EQ(seen, order);
    // A move-only, non-default-constructible result.
    auto p = dispatch_order(order, [](auto o) { return std::make_unique<int>(decltype(o)::value * 2); });
    EXPECT_EQ(*p, 2 * order);
  }
  int storage[kMaxOrder + 1] = {};
  int& ref = dispatch_order(5, [&](auto o) -> int& { return storage[decltype(o)::value]; });
  EXPECT_EQ(&ref, &storage[5]);
}

TEST(OrderDispatch, Errors) {
  const auto f = [](auto o) { return decltype(o)::value; };
  expect_invalid([&] { dispatch_order(1, f); },
                 "spline order 1 is not supported, expected 2..16 (the order is the polynomial degree + 1");
  expect_invalid([&] { dispatch_order(0, f); }, "spline order 0 is not supported, expected 2..16");
  expect_invalid([&] { dispatch_order(-3, f); }, "spline order -3 is not supported");
  expect_invalid([&] { dispatch_order(17, f); }, "spline order 17 is not supported, expected 2..16");
  expect_invalid([] { check_supported_order(100); }, "spline order 100 is not supported");
}

TEST(AnySpline, ForwardsToTheTypedSpline) {
  std::mt19937 rng(21);
  for (int order = kMinOrder; order <= kMaxOrder; ++order) {
    const KnotSequence k = test::random_knots(rng, order, 3);
    const std::vector<S3> g = test::random_vertices<S3>(rng, k.num_control_vertices(), 0.3);
    const AnySpline<S3> any(k, g);
    EXPECT_EQ(any.order(), order);
    EXPECT_EQ(any.num_control_vertices(), k.num_control_vertices());
    EXPECT_EQ(any.knots().knots(), k.knots());
    EXPECT_EQ(any.t_min(), k.t_min());
    EXPECT_EQ(any.t_max(), k.t_max());
    dispatch_order(order, [&](auto o) {
      constexpr int O = decltype(o)::value;
      const LieSpline<S3, O>& typed = any.get<O>();
      for (double t : test::random_times(rng, k, 3)) {
        EXPECT_EQ(any.value(t).coeffs(), typed.value(t).coeffs());
        EXPECT_EQ(any.derivative(t, 2), typed.derivative(t, 2));
        EXPECT_EQ(any.angular_velocity_body(t), typed.angular_velocity_body(t));
        EXPECT_EQ(any.angular_velocity_inertial(t), typed.angular_velocity_inertial(t));
        EXPECT_EQ(any.angular_acceleration_body(t), typed.angular_acceleration_body(t));
      }
    });
  }
}

TEST(AnySpline, FromTypedAndRn) {
  std::mt19937 rng(22);
  const KnotSequence k = test::random_knots(rng, 4, 3);
  const LieSpline<R3, 4> typed(k, test::random_vertices<R3>(rng, k.num_control_vertices(), 1.0));
  AnySpline<R3> any = typed;
  EXPECT_EQ(any.order(), 4);
  EXPECT_EQ(any.value(k.t_min()).coeffs(), typed.value(k.t_min()).coeffs());
  any.visit_mutable([](auto& s) { s.set_control_vertex(0, R3::identity()); });
  EXPECT_EQ(any.control_vertices()[0].coeffs(), R3::identity().coeffs());
  expect_invalid([&] { any.get<5>(); }, "AnySpline::get: the spline has order 4, expected order 5");
}

TEST(AnySpline, Errors) {
  std::mt19937 rng(23);
  const KnotSequence k17 = KnotSequence::uniform(0.0, 1.0, 0.5, 17);
  expect_invalid([&] { AnySpline<S3>(k17, std::vector<S3>(k17.num_control_vertices())); },
                 "spline order 17 is not supported, expected 2..16");
  const KnotSequence k = KnotSequence::uniform(0.0, 1.0, 0.5, 6);
  expect_invalid([&] { AnySpline<S3>(k, std::vector<S3>(3)); },
                 "3 control vertices given, expected K = I - O = 7");
  const AnySpline<S3> any(k, std::vector<S3>(7));
  expect_invalid([&] { any.value(1.5); }, "t = 1.5 is outside the valid range [0, 1]");
}

}  // namespace
}  // namespace ctopt

/// \file
/// ctopt/spline/order_dispatch.hpp — from a runtime spline order to a compile-time one.
///
/// LieSpline<G, Order> takes the order as a template parameter (fixed-size Eigen types in the hot
/// path). Code that learns the order at run time (files, command line) calls
///
///     dispatch_order(order, [&](auto order_constant) {
///       constexpr int O = decltype(order_constant)::value;   // 2 … 16
///       ... LieSpline<S3, O> ...
///     });
///
/// which calls the functor with std::integral_constant<int, O>{} for the matching O in
/// kMinOrder … kMaxOrder (Boost.Hana range) and returns its result; every instantiation of the
/// functor must return the same type. Orders outside 2 … 16 throw ctopt::InvalidArgument.
#pragma once

#include <optional>
#include <string>
#include <type_traits>
#include <utility>

#include <boost/hana/for_each.hpp>
#include <boost/hana/range.hpp>

#include "ctopt/core/error.hpp"

namespace ctopt {

/// Smallest spline order supported by the runtime dispatch (linear spline, Eq. 12 with O = 2).
constexpr int kMinOrder = 2;
/// Largest spline order supported by the runtime dispatch (explicit instantiations exist up to it).
constexpr int kMaxOrder = 16;

namespace detail {
[[noreturn]] inline void throw_bad_order(int order) {
  std::string msg = "spline order " + std::to_string(order) + " is not supported, expected " +
                    std::to_string(kMinOrder) + ".." + std::to_string(kMaxOrder);
  if (order < kMinOrder) {
    msg += " (the order is the polynomial degree + 1; order 1 would be piecewise constant)";
  }
  throw InvalidArgument(msg);
}
}  // namespace detail

/// Throws ctopt::InvalidArgument ("spline order X is not supported, expected 2..16") unless
/// kMinOrder ≤ order ≤ kMaxOrder.
inline void check_supported_order(int order) {
  if (order < kMinOrder || order > kMaxOrder) detail::throw_bad_order(order);
}

/// Calls f(std::integral_constant<int, O>{}) with O == order and returns its result; throws
/// ctopt::InvalidArgument for orders outside kMinOrder … kMaxOrder (message names the order and
/// the supported range).
template <class F>
decltype(auto) dispatch_order(int order, F&& f) {
  check_supported_order(order);
  using Result = decltype(f(std::integral_constant<int, kMinOrder>{}));
  if constexpr (std::is_void_v<Result>) {
    boost::hana::for_each(boost::hana::range_c<int, kMinOrder, kMaxOrder + 1>, [&](auto o) {
      if (decltype(o)::value == order) f(std::integral_constant<int, decltype(o)::value>{});
    });
  } else if constexpr (std::is_reference_v<Result>) {
    std::remove_reference_t<Result>* result = nullptr;
    boost::hana::for_each(boost::hana::range_c<int, kMinOrder, kMaxOrder + 1>, [&](auto o) {
      if (decltype(o)::value == order) {
        result = &f(std::integral_constant<int, decltype(o)::value>{});
      }
    });
    return static_cast<Result>(*result);
  } else {
    std::optional<Result> result;  // the matching branch constructs it in place
    boost::hana::for_each(boost::hana::range_c<int, kMinOrder, kMaxOrder + 1>, [&](auto o) {
      if (decltype(o)::value == order) {
        result.emplace(f(std::integral_constant<int, decltype(o)::value>{}));
      }
    });
    return Result(std::move(*result));
  }
}

}  // namespace ctopt

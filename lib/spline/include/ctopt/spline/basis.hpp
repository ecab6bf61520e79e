/// \file
/// ctopt/spline/basis.hpp — B-spline basis functions and the cumulative basis (Eq. 10, 11).
///
/// For a knot sequence of order O (see knot_sequence.hpp for the index mapping) and a time t in the
/// valid range, exactly O basis functions b_j = B_{j,O} are non-zero: those of the control vertices
/// first_vertex … first_vertex + O − 1, where first_vertex = KnotSequence::segment(t) = s(i) (0-based).
/// The basis is the de Boor / Cox–de Boor one for arbitrary nondecreasing knots (repeated knots
/// included); time derivatives 0 … 3 are computed analytically (derivatives above the degree are 0).
///
///     basis_values<O>(knots, t)      b(j, k) = d^k/dt^k b_{first_vertex + j}(t), j = 0 … O−1, k = 0 … 3.
///     cumulative_basis<O>(knots, t)  beta(j, k) = d^k/dt^k β_{i,j}(t) with (Eq. 11)
///                                     β_{i,j}(t) = Σ_{m = j}^{O−1} b_{first_vertex + m}(t),
///                                    so β_{i,0} ≡ 1 (column 0 is [1, 0, 0, 0] exactly) and
///                                    β_{i,j} for j = 1 … O−1 are the paper's β_{i,j}.
///
/// With these, a vector-space spline is f(t) = Σ_j b(j,0) c_{first_vertex+j} (Eq. 10)
/// = c_{first_vertex} + Σ_{j≥1} beta(j,0) (c_{first_vertex+j} − c_{first_vertex+j−1}) (Eq. 11).
///
/// The template versions return fixed-size Eigen matrices and do not allocate for O ≤ 16; the
/// runtime-order overloads (no template argument) return Eigen::MatrixXd of size O × 4.
/// Every function throws ctopt::InvalidArgument if t is outside [t_min, t_max] or NaN, and the
/// template versions also if knots.order() != O.
#pragma once

#include <Eigen/Core>

#include "ctopt/spline/knot_sequence.hpp"

namespace ctopt {

/// Non-zero B-spline basis functions at t and their time derivatives (Eq. 10).
template <int Order>
struct BasisValues {
  int first_vertex = 0;                 ///< s(i), 0-based index of the first active vertex
  Eigen::Matrix<double, Order, 4> b;    ///< b(j, k) = d^k/dt^k b_{first_vertex + j}(t)
};

/// Cumulative basis functions at t and their time derivatives (Eq. 11).
template <int Order>
struct CumulativeBasisValues {
  int first_vertex = 0;                 ///< s(i), 0-based index of the first active vertex
  Eigen::Matrix<double, Order, 4> beta; ///< beta(j, k) = d^k/dt^k β_{i,j}(t); row 0 = [1, 0, 0, 0]
};

/// Runtime-order version of BasisValues (b is O × 4).
struct DynamicBasisValues {
  int first_vertex = 0;  ///< s(i), 0-based index of the first active vertex
  Eigen::MatrixXd b;     ///< b(j, k) = d^k/dt^k b_{first_vertex + j}(t) (O × 4)
};

/// Runtime-order version of CumulativeBasisValues (beta is O × 4).
struct DynamicCumulativeBasisValues {
  int first_vertex = 0;  ///< s(i), 0-based index of the first active vertex
  Eigen::MatrixXd beta;  ///< beta(j, k) = d^k/dt^k β_{i,j}(t) (O × 4); row 0 = [1, 0, 0, 0]
};

namespace detail {
/// Throws ctopt::InvalidArgument unless knots.order() == order ("<where>: knot sequence of order
/// X, expected order Y").
void check_knot_order(const KnotSequence& knots, int order, const char* where);
/// Writes the O × 4 basis matrix (column-major, O = knots.order()) for the knot interval
/// `interval` (as returned by KnotSequence::knot_interval) at t into out.
void evaluate_basis(const KnotSequence& knots, int interval, double t, double* out);
/// Turns an O × 4 basis matrix (column-major) into the cumulative one, in place.
void basis_to_cumulative(int order, double* values);
}  // namespace detail

/// The O non-zero basis functions b_{s(i)} … b_i at t and their derivatives 0 … 3 (Eq. 10; de Boor).
template <int Order>
BasisValues<Order> basis_values(const KnotSequence& knots, double t) {
  static_assert(Order >= 2, "B-spline order must be >= 2");
  detail::check_knot_order(knots, Order, "basis_values");
  BasisValues<Order> r;
  const int interval = knots.knot_interval(t);
  r.first_vertex = interval - (Order - 1);
  detail::evaluate_basis(knots, interval, t, r.b.data());
  return r;
}

/// The cumulative basis β_{i,0} … β_{i,O−1} at t and their derivatives 0 … 3 (Eq. 11).
template <int Order>
CumulativeBasisValues<Order> cumulative_basis(const KnotSequence& knots, double t) {
  static_assert(Order >= 2, "B-spline order must be >= 2");
  detail::check_knot_order(knots, Order, "cumulative_basis");
  CumulativeBasisValues<Order> r;
  const int interval = knots.knot_interval(t);
  r.first_vertex = interval - (Order - 1);
  detail::evaluate_basis(knots, interval, t, r.beta.data());
  detail::basis_to_cumulative(Order, r.beta.data());
  return r;
}

/// Runtime-order basis_values: O = knots.order(), b is O × 4.
DynamicBasisValues basis_values(const KnotSequence& knots, double t);

/// Runtime-order cumulative_basis: O = knots.order(), beta is O × 4.
DynamicCumulativeBasisValues cumulative_basis(const KnotSequence& knots, double t);

}  // namespace ctopt

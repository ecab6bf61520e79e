/// \file
/// ctopt/spline/knot_sequence.hpp — the knot sequence of a B-spline and its valid time range.
///
/// Seed paper Section III.B. A B-spline of order O (polynomial degree O − 1) on I nondecreasing knots
/// t_1 ≤ … ≤ t_I (I ≥ 2O) has K = I − O control vertices and is defined on the valid range
/// [t_O, t_{I−O+1}), where exactly O basis functions are active. For t ∈ [t_i, t_{i+1}) the active
/// control vertices are g_{s(i)} … g_i with s(i) = i − (O − 1).
///
/// Index mapping (ctopt is 0-based, the paper 1-based):
///
///     knots()[k]            = paper t_{k+1}           (paper t_1 = knots()[0])
///     control vertex k      = paper g_{k+1}
///     t_min()               = paper t_O              = knots()[O − 1]
///     t_max()               = paper t_{I−O+1}        = knots()[I − O]
///     knot_interval(t) = i0 = paper i − 1, with knots()[i0] ≤ t < knots()[i0 + 1]
///     segment(t)            = paper s(i) − 1 = i0 − (O − 1), the 0-based index of the first of the O
///                             active control vertices (the same formula holds in both indexings).
///
/// Closed end: the paper's valid range is half-open; ctopt also accepts t == t_max and evaluates there
/// with the last non-empty knot interval (the left limit, which equals the value by continuity for
/// simple end knots). Repeated knots (multiplicity > 1) inside the valid range are allowed: empty knot
/// intervals are never returned by knot_interval.
#pragma once

#include <vector>

namespace ctopt {

/// A validated, nondecreasing B-spline knot sequence together with the spline order (Section III.B).
class KnotSequence {
 public:
  /// Validates and stores the knots. Throws ctopt::InvalidArgument (the message names the offending
  /// value or index and what was expected) if order < 2, knots.size() < 2·order, a knot is not
  /// finite, the knots decrease somewhere, or the valid range [t_O, t_{I−O+1}] is empty.
  KnotSequence(std::vector<double> knots, int order);

  /// Uniform knots with the given spacing whose valid range starts at t_begin (t_min() == t_begin)
  /// and covers t_end (t_max() ≥ t_end, the smallest such multiple of the spacing up to round-off).
  /// Throws ctopt::InvalidArgument for non-finite arguments, spacing ≤ 0, t_end ≤ t_begin, order < 2,
  /// or more than 1e8 segments.
  static KnotSequence uniform(double t_begin, double t_end, double spacing, int order);

  /// Uniform knots with exactly num_segments knot intervals in the valid range, t_min() == t_begin and
  /// t_max() == t_end exactly. Throws ctopt::InvalidArgument for non-finite arguments,
  /// t_end ≤ t_begin, num_segments < 1, or order < 2.
  static KnotSequence uniform_count(double t_begin, double t_end, int num_segments, int order);

  /// The order O (polynomial degree + 1).
  int order() const { return order_; }
  /// The knots t_1 … t_I (0-based: knots()[0] = paper t_1).
  const std::vector<double>& knots() const { return knots_; }
  /// I, the number of knots.
  int num_knots() const { return static_cast<int>(knots_.size()); }
  /// K = I − O, the number of control vertices.
  int num_control_vertices() const { return num_knots() - order_; }
  /// Number of knot intervals of the valid range, I − 2O + 1 (empty intervals of repeated knots
  /// included).
  int num_segments() const { return num_knots() - 2 * order_ + 1; }
  /// Start of the valid range, paper t_O = knots()[O − 1].
  double t_min() const { return knots_[static_cast<std::size_t>(order_ - 1)]; }
  /// End of the valid range, paper t_{I−O+1} = knots()[I − O] (accepted by segment(), see top).
  double t_max() const { return knots_[static_cast<std::size_t>(num_knots() - order_)]; }
  /// True if t_min() ≤ t ≤ t_max() (false for NaN).
  bool contains(double t) const { return t >= t_min() && t <= t_max(); }

  /// The 0-based index i0 of the non-empty knot interval [knots()[i0], knots()[i0 + 1]) containing t
  /// (paper i − 1); for t == t_max() the last non-empty interval. Always O − 1 ≤ i0 ≤ I − O − 1.
  /// Throws ctopt::InvalidArgument naming t and [t_min, t_max] if t is outside the valid range or NaN.
  int knot_interval(double t) const;

  /// The 0-based index of the first of the O active control vertices at t, s(i) (Section III.B):
  /// knot_interval(t) − (O − 1), in 0 … K − O. Throws like knot_interval.
  int segment(double t) const { return knot_interval(t) - (order_ - 1); }

 private:
  std::vector<double> knots_;
  int order_;
};

}  // namespace ctopt

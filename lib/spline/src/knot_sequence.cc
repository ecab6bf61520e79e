#include "ctopt/spline/knot_sequence.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"

namespace ctopt {
namespace {

void check_order(int order, const char* where) {
  if (order < 2) {
    throw InvalidArgument(std::string(where) + ": spline order " + std::to_string(order) +
                          " is invalid, expected an order >= 2 (order = polynomial degree + 1)");
  }
}

void check_finite(double value, const char* where, const char* name) {
  if (!std::isfinite(value)) {
    throw InvalidArgument(std::string(where) + ": " + name + " " + format_double(value) +
                          " is not finite, expected a finite number");
  }
}

}  // namespace

KnotSequence::KnotSequence(std::vector<double> knots, int order)
    : knots_(std::move(knots)), order_(order) {
  check_order(order_, "KnotSequence");
  const std::size_t needed = 2 * static_cast<std::size_t>(order_);
  if (knots_.size() < needed) {
    throw InvalidArgument("KnotSequence: " + std::to_string(knots_.size()) +
                          " knots are too few for order " + std::to_string(order_) +
                          ", expected at least 2*order = " + std::to_string(needed));
  }
  for (std::size_t k = 0; k < knots_.size(); ++k) {
    if (!std::isfinite(knots_[k])) {
      throw InvalidArgument("KnotSequence: knot " + std::to_string(k) + " is " +
                            format_double(knots_[k]) + ", expected a finite number");
    }
    if (k > 0 && knots_[k] < knots_[k - 1]) {
      throw InvalidArgument("KnotSequence: knots decrease at index " + std::to_string(k) + " (" +
                            format_double(knots_[k - 1]) + " then " + format_double(knots_[k]) +
                            "), expected a nondecreasing sequence");
    }
  }
  if (!(t_min() < t_max())) {
    throw InvalidArgument("KnotSequence: the valid range [t_min, t_max] = [" +
                          format_double(t_min()) + ", " + format_double(t_max()) +
                          "] (knots " + std::to_string(order_ - 1) + " and " +
                          std::to_string(num_knots() - order_) +
                          ") is empty, expected t_min < t_max");
  }
}

KnotSequence KnotSequence::uniform(double t_begin, double t_end, double spacing, int order) {
  check_order(order, "KnotSequence::uniform");
  check_finite(t_begin, "KnotSequence::uniform", "t_begin");
  check_finite(t_end, "KnotSequence::uniform", "t_end");
  check_finite(spacing, "KnotSequence::uniform", "spacing");
  if (!(spacing > 0.0)) {
    throw InvalidArgument("KnotSequence::uniform: spacing " + format_double(spacing) +
                          " is invalid, expected a spacing > 0");
  }
  if (!(t_end > t_begin)) {
    throw InvalidArgument("KnotSequence::uniform: t_end " + format_double(t_end) +
                          " is not after t_begin " + format_double(t_begin) +
                          ", expected t_end > t_begin");
  }
  const double ratio = (t_end - t_begin) / spacing;
  if (!(ratio <= 1e8)) {
    throw InvalidArgument("KnotSequence::uniform: spacing " + format_double(spacing) + " over [" +
                          format_double(t_begin) + ", " + format_double(t_end) + "] needs " +
                          format_double(std::ceil(ratio)) +
                          " segments, expected at most 1e8");
  }
  long n = std::max(1L, static_cast<long>(std::ceil(ratio)));
  // Round-off: drop a segment that is not needed, add one if the end is not covered.
  if (n > 1 && t_begin + static_cast<double>(n - 1) * spacing >= t_end) --n;
  while (t_begin + static_cast<double>(n) * spacing < t_end) ++n;
  const long num_knots = n + 2L * order - 1;
  std::vector<double> knots(static_cast<std::size_t>(num_knots));
  for (long k = 0; k < num_knots; ++k) {
    knots[static_cast<std::size_t>(k)] =
        t_begin + static_cast<double>(k - (order - 1)) * spacing;
  }
  return KnotSequence(std::move(knots), order);
}

KnotSequence KnotSequence::uniform_count(double t_begin, double t_end, int num_segments,
                                         int order) {
  check_order(order, "KnotSequence::uniform_count");
  check_finite(t_begin, "KnotSequence::uniform_count", "t_begin");
  check_finite(t_end, "KnotSequence::uniform_count", "t_end");
  if (!(t_end > t_begin)) {
    throw InvalidArgument("KnotSequence::uniform_count: t_end " + format_double(t_end) +
                          " is not after t_begin " + format_double(t_begin) +
                          ", expected t_end > t_begin");
  }
  if (num_segments < 1) {
    throw InvalidArgument("KnotSequence::uniform_count: num_segments " +
                          std::to_string(num_segments) + " is invalid, expected >= 1");
  }
  const double spacing = (t_end - t_begin) / num_segments;
  const int num_knots = num_segments + 2 * order - 1;
  std::vector<double> knots(static_cast<std::size_t>(num_knots));
  for (int k = 0; k < num_knots; ++k) {
    const int m = k - (order - 1);  // knot m of the valid range, 0 … num_segments
    knots[static_cast<std::size_t>(k)] =
        m == num_segments ? t_end : t_begin + static_cast<double>(m) * spacing;
  }
  return KnotSequence(std::move(knots), order);
}

int KnotSequence::knot_interval(double t) const {
  if (!contains(t)) {
    throw InvalidArgument("spline evaluation time t = " + format_double(t) +
                          " is outside the valid range [" + format_double(t_min()) + ", " +
                          format_double(t_max()) + "], expected t_min <= t <= t_max");
  }
  const int first = order_ - 1;
  const int last = num_knots() - order_ - 1;  // last interval of the valid range
  // First knot strictly greater than t, searched among knots[first + 1 … last + 1].
  const auto begin = knots_.begin() + first + 1;
  const auto end = knots_.begin() + last + 2;
  int i = static_cast<int>(std::upper_bound(begin, end, t) - knots_.begin()) - 1;
  if (i > last) i = last;  // t == t_max (or repeated knots at t_max)
  while (knots_[static_cast<std::size_t>(i)] == knots_[static_cast<std::size_t>(i + 1)]) --i;
  return i;
}

}  // namespace ctopt

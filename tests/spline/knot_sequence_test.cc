// Tests of ctopt::KnotSequence: index mapping, segment lookup, uniform constructors, error paths.
#include "ctopt/spline/knot_sequence.hpp"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "common/expect_error.hpp"

#include "ctopt/core/error.hpp"

namespace ctopt {
namespace {

using test_support::expect_invalid;

TEST(KnotSequence, IndexMappingAndRange) {
  // I = 8 knots, O = 3: K = 5, valid range [t_3, t_6] = [knots[2], knots[5]].
  const KnotSequence k({0, 1, 2, 3, 4, 5, 6, 7}, 3);
  EXPECT_EQ(k.order(), 3);
  EXPECT_EQ(k.num_knots(), 8);
  EXPECT_EQ(k.num_control_vertices(), 5);
  EXPECT_EQ(k.num_segments(), 3);
  EXPECT_DOUBLE_EQ(k.t_min(), 2.0);
  EXPECT_DOUBLE_EQ(k.t_max(), 5.0);
  EXPECT_EQ(k.knot_interval(2.0), 2);
  EXPECT_EQ(k.segment(2.0), 0);
  EXPECT_EQ(k.segment(2.999), 0);
  EXPECT_EQ(k.segment(3.0), 1);
  EXPECT_EQ(k.segment(4.5), 2);
  EXPECT_EQ(k.segment(5.0), 2);  // closed end: last segment
  EXPECT_TRUE(k.contains(5.0));
  EXPECT_FALSE(k.contains(std::nan("")));
}

TEST(KnotSequence, RepeatedKnotsSkipEmptyIntervals) {
  // O = 2, knots 0 1 1 1 2 3: valid range [knots[1], knots[4]] = [1, 2]; intervals 1, 2 empty.
  const KnotSequence k({0, 1, 1, 1, 2, 3}, 2);
  EXPECT_EQ(k.knot_interval(1.0), 3);
  EXPECT_EQ(k.knot_interval(1.5), 3);
  EXPECT_EQ(k.knot_interval(2.0), 3);
  // Repeated knots at the end of the valid range: t_max uses the last non-empty interval.
  const KnotSequence e({0, 1, 2, 2, 2, 3}, 2);  // valid [1, 2], interval 2 empty
  EXPECT_EQ(e.knot_interval(2.0), 1);
  EXPECT_EQ(e.knot_interval(1.2), 1);
}

TEST(KnotSequence, Uniform) {
  const KnotSequence k = KnotSequence::uniform(10.0, 12.5, 0.5, 4);
  EXPECT_DOUBLE_EQ(k.t_min(), 10.0);
  EXPECT_DOUBLE_EQ(k.t_max(), 12.5);
  EXPECT_EQ(k.num_segments(), 5);
  EXPECT_EQ(k.num_control_vertices(), 5 + 3);
  for (int i = 1; i < k.num_knots(); ++i) {
    EXPECT_NEAR(k.knots()[i] - k.knots()[i - 1], 0.5, 1e-12);
  }
  // Not a multiple: t_max covers t_end with the next multiple.
  const KnotSequence c = KnotSequence::uniform(0.0, 1.01, 0.25, 2);
  EXPECT_EQ(c.num_segments(), 5);
  EXPECT_GE(c.t_max(), 1.01);
  // Round-off: 0.3 / 0.1 is 2.9999999999999996.
  const KnotSequence r = KnotSequence::uniform(0.0, 0.3, 0.1, 3);
  EXPECT_EQ(r.num_segments(), 3);
  EXPECT_GE(r.t_max(), 0.3);
  // A span shorter than the spacing gives one segment.
  EXPECT_EQ(KnotSequence::uniform(0.0, 0.1, 1.0, 5).num_segments(), 1);
}

TEST(KnotSequence, UniformCount) {
  const KnotSequence k = KnotSequence::uniform_count(-1.0, 2.0, 7, 6);
  EXPECT_EQ(k.num_segments(), 7);
  EXPECT_EQ(k.t_min(), -1.0);
  EXPECT_EQ(k.t_max(), 2.0);
  EXPECT_EQ(k.num_control_vertices(), 7 + 5);
}

TEST(KnotSequenceErrors, Constructor) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  expect_invalid([] { KnotSequence({0, 1, 2, 3}, 1); }, "spline order 1 is invalid, expected an order >= 2");
  expect_invalid([] { KnotSequence({0, 1, 2, 3, 4}, 3); },
                 "5 knots are too few for order 3, expected at least 2*order = 6");
  expect_invalid([&] { KnotSequence({0, 1, nan, 3}, 2); }, "knot 2 is nan, expected a finite number");
  expect_invalid([&] { KnotSequence({0, 1, 2, inf}, 2); }, "knot 3 is inf");
  expect_invalid([] { KnotSequence({0, 1, 3, 2}, 2); },
                 "knots decrease at index 3 (3 then 2), expected a nondecreasing sequence");
  expect_invalid([] { KnotSequence({0, 1, 1, 2}, 2); },
                 "valid range [t_min, t_max] = [1, 1] (knots 1 and 2) is empty");
}

TEST(KnotSequenceErrors, Segment) {
  const KnotSequence k({0, 1, 2, 3, 4, 5}, 3);  // valid [2, 3]
  expect_invalid([&] { k.segment(1.5); }, "t = 1.5 is outside the valid range [2, 3]");
  expect_invalid([&] { k.segment(3.25); }, "t = 3.25 is outside the valid range [2, 3]");
  expect_invalid([&] { k.segment(std::nan("")); }, "t = nan is outside the valid range [2, 3]");
  expect_invalid([&] { k.knot_interval(-std::numeric_limits<double>::infinity()); },
                 "t = -inf is outside");
}

TEST(KnotSequenceErrors, Uniform) {
  expect_invalid([] { KnotSequence::uniform(0, 1, 0.0, 4); }, "spacing 0 is invalid, expected a spacing > 0");
  expect_invalid([] { KnotSequence::uniform(0, 1, -0.5, 4); }, "spacing -0.5 is invalid");
  expect_invalid([] { KnotSequence::uniform(1, 1, 0.5, 4); },
                 "t_end 1 is not after t_begin 1, expected t_end > t_begin");
  expect_invalid([] { KnotSequence::uniform(0, std::nan(""), 0.5, 4); }, "t_end nan is not finite");
  expect_invalid([] { KnotSequence::uniform(0, 1, std::numeric_limits<double>::infinity(), 4); },
                 "spacing inf is not finite");
  expect_invalid([] { KnotSequence::uniform(0, 1, 0.5, 0); }, "spline order 0 is invalid");
  expect_invalid([] { KnotSequence::uniform(0, 1e9, 1e-3, 4); }, "expected at most 1e8");
  expect_invalid([] { KnotSequence::uniform_count(0, 1, 0, 4); }, "num_segments 0 is invalid, expected >= 1");
  expect_invalid([] { KnotSequence::uniform_count(2, 1, 3, 4); }, "t_end 1 is not after t_begin 2");
}

}  // namespace
}  // namespace ctopt

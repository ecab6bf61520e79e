#include "ctopt/core/format.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace ctopt {
namespace {

TEST(FormatDouble, RoundTripsFullPrecision) {
  const double x = 0.1 + 0.2;
  EXPECT_EQ(std::stod(format_double(x)), x);
  EXPECT_EQ(format_double(1.5), "1.5");
}

TEST(FormatDouble, NamesNonFiniteValues) {
  EXPECT_EQ(format_double(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(format_double(-std::numeric_limits<double>::infinity()), "-inf");
}

TEST(FormatValues, VectorsAndMatrices) {
  EXPECT_EQ(format_values(Eigen::Vector2d(1.0, -2.5)), "[1, -2.5]");
  Eigen::Matrix2d m;
  m << 1, 2, 3, 4;
  EXPECT_EQ(format_values(m), "[[1, 2], [3, 4]]");
}

TEST(AllFinite, DetectsNaN) {
  EXPECT_TRUE(all_finite(Eigen::Vector2d(1.0, 2.0)));
  EXPECT_FALSE(all_finite(Eigen::Vector2d(1.0, std::nan(""))));
}

}  // namespace
}  // namespace ctopt

// ctopt/spacecraft/readings.hpp: the paper's sensor noise (Crassidis & Markley's values with the
// misprint of Q_b corrected, ../shared/NOTES.md) times the noise factor F, and its argument check.
#include "ctopt/spacecraft/readings.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "common/expect_error.hpp"

namespace ctopt::spacecraft {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(SpacecraftSensorNoise, PaperValuesTimesTheNoiseFactor) {
  const SensorNoise n1 = SensorNoise::paper();
  EXPECT_DOUBLE_EQ(n1.gyro_rate, std::sqrt(10.0) * 1e-7);
  EXPECT_DOUBLE_EQ(n1.gyro_bias_walk, std::sqrt(10.0) * 1e-10);
  EXPECT_DOUBLE_EQ(n1.sun, 5e-3);
  EXPECT_DOUBLE_EQ(n1.tam, 50.0);
  const SensorNoise n3 = SensorNoise::paper(3.0);
  EXPECT_DOUBLE_EQ(n3.gyro_rate, 3.0 * n1.gyro_rate);
  EXPECT_DOUBLE_EQ(n3.gyro_bias_walk, 3.0 * n1.gyro_bias_walk);
  EXPECT_DOUBLE_EQ(n3.sun, 3.0 * n1.sun);
  EXPECT_DOUBLE_EQ(n3.tam, 3.0 * n1.tam);
  test_support::expect_invalid([] { (void)SensorNoise::paper(0.0); },
                               "SensorNoise::paper: noise_factor = 0, expected a finite value > 0");
  test_support::expect_invalid([] { (void)SensorNoise::paper(-2.0); }, "noise_factor = -2");
  test_support::expect_invalid([] { (void)SensorNoise::paper(kNaN); }, "noise_factor = nan");
}

}  // namespace
}  // namespace ctopt::spacecraft

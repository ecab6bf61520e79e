// ctopt/spacecraft/initialization.hpp: the strategy per sensor set (Section IV.E), gyro integration
// against the closed form, and the q-method sequence on the scenario's bearings.
#include "ctopt/spacecraft/initialization.hpp"

#include <cmath>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "common/expect_error.hpp"
#include "spacecraft/scenario_fixture.hpp"

namespace ctopt::spacecraft {
namespace {

using test::Scenario;
using test_support::expect_invalid;

TEST(Initialization, StrategyFollowsTheSensorSet) {
  EXPECT_EQ(initialization_strategy({true, true, true}), InitializationStrategy::kQMethod);
  EXPECT_EQ(initialization_strategy({false, true, true}), InitializationStrategy::kQMethod);
  EXPECT_EQ(initialization_strategy({true, false, true}), InitializationStrategy::kGyroIntegration);
  EXPECT_EQ(initialization_strategy({true, true, false}), InitializationStrategy::kGyroIntegration);
  EXPECT_EQ(initialization_strategy({false, true, false}), InitializationStrategy::kConstant);
  EXPECT_STREQ(to_string(InitializationStrategy::kGyroIntegration), "gyro integration");
}

TEST(Initialization, GyroIntegrationIsExactForAConstantRate) {
  const Scenario sc;
  const SensorReadings r = sc.readings();
  const AttitudeSequence seq = integrate_gyro(r.gyro, 10.0, 50.0, sc.attitude(10.0), sc.bias);
  ASSERT_EQ(seq.times.size(), 41u);
  for (std::size_t k = 0; k < seq.times.size(); ++k) {
    EXPECT_EQ(seq.times[k], 10.0 + static_cast<double>(k));
    EXPECT_LT(angular_distance_deg(seq.attitudes[k], sc.attitude(seq.times[k])), 1e-10);
  }
  // A start between readings: the first element is the start itself.
  const AttitudeSequence mid = integrate_gyro(r.gyro, 10.5, 12.0, sc.attitude(10.5), sc.bias);
  ASSERT_EQ(mid.times.size(), 3u);
  EXPECT_EQ(mid.times[0], 10.5);
  EXPECT_LT(angular_distance_deg(mid.attitudes[2], sc.attitude(12.0)), 1e-10);
  expect_invalid([&] { (void)integrate_gyro(r.gyro, 500.0, 600.0, S3::identity(), sc.bias); },
                 "integrate_gyro: no gyro reading in [500, 600] s");
}

TEST(Initialization, QMethodSequenceAndBearingTimes) {
  const Scenario sc;
  SensorReadings r = sc.readings();
  const AttitudeSequence seq = qmethod_sequence(r, SensorNoise::paper(1.0), 30.0);
  ASSERT_EQ(seq.times.size(), 31u);
  for (std::size_t k = 0; k < seq.times.size(); ++k) {
    EXPECT_LT(angular_distance_deg(seq.attitudes[k], sc.attitude(seq.times[k])), 1e-9);
  }
  EXPECT_EQ(bearing_times(r, {false, true, true}, 5.0), (std::vector<double>{0, 1, 2, 3, 4, 5}));
  const AttitudeSequence c = constant_sequence({1.0, 2.0}, sc.q0);
  EXPECT_EQ(c.attitudes.size(), 2u);
  r.tam.clear();
  expect_invalid([&] { (void)qmethod_sequence(r, SensorNoise::paper(1.0), 30.0); },
                 "qmethod_sequence: no time in [0, 30] s with both a sun and a TAM reading");
}

}  // namespace
}  // namespace ctopt::spacecraft

// ctopt/spacecraft/spline_problem.hpp: one residual block per reading, quadrature node and prior,
// every block named by sensor and time, and the initial fit following the sequence.
#include "ctopt/spacecraft/spline_problem.hpp"

#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ctopt/spacecraft/initialization.hpp"
#include "spacecraft/scenario_fixture.hpp"

namespace ctopt::spacecraft {
namespace {

using test::Scenario;

// ---- the problem builder --------------------------------------------------------------------

TEST(SplineAttitudeProblem, HasOneBlockPerReadingQuadratureNodeAndPrior) {
  const Scenario sc;
  const SensorReadings r = sc.readings();
  const AttitudeSequence init = qmethod_sequence(r, SensorNoise::paper(1.0), sc.T);
  const SplineAttitudeProblem<4> gyro(r, sc.settings({true, true, true}), {sc.T, 2.0}, init.times, init.attitudes);
  const int n = static_cast<int>(r.gyro.size());  // 121
  const int knots = gyro.knots().num_knots();     // 60 segments + 2·4 − 1 = 67
  EXPECT_EQ(knots, 67);
  EXPECT_TRUE(gyro.gyro_based());
  EXPECT_EQ(gyro.terms().bearing, 2 * n);
  EXPECT_EQ(gyro.terms().gyro, n);
  EXPECT_EQ(gyro.terms().bias_rate, 2 * knots + 1);
  EXPECT_EQ(gyro.terms().dynamics, 0);
  EXPECT_EQ(gyro.terms().priors, 2);

  const SplineAttitudeProblem<6> dyn(r, sc.settings({false, false, true}), {60.0, 2.0}, init.times, init.attitudes);
  EXPECT_FALSE(dyn.gyro_based());
  EXPECT_EQ(dyn.terms().bearing, 61);  // TAM readings in [0, 60]
  EXPECT_EQ(dyn.terms().gyro, 0);
  EXPECT_EQ(dyn.terms().bias_rate, 0);
  EXPECT_EQ(dyn.terms().dynamics, 2 * dyn.knots().num_knots() + 1);
  EXPECT_EQ(dyn.terms().priors, 1);
}

TEST(SplineAttitudeProblem, EveryResidualBlockIsNamedBySensorAndTime) {
  const Scenario sc;
  const SensorReadings r = sc.readings();
  const AttitudeSequence init = qmethod_sequence(r, SensorNoise::paper(1.0), sc.T);
  SplineAttitudeProblem<4> p(r, sc.settings({true, true, true}), {sc.T, 2.0}, init.times, init.attitudes);
  const Problem& problem = p.problem();
  std::map<std::string, int> kinds;  // name up to " at t = " / " from t = "
  for (int k = 0; k < problem.num_residual_blocks(); ++k) {
    const std::string& name = problem.residual_block_name(ResidualBlockId{k});
    ASSERT_FALSE(name.empty()) << "residual block " << k;
    ++kinds[name.substr(0, name.find(" t = "))];
  }
  const int n = static_cast<int>(r.gyro.size());
  EXPECT_EQ(kinds["sun reading at"], n);
  EXPECT_EQ(kinds["TAM reading at"], n);
  EXPECT_EQ(kinds["gyro reading at"], n);
  EXPECT_EQ(kinds["bias random-walk at"], p.terms().bias_rate);
  EXPECT_EQ(kinds["attitude prior at"], 1);
  EXPECT_EQ(kinds["bias prior at"], 1);
  EXPECT_EQ(problem.describe_residual_block(ResidualBlockId{1}), "residual block 1 ('sun reading at t = 1 s')");
  const int nodes = p.terms().bias_rate;
  EXPECT_EQ(problem.residual_block_name(ResidualBlockId{problem.num_residual_blocks() - 2}),
            "bias random-walk at t = 120 s (quadrature node " + std::to_string(nodes - 1) + " of " +
                std::to_string(nodes) + ")");
}

TEST(SplineAttitudeProblem, InitialFitFollowsTheSequence) {
  const Scenario sc;
  const SensorReadings r = sc.readings();
  const AttitudeSequence init = qmethod_sequence(r, SensorNoise::paper(1.0), sc.T);
  const SplineAttitudeProblem<5> p(r, sc.settings({true, true, true}), {sc.T, 2.0}, init.times, init.attitudes);
  const LieSpline<S3, 5> q = p.attitude();
  // A rough fit: the acceleration penalty (1e4) bends the ends a little.
  for (double t : {0.0, 33.3, 77.0, 120.0}) EXPECT_LT(angular_distance_deg(q.value(t), sc.attitude(t)), 0.05) << t;
  EXPECT_EQ(p.bias(50.0), Eigen::Vector3d::Zero());  // the prior mean
}

}  // namespace
}  // namespace ctopt::spacecraft

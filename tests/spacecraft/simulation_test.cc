// Tests of the spacecraft simulator (ctopt/spacecraft/simulation.hpp); its parts have their own files
// (random_test.cc, model_test.cc, readings_test.cc).
//
// The statistical checks use fixed seeds (the simulator is deterministic), with enough samples that
// the tolerances are about 4 standard errors of the estimated quantity.
#include "ctopt/spacecraft/simulation.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "common/expect_error.hpp"
#include "ctopt/spacecraft/random.hpp"

namespace ctopt::spacecraft {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------------
// Helpers

// Root mean square of the coefficients of a list of 3-vectors (the sample σ of zero-mean noise).
double rms(const std::vector<Eigen::Vector3d>& v) {
  double sum = 0.0;
  for (const Eigen::Vector3d& x : v) sum += x.squaredNorm();
  return std::sqrt(sum / (3.0 * static_cast<double>(v.size())));
}

// Mean of the coefficients of a list of 3-vectors.
double mean(const std::vector<Eigen::Vector3d>& v) {
  double sum = 0.0;
  for (const Eigen::Vector3d& x : v) sum += x.sum();
  return sum / (3.0 * static_cast<double>(v.size()));
}

// Bitwise equality of two doubles (distinguishes −0 and 0, equal NaNs compare equal).
bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

template <class Derived>
bool same_bits(const Eigen::MatrixBase<Derived>& a, const Eigen::MatrixBase<Derived>& b) {
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (!same_bits(a.derived().coeff(i), b.derived().coeff(i))) return false;
  }
  return true;
}

// Every double of two simulations is bit-identical.
void expect_identical(const SimulatedData& a, const SimulatedData& b) {
  ASSERT_EQ(a.truth.size(), b.truth.size());
  ASSERT_EQ(a.readings.gyro.size(), b.readings.gyro.size());
  ASSERT_EQ(a.readings.sun.size(), b.readings.sun.size());
  ASSERT_EQ(a.readings.tam.size(), b.readings.tam.size());
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_TRUE(same_bits(a.prior_attitude_mean.coeffs(), b.prior_attitude_mean.coeffs()));
  std::size_t differing = 0;
  for (std::size_t i = 0; i < a.truth.size(); ++i) {
    const TruthSample &x = a.truth[i], &y = b.truth[i];
    if (!same_bits(x.t, y.t) || !same_bits(x.attitude.coeffs(), y.attitude.coeffs()) ||
        !same_bits(x.omega, y.omega) || !same_bits(x.bias, y.bias)) {
      ++differing;
    }
  }
  for (std::size_t i = 0; i < a.readings.gyro.size(); ++i) {
    const GyroReading &x = a.readings.gyro[i], &y = b.readings.gyro[i];
    if (!same_bits(x.t, y.t) || !same_bits(x.rate, y.rate)) ++differing;
  }
  for (const auto member : {&SensorReadings::sun, &SensorReadings::tam}) {
    const std::vector<BearingReading>&ra = a.readings.*member, &rb = b.readings.*member;
    for (std::size_t i = 0; i < ra.size(); ++i) {
      if (!same_bits(ra[i].t, rb[i].t) || !same_bits(ra[i].measured, rb[i].measured) ||
          !same_bits(ra[i].reference, rb[i].reference)) {
        ++differing;
      }
    }
  }
  EXPECT_EQ(differing, 0u);
  EXPECT_TRUE(same_bits(a.readings.duration, b.readings.duration));
  EXPECT_TRUE(same_bits(a.readings.sensor_period, b.readings.sensor_period));
}

// The truth sample at time t (which must be on the truth grid).
const TruthSample& truth_at(const SimulatedData& data, double t) {
  const auto k = static_cast<std::size_t>(std::llround(t / data.config.truth_period));
  EXPECT_LT(k, data.truth.size());
  const TruthSample& s = data.truth.at(k);
  EXPECT_NEAR(s.t, t, 1e-12);
  return s;
}

// A short run whose sensors read at every truth time, both at 50 Hz (many samples, few steps).
SimulationConfig dense_config(double duration, double noise_factor) {
  SimulationConfig c;
  c.duration = duration;
  c.sensor_period = 0.02;
  c.truth_period = 0.02;
  c.noise_factor = noise_factor;
  return c;
}

// ---------------------------------------------------------------------------------------------
// Sensor noise of the simulated readings

class SpacecraftSimulatedNoise : public ::testing::TestWithParam<double> {};

TEST_P(SpacecraftSimulatedNoise, SampleSigmaOfEverySensorMatchesTheConfiguredSigma) {
  const double f = GetParam();
  const SimulatedData data = simulate(dense_config(60.0, f), 21);
  const SensorNoise expected = SensorNoise::paper(f);
  EXPECT_EQ(data.noise.gyro_rate, expected.gyro_rate);
  EXPECT_EQ(data.noise.sun, expected.sun);
  EXPECT_EQ(data.noise.tam, expected.tam);
  EXPECT_EQ(data.noise.gyro_bias_walk, expected.gyro_bias_walk);
  const Environment& env = data.config.environment;
  std::vector<Eigen::Vector3d> gyro, sun, tam;
  ASSERT_EQ(data.readings.gyro.size(), 3001u);
  for (std::size_t k = 0; k < data.readings.gyro.size(); ++k) {
    const double t = data.readings.gyro[k].t;
    const TruthSample& x = truth_at(data, t);
    gyro.push_back(data.readings.gyro[k].rate - x.omega - x.bias);  // Eq. (46a)
    const BearingReading& s = data.readings.sun[k];
    const BearingReading& b = data.readings.tam[k];
    ASSERT_EQ(s.t, t);
    ASSERT_EQ(b.t, t);
    EXPECT_EQ(s.reference, env.sun_direction_inertial(t));
    EXPECT_EQ(b.reference, env.magnetic_field_inertial(t));
    sun.push_back(s.measured - x.attitude.rotation_matrix() * s.reference);  // Eq. (43)
    tam.push_back(b.measured - x.attitude.rotation_matrix() * b.reference);
  }
  // 9003 samples each: the standard error of the sample σ is 0.75 %.
  EXPECT_NEAR(rms(gyro) / expected.gyro_rate, 1.0, 0.03);
  EXPECT_NEAR(rms(sun) / expected.sun, 1.0, 0.03);
  EXPECT_NEAR(rms(tam) / expected.tam, 1.0, 0.03);
  const double mean_tolerance = 4.0 / std::sqrt(3.0 * 3001.0);
  EXPECT_NEAR(mean(gyro) / expected.gyro_rate, 0.0, mean_tolerance);
  EXPECT_NEAR(mean(sun) / expected.sun, 0.0, mean_tolerance);
  EXPECT_NEAR(mean(tam) / expected.tam, 0.0, mean_tolerance);
}

INSTANTIATE_TEST_SUITE_P(NoiseFactor, SpacecraftSimulatedNoise, ::testing::Values(1.0, 3.0));

TEST(SpacecraftSimulation, SensorsReadTheStateAtTheirOwnTimes) {
  // Sensor period 0.75 s: every other reading falls between two truth samples. With a tiny noise
  // factor a reading must match the truth interpolated to its time (geodesic interpolation of q,
  // linear of ω and b; errors ≈ |ω̇| Δt²/8 ≈ 3e-7 rad and ~3e-8 rad/s from the process noise), not the
  // truth of a neighbouring grid time (off by |ω| 0.05 s ≥ 4e-4 rad and |ω̇| 0.05 s ≈ 1e-5 rad/s).
  SimulationConfig c;
  c.duration = 30.0;
  c.sensor_period = 0.75;
  c.noise_factor = 1e-6;
  c.initial_bias = 1e-3;
  c.model.thruster_factor = 1.0;
  const SimulatedData data = simulate(c, 3);
  ASSERT_EQ(data.readings.gyro.size(), 41u);
  for (std::size_t k = 0; k < data.readings.gyro.size(); ++k) {
    const double t = data.readings.gyro[k].t;
    const auto i = static_cast<std::size_t>(std::floor(t / 0.1 + 1e-9));
    const TruthSample& a = data.truth.at(i);
    const TruthSample& b = data.truth.at(std::min(i + 1, data.truth.size() - 1));
    const double s = b.t > a.t ? (t - a.t) / (b.t - a.t) : 0.0;
    const S3 q = a.attitude * S3::exp(s * a.attitude.between(b.attitude).log());
    const Eigen::Vector3d rate = (1.0 - s) * (a.omega + a.bias) + s * (b.omega + b.bias);
    EXPECT_LT((data.readings.gyro[k].rate - rate).norm(), 1e-7) << t;
    EXPECT_LT((data.readings.sun[k].measured - q.act(data.readings.sun[k].reference)).norm(), 1e-6) << t;
    EXPECT_LT((data.readings.tam[k].measured - q.act(data.readings.tam[k].reference)).norm(), 0.05) << t;
  }
}

// ---------------------------------------------------------------------------------------------
// Bias random walk and dynamics

TEST(SpacecraftSimulation, BiasRandomWalkIncrementsHaveVarianceSigmaUSquaredDt) {
  struct Case {
    double noise_factor, truth_period, duration;
    std::size_t increments;
  };
  // 10 Hz truth at F = 1 (9000 increment coordinates) and 50 Hz at F = 3 (15000).
  for (const Case& k : {Case{1.0, 0.1, 300.0, 3000}, Case{3.0, 0.02, 100.0, 5000}}) {
    SimulationConfig c;
    c.duration = k.duration;
    c.truth_period = k.truth_period;
    c.noise_factor = k.noise_factor;
    c.initial_bias = 1000.0 * kDeg / 3600.0;  // 1000 deg/h
    const SimulatedData data = simulate(c, 8);
    EXPECT_EQ(data.truth.front().bias, Eigen::Vector3d::Constant(c.initial_bias));
    std::vector<Eigen::Vector3d> increments;
    for (std::size_t i = 1; i < data.truth.size(); ++i) {
      increments.push_back(data.truth[i].bias - data.truth[i - 1].bias);
    }
    ASSERT_EQ(increments.size(), k.increments);
    const double n = 3.0 * static_cast<double>(increments.size());
    const double sigma_u = SensorNoise::paper(k.noise_factor).gyro_bias_walk;
    const double expected_variance = sigma_u * sigma_u * c.truth_period;  // σ_u² Δt (Eq. 46b)
    const double variance = rms(increments) * rms(increments);
    // Within 4 standard errors of the sample variance, 4 √(2/n) (6 % and 4.6 %).
    EXPECT_NEAR(variance / expected_variance, 1.0, 4.0 * std::sqrt(2.0 / n)) << "F = " << k.noise_factor;
    EXPECT_NEAR(mean(increments) / std::sqrt(expected_variance), 0.0, 4.0 / std::sqrt(n));
  }
}

TEST(SpacecraftSimulation, TruthSatisfiesEulersEquationWithinTheProcessNoise) {
  for (const double thruster : {0.0, 1.0}) {
    SimulationConfig c;
    c.duration = 300.0;
    c.model.thruster_factor = thruster;
    const SimulatedData data = simulate(c, 17);
    const SpacecraftModel& model = c.model;
    const double dt = c.truth_period;
    // Residual of Eq. (52) with ω̇ by central differences over non-overlapping windows
    // [t_k − Δt, t_k + Δt]: I Δω/(2Δt) + ω × I ω − u equals the mean of the white torque noise over
    // the window (σ = √Q_d / √(2Δt)) up to O(Δt²) discretization.
    std::vector<Eigen::Vector3d> residuals;
    double max_torque = 0.0;
    for (std::size_t k = 1; k + 1 < data.truth.size(); k += 2) {
      const TruthSample& x = data.truth[k];
      const Eigen::Vector3d omega_dot = (data.truth[k + 1].omega - data.truth[k - 1].omega) / (2.0 * dt);
      const Eigen::Vector3d u = model.torque(x.t);
      residuals.push_back(model.inertia * omega_dot + x.omega.cross(model.inertia * x.omega) - u);
      max_torque = std::max(max_torque, u.norm());
    }
    ASSERT_EQ(residuals.size(), 1500u);
    const double sigma = model.torque_noise_density / std::sqrt(2.0 * dt);
    // 4500 samples: the standard error of the sample σ is 1.05 %.
    EXPECT_NEAR(rms(residuals) / sigma, 1.0, 0.045) << "thruster factor " << thruster;
    EXPECT_NEAR(mean(residuals) / sigma, 0.0, 4.0 / std::sqrt(4500.0)) << "thruster factor " << thruster;
    if (thruster > 0.0) {
      EXPECT_LT(rms(residuals), 1e-3 * max_torque);
    }
  }
}

TEST(SpacecraftSimulation, InertialAngularMomentumChangesByTheTorqueImpulse) {
  // Eq. (52) in the inertial frame: d/dt (C(q)ᵀ I ω) = C(q)ᵀ (u + w). The change of the inertial
  // angular momentum over [0, T] is the torque impulse ∫ C(q)ᵀ u dt (trapezoidal rule at 10 Hz,
  // error ~1e-6 N m s) plus the noise impulse (σ = √Q_d √T = 1e-5 N m s per axis).
  for (const double thruster : {0.0, 1.0}) {
    SimulationConfig c;
    c.duration = 100.0;
    c.model.thruster_factor = thruster;
    const SimulatedData data = simulate(c, 4);
    const auto momentum = [&](const TruthSample& x) {
      return Eigen::Vector3d(x.attitude.rotation_matrix().transpose() * (c.model.inertia * x.omega));
    };
    const auto inertial_torque = [&](const TruthSample& x) {
      return Eigen::Vector3d(x.attitude.rotation_matrix().transpose() * c.model.torque(x.t));
    };
    Eigen::Vector3d impulse = Eigen::Vector3d::Zero();
    for (std::size_t k = 1; k < data.truth.size(); ++k) {
      impulse += 0.5 * (data.truth[k].t - data.truth[k - 1].t) *
                 (inertial_torque(data.truth[k]) + inertial_torque(data.truth[k - 1]));
    }
    const Eigen::Vector3d change = momentum(data.truth.back()) - momentum(data.truth.front());
    EXPECT_LT((change - impulse).norm(), 1e-4) << "thruster factor " << thruster;
    if (thruster > 0.0) {
      EXPECT_GT(impulse.norm(), 0.3);  // the thruster changes the momentum a lot (|τ0| T ≈ 0.7)
    }
  }
}

TEST(SpacecraftSimulation, InitialRateHasTheConfiguredNorm) {
  std::vector<Eigen::Vector3d> directions;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    SimulationConfig c;
    c.duration = 1.0;
    const SimulatedData data = simulate(c, seed);
    EXPECT_NEAR(data.truth.front().omega.norm(), 0.5 * kDeg, 1e-17);
    EXPECT_EQ(data.truth.front().t, 0.0);
    directions.push_back(data.truth.front().omega.normalized());
  }
  EXPECT_GT((directions[0] - directions[1]).norm(), 1e-3);
  SimulationConfig c;
  c.duration = 1.0;
  c.initial_rate = 2.0 * kDeg;
  EXPECT_NEAR(simulate(c, 9).truth.front().omega.norm(), 2.0 * kDeg, 1e-16);
  c.initial_rate = 0.0;
  EXPECT_EQ(simulate(c, 9).truth.front().omega, Eigen::Vector3d::Zero());
}

TEST(SpacecraftSimulation, QuaternionStaysUnitAndKinematicsMatchOmega) {
  for (const double thruster : {0.0, 1.0}) {
    SimulationConfig c;
    c.duration = 60.0;
    c.model.thruster_factor = thruster;
    const SimulatedData data = simulate(c, 5);
    double max_norm_error = 0.0, max_rate_error = 0.0;
    for (const TruthSample& x : data.truth) {
      max_norm_error = std::max(max_norm_error, std::abs(x.attitude.coeffs().norm() - 1.0));
    }
    const double dt = c.truth_period;
    for (std::size_t k = 1; k + 1 < data.truth.size(); ++k) {
      // ω_b = −2 W(q̇ q⁻¹) (Eq. 36) with q̇ by central differences.
      const S3::Ambient q_dot =
          (data.truth[k + 1].attitude.coeffs() - data.truth[k - 1].attitude.coeffs()) / (2.0 * dt);
      const S3::Ambient product = S3::algebra_product(q_dot, data.truth[k].attitude.inverse().coeffs());
      const Eigen::Vector3d omega_fd = -2.0 * S3::W() * product;
      max_rate_error = std::max(max_rate_error, (omega_fd - data.truth[k].omega).norm());
    }
    EXPECT_LT(max_norm_error, 1e-14);
    // |ω| ≈ 1e-2 rad/s; FD error O(Δt² |ω|³) plus the random walk of ω inside the window (~1e-8).
    EXPECT_LT(max_rate_error, 1e-7) << "thruster factor " << thruster;
    // The attitude actually moves: about |ω| T ≈ 0.5 rad.
    EXPECT_GT(rotation_angle_between(data.truth.front().attitude, data.truth.back().attitude), 0.3);
  }
}

// ---------------------------------------------------------------------------------------------
// Determinism

TEST(SpacecraftSimulation, SameSeedGivesBitIdenticalData) {
  SimulationConfig c;
  c.duration = 60.0;
  c.model.thruster_factor = 0.5;
  c.initial_bias = 1e-3;
  expect_identical(simulate(c, 77), simulate(c, 77));
}

TEST(SpacecraftSimulation, DifferentSeedsGiveDifferentData) {
  SimulationConfig c;
  c.duration = 10.0;
  const SimulatedData a = simulate(c, 1), b = simulate(c, 2);
  EXPECT_GT(rotation_angle_between(a.truth.front().attitude, b.truth.front().attitude), 1e-3);
  EXPECT_NE(a.truth.front().omega, b.truth.front().omega);
  EXPECT_NE(a.truth.back().bias, b.truth.back().bias);
  EXPECT_NE(a.readings.gyro.front().rate, b.readings.gyro.front().rate);
  EXPECT_NE(a.readings.sun.front().measured, b.readings.sun.front().measured);
  EXPECT_NE(a.readings.tam.front().measured, b.readings.tam.front().measured);
  EXPECT_GT(rotation_angle_between(a.prior_attitude_mean, b.prior_attitude_mean), 1e-3);
}

TEST(SpacecraftSimulation, TwoThreadsGiveTheSameDataAsOne) {
  SimulationConfig c;
  c.duration = 30.0;
  c.model.thruster_factor = 1.0;
  SimulatedData first, second;
  std::thread t1([&] { first = simulate(c, 123); });
  std::thread t2([&] { second = simulate(c, 123); });
  t1.join();
  t2.join();
  const SimulatedData serial = simulate(c, 123);
  expect_identical(first, second);
  expect_identical(first, serial);
}

// ---------------------------------------------------------------------------------------------
// Prior mean

TEST(SpacecraftSimulation, PriorMeanIsPriorErrorAwayFromTheInitialAttitude) {
  for (const double e : {0.0, 1e-6, 1.0 * kDeg, 120.0 * kDeg, 179.9 * kDeg, std::numbers::pi}) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      SimulationConfig c;
      c.duration = 0.5;
      c.prior_error = e;
      const SimulatedData data = simulate(c, seed);
      const S3& q0 = data.truth.front().attitude;
      EXPECT_NEAR(rotation_angle_between(data.prior_attitude_mean, q0), e, 1e-12) << e << " " << seed;
      if (e == 0.0) {
        EXPECT_EQ(data.prior_attitude_mean.coeffs(), q0.coeffs());
      }
    }
  }
  // The default is 120 deg, about a random axis.
  SimulationConfig c;
  c.duration = 0.5;
  const SimulatedData a = simulate(c, 1), b = simulate(c, 2);
  EXPECT_NEAR(rotation_angle_between(a.prior_attitude_mean, a.truth.front().attitude), 120.0 * kDeg, 1e-12);
  const Eigen::Vector3d axis_a = (a.prior_attitude_mean * a.truth.front().attitude.inverse()).log().normalized();
  const Eigen::Vector3d axis_b = (b.prior_attitude_mean * b.truth.front().attitude.inverse()).log().normalized();
  EXPECT_GT((axis_a - axis_b).norm(), 1e-3);
}

// ---------------------------------------------------------------------------------------------
// Time grids

TEST(SpacecraftSimulation, DefaultGridsAreExactMultiplesOfThePeriods) {
  SimulationConfig c;  // default periods (1 s sensors, 10 Hz truth)
  c.duration = 200.0;
  const SimulatedData data = simulate(c, 2);
  EXPECT_EQ(data.seed, 2u);
  EXPECT_EQ(data.config.duration, 200.0);
  EXPECT_EQ(data.readings.duration, 200.0);
  EXPECT_EQ(data.readings.sensor_period, 1.0);
  ASSERT_EQ(data.truth.size(), 2001u);
  for (std::size_t k = 0; k < data.truth.size(); ++k) ASSERT_EQ(data.truth[k].t, static_cast<double>(k) * 0.1) << k;
  ASSERT_EQ(data.readings.gyro.size(), 201u);
  ASSERT_EQ(data.readings.sun.size(), 201u);
  ASSERT_EQ(data.readings.tam.size(), 201u);
  for (std::size_t k = 0; k < data.readings.gyro.size(); ++k) {
    ASSERT_EQ(data.readings.gyro[k].t, static_cast<double>(k));
    ASSERT_EQ(data.readings.sun[k].t, static_cast<double>(k));
    ASSERT_EQ(data.readings.tam[k].t, static_cast<double>(k));
  }
}

TEST(SpacecraftSimulation, GridsWithAPeriodThatIsNotAMultipleOfTheTruthPeriod) {
  struct Case {
    double duration, sensor_period;
    std::size_t truth, readings;
  };
  // 10.4: last truth 104 · 0.1 = 10.4, last reading 13 · 0.75 = 9.75; 10.35: last truth 10.3.
  for (const Case& k : {Case{10.4, 0.75, 105, 14}, Case{10.35, 0.75, 104, 14}, Case{10.5, 0.75, 106, 15},
                        Case{7.0, 0.3, 71, 24}, Case{0.5, 2.0, 6, 1}}) {
    SimulationConfig c;
    c.duration = k.duration;
    c.sensor_period = k.sensor_period;
    const SimulatedData data = simulate(c, 6);
    ASSERT_EQ(data.truth.size(), k.truth) << k.duration;
    ASSERT_EQ(data.readings.gyro.size(), k.readings) << k.duration;
    ASSERT_EQ(data.readings.sun.size(), k.readings);
    ASSERT_EQ(data.readings.tam.size(), k.readings);
    for (std::size_t i = 0; i < data.truth.size(); ++i) {
      EXPECT_EQ(data.truth[i].t, std::min(static_cast<double>(i) * 0.1, k.duration)) << i;
    }
    for (std::size_t i = 0; i < k.readings; ++i) {
      const double t = std::min(static_cast<double>(i) * k.sensor_period, k.duration);
      EXPECT_EQ(data.readings.gyro[i].t, t);
      EXPECT_EQ(data.readings.sun[i].t, t);
      EXPECT_EQ(data.readings.tam[i].t, t);
    }
    EXPECT_LE(data.truth.back().t, k.duration);
    EXPECT_LE(data.readings.gyro.back().t, k.duration);
  }
}

TEST(SpacecraftSimulation, ADurationThatIsAMultipleUpToRoundOffEndsExactlyAtT) {
  // 3 · 0.1 = 0.30000000000000004 > 0.3: the last truth sample is kept, stamped T = 0.3.
  SimulationConfig c;
  c.duration = 0.3;
  c.sensor_period = 0.1;
  const SimulatedData data = simulate(c, 6);
  ASSERT_EQ(data.truth.size(), 4u);
  EXPECT_EQ(data.truth.back().t, 0.3);
  ASSERT_EQ(data.readings.gyro.size(), 4u);
  EXPECT_EQ(data.readings.gyro.back().t, 0.3);
  EXPECT_EQ(data.truth[1].t, 0.1);
  EXPECT_EQ(data.truth[2].t, 0.2);
}

// ---------------------------------------------------------------------------------------------
// Validation

TEST(SpacecraftSimulation, RejectsEveryInvalidField) {
  struct Case {
    std::function<void(SimulationConfig&)> change;
    std::string message;
  };
  const std::vector<Case> cases = {
      {[](SimulationConfig& c) { c.duration = -1.0; }, "SimulationConfig.duration = -1, expected a finite value > 0"},
      {[](SimulationConfig& c) { c.duration = 0.0; }, "SimulationConfig.duration = 0, expected a finite value > 0"},
      {[](SimulationConfig& c) { c.duration = kNaN; }, "SimulationConfig.duration = nan, expected a finite value > 0"},
      {[](SimulationConfig& c) { c.duration = kInf; }, "SimulationConfig.duration = inf, expected a finite value > 0"},
      {[](SimulationConfig& c) { c.sensor_period = -1.0; },
       "SimulationConfig.sensor_period = -1, expected a finite value > 0"},
      {[](SimulationConfig& c) { c.sensor_period = kInf; }, "SimulationConfig.sensor_period = inf"},
      {[](SimulationConfig& c) { c.truth_period = 0.0; },
       "SimulationConfig.truth_period = 0, expected a finite value > 0"},
      {[](SimulationConfig& c) { c.max_step = -0.5; }, "SimulationConfig.max_step = -0.5, expected a finite value > 0"},
      {[](SimulationConfig& c) { c.max_step = kNaN; }, "SimulationConfig.max_step = nan"},
      {[](SimulationConfig& c) { c.noise_factor = 0.0; },
       "SimulationConfig.noise_factor = 0, expected a finite value > 0"},
      {[](SimulationConfig& c) { c.initial_bias = kNaN; },
       "SimulationConfig.initial_bias = nan, expected a finite value"},
      {[](SimulationConfig& c) { c.initial_rate = -1.0; },
       "SimulationConfig.initial_rate = -1, expected a finite value >= 0"},
      {[](SimulationConfig& c) { c.initial_rate = kInf; }, "SimulationConfig.initial_rate = inf"},
      {[](SimulationConfig& c) { c.prior_error = 4.0; },
       "SimulationConfig.prior_error = 4 rad, expected a value in [0, 3.141592653589793] rad (0 to 180 deg)"},
      {[](SimulationConfig& c) { c.prior_error = -0.1; }, "SimulationConfig.prior_error = -0.1 rad"},
      {[](SimulationConfig& c) { c.prior_error = kNaN; }, "SimulationConfig.prior_error = nan rad"},
      {[](SimulationConfig& c) { c.model.inertia(1, 1) = -17.0; },
       "SimulationConfig.model.inertia = [[27, 0, 0], [0, -17, 0], [0, 0, 25]], expected a finite symmetric "
       "positive-definite matrix"},
      {[](SimulationConfig& c) { c.model.inertia(0, 1) = 1.0; }, "SimulationConfig.model.inertia = [[27, 1, 0]"},
      {[](SimulationConfig& c) { c.model.inertia(2, 2) = kNaN; }, "SimulationConfig.model.inertia = "},
      {[](SimulationConfig& c) { c.model.thruster_factor = kInf; },
       "SimulationConfig.model.thruster_factor = inf, expected a finite value"},
      {[](SimulationConfig& c) { c.model.torque_noise_density = -1e-6; },
       "SimulationConfig.model.torque_noise_density = -1e-06, expected a finite value >= 0"},
      {[](SimulationConfig& c) { c.environment.epoch_julian_date = kNaN; },
       "SimulationConfig.environment.epoch_julian_date = nan, expected a finite value"},
      {[](SimulationConfig& c) { c.environment.altitude_km = 0.0; },
       "SimulationConfig.environment.altitude_km = 0, expected a finite value > 0"},
      {[](SimulationConfig& c) { c.environment.inclination_deg = -kInf; },
       "SimulationConfig.environment.inclination_deg = -inf, expected a finite value"},
      {[](SimulationConfig& c) { c.truth_period = 1e-6; },
       "SimulationConfig.truth_period = 1e-06, expected a period giving at most 100000000 samples over duration "
       "720 (it gives 720000001)"},
      {[](SimulationConfig& c) { c.sensor_period = 1e-7; },
       "SimulationConfig.sensor_period = 1e-07, expected a period giving at most 100000000 samples"},
      {[](SimulationConfig& c) { c.max_step = 1e-8; },
       "SimulationConfig.max_step = 1e-08, expected a step giving at most 10000000000 integration steps over "
       "duration 720"},
  };
  for (const Case& k : cases) {
    SimulationConfig c;
    k.change(c);
    test_support::expect_invalid([&] { (void)simulate(c, 1); }, k.message);
  }
}

TEST(SpacecraftSimulation, AcceptsBoundaryValues) {
  SimulationConfig c;
  c.duration = 0.05;  // shorter than a truth period: one sample at t = 0
  c.prior_error = std::numbers::pi;
  c.initial_rate = 0.0;
  c.model.torque_noise_density = 0.0;
  const SimulatedData data = simulate(c, 1);
  ASSERT_EQ(data.truth.size(), 1u);
  ASSERT_EQ(data.readings.gyro.size(), 1u);
  EXPECT_EQ(data.truth.front().t, 0.0);
}

TEST(SpacecraftSimulation, WithoutNoiseOrRateTheAttitudeStaysPut) {
  // ω(0) = 0, Q_d = 0, no thruster: ω stays exactly 0 and q exactly q(0).
  SimulationConfig c;
  c.duration = 5.0;
  c.initial_rate = 0.0;
  c.model.torque_noise_density = 0.0;
  const SimulatedData data = simulate(c, 10);
  for (const TruthSample& x : data.truth) {
    EXPECT_EQ(x.omega, Eigen::Vector3d::Zero());
    EXPECT_EQ(x.attitude.coeffs(), data.truth.front().attitude.coeffs());
  }
}

}  // namespace
}  // namespace ctopt::spacecraft

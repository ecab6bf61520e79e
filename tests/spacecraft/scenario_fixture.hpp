// tests/spacecraft/scenario_fixture.hpp — synthetic spacecraft data made in closed form, independent
// of the simulator: a rotation at a constant body rate, so that q(t) = exp(−½ ω t) q0 (q̇ = −½ (Vω) q,
// Eq. 36), with fixed inertial reference directions (the field turning slowly). Shared by the
// estimator, problem-builder, residual and initialization tests.
#pragma once

#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "ctopt/lie/s3.hpp"
#include "ctopt/spacecraft/estimator.hpp"
#include "ctopt/spacecraft/metric.hpp"
#include "ctopt/spacecraft/readings.hpp"

namespace ctopt::spacecraft::test {

inline constexpr double kPi = 3.14159265358979323846;

/// Closed-form scenario: constant body rate ω, constant gyro bias, fixed references.
struct Scenario {
  double T = 120.0;
  double period = 1.0;
  S3 q0 = S3::exp(Eigen::Vector3d(0.3, -0.5, 0.2));
  Eigen::Vector3d omega{0.004, -0.006, 0.0087};
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();  // the prior mean: noise-free data agree with it
  Eigen::Vector3d sun{0.6, 0.64, 0.48};
  Eigen::Vector3d field{2.0e4, -1.2e4, 3.1e4};
  double noise_scale = 0.0;  // multiplies the paper's σ's for the readings (0: noise-free)
  unsigned seed = 1;

  S3 attitude(double t) const { return S3::exp(-0.5 * t * omega) * q0; }
  /// The inertial field turns slowly (as along an orbit), so that one bearing sensor and the gyro
  /// observe every axis.
  Eigen::Vector3d field_at(double t) const {
    return Eigen::AngleAxisd(0.005 * t, Eigen::Vector3d(0.2, 1.0, -0.3).normalized()) * field;
  }

  SensorReadings readings() const {
    SensorReadings r;
    r.duration = T;
    r.sensor_period = period;
    const SensorNoise n = SensorNoise::paper(1.0);
    std::mt19937 rng(seed);
    std::normal_distribution<double> g(0.0, 1.0);
    const auto noise = [&](double sigma) {
      Eigen::Vector3d v;
      for (int i = 0; i < 3; ++i) v(i) = g(rng) * sigma * noise_scale;
      return v;
    };
    for (int k = 0; k * period <= T + 1e-9; ++k) {
      const double t = k * period;
      const S3 q = attitude(t);
      r.gyro.push_back({t, omega + bias + noise(n.gyro_rate)});
      r.sun.push_back({t, q.act(sun) + noise(n.sun), sun});
      r.tam.push_back({t, q.act(field_at(t)) + noise(n.tam), field_at(t)});
    }
    return r;
  }
  std::vector<TruthSample> truth() const {
    std::vector<TruthSample> out;
    for (int k = 0; k * 0.1 <= T + 1e-9; ++k) out.push_back({0.1 * k, attitude(0.1 * k), omega, bias});
    return out;
  }
  /// μ_A `deg` degrees off the true q(0).
  EstimatorSettings settings(SensorSet sensors, double prior_deg = 120.0) const {
    EstimatorSettings s;
    s.sensors = sensors;
    s.prior_attitude_mean = S3::exp(0.5 * prior_deg * kPi / 180.0 * Eigen::Vector3d(1, -1, 2).normalized()) * q0;
    return s;
  }
};

/// Constant-rate rotation about the z principal axis: torque-free Euler motion (ω × I ω = 0).
inline Scenario principal_axis_scenario() {
  Scenario s;
  s.omega = Eigen::Vector3d(0, 0, 0.0087);
  return s;
}

/// MADE(window) of the estimate `r` against the scenario's truth (Eq. 62).
inline double made_of(const Scenario& sc, const EstimateResult& r, double window = 100.0) {
  return made(sc.truth(), *r.trajectory, sc.T, window);
}

}  // namespace ctopt::spacecraft::test

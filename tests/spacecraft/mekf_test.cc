// The MEKF baseline (ctopt/spacecraft/mekf.hpp, mekf_model.hpp; the discrete trajectory it returns
// is tested in sampled_trajectory_test.cc):
//   * the chart and every Jacobian of mekf_model.hpp against central finite differences of the
//     nonlinear maps they linearize (H; Φ of the gyro and of the dynamics form; J(ω) of Euler's
//     equation), and Q against its defining integral where that is exact;
//   * noise-free data: both forms track the truth far below the sensor noise;
//   * missing readings, a numerical failure reported in the result, and every error message.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "common/expect_error.hpp"
#include "ctopt/lie/skew.hpp"
#include "ctopt/spacecraft/mekf.hpp"
#include "ctopt/spacecraft/mekf_model.hpp"
#include "ctopt/spacecraft/metric.hpp"
#include "ctopt/spacecraft/sampled_trajectory.hpp"
#include "ctopt/spacecraft/simulation.hpp"

namespace ctopt::spacecraft {
namespace {

using mekf::Matrix6d;
using mekf::Vector6d;
using test_support::expect_invalid;

const S3 kAttitude = S3::exp(Eigen::Vector3d(0.3, -0.5, 0.2));

/// The error state of `q` relative to `q_hat` in the MEKF chart: δθ with q = Exp(δθ) q̂.
Eigen::Vector3d chart_error(const S3& q, const S3& q_hat) { return mekf::rotation_log(q * q_hat.inverse()); }

// ---- chart and Jacobians ------------------------------------------------------------------------

TEST(MekfChart, ExpIsTheRotationByTheRotationVector) {
  const Eigen::Vector3d v(0.3, -0.2, 0.5);
  EXPECT_NEAR(mekf::rotation_exp(v).rotation_angle(), v.norm(), 1e-14);
  const Eigen::Matrix3d expected = Eigen::AngleAxisd(v.norm(), v.normalized()).toRotationMatrix();
  EXPECT_LT((mekf::rotation_exp(v).rotation_matrix() - expected).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((mekf::rotation_log(mekf::rotation_exp(v)) - v).norm(), 1e-14);
  EXPECT_LT((chart_error(mekf::rotation_exp(v) * kAttitude, kAttitude) - v).norm(), 1e-14);
}

TEST(MekfJacobians, BearingJacobianMatchesFiniteDifferences) {
  const Eigen::Vector3d reference(2.0e4, -1.2e4, 3.1e4);  // a field in nT: H scales with |r|
  const mekf::Matrix36d h = mekf::bearing_jacobian(kAttitude, reference);
  const double eps = 1e-6;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d e = eps * Eigen::Vector3d::Unit(i);
    const Eigen::Vector3d fd = ((mekf::rotation_exp(e) * kAttitude).act(reference) -
                                (mekf::rotation_exp(-e) * kAttitude).act(reference)) / (2.0 * eps);
    EXPECT_LT((h.col(i) - fd).norm(), 1e-9 * reference.norm()) << "column " << i;
  }
  // The sign depends on the chart: H_θ = −[C(q̂) r]^× here.
  EXPECT_LT((h.leftCols<3>() + skew(kAttitude.act(reference))).norm(), 1e-9);
  // The bias (gyro form) and rate (dynamics form) do not enter a bearing.
  EXPECT_EQ((h.rightCols<3>().norm()), 0.0);
}

/// Φ of the gyro form by central differences of the nonlinear step: perturb q = Exp(δθ) q̂ and
/// b = b̂ + Δb, propagate with ω = ϖ − b, and read the error again in the chart.
Matrix6d gyro_transition_fd(const S3& q, const Eigen::Vector3d& omega_hat, double dt) {
  const S3 q_end = mekf::propagate_gyro(q, omega_hat, dt, 0.0, 0.0).attitude;
  const double eps = 1e-6;
  Matrix6d fd;
  for (int j = 0; j < 6; ++j) {
    Vector6d column = Vector6d::Zero();
    for (const double sign : {1.0, -1.0}) {
      Vector6d dx = Vector6d::Zero();
      dx(j) = sign * eps;
      const S3 q_start = mekf::rotation_exp(dx.head<3>()) * q;
      const Eigen::Vector3d omega = omega_hat - dx.tail<3>();  // ϖ − (b̂ + Δb)
      const S3 q_pert = mekf::propagate_gyro(q_start, omega, dt, 0.0, 0.0).attitude;
      column.head<3>() += sign * chart_error(q_pert, q_end);
      column.tail<3>() += sign * dx.tail<3>();  // Δb is constant over the step
    }
    fd.col(j) = column / (2.0 * eps);
  }
  return fd;
}

TEST(MekfJacobians, GyroTransitionMatchesFiniteDifferences) {
  // A fast rotation (closed form of Γ), the spacecraft's 0.5 deg/s, and a rate small enough for the
  // series branch of Γ.
  for (const Eigen::Vector3d& omega : {Eigen::Vector3d(0.05, -0.08, 0.03), Eigen::Vector3d(0.004, -0.006, 0.0087),
                                       Eigen::Vector3d(1e-5, 2e-5, -1e-5)}) {
    for (const double dt : {1.0, 5.0}) {
      const Matrix6d phi = mekf::propagate_gyro(kAttitude, omega, dt, 0.0, 0.0).transition;
      const Matrix6d fd = gyro_transition_fd(kAttitude, omega, dt);
      EXPECT_LT((phi - fd).cwiseAbs().maxCoeff(), 1e-8) << "omega " << omega.transpose() << ", dt " << dt << "\n"
                                                         << phi << "\nfd\n" << fd;
    }
  }
}

TEST(MekfJacobians, GyroProcessNoiseIsTheIntegralOfThePropagatedNoiseAtRest) {
  // For ω̂ = 0 the standard Q is exact: Q = ∫₀^Δt Φ(s) diag(σ_v², σ_u²) Φ(s)ᵀ ds, Φ(s) = [[1, s], [0, 1]]
  // from propagate_gyro itself, by Simpson's rule (exact for this cubic).
  const double sv = 3e-7, su = 3e-10, dt = 2.0;
  const Matrix6d q = mekf::propagate_gyro(kAttitude, Eigen::Vector3d::Zero(), dt, sv, su).process_noise;
  Matrix6d m = Matrix6d::Zero();
  m.topLeftCorner<3, 3>() = sv * sv * Eigen::Matrix3d::Identity();
  m.bottomRightCorner<3, 3>() = su * su * Eigen::Matrix3d::Identity();
  const auto integrand = [&](double s) {
    const Matrix6d phi = mekf::propagate_gyro(kAttitude, Eigen::Vector3d::Zero(), s, 0.0, 0.0).transition;
    return Matrix6d(phi * m * phi.transpose());
  };
  const Matrix6d simpson = dt / 6.0 * (integrand(0.0) + 4.0 * integrand(dt / 2.0) + integrand(dt));
  EXPECT_LT((q - simpson).cwiseAbs().maxCoeff(), 1e-12 * q.cwiseAbs().maxCoeff());
  EXPECT_GT(q(0, 3), 0.0);  // the cross term's sign follows Φ's bias block in this chart
}

/// Φ of the dynamics form by central differences of the nonlinear (RK4) step.
Matrix6d dynamics_transition_fd(const mekf::DynamicsPropagation& f, const S3& q, const Eigen::Vector3d& omega,
                                double t, double dt) {
  const mekf::Propagation nominal = f.step(q, omega, t, dt);
  const double eps = 1e-5;  // round-off of the RK4 substeps over ε stays below 1e-10
  Matrix6d fd;
  for (int j = 0; j < 6; ++j) {
    Vector6d column = Vector6d::Zero();
    for (const double sign : {1.0, -1.0}) {
      Vector6d dx = Vector6d::Zero();
      dx(j) = sign * eps;
      const mekf::Propagation p = f.step(mekf::rotation_exp(dx.head<3>()) * q, omega + dx.tail<3>(), t, dt);
      column.head<3>() += sign * chart_error(p.attitude, nominal.attitude);
      column.tail<3>() += sign * (p.omega - nominal.omega);
    }
    fd.col(j) = column / (2.0 * eps);
  }
  return fd;
}

TEST(MekfJacobians, DynamicsTransitionMatchesFiniteDifferences) {
  // Φ is the product of exp(F h) with F at the substeps' mean rates, h ≤ 0.1 s: the exponential
  // midpoint rule, second order, with the local error h³/12 [F, Ḟ] (Magnus), [F, Ḟ] ≈ −J̇ − ω̇^× in
  // the δθ-δω block. At the spacecraft's 0.5 deg/s, ω̇ is about 1e-5 rad/s² without and 3e-4 rad/s²
  // with the thruster at full power, i.e. ~2e-9 and ~2e-8 per 0.1 s substep (measured 1.8e-8 and
  // 2.1e-7 over 1 s); at 7 deg/s with the thruster ~3e-6 over 1 s.
  struct Case {
    Eigen::Vector3d omega;
    double thruster_factor;
    double tolerance;
  };
  const Eigen::Vector3d slow(0.004, -0.006, 0.0087), fast(0.05, -0.08, 0.1);
  for (const Case& c : {Case{slow, 0.0, 1e-7}, Case{slow, 1.0, 1.5e-6}, Case{fast, 1.0, 2e-5}}) {
    SpacecraftModel model;
    model.thruster_factor = c.thruster_factor;  // the known torque moves ω̂, it does not enter F
    const mekf::DynamicsPropagation f(model);
    for (const double dt : {0.05, 1.0, 3.0}) {
      const Matrix6d phi = f.step(kAttitude, c.omega, 100.0, dt).transition;
      const Matrix6d fd = dynamics_transition_fd(f, kAttitude, c.omega, 100.0, dt);
      const double error = (phi - fd).cwiseAbs().maxCoeff();
      EXPECT_LT(error, c.tolerance) << "omega " << c.omega.transpose() << ", thruster " << c.thruster_factor
                                    << ", dt " << dt << "\n" << phi << "\nfd\n" << fd;
    }
  }
}

TEST(MekfJacobians, EulerJacobianMatchesFiniteDifferences) {
  const SpacecraftModel model;
  const mekf::DynamicsPropagation f(model);
  const Eigen::Vector3d omega(0.05, -0.08, 0.1);
  const Matrix6d jac = f.error_jacobian(omega);
  const double eps = 1e-7;
  for (int j = 0; j < 3; ++j) {
    const Eigen::Vector3d e = eps * Eigen::Vector3d::Unit(j);
    const Eigen::Vector3d fd = (model.angular_acceleration(omega + e, Eigen::Vector3d::Zero()) -
                                model.angular_acceleration(omega - e, Eigen::Vector3d::Zero())) / (2.0 * eps);
    EXPECT_LT((jac.block<3, 1>(3, 3 + j) - fd).norm(), 1e-10) << "column " << j;
  }
  EXPECT_EQ((jac.topLeftCorner<3, 3>() + skew(omega)).norm(), 0.0);
  EXPECT_EQ((jac.topRightCorner<3, 3>() + Eigen::Matrix3d::Identity()).norm(), 0.0);
  EXPECT_EQ((jac.bottomLeftCorner<3, 3>().norm()), 0.0);
}

TEST(MekfJacobians, DynamicsProcessNoiseAtRestIsTheClosedForm) {
  // At ω = 0 without torque F = [[0, −1], [0, 0]]: Q = [[N Δt³/3, −N Δt²/2], [−N Δt²/2, N Δt]],
  // N = I⁻¹ Q_d I⁻ᵀ, whatever the substeps.
  const SpacecraftModel model;
  const mekf::DynamicsPropagation f(model);
  const double dt = 1.0;
  const Matrix6d q = f.step(kAttitude, Eigen::Vector3d::Zero(), 0.0, dt).process_noise;
  const Eigen::Matrix3d inv = model.inertia.inverse();
  const Eigen::Matrix3d n = model.torque_noise_density * model.torque_noise_density * inv * inv.transpose();
  Matrix6d expected;
  expected << n * dt * dt * dt / 3.0, -n * dt * dt / 2.0, -n * dt * dt / 2.0, n * dt;
  EXPECT_LT((q - expected).cwiseAbs().maxCoeff(), 1e-12 * expected.cwiseAbs().maxCoeff());
  EXPECT_EQ(mekf::DynamicsPropagation::substeps(1.0), 10);
  EXPECT_EQ(mekf::DynamicsPropagation::substeps(0.05), 1);
}

// ---- tracking --------------------------------------------------------------------------------------

#if defined(CTOPT_SANITIZED)
constexpr int kTrackingSeeds = 1;
#else
constexpr int kTrackingSeeds = 3;
#endif

/// A default simulation (T = 0.2 h, 1 s sensors) of `seed`.
SimulatedData simulation(std::uint64_t seed, double noise_factor, double prior_deg, double thruster = 0.0) {
  SimulationConfig config;
  config.noise_factor = noise_factor;
  config.prior_error = prior_deg * kDegree;
  config.model.thruster_factor = thruster;
  return simulate(config, seed);
}

/// One noisy default run (noise factor 1, prior 5 deg off, seed 3), simulated once for the tests
/// below that need realistic data but do not measure accuracy across seeds.
const SimulatedData& noisy_run() {
  static const SimulatedData data = simulation(3, 1.0, 5.0);
  return data;
}

/// The estimator settings for `data` with `sensors`, assuming the paper's noise (F = 1).
EstimatorSettings settings_for(const SimulatedData& data, SensorSet sensors) {
  EstimatorSettings s;
  s.sensors = sensors;
  s.noise = SensorNoise::paper(1.0);
  s.model = data.config.model;
  s.prior_attitude_mean = data.prior_attitude_mean;
  return s;
}

/// MADE(100 s) of `filter` on `data` with `sensors`, deg (fails the test if it does not converge).
double filter_made(const MekfEstimator& filter, const SimulatedData& data, SensorSet sensors) {
  const EstimateResult r = filter.estimate(data.readings, settings_for(data, sensors));
  EXPECT_TRUE(r.converged) << r.message;
  if (!r.converged) return 1e9;
  return made(data.truth, *r.trajectory, data.config.duration, 100.0);
}

TEST(Mekf, NoiseFreeDataAreTrackedFarBelowTheSensorNoise) {
  // Data with noise factor 1e-6 (sensors practically exact; the torque noise Q_d of the truth is
  // not scaled), prior 5 deg off, the filter assuming F = 1. What remains after 620 s is the
  // filter's own error. For scale: 5 mrad (sun) is 0.29 deg, 50 nT of a 30 µT field 0.1 deg.
  //   gyro form, standard hold: measured 0.016 ... 0.049 deg (gyro + sun + TAM) and 0.020 ... 0.037
  //     deg (gyro + TAM), seeds 0-2: the zero-order hold of the gyro rate (mekf.hpp) puts ~6e-6 rad
  //     per step into the propagation, which the bias state follows with a lag;
  //   gyro form, mean hold: 4e-5 ... 1.1e-3 deg — the hold is the error above;
  //   dynamics form (sun + TAM): 1.6e-3 ... 7.7e-3 deg with and without thruster (the unmodelled
  //     part is the truth's torque noise).
  const MekfEstimator standard, mean_hold(GyroHold::kMeanReading);
  for (std::uint64_t seed = 0; seed < kTrackingSeeds; ++seed) {
    const SimulatedData data = simulation(seed, 1e-6, 5.0);
    for (const SensorSet sensors : {SensorSet{true, true, true}, SensorSet{true, false, true}}) {
      const double e = filter_made(standard, data, sensors);
      const double m = filter_made(mean_hold, data, sensors);
      EXPECT_LT(e, 0.08) << "seed " << seed << ", sun " << sensors.sun;
      EXPECT_LT(m, 3e-3) << "seed " << seed << ", sun " << sensors.sun;
      EXPECT_LT(10.0 * m, e) << "seed " << seed << ", sun " << sensors.sun << ": the hold should dominate";
    }
    EXPECT_LT(filter_made(standard, data, {false, true, true}), 0.015) << "seed " << seed;
    const SimulatedData thrust = simulation(seed, 1e-6, 5.0, 1.0);
    EXPECT_LT(filter_made(standard, thrust, {false, true, true}), 0.015) << "seed " << seed << " with thruster";
  }
}

TEST(Mekf, OutputIsTheSensorTimesAndMadeUsesOnlyThose) {
  const SimulatedData& data = noisy_run();
  const EstimateResult r = make_estimator("MEKF")->estimate(data.readings, settings_for(data, {true, true, true}));
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_EQ(r.iterations, 1);
  EXPECT_EQ(r.final_cost, 0.0);
  EXPECT_EQ(r.message, "filtered 721 times (gyro form)");
  const std::vector<double> times = r.trajectory->sample_times();
  ASSERT_EQ(times.size(), data.readings.sun.size());
  for (std::size_t k = 0; k < times.size(); ++k) EXPECT_EQ(times[k], data.readings.sun[k].t);
  // MADE(100 s) is the mean over the sensor times in ]620, 720] s (100 of them), not the 10 Hz truth.
  double sum = 0.0;
  int count = 0;
  for (const TruthSample& s : data.truth) {
    if (s.t <= 620.0 + 1e-9 || std::abs(s.t - std::round(s.t)) > 1e-6) continue;
    sum += angular_distance_deg(r.trajectory->attitude(s.t), s.attitude);
    ++count;
  }
  EXPECT_EQ(count, 100);
  EXPECT_NEAR(made(data.truth, *r.trajectory, 720.0, 100.0), sum / count, 1e-12);
  expect_invalid([&] { (void)r.trajectory->attitude(620.4); },
                 "SampledTrajectory::attitude: t = 620.4 s is not a sample time (the nearest is 620 s)");
}

TEST(Mekf, MissingReadingsAreSkipped) {
  SimulatedData data = noisy_run();
  SensorReadings& r = data.readings;
  const auto drop = [](auto& list, auto predicate) {
    std::erase_if(list, [&](const auto& x) { return predicate(static_cast<int>(std::lround(x.t))); });
  };
  const auto gap = [](int k) { return k >= 300 && k < 310; };  // no sensor at all for 10 s
  drop(r.gyro, [&](int k) { return k % 7 == 2 || gap(k); });
  drop(r.sun, [&](int k) { return k % 3 == 0 || gap(k); });
  drop(r.tam, [&](int k) { return k % 5 == 1 || gap(k); });
  for (const SensorSet sensors : {SensorSet{true, true, true}, SensorSet{false, true, true}}) {
    const EstimateResult e = MekfEstimator().estimate(r, settings_for(data, sensors));
    ASSERT_TRUE(e.converged) << e.message;
    // The estimate is at every time with a reading of a used sensor.
    std::vector<double> expected;
    for (int k = 0; k <= 720; ++k) {
      const auto has = [&](const auto& list) {
        return std::any_of(list.begin(), list.end(), [&](const auto& x) { return std::lround(x.t) == k; });
      };
      if ((sensors.gyro && has(r.gyro)) || has(r.sun) || has(r.tam)) expected.push_back(k);
    }
    EXPECT_EQ(e.trajectory->sample_times(), expected) << "gyro " << sensors.gyro;
    EXPECT_LT(expected.size(), 721u - 10u);
    EXPECT_LT(made(data.truth, *e.trajectory, 720.0, 100.0), 0.05) << "gyro " << sensors.gyro;  // 0.015, 0.019
  }
}

TEST(Mekf, NumericalFailureIsReportedWithTheTimeAndTheEstimatesBefore) {
  const SimulatedData& data = noisy_run();
  // A NaN reading no longer reaches the filter: it is skipped and reported (ctopt/spacecraft/screening.hpp,
  // tests/spacecraft/bad_data_test.cc), so the numerical failure below comes from an overflow.
  SensorReadings nan_reading = data.readings;
  nan_reading.tam[50].measured(1) = std::nan("");
  const EstimateResult r = MekfEstimator().estimate(nan_reading, settings_for(data, {true, true, true}));
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_EQ(r.message, "filtered 721 times (gyro form); skipped 1 tam reading (1 non-finite; t = 50 s)");
  ASSERT_TRUE(r.trajectory);
  EXPECT_EQ(r.trajectory->sample_times().size(), 721u);
  SensorReadings overflow = data.readings;  // H P Hᵀ + R overflows at t = 50 s: the estimates before are kept
  overflow.tam[50].reference *= 1e200;
  overflow.tam[50].measured *= 1e200;
  const EstimateResult o = MekfEstimator().estimate(overflow, settings_for(data, {true, true, true}));
  EXPECT_FALSE(o.converged);
  EXPECT_EQ(o.message, "MEKF failed: the innovation covariance H P H^T + R is not positive definite at t = 50 s");
  ASSERT_TRUE(o.trajectory);
  EXPECT_EQ(o.trajectory->sample_times().size(), 50u);
  EXPECT_EQ(o.trajectory->t_end(), 49.0);

  SensorReadings huge = data.readings;  // H P Hᵀ + R overflows
  huge.sun[0].reference *= 1e200;
  huge.sun[0].measured *= 1e200;
  const EstimateResult h = MekfEstimator().estimate(huge, settings_for(data, {false, true, true}));
  EXPECT_FALSE(h.converged);
  EXPECT_EQ(h.message, "MEKF failed: the innovation covariance H P H^T + R is not positive definite at t = 0 s");
  EXPECT_FALSE(h.trajectory);  // nothing before t = 0
}

// ---- registry and errors ---------------------------------------------------------------

TEST(Mekf, IsRegistered) {
  EXPECT_EQ(make_estimator("MEKF")->name(), "MEKF");
  EXPECT_EQ(known_estimator_names().back(), "MEKF");
}

TEST(Mekf, ConfigurationErrorsNameTheValue) {
  const SimulatedData& data = noisy_run();
  const SensorReadings& r = data.readings;
  const MekfEstimator filter;
  const auto rejects = [&](SensorSet sensors, const auto& change, const std::string& message) {
    EstimatorSettings s = settings_for(data, sensors);
    change(s);
    expect_invalid([&] { (void)filter.estimate(r, s); }, message);
  };
  const SensorSet all{true, true, true}, dynamics{false, true, true};
  const auto none = [](EstimatorSettings&) {};
  rejects({true, false, false}, none,
          "MEKF: no bearing sensor, expected sun or tam among the sensors (the gyro alone cannot observe the attitude)");
  rejects(all, [](EstimatorSettings& s) { s.noise.sun = 0.0; }, "MEKF: noise.sun = 0, expected a finite value > 0");
  rejects(all, [](EstimatorSettings& s) { s.noise.tam = -1.0; }, "MEKF: noise.tam = -1, expected a finite value > 0");
  rejects(all, [](EstimatorSettings& s) { s.prior_attitude_sigma = 0.0; }, "MEKF: prior_attitude_sigma = 0, expected");
  rejects(all, [](EstimatorSettings& s) { s.noise.gyro_rate = 0.0; }, "MEKF: noise.gyro_rate = 0, expected");
  rejects(all, [](EstimatorSettings& s) { s.noise.gyro_bias_walk = std::nan(""); },
          "MEKF: noise.gyro_bias_walk = nan, expected");
  rejects(all, [](EstimatorSettings& s) { s.prior_bias_sigma = 0.0; }, "MEKF: prior_bias_sigma = 0, expected");
  rejects(all, [](EstimatorSettings& s) { s.prior_bias_mean(1) = std::nan(""); },
          "MEKF: prior_bias_mean = [0, nan, 0] rad/s, expected finite values");
  rejects(dynamics, [](EstimatorSettings& s) { s.model.torque_noise_density = 0.0; },
          "MEKF: model.torque_noise_density = 0, expected a finite value > 0");
  rejects(dynamics, [](EstimatorSettings& s) { s.model.inertia(0, 1) = 1.0; },
          "MEKF: model.inertia = [[27, 1, 0], [0, 17, 0], [0, 0, 25]], expected a finite symmetric positive-definite");
  rejects(dynamics, [](EstimatorSettings& s) { s.model.thruster_factor = std::nan(""); },
          "MEKF: model.thruster_factor = nan, expected a finite value");
  // Settings the dynamics form does not use are not checked there.
  EstimatorSettings no_gyro_noise = settings_for(data, dynamics);
  no_gyro_noise.noise.gyro_rate = 0.0;
  EXPECT_TRUE(filter.estimate(r, no_gyro_noise).converged);

  SensorReadings zero_duration = r;
  zero_duration.duration = 0.0;
  expect_invalid([&] { (void)filter.estimate(zero_duration, settings_for(data, all)); },
                 "MEKF: duration = 0 s, expected a finite value > 0");
  SensorReadings no_sun = r;
  no_sun.sun.clear();
  expect_invalid([&] { (void)filter.estimate(no_sun, settings_for(data, all)); },
                 "MEKF: sensor sun is used but has no reading in [0, 720] s");
  SensorReadings late_gyro = r;
  for (GyroReading& g : late_gyro.gyro) g.t += 1000.0;
  expect_invalid([&] { (void)filter.estimate(late_gyro, settings_for(data, all)); },
                 "MEKF: sensor gyro is used but has no reading in [0, 720] s");
  SensorReadings bad_period = r;
  bad_period.sensor_period = 0.0;
  expect_invalid([&] { (void)filter.estimate(bad_period, settings_for(data, all)); },
                 "MEKF: sensor_period = 0, expected a finite value > 0");
}

}  // namespace
}  // namespace ctopt::spacecraft

// MADE(ΔT) of Eq. (64) and the angular distance (ctopt/spacecraft/metric.hpp).
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "common/expect_error.hpp"
#include "ctopt/spacecraft/metric.hpp"

namespace ctopt::spacecraft {
namespace {

using test_support::expect_invalid;
constexpr double kPi = 3.14159265358979323846;

/// A rotating truth at 10 Hz over [0, T].
std::vector<TruthSample> rotating_truth(double T) {
  std::vector<TruthSample> truth;
  const Eigen::Vector3d omega(0.01, -0.02, 0.005);
  for (int k = 0; k * 0.1 <= T + 1e-9; ++k) {
    TruthSample s;
    s.t = 0.1 * k;
    s.attitude = S3::exp(-0.5 * s.t * omega) * S3::exp(Eigen::Vector3d(0.3, 0.1, -0.2));
    s.omega = omega;
    truth.push_back(s);
  }
  return truth;
}

/// The truth rotated by a fixed rotation, continuous or sampled at `samples`.
class OffsetTrajectory final : public AttitudeTrajectory {
 public:
  OffsetTrajectory(std::vector<TruthSample> truth, S3 offset, std::vector<double> samples = {})
      : truth_(std::move(truth)), offset_(offset), samples_(std::move(samples)) {}
  double t_begin() const override { return 0.0; }
  double t_end() const override { return truth_.back().t; }
  S3 attitude(double t) const override {
    for (const TruthSample& s : truth_)
      if (std::abs(s.t - t) < 1e-9) return offset_ * s.attitude;
    ADD_FAILURE() << "attitude asked at t = " << t;
    return S3::identity();
  }
  std::vector<double> sample_times() const override { return samples_; }

 private:
  std::vector<TruthSample> truth_;
  S3 offset_;
  std::vector<double> samples_;
};

TEST(AngularDistance, IsTheRotationAngleAndSignInvariant) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 50; ++i) {
    const S3 q = S3::exp(Eigen::Vector3d(u(rng), u(rng), u(rng)));
    const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    const double angle = (i + 0.5) / 50.0 * kPi;  // (0, π)
    const S3 p = S3::exp(0.5 * angle * axis) * q;
    EXPECT_NEAR(angular_distance_deg(p, q), angle * 180.0 / kPi, 1e-9);
    EXPECT_NEAR(angular_distance_deg(S3::from_coeffs(-p.coeffs()), q), angle * 180.0 / kPi, 1e-9);
    EXPECT_NEAR(angular_distance_deg(q, p), angle * 180.0 / kPi, 1e-9);
  }
  EXPECT_EQ(angular_distance_deg(S3::identity(), S3::identity()), 0.0);
}

TEST(Made, OfATrajectoryAgainstItselfIsZero) {
  const std::vector<TruthSample> truth = rotating_truth(200.0);
  const OffsetTrajectory same(truth, S3::identity());
  EXPECT_EQ(made(truth, same, 200.0, 100.0), 0.0);
}

TEST(Made, AgainstAConstantRotationIsItsAngle) {
  const std::vector<TruthSample> truth = rotating_truth(200.0);
  for (double deg : {0.001, 1.0, 37.0, 120.0, 179.0}) {
    const S3 offset = S3::exp(0.5 * deg * kPi / 180.0 * Eigen::Vector3d(1, 2, -2).normalized());
    const OffsetTrajectory off(truth, offset);
    EXPECT_NEAR(made(truth, off, 200.0, 100.0), deg, 1e-9 * std::max(1.0, deg)) << deg;
  }
}

TEST(Made, AveragesOverTheHalfOpenWindow) {
  // A trajectory whose error grows with time: MADE is the mean over the 10 Hz times in ]T − ΔT, T].
  const std::vector<TruthSample> truth = rotating_truth(10.0);
  class Growing final : public AttitudeTrajectory {
   public:
    explicit Growing(const std::vector<TruthSample>& t) : truth_(t) {}
    double t_begin() const override { return 0.0; }
    double t_end() const override { return 10.0; }
    S3 attitude(double t) const override {
      const TruthSample& s = truth_[static_cast<std::size_t>(std::lround(10.0 * t))];
      return S3::exp(Eigen::Vector3d(0.5 * t * kPi / 180.0, 0, 0)) * s.attitude;  // error t degrees
    }

   private:
    const std::vector<TruthSample>& truth_;
  } growing(truth);
  // ]8, 10]: t = 8.1 … 10.0, mean error 9.05°.
  EXPECT_NEAR(made(truth, growing, 10.0, 2.0), 9.05, 1e-9);
  // Window longer than T: every sample except t = 0 … all of ]−10, 10] → mean of 0 … 10 = 5.
  EXPECT_NEAR(made(truth, growing, 10.0, 20.0), 5.0, 1e-9);
}

TEST(Made, DiscreteEstimatorsUseTheirOwnTimes) {
  const std::vector<TruthSample> truth = rotating_truth(20.0);
  // Error 2° at every sample; samples every second → U = {11, …, 20} for ]10, 20].
  const S3 offset = S3::exp(Eigen::Vector3d(0, 0, 1.0 * kPi / 180.0));
  std::vector<double> samples;
  for (int k = 0; k <= 20; ++k) samples.push_back(k);
  const OffsetTrajectory sampled(truth, offset, samples);
  EXPECT_NEAR(made(truth, sampled, 20.0, 10.0), 2.0, 1e-9);
  // No sample in the window: an error, not NaN.
  const OffsetTrajectory sparse(truth, offset, {0.0, 1.0});
  expect_invalid([&] { (void)made(truth, sparse, 20.0, 10.0); }, "no ground-truth time in ]T - window, T] = ]10, 20]");
}

TEST(Made, RejectsBadWindowsAndEmptySets) {
  const std::vector<TruthSample> truth = rotating_truth(5.0);
  const OffsetTrajectory same(truth, S3::identity());
  expect_invalid([&] { (void)made(truth, same, 5.0, 0.0); }, "made: window = 0 s at T = 5 s, expected a finite window > 0");
  expect_invalid([&] { (void)made(truth, same, 5.0, -1.0); }, "window = -1 s");
  expect_invalid([&] { (void)made(truth, same, 5.0, std::nan("")); }, "window = nan s");
  expect_invalid([&] { (void)made(truth, same, 100.0, 10.0); }, "no ground-truth time in ]T - window, T] = ]90, 100] s");
}

}  // namespace
}  // namespace ctopt::spacecraft

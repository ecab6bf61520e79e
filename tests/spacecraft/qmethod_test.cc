// Davenport's q-method (ctopt/spacecraft/qmethod.hpp).
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "common/expect_error.hpp"
#include "ctopt/spacecraft/metric.hpp"
#include "ctopt/spacecraft/qmethod.hpp"

namespace ctopt::spacecraft {
namespace {

using test_support::expect_invalid;

TEST(QMethod, RecoversAKnownAttitudeFromNoiseFreeVectors) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const S3 q = S3::project(Eigen::Vector4d(n(rng), n(rng), n(rng), n(rng)));
    std::vector<VectorObservation> obs;
    const int count = 2 + trial % 4;
    for (int i = 0; i < count; ++i) {
      const Eigen::Vector3d r(n(rng), n(rng), n(rng));
      // Measured vectors of any length: the q-method normalizes.
      obs.push_back({(1.0 + i) * q.act(r), 3.0 * r, 0.5 + i});
    }
    const S3 est = davenport_q_method(obs);
    EXPECT_LT(angular_distance_deg(est, q), 1e-9) << "trial " << trial;
    EXPECT_GE(est.w(), 0.0);
    for (const VectorObservation& o : obs) {
      EXPECT_LT((est.act(o.reference.normalized()) - o.body.normalized()).norm(), 1e-10);
    }
  }
}

TEST(QMethod, WeightsFavourTheAccurateSensor) {
  // One exact direction, one perturbed: a large weight on the exact one keeps it aligned.
  const S3 q = S3::exp(Eigen::Vector3d(0.2, -0.4, 0.7));
  const Eigen::Vector3d r1(1, 0, 0), r2(0, 1, 0);
  const Eigen::Vector3d b2 = (q.act(r2) + Eigen::Vector3d(0.01, -0.02, 0.015)).normalized();
  const S3 est = davenport_q_method(std::vector<VectorObservation>{{q.act(r1), r1, 1e8}, {b2, r2, 1.0}});
  EXPECT_LT((est.act(r1) - q.act(r1)).norm(), 1e-6);
  EXPECT_GT(angular_distance_deg(est, q), 0.1);  // the second direction's error moves the rest
}

TEST(QMethod, RejectsBadObservations) {
  const Eigen::Vector3d x(1, 0, 0), y(0, 1, 0);
  expect_invalid([&] { (void)davenport_q_method(std::vector<VectorObservation>{{x, x, 1.0}}); },
                 "davenport_q_method: 1 observations, expected at least 2");
  expect_invalid([&] { (void)davenport_q_method(std::vector<VectorObservation>{{x, x, 1.0}, {2 * x, 3 * x, 1.0}}); },
                 "do not determine the attitude");
  expect_invalid([&] { (void)davenport_q_method(std::vector<VectorObservation>{{x, x, 1.0}, {Eigen::Vector3d::Zero(), y, 1.0}}); },
                 "observation 1 has body vector [0, 0, 0]");
  expect_invalid([&] { (void)davenport_q_method(std::vector<VectorObservation>{{x, x, 0.0}, {y, y, 1.0}}); },
                 "observation 0 has weight 0, expected a finite value > 0");
  expect_invalid([&] { (void)davenport_q_method(std::vector<VectorObservation>{{x, x, 1.0}, {y, Eigen::Vector3d(std::nan(""), 0, 0), 1.0}}); },
                 "expected finite non-zero vectors");
}

}  // namespace
}  // namespace ctopt::spacecraft

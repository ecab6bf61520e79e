#include "ctopt/spline/association.hpp"

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ctopt/core/error.hpp"

namespace ctopt {
namespace {

// A smooth rotation: q(t) = exp(φ(t)) with a slowly varying φ, sampled densely (consecutive
// samples differ by a few degrees, so the correct series has no sign jumps).
std::vector<S3> smooth_series(int n) {
  std::vector<S3> q;
  for (int k = 0; k < n; ++k) {
    const double t = 0.05 * k;
    q.push_back(S3::exp(Eigen::Vector3d(0.9 * std::sin(0.7 * t), 0.6 * t, 0.4 * std::cos(1.3 * t))));
  }
  return q;
}

// max_k |a_k − s b_k| for the better global sign s = ±1.
double distance_up_to_global_sign(const std::vector<S3>& a, const std::vector<S3>& b) {
  double plus = 0.0, minus = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    plus = std::max(plus, (a[k].coeffs() - b[k].coeffs()).norm());
    minus = std::max(minus, (a[k].coeffs() + b[k].coeffs()).norm());
  }
  return std::min(plus, minus);
}

TEST(QuaternionAssociation, SmoothSeriesHasNoSignJumps) {
  const std::vector<S3> truth = smooth_series(400);
  for (std::size_t k = 1; k < truth.size(); ++k)
    ASSERT_GT(truth[k].coeffs().dot(truth[k - 1].coeffs()), 0.99) << "test series not smooth at " << k;
  const QuaternionAssociation a = associate_quaternion_signs(truth);
  EXPECT_EQ(a.num_flipped, 0);
  EXPECT_EQ(distance_up_to_global_sign(a.quaternions, truth), 0.0);
}

TEST(QuaternionAssociation, RepairsRandomlyFlippedSigns) {
  const std::vector<S3> truth = smooth_series(400);
  std::mt19937 rng(42);
  std::bernoulli_distribution coin(0.5);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<S3> scrambled;
    std::vector<bool> did_flip;
    for (const S3& q : truth) {
      did_flip.push_back(coin(rng));
      scrambled.push_back(did_flip.back() ? S3::from_coeffs(-q.coeffs()) : q);
    }
    const QuaternionAssociation a = associate_quaternion_signs(scrambled);
    EXPECT_EQ(distance_up_to_global_sign(a.quaternions, truth), 0.0) << "trial " << trial;
    // The first element keeps its sign, and every element is ±input.
    EXPECT_FALSE(a.flipped[0]);
    int count = 0;
    for (std::size_t k = 0; k < truth.size(); ++k) {
      const double s = a.flipped[k] ? -1.0 : 1.0;
      EXPECT_EQ(a.quaternions[k].coeffs(), s * scrambled[k].coeffs());
      // Output sign relative to the truth is the same for all k (the first element's).
      EXPECT_EQ(a.flipped[k] != did_flip[k], did_flip[0]) << k;
      count += a.flipped[k];
    }
    EXPECT_EQ(count, a.num_flipped);
  }
}

TEST(QuaternionAssociation, ThreePredecessorsResistASingleOutlier) {
  // Rotation about z, q_k = exp(0.125 k e_z), with an outlier at k = 6 that is almost orthogonal
  // (in R⁴) to its neighbours, tilted slightly towards q_5 and away from q_7:
  //   o = normalize(e_x + 2 (q_5 − q_7)),  o·q_5 > 0 > o·q_7.
  // Greedy association (window 1) keeps o (closer to q_5) and then flips q_7 and every later
  // sample, because each follows its immediate predecessor. With the paper's window of 3, q_7 is
  // also compared with q_5 and q_4 and keeps its sign, so only the outlier is affected.
  std::vector<S3> series;
  for (int k = 0; k < 12; ++k) series.push_back(S3::exp(Eigen::Vector3d(0.0, 0.0, 0.125 * k)));
  const Eigen::Vector4d q5 = series[5].coeffs(), q7 = series[7].coeffs();
  series[6] = S3::project(Eigen::Vector4d(1.0, 0.0, 0.0, 0.0) + 2.0 * (q5 - q7));
  ASSERT_GT(series[6].coeffs().dot(q5), 0.0);
  ASSERT_LT(series[6].coeffs().dot(q7), 0.0);

  const QuaternionAssociation greedy = associate_quaternion_signs(series, 1);
  for (std::size_t k = 7; k < series.size(); ++k) EXPECT_TRUE(greedy.flipped[k]) << k;

  const QuaternionAssociation robust = associate_quaternion_signs(series, 3);
  EXPECT_EQ(robust.num_flipped, 0);
  for (std::size_t k = 0; k < series.size(); ++k)
    EXPECT_EQ(robust.quaternions[k].coeffs(), series[k].coeffs()) << k;
}

TEST(QuaternionAssociation, GreedyWindowFollowsTheNearestPredecessor) {
  // With window 1 the rule is: flip iff the dot product with the previous output is negative.
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<S3> series;
  for (int k = 0; k < 200; ++k)
    series.push_back(S3::project(Eigen::Vector4d(normal(rng), normal(rng), normal(rng), normal(rng))));
  const QuaternionAssociation a = associate_quaternion_signs(series, 1);
  for (std::size_t k = 1; k < series.size(); ++k) {
    const bool expect_flip = series[k].coeffs().dot(a.quaternions[k - 1].coeffs()) < 0.0;
    EXPECT_EQ(a.flipped[k], expect_flip) << k;
  }
}

TEST(QuaternionAssociation, EmptyAndSingleSeries) {
  EXPECT_TRUE(associate_quaternion_signs({}).quaternions.empty());
  const std::vector<S3> one{S3::from_coeffs(Eigen::Vector4d(0.0, 0.0, 0.0, -1.0))};
  const QuaternionAssociation a = associate_quaternion_signs(one);
  ASSERT_EQ(a.quaternions.size(), 1u);
  EXPECT_EQ(a.quaternions[0].coeffs(), one[0].coeffs());
  EXPECT_EQ(a.num_flipped, 0);
}

TEST(QuaternionAssociation, RejectsWindowBelowOne) {
  const std::vector<S3> series = smooth_series(3);
  try {
    associate_quaternion_signs(series, 0);
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("window 0 is too small, expected at least 1"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ctopt

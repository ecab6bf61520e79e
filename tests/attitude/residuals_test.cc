// ctopt/attitude/residuals.hpp: the shared error terms' Jacobians against finite differences for
// every spline order the problem modules use (2 … 16), and their values where they are known in
// closed form.
#include "ctopt/attitude/residuals.hpp"

#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "common/jacobian_check_support.hpp"
#include "ctopt/expr/spline_parameters.hpp"
#include "ctopt/spline/knot_sequence.hpp"

namespace ctopt::attitude {
namespace {

using test_support::expect_jacobians_match_fd;

/// Random attitude and bias splines of order O (own knots each, as in the IMU problem).
template <int O>
void check_order() {
  SCOPED_TRACE(O);
  const KnotSequence qk = KnotSequence::uniform(0.0, 2.0, 0.25, O);
  const KnotSequence bk = KnotSequence::uniform(0.0, 2.0, 0.5, O);
  std::mt19937 rng(11 + O);
  std::normal_distribution<double> g(0.0, 0.5);
  std::vector<S3> qv;
  for (int k = 0; k < qk.num_control_vertices(); ++k) qv.push_back(S3::exp(Eigen::Vector3d(g(rng), g(rng), g(rng))));
  std::vector<Eigen::Vector3d> bv;
  for (int k = 0; k < bk.num_control_vertices(); ++k) bv.emplace_back(0.01 * g(rng), 0.01 * g(rng), 0.01 * g(rng));
  const expr::SplineParameters<S3, O> q(qk, qv, "q");
  const expr::VectorSplineParameters<3, O> b(bk, std::span<const Eigen::Vector3d>(bv), "b");
  const S3 mean = S3::exp(Eigen::Vector3d(0.1, 0.2, -0.1));
  for (const double t : {0.0, 0.31, 1.0, 1.77, 2.0}) {
    expect_jacobians_match_fd(bias_rate_error(b, t), "bias rate");
    expect_jacobians_match_fd(bias_prior_error(b, t, Eigen::Vector3d(1e-3, 0.0, -2e-3)), "bias prior");
    expect_jacobians_match_fd(attitude_prior_error(q, t, mean), "attitude prior");
  }
}

template <int... O>
void check_orders(std::integer_sequence<int, O...>) {
  (check_order<O + 2>(), ...);
}

TEST(AttitudeResiduals, JacobiansMatchFiniteDifferencesForOrders2To16) {
  check_orders(std::make_integer_sequence<int, 15>{});
}

TEST(AttitudeResiduals, AttitudePriorIsTheRotationVectorOfTheError) {
  // q(t) ≡ exp(w) μ: the error is 2w, the rotation vector (S3's exp is half-angle: angle 2|w|).
  const KnotSequence k = KnotSequence::uniform(0.0, 1.0, 0.25, 4);
  const S3 mean = S3::exp(Eigen::Vector3d(-0.4, 0.3, 0.8));
  const Eigen::Vector3d w(0.05, -0.02, 0.03);
  const S3 q0 = S3::exp(w) * mean;
  const expr::SplineParameters<S3, 4> q(k, std::vector<S3>(static_cast<std::size_t>(k.num_control_vertices()), q0));
  const Eigen::VectorXd e = expect_jacobians_match_fd(attitude_prior_error(q, 0.5, mean), "attitude prior");
  EXPECT_LT((e - 2.0 * w).norm(), 1e-14) << e.transpose();
  // The sign of μ does not matter to the rotation, and the error is taken in μ's hemisphere.
  const Eigen::VectorXd at_mean =
      expect_jacobians_match_fd(attitude_prior_error(q, 0.5, q0), "attitude prior at the mean");
  EXPECT_LT(at_mean.norm(), 1e-15);
}

TEST(AttitudeResiduals, BiasTermsReadLikeTheirEquations) {
  // Vertices c_k = k d on uniform knots of spacing h: b(t) is linear with slope d / h (linear
  // precision of B-splines), so ḃ ≡ d / h and b(t0) − μ is known.
  constexpr int O = 5;
  const double h = 0.5;
  const KnotSequence k = KnotSequence::uniform(0.0, 3.0, h, O);
  const Eigen::Vector3d d(1e-3, -2e-3, 5e-4);
  std::vector<Eigen::Vector3d> c;
  for (int i = 0; i < k.num_control_vertices(); ++i) c.push_back(static_cast<double>(i) * d);
  const expr::VectorSplineParameters<3, O> b(k, std::span<const Eigen::Vector3d>(c));
  for (const double t : {0.0, 1.3, 3.0}) {
    const Eigen::VectorXd rate = expect_jacobians_match_fd(bias_rate_error(b, t), "bias rate");
    EXPECT_LT((rate - d / h).norm(), 1e-15) << t;
    const Eigen::Vector3d mu(0.1, 0.2, 0.3);
    const Eigen::VectorXd prior = expect_jacobians_match_fd(bias_prior_error(b, t, mu), "bias prior");
    EXPECT_LT((prior - (b.evaluate(t) - mu)).norm(), 1e-15) << t;
  }
}

}  // namespace
}  // namespace ctopt::attitude

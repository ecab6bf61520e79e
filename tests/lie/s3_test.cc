// S3-specific tests (the generic per-group property tests live in lie_group_property.hpp).
#include "ctopt/lie/s3.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "ctopt/core/error.hpp"
#include "ctopt/lie/so3.hpp"
#include "test_util.hpp"

namespace ctopt {
namespace {

using lie_test::gaussian;
using lie_test::max_diff;

TEST(S3, RotationMatchesEq31Definition) {
  const S3 q = S3::exp(Eigen::Vector3d(0.3, -0.2, 0.5));
  const Eigen::Vector3d x(0.7, -1.1, 2.0);
  // Rot_q(x) = W(q (V x) q^-1), Eq. (31)
  const S3::Ambient vx = S3::hat(x);
  const S3::Ambient r = S3::algebra_product(S3::algebra_product(q.coeffs(), vx), q.inverse().coeffs());
  EXPECT_NEAR((S3::W() * r - q.act(x)).norm(), 0.0, 1e-14);
  EXPECT_NEAR((q.rotation_matrix() * x - q.act(x)).norm(), 0.0, 1e-14);
  // C = W q^L (q^-1)^R V, Eq. (32)
  const Eigen::Matrix3d c =
      S3::W() * S3::left_matrix(q.coeffs()) * S3::right_matrix(q.inverse().coeffs()) * S3::V();
  EXPECT_NEAR((c - q.rotation_matrix()).norm(), 0.0, 1e-14);
}

TEST(S3, LogThrowsAtMinusOneWithMessage) {
  const S3 minus_one = S3::from_coeffs(S3::Ambient(0, 0, 0, -1));
  try {
    (void)minus_one.log();
    FAIL() << "expected DomainError";
  } catch (const DomainError& e) {
    EXPECT_NE(std::string(e.what()).find("q = -1"), std::string::npos) << e.what();
  }
}

TEST(S3, FromCoeffsRejectsNonUnitNamingTheNorm) {
  try {
    (void)S3::from_coeffs(S3::Ambient(0, 0, 0, 2));
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("norm 2"), std::string::npos) << msg;
    EXPECT_NE(msg.find("[0, 0, 0, 2]"), std::string::npos) << msg;
  }
}

TEST(S3, RotationAgreesWithSO3ExpOfTwicePhi) {
  // Eq. (31)/(32): S3::exp(φ) rotates by the angle 2|φ|, so it is SO3::exp(2φ).
  std::mt19937 rng(31);
  for (int s = 0; s < 50; ++s) {
    Eigen::Vector3d phi = gaussian<3>(rng);
    phi *= std::uniform_real_distribution<double>(0.0, 3.1)(rng) / phi.norm();
    const S3 q = S3::exp(phi);
    EXPECT_LE(max_diff(SO3::exp(2.0 * phi).matrix(), q.rotation_matrix()), 1e-14) << phi.transpose();
    EXPECT_NEAR(q.rotation_angle(), SO3::exp(2.0 * phi).rotation_angle(), 1e-13);
    const Eigen::Vector3d x = gaussian<3>(rng);
    EXPECT_LE(max_diff(q.act(x), SO3::exp(2.0 * phi).act(x)), 1e-14);
  }
  for (const double angle : {0.0, 1e-12, 1e-6}) {
    const Eigen::Vector3d phi = angle * Eigen::Vector3d(0.6, 0.0, 0.8);
    EXPECT_LE(max_diff(SO3::exp(2.0 * phi).matrix(), S3::exp(phi).rotation_matrix()), 3e-16);
  }
}

TEST(S3, QuaternionAndItsNegativeGiveTheSameRotation) {
  std::mt19937 rng(32);
  for (int s = 0; s < 30; ++s) {
    const S3 q = S3::project(gaussian<4>(rng));
    const S3 minus_q = S3::from_coeffs(-q.coeffs());
    EXPECT_LE(max_diff(q.rotation_matrix(), minus_q.rotation_matrix()), 1e-15);
    EXPECT_LE(max_diff(q.adjoint(), minus_q.adjoint()), 1e-15);
    const Eigen::Vector3d x = gaussian<3>(rng);
    EXPECT_LE(max_diff(q.act(x), minus_q.act(x)), 1e-14);
    EXPECT_NEAR(q.rotation_angle(), minus_q.rotation_angle(), 1e-15);
    EXPECT_NEAR(rotation_angle_between(q, minus_q), 0.0, 1e-15);
    // The angle between rotations is the SO(3) angle of their relative rotation.
    const S3 p = S3::project(gaussian<4>(rng));
    const double expected = SO3::from_matrix(p.rotation_matrix().transpose() * q.rotation_matrix(), 1e-12)
                                .rotation_angle();
    EXPECT_NEAR(rotation_angle_between(p, q), expected, 1e-12);
    EXPECT_NEAR(rotation_angle_between(p, minus_q), expected, 1e-12);
  }
}

TEST(S3, FromRotationMatrixInvertsRotationMatrixOnEveryBranch) {
  std::mt19937 rng(33);
  // Random quaternions hit the four branches of Shepperd's method; add the exact 180° turns.
  std::vector<S3::Ambient> qs;
  for (int s = 0; s < 60; ++s) qs.push_back(gaussian<4>(rng).normalized());
  qs.push_back(S3::Ambient(1, 0, 0, 0));
  qs.push_back(S3::Ambient(0, 1, 0, 0));
  qs.push_back(S3::Ambient(0, 0, 1, 0));
  qs.push_back(S3::Ambient(1, 1, 1, 0).normalized());
  qs.push_back(S3::Ambient(0, 0, 0, 1));
  for (const S3::Ambient& c : qs) {
    const S3 q = S3::from_coeffs(c);
    const S3 back = S3::from_rotation_matrix(q.rotation_matrix());
    EXPECT_GE(back.w(), 0.0);
    const double sign = c(3) < 0 ? -1.0 : 1.0;
    // At η = 0 both signs are valid; compare rotations then.
    if (std::abs(c(3)) > 1e-12) {
      EXPECT_LE(max_diff(back.coeffs(), sign * c), 1e-15) << q;
    }
    EXPECT_LE(max_diff(back.rotation_matrix(), q.rotation_matrix()), 1e-15) << q;
  }
}

TEST(S3, ExpJacobianIsEq39WithTheLeftChartSign) {
  // Eq. (39) as printed has −sin²θ/θ a^×: that is the RIGHT-chart Jacobian exp(v)⁻¹ exp(v + δ).
  // ctopt uses the left chart exp(v + δ) exp(v)⁻¹, where the sign of the odd term flips.
  const Eigen::Vector3d phi(0.4, -0.7, 1.1);
  const double t = phi.norm();
  const Eigen::Matrix3d ax = skew(phi / t);
  const Eigen::Matrix3d one = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d printed = one - std::sin(t) * std::sin(t) / t * ax + (1 - std::sin(2 * t) / (2 * t)) * ax * ax;
  const Eigen::Matrix3d left = one + std::sin(t) * std::sin(t) / t * ax + (1 - std::sin(2 * t) / (2 * t)) * ax * ax;
  EXPECT_LE(max_diff(S3::exp_jacobian(phi), left), 1e-15);
  // Finite differences of both charts.
  const double h = 1e-6;
  Eigen::Matrix3d fd_left, fd_right;
  const S3 q = S3::exp(phi);
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d d = h * Eigen::Vector3d::Unit(i);
    fd_left.col(i) = ((S3::exp(phi + d) * q.inverse()).log() - (S3::exp(phi - d) * q.inverse()).log()) / (2 * h);
    fd_right.col(i) = ((q.inverse() * S3::exp(phi + d)).log() - (q.inverse() * S3::exp(phi - d)).log()) / (2 * h);
  }
  EXPECT_LE(max_diff(fd_left, left), 1e-8);
  EXPECT_LE(max_diff(fd_right, printed), 1e-8);
  EXPECT_GT(max_diff(left, printed), 0.1);  // the two really differ
  // Eq. (40) likewise: L = 1 − φ^× + (1 − θ cot θ) a^× a^× in the left chart.
  const Eigen::Matrix3d l_left = one - skew(phi) + (1 - t / std::tan(t)) * ax * ax;
  EXPECT_LE(max_diff(q.log_jacobian(), l_left), 1e-14);
}

TEST(S3, LogIsAccurateNextToMinusOne) {
  for (const double gap : {1e-3, 1e-8, 1e-12}) {
    const Eigen::Vector3d phi = (std::numbers::pi - gap) * Eigen::Vector3d(2, -1, 2) / 3.0;
    const S3 q = S3::exp(phi);
    EXPECT_LE(max_diff(q.log(), phi), 1e-14) << gap;
  }
}

TEST(S3, ProjectNormalizesAndPrints) {
  const S3 q = S3::project(S3::Ambient(0, 0, 3, 4));
  EXPECT_LE(max_diff(q.coeffs(), S3::Ambient(0, 0, 0.6, 0.8)), 1e-16);
  std::ostringstream os;
  os << S3::identity();
  EXPECT_EQ(os.str(), "S3[0, 0, 0, 1]");
  // from_coeffs accepts drift up to the tolerance and rejects it beyond.
  EXPECT_NO_THROW((void)S3::from_coeffs(S3::Ambient(0, 0, 0, 1 + 1e-9)));
  EXPECT_THROW((void)S3::from_coeffs(S3::Ambient(0, 0, 0, 1 + 1e-9), 1e-10), InvalidArgument);
}

}  // namespace
}  // namespace ctopt

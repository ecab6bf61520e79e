// SE3-specific tests (generic properties: lie_group_property.hpp).
#include "ctopt/lie/se3.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "ctopt/core/error.hpp"
#include "test_util.hpp"

namespace ctopt {
namespace {

using lie_test::gaussian;
using lie_test::max_diff;

/// exp of a 4×4 matrix by its power series (independent of SE3::exp).
Eigen::Matrix4d matrix_exp_series(const Eigen::Matrix4d& x) {
  Eigen::Matrix4d sum = Eigen::Matrix4d::Identity(), term = Eigen::Matrix4d::Identity();
  for (int k = 1; k < 60; ++k) {
    term = term * x / k;
    sum += term;
  }
  return sum;
}

SE3::Tangent random_xi(std::mt19937& rng, double max_angle) {
  SE3::Tangent xi;
  xi.head<3>() = 2.0 * gaussian<3>(rng);
  xi.tail<3>() = gaussian<3>(rng).normalized() * std::uniform_real_distribution<double>(0.0, max_angle)(rng);
  return xi;
}

TEST(SE3, ExpIsTheMatrixExponentialOfHat) {
  std::mt19937 rng(51);
  for (int s = 0; s < 40; ++s) {
    const SE3::Tangent xi = random_xi(rng, std::numbers::pi);
    const Eigen::Matrix4d hat = Eigen::Map<const Eigen::Matrix4d>(SE3::hat(xi).data());
    EXPECT_LE(max_diff(SE3::exp(xi).matrix(), matrix_exp_series(hat)), 1e-13) << xi.transpose();
  }
}

TEST(SE3, TangentIsTranslationFirstThenRotation) {
  SE3::Tangent xi;
  xi << 1, 2, 3, 0, 0, 0;
  const SE3 t = SE3::exp(xi);
  EXPECT_LE(max_diff(t.translation(), Eigen::Vector3d(1, 2, 3)), 0.0);
  EXPECT_LE(max_diff(t.rotation_matrix(), Eigen::Matrix3d::Identity()), 0.0);
  xi << 0, 0, 0, 0, 0, std::numbers::pi / 2;
  EXPECT_LE(max_diff(SE3::exp(xi).act(Eigen::Vector3d(1, 0, 0)), Eigen::Vector3d(0, 1, 0)), 1e-15);
}

TEST(SE3, ActRotateInverseAndParts) {
  std::mt19937 rng(52);
  for (int s = 0; s < 30; ++s) {
    const SE3 g = SE3::exp(random_xi(rng, 3.0));
    const Eigen::Vector3d p = gaussian<3>(rng);
    const Eigen::Matrix4d m = g.matrix();
    EXPECT_LE(max_diff(g.act(p), m.topLeftCorner<3, 3>() * p + m.topRightCorner<3, 1>()), 1e-14);
    EXPECT_LE(max_diff(g.rotate(p), m.topLeftCorner<3, 3>() * p), 1e-14);
    EXPECT_LE(max_diff(g.inverse().act(g.act(p)), p), 1e-13);
    EXPECT_LE(max_diff(g.inverse().matrix(), m.inverse()), 1e-13);
    const SE3 rebuilt(g.rotation(), g.translation());
    EXPECT_LE(max_diff(rebuilt.coeffs(), g.coeffs()), 0.0);
    EXPECT_LE(max_diff(SE3::from_matrix(m).coeffs(), g.coeffs()), 0.0);
    // Composition acts as composition of maps.
    const SE3 h = SE3::exp(random_xi(rng, 3.0));
    EXPECT_LE(max_diff((g * h).act(p), g.act(h.act(p))), 1e-13);
  }
}

TEST(SE3, AdjointIsTheBlockMatrix) {
  std::mt19937 rng(53);
  for (int s = 0; s < 30; ++s) {
    const SE3 g = SE3::exp(random_xi(rng, 3.0));
    const Eigen::Matrix3d r = g.rotation_matrix();
    SE3::TangentMatrix expected = SE3::TangentMatrix::Zero();
    expected.topLeftCorner<3, 3>() = r;
    expected.topRightCorner<3, 3>() = skew(g.translation()) * r;
    expected.bottomRightCorner<3, 3>() = r;
    EXPECT_LE(max_diff(g.adjoint(), expected), 1e-14);
  }
}

TEST(SE3, ExpJacobianHasTheKnownBlockStructure) {
  // Left Jacobian of SE(3) for ξ = [ρ; θ]: [J(θ), Q; 0, J(θ)] with J the SO(3) left Jacobian.
  std::mt19937 rng(54);
  for (int s = 0; s < 20; ++s) {
    const SE3::Tangent xi = random_xi(rng, 3.0);
    const SE3::TangentMatrix s_xi = SE3::exp_jacobian(xi);
    const Eigen::Matrix3d j = SO3::exp_jacobian(xi.tail<3>());
    EXPECT_LE(max_diff(s_xi.topLeftCorner<3, 3>(), j), 1e-14);
    EXPECT_LE(max_diff(s_xi.bottomRightCorner<3, 3>(), j), 1e-14);
    EXPECT_EQ(s_xi.bottomLeftCorner(3, 3).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(SE3, LogAtAndNextToHalfTurn) {
  const Eigen::Vector3d dir = Eigen::Vector3d(1, -2, 2) / 3.0;
  for (const double gap : {0.0, 1e-12, 1e-8, 1e-4}) {
    SE3::Tangent xi;
    xi << 0.5, -1.0, 2.0, (std::numbers::pi - gap) * dir;
    const SE3 g = SE3::exp(xi);
    const SE3::Tangent back = g.log();
    EXPECT_LE(max_diff(SE3::exp(back).coeffs(), g.coeffs()), 1e-14) << gap;
    if (gap > 0.0) {
      EXPECT_LE(max_diff(back, xi), 1e-13) << gap;
    }
    EXPECT_TRUE(all_finite(g.log_jacobian())) << gap;
  }
}

TEST(SE3, ProjectAndPrinting) {
  std::mt19937 rng(55);
  Eigen::Matrix4d m = SE3::exp(random_xi(rng, 2.0)).matrix();
  m.topLeftCorner<3, 3>() *= 1.001;
  m(3, 0) = 0.2;
  SE3::Ambient c = Eigen::Map<const SE3::Ambient>(m.data());
  const SE3 p = SE3::project(c);
  EXPECT_LE(max_diff(p.translation(), m.topRightCorner<3, 1>()), 0.0);
  EXPECT_LE(max_diff(p.matrix().row(3), Eigen::RowVector4d(0, 0, 0, 1)), 0.0);
  EXPECT_LE(max_diff(p.rotation_matrix(), m.topLeftCorner<3, 3>() / 1.001), 1e-14);
  std::ostringstream os;
  os << SE3::identity();
  EXPECT_EQ(os.str(), "SE3[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]");
}

}  // namespace
}  // namespace ctopt

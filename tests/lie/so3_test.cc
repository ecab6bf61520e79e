// SO3-specific tests (generic properties: lie_group_property.hpp).
#include "ctopt/lie/so3.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "test_util.hpp"

namespace ctopt {
namespace {

using lie_test::gaussian;
using lie_test::max_diff;

TEST(SO3, ExpIsRodriguesAsInEigenAngleAxis) {
  std::mt19937 rng(41);
  for (int s = 0; s < 50; ++s) {
    const Eigen::Vector3d axis = gaussian<3>(rng).normalized();
    const double angle = std::uniform_real_distribution<double>(0.0, std::numbers::pi)(rng);
    const Eigen::Matrix3d expected = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    const SO3 r = SO3::exp(angle * axis);
    EXPECT_LE(max_diff(r.matrix(), expected), 1e-15);
    EXPECT_NEAR(r.rotation_angle(), angle, 1e-13);
    const Eigen::Vector3d x = gaussian<3>(rng);
    EXPECT_LE(max_diff(r.act(x), expected * x), 1e-14);
    EXPECT_LE(max_diff(r.rotate(x), expected * x), 1e-14);
    EXPECT_LE(max_diff(r.adjoint(), r.matrix()), 0.0);
    EXPECT_LE(max_diff(r.inverse().matrix(), expected.transpose()), 1e-15);
  }
}

TEST(SO3, CoefficientsAreColumnMajor) {
  const SO3 r = SO3::exp(Eigen::Vector3d(0, 0, std::numbers::pi / 2));  // x → y
  const SO3::Ambient c = r.coeffs();
  EXPECT_NEAR(c(1), 1.0, 1e-15);   // R(1, 0)
  EXPECT_NEAR(c(3), -1.0, 1e-15);  // R(0, 1)
  EXPECT_EQ(SO3::hat(Eigen::Vector3d(1, 2, 3)),
            (SO3::Ambient() << 0, 3, -2, -3, 0, 1, 2, -1, 0).finished());
}

TEST(SO3, LogAtAndNextToHalfTurn) {
  for (const Eigen::Vector3d& dir :
       {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1),
        Eigen::Vector3d(1, 1, 1).normalized(), Eigen::Vector3d(0.3, -0.4, 0.866).normalized()}) {
    // Exactly π: log has norm π and either sign of the axis.
    const SO3 half = SO3::exp(std::numbers::pi * dir);
    const Eigen::Vector3d l = half.log();
    EXPECT_NEAR(l.norm(), std::numbers::pi, 1e-14);
    EXPECT_NEAR(std::abs(l.normalized().dot(dir)), 1.0, 1e-14);
    EXPECT_LE(max_diff(SO3::exp(l).matrix(), half.matrix()), 1e-15);
    EXPECT_TRUE(all_finite(half.log_jacobian()));
    // Next to π: the axis and angle are recovered to round-off.
    for (const double gap : {1e-4, 1e-8, 1e-12}) {
      const Eigen::Vector3d phi = (std::numbers::pi - gap) * dir;
      EXPECT_LE(max_diff(SO3::exp(phi).log(), phi), 1e-14) << gap;
    }
  }
}

TEST(SO3, LogJacobianIsFiniteAtHalfTurn) {
  const SO3 half = SO3::exp(Eigen::Vector3d(0, 0, std::numbers::pi));
  const Eigen::Matrix3d l = half.log_jacobian();
  EXPECT_TRUE(all_finite(l));
  // L(exp φ) S(φ) = 1 at |φ| = π, and the closed form 1 − ½φ^× + (1/π²)φ^×² (cot(π/2) = 0).
  const Eigen::Vector3d phi(0, 0, std::numbers::pi);
  EXPECT_LE(max_diff(l * SO3::exp_jacobian(phi), Eigen::Matrix3d::Identity()), 1e-14);
  const Eigen::Matrix3d k = skew(phi);
  EXPECT_LE(max_diff(l, Eigen::Matrix3d::Identity() - 0.5 * k + k * k / (std::numbers::pi * std::numbers::pi)), 1e-14);
}

TEST(SO3, ProjectGivesTheNearestRotation) {
  std::mt19937 rng(42);
  for (int s = 0; s < 30; ++s) {
    const Eigen::Matrix3d m = Eigen::Matrix3d::Identity() + 0.5 * Eigen::Matrix3d::Random();
    const SO3 p = SO3::project_matrix(m);
    const Eigen::Matrix3d r = p.matrix();
    EXPECT_LE(max_diff(r.transpose() * r, Eigen::Matrix3d::Identity()), 1e-14);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-14);
    // Nearer to m than any of a set of random rotations (and than small perturbations of itself).
    const double d = (m - r).norm();
    for (int k = 0; k < 20; ++k) {
      const SO3 other = SO3::exp(0.3 * gaussian<3>(rng)) * p;
      EXPECT_LE(d, (m - other.matrix()).norm() + 1e-12);
      const SO3 near = SO3::exp(1e-4 * gaussian<3>(rng)) * p;
      EXPECT_LE(d, (m - near.matrix()).norm() + 1e-15);
    }
    SO3::Ambient c;
    Eigen::Map<Eigen::Matrix3d>(c.data()) = m;
    EXPECT_LE(max_diff(SO3::project(c).coeffs(), p.coeffs()), 0.0);
  }
  // A reflection projects to a proper rotation (det fix) and a rotation to itself.
  const SO3 f = SO3::project_matrix(Eigen::Vector3d(1, 1, -1).asDiagonal());
  EXPECT_NEAR(f.matrix().determinant(), 1.0, 1e-15);
  const SO3 r = SO3::exp(Eigen::Vector3d(0.1, 2.0, -0.3));
  EXPECT_LE(max_diff(SO3::project(r.coeffs()).coeffs(), r.coeffs()), 1e-15);
}

TEST(SO3, MultiplicationMatricesAreKroneckerProducts) {
  std::mt19937 rng(43);
  const SO3::Ambient a = gaussian<9>(rng);
  const Eigen::Matrix3d am = Eigen::Map<const Eigen::Matrix3d>(a.data());
  SO3::AmbientMatrix l, r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      l.block<3, 3>(3 * i, 3 * j) = (i == j ? 1.0 : 0.0) * am;                 // 1 ⊗ A
      r.block<3, 3>(3 * i, 3 * j) = am(j, i) * Eigen::Matrix3d::Identity();  // Aᵀ ⊗ 1
    }
  }
  EXPECT_EQ(SO3::left_matrix(a), l);
  EXPECT_EQ(SO3::right_matrix(a), r);
}

TEST(SO3, FromMatrixToleranceAndPrinting) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m(0, 1) = 1e-9;
  EXPECT_NO_THROW((void)SO3::from_matrix(m));
  EXPECT_THROW((void)SO3::from_matrix(m, 1e-10), InvalidArgument);
  std::ostringstream os;
  os << SO3::identity();
  EXPECT_EQ(os.str(), "SO3[[1, 0, 0], [0, 1, 0], [0, 0, 1]]");
}

}  // namespace
}  // namespace ctopt

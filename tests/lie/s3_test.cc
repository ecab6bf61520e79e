// S3-specific tests (the generic per-group property tests live in lie_group_property_test.cc).
#include "ctopt/lie/s3.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "ctopt/core/error.hpp"

namespace ctopt {
namespace {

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

}  // namespace
}  // namespace ctopt

// Every error path of ctopt::lie: the exception type and that the message names the value and
// what was expected.
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

#include "ctopt/core/error.hpp"
#include "ctopt/lie/generic_jacobians.hpp"
#include "ctopt/lie/rn.hpp"
#include "ctopt/lie/s1.hpp"
#include "ctopt/lie/s3.hpp"
#include "ctopt/lie/se3.hpp"
#include "ctopt/lie/so3.hpp"
#include "test_util.hpp"

namespace ctopt {
namespace {

using lie_test::expect_throw_with;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

SO3::Ambient vec3(const Eigen::Matrix3d& m) { return Eigen::Map<const SO3::Ambient>(m.data()); }
SE3::Ambient vec4(const Eigen::Matrix4d& m) { return Eigen::Map<const SE3::Ambient>(m.data()); }

TEST(LieErrors, S3) {
  expect_throw_with<InvalidArgument>([] { (void)S3::from_coeffs(S3::Ambient(0, kNan, 0, 1)); },
                                     {"S3::from_coeffs", "[0, nan, 0, 1]", "non-finite"});
  expect_throw_with<InvalidArgument>([] { (void)S3::from_coeffs(S3::Ambient(0, 0, 0.1, 1)); },
                                     {"[0, 0, 0.1, 1]", "norm 1.004987562112089", "expected 1 within 1e-08"});
  expect_throw_with<InvalidArgument>([] { (void)S3::project(S3::Ambient(kInf, 0, 0, 1)); },
                                     {"S3::project", "[inf, 0, 0, 1]", "non-finite"});
  expect_throw_with<InvalidArgument>([] { (void)S3::project(S3::Ambient::Zero()); },
                                     {"S3::project", "norm 0", "zero quaternion"});
  expect_throw_with<InvalidArgument>([] { (void)S3::exp(Eigen::Vector3d(1, kNan, 0)); },
                                     {"S3::exp", "[1, nan, 0]", "non-finite"});
  const S3 minus_one = S3::from_coeffs(S3::Ambient(0, 0, 0, -1));
  expect_throw_with<DomainError>([&] { (void)minus_one.log(); }, {"S3::log", "[0, 0, 0, -1]", "q = -1"});
  expect_throw_with<DomainError>([&] { (void)minus_one.log_jacobian(); }, {"q = -1"});
  expect_throw_with<DomainError>([&] { (void)series_log_jacobian(minus_one); }, {"q = -1"});
  Eigen::Matrix3d shear = Eigen::Matrix3d::Identity();
  shear(0, 1) = 0.5;
  expect_throw_with<InvalidArgument>([&] { (void)S3::from_rotation_matrix(shear); },
                                     {"S3::from_rotation_matrix", "[[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]",
                                      "not orthogonal", "0.5"});
  expect_throw_with<InvalidArgument>(
      [] { (void)S3::from_rotation_matrix(Eigen::Vector3d(1, 1, -1).asDiagonal()); },
      {"S3::from_rotation_matrix", "determinant -1", "expected +1"});
}

TEST(LieErrors, SO3) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m(2, 2) = kNan;
  expect_throw_with<InvalidArgument>([&] { (void)SO3::from_coeffs(vec3(m)); },
                                     {"SO3::from_coeffs", "nan", "non-finite"});
  m(2, 2) = 1.1;
  expect_throw_with<InvalidArgument>([&] { (void)SO3::from_coeffs(vec3(m)); },
                                     {"SO3::from_coeffs", "[[1, 0, 0], [0, 1, 0], [0, 0, 1.1]]",
                                      "not orthogonal", "max |R^T R - 1| = 0.21", "at most 1e-08"});
  expect_throw_with<InvalidArgument>([&] { (void)SO3::from_matrix(m); }, {"SO3::from_matrix", "1.1"});
  m(2, 2) = -1.0;
  expect_throw_with<InvalidArgument>([&] { (void)SO3::from_matrix(m); },
                                     {"SO3::from_matrix", "[0, 0, -1]", "determinant -1", "reflection"});
  m(2, 2) = kInf;
  expect_throw_with<InvalidArgument>([&] { (void)SO3::project(vec3(m)); }, {"SO3::project", "inf", "non-finite"});
  expect_throw_with<InvalidArgument>([&] { (void)SO3::project_matrix(m); }, {"SO3::project_matrix", "inf"});
  expect_throw_with<InvalidArgument>([] { (void)SO3::project(SO3::Ambient::Zero()); },
                                     {"SO3::project", "norm 0", "zero matrix"});
  expect_throw_with<InvalidArgument>([] { (void)SO3::exp(Eigen::Vector3d(kInf, 0, 0)); },
                                     {"SO3::exp", "[inf, 0, 0]", "non-finite"});
}

TEST(LieErrors, SE3) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(3, 0) = 0.5;
  expect_throw_with<InvalidArgument>([&] { (void)SE3::from_coeffs(vec4(m)); },
                                     {"SE3::from_coeffs", "bottom row [0.5, 0, 0, 1]", "expected [0, 0, 0, 1]"});
  expect_throw_with<InvalidArgument>([&] { (void)SE3::from_matrix(m); }, {"bottom row [0.5, 0, 0, 1]"});
  m(3, 0) = 0.0;
  m(0, 0) = -1.0;
  expect_throw_with<InvalidArgument>([&] { (void)SE3::from_coeffs(vec4(m)); },
                                     {"SE3::from_coeffs (rotation block)", "determinant -1"});
  m(0, 0) = 2.0;
  expect_throw_with<InvalidArgument>([&] { (void)SE3::from_coeffs(vec4(m)); },
                                     {"rotation block", "[[2, 0, 0], [0, 1, 0], [0, 0, 1]]", "not orthogonal"});
  m(0, 3) = kNan;
  expect_throw_with<InvalidArgument>([&] { (void)SE3::from_coeffs(vec4(m)); }, {"SE3::from_coeffs", "nan", "non-finite"});
  expect_throw_with<InvalidArgument>([&] { (void)SE3::project(vec4(m)); }, {"SE3::project", "nan", "non-finite"});
  expect_throw_with<InvalidArgument>([] { (void)SE3::project(SE3::Ambient::Zero()); },
                                     {"SE3::project", "norm 0"});
  expect_throw_with<InvalidArgument>([] { (void)SE3(SO3::identity(), Eigen::Vector3d(0, kInf, 0)); },
                                     {"SE3", "translation [0, inf, 0]", "non-finite"});
  SE3::Tangent xi = SE3::Tangent::Zero();
  xi(1) = kNan;
  expect_throw_with<InvalidArgument>([&] { (void)SE3::exp(xi); }, {"SE3::exp", "[0, nan, 0, 0, 0, 0]"});
  // The series of Eq. (21) far outside the injectivity radius.
  xi << 0, 0, 0, 0, 0, 60.0;
  expect_throw_with<DomainError>([&] { (void)SE3::exp_jacobian(xi); },
                                 {"SE3 series_exp_jacobian", "[0, 0, 0, 0, 0, 60]", "did not converge"});
  xi(5) = 1e3;  // overflows
  expect_throw_with<DomainError>([&] { (void)series_exp_jacobian<SE3>(xi); }, {"1000", "did not converge"});
}

TEST(LieErrors, Rn) {
  expect_throw_with<InvalidArgument>([] { (void)R2::from_coeffs(R2::Ambient(1, 2, 2)); },
                                     {"R2::from_coeffs", "[1, 2, 2]", "scalar (last) coordinate 2", "expected 1"});
  expect_throw_with<InvalidArgument>([] { (void)R2::from_coeffs(R2::Ambient(kNan, 2, 1)); },
                                     {"R2::from_coeffs", "[nan, 2, 1]", "non-finite"});
  expect_throw_with<InvalidArgument>([] { (void)R2::project(R2::Ambient(0, kInf, 1)); },
                                     {"R2::project", "[0, inf, 1]"});
  expect_throw_with<InvalidArgument>([] { (void)R1::exp(R1::Tangent(kNan)); }, {"R1::exp", "[nan]"});
}

TEST(LieErrors, S1) {
  expect_throw_with<InvalidArgument>([] { (void)S1::from_coeffs(S1::Ambient(0, 2)); },
                                     {"S1::from_coeffs", "[0, 2]", "modulus 2", "expected 1"});
  expect_throw_with<InvalidArgument>([] { (void)S1::from_coeffs(S1::Ambient(kNan, 1)); },
                                     {"S1::from_coeffs", "[nan, 1]", "non-finite"});
  expect_throw_with<InvalidArgument>([] { (void)S1::project(S1::Ambient(0, 0)); }, {"S1::project", "modulus 0"});
  expect_throw_with<InvalidArgument>([] { (void)S1::project(S1::Ambient(kInf, 0)); }, {"S1::project", "[inf, 0]"});
  expect_throw_with<InvalidArgument>([] { (void)S1::exp(S1::Tangent(kInf)); }, {"S1::exp", "angle inf"});
}

}  // namespace
}  // namespace ctopt

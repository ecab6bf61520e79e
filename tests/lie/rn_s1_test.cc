// Tests specific to the abelian groups Rn<N> and S1 (generic properties: lie_group_property.hpp).
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "ctopt/lie/rn.hpp"
#include "ctopt/lie/s1.hpp"
#include "test_util.hpp"

namespace ctopt {
namespace {

using lie_test::gaussian;
using lie_test::max_diff;

TEST(Rn, GroupOperationIsVectorAddition) {
  std::mt19937 rng(61);
  for (int s = 0; s < 20; ++s) {
    const Eigen::Vector3d x = gaussian<3>(rng), y = gaussian<3>(rng);
    const R3 a(x), b(y);
    EXPECT_LE(max_diff((a * b).translation(), x + y), 0.0);
    EXPECT_LE(max_diff(a.inverse().translation(), -x), 0.0);
    EXPECT_LE(max_diff(a.between(b).translation(), y - x), 0.0);
    EXPECT_LE(max_diff(a.log(), x), 0.0);
    EXPECT_LE(max_diff(R3::exp(x).coeffs(), a.coeffs()), 0.0);
    EXPECT_LE(max_diff(a.act(y), x + y), 0.0);
    EXPECT_EQ(a.coeffs()(3), 1.0);  // scalar last
  }
}

TEST(Rn, AlgebraProductIsTheDefinition) {
  // (a, x)(b, y) = (ab, ay + bx) with coordinates [x; a].
  const R2::Ambient p(1.0, 2.0, 3.0), q(-1.0, 0.5, 2.0);
  const R2::Ambient expected(3.0 * -1.0 + 2.0 * 1.0, 3.0 * 0.5 + 2.0 * 2.0, 6.0);
  EXPECT_LE(max_diff(R2::algebra_product(p, q), expected), 0.0);
  EXPECT_LE(max_diff(R2::left_matrix(p) * q, expected), 0.0);
  EXPECT_LE(max_diff(R2::right_matrix(q) * p, expected), 0.0);
}

TEST(Rn, ProjectResetsTheScalarAndPrints) {
  const R1 x = R1::project(R1::Ambient(2.5, 0.7));
  EXPECT_EQ(x.translation()(0), 2.5);
  EXPECT_EQ(x.coeffs()(1), 1.0);
  std::ostringstream os;
  os << R3(Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(os.str(), "R3[1, 2, 3, 1]");
  EXPECT_EQ(R1::kName, "R1");
  EXPECT_EQ(Rn<16>::kName, "R16");
  EXPECT_EQ(std::string(Rn<123>::kName.data()), "R123");  // null-terminated
}

TEST(S1, ExpIsRotationByTheAngle) {
  for (const double a : {0.0, 0.3, -2.0, 3.0}) {
    const S1 z = S1::from_angle(a);
    EXPECT_NEAR(z.angle(), a, 1e-15);
    EXPECT_NEAR(z.coeffs()(0), std::sin(a), 1e-16);  // imaginary part first
    EXPECT_NEAR(z.coeffs()(1), std::cos(a), 1e-16);
    const Eigen::Vector2d p(1.0, 0.0);
    EXPECT_LE(max_diff(z.act(p), Eigen::Vector2d(std::cos(a), std::sin(a))), 1e-15);
    EXPECT_LE(max_diff(z.rotate(p), z.act(p)), 0.0);
  }
  EXPECT_NEAR((S1::from_angle(2.0) * S1::from_angle(-0.5)).angle(), 1.5, 1e-15);
  // Angles wrap into (−π, π]; log(−1) = π is defined.
  EXPECT_NEAR(S1::from_angle(2.0 * std::numbers::pi + 0.25).angle(), 0.25, 1e-14);
  EXPECT_EQ(S1::from_coeffs(S1::Ambient(0.0, -1.0)).log()(0), std::numbers::pi);
  EXPECT_EQ(S1::from_coeffs(S1::Ambient(-0.0, -1.0)).log()(0), std::numbers::pi);
}

TEST(S1, ComplexProductAndPrinting) {
  // (x1 + i y1)(x2 + i y2) with coordinates [y; x].
  const S1::Ambient a(2.0, 1.0), b(-1.0, 3.0);  // 1 + 2i and 3 − i
  EXPECT_LE(max_diff(S1::algebra_product(a, b), S1::Ambient(5.0, 5.0)), 0.0);  // 5 + 5i
  std::ostringstream os;
  os << S1::identity();
  EXPECT_EQ(os.str(), "S1[0, 1]");
  EXPECT_LE(max_diff(S1::project(S1::Ambient(3.0, 4.0)).coeffs(), S1::Ambient(0.6, 0.8)), 1e-16);
}

}  // namespace
}  // namespace ctopt

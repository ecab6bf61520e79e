// ctopt/attitude/weights.hpp: the isotropic square-root information and its argument checks.
#include "ctopt/attitude/weights.hpp"

#include <limits>

#include <gtest/gtest.h>

#include "common/expect_error.hpp"

namespace ctopt::attitude {
namespace {

TEST(IsotropicSqrtInformation, IsTheInverseSigmaTimesTheIdentity) {
  for (const int n : {1, 3, 6}) {
    const Eigen::MatrixXd s = isotropic_sqrt_information(n, 0.25);
    ASSERT_EQ(s.rows(), n);
    ASSERT_EQ(s.cols(), n);
    EXPECT_EQ(s, Eigen::MatrixXd::Identity(n, n) * 4.0);
    // Sᵀ S is the information σ⁻² 1.
    EXPECT_TRUE((s.transpose() * s).isApprox(Eigen::MatrixXd::Identity(n, n) * 16.0));
  }
}

TEST(IsotropicSqrtInformation, RejectsSigmasThatAreNotFinitePositiveAndEmptyDimensions) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  test_support::expect_invalid([] { isotropic_sqrt_information(3, 0.0); },
                               "isotropic_sqrt_information: sigma 0, expected a finite value > 0");
  test_support::expect_invalid([] { isotropic_sqrt_information(3, -1.0); }, "sigma -1, expected a finite value > 0");
  test_support::expect_invalid([&] { isotropic_sqrt_information(3, inf); }, "sigma inf, expected a finite value > 0");
  test_support::expect_invalid([&] { isotropic_sqrt_information(3, nan); }, "sigma nan, expected a finite value > 0");
  test_support::expect_invalid([] { isotropic_sqrt_information(0, 1.0); },
                               "isotropic_sqrt_information: dimension 0, expected >= 1");
}

}  // namespace
}  // namespace ctopt::attitude

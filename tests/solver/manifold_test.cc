// Tests of the parameter manifolds (ctopt/solver/manifold.hpp, lie_group_manifold.hpp): the
// Euclidean update and the left-chart update of a Lie group (Algorithm 1, line 7) with re-projection.
#include <Eigen/Core>
#include <gtest/gtest.h>

#include "ctopt/lie/s3.hpp"
#include "ctopt/solver/lie_group_manifold.hpp"
#include "ctopt/solver/manifold.hpp"

namespace ctopt {
namespace {

TEST(Manifold, EuclideanAndS3LeftUpdate) {
  const EuclideanManifold e(2);
  double x[2] = {1, 2}, d[2] = {0.5, -1}, out[2];
  e.plus(x, d, out);
  EXPECT_EQ(out[0], 1.5);
  EXPECT_EQ(out[1], 1.0);

  const LieGroupManifold<S3> m;
  EXPECT_EQ(m.ambient_size(), 4);
  EXPECT_EQ(m.tangent_size(), 3);
  const S3 q = S3::exp(Eigen::Vector3d(0.3, -0.1, 0.7));
  const Eigen::Vector3d phi(0.01, 0.2, -0.05);
  S3::Ambient qa = q.coeffs();
  m.plus(qa.data(), phi.data(), qa.data());  // aliasing allowed
  const S3 expected = S3::exp(phi) * q;      // left chart, Algorithm 1 line 7
  EXPECT_NEAR((qa - expected.coeffs()).norm(), 0.0, 1e-15);
  EXPECT_NEAR(qa.norm(), 1.0, 1e-15);
  // Re-projection removes drift of the stored element.
  S3::Ambient drifted = q.coeffs() * (1.0 + 1e-6);
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  m.plus(drifted.data(), zero.data(), drifted.data());
  EXPECT_NEAR(drifted.norm(), 1.0, 1e-15);
}

}  // namespace
}  // namespace ctopt

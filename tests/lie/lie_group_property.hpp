// The ONE property-test template run over every Lie group of ctopt (gtest type-parameterized
// tests). Each group is instantiated in its own translation unit (property_<group>_test.cc) so the
// instantiations compile in parallel.
//
// What is checked for each group G, over random elements and tangent vectors (fixed seeds):
//  * group axioms: associativity, identity, inverse, between;
//  * exp∘log = id everywhere, log∘exp = id inside the injectivity radius;
//  * S(φ) L(exp φ) = 1; S and L equal central finite differences in the LEFT chart
//    (S: δ ↦ log(exp(v + δ) exp(v)⁻¹), L: δ ↦ log(exp(δ) g)) and the series of Eq. (21);
//  * C(g): g exp(φ) g⁻¹ = exp(C φ), C = W g^L (g⁻¹)^R V (Eq. 23), also by finite differences;
//  * Eq. (28): a^L b = b^R a = coeffs(ab) for arbitrary algebra elements, and a^L, a^R equal the
//    matrices generated from algebra_product;
//  * V, W (Eq. 30): W V = 1, V v = hat v = d/dt exp(t v) at 0, ad_v w = W(hat v hat w − hat w hat v);
//  * near-zero angles (1e-9, 1e-6, 1e-4, 1e-2) and near-limit angles (limit − 1e-3, limit − 1e-6):
//    accuracy of exp/log and Jacobians, no NaN.
#pragma once

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "ctopt/lie/generic_jacobians.hpp"
#include "ctopt/lie/lie_group.hpp"
#include "ctopt/lie/rn.hpp"
#include "ctopt/lie/s1.hpp"
#include "ctopt/lie/s3.hpp"
#include "ctopt/lie/se3.hpp"
#include "ctopt/lie/so3.hpp"

namespace ctopt::lie_test {

constexpr double kPi = std::numbers::pi;

/// Per-group test knowledge: which part of a tangent vector is an "angle", where the injectivity
/// limit of log∘exp lies, and how to draw random tangent vectors.
///   kLimit       log(exp v) = v for angle(v) < kLimit (infinity: everywhere)
///   kRandomAngle random tangent vectors have angle ≤ kRandomAngle
///   angle(v)     the norm of the rotational part (the whole vector for Rn)
///   with_angle(v, a) v with its rotational part rescaled to norm a (translational part kept)
template <class G>
struct GroupTraits;

/// Unit direction (a random rotational part of norm 1).
template <int D>
Eigen::Matrix<double, D, 1> random_direction(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Matrix<double, D, 1> v;
  for (int i = 0; i < D; ++i) v(i) = n(rng);
  return v / v.norm();
}

template <>
struct GroupTraits<S3> {
  static constexpr double kLimit = kPi;  // |φ| < π (rotation angle < 2π); log undefined at q = −1
  static constexpr double kRandomAngle = 3.0;
  static double angle(const S3::Tangent& v) { return v.norm(); }
  static S3::Tangent with_angle(const S3::Tangent& v, double a) { return a * v / v.norm(); }
  static S3::Tangent random_tangent(std::mt19937& rng, double max_angle) {
    std::uniform_real_distribution<double> u(0.0, max_angle);
    return u(rng) * random_direction<3>(rng);
  }
};

template <>
struct GroupTraits<SO3> {
  static constexpr double kLimit = kPi;  // rotation angle < π
  static constexpr double kRandomAngle = 3.1;
  static double angle(const SO3::Tangent& v) { return v.norm(); }
  static SO3::Tangent with_angle(const SO3::Tangent& v, double a) { return a * v / v.norm(); }
  static SO3::Tangent random_tangent(std::mt19937& rng, double max_angle) {
    std::uniform_real_distribution<double> u(0.0, max_angle);
    return u(rng) * random_direction<3>(rng);
  }
};

template <>
struct GroupTraits<SE3> {
  static constexpr double kLimit = kPi;  // rotation angle < π
  static constexpr double kRandomAngle = 3.1;
  static double angle(const SE3::Tangent& v) { return v.tail<3>().norm(); }
  static SE3::Tangent with_angle(const SE3::Tangent& v, double a) {
    SE3::Tangent w = v;
    w.tail<3>() *= a / v.tail<3>().norm();
    return w;
  }
  static SE3::Tangent random_tangent(std::mt19937& rng, double max_angle) {
    std::uniform_real_distribution<double> u(0.0, max_angle), t(-2.0, 2.0);
    SE3::Tangent v;
    v.head<3>() = Eigen::Vector3d(t(rng), t(rng), t(rng));
    v.tail<3>() = u(rng) * random_direction<3>(rng);
    return v;
  }
};

template <>
struct GroupTraits<S1> {
  static constexpr double kLimit = kPi;  // |φ| < π
  static constexpr double kRandomAngle = 3.1;
  static double angle(const S1::Tangent& v) { return std::abs(v(0)); }
  static S1::Tangent with_angle(const S1::Tangent& v, double a) {
    return S1::Tangent(v(0) < 0 ? -a : a);
  }
  static S1::Tangent random_tangent(std::mt19937& rng, double max_angle) {
    std::uniform_real_distribution<double> u(-max_angle, max_angle);
    return S1::Tangent(u(rng));
  }
};

template <int N>
struct GroupTraits<Rn<N>> {
  using Tangent = typename Rn<N>::Tangent;
  static constexpr double kLimit = std::numeric_limits<double>::infinity();
  static constexpr double kRandomAngle = 5.0;
  static double angle(const Tangent& v) { return v.norm(); }
  static Tangent with_angle(const Tangent& v, double a) { return a * v / v.norm(); }
  static Tangent random_tangent(std::mt19937& rng, double max_angle) {
    std::uniform_real_distribution<double> u(0.0, max_angle);
    return u(rng) * random_direction<N>(rng);
  }
};

/// max |a − b| over all coefficients.
template <class A, class B>
double max_abs_diff(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

template <class G>
class LieGroupProperty : public ::testing::Test {
 protected:
  using Traits = GroupTraits<G>;
  using Tangent = typename G::Tangent;
  using Ambient = typename G::Ambient;
  using TangentMatrix = typename G::TangentMatrix;
  static constexpr int kSamples = 40;

  std::mt19937 rng_{20260214u};

  Tangent random_tangent(double max_angle) { return Traits::random_tangent(rng_, max_angle); }
  Tangent random_tangent() { return random_tangent(Traits::kRandomAngle); }
  G random_element() { return G::exp(random_tangent()); }
  Ambient random_ambient() {
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    Ambient a;
    for (int i = 0; i < G::kAmbientDim; ++i) a(i) = u(rng_);
    return a;
  }

  /// Central differences of f: R^kDof → R^kDof at 0 (step h).
  template <class F>
  static TangentMatrix central_difference(F&& f, double h = 1e-6) {
    TangentMatrix j;
    for (int i = 0; i < G::kDof; ++i) {
      const Tangent e = Tangent::Unit(i) * h;
      j.col(i) = (f(e) - f(-e)) / (2.0 * h);
    }
    return j;
  }
};

TYPED_TEST_SUITE_P(LieGroupProperty);

TYPED_TEST_P(LieGroupProperty, SatisfiesTheLieGroupConcept) {
  static_assert(LieGroup<TypeParam>);
  EXPECT_EQ(TypeParam::V().rows(), TypeParam::kAmbientDim);
  EXPECT_EQ(TypeParam::V().cols(), TypeParam::kDof);
  EXPECT_FALSE(TypeParam::kName.empty());
}

TYPED_TEST_P(LieGroupProperty, GroupAxioms) {
  using G = TypeParam;
  const G e = G::identity();
  EXPECT_EQ(max_abs_diff(e.coeffs(), G::algebra_identity()), 0.0);
  EXPECT_EQ(max_abs_diff(G::exp(TestFixture::Tangent::Zero()).coeffs(), e.coeffs()), 0.0);
  for (int s = 0; s < this->kSamples; ++s) {
    const G a = this->random_element(), b = this->random_element(), c = this->random_element();
    EXPECT_LE(max_abs_diff(((a * b) * c).coeffs(), (a * (b * c)).coeffs()), 1e-13);
    EXPECT_LE(max_abs_diff((a * e).coeffs(), a.coeffs()), 1e-15);
    EXPECT_LE(max_abs_diff((e * a).coeffs(), a.coeffs()), 1e-15);
    EXPECT_LE(max_abs_diff((a * a.inverse()).coeffs(), e.coeffs()), 1e-14);
    EXPECT_LE(max_abs_diff((a.inverse() * a).coeffs(), e.coeffs()), 1e-14);
    EXPECT_LE(max_abs_diff(a.between(b).coeffs(), (a.inverse() * b).coeffs()), 1e-15);
    EXPECT_LE(max_abs_diff((a * b).coeffs(), G::algebra_product(a.coeffs(), b.coeffs())), 1e-14);
    // The inverse in A: a a⁻¹ = 1 as algebra elements.
    EXPECT_LE(max_abs_diff(G::algebra_product(a.coeffs(), a.inverse().coeffs()),
                           G::algebra_identity()),
              1e-14);
    // Elements built by the group are accepted by the checked constructor.
    EXPECT_LE(max_abs_diff(G::from_coeffs((a * b).coeffs()).coeffs(), (a * b).coeffs()), 0.0);
    EXPECT_LE(max_abs_diff(G::project(a.coeffs()).coeffs(), a.coeffs()), 1e-14);
  }
}

TYPED_TEST_P(LieGroupProperty, ExpOfLogIsIdentity) {
  using G = TypeParam;
  for (int s = 0; s < this->kSamples; ++s) {
    const G g = this->random_element() * this->random_element();
    EXPECT_LE(max_abs_diff(G::exp(g.log()).coeffs(), g.coeffs()), 1e-14) << g;
  }
}

TYPED_TEST_P(LieGroupProperty, LogOfExpIsIdentityInsideTheInjectivityRadius) {
  using G = TypeParam;
  for (int s = 0; s < this->kSamples; ++s) {
    const typename G::Tangent v = this->random_tangent();
    EXPECT_LE(max_abs_diff(G::exp(v).log(), v), 1e-13) << v.transpose();
  }
}

TYPED_TEST_P(LieGroupProperty, ExpJacobianTimesLogJacobianIsIdentity) {
  using G = TypeParam;
  using M = typename TestFixture::TangentMatrix;
  for (int s = 0; s < this->kSamples; ++s) {
    const typename G::Tangent v = this->random_tangent();
    const M l = G::exp(v).log_jacobian();
    const double scale = 1.0 + l.cwiseAbs().maxCoeff();
    EXPECT_LE(max_abs_diff(G::exp_jacobian(v) * l, M::Identity()), 1e-13 * scale) << v.transpose();
  }
}

TYPED_TEST_P(LieGroupProperty, ExpJacobianMatchesFiniteDifferencesInTheLeftChart) {
  using G = TypeParam;
  using T = typename G::Tangent;
  for (int s = 0; s < this->kSamples; ++s) {
    const T v = this->random_tangent(0.95 * std::min(TestFixture::Traits::kLimit, 3.0));
    const G inv = G::exp(v).inverse();
    // Φ⁻¹_{exp v} ∘ exp: δ ↦ log(exp(v + δ) exp(v)⁻¹).
    const auto fd = TestFixture::central_difference([&](const T& d) { return (G::exp(v + d) * inv).log(); });
    const auto s_v = G::exp_jacobian(v);
    EXPECT_LE(max_abs_diff(s_v, fd), 2e-8 * (1.0 + s_v.cwiseAbs().maxCoeff())) << v.transpose();
  }
}

TYPED_TEST_P(LieGroupProperty, LogJacobianMatchesFiniteDifferencesInTheLeftChart) {
  using G = TypeParam;
  using T = typename G::Tangent;
  for (int s = 0; s < this->kSamples; ++s) {
    const G g = G::exp(this->random_tangent(0.95 * std::min(TestFixture::Traits::kLimit, 3.0)));
    // log ∘ Φ_g: δ ↦ log(exp(δ) g).
    const auto fd = TestFixture::central_difference([&](const T& d) { return (G::exp(d) * g).log(); });
    const auto l = g.log_jacobian();
    EXPECT_LE(max_abs_diff(l, fd), 2e-8 * (1.0 + l.cwiseAbs().maxCoeff())) << g;
  }
}

TYPED_TEST_P(LieGroupProperty, JacobiansMatchTheSeriesOfEq21) {
  using G = TypeParam;
  for (int s = 0; s < this->kSamples; ++s) {
    const typename G::Tangent v = this->random_tangent();
    const auto s_v = G::exp_jacobian(v);
    EXPECT_LE(max_abs_diff(s_v, series_exp_jacobian<G>(v)), 1e-13 * (1.0 + s_v.cwiseAbs().maxCoeff()))
        << v.transpose();
    const G g = G::exp(v);
    const auto l = g.log_jacobian();
    EXPECT_LE(max_abs_diff(l, series_log_jacobian<G>(g)), 1e-12 * (1.0 + l.cwiseAbs().maxCoeff()))
        << g;
  }
}

TYPED_TEST_P(LieGroupProperty, AdjointConjugatesExpAndIsEq23) {
  using G = TypeParam;
  using T = typename G::Tangent;
  for (int s = 0; s < this->kSamples; ++s) {
    const G g = this->random_element();
    const T phi = this->random_tangent(1.0);
    const auto c = g.adjoint();
    // g exp(φ) g⁻¹ = exp(C φ) for finite φ.
    EXPECT_LE(max_abs_diff((g * G::exp(phi) * g.inverse()).coeffs(), G::exp(c * phi).coeffs()), 1e-13)
        << g;
    // C = W g^L (g⁻¹)^R V (Eq. 23).
    EXPECT_LE(max_abs_diff(c, ambient_adjoint<G>(g)), 1e-13) << g;
    EXPECT_LE(max_abs_diff(c, conjugation_adjoint<G>(g)), 1e-13) << g;
    // C is the Jacobian of φ ↦ log(g exp(φ) g⁻¹) at 0.
    const G g_inv = g.inverse();
    const auto fd = TestFixture::central_difference([&](const T& d) { return (g * G::exp(d) * g_inv).log(); });
    EXPECT_LE(max_abs_diff(c, fd), 2e-8 * (1.0 + c.cwiseAbs().maxCoeff())) << g;
  }
}

TYPED_TEST_P(LieGroupProperty, MultiplicationMatricesOfEq28) {
  using G = TypeParam;
  for (int s = 0; s < this->kSamples; ++s) {
    const typename G::Ambient a = this->random_ambient(), b = this->random_ambient();
    const typename G::Ambient ab = G::algebra_product(a, b);
    EXPECT_LE(max_abs_diff(G::left_matrix(a) * b, ab), 1e-14);
    EXPECT_LE(max_abs_diff(G::right_matrix(b) * a, ab), 1e-14);
    EXPECT_LE(max_abs_diff(G::left_matrix(a), algebra_left_matrix<G>(a)), 1e-15);
    EXPECT_LE(max_abs_diff(G::right_matrix(b), algebra_right_matrix<G>(b)), 1e-15);
    // Associativity of A itself (Assumption 1).
    const typename G::Ambient c = this->random_ambient();
    EXPECT_LE(max_abs_diff(G::algebra_product(ab, c), G::algebra_product(a, G::algebra_product(b, c))),
              1e-13);
    EXPECT_LE(max_abs_diff(G::algebra_product(G::algebra_identity(), a), a), 0.0);
    EXPECT_LE(max_abs_diff(G::algebra_product(a, G::algebra_identity()), a), 0.0);
  }
}

TYPED_TEST_P(LieGroupProperty, VAndWOfEq30AndTheLieBracket) {
  using G = TypeParam;
  using T = typename G::Tangent;
  using M = typename TestFixture::TangentMatrix;
  EXPECT_LE(max_abs_diff(G::W() * G::V(), M::Identity()), 1e-15);
  for (int s = 0; s < this->kSamples; ++s) {
    const T v = this->random_tangent(), w = this->random_tangent();
    EXPECT_LE(max_abs_diff(G::hat(v), G::V() * v), 1e-15);
    EXPECT_LE(max_abs_diff(G::W() * G::hat(v), v), 1e-15);
    // V is the Jacobian of exp at 0 (Eq. 19): d/dt coeffs(exp(t v)) at t = 0.
    const double h = 1e-6;
    const typename G::Ambient dexp = (G::exp(h * v).coeffs() - G::exp(-h * v).coeffs()) / (2 * h);
    EXPECT_LE(max_abs_diff(dexp, G::V() * v), 1e-9 * (1.0 + v.norm() * v.norm()));
    // ad_v w = [v, w] = W(v w − w v) in A.
    const typename G::Ambient bracket =
        G::algebra_product(G::hat(v), G::hat(w)) - G::algebra_product(G::hat(w), G::hat(v));
    EXPECT_LE(max_abs_diff(G::ad(v) * w, G::W() * bracket), 1e-14 * (1.0 + v.norm() * w.norm()));
    // The bracket stays in the Lie algebra: V W bracket = bracket.
    EXPECT_LE(max_abs_diff(G::V() * (G::W() * bracket), bracket), 1e-14 * (1.0 + v.norm() * w.norm()));
  }
}

TYPED_TEST_P(LieGroupProperty, AccurateAtNearZeroAngles) {
  using G = TypeParam;
  using T = typename G::Tangent;
  using M = typename TestFixture::TangentMatrix;
  for (const double angle : {0.0, 1e-12, 1e-9, 1e-6, 1e-4, 1e-2, 0.5}) {
    for (int s = 0; s < 10; ++s) {
      const T v = angle == 0.0 ? T(T::Zero()) : TestFixture::Traits::with_angle(this->random_tangent(), angle);
      const G g = G::exp(v);
      const T back = g.log();
      EXPECT_TRUE(all_finite(back) && all_finite(g.coeffs())) << angle;
      EXPECT_LE(max_abs_diff(back, v), 1e-15 * (1.0 + v.norm())) << "angle " << angle;
      const M s_v = G::exp_jacobian(v);
      const M l = g.log_jacobian();
      EXPECT_TRUE(all_finite(s_v) && all_finite(l)) << angle;
      EXPECT_LE(max_abs_diff(s_v, series_exp_jacobian<G>(v)), 1e-15 * (1.0 + v.norm())) << angle;
      EXPECT_LE(max_abs_diff(l, series_log_jacobian<G>(g)), 2e-15 * (1.0 + v.norm())) << angle;
      EXPECT_LE(max_abs_diff(s_v * l, M::Identity()), 1e-15 * (1.0 + v.norm())) << angle;
      // First-order behaviour: coeffs(exp v) = 1 + V v + O(|v|²).
      const double dev = max_abs_diff(g.coeffs(), G::algebra_identity() + G::V() * v);
      EXPECT_LE(dev, v.squaredNorm() + 1e-16) << angle;
    }
  }
}

TYPED_TEST_P(LieGroupProperty, AccurateNearTheInjectivityLimit) {
  using G = TypeParam;
  using T = typename G::Tangent;
  using M = typename TestFixture::TangentMatrix;
  constexpr double limit = TestFixture::Traits::kLimit;
  // For groups without a limit (Rn) use large vectors instead.
  const std::vector<double> angles = std::isinf(limit)
                                         ? std::vector<double>{1e3, 1e6}
                                         : std::vector<double>{limit - 1e-3, limit - 1e-6};
  for (const double angle : angles) {
    for (int s = 0; s < 10; ++s) {
      const T v = TestFixture::Traits::with_angle(this->random_tangent(), angle);
      const G g = G::exp(v);
      const T back = g.log();
      ASSERT_TRUE(all_finite(back)) << angle;
      // log is well conditioned in these charts: the error stays at round-off of the input.
      EXPECT_LE(max_abs_diff(back, v), 1e-12 * (1.0 + v.norm())) << "angle " << angle << " v " << v.transpose();
      EXPECT_LE(max_abs_diff(G::exp(back).coeffs(), g.coeffs()), 1e-12 * (1.0 + v.norm())) << angle;
      const M s_v = G::exp_jacobian(v);
      const M l = g.log_jacobian();
      ASSERT_TRUE(all_finite(s_v) && all_finite(l)) << angle;
      const double scale = (1.0 + l.cwiseAbs().maxCoeff()) * (1.0 + s_v.cwiseAbs().maxCoeff());
      EXPECT_LE(max_abs_diff(s_v * l, M::Identity()), 1e-14 * scale) << angle;
      EXPECT_LE(max_abs_diff(s_v, series_exp_jacobian<G>(v)), 1e-13 * (1.0 + s_v.cwiseAbs().maxCoeff()))
          << angle;
      // The series inverts a nearly singular S (|S⁻¹| ~ 1/(limit − angle) for S3), so it is only
      // accurate to about |L|² × round-off of S; the closed forms are checked by S·L = 1 above.
      const double l_max = 1.0 + l.cwiseAbs().maxCoeff();
      EXPECT_LE(max_abs_diff(l, series_log_jacobian<G>(g)), 1e-14 * l_max * l_max) << angle;
    }
  }
}

REGISTER_TYPED_TEST_SUITE_P(LieGroupProperty, SatisfiesTheLieGroupConcept, GroupAxioms,
                            ExpOfLogIsIdentity, LogOfExpIsIdentityInsideTheInjectivityRadius,
                            ExpJacobianTimesLogJacobianIsIdentity,
                            ExpJacobianMatchesFiniteDifferencesInTheLeftChart,
                            LogJacobianMatchesFiniteDifferencesInTheLeftChart,
                            JacobiansMatchTheSeriesOfEq21, AdjointConjugatesExpAndIsEq23,
                            MultiplicationMatricesOfEq28, VAndWOfEq30AndTheLieBracket,
                            AccurateAtNearZeroAngles, AccurateNearTheInjectivityLimit);

}  // namespace ctopt::lie_test

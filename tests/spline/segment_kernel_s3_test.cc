// SegmentKernel<S3, O> for every order 2 … 16 (properties in segment_kernel_property.hpp), the S3
// angular rates it gives (ω_b = −2 w, Eq. 36; α_b = −2 ẇ, Eq. 37) against LieSpline, and every error path.
#include <cmath>

#include "ctopt/core/error.hpp"
#include "common/expect_error.hpp"
#include "segment_kernel_property.hpp"

namespace ctopt::test {
namespace {

using ::ctopt::test_support::expect_throw_with;

template <class Case>
class SegmentKernelS3 : public ::testing::Test {};

using S3Cases = ::testing::Types<SplineCase<S3, 2>, SplineCase<S3, 3>, SplineCase<S3, 4>, SplineCase<S3, 5>,
                                 SplineCase<S3, 6>, SplineCase<S3, 7>, SplineCase<S3, 8>, SplineCase<S3, 9>,
                                 SplineCase<S3, 10>, SplineCase<S3, 11>, SplineCase<S3, 12>, SplineCase<S3, 13>,
                                 SplineCase<S3, 14>, SplineCase<S3, 15>, SplineCase<S3, 16>>;
TYPED_TEST_SUITE(SegmentKernelS3, S3Cases);

TYPED_TEST(SegmentKernelS3, MatchesLieSplineAndFiniteDifferences) {
  check_segment_kernel<S3, TypeParam::O>(4000 + TypeParam::O);
}

TYPED_TEST(SegmentKernelS3, AngularRatesMatchLieSpline) {
  constexpr int O = TypeParam::O;
  std::mt19937 rng(4100 + O);
  const LieSpline<S3, O> spline = random_spline<S3, O>(rng);
  for (double t : random_times(rng, spline.knots(), 3)) {
    const auto k = kernel_at(spline, t, SegmentLevel::kRateDerivative, false);
    EXPECT_TRUE(near_rel(Eigen::Vector3d(-2.0 * k.kernel.rate()), spline.angular_velocity_body(t), 1e-12));
    EXPECT_TRUE(near_rel(Eigen::Vector3d(-2.0 * k.kernel.rate_derivative()), spline.angular_acceleration_body(t),
                         1e-11));
  }
}

TYPED_TEST(SegmentKernelS3, TheBasisColumnsALevelNeedsGiveTheSameBits) {
  // A spline leaf keeps only the basis columns 0 … level: compute() from them must give exactly
  // what the full four-column basis gives (values, rates and the backward pass; the leaves' tests
  // cover the cached increments); fewer columns than the level needs is an error naming both.
  constexpr int O = TypeParam::O;
  std::mt19937 rng(4300 + O);
  const LieSpline<S3, O> spline = random_spline<S3, O>(rng);
  const double t = random_times(rng, spline.knots(), 1).front();
  auto full = kernel_at(spline, t, SegmentLevel::kRateDerivative, true);
  SegmentKernel<S3, O> value, rate, rate_derivative;
  value.compute(full.vertices, Eigen::Matrix<double, O, 1>(full.basis.beta.template leftCols<1>()), SegmentLevel::kValue,
                true);
  rate.compute(full.vertices, Eigen::Matrix<double, O, 2>(full.basis.beta.template leftCols<2>()), SegmentLevel::kRate,
               true);
  rate_derivative.compute(full.vertices, Eigen::Matrix<double, O, 3>(full.basis.beta.template leftCols<3>()),
                          SegmentLevel::kRateDerivative, true);
  EXPECT_EQ(value.value().coeffs(), full.kernel.value().coeffs());
  EXPECT_EQ(rate.rate(), full.kernel.rate());
  EXPECT_EQ(rate_derivative.rate_derivative(), full.kernel.rate_derivative());
  SegmentSeeds<3, 3> seeds;
  seeds.value.setIdentity();
  seeds.rate.setIdentity();
  seeds.rate_derivative.setIdentity();
  std::array<Eigen::Matrix3d, O> expected, got;
  full.kernel.backward(seeds, expected);
  rate_derivative.backward(seeds, got);
  for (int j = 0; j < O; ++j) EXPECT_EQ(got[static_cast<std::size_t>(j)], expected[static_cast<std::size_t>(j)]) << j;
  expect_throw_with<InvalidArgument>(
      [&] {
        rate.compute(full.vertices, Eigen::Matrix<double, O, 2>(full.basis.beta.template leftCols<2>()),
                     SegmentLevel::kRateDerivative, false);
      },
      "SegmentKernel::compute: level 2 needs basis derivatives 0..2, expected a basis of at least 3 columns (got 2)");
}

TEST(SegmentKernel, ErrorsNameTheProblem) {
  std::mt19937 rng(4200);
  const LieSpline<S3, 4> spline = random_spline<S3, 4>(rng);
  const double t = 0.5 * (spline.t_min() + spline.t_max());
  auto k = kernel_at(spline, t, SegmentLevel::kRate, false);
  expect_throw_with<InvalidArgument>([&] { k.kernel.rate_derivative(); },
                                     "SegmentKernel::rate_derivative: computed to level 1, expected level >= 2");
  expect_throw_with<InvalidArgument>([&] { k.kernel.rate_second_derivative(); },
                                     "computed to level 1, expected level >= 3");
  expect_throw_with<InvalidArgument>([&] { k.kernel.derivative(2); },
                                     "SegmentKernel::derivative: derivative order 2 is not available, expected 0..1");
  expect_throw_with<InvalidArgument>([&] { k.kernel.derivative(-1); }, "derivative order -1 is not available");
  SegmentSeeds<3, 3> seeds;
  seeds.value.setIdentity();
  std::array<Eigen::Matrix3d, 4> out;
  expect_throw_with<InvalidArgument>([&] { k.kernel.backward(seeds, out); },
                                     "SegmentKernel::backward: compute() was run without Jacobians");
  k.kernel.compute(k.vertices, k.basis.beta, SegmentLevel::kRate, true);
  EXPECT_NO_THROW(k.kernel.backward(seeds, out));
  seeds.rate_derivative.setIdentity();
  expect_throw_with<InvalidArgument>([&] { k.kernel.backward(seeds, out); },
                                     "a seed on a rate derivative of level 2, but compute() reached level 1");
  expect_throw_with<InvalidArgument>(
      [&] { k.kernel.compute(k.vertices, k.basis.beta, static_cast<SegmentLevel>(4), false); },
      "SegmentKernel::compute: level 4 is invalid, expected 0..3");
  // Antipodal neighbours: g_0⁻¹ g_1 = −1 has no logarithm.
  std::array<S3, 4> bad = k.vertices;
  bad[1] = S3::from_coeffs(-bad[0].coeffs());
  EXPECT_THROW(k.kernel.compute(bad, k.basis.beta, SegmentLevel::kValue, false), DomainError);
  // ... and the kernel no longer answers with the previous evaluation's numbers.
  expect_throw_with<InvalidArgument>([&] { k.kernel.value(); },
                                     "SegmentKernel::value: no successful compute() (never run, or the last one threw)");
  expect_throw_with<InvalidArgument>([&] { k.kernel.rate(); }, "SegmentKernel::rate: no successful compute()");
  expect_throw_with<InvalidArgument>([&] { k.kernel.derivative(0); }, "SegmentKernel::derivative: no successful");
  expect_throw_with<InvalidArgument>([&] { k.kernel.backward(seeds, out); }, "SegmentKernel::backward: no successful");
  const SegmentKernel<S3, 4> fresh;
  expect_throw_with<InvalidArgument>([&] { fresh.level(); }, "SegmentKernel::level: no successful compute()");
}

}  // namespace
}  // namespace ctopt::test

#include "ctopt/spline/fit.hpp"

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/expect_error.hpp"

#include "ctopt/core/error.hpp"
#include "ctopt/lie/rn.hpp"
#include "ctopt/spline/basis.hpp"
#include "ctopt/spline/lie_spline_impl.hpp"  // LieSpline<Rn<3>, O> is not instantiated by the library

namespace ctopt {
namespace {

constexpr double kDeg = M_PI / 180.0;

using test_support::expect_invalid;

// The truth rotation: a smooth, non-trivial attitude motion q(t) = exp(φ(t)) q0 with rotation
// rates of about `rate` rad/s.
S3 truth_rotation(double t, double rate) {
  const S3 q0 = S3::exp(Eigen::Vector3d(0.3, -0.2, 0.5));
  const double s = rate * t;
  return S3::exp(Eigen::Vector3d(0.5 * s + 0.2 * std::sin(0.7 * s), 0.3 * std::sin(0.5 * s),
                                 0.25 * std::cos(0.3 * s) + 0.1 * s)) *
         q0;
}

// Noisy samples: truth ⊕ exp(n), n ~ N(0, σ² 1) in S3 tangent coordinates (half rotation vector),
// so each rotation-vector component has standard deviation 2σ.
std::vector<S3> noisy_samples(const std::vector<double>& times, double rate, double sigma,
                              unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, sigma);
  std::vector<S3> out;
  for (double t : times)
    out.push_back(S3::exp(Eigen::Vector3d(normal(rng), normal(rng), normal(rng))) *
                  truth_rotation(t, rate));
  return out;
}

std::vector<double> sample_times(double t0, double t1, int n) {
  std::vector<double> t;
  for (int k = 0; k < n; ++k) t.push_back(t0 + (t1 - t0) * k / (n - 1));
  return t;
}

struct AngleError {
  double max_deg = 0.0;
  double rms_deg = 0.0;
};

// Maximum and RMS rotation angle between spline and truth on 4001 evenly spaced times.
template <int O>
AngleError angle_error(const LieSpline<S3, O>& spline, double rate) {
  AngleError e;
  const int n = 4000;
  double sum = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double t = spline.t_min() + (spline.t_max() - spline.t_min()) * k / n;
    const double a = rotation_angle_between(spline.value(t), truth_rotation(t, rate)) / kDeg;
    e.max_deg = std::max(e.max_deg, a);
    sum += a * a;
  }
  e.rms_deg = std::sqrt(sum / (n + 1));
  return e;
}

TEST(GaussLegendre, IntegratesPolynomialsOfDegree2nMinus1Exactly) {
  std::vector<double> x, w;
  for (int n = 1; n <= 20; ++n) {
    gauss_legendre(n, x, w);
    ASSERT_EQ(x.size(), static_cast<std::size_t>(n));
    for (int p = 0; p <= 2 * n - 1; ++p) {
      double sum = 0.0;
      for (int i = 0; i < n; ++i) sum += w[static_cast<std::size_t>(i)] * std::pow(x[static_cast<std::size_t>(i)], p);
      const double exact = p % 2 == 1 ? 0.0 : 2.0 / (p + 1);
      EXPECT_NEAR(sum, exact, 1e-14) << "n " << n << " degree " << p;
    }
    for (int i = 1; i < n; ++i) EXPECT_LT(x[static_cast<std::size_t>(i - 1)], x[static_cast<std::size_t>(i)]);
  }
  expect_invalid([&] { gauss_legendre(0, x, w); }, "gauss_legendre: 0 points requested, expected 1 ... 64");
}

TEST(FitAdditive, ReproducesPolynomialsOfDegreeBelowTheOrderWithoutPenalty) {
  // A polynomial of degree O − 1 lies in the spline space: the unpenalized fit is exact.
  const KnotSequence knots({0.0, 0.3, 0.7, 1.0, 1.6, 2.0, 2.1, 2.9, 3.5, 4.0, 4.2, 5.0}, 4);
  const std::vector<double> t = sample_times(knots.t_min(), knots.t_max(), 50);
  Eigen::MatrixXd y(2, static_cast<Eigen::Index>(t.size()));
  const auto poly = [](double s) { return Eigen::Vector2d(1.0 - 2.0 * s + 0.5 * s * s * s, 3.0 * s * s); };
  for (std::size_t k = 0; k < t.size(); ++k) {
    const Eigen::Vector2d p = poly(t[k]);  // (element-wise: avoids a GCC 12 -Wstringop-overread false positive)
    y(0, static_cast<Eigen::Index>(k)) = p(0);
    y(1, static_cast<Eigen::Index>(k)) = p(1);
  }
  FitOptions options;
  options.acceleration_penalty = 0.0;
  const Eigen::MatrixXd c = fit_additive_spline(knots, t, y, options);
  ASSERT_EQ(c.rows(), 2);
  ASSERT_EQ(c.cols(), knots.num_control_vertices());
  for (double s : sample_times(knots.t_min(), knots.t_max(), 37)) {
    const DynamicBasisValues bv = basis_values(knots, s);
    const Eigen::VectorXd value = c.middleCols(bv.first_vertex, 4) * bv.b.col(0);
    EXPECT_NEAR((value - poly(s)).norm(), 0.0, 1e-11) << s;
  }
}

TEST(FitAdditive, PenaltyIntegralIsExact) {
  // For control points sampled from a cubic's B-spline representation, the penalty integral
  // equals ∫ |p''|² of the cubic: here p(t) = t³ on [t_min, t_max] (p'' = 6t).
  const KnotSequence knots = KnotSequence::uniform_count(1.0, 3.0, 5, 4);
  const std::vector<double> t = sample_times(1.0, 3.0, 40);
  Eigen::MatrixXd y(1, static_cast<Eigen::Index>(t.size()));
  for (std::size_t k = 0; k < t.size(); ++k) y(0, static_cast<Eigen::Index>(k)) = t[k] * t[k] * t[k];
  FitOptions options;
  options.acceleration_penalty = 0.0;
  const Eigen::MatrixXd c = fit_additive_spline(knots, t, y, options);
  const double exact = 12.0 * (27.0 - 1.0);  // ∫_1^3 36 t² dt
  EXPECT_NEAR(additive_acceleration_integral(knots, c), exact, 1e-9 * exact);
  expect_invalid([&] { additive_acceleration_integral(knots, c.leftCols(3)); },
                 "3 control points, expected K = 8");
}

TEST(FitSpline, Rn3MatchesACubicPolynomial) {
  // For the additive group the Lie-group spline is the classic B-spline, so the fit of a cubic
  // (order 4) is exact without penalty, and within 1e-6 with a tiny one.
  const KnotSequence knots = KnotSequence::uniform(0.0, 10.0, 1.0, 4);
  const std::vector<double> t = sample_times(0.0, 10.0, 201);
  const auto poly = [](double s) {
    return Eigen::Vector3d(2.0 - s + 0.1 * s * s, 0.02 * s * s * s - 0.3 * s, 5.0);
  };
  std::vector<Rn<3>> samples;
  for (double s : t) samples.push_back(Rn<3>(poly(s)));
  for (double lambda : {0.0, 1e-9}) {
    FitOptions options;
    options.acceleration_penalty = lambda;
    const LieSpline<Rn<3>, 4> spline = fit_spline<Rn<3>, 4>(knots, t, samples, options);
    double worst = 0.0;
    for (double s : sample_times(0.0, 10.0, 333))
      worst = std::max(worst, (spline.value(s).coeffs().head<3>() - poly(s)).norm());
    EXPECT_LT(worst, lambda == 0.0 ? 1e-10 : 1e-6) << "lambda " << lambda;
  }
  // A straight line has no acceleration: even the default penalty leaves it exact.
  std::vector<Rn<3>> line;
  for (double s : t) line.push_back(Rn<3>(Eigen::Vector3d(1.0 + 2.0 * s, -s, 0.5)));
  const LieSpline<Rn<3>, 4> fitted = fit_spline<Rn<3>, 4>(knots, t, line);
  for (double s : sample_times(0.0, 10.0, 17))
    EXPECT_NEAR((fitted.value(s).coeffs().head<3>() - Eigen::Vector3d(1.0 + 2.0 * s, -s, 0.5)).norm(),
                0.0, 1e-9);
}

// Accuracy. Noise n ~ N(0, σ² 1) in S3 tangent coordinates is a rotation vector 2n: per-sample
// angle error RMS 2σ√3. The fit averages the samples in each knot neighbourhood, so its error is
// roughly that divided by √(samples per knot interval), largest near the ends of the range.
//
// Here σ = 0.05° (0.1° per rotation-vector component, 0.17° RMS angle per sample), 20 Hz for 60 s,
// truth rates about 0.1 rad/s, order 4, knot spacing 2 s (40 samples per interval, expected RMS
// ≈ 0.17°/√40 ≈ 0.03°), λ = 0.1 (the motion is ~20× faster than the spacecraft of Section IV
// that the default 1e4 is tuned for). Stated bound: max error < 0.1°, RMS < 0.05° (measured with
// this seed: max 0.057°, RMS 0.029°). Without noise the same fit is within 0.01°.
TEST(FitSpline, NoisyS3SamplesGiveASplineWithinATenthOfADegree) {
  const double rate = 0.1;
  const std::vector<double> t = sample_times(0.0, 60.0, 1201);
  const KnotSequence knots = KnotSequence::uniform(0.0, 60.0, 2.0, 4);
  FitOptions options;
  options.acceleration_penalty = 0.1;
  const AngleError noisy =
      angle_error(fit_spline<S3, 4>(knots, t, noisy_samples(t, rate, 0.05 * kDeg, 3), options), rate);
  EXPECT_LT(noisy.max_deg, 0.1);
  EXPECT_LT(noisy.rms_deg, 0.05);
  const AngleError clean =
      angle_error(fit_spline<S3, 4>(knots, t, noisy_samples(t, rate, 0.0, 3), options), rate);
  EXPECT_LT(clean.max_deg, 0.01);  // measured 0.008°: the bias of the penalty and the knot spacing
}

// The spacecraft setting of Section IV with the paper's default λ = 1e4: a slow rotation
// (≈ 0.005 rad/s), 1 Hz samples for 20 min with σ = 0.1° (0.35° RMS angle per sample), order 6,
// knot spacing 2 s. Stated bound: max < 0.2°, RMS < 0.08° (measured: max 0.12°, RMS 0.058°).
// At this rate the penalty acts as a smoothing spline with a ~10 s window.
TEST(FitSpline, SpacecraftLikeSeriesWithDefaultPenalty) {
  const double rate = 0.005;
  const std::vector<double> t = sample_times(0.0, 1200.0, 1201);
  const KnotSequence knots = KnotSequence::uniform(0.0, 1200.0, 2.0, 6);
  const AngleError e =
      angle_error(fit_spline<S3, 6>(knots, t, noisy_samples(t, rate, 0.1 * kDeg, 3)), rate);
  EXPECT_LT(e.max_deg, 0.2);
  EXPECT_LT(e.rms_deg, 0.08);
}

TEST(FitSpline, AssociationRepairsFlippedSignsBeforeFitting) {
  const double rate = 0.1;
  const std::vector<double> t = sample_times(0.0, 30.0, 301);
  const std::vector<S3> clean = noisy_samples(t, rate, 0.025 * kDeg, 3);
  std::vector<S3> flipped = clean;
  std::mt19937 rng(17);
  std::bernoulli_distribution coin(0.5);
  int count = 0;
  for (S3& q : flipped)
    if (coin(rng)) {
      q = S3::from_coeffs(-q.coeffs());
      ++count;
    }
  ASSERT_GT(count, 100);
  const KnotSequence knots = KnotSequence::uniform(0.0, 30.0, 1.0, 5);
  FitOptions options;
  options.acceleration_penalty = 1e-2;
  const LieSpline<S3, 5> reference = fit_spline<S3, 5>(knots, t, clean, options);
  const LieSpline<S3, 5> repaired = fit_spline<S3, 5>(knots, t, flipped, options);
  // Same control vertices up to one global sign (the first sample's), hence the same rotations.
  const double sign = reference.control_vertex(0).coeffs().dot(repaired.control_vertex(0).coeffs()) > 0 ? 1.0 : -1.0;
  for (int k = 0; k < reference.num_control_vertices(); ++k)
    EXPECT_NEAR((reference.control_vertex(k).coeffs() - sign * repaired.control_vertex(k).coeffs()).norm(),
                0.0, 1e-12)
        << k;
  EXPECT_LT(angle_error(repaired, rate).max_deg, 0.1);  // measured 0.046°
  // Without association the additive fit averages q and −q and the result is useless.
  options.associate_quaternion_signs = false;
  bool failed_or_bad = false;
  try {
    const LieSpline<S3, 5> naive = fit_spline<S3, 5>(knots, t, flipped, options);
    failed_or_bad = angle_error(naive, rate).max_deg > 10.0;
  } catch (const InvalidArgument&) {
    failed_or_bad = true;
  }
  EXPECT_TRUE(failed_or_bad);
}

// ∫‖g̈(t)‖² dt of the multiplicative spline in ambient coordinates (Simpson on a fine grid).
template <int O>
double lie_acceleration_integral(const LieSpline<S3, O>& spline) {
  const int n = 4000;
  const double h = (spline.t_max() - spline.t_min()) / n;
  double sum = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double w = (k == 0 || k == n) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
    sum += w * spline.derivative(spline.t_min() + k * h, 2).squaredNorm();
  }
  return sum * h / 3.0;
}

TEST(FitSpline, RuntimeOrderVersionEqualsTheTypedOne) {
  const std::vector<double> t = sample_times(0.0, 20.0, 201);
  const std::vector<S3> samples = noisy_samples(t, 0.1, 0.2 * kDeg, 8);
  for (int order : {2, 3, 6, 11}) {
    const KnotSequence knots = KnotSequence::uniform(0.0, 20.0, 2.0, order);
    FitOptions options;
    options.acceleration_penalty = 1e-2;
    const AnySpline<S3> any = fit_any_spline<S3>(knots, t, samples, options);
    EXPECT_EQ(any.order(), order);
    dispatch_order(order, [&](auto o) {
      const auto typed = fit_spline<S3, decltype(o)::value>(knots, t, samples, options);
      for (int k = 0; k < typed.num_control_vertices(); ++k)
        EXPECT_EQ(typed.control_vertex(k).coeffs(), any.control_vertices()[static_cast<std::size_t>(k)].coeffs());
    });
    EXPECT_LT(rotation_angle_between(any.value(10.0), truth_rotation(10.0, 0.1)) / kDeg, 0.2) << order;
  }
}

TEST(FitSpline, LargerAccelerationPenaltyGivesASmootherFit) {
  const double rate = 0.1;
  const std::vector<double> t = sample_times(0.0, 30.0, 301);
  const std::vector<S3> samples = noisy_samples(t, rate, 1.0 * kDeg, 11);
  const KnotSequence knots = KnotSequence::uniform(0.0, 30.0, 0.5, 4);
  double previous_additive = INFINITY, previous_lie = INFINITY;
  for (double lambda : {0.0, 1e-4, 1e-2, 1.0, 1e2}) {
    FitOptions options;
    options.acceleration_penalty = lambda;
    Eigen::MatrixXd y(4, static_cast<Eigen::Index>(t.size()));
    for (std::size_t k = 0; k < t.size(); ++k) y.col(static_cast<Eigen::Index>(k)) = samples[k].coeffs();
    const double additive = additive_acceleration_integral(knots, fit_additive_spline(knots, t, y, options));
    const double lie = lie_acceleration_integral(fit_spline<S3, 4>(knots, t, samples, options));
    EXPECT_LT(additive, previous_additive) << "lambda " << lambda;
    EXPECT_LT(lie, previous_lie) << "lambda " << lambda;
    previous_additive = additive;
    previous_lie = lie;
  }
}

TEST(FitSpline, HundredThousandSamples) {
  // 10⁵ samples at 100 Hz over 1000 s with σ = 0.25° (0.87° RMS angle per sample), order 8, knot
  // spacing 1 s, λ = 1: the banded solver takes a fraction of a second (not asserted). Stated
  // bound: max < 0.3°, RMS < 0.1° (measured: max 0.20°, near the ends; RMS 0.076°).
  const double rate = 0.05;
  const std::vector<double> t = sample_times(0.0, 1000.0, 100000);
  const KnotSequence knots = KnotSequence::uniform(0.0, 1000.0, 1.0, 8);
  FitOptions options;
  options.acceleration_penalty = 1.0;
  const LieSpline<S3, 8> spline =
      fit_spline<S3, 8>(knots, t, noisy_samples(t, rate, 0.25 * kDeg, 3), options);
  EXPECT_EQ(spline.num_control_vertices(), 1007);
  const AngleError e = angle_error(spline, rate);
  EXPECT_LT(e.max_deg, 0.3);
  EXPECT_LT(e.rms_deg, 0.1);
}

TEST(FitSpline, ErrorPaths) {
  const KnotSequence knots = KnotSequence::uniform(0.0, 10.0, 1.0, 4);
  const std::vector<double> t = sample_times(0.0, 10.0, 21);
  const std::vector<S3> q = noisy_samples(t, 0.1, 0.0, 1);
  FitOptions options;
  expect_invalid([&] { fit_spline<S3, 4>(knots, std::vector<double>(t.begin(), t.end() - 1), q, options); },
                 "fit_spline: 20 times but 21 samples, expected one sample per time");
  {
    std::vector<double> bad = t;
    bad[3] = NAN;
    expect_invalid([&] { fit_spline<S3, 4>(knots, bad, q, options); }, "fit_spline: times[3] = nan is not finite");
    bad[3] = 0.2;
    expect_invalid([&] { fit_spline<S3, 4>(knots, bad, q, options); },
                   "fit_spline: times[3] = 0.2 is smaller than times[2] = 1, expected nondecreasing");
    bad = t;
    bad.back() = 10.5;
    expect_invalid([&] { fit_spline<S3, 4>(knots, bad, q, options); },
                   "fit_spline: times[20] = 10.5 is outside the valid range [0, 10] of the knot sequence");
    bad.front() = -1e-3;
    expect_invalid([&] { fit_spline<S3, 4>(knots, bad, q, options); }, "times[0] = -0.001 is outside");
  }
  for (double lambda : {-1.0, double(NAN), double(INFINITY)}) {
    FitOptions o;
    o.acceleration_penalty = lambda;
    expect_invalid([&] { fit_spline<S3, 4>(knots, t, q, o); },
                   "fit_spline: acceleration penalty " + format_double(lambda) +
                       " is invalid, expected a finite number >= 0");
  }
  expect_invalid([&] { fit_spline<S3, 5>(knots, t, q, options); },
                 "fit_spline: knot sequence of order 4, expected order 5");
  {
    Eigen::MatrixXd y(4, 21);
    y.setOnes();
    y(2, 7) = INFINITY;
    expect_invalid([&] { fit_additive_spline(knots, t, y, options); },
                   "fit_spline: sample 7 [1, 1, inf, 1] has a non-finite coefficient");
  }
  // Singular: with a penalty, samples at one single time cannot fix the linear motion.
  {
    const std::vector<double> same(5, 4.0);
    const std::vector<S3> qs(5, q[0]);
    expect_invalid([&] { fit_spline<S3, 4>(knots, same, qs, options); },
                   "samples at 1 distinct times do not determine 13 control vertices of order 4 with "
                   "acceleration penalty 10000. With a penalty at least 2 distinct sample times");
  }
  // Singular: without a penalty, the vertices supported only on [5, 10] have no data.
  {
    const std::vector<double> early = sample_times(0.0, 4.0, 30);
    const std::vector<S3> qs = noisy_samples(early, 0.1, 0.0, 1);
    FitOptions o;
    o.acceleration_penalty = 0.0;
    expect_invalid([&] { fit_spline<S3, 4>(knots, early, qs, o); },
                   "fit_spline: the normal equations are singular at control vertex");
    expect_invalid([&] { fit_spline<S3, 4>(knots, early, qs, o); },
                   "Without a penalty (or for order 2) every control vertex needs samples");
    // ... which the penalty bridges: the fit extrapolates linearly.
    EXPECT_NO_THROW((fit_spline<S3, 4>(knots, early, qs, options)));
  }
  // Antipodal samples at the same times with association disabled average to zero.
  {
    std::vector<double> times;
    std::vector<S3> qs;
    for (double s : t) {
      times.push_back(s);
      times.push_back(s);
      qs.push_back(S3::identity());
      qs.push_back(S3::from_coeffs(Eigen::Vector4d(0, 0, 0, -1)));
    }
    FitOptions o;
    o.associate_quaternion_signs = false;
    expect_invalid([&] { fit_spline<S3, 4>(knots, times, qs, o); },
                   "fit_spline: fitted control point 0 cannot be projected into S3");
  }
}

}  // namespace
}  // namespace ctopt

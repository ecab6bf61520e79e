/// \file
/// ctopt/lie/detail/trig_series.hpp — the scalar coefficient functions of the rotation formulas.
///
/// The closed forms of exp, S(φ) and L(g) for S3, SO(3) and SE(3) are polynomials in φ^× whose
/// coefficients are ratios such as sin(x)/x or (x − sin x)/x³. Evaluated literally they are 0/0 at
/// x = 0 and lose digits to cancellation for small x. Each function here switches to its Taylor
/// series (enough terms for full double precision) below a threshold, so the results are accurate
/// to a few ulps for every x, with no 0/0 anywhere. All are even functions of x.
///
/// Relations used by the groups (θ = |φ|):
///   S3:  S = 1 + sinc²(θ) φ^× + 4 x_minus_sin_over_x3(2θ) φ^×²,  S⁻¹ = 1 − φ^× + one_minus_x_cot_x_over_x2(θ) φ^×²
///   SO3: S = 1 + ½ sinc²(θ/2) φ^× + x_minus_sin_over_x3(θ) φ^×², S⁻¹ = 1 − ½ φ^× + ¼ one_minus_x_cot_x_over_x2(θ/2) φ^×²
#pragma once

#include <cmath>

namespace ctopt::detail {

/// sin(x)/x, equal to 1 at x = 0.
inline double sinc(double x) {
  if (std::abs(x) < 1e-4) {
    const double x2 = x * x;
    return 1.0 - x2 / 6.0 * (1.0 - x2 / 20.0);  // next term x⁶/5040 < 2e-28
  }
  return std::sin(x) / x;
}

/// The Taylor coefficients used below, as constants (Horner evaluation, no division at run time).
struct TrigSeriesCoefficients {
  double x_minus_sin[10];       // (−1)^k / (2k+3)!,           k = 0 … 9
  double sin_minus_x_cos[10];   // (−1)^k (2k+2) / (2k+3)!,    k = 0 … 9 (the x^{2k} coefficient)
};
constexpr TrigSeriesCoefficients make_trig_series_coefficients() {
  TrigSeriesCoefficients c{};
  double f = 6.0;  // (2k+3)! for k = 0
  for (int k = 0; k < 10; ++k) {
    const double sign = (k % 2 == 0) ? 1.0 : -1.0;
    c.x_minus_sin[k] = sign / f;
    c.sin_minus_x_cos[k] = sign * (2.0 * k + 2.0) / f;
    f *= (2.0 * k + 4.0) * (2.0 * k + 5.0);
  }
  return c;
}
inline constexpr TrigSeriesCoefficients kTrigSeries = make_trig_series_coefficients();

/// Σ_k c[k] y^k for k = 0 … 9 by Horner's rule.
inline double horner10(const double (&c)[10], double y) {
  double sum = c[9];
  for (int k = 8; k >= 0; --k) sum = sum * y + c[k];
  return sum;
}

/// (x − sin x)/x³ = Σ_k (−1)^k x^{2k}/(2k+3)!, equal to 1/6 at x = 0.
inline double x_minus_sin_over_x3(double x) {
  const double x2 = x * x;
  if (x2 < 1.0) return horner10(kTrigSeries.x_minus_sin, x2);  // |next term| < 1/23! < 4e-23
  return (x - std::sin(x)) / (x2 * x);
}

/// (sin x − x cos x)/x³ = Σ_{k≥1} (−1)^{k+1} 2k x^{2k−2}/(2k+1)!, equal to 1/3 at x = 0.
inline double sin_minus_x_cos_over_x3(double x) {
  const double x2 = x * x;
  if (x2 < 1.0) return horner10(kTrigSeries.sin_minus_x_cos, x2);  // |next term| < 22/23! < 9e-22
  return (std::sin(x) - x * std::cos(x)) / (x2 * x);
}

/// (1 − x cot x)/x², equal to 1/3 at x = 0; finite for |x| < π, infinite at x = ±π.
inline double one_minus_x_cot_x_over_x2(double x) {
  // (1 − x cot x)/x² = [(sin x − x cos x)/x³] / [sin x / x], both factors accurate.
  return sin_minus_x_cos_over_x3(x) / sinc(x);
}

}  // namespace ctopt::detail

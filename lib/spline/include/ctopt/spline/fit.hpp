/// \file
/// ctopt/spline/fit.hpp — the rough initialization fit of a Lie-group B-spline (Section III.G).
///
/// Given a time series (τ_k, g_k) ∈ T × G, k = 0 … N−1, and a knot sequence of order O, the paper
/// initializes the control vertices of the Lie-group spline in three steps:
///
///  1. Fit the ADDITIVE spline in the ambient algebra A, g_add(t) = Σ_j b_j(t) c_j (the classic
///     vector-valued B-spline of Eq. 10 with the same knots and control points c_j ∈ R^kAmbientDim),
///     by linear least squares with an acceleration penalty:
///
///         minimize   Σ_k ‖g_add(τ_k) − coeffs(g_k)‖²  +  λ ∫_{t_min}^{t_max} ‖d²/dt² g_add(t)‖² dt
///
///     (λ = FitOptions::acceleration_penalty, 1e4 by default as in the paper; t in the units of the
///     knots). The integral is computed exactly with Gauss–Legendre quadrature, max(1, O − 2) points
///     per non-empty knot interval (the integrand is a polynomial of degree 2(O − 3)). For O = 2 the
///     second derivative vanishes inside every interval, so the penalty has no effect. The normal
///     equations (BᵀB + λ P) C = Bᵀ Y are banded with half-bandwidth O − 1 and the same for every
///     ambient coordinate; they are assembled in O(N O² + K O²) and solved by a banded Cholesky
///     factorization in O(K O²), so 10⁵ samples take milliseconds.
///  2. Project every c_j into G (G::project; for S3 this normalizes the quaternion).
///  3. Use the projected c_j as the control vertices of the multiplicative spline (Eq. 12).
///
/// Unit quaternions: q and −q are the same rotation but not the same point of A, so for G = S3 the
/// samples first go through the sign association of Section III.K (association.hpp), unless
/// FitOptions::associate_quaternion_signs is false.
///
/// Well-posedness: the penalty does not constrain constant and linear motion, so with λ > 0 (and
/// O ≥ 3) the samples must determine a straight line (at least 2 distinct times); with λ = 0 (or
/// O = 2) every control vertex needs enough samples in its support (Schoenberg–Whitney). A singular
/// or numerically singular system (a Cholesky pivot below 1e-12 of its diagonal entry, which also
/// happens when λ is so large that the data term is lost in round-off) throws
/// ctopt::InvalidArgument naming the control vertex, the counts and what to change.
///
/// Errors (ctopt::InvalidArgument, naming the index and value): different numbers of times and
/// samples, a non-finite time or sample coefficient, times not nondecreasing, a time outside
/// [t_min, t_max], a negative or non-finite penalty, a singular system (above), a fitted control
/// point that cannot be projected into G (e.g. a zero quaternion).
#pragma once

#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "ctopt/core/error.hpp"
#include "ctopt/lie/lie_group.hpp"
#include "ctopt/lie/s3.hpp"
#include "ctopt/spline/any_spline.hpp"
#include "ctopt/spline/association.hpp"
#include "ctopt/spline/knot_sequence.hpp"
#include "ctopt/spline/lie_spline.hpp"

namespace ctopt {

/// Options of the initialization fit (Section III.G).
struct FitOptions {
  /// λ ≥ 0, the weight of ∫‖g̈_add‖² dt; the paper's default 1e4 (1e6 for orders ≥ 12 at tight
  /// knot spacing).
  double acceleration_penalty = 1e4;
  /// S3 only: apply associate_quaternion_signs (Section III.K, window 3) to the samples first.
  bool associate_quaternion_signs = true;
};

/// Step 1 of Section III.G: the control points (D × K, column j = c_j) of the vector-valued
/// B-spline on `knots` minimizing Σ_k ‖g_add(times[k]) − samples.col(k)‖² + λ ∫ ‖g̈_add‖² dt, for
/// samples of any dimension D (D × N). Throws ctopt::InvalidArgument (see the header comment).
Eigen::MatrixXd fit_additive_spline(const KnotSequence& knots, std::span<const double> times,
                                    const Eigen::Ref<const Eigen::MatrixXd>& samples,
                                    const FitOptions& options = {});

/// ∫_{t_min}^{t_max} ‖d²/dt² Σ_j b_j(t) c_j‖² dt for control points (D × K, column j = c_j),
/// exact (Gauss–Legendre, see the header comment): the penalty term of the fit.
double additive_acceleration_integral(const KnotSequence& knots,
                                      const Eigen::Ref<const Eigen::MatrixXd>& control_points);

/// Gauss–Legendre nodes and weights on [−1, 1] with n points (exact for polynomials of degree
/// 2n − 1); throws ctopt::InvalidArgument for n < 1 or n > 64.
void gauss_legendre(int n, std::vector<double>& nodes, std::vector<double>& weights);

/// Steps 1–2 of Section III.G for a group G: the K = knots.num_control_vertices() control
/// vertices, in G, of the initialization fit to (times[k], samples[k]) (see the header comment;
/// for S3 the samples are sign-associated first unless disabled). Order-independent: use
/// fit_spline for a LieSpline.
template <LieGroup G>
std::vector<G> fit_control_vertices(const KnotSequence& knots, std::span<const double> times,
                                    std::span<const G> samples, const FitOptions& options = {}) {
  if (times.size() != samples.size())
    throw InvalidArgument("fit_spline: " + std::to_string(times.size()) + " times but " +
                          std::to_string(samples.size()) +
                          " samples, expected one sample per time");
  Eigen::MatrixXd y(G::kAmbientDim, static_cast<Eigen::Index>(samples.size()));
  if constexpr (std::is_same_v<G, S3>) {
    if (options.associate_quaternion_signs) {
      const QuaternionAssociation a = associate_quaternion_signs(samples);
      for (std::size_t k = 0; k < samples.size(); ++k)
        y.col(static_cast<Eigen::Index>(k)) = a.quaternions[k].coeffs();
    }
  }
  if (!(std::is_same_v<G, S3> && options.associate_quaternion_signs))
    for (std::size_t k = 0; k < samples.size(); ++k)
      y.col(static_cast<Eigen::Index>(k)) = samples[k].coeffs();
  const Eigen::MatrixXd c = fit_additive_spline(knots, times, y, options);
  std::vector<G> vertices;
  vertices.reserve(static_cast<std::size_t>(c.cols()));
  for (Eigen::Index j = 0; j < c.cols(); ++j) {
    const typename G::Ambient cj = c.col(j);
    try {
      vertices.push_back(G::project(cj));
    } catch (const InvalidArgument& e) {
      throw InvalidArgument("fit_spline: fitted control point " + std::to_string(j) +
                            " cannot be projected into " + std::string(G::kName) + ": " +
                            e.what() + " (too few or contradictory samples near it?)");
    }
  }
  return vertices;
}

/// The initialization fit of Section III.G as a LieSpline<G, Order> (knots.order() must be
/// Order). Throws ctopt::InvalidArgument (see the header comment and the LieSpline constructor).
template <LieGroup G, int Order>
LieSpline<G, Order> fit_spline(const KnotSequence& knots, std::span<const double> times,
                               std::span<const G> samples, const FitOptions& options = {}) {
  if (knots.order() != Order)
    throw InvalidArgument("fit_spline: knot sequence of order " + std::to_string(knots.order()) +
                          ", expected order " + std::to_string(Order));
  return LieSpline<G, Order>(knots, fit_control_vertices<G>(knots, times, samples, options));
}

/// Runtime-order version of fit_spline: the fitted spline of order knots.order() (2 … 16) as an
/// AnySpline<G>. Throws like fit_spline.
template <LieGroup G>
AnySpline<G> fit_any_spline(const KnotSequence& knots, std::span<const double> times,
                            std::span<const G> samples, const FitOptions& options = {}) {
  return AnySpline<G>(knots, fit_control_vertices<G>(knots, times, samples, options));
}

}  // namespace ctopt

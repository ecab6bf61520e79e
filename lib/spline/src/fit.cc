#include "ctopt/spline/fit.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "ctopt/core/format.hpp"
#include "ctopt/spline/basis.hpp"
#include "ctopt/spline/order_dispatch.hpp"

namespace ctopt {

void gauss_legendre(int n, std::vector<double>& nodes, std::vector<double>& weights) {
  if (n < 1 || n > 64)
    throw InvalidArgument("gauss_legendre: " + std::to_string(n) +
                          " points requested, expected 1 ... 64");
  nodes.assign(static_cast<std::size_t>(n), 0.0);
  weights.assign(static_cast<std::size_t>(n), 0.0);
  // Newton's method on the Legendre polynomial P_n from the Chebyshev-like initial guesses; the
  // roots are symmetric, so compute the upper half and mirror.
  for (int i = 0; i < (n + 1) / 2; ++i) {
    double x = std::cos(M_PI * (i + 0.75) / (n + 0.5));
    double dp = 1.0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      double p0 = 1.0, p1 = x;  // P_0, P_1
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      const double pn = n == 1 ? x : p1;
      const double pnm1 = n == 1 ? 1.0 : p0;
      dp = n * (x * pn - pnm1) / (x * x - 1.0);
      const double step = pn / dp;
      x -= step;
      if (std::abs(step) < 1e-16) break;
    }
    // Recompute the derivative at the converged root for the weight.
    double p0 = 1.0, p1 = x;
    for (int k = 2; k <= n; ++k) {
      const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
      p0 = p1;
      p1 = p2;
    }
    const double pn = n == 1 ? x : p1, pnm1 = n == 1 ? 1.0 : p0;
    dp = n * (x * pn - pnm1) / (x * x - 1.0);
    const double w = 2.0 / ((1.0 - x * x) * dp * dp);
    nodes[static_cast<std::size_t>(i)] = -x;
    nodes[static_cast<std::size_t>(n - 1 - i)] = x;
    weights[static_cast<std::size_t>(i)] = w;
    weights[static_cast<std::size_t>(n - 1 - i)] = w;
  }
  if (n % 2 == 1) nodes[static_cast<std::size_t>(n / 2)] = 0.0;
}

namespace {

/// Symmetric banded matrix H (K × K, half-bandwidth O − 1) stored as band(d, i) = H(i, i + d).
struct Band {
  int size = 0;
  int order = 0;
  Eigen::MatrixXd band;  // O × K
};

/// Number of Gauss points per knot interval for the exact penalty integral.
int penalty_points(int order) { return std::max(1, order - 2); }

/// Adds the data term (BᵀB into H, Bᵀ Y into rhs) and the penalty (λ P into H), with the basis
/// evaluated at compile-time order O (no allocation per sample).
template <int O>
void assemble(const KnotSequence& knots, std::span<const double> times,
              const Eigen::Ref<const Eigen::MatrixXd>& samples, double lambda, Band& h,
              Eigen::MatrixXd& rhs) {
  for (std::size_t k = 0; k < times.size(); ++k) {
    const BasisValues<O> bv = basis_values<O>(knots, times[k]);
    const Eigen::Matrix<double, O, 1> b = bv.b.col(0);
    for (int a = 0; a < O; ++a) {
      const int row = bv.first_vertex + a;
      for (int d = 0; a + d < O; ++d) h.band(d, row) += b(a) * b(a + d);
      rhs.col(row) += b(a) * samples.col(static_cast<Eigen::Index>(k));
    }
  }
  if (lambda == 0.0 || O == 2) return;
  std::vector<double> nodes, weights;
  gauss_legendre(penalty_points(O), nodes, weights);
  const auto& t = knots.knots();
  for (int i = O - 1; i < knots.num_knots() - O; ++i) {
    const double lo = t[static_cast<std::size_t>(i)], hi = t[static_cast<std::size_t>(i + 1)];
    if (!(hi > lo)) continue;  // empty interval of a repeated knot
    const double half = 0.5 * (hi - lo), mid = 0.5 * (hi + lo);
    for (std::size_t q = 0; q < nodes.size(); ++q) {
      const BasisValues<O> bv = basis_values<O>(knots, mid + half * nodes[q]);
      const Eigen::Matrix<double, O, 1> b2 = bv.b.col(2);
      const double w = lambda * half * weights[q];
      for (int a = 0; a < O; ++a)
        for (int d = 0; a + d < O; ++d) h.band(d, bv.first_vertex + a) += w * b2(a) * b2(a + d);
    }
  }
}

/// In-place banded Cholesky H = L Lᵀ (band(d, i) becomes L(i + d, i)). Returns the index of the
/// first non-positive (or non-finite) pivot, with the pivot in `pivot`, or −1 on success.
int banded_cholesky(Band& h, double& pivot) {
  const int n = h.size, w = h.order;  // w − 1 = half-bandwidth
  for (int j = 0; j < n; ++j) {
    pivot = h.band(0, j);  // already reduced by −Σ_k L(j, k)² from the earlier columns
    if (!(pivot > 0.0) || !std::isfinite(pivot)) return j;
    const double ljj = std::sqrt(pivot);
    h.band(0, j) = ljj;
    for (int d = 1; d < w && j + d < n; ++d) h.band(d, j) /= ljj;
    // Trailing update: H(j+a, j+b) −= L(j+a, j) L(j+b, j) for 1 ≤ a ≤ b < w.
    for (int a = 1; a < w && j + a < n; ++a) {
      const double la = h.band(a, j);
      for (int b = a; b < w && j + b < n; ++b) h.band(b - a, j + a) -= la * h.band(b, j);
    }
  }
  return -1;
}

/// Solves L Lᵀ X = rhs in place (rhs is D × K, one right-hand side per row).
void banded_solve(const Band& l, Eigen::MatrixXd& x) {
  const int n = l.size, w = l.order;
  for (int j = 0; j < n; ++j) {  // forward: L y = b
    x.col(j) /= l.band(0, j);
    for (int d = 1; d < w && j + d < n; ++d) x.col(j + d) -= l.band(d, j) * x.col(j);
  }
  for (int j = n - 1; j >= 0; --j) {  // backward: Lᵀ x = y
    for (int d = 1; d < w && j + d < n; ++d) x.col(j) -= l.band(d, j) * x.col(j + d);
    x.col(j) /= l.band(0, j);
  }
}

std::string range_text(const KnotSequence& knots) {
  return "[" + format_double(knots.t_min()) + ", " + format_double(knots.t_max()) + "]";
}

}  // namespace

Eigen::MatrixXd fit_additive_spline(const KnotSequence& knots, std::span<const double> times,
                                    const Eigen::Ref<const Eigen::MatrixXd>& samples,
                                    const FitOptions& options) {
  const double lambda = options.acceleration_penalty;
  if (!std::isfinite(lambda) || lambda < 0.0)
    throw InvalidArgument("fit_spline: acceleration penalty " + format_double(lambda) +
                          " is invalid, expected a finite number >= 0");
  if (static_cast<std::size_t>(samples.cols()) != times.size())
    throw InvalidArgument("fit_spline: " + std::to_string(times.size()) + " times but " +
                          std::to_string(samples.cols()) + " samples, expected one sample per time");
  int distinct_times = 0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double t = times[k];
    const std::string name = "times[" + std::to_string(k) + "] = " + format_double(t);
    if (!std::isfinite(t)) throw InvalidArgument("fit_spline: " + name + " is not finite");
    if (k > 0 && t < times[k - 1])
      throw InvalidArgument("fit_spline: " + name + " is smaller than times[" +
                            std::to_string(k - 1) + "] = " + format_double(times[k - 1]) +
                            ", expected nondecreasing times");
    if (!knots.contains(t))
      throw InvalidArgument("fit_spline: " + name + " is outside the valid range " +
                            range_text(knots) + " of the knot sequence");
    if (k == 0 || t != times[k - 1]) ++distinct_times;
    if (!samples.col(static_cast<Eigen::Index>(k)).allFinite())
      throw InvalidArgument("fit_spline: sample " + std::to_string(k) + " " +
                            format_values(samples.col(static_cast<Eigen::Index>(k))) +
                            " has a non-finite coefficient");
  }
  const int order = knots.order();
  const int num_vertices = knots.num_control_vertices();
  Band h;
  h.size = num_vertices;
  h.order = order;
  h.band = Eigen::MatrixXd::Zero(order, num_vertices);
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(samples.rows(), num_vertices);
  dispatch_order(order, [&](auto o) {
    assemble<decltype(o)::value>(knots, times, samples, lambda, h, x);
  });
  const Eigen::VectorXd diagonal = h.band.row(0).transpose();
  double pivot = 0.0;
  int bad = banded_cholesky(h, pivot);
  // Numerically singular: the pivot lost (almost) everything of the diagonal entry.
  if (bad < 0) {
    for (int j = 0; j < num_vertices; ++j) {
      const double p = h.band(0, j) * h.band(0, j);
      if (p < 1e-12 * diagonal(j)) {
        bad = j;
        pivot = p;
        break;
      }
    }
  }
  if (bad >= 0) {
    const bool penalized = lambda > 0.0 && order > 2;
    throw InvalidArgument(
        "fit_spline: the normal equations are singular at control vertex " + std::to_string(bad) +
        " (pivot " + format_double(pivot) + " of diagonal " + format_double(diagonal(bad)) +
        "): " + std::to_string(times.size()) + " samples at " + std::to_string(distinct_times) +
        " distinct times do not determine " + std::to_string(num_vertices) +
        " control vertices of order " + std::to_string(order) + " with acceleration penalty " +
        format_double(lambda) + ". " +
        (penalized ? "With a penalty at least 2 distinct sample times are needed (constant and "
                     "linear motion are not penalized); if there are enough samples, the penalty "
                     "may be too large for the knot spacing (the data are lost in round-off): "
                     "reduce it, or use fewer knots."
                   : "Without a penalty (or for order 2) every control vertex needs samples in its "
                     "support: use more samples, fewer knots, or an acceleration penalty > 0."));
  }
  banded_solve(h, x);
  return x;
}

double additive_acceleration_integral(const KnotSequence& knots,
                                      const Eigen::Ref<const Eigen::MatrixXd>& control_points) {
  const int order = knots.order();
  if (control_points.cols() != knots.num_control_vertices())
    throw InvalidArgument("additive_acceleration_integral: " +
                          std::to_string(control_points.cols()) + " control points, expected K = " +
                          std::to_string(knots.num_control_vertices()));
  if (order == 2) return 0.0;
  std::vector<double> nodes, weights;
  gauss_legendre(penalty_points(order), nodes, weights);
  const auto& t = knots.knots();
  double total = 0.0;
  for (int i = order - 1; i < knots.num_knots() - order; ++i) {
    const double lo = t[static_cast<std::size_t>(i)], hi = t[static_cast<std::size_t>(i + 1)];
    if (!(hi > lo)) continue;
    const double half = 0.5 * (hi - lo), mid = 0.5 * (hi + lo);
    for (std::size_t q = 0; q < nodes.size(); ++q) {
      const DynamicBasisValues bv = basis_values(knots, mid + half * nodes[q]);
      const Eigen::VectorXd acc =
          control_points.middleCols(bv.first_vertex, order) * bv.b.col(2);
      total += half * weights[q] * acc.squaredNorm();
    }
  }
  return total;
}

}  // namespace ctopt

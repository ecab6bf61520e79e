#include "ctopt/spline/basis.hpp"

#include <array>
#include <string>
#include <vector>

#include "ctopt/core/error.hpp"

namespace ctopt {
namespace detail {
namespace {

constexpr int kMaxDerivative = 3;
constexpr int kStackOrder = 16;  // orders up to this use stack buffers

// Scratch storage: a (O × O) table of lower-degree basis values plus 2 coefficient rows.
class Scratch {
 public:
  explicit Scratch(int order) : order_(order) {
    const std::size_t n = static_cast<std::size_t>(order) * static_cast<std::size_t>(order + 2);
    if (order > kStackOrder) heap_.resize(n);
  }
  // table(d, r) = B_{i−d+r, degree d}(t), d, r = 0 … O−1.
  double& table(int d, int r) { return data()[d * order_ + r]; }
  double* coeffs(int which) { return data() + order_ * order_ + which * order_; }

 private:
  double* data() { return heap_.empty() ? stack_.data() : heap_.data(); }
  int order_;
  std::array<double, kStackOrder*(kStackOrder + 2)> stack_{};
  std::vector<double> heap_;
};

}  // namespace

void check_knot_order(const KnotSequence& knots, int order, const char* where) {
  if (knots.order() != order) {
    throw InvalidArgument(std::string(where) + ": knot sequence of order " +
                          std::to_string(knots.order()) + ", expected order " +
                          std::to_string(order));
  }
}

void evaluate_basis(const KnotSequence& knots, int interval, double t, double* out) {
  const int order = knots.order();
  const int p = order - 1;  // degree
  const int i = interval;
  const std::vector<double>& u = knots.knots();
  auto knot = [&u](int k) { return u[static_cast<std::size_t>(k)]; };
  Scratch s(order);

  // Cox–de Boor triangle: table(d, r) = B_{j,d}(t) for j = i − d + r, computed from degree d − 1:
  // B_{j,d} = (t − t_j)/(t_{j+d} − t_j) B_{j,d−1} + (t_{j+d+1} − t)/(t_{j+d+1} − t_{j+1}) B_{j+1,d−1}.
  // Every denominator that multiplies a non-zero B is ≥ t_{i+1} − t_i > 0 (the interval is
  // non-empty), so no 0/0 occurs.
  s.table(0, 0) = 1.0;
  for (int d = 1; d <= p; ++d) {
    for (int r = 0; r <= d; ++r) {
      const int j = i - d + r;
      double value = 0.0;
      if (r >= 1) value += (t - knot(j)) / (knot(j + d) - knot(j)) * s.table(d - 1, r - 1);
      if (r <= d - 1) {
        value += (knot(j + d + 1) - t) / (knot(j + d + 1) - knot(j + 1)) * s.table(d - 1, r);
      }
      s.table(d, r) = value;
    }
  }

  // Derivatives: d/dt B_{m,d} = d (B_{m,d−1}/(t_{m+d} − t_m) − B_{m+1,d−1}/(t_{m+d+1} − t_{m+1})).
  // The k-th derivative of B_{j,p} is Σ_{m=0}^{k} a_m B_{j+m,p−k}; a term whose denominator vanishes
  // multiplies an identically zero basis function and is dropped.
  for (int r = 0; r <= p; ++r) {
    const int j = i - p + r;
    out[r] = s.table(p, r);
    double* a = s.coeffs(0);
    double* next = s.coeffs(1);
    a[0] = 1.0;
    for (int k = 1; k <= kMaxDerivative; ++k) {
      double& result = out[k * order + r];
      if (k > p) {
        result = 0.0;
        continue;
      }
      const int d = p - k + 1;  // degree before this step
      for (int m = 0; m <= k; ++m) next[m] = 0.0;
      for (int m = 0; m < k; ++m) {
        const int jm = j + m;
        const double den_left = knot(jm + d) - knot(jm);
        const double den_right = knot(jm + d + 1) - knot(jm + 1);
        if (den_left > 0.0) next[m] += d * a[m] / den_left;
        if (den_right > 0.0) next[m + 1] -= d * a[m] / den_right;
      }
      std::swap(a, next);
      // Evaluate Σ a_m B_{j+m, p−k}(t) with the table row of degree p − k.
      const int deg = p - k;
      double sum = 0.0;
      for (int m = 0; m <= k; ++m) {
        const int rr = j + m - (i - deg);
        if (rr >= 0 && rr <= deg) sum += a[m] * s.table(deg, rr);
      }
      result = sum;
    }
  }
}

void basis_to_cumulative(int order, double* values) {
  for (int k = 0; k <= kMaxDerivative; ++k) {
    double* col = values + k * order;
    for (int j = order - 2; j >= 0; --j) col[j] += col[j + 1];
    col[0] = k == 0 ? 1.0 : 0.0;  // β_{i,0} ≡ 1 exactly (partition of unity)
  }
}

}  // namespace detail

DynamicBasisValues basis_values(const KnotSequence& knots, double t) {
  DynamicBasisValues r;
  const int interval = knots.knot_interval(t);
  r.first_vertex = interval - (knots.order() - 1);
  r.b.resize(knots.order(), 4);
  detail::evaluate_basis(knots, interval, t, r.b.data());
  return r;
}

DynamicCumulativeBasisValues cumulative_basis(const KnotSequence& knots, double t) {
  DynamicCumulativeBasisValues r;
  const int interval = knots.knot_interval(t);
  r.first_vertex = interval - (knots.order() - 1);
  r.beta.resize(knots.order(), 4);
  detail::evaluate_basis(knots, interval, t, r.beta.data());
  detail::basis_to_cumulative(knots.order(), r.beta.data());
  return r;
}

}  // namespace ctopt

// The linear solve of a continuous-time problem: CHOLMOD against an envelope LDLᵀ on the same
// block-banded matrix (a yardstick, not a backend: docs/PERFORMANCE.md, Fig. 13 section).
//
// Under the solver's block AMD order the normal-equation matrix H of a spline estimation is a band:
// a vertex's 3 × 3 block couples with the O − 1 vertices on either side (O the spline order), and
// the envelope of H (from each column's first stored row down to the diagonal) holds hardly more
// than its stored entries (Fig. 13 case: 18 507 against 18 480). Its Cholesky factor then has no fill
// outside the envelope, and a factorization that stores each column's envelope as one contiguous
// segment needs no index arithmetic: every update is a dot product of two contiguous segments.
//
// BM_BandFactorization/<backend>/<blocks>/<half-band>: backend 0 = CHOLMOD (ctopt's kCholmod
// backend, the solver's default: analyze once, then the timed factorize() of each iteration), 1 =
// the envelope LDLᵀ below, 2 = the block-band Cholesky below (fixed-size 3 × 3 blocks); 1 and 2 copy
// the matrix's values into their own storage per factorization, as a backend would have to. The
// matrix: `blocks` blocks of 3 unknowns, each block column coupled with the `half-band` block
// columns before it (O − 1: 5 for order 6), random values made diagonally dominant, fixed seed.
// Before timing, all three solve the same right-hand side and the benchmark fails (SkipWithError)
// unless the solutions agree to 1e-10 relative. Figures: docs/PERFORMANCE.md (Fig. 13 section).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <benchmark/benchmark.h>

#include "ctopt/solver/linear_solver.hpp"

namespace {

using ctopt::FactorizationStatus;
using ctopt::LinearSolverType;
using ctopt::SymmetricCscMatrix;

/// Upper CSC of a random symmetric block band, diagonally dominant (so positive definite).
SymmetricCscMatrix make_block_band(int blocks, int half_band, unsigned seed) {
  constexpr int kBlock = 3;
  const int n = blocks * kBlock;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  SymmetricCscMatrix m;
  m.n = n;
  m.col_ptr.assign(1, 0);
  std::vector<double> row_sum(static_cast<std::size_t>(n), 0.0);
  for (int j = 0; j < n; ++j) {
    const int first = std::max(0, (j / kBlock - half_band) * kBlock);
    for (int i = first; i < j; ++i) {
      const double v = uniform(rng);
      m.row_index.push_back(i);
      m.values.push_back(v);
      row_sum[static_cast<std::size_t>(i)] += std::abs(v);
      row_sum[static_cast<std::size_t>(j)] += std::abs(v);
    }
    m.row_index.push_back(j);
    m.values.push_back(0.0);  // the diagonal, set below
    m.col_ptr.push_back(static_cast<int>(m.values.size()));
  }
  for (int j = 0; j < n; ++j) {
    m.values[static_cast<std::size_t>(m.col_ptr[static_cast<std::size_t>(j) + 1] - 1)] = 1.0 + row_sum[static_cast<std::size_t>(j)];
  }
  return m;
}

/// Σ_{k = lo}^{hi − 1} a[k] b[k] in two interleaved partial sums (independent chains the compiler
/// can pack; the order is fixed).
inline double dot(const double* a, const double* b, int lo, int hi) {
  double s0 = 0.0, s1 = 0.0;
  int k = lo;
  for (; k + 1 < hi; k += 2) {
    s0 += a[k] * b[k];
    s1 += a[k + 1] * b[k + 1];
  }
  if (k < hi) s0 += a[k] * b[k];
  return s0 + s1;
}

/// H = Uᵀ D U (U unit upper triangular) with each column of U stored as the contiguous segment of
/// rows first[j] … j − 1 of its envelope.
class EnvelopeLdlt {
 public:
  explicit EnvelopeLdlt(const SymmetricCscMatrix& m) : n_(m.n) {
    first_.resize(static_cast<std::size_t>(n_));
    ptr_.assign(1, 0);
    for (int j = 0; j < n_; ++j) {
      first_[static_cast<std::size_t>(j)] = m.row_index[static_cast<std::size_t>(m.col_ptr[static_cast<std::size_t>(j)])];
      ptr_.push_back(ptr_.back() + (j - first_[static_cast<std::size_t>(j)]));
    }
    u_.resize(static_cast<std::size_t>(ptr_.back()));
    d_.resize(static_cast<std::size_t>(n_));
    inv_d_.resize(static_cast<std::size_t>(n_));
  }

  /// Returns false for a pivot that is not positive and finite.
  bool factorize(const SymmetricCscMatrix& m) {
    std::fill(u_.begin(), u_.end(), 0.0);
    for (int j = 0; j < n_; ++j) {
      const int f = first_[static_cast<std::size_t>(j)];
      for (int p = m.col_ptr[static_cast<std::size_t>(j)]; p < m.col_ptr[static_cast<std::size_t>(j) + 1] - 1; ++p) {
        u_[static_cast<std::size_t>(ptr_[static_cast<std::size_t>(j)] + m.row_index[static_cast<std::size_t>(p)] - f)] =
            m.values[static_cast<std::size_t>(p)];
      }
      d_[static_cast<std::size_t>(j)] = m.values[static_cast<std::size_t>(m.col_ptr[static_cast<std::size_t>(j) + 1] - 1)];
    }
    for (int j = 0; j < n_; ++j) {
      const int fj = first_[static_cast<std::size_t>(j)];
      double* w = u_.data() + ptr_[static_cast<std::size_t>(j)] - fj;  // w[i], i = fj … j − 1
      // w_i = h_ij − Σ_{k < i} U_ki w_k, then U_ij = w_i / D_i and D_j = h_jj − Σ U_ij w_i.
      for (int i = fj; i < j; ++i) {
        const int fi = first_[static_cast<std::size_t>(i)];
        const int lo = std::max(fi, fj);
        const double* ui = u_.data() + ptr_[static_cast<std::size_t>(i)] - fi;
        w[i] -= dot(ui, w, lo, i);
      }
      double dj = d_[static_cast<std::size_t>(j)];
      for (int i = fj; i < j; ++i) {
        const double wi = w[i];
        w[i] = wi * inv_d_[static_cast<std::size_t>(i)];  // a multiply: a division per entry would dominate
        dj -= w[i] * wi;
      }
      if (!(dj > 0.0) || !std::isfinite(dj)) return false;
      d_[static_cast<std::size_t>(j)] = dj;
      inv_d_[static_cast<std::size_t>(j)] = 1.0 / dj;
    }
    return true;
  }

  /// x = H⁻¹ b.
  void solve(const double* b, double* x) const {
    std::copy(b, b + n_, x);
    for (int j = 0; j < n_; ++j) {  // Uᵀ y = b
      const int f = first_[static_cast<std::size_t>(j)];
      const double* u = u_.data() + ptr_[static_cast<std::size_t>(j)] - f;
      x[j] -= dot(u, x, f, j);
    }
    for (int j = 0; j < n_; ++j) x[j] *= inv_d_[static_cast<std::size_t>(j)];
    for (int j = n_ - 1; j >= 0; --j) {  // U x = z
      const int f = first_[static_cast<std::size_t>(j)];
      const double* u = u_.data() + ptr_[static_cast<std::size_t>(j)] - f;
      const double xj = x[j];
      for (int k = f; k < j; ++k) x[k] -= u[k] * xj;
    }
  }

 private:
  int n_;
  std::vector<int> first_;
  std::vector<int> ptr_;
  std::vector<double> u_;
  std::vector<double> d_;
  std::vector<double> inv_d_;
};

/// H = Uᵀ U with U block upper triangular in 3 × 3 blocks, each block column J stored as its blocks
/// U_IJ, I = J − w … J (w = half_band), as fixed-size matrices: the products are unrolled 3 × 3
/// kernels, no index arithmetic inside.
class BlockBandCholesky {
 public:
  using Block = Eigen::Matrix3d;
  BlockBandCholesky(int blocks, int half_band)
      : blocks_(blocks), w_(half_band), u_(static_cast<std::size_t>(blocks) * static_cast<std::size_t>(half_band + 1)) {}

  /// From the upper CSC of a block band of exactly this shape; false if not positive definite.
  bool factorize(const SymmetricCscMatrix& m) {
    for (int j = 0; j < m.n; ++j) {
      const int J = j / 3;
      for (int p = m.col_ptr[static_cast<std::size_t>(j)]; p < m.col_ptr[static_cast<std::size_t>(j) + 1]; ++p) {
        const int i = m.row_index[static_cast<std::size_t>(p)];
        const double v = m.values[static_cast<std::size_t>(p)];
        block(i / 3, J)(i % 3, j % 3) = v;
        if (i / 3 == J) block(J, J)(j % 3, i % 3) = v;  // the diagonal block in full
      }
    }
    for (int J = 0; J < blocks_; ++J) {
      const int first = std::max(0, J - w_);
      for (int I = first; I < J; ++I) {
        Block s = block(I, J);
        for (int K = std::max(first, I - w_); K < I; ++K) s.noalias() -= block(K, I).transpose() * block(K, J);
        // U_IIᵀ U_IJ = S: forward substitution with the lower-triangular U_IIᵀ.
        block(I, J) = block(I, I).transpose().triangularView<Eigen::Lower>().solve(s);
      }
      Block s = block(J, J);
      for (int K = first; K < J; ++K) s.noalias() -= block(K, J).transpose() * block(K, J);
      Eigen::LLT<Block> llt(s);
      if (llt.info() != Eigen::Success) return false;
      block(J, J) = llt.matrixU();
    }
    return true;
  }

  /// x = H⁻¹ b.
  void solve(const double* b, double* x) const {
    const int n = 3 * blocks_;
    std::copy(b, b + n, x);
    for (int J = 0; J < blocks_; ++J) {  // Uᵀ y = b
      Eigen::Map<Eigen::Vector3d> xj(x + 3 * J);
      for (int K = std::max(0, J - w_); K < J; ++K) xj.noalias() -= block(K, J).transpose() * Eigen::Map<const Eigen::Vector3d>(x + 3 * K);
      xj = block(J, J).transpose().triangularView<Eigen::Lower>().solve(Eigen::Vector3d(xj));
    }
    for (int J = blocks_ - 1; J >= 0; --J) {  // U x = y
      Eigen::Map<Eigen::Vector3d> xj(x + 3 * J);
      xj = block(J, J).triangularView<Eigen::Upper>().solve(Eigen::Vector3d(xj));
      for (int K = std::max(0, J - w_); K < J; ++K) Eigen::Map<Eigen::Vector3d>(x + 3 * K).noalias() -= block(K, J) * xj;
    }
  }

 private:
  Block& block(int I, int J) { return u_[static_cast<std::size_t>(J) * static_cast<std::size_t>(w_ + 1) + static_cast<std::size_t>(I - J + w_)]; }
  const Block& block(int I, int J) const {
    return u_[static_cast<std::size_t>(J) * static_cast<std::size_t>(w_ + 1) + static_cast<std::size_t>(I - J + w_)];
  }
  int blocks_;
  int w_;
  std::vector<Block> u_;
};

void BM_BandFactorization(benchmark::State& state) {
  const int backend = static_cast<int>(state.range(0));
  const SymmetricCscMatrix m = make_block_band(static_cast<int>(state.range(1)), static_cast<int>(state.range(2)), 42);
  std::vector<double> b(static_cast<std::size_t>(m.n)), x_cholmod(b.size()), x_envelope(b.size()),
      x_band(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = std::sin(static_cast<double>(i) + 1.0);

  std::unique_ptr<ctopt::LinearSolver> cholmod;
  try {
    cholmod = ctopt::make_linear_solver(LinearSolverType::kCholmod);
  } catch (const std::exception& e) {
    state.SkipWithError((std::string("CHOLMOD not available: ") + e.what()).c_str());
    return;
  }
  std::string message;
  if (cholmod->analyze(m, &message) != FactorizationStatus::kSuccess ||
      cholmod->factorize(m, &message) != FactorizationStatus::kSuccess || !cholmod->solve(b.data(), x_cholmod.data(), &message)) {
    state.SkipWithError(("CHOLMOD failed: " + message).c_str());
    return;
  }
  EnvelopeLdlt ldlt(m);
  if (!ldlt.factorize(m)) {
    state.SkipWithError("envelope LDL': not positive definite");
    return;
  }
  ldlt.solve(b.data(), x_envelope.data());
  BlockBandCholesky band(static_cast<int>(state.range(1)), static_cast<int>(state.range(2)));
  if (!band.factorize(m)) {
    state.SkipWithError("block-band Cholesky: not positive definite");
    return;
  }
  band.solve(b.data(), x_band.data());
  double diff = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    diff = std::max({diff, std::abs(x_cholmod[i] - x_envelope[i]), std::abs(x_cholmod[i] - x_band[i])});
    scale = std::max(scale, std::abs(x_cholmod[i]));
  }
  if (!(diff <= 1e-10 * scale)) {
    char text[96];
    std::snprintf(text, sizeof text, "the solutions differ by %.3g relative, expected <= 1e-10", diff / scale);
    state.SkipWithError(text);
    return;
  }

  for (auto _ : state) {
    if (backend == 2) {
      benchmark::DoNotOptimize(band.factorize(m));
    } else if (backend == 1) {
      benchmark::DoNotOptimize(ldlt.factorize(m));
    } else {
      benchmark::DoNotOptimize(cholmod->factorize(m, nullptr));
    }
    benchmark::ClobberMemory();
  }
  state.counters["n"] = m.n;
  state.counters["stored_entries"] = static_cast<double>(m.values.size());
}

BENCHMARK(BM_BandFactorization)
    ->ArgNames({"backend", "blocks", "half_band"})
    ->ArgsProduct({{0, 1, 2}, {365, 3650}, {3, 5, 8}})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

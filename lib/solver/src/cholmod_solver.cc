// CHOLMOD backend: cholmod_analyze once, cholmod_factorize per iteration, cholmod_solve2 with
// reused workspaces (no allocation after the first factorization and solve).
//
// Failures: CHOLMOD's error handler (cholmod_common::error_handler) is installed and records
// CHOLMOD's own message for fatal errors (status < 0) in a thread-local string (the handler has no
// user-data pointer; a CHOLMOD call runs on the calling thread). A failed call is reported as
// FactorizationStatus::kFailure / false with a message in words: the translated status, what was
// being done, the matrix size and stored entries, and CHOLMOD's message, e.g.
//   "CHOLMOD: out of memory factorizing a 6 x 6 matrix with 15 stored entries (cholmod_factorize:
//    out of memory, status -2)".
#include <cholmod.h>

#include <cmath>
#include <cstddef>
#include <cstring>
#include <string>

#include "linear_solver_backends.hpp"

namespace ctopt::detail {
namespace {

thread_local std::string t_cholmod_error;  // CHOLMOD's message for the last fatal error on this thread

void capture_cholmod_error(int status, const char* file, int line, const char* message) {
  if (status >= 0) return;  // warnings (not positive definite, small pivots) are reported otherwise
  t_cholmod_error = std::string(message ? message : "no message") + " [" + (file ? file : "?") + ":" +
                    std::to_string(line) + "]";
}

const char* status_in_words(int status) {
  switch (status) {
    case CHOLMOD_OUT_OF_MEMORY: return "out of memory";
    case CHOLMOD_TOO_LARGE: return "problem too large (integer overflow in CHOLMOD's sizes)";
    case CHOLMOD_INVALID: return "invalid input";
    case CHOLMOD_NOT_INSTALLED: return "method not installed in this CHOLMOD build";
    case CHOLMOD_GPU_PROBLEM: return "GPU failure";
    default: return "failure";
  }
}

/// "CHOLMOD: out of memory factorizing a 6 x 6 matrix with 15 stored entries (cholmod_factorize: …, status -2)".
std::string cholmod_failure(const char* doing, const char* call, int status, std::size_t n, std::size_t nnz) {
  return std::string("CHOLMOD: ") + status_in_words(status) + " " + doing + " a " + std::to_string(n) + " x " +
         std::to_string(n) + " matrix with " + std::to_string(nnz) + " stored entries (" + call + ": " +
         (t_cholmod_error.empty() ? std::string("no message from CHOLMOD") : t_cholmod_error) + ", status " +
         std::to_string(status) + ")";
}

class CholmodSolver final : public LinearSolver {
 public:
  explicit CholmodSolver(bool always_simplicial) : always_simplicial_(always_simplicial) {
    cholmod_start(&common_);
    common_.print = 0;           // report failures through our own messages
    common_.supernodal = always_simplicial ? CHOLMOD_SIMPLICIAL : CHOLMOD_AUTO;
    // The matrix arrives already in a fill-reducing block order (detail::Program), so CHOLMOD
    // factorizes it as given: with the natural ordering a simplicial factorization of the upper
    // triangle needs no permuted copy (no allocation per factorization).
    common_.nmethods = 1;
    common_.method[0].ordering = CHOLMOD_NATURAL;
    common_.postorder = 0;
    common_.quick_return_if_not_posdef = 1;
    common_.error_handler = capture_cholmod_error;
  }
  ~CholmodSolver() override {
    if (factor_) cholmod_free_factor(&factor_, &common_);
    if (x_) cholmod_free_dense(&x_, &common_);
    if (y_) cholmod_free_dense(&y_, &common_);
    if (e_) cholmod_free_dense(&e_, &common_);
    cholmod_finish(&common_);
  }
  CholmodSolver(const CholmodSolver&) = delete;
  CholmodSolver& operator=(const CholmodSolver&) = delete;

  const char* name() const override { return always_simplicial_ ? "CHOLMOD_SIMPLICIAL" : "CHOLMOD"; }

  FactorizationStatus analyze(const SymmetricCscMatrix& m, std::string* message) override {
    set_view(m);
    if (factor_) cholmod_free_factor(&factor_, &common_);
    t_cholmod_error.clear();
    common_.status = CHOLMOD_OK;
    factor_ = cholmod_analyze(&a_, &common_);
    if (!factor_ || common_.status < CHOLMOD_OK) {
      const int status = common_.status < CHOLMOD_OK ? common_.status : CHOLMOD_INVALID;
      if (message) *message = cholmod_failure("analyzing", "cholmod_analyze", status, a_.nrow, m.values.size());
      if (factor_) cholmod_free_factor(&factor_, &common_);
      return FactorizationStatus::kFailure;
    }
    analyzed_n_ = m.n;
    analyzed_nnz_ = m.values.size();
    return FactorizationStatus::kSuccess;
  }

  FactorizationStatus factorize(const SymmetricCscMatrix& m, std::string* message) override {
    if (!factor_) {
      if (message) *message = "CHOLMOD: factorize() called without a successful analyze()";
      return FactorizationStatus::kFailure;
    }
    if (m.n == analyzed_n_ && m.values.size() != analyzed_nnz_) {
      // Same size, other pattern: CHOLMOD would factorize it against the analyzed pattern.
      if (message) {
        *message = "CHOLMOD: invalid input factorizing a " + std::to_string(m.n) + " x " + std::to_string(m.n) +
                   " matrix with " + std::to_string(m.values.size()) + " stored entries (the analyzed pattern has " +
                   std::to_string(analyzed_nnz_) + ")";
      }
      return FactorizationStatus::kFailure;
    }
    set_view(m);
    t_cholmod_error.clear();
    common_.status = CHOLMOD_OK;
    const int ok = cholmod_factorize(&a_, factor_, &common_);
    if (common_.status < CHOLMOD_OK) {
      if (message) *message = cholmod_failure("factorizing", "cholmod_factorize", common_.status, a_.nrow, m.values.size());
      return FactorizationStatus::kFailure;
    }
    if (common_.status == CHOLMOD_NOT_POSDEF) {
      if (message) {
        // factor_->minor is a column of the permuted matrix; name the original column.
        std::string column = std::to_string(factor_->minor);
        if (factor_->Perm && factor_->minor < factor_->n) {
          column = std::to_string(static_cast<const int*>(factor_->Perm)[factor_->minor]);
        }
        *message = std::string("CHOLMOD: not positive definite (") +
                   (factor_->is_super ? "supernodal" : "simplicial") + " factorization failed at column " +
                   column + " of " + std::to_string(m.n) + ")";
      }
      return FactorizationStatus::kNotPositiveDefinite;
    }
    if (!ok) {
      if (message) *message = cholmod_failure("factorizing", "cholmod_factorize", CHOLMOD_INVALID, a_.nrow, m.values.size());
      return FactorizationStatus::kFailure;
    }
    // CHOLMOD's simplicial LDL' only flags zero pivots; an indefinite matrix can factorize with
    // negative D. Check D = diag of the simplicial factor (first entry of each column).
    if (!factor_->is_ll && !factor_->is_super) {
      const int* lp = static_cast<const int*>(factor_->p);
      const double* lx = static_cast<const double*>(factor_->x);
      for (std::size_t k = 0; k < factor_->n; ++k) {
        const double d = lx[lp[k]];
        if (!(d > 0.0) || !std::isfinite(d)) {
          if (message) {
            const int column = factor_->Perm ? static_cast<const int*>(factor_->Perm)[k] : static_cast<int>(k);
            *message = "CHOLMOD: not positive definite (simplicial LDL' pivot " + std::to_string(d) +
                       " <= 0 at column " + std::to_string(column) + " of " + std::to_string(m.n) + ")";
          }
          return FactorizationStatus::kNotPositiveDefinite;
        }
      }
    }
    return FactorizationStatus::kSuccess;
  }

  bool solve(const double* b, double* x, std::string* message) override {
    if (!factor_) {
      if (message) *message = "CHOLMOD: solve() called without a successful analyze() and factorize()";
      return false;
    }
    if (!factor_->is_super && !factor_->is_ll && factor_->ordering == CHOLMOD_NATURAL) {
      solve_simplicial_ldl(b, x);
      return true;
    }
    cholmod_dense rhs{};
    rhs.nrow = a_.nrow;
    rhs.ncol = 1;
    rhs.nzmax = a_.nrow;
    rhs.d = a_.nrow;
    rhs.x = const_cast<double*>(b);
    rhs.z = nullptr;
    rhs.xtype = CHOLMOD_REAL;
    rhs.dtype = CHOLMOD_DOUBLE;
    t_cholmod_error.clear();
    common_.status = CHOLMOD_OK;
    if (!cholmod_solve2(CHOLMOD_A, factor_, &rhs, nullptr, &x_, nullptr, &y_, &e_, &common_)) {
      if (message) {
        *message = cholmod_failure("solving with", "cholmod_solve2",
                                   common_.status < CHOLMOD_OK ? common_.status : CHOLMOD_INVALID, a_.nrow, a_.nzmax);
      }
      return false;
    }
    std::memcpy(x, x_->x, sizeof(double) * a_.nrow);
    return true;
  }

  void pivots(double* d) const override {
    if (!factor_) return;
    const int* perm = static_cast<const int*>(factor_->Perm);
    const double* lx = static_cast<const double*>(factor_->x);
    const auto column = [&](std::size_t k) { return perm ? static_cast<std::size_t>(perm[k]) : k; };
    if (!factor_->is_super) {
      const int* lp = static_cast<const int*>(factor_->p);
      for (std::size_t k = 0; k < factor_->n; ++k) {
        const double v = lx[lp[k]];  // the diagonal is the first entry of each column
        d[column(k)] = factor_->is_ll ? v * v : v;
      }
      return;
    }
    // Supernodal L Lᵀ: supernode s holds columns super[s] … super[s+1]−1 as a column-major
    // nsrow × nscol block at x[px[s]] whose top square is the diagonal block.
    const int* super = static_cast<const int*>(factor_->super);
    const int* pi = static_cast<const int*>(factor_->pi);
    const int* px = static_cast<const int*>(factor_->px);
    for (std::size_t s = 0; s < factor_->nsuper; ++s) {
      const int nsrow = pi[s + 1] - pi[s];
      for (int j = 0; j < super[s + 1] - super[s]; ++j) {
        const double v = lx[px[s] + static_cast<std::ptrdiff_t>(j) * nsrow + j];
        d[column(static_cast<std::size_t>(super[s] + j))] = v * v;
      }
    }
  }

 private:
  /// x = (L D Lᵀ)⁻¹ b for a simplicial LDL' factor in the natural ordering (cholmod_solve2 allocates
  /// a workspace header on every call in this SuiteSparse version; this loop allocates nothing).
  void solve_simplicial_ldl(const double* b, double* x) const {
    const std::size_t n = factor_->n;
    const int* lp = static_cast<const int*>(factor_->p);
    const int* li = static_cast<const int*>(factor_->i);
    const int* lnz = static_cast<const int*>(factor_->nz);
    const double* lx = static_cast<const double*>(factor_->x);
    std::memcpy(x, b, sizeof(double) * n);
    for (std::size_t j = 0; j < n; ++j) {  // L y = b (unit lower triangular, column oriented)
      const double xj = x[j];
      for (int q = lp[j] + 1; q < lp[j] + lnz[j]; ++q) x[li[q]] -= lx[q] * xj;
    }
    for (std::size_t j = 0; j < n; ++j) x[j] /= lx[lp[j]];  // D z = y
    for (std::size_t j = n; j-- > 0;) {  // Lᵀ x = z
      double xj = x[j];
      for (int q = lp[j] + 1; q < lp[j] + lnz[j]; ++q) xj -= lx[q] * x[li[q]];
      x[j] = xj;
    }
  }

  void set_view(const SymmetricCscMatrix& m) {
    a_ = cholmod_sparse{};
    a_.nrow = static_cast<std::size_t>(m.n);
    a_.ncol = static_cast<std::size_t>(m.n);
    a_.nzmax = m.values.size();
    a_.p = const_cast<int*>(m.col_ptr.data());
    a_.i = const_cast<int*>(m.row_index.data());
    a_.nz = nullptr;
    a_.x = const_cast<double*>(m.values.data());
    a_.z = nullptr;
    a_.stype = 1;  // upper triangle stored
    a_.itype = CHOLMOD_INT;
    a_.xtype = CHOLMOD_REAL;
    a_.dtype = CHOLMOD_DOUBLE;
    a_.sorted = 1;
    a_.packed = 1;
  }

  cholmod_common common_{};
  bool always_simplicial_ = false;  // common_.supernodal = CHOLMOD_SIMPLICIAL (kCholmodSimplicial)
  cholmod_sparse a_{};
  cholmod_factor* factor_ = nullptr;
  cholmod_dense* x_ = nullptr;
  cholmod_dense* y_ = nullptr;
  cholmod_dense* e_ = nullptr;
  int analyzed_n_ = -1;
  std::size_t analyzed_nnz_ = 0;
};

}  // namespace

std::unique_ptr<LinearSolver> make_cholmod_solver(bool always_simplicial) {
  return std::make_unique<CholmodSolver>(always_simplicial);
}

}  // namespace ctopt::detail

// CHOLMOD backend: cholmod_analyze once, cholmod_factorize per iteration, cholmod_solve2 with
// reused workspaces (no allocation after the first factorization and solve).
#include <cholmod.h>

#include <cmath>
#include <cstring>
#include <string>

#include "ctopt/core/error.hpp"
#include "linear_solver_backends.hpp"

namespace ctopt::detail {
namespace {

class CholmodSolver final : public LinearSolver {
 public:
  CholmodSolver() {
    cholmod_start(&common_);
    common_.print = 0;           // report failures through our own messages
    common_.supernodal = CHOLMOD_AUTO;
    // The matrix arrives already in a fill-reducing block order (detail::Program), so CHOLMOD
    // factorizes it as given: with the natural ordering a simplicial factorization of the upper
    // triangle needs no permuted copy (no allocation per factorization).
    common_.nmethods = 1;
    common_.method[0].ordering = CHOLMOD_NATURAL;
    common_.postorder = 0;
    common_.quick_return_if_not_posdef = 1;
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

  const char* name() const override { return "CHOLMOD"; }

  void analyze(const SymmetricCscMatrix& m) override {
    set_view(m);
    if (factor_) cholmod_free_factor(&factor_, &common_);
    factor_ = cholmod_analyze(&a_, &common_);
    if (!factor_ || common_.status < CHOLMOD_OK) {
      throw InvalidArgument("CHOLMOD: cholmod_analyze failed with status " + std::to_string(common_.status));
    }
  }

  FactorizationStatus factorize(const SymmetricCscMatrix& m, std::string* message) override {
    set_view(m);
    const int ok = cholmod_factorize(&a_, factor_, &common_);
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
    if (!ok || common_.status < CHOLMOD_OK) {
      if (message) *message = "CHOLMOD: cholmod_factorize failed with status " + std::to_string(common_.status);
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

  void solve(const double* b, double* x) override {
    if (!factor_->is_super && !factor_->is_ll && factor_->ordering == CHOLMOD_NATURAL) {
      solve_simplicial_ldl(b, x);
      return;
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
    if (!cholmod_solve2(CHOLMOD_A, factor_, &rhs, nullptr, &x_, nullptr, &y_, &e_, &common_)) {
      throw InvalidArgument("CHOLMOD: cholmod_solve2 failed with status " + std::to_string(common_.status));
    }
    std::memcpy(x, x_->x, sizeof(double) * a_.nrow);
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
  cholmod_sparse a_{};
  cholmod_factor* factor_ = nullptr;
  cholmod_dense* x_ = nullptr;
  cholmod_dense* y_ = nullptr;
  cholmod_dense* e_ = nullptr;
};

}  // namespace

std::unique_ptr<LinearSolver> make_cholmod_solver() { return std::make_unique<CholmodSolver>(); }

}  // namespace ctopt::detail

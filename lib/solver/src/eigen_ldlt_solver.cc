// Eigen SimplicialLDLT backend (natural ordering: the matrix arrives in a fill-reducing block
// order from detail::Program), always available.
#include <cmath>
#include <cstring>
#include <string>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "ctopt/core/format.hpp"
#include "linear_solver_backends.hpp"

namespace ctopt::detail {
namespace {

class EigenLdltSolver final : public LinearSolver {
 public:
  const char* name() const override { return "EIGEN_SIMPLICIAL_LDLT"; }

  FactorizationStatus analyze(const SymmetricCscMatrix& m, std::string* message) override {
    const Eigen::Map<const Eigen::SparseMatrix<double, Eigen::ColMajor, int>> view(
        m.n, m.n, m.col_ptr.empty() ? 0 : m.col_ptr.back(), m.col_ptr.data(), m.row_index.data(), m.values.data());
    a_ = view;
    a_.makeCompressed();
    ldlt_.analyzePattern(a_);
    if (ldlt_.info() != Eigen::Success) {
      if (message) *message = "EIGEN_SIMPLICIAL_LDLT: symbolic analysis failed for " + describe(m);
      analyzed_ = false;
      return FactorizationStatus::kFailure;
    }
    x_.resize(m.n);
    analyzed_ = true;
    return FactorizationStatus::kSuccess;
  }

  FactorizationStatus factorize(const SymmetricCscMatrix& m, std::string* message) override {
    if (!analyzed_ || m.n != a_.rows() || static_cast<Eigen::Index>(m.values.size()) != a_.nonZeros()) {
      if (message) {
        *message = "EIGEN_SIMPLICIAL_LDLT: invalid input factorizing " + describe(m) +
                   (analyzed_ ? " (the analyzed pattern is " + std::to_string(a_.rows()) + " x " +
                                    std::to_string(a_.rows()) + " with " + std::to_string(a_.nonZeros()) + ")"
                              : std::string(" (no successful analyze())"));
      }
      return FactorizationStatus::kFailure;
    }
    std::memcpy(a_.valuePtr(), m.values.data(), sizeof(double) * m.values.size());
    ldlt_.factorize(a_);
    // On a zero pivot Eigen stops at that column k with D(k) = 0 (D(0..k-1) valid), so the scan
    // below finds the first failing pivot in both cases.
    const auto& d = ldlt_.vectorD();
    for (Eigen::Index i = 0; i < d.size(); ++i) {
      if (!(d(i) > 0.0) || !std::isfinite(d(i))) {
        // Map back through the fill-reducing permutation to name the original column.
        const int column = ldlt_.permutationPinv().size() ? ldlt_.permutationPinv().indices()(i) : static_cast<int>(i);
        if (message) {
          *message = "EIGEN_SIMPLICIAL_LDLT: pivot " + format_double(d(i)) + " <= 0 at column " +
                     std::to_string(column) + " of " + std::to_string(d.size()) +
                     " (not positive definite)";
        }
        return FactorizationStatus::kNotPositiveDefinite;
      }
    }
    if (ldlt_.info() != Eigen::Success) {
      if (message) *message = "EIGEN_SIMPLICIAL_LDLT: numerical failure (not positive definite)";
      return FactorizationStatus::kNotPositiveDefinite;
    }
    return FactorizationStatus::kSuccess;
  }

  bool solve(const double* b, double* x, std::string* message) override {
    if (!analyzed_) {
      if (message) *message = "EIGEN_SIMPLICIAL_LDLT: solve() called without a successful analyze() and factorize()";
      return false;
    }
    const Eigen::Map<const Eigen::VectorXd> bv(b, a_.rows());
    x_ = ldlt_.solve(bv);
    std::memcpy(x, x_.data(), sizeof(double) * static_cast<std::size_t>(x_.size()));
    return true;
  }

  void pivots(double* d) const override {
    const auto& dv = ldlt_.vectorD();
    for (Eigen::Index i = 0; i < dv.size(); ++i) {
      const int column = ldlt_.permutationPinv().size() ? ldlt_.permutationPinv().indices()(i) : static_cast<int>(i);
      d[column] = dv(i);
    }
  }

 private:
  static std::string describe(const SymmetricCscMatrix& m) {
    return "a " + std::to_string(m.n) + " x " + std::to_string(m.n) + " matrix with " +
           std::to_string(m.values.size()) + " stored entries";
  }

  bool analyzed_ = false;
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> a_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double, Eigen::ColMajor, int>, Eigen::Upper, Eigen::NaturalOrdering<int>> ldlt_;
  Eigen::VectorXd x_;
};

}  // namespace

std::unique_ptr<LinearSolver> make_eigen_ldlt_solver() { return std::make_unique<EigenLdltSolver>(); }

}  // namespace ctopt::detail

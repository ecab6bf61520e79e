// Eigen SimplicialLDLT backend (natural ordering: the matrix arrives in a fill-reducing block
// order from detail::Program), always available.
#include <cmath>
#include <cstring>
#include <string>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "linear_solver_backends.hpp"

namespace ctopt::detail {
namespace {

class EigenLdltSolver final : public LinearSolver {
 public:
  const char* name() const override { return "EIGEN_SIMPLICIAL_LDLT"; }

  void analyze(const SymmetricCscMatrix& m) override {
    const Eigen::Map<const Eigen::SparseMatrix<double, Eigen::ColMajor, int>> view(
        m.n, m.n, m.col_ptr.empty() ? 0 : m.col_ptr.back(), m.col_ptr.data(), m.row_index.data(), m.values.data());
    a_ = view;
    a_.makeCompressed();
    ldlt_.analyzePattern(a_);
    if (ldlt_.info() != Eigen::Success) throw InvalidArgument("EigenLdltSolver: symbolic analysis failed");
    x_.resize(m.n);
  }

  FactorizationStatus factorize(const SymmetricCscMatrix& m, std::string* message) override {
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

  void solve(const double* b, double* x) override {
    const Eigen::Map<const Eigen::VectorXd> bv(b, a_.rows());
    x_ = ldlt_.solve(bv);
    std::memcpy(x, x_.data(), sizeof(double) * static_cast<std::size_t>(x_.size()));
  }

 private:
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> a_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double, Eigen::ColMajor, int>, Eigen::Upper, Eigen::NaturalOrdering<int>> ldlt_;
  Eigen::VectorXd x_;
};

}  // namespace

std::unique_ptr<LinearSolver> make_eigen_ldlt_solver() { return std::make_unique<EigenLdltSolver>(); }

}  // namespace ctopt::detail

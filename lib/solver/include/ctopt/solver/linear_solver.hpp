/// \file
/// ctopt/solver/linear_solver.hpp — sparse symmetric positive-definite solvers behind one interface.
///
/// The normal-equation matrix H is stored as the UPPER triangle of a symmetric n × n matrix in
/// compressed sparse column form (CSC, row indices sorted within each column, the diagonal
/// present and last in every column). The pattern is fixed for a whole solve: analyze() runs once
/// (fill-reducing ordering and symbolic factorization, e.g. cholmod_analyze), factorize() once per
/// iteration on new values in the same pattern (numeric factorization, e.g. cholmod_factorize),
/// solve() any number of times after a successful factorize().
///
/// Failures: factorize() returns kNotPositiveDefinite when the VALUES make the matrix indefinite
/// or singular (a zero or negative pivot; more damping can fix that) and kFailure when the backend
/// itself fails (out of memory, integer overflow of its sizes, invalid input such as a pattern that
/// differs from the analyzed one; damping cannot fix that). analyze() and solve() report such
/// failures the same way. No member throws for these; the message names what failed in words
/// (for CHOLMOD: the translated status, CHOLMOD's own message, the matrix size and stored entries).
///
/// Ordering: both backends factorize the matrix in the order given (natural ordering). The solver
/// lays H out in a fill-reducing order of the variable BLOCKS (AMD on the block graph, computed
/// once per solve), so no backend needs a permuted copy of H per factorization.
///
/// Backends:
///  * kCholmod (default when built with CTOPT_WITH_CHOLMOD): SuiteSparse CHOLMOD, supernodal or
///    simplicial as CHOLMOD chooses (its supernodal module is GPL; see docs). The simplicial
///    factorization reads the upper triangle in place and allocates nothing after the first call;
///    the supernodal one (chosen by CHOLMOD for dense fill) makes one transposed copy per call.
///  * kCholmodSimplicial: CHOLMOD's simplicial L D Lᵀ whatever the fill (LGPL modules only). For
///    long, narrow-banded matrices with many small supernodes (a spline over thousands of knots) it
///    is faster than the supernodal one: Debian's CHOLMOD is built with OpenMP and opens a parallel
///    region per supernode whatever OMP_NUM_THREADS says, which costs more than the supernode's
///    arithmetic (docs/PERFORMANCE.md, "`ctopt imu` on real recordings").
///  * kEigenSimplicialLDLT: Eigen's SimplicialLDLT (MPL2), always available; used as a cross-check
///    and for builds without CHOLMOD. Eigen may allocate temporaries inside factorize().
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace ctopt {

/// Which sparse Cholesky backend to use.
enum class LinearSolverType { kCholmod, kEigenSimplicialLDLT, kCholmodSimplicial };

/// kCholmod if the library was built with CHOLMOD, else kEigenSimplicialLDLT.
LinearSolverType default_linear_solver_type();
/// True if the kCholmod backend is compiled in.
bool cholmod_available();
/// "CHOLMOD" / "EIGEN_SIMPLICIAL_LDLT" / "CHOLMOD_SIMPLICIAL".
const char* to_string(LinearSolverType type);

/// Upper triangle of a symmetric matrix in CSC form; see the header comment.
struct SymmetricCscMatrix {
  int n = 0;                  ///< dimension of the square matrix
  std::vector<int> col_ptr;   ///< n + 1 entries
  std::vector<int> row_index; ///< col_ptr[n] entries, sorted per column, row ≤ column
  std::vector<double> values; ///< col_ptr[n] entries
};

/// Result of an analysis or a numeric factorization (see the header comment).
enum class FactorizationStatus {
  kSuccess,              ///< done
  kNotPositiveDefinite,  ///< a pivot is zero, negative or not finite (depends on the values)
  kFailure,              ///< the backend failed (out of memory, too large, invalid input, …)
};

/// A sparse SPD solver with analyze-once / factorize-many.
class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  /// Backend name for reports.
  virtual const char* name() const = 0;
  /// Symbolic analysis of the pattern of `matrix` (values ignored). The pattern of every later
  /// factorize() call must be identical, and `matrix` must stay alive (backends may keep views).
  /// Returns kSuccess or kFailure (`message`, if given, says why).
  virtual FactorizationStatus analyze(const SymmetricCscMatrix& matrix, std::string* message) = 0;
  /// Numeric factorization of the current values. Never throws: returns kNotPositiveDefinite for a
  /// non-SPD matrix and kFailure for a backend failure; `message` (if given) receives details
  /// naming the first failing column ("... at column c of n") for kNotPositiveDefinite.
  virtual FactorizationStatus factorize(const SymmetricCscMatrix& matrix, std::string* message) = 0;
  /// x = H⁻¹ b after a successful factorize(); b and x have n entries and may not alias. Returns
  /// false (and a message) if the backend fails.
  virtual bool solve(const double* b, double* x, std::string* message) = 0;
  /// The n pivots of the last successful factorize() by column of the matrix: D_kk of L D Lᵀ, or
  /// L_kk² of L Lᵀ (so both kinds give the same numbers up to round-off).
  virtual void pivots(double* d) const = 0;
};

/// Creates a backend; throws ctopt::InvalidArgument for kCholmod or kCholmodSimplicial in a build
/// without CHOLMOD.
std::unique_ptr<LinearSolver> make_linear_solver(LinearSolverType type);

}  // namespace ctopt

// Internal: constructors of the linear-solver backends, and the backend factory of solve().
#pragma once

#include <functional>
#include <memory>

#include "ctopt/solver/linear_solver.hpp"

namespace ctopt::detail {

std::unique_ptr<LinearSolver> make_eigen_ldlt_solver();
#ifdef CTOPT_HAVE_CHOLMOD
/// CHOLMOD with its own choice of simplicial or supernodal (kCholmod), or always simplicial.
std::unique_ptr<LinearSolver> make_cholmod_solver(bool always_simplicial = false);
#endif

/// Makes a LinearSolver of the given type.
using LinearSolverFactory = std::function<std::unique_ptr<LinearSolver>(LinearSolverType)>;

/// The backend solve() uses: make_linear_solver(type), unless a test replaced the factory.
std::unique_ptr<LinearSolver> make_solve_linear_solver(LinearSolverType type);

/// TEST-ONLY fault-injection seam: replaces the factory used by solve() (an empty factory restores
/// make_linear_solver). Process-global and not thread-safe; production code never calls it. Tests
/// use it to wrap a real backend and provoke backend failures (e.g. a CHOLMOD error) inside solve().
void set_linear_solver_factory_for_testing(LinearSolverFactory factory);

}  // namespace ctopt::detail

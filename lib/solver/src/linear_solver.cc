#include "ctopt/solver/linear_solver.hpp"

#include <string>
#include <utility>

#include "ctopt/core/error.hpp"
#include "linear_solver_backends.hpp"

namespace ctopt {

bool cholmod_available() {
#ifdef CTOPT_HAVE_CHOLMOD
  return true;
#else
  return false;
#endif
}

LinearSolverType default_linear_solver_type() {
  return cholmod_available() ? LinearSolverType::kCholmod : LinearSolverType::kEigenSimplicialLDLT;
}

const char* to_string(LinearSolverType type) {
  switch (type) {
    case LinearSolverType::kCholmod: return "CHOLMOD";
    case LinearSolverType::kEigenSimplicialLDLT: return "EIGEN_SIMPLICIAL_LDLT";
    case LinearSolverType::kCholmodSimplicial: return "CHOLMOD_SIMPLICIAL";
  }
  return "UNKNOWN";
}

std::unique_ptr<LinearSolver> make_linear_solver(LinearSolverType type) {
  switch (type) {
    case LinearSolverType::kCholmod:
    case LinearSolverType::kCholmodSimplicial:
#ifdef CTOPT_HAVE_CHOLMOD
      return detail::make_cholmod_solver(type == LinearSolverType::kCholmodSimplicial);
#else
      throw InvalidArgument(std::string("make_linear_solver: ") + to_string(type) +
                            " was requested but this ctopt build has no CHOLMOD "
                            "(configured with CTOPT_WITH_CHOLMOD=OFF); use LinearSolverType::kEigenSimplicialLDLT");
#endif
    case LinearSolverType::kEigenSimplicialLDLT:
      return detail::make_eigen_ldlt_solver();
  }
  throw InvalidArgument("make_linear_solver: unknown LinearSolverType " + std::to_string(static_cast<int>(type)));
}

namespace detail {
namespace {
LinearSolverFactory& test_factory() {
  static LinearSolverFactory factory;
  return factory;
}
}  // namespace

std::unique_ptr<LinearSolver> make_solve_linear_solver(LinearSolverType type) {
  const LinearSolverFactory& f = test_factory();
  return f ? f(type) : make_linear_solver(type);
}

void set_linear_solver_factory_for_testing(LinearSolverFactory factory) { test_factory() = std::move(factory); }
}  // namespace detail

}  // namespace ctopt

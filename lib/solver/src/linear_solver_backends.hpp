// Internal: constructors of the linear-solver backends.
#pragma once

#include <memory>

#include "ctopt/solver/linear_solver.hpp"

namespace ctopt::detail {

std::unique_ptr<LinearSolver> make_eigen_ldlt_solver();
#ifdef CTOPT_HAVE_CHOLMOD
std::unique_ptr<LinearSolver> make_cholmod_solver();
#endif

}  // namespace ctopt::detail

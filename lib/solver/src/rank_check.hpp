// Internal: the rank report of solve() (SolverOptions::check_rank; summary.hpp says what it
// reports) and the naming of a failing pivot in the messages of a factorization.
#pragma once

#include <string>

#include "ctopt/solver/linear_solver.hpp"
#include "ctopt/solver/solver_options.hpp"
#include "ctopt/solver/summary.hpp"

namespace ctopt::detail {

class NormalEquations;
class Program;

/// "; first failing pivot at tangent coordinate k of parameter block p" if the backend's message
/// names a column ("... column c ..."), else "".
std::string failing_pivot(const Program& program, const std::string& factorization_message);

/// Factorizes the undamped H of `normal` (at the returned point) once and fills the rank fields
/// of `summary` (rank_checked, rank_deficient, reciprocal_condition_estimate, rank_message); adds
/// the time to linear_solver_time_seconds.
void check_rank(Summary& summary, const SolverOptions& options, const Program& program, NormalEquations& normal,
                LinearSolver& linear_solver);

}  // namespace ctopt::detail

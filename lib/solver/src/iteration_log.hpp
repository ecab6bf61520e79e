// Internal: the Ceres-style iteration log of solve() (SolverOptions::log): a header line, then
// one line per iteration with its cost, cost change, |g|∞, |δ|, λ and times, and a note on a
// step that was not accepted ("(rejected)", "(non-finite, rejected)", "(not PD)").
#pragma once

#include <ostream>

#include "ctopt/solver/iteration_callback.hpp"

namespace ctopt::detail {

/// The column names.
void write_log_header(std::ostream& os);
/// One iteration's line.
void write_log_line(std::ostream& os, const IterationSummary& it);

}  // namespace ctopt::detail

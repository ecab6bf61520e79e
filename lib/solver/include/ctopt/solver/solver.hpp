/// \file
/// ctopt/solver/solver.hpp — Gauss–Newton / Levenberg–Marquardt on a ctopt::Problem.
///
/// One solve:
///  1. Structure (once per solve): the variable blocks (not constant, touched by some residual)
///     are put in a fill-reducing order (AMD on the block graph) and get dense tangent offsets; per-residual storage for the weighted residual and its Jacobian
///     blocks is allocated; the block pattern of H = Σ J̃ᵀ J̃ and the map from every (residual,
///     block pair) to its place in the CSC arrays are computed; the linear solver's symbolic
///     analysis (cholmod_analyze) runs once.
///  2. Each iteration: evaluate all residual blocks (in parallel over fixed chunks, each into its
///     own storage) and apply S and the loss; assemble H and g = J̃ᵀ r̃ in place (each H block
///     column summed in a fixed order, so the bits do not depend on the thread count); factorize
///     (numeric only) and solve (H + λD) δ = −g; update each variable block with its Manifold
///     (left chart for groups); accept or reject (LM restores the copied ambient values bit for bit).
///     No allocation happens per iteration after the first (CHOLMOD backend).
///  3. Failures never leave NaN in the parameter blocks: a non-finite or failed evaluation at a
///     candidate point rejects the step (LM) or stops (GN, previous state restored); at the initial
///     point the solve stops with kInvalidInitialPoint naming the residual block; a factorization
///     that is not positive definite raises λ (LM) or stops with kLinearSolverFailure (GN).
/// See solver_options.hpp for the stopping rules and the damping update, summary.hpp for output.
#pragma once

#include "ctopt/solver/problem.hpp"
#include "ctopt/solver/solver_options.hpp"
#include "ctopt/solver/summary.hpp"

namespace ctopt {

/// Minimizes problem's cost over its variable blocks, in place; see the header comment.
/// Throws ctopt::InvalidArgument for invalid options (naming the option and value) or non-finite
/// parameter values; every numerical failure is reported in the Summary instead.
Summary solve(Problem& problem, const SolverOptions& options = {});

}  // namespace ctopt

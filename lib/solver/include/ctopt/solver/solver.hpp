/// \file
/// ctopt/solver/solver.hpp — Gauss–Newton / Levenberg–Marquardt on a ctopt::Problem.
///
/// One solve:
///  1. Structure (once per solve): the variable blocks (not constant, touched by some residual)
///     are put in a fill-reducing order (AMD on the block graph) and get dense tangent offsets; the
///     residual blocks are split into fixed chunks of 256, in band order (sorted by the first
///     variable block they touch); the block pattern of H = Σ J̃ᵀ J̃, its CSC arrays and, per
///     chunk, the partial blocks of H its residuals add to are laid out; the linear solver's
///     symbolic analysis (cholmod_analyze) runs once. Nothing is stored per residual block but its
///     variable indices and the kind of its sqrt-information.
///  2. Each iteration: factorize (numeric only) and solve (H + λD) δ = −g; update each variable
///     block with its Manifold (left chart for groups); evaluate the candidate, in parallel over
///     the chunks, applying S and the loss. After an accepted step the candidate's Jacobians are
///     evaluated in the same pass and streamed, chunk by chunk while they are in the thread's
///     scratch, into the chunk's partial blocks of H and g; after a rejected step the candidate is
///     evaluated for its cost first and its Jacobians only if it is accepted. An accepted
///     candidate's partials are summed into H and g in chunk order (the bits do not depend on the
///     thread count); a rejected one's are dropped. LM restores the copied ambient values bit for
///     bit. No allocation happens per iteration after the first (CHOLMOD backend).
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

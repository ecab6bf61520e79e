// bench/spacecraft/problem_storage.hpp — what a built ctopt::Problem and one solve of it store per
// residual block, counted from the problem's public structure (no allocator hooks), for the memory
// breakdown of the scaling benchmark (docs/PERFORMANCE.md).
//
//     const ProblemStorage s = problem_storage(problem);
//     s.jacobian_bytes_per_buffer   // Σ residual_dim × Σ tangent sizes of its variable blocks × 8
//
// Counted exactly: the evaluation buffers the solver allocates (two, the current point and the LM
// candidate: residuals, Jacobian blocks, cost, status, Jacobian pointers), the solver's per-block
// layout tables (ctopt::detail::Program), the residual-block names' heap strings, the parameter-id
// lists and the heap part of the sqrt-information matrices. Estimated from the member layout of
// ctopt::Problem (private, so by the sizes of its members' types): the per-block record itself
// (kResidualInfoBytes); and from the solver's internal layout (lib/solver/src/program.cc,
// normal_equations.cc at f3fd8fa; update the constants in problem_storage.cc when those change):
// the normal equations' per-residual scatter lists (a 24-byte Contribution per pair of variable
// blocks i ≤ j of a residual and a 24-byte GradientTerm per variable block) and two TRANSIENT
// structures of the solver's set-up: the triplet list of the fill-reducing ordering (one 16-byte
// Eigen::Triplet per ORDERED pair (i, j) of variable blocks of every residual, in a std::vector
// that grows by doubling, so up to twice that) and the per-column row lists of the block pattern (4
// bytes per pair i ≤ j, also grown by doubling). Not counted (what is left of a measured heap
// delta): the residual function objects (the expressions), the shared_ptr control blocks, malloc's
// per-allocation overhead, the normal equations and the CHOLMOD factor. Units: bytes.
#pragma once

#include <cstdint>

#include "ctopt/solver/problem.hpp"

namespace ctopt::bench {

/// Bytes of the per-residual-block storage of a problem and of one solve of it (see header).
struct ProblemStorage {
  std::int64_t residual_blocks = 0;             ///< residual blocks
  std::int64_t parameter_blocks = 0;            ///< parameter blocks
  std::int64_t block_references = 0;            ///< Σ parameter blocks per residual block
  std::int64_t jacobian_bytes_per_buffer = 0;   ///< Jacobian blocks of one EvaluationBuffer
  std::int64_t other_buffer_bytes = 0;          ///< residuals, cost, status, pointers of one buffer
  std::int64_t program_layout_bytes = 0;        ///< the solver's per-block layout tables
  std::int64_t name_heap_bytes = 0;             ///< residual-block names beyond the small-string buffer
  std::int64_t problem_record_bytes = 0;        ///< Problem's per-block record, id lists, sqrt-information
  std::int64_t normal_scatter_bytes = 0;        ///< NormalEquations' Contribution and GradientTerm lists
  std::int64_t ordering_triplet_bytes = 0;      ///< transient: the ordering's triplets (before growth slack)
  std::int64_t pattern_list_bytes = 0;          ///< transient: the block pattern's row lists (before slack)
  /// The two evaluation buffers of one solve (Jacobians + the rest).
  std::int64_t solver_buffer_bytes() const { return 2 * (jacobian_bytes_per_buffer + other_buffer_bytes); }
};

/// Counts the storage of `problem` (see header). Cost: one pass over its residual blocks.
ProblemStorage problem_storage(const Problem& problem);

}  // namespace ctopt::bench

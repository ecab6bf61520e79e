// bench/spacecraft/problem_storage.hpp — what a built ctopt::Problem and one solve of it store, for
// the memory breakdown of the scaling benchmark (docs/PERFORMANCE.md).
//
//     const ProblemStorage s = problem_storage(problem);
//     s.normal_equations_bytes   // H, g, the chunk partials and their reduction lists
//
// Measured: the solver's own structures, built here for real from the problem
// (ctopt::detail::Program and ctopt::detail::NormalEquations, lib/solver/src, as solve() builds
// them; their storage_bytes() add up the capacities of their vectors, with one thread's scratch),
// and the Problem's own tables (Problem::storage_bytes: the per-block records, the parameter-id
// lists, the stored sqrt-information matrices and namers; the stored name strings apart,
// Problem::name_storage_bytes). Not counted (what is left of a measured heap delta): the residual
// function objects (the expressions), the shared_ptr control blocks, malloc's per-allocation
// overhead and the CHOLMOD factor. Units: bytes.
#pragma once

#include <cstdint>

#include "ctopt/solver/problem.hpp"

namespace ctopt::bench {

/// Bytes of the per-residual-block storage of a problem and of one solve of it (see header).
struct ProblemStorage {
  std::int64_t residual_blocks = 0;             ///< residual blocks
  std::int64_t parameter_blocks = 0;            ///< parameter blocks
  std::int64_t block_references = 0;            ///< Σ parameter blocks per residual block
  std::int64_t program_layout_bytes = 0;        ///< the solver's layout tables and one thread's scratch
  std::int64_t normal_equations_bytes = 0;      ///< H, g, chunk slots, partials, reduction lists
  std::int64_t name_heap_bytes = 0;             ///< residual-block names stored as text
  std::int64_t problem_record_bytes = 0;        ///< the Problem's other tables: records, id lists, S, namers
};

/// Counts the storage of `problem` (see header). Cost: the solver's set-up of the problem, once.
ProblemStorage problem_storage(const Problem& problem);

}  // namespace ctopt::bench

// Internal: the two orders a solve fixes once, in the Program's set-up (program.hpp).
//
// The fill-reducing order of the variable blocks. AMD (approximate minimum degree, Amestoy,
// Davis and Duff) on the block graph, in which two variable blocks are adjacent if a residual
// block touches both. H is laid out in this order, so the linear solver factorizes the assembled
// arrays in place in the natural ordering, without a permuted copy of H per factorization
// (linear_solver.hpp). The graph is collected per evaluation chunk without repeats (consecutive
// residual blocks on the same variable blocks add nothing), so its size is that of H's block
// pattern, not Σ k² over the residual blocks of k blocks each.
//
// The evaluation order of the residual blocks ("band order"). Sorted by the first variable block
// they touch, in the order of H, then by their number of parameter blocks, then by index. A chunk
// of consecutive residual blocks then holds the readings of all sensors near one stretch of the
// band, not of one sensor over a stretch several times as long: its partials of H cover few
// variable blocks and its spline segments are shared. The middle key keeps blocks of one kind
// together, which mostly share their variable blocks (NormalEquations::accumulate_chunk sums such
// runs as groups). Residual blocks on constant blocks only come last.
#pragma once

#include <vector>

#include "ctopt/solver/problem.hpp"

namespace ctopt::detail {

class Program;

/// The fill-reducing order of the program's num_variables variable blocks, from the chunks'
/// variable lists (in the program's current numbering): order[k] is the variable placed at
/// position k of H. The identity for up to two variable blocks.
std::vector<int> fill_reducing_block_order(const Program& program, int num_variables);

/// The residual blocks of `problem` in band order (see the header comment); var_of_param: the
/// variable index of each parameter block in the order of H, −1 for a constant or untouched one.
std::vector<int> band_order(const Problem& problem, const std::vector<int>& var_of_param, int num_variables);

}  // namespace ctopt::detail

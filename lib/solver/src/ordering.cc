#include "ordering.hpp"

#include <algorithm>
#include <array>
#include <cstdint>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>

#include "program.hpp"

namespace ctopt::detail {
namespace {

/// The symmetric pattern of the block graph, both triangles and the diagonal.
Eigen::SparseMatrix<double, Eigen::ColMajor, int> block_graph(const Program& program, int num_variables) {
  std::vector<Eigen::Triplet<double, int>> entries;
  std::vector<std::int64_t> keys;
  for (int c = 0; c < program.num_chunks(); ++c) {
    const std::int64_t nvc = program.chunk_num_vars(c);
    program.chunk_pairs(c, keys);
    for (const std::int64_t key : keys) {
      const int a = program.chunk_var(c, static_cast<int>(key / nvc));
      const int b = program.chunk_var(c, static_cast<int>(key % nvc));
      entries.emplace_back(a, b, 1.0);
      if (a != b) entries.emplace_back(b, a, 1.0);
    }
  }
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> pattern(num_variables, num_variables);
  pattern.setFromTriplets(entries.begin(), entries.end());
  return pattern;
}

}  // namespace

std::vector<int> fill_reducing_block_order(const Program& program, int num_variables) {
  std::vector<int> order(static_cast<std::size_t>(num_variables));
  for (int v = 0; v < num_variables; ++v) order[static_cast<std::size_t>(v)] = v;
  if (num_variables <= 2) return order;
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> permutation;
  Eigen::AMDOrdering<int> amd;
  amd(block_graph(program, num_variables), permutation);
  // Eigen's orderings return P⁻¹ (SimplicialCholesky factorizes A(P⁻¹, P⁻¹)): indices()(k) is the
  // variable placed at position k.
  for (int k = 0; k < num_variables; ++k) order[static_cast<std::size_t>(k)] = permutation.indices()(k);
  return order;
}

std::vector<int> band_order(const Problem& problem, const std::vector<int>& var_of_param, int num_variables) {
  const int nr = problem.num_residual_blocks();
  // Key: (first variable block, number of parameter blocks, index).
  std::vector<std::array<int, 3>> keyed(static_cast<std::size_t>(nr));
  for (int r = 0; r < nr; ++r) {
    const auto blocks = problem.residual_block_parameters(ResidualBlockId{r});
    int first = num_variables;
    for (const ParameterBlockId b : blocks) {
      const int v = var_of_param[static_cast<std::size_t>(b.index)];
      if (v >= 0) first = std::min(first, v);
    }
    keyed[static_cast<std::size_t>(r)] = {first, static_cast<int>(blocks.size()), r};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<int> order(static_cast<std::size_t>(nr));
  for (int q = 0; q < nr; ++q) order[static_cast<std::size_t>(q)] = keyed[static_cast<std::size_t>(q)][2];
  return order;
}

}  // namespace ctopt::detail

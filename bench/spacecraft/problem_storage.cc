// Counts the per-block storage of bench/spacecraft/problem_storage.hpp.
#include "problem_storage.hpp"

#include <memory>
#include <string>

#include <Eigen/Core>

namespace ctopt::bench {

namespace {

/// ctopt::Problem's private per-residual-block record: function and loss (two shared_ptr), the
/// sqrt-information matrix object, the name string and three ints, padded to 8 bytes.
constexpr std::int64_t kResidualInfoBytes =
    2 * sizeof(std::shared_ptr<const void>) + sizeof(Eigen::MatrixXd) + sizeof(std::string) + 16;
/// detail::Program per residual block (ResidualLayout: dim, first, num_blocks, int64 offset) and per
/// (residual, parameter block): parameter pointer, variable index, tangent size, Jacobian offset.
constexpr std::int64_t kLayoutPerBlock = 24;
constexpr std::int64_t kLayoutPerReference = sizeof(const double*) + 4 + 4 + 8;
/// EvaluationBuffer per residual block (cost, status) and per reference (Jacobian pointer).
constexpr std::int64_t kBufferPerBlock = sizeof(double) + 1;
constexpr std::int64_t kBufferPerReference = sizeof(double*);
/// NormalEquations: Contribution {int64, int64, int} and GradientTerm {int64, int64, int}, padded.
constexpr std::int64_t kContributionBytes = 24;
constexpr std::int64_t kGradientTermBytes = 24;
/// Program's ordering: Eigen::Triplet<double, int> {int, int, double}; the pattern's row lists: int.
constexpr std::int64_t kTripletBytes = 16;
constexpr std::int64_t kPatternEntryBytes = 4;
/// The capacity libstdc++ keeps inside std::string (no heap below it).
constexpr std::size_t kSmallString = 15;

}  // namespace

ProblemStorage problem_storage(const Problem& problem) {
  ProblemStorage s;
  s.residual_blocks = problem.num_residual_blocks();
  s.parameter_blocks = problem.num_parameter_blocks();
  for (int r = 0; r < problem.num_residual_blocks(); ++r) {
    const ResidualBlockId id{r};
    const std::int64_t dim = problem.residual_block_dim(id);
    std::int64_t tangent = 0, variables = 0;
    const auto blocks = problem.residual_block_parameters(id);
    for (const ParameterBlockId p : blocks) {
      if (!problem.is_parameter_block_constant(p)) {
        tangent += problem.parameter_block_tangent_size(p);
        ++variables;
      }
    }
    const std::int64_t pairs = variables * (variables + 1) / 2;
    s.normal_scatter_bytes += pairs * kContributionBytes + variables * kGradientTermBytes;
    s.ordering_triplet_bytes += variables * variables * kTripletBytes;
    s.pattern_list_bytes += pairs * kPatternEntryBytes;
    const auto refs = static_cast<std::int64_t>(blocks.size());
    s.block_references += refs;
    s.jacobian_bytes_per_buffer += dim * tangent * static_cast<std::int64_t>(sizeof(double));
    s.other_buffer_bytes += dim * static_cast<std::int64_t>(sizeof(double)) + kBufferPerBlock + refs * kBufferPerReference;
    s.program_layout_bytes += kLayoutPerBlock + refs * kLayoutPerReference;
    const std::string& name = problem.residual_block_name(id);
    if (name.capacity() > kSmallString) s.name_heap_bytes += static_cast<std::int64_t>(name.capacity()) + 1;
    s.problem_record_bytes += kResidualInfoBytes + refs * static_cast<std::int64_t>(sizeof(ParameterBlockId)) +
                              problem.residual_block_sqrt_information(id).size() * static_cast<std::int64_t>(sizeof(double));
  }
  return s;
}

}  // namespace ctopt::bench

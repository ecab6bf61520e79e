// Counts the per-block storage of bench/spacecraft/problem_storage.hpp.
#include "problem_storage.hpp"

#include <memory>
#include <string>

#include <Eigen/Core>

#include "normal_equations.hpp"  // lib/solver/src
#include "program.hpp"           // lib/solver/src
#include "thread_pool.hpp"       // lib/solver/src

namespace ctopt::bench {

namespace {

/// ctopt::Problem's private per-residual-block record: function, loss and sqrt-information (three
/// shared_ptr), the name string and three ints, padded to 8 bytes.
constexpr std::int64_t kResidualInfoBytes = 3 * sizeof(std::shared_ptr<const void>) + sizeof(std::string) + 16;
/// The capacity libstdc++ keeps inside std::string (no heap below it).
constexpr std::size_t kSmallString = 15;

}  // namespace

ProblemStorage problem_storage(const Problem& problem) {
  ProblemStorage s;
  s.residual_blocks = problem.num_residual_blocks();
  s.parameter_blocks = problem.num_parameter_blocks();
  const Eigen::MatrixXd* previous_sqrt_information = nullptr;  // blocks in a row with equal S share it
  for (int r = 0; r < problem.num_residual_blocks(); ++r) {
    const ResidualBlockId id{r};
    const auto refs = static_cast<std::int64_t>(problem.residual_block_parameters(id).size());
    s.block_references += refs;
    const std::string& name = problem.residual_block_name(id);
    if (name.capacity() > kSmallString) s.name_heap_bytes += static_cast<std::int64_t>(name.capacity()) + 1;
    s.problem_record_bytes += kResidualInfoBytes + refs * static_cast<std::int64_t>(sizeof(ParameterBlockId));
    const Eigen::MatrixXd& sqrt_information = problem.residual_block_sqrt_information(id);
    if (&sqrt_information != previous_sqrt_information && sqrt_information.size() != 0) {
      s.problem_record_bytes += static_cast<std::int64_t>(sizeof(Eigen::MatrixXd)) +
                                sqrt_information.size() * static_cast<std::int64_t>(sizeof(double));
    }
    previous_sqrt_information = &sqrt_information;
  }
  // The solver's structures, as solve() builds them (one thread's scratch: after an evaluation).
  detail::Program program(problem);
  detail::ThreadPool pool(1);
  if (program.num_variables() > 0) {
    detail::NormalEquations normal(program);
    (void)program.evaluate(nullptr, pool);
    s.normal_equations_bytes = normal.storage_bytes();
  }
  s.program_layout_bytes = program.storage_bytes();
  return s;
}

}  // namespace ctopt::bench

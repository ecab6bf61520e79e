// Counts the per-block storage of bench/spacecraft/problem_storage.hpp.
#include "problem_storage.hpp"

#include "normal_equations.hpp"  // lib/solver/src
#include "program.hpp"           // lib/solver/src
#include "thread_pool.hpp"       // lib/solver/src

namespace ctopt::bench {

ProblemStorage problem_storage(const Problem& problem) {
  ProblemStorage s;
  s.residual_blocks = problem.num_residual_blocks();
  s.parameter_blocks = problem.num_parameter_blocks();
  for (int r = 0; r < problem.num_residual_blocks(); ++r) {
    s.block_references += static_cast<std::int64_t>(problem.residual_block_parameters(ResidualBlockId{r}).size());
  }
  s.name_heap_bytes = problem.name_storage_bytes();
  s.problem_record_bytes = problem.storage_bytes() - s.name_heap_bytes;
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

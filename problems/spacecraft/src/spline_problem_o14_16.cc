// SplineAttitudeProblem<O> (ctopt/spacecraft/spline_problem.hpp) for O = 14, 15, 16 (one translation unit per
// three orders keeps the template-heavy build parallel).
#include "spline_problem_impl.hpp"

namespace ctopt::spacecraft {
template class SplineAttitudeProblem<14>;
template class SplineAttitudeProblem<15>;
template class SplineAttitudeProblem<16>;
}  // namespace ctopt::spacecraft

// SplineAttitudeProblem<O> (ctopt/spacecraft/spline_problem.hpp) for O = 11, 12, 13 (one translation unit per
// three orders keeps the template-heavy build parallel).
#include "spline_problem_impl.hpp"

namespace ctopt::spacecraft {
template class SplineAttitudeProblem<11>;
template class SplineAttitudeProblem<12>;
template class SplineAttitudeProblem<13>;
}  // namespace ctopt::spacecraft

// SplineAttitudeProblem<O> (ctopt/spacecraft/spline_problem.hpp) for O = 2, 3, 4 (one translation unit per
// three orders keeps the template-heavy build parallel).
#include "spline_problem_impl.hpp"

namespace ctopt::spacecraft {
template class SplineAttitudeProblem<2>;
template class SplineAttitudeProblem<3>;
template class SplineAttitudeProblem<4>;
}  // namespace ctopt::spacecraft

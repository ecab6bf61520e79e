// SplineAttitudeProblem<O> (ctopt/spacecraft/spline_problem.hpp) for O = 5, 6, 7 (one translation unit per
// three orders keeps the template-heavy build parallel).
#include "spline_problem_impl.hpp"

namespace ctopt::spacecraft {
template class SplineAttitudeProblem<5>;
template class SplineAttitudeProblem<6>;
template class SplineAttitudeProblem<7>;
}  // namespace ctopt::spacecraft

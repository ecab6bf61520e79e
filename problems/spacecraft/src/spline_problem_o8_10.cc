// SplineAttitudeProblem<O> (ctopt/spacecraft/spline_problem.hpp) for O = 8, 9, 10 (one translation unit per
// three orders keeps the template-heavy build parallel).
#include "spline_problem_impl.hpp"

namespace ctopt::spacecraft {
template class SplineAttitudeProblem<8>;
template class SplineAttitudeProblem<9>;
template class SplineAttitudeProblem<10>;
}  // namespace ctopt::spacecraft

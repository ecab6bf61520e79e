// The Ceres autodiff functors of the side-by-side benchmark at spline order 4 (ceres_functors.hpp),
// in their own translation unit to keep compile times and memory per file small.
#include "ceres_functors.hpp"

namespace ctopt::bench {
template void add_ceres_residuals<4>(CeresSplineProblem&, const SideBySideProblem&);
}  // namespace ctopt::bench

// Explicit instantiations of LieSpline<SE3, O> for O = 2 … 9 (see lie_spline.hpp).
#include "ctopt/spline/lie_spline_impl.hpp"

namespace ctopt {
template class LieSpline<SE3, 2>;
template class LieSpline<SE3, 3>;
template class LieSpline<SE3, 4>;
template class LieSpline<SE3, 5>;
template class LieSpline<SE3, 6>;
template class LieSpline<SE3, 7>;
template class LieSpline<SE3, 8>;
template class LieSpline<SE3, 9>;
}  // namespace ctopt

// Explicit instantiations of LieSpline<R3, O> for O = 2 … 9 (see lie_spline.hpp).
#include "ctopt/spline/lie_spline_impl.hpp"

namespace ctopt {
template class LieSpline<R3, 2>;
template class LieSpline<R3, 3>;
template class LieSpline<R3, 4>;
template class LieSpline<R3, 5>;
template class LieSpline<R3, 6>;
template class LieSpline<R3, 7>;
template class LieSpline<R3, 8>;
template class LieSpline<R3, 9>;
}  // namespace ctopt

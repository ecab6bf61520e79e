// Explicit instantiations of LieSpline<R3, O> for O = 10 … 16 (see lie_spline.hpp).
#include "ctopt/spline/lie_spline_impl.hpp"

namespace ctopt {
template class LieSpline<R3, 10>;
template class LieSpline<R3, 11>;
template class LieSpline<R3, 12>;
template class LieSpline<R3, 13>;
template class LieSpline<R3, 14>;
template class LieSpline<R3, 15>;
template class LieSpline<R3, 16>;
}  // namespace ctopt

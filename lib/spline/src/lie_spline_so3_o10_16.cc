// Explicit instantiations of LieSpline<SO3, O> for O = 10 … 16 (see lie_spline.hpp).
#include "ctopt/spline/lie_spline_impl.hpp"

namespace ctopt {
template class LieSpline<SO3, 10>;
template class LieSpline<SO3, 11>;
template class LieSpline<SO3, 12>;
template class LieSpline<SO3, 13>;
template class LieSpline<SO3, 14>;
template class LieSpline<SO3, 15>;
template class LieSpline<SO3, 16>;
}  // namespace ctopt

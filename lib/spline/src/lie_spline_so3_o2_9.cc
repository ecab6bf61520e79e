// Explicit instantiations of LieSpline<SO3, O> for O = 2 … 9 (see lie_spline.hpp).
#include "ctopt/spline/lie_spline_impl.hpp"

namespace ctopt {
template class LieSpline<SO3, 2>;
template class LieSpline<SO3, 3>;
template class LieSpline<SO3, 4>;
template class LieSpline<SO3, 5>;
template class LieSpline<SO3, 6>;
template class LieSpline<SO3, 7>;
template class LieSpline<SO3, 8>;
template class LieSpline<SO3, 9>;
}  // namespace ctopt

// Explicit instantiations of LieSpline<SE3, O> for O = 10 … 16 (see lie_spline.hpp).
#include "ctopt/spline/lie_spline_impl.hpp"

namespace ctopt {
template class LieSpline<SE3, 10>;
template class LieSpline<SE3, 11>;
template class LieSpline<SE3, 12>;
template class LieSpline<SE3, 13>;
template class LieSpline<SE3, 14>;
template class LieSpline<SE3, 15>;
template class LieSpline<SE3, 16>;
}  // namespace ctopt

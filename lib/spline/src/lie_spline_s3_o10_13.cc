// Explicit instantiations of LieSpline<S3, O> for O = 10 … 13 (see lie_spline.hpp).
#include "ctopt/spline/lie_spline_impl.hpp"

namespace ctopt {
template class LieSpline<S3, 10>;
template class LieSpline<S3, 11>;
template class LieSpline<S3, 12>;
template class LieSpline<S3, 13>;
}  // namespace ctopt

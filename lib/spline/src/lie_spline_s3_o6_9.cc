// Explicit instantiations of LieSpline<S3, O> for O = 6 … 9 (see lie_spline.hpp).
#include "ctopt/spline/lie_spline_impl.hpp"

namespace ctopt {
template class LieSpline<S3, 6>;
template class LieSpline<S3, 7>;
template class LieSpline<S3, 8>;
template class LieSpline<S3, 9>;
}  // namespace ctopt

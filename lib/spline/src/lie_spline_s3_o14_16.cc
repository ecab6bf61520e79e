// Explicit instantiations of LieSpline<S3, O> for O = 14 … 16 (see lie_spline.hpp).
#include "ctopt/spline/lie_spline_impl.hpp"

namespace ctopt {
template class LieSpline<S3, 14>;
template class LieSpline<S3, 15>;
template class LieSpline<S3, 16>;
}  // namespace ctopt

// Explicit instantiations of LieSpline<S3, O> for O = 2 … 5 (see lie_spline.hpp).
#include "ctopt/spline/lie_spline_impl.hpp"

namespace ctopt {
template class LieSpline<S3, 2>;
template class LieSpline<S3, 3>;
template class LieSpline<S3, 4>;
template class LieSpline<S3, 5>;
}  // namespace ctopt

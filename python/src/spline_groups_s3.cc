// python/src/spline_groups_s3.cc — TypedSplineHandle<S3> (spline_handle_impl.hpp); the LieSpline<S3, O>
// themselves are compiled into ctopt::spline.
#include "spline_handle_impl.hpp"

namespace ctopt::python {

CTOPT_PYTHON_SPLINE_GROUP(, S3)

std::shared_ptr<SplineHandle> wrap_spline(AnySpline<S3> spline) {
  return std::make_shared<TypedSplineHandle<S3>>(std::move(spline));
}

}  // namespace ctopt::python

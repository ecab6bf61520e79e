// python/src/spline_groups_so3_se3_r3.cc — TypedSplineHandle<G> (spline_handle_impl.hpp) for SO3,
// SE3 and R3, whose LieSpline<G, O> are compiled into ctopt::spline.
#include "spline_handle_impl.hpp"

namespace ctopt::python {

CTOPT_PYTHON_SPLINE_GROUP(, SO3)
CTOPT_PYTHON_SPLINE_GROUP(, SE3)
CTOPT_PYTHON_SPLINE_GROUP(, Rn<3>)

}  // namespace ctopt::python

// python/src/spline_groups_r8_9.cc — TypedSplineHandle<Rn<n>> (spline_handle_impl.hpp) and
// LieSpline<Rn<n>, O> for O = 2 … 16, for n = 8, 9 (the library compiles only R3).
#include "ctopt/spline/lie_spline_impl.hpp"
#include "spline_handle_impl.hpp"

namespace ctopt::python {

CTOPT_PYTHON_SPLINE_GROUP(, Rn<8>)
CTOPT_PYTHON_SPLINE_GROUP(, Rn<9>)

}  // namespace ctopt::python

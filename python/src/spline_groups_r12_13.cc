// python/src/spline_groups_r12_13.cc — TypedSplineHandle<Rn<n>> (spline_handle_impl.hpp) and
// LieSpline<Rn<n>, O> for O = 2 … 16, for n = 12, 13 (the library compiles only R3).
#include "ctopt/spline/lie_spline_impl.hpp"
#include "spline_handle_impl.hpp"

namespace ctopt::python {

CTOPT_PYTHON_SPLINE_GROUP(, Rn<12>)
CTOPT_PYTHON_SPLINE_GROUP(, Rn<13>)

}  // namespace ctopt::python

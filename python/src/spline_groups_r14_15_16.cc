// python/src/spline_groups_r14_15_16.cc — TypedSplineHandle<Rn<n>> (spline_handle_impl.hpp) and
// LieSpline<Rn<n>, O> for O = 2 … 16, for n = 14, 15, 16 (the library compiles only R3).
#include "ctopt/spline/lie_spline_impl.hpp"
#include "spline_handle_impl.hpp"

namespace ctopt::python {

CTOPT_PYTHON_SPLINE_GROUP(, Rn<14>)
CTOPT_PYTHON_SPLINE_GROUP(, Rn<15>)
CTOPT_PYTHON_SPLINE_GROUP(, Rn<16>)

}  // namespace ctopt::python

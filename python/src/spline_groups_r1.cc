// python/src/spline_groups_r1.cc — TypedSplineHandle<Rn<1>> (spline_handle_impl.hpp) and
// LieSpline<Rn<1>, O> for O = 2 … 16 (the library compiles only R3): with R3 the blocks of every Rⁿ
// spline (rn_spline_handle.hpp).
#include "ctopt/spline/lie_spline_impl.hpp"
#include "spline_handle_impl.hpp"

namespace ctopt::python {

CTOPT_PYTHON_SPLINE_GROUP(, Rn<1>)

}  // namespace ctopt::python

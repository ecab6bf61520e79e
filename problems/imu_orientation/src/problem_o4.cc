// WindowProblem<4> (src/window_problem.hpp): one order per translation unit keeps the
// template-heavy build parallel.
#include "window_problem_impl.hpp"

namespace ctopt::imu::detail {
template class WindowProblem<4>;
template WindowSolution solve_window_order<4>(const WindowInput&, const ImuSettings&);
}  // namespace ctopt::imu::detail

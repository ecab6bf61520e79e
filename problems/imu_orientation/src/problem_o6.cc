// WindowProblem<6> (src/window_problem.hpp): one order per translation unit keeps the
// template-heavy build parallel.
#include "window_problem_impl.hpp"

namespace ctopt::imu::detail {
template class WindowProblem<6>;
template WindowSolution solve_window_order<6>(const WindowInput&, const ImuSettings&);
}  // namespace ctopt::imu::detail

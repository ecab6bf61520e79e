// python/src/bindings.hpp — the parts of the extension module ctopt._ctopt (module.cc), one
// function per file.
#pragma once

#include <pybind11/pybind11.h>

namespace ctopt::python {

/// The exception types and their translation (errors.cc).
void bind_errors(pybind11::module_& m);
/// ctopt.Spline and the knot helpers (spline_binding.cc).
void bind_spline(pybind11::module_& m);
/// ctopt._ctopt.spacecraft, wrapped by ctopt/spacecraft.py (spacecraft_binding.cc).
void bind_spacecraft(pybind11::module_& m);
/// ctopt._ctopt.imu, wrapped by ctopt/imu.py (imu_binding.cc).
void bind_imu(pybind11::module_& m);
/// ctopt._ctopt._bench, the C++ timings of python/bench/overhead.py (bench_binding.cc).
void bind_bench(pybind11::module_& m);

}  // namespace ctopt::python

// python/src/module.cc — the extension module ctopt._ctopt. The package ctopt (python/ctopt/)
// re-exports it with the pure-Python layer; docs/PYTHON.md describes the whole.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "ctopt/core/version.hpp"

PYBIND11_MODULE(_ctopt, m) {
  // The docstrings start with their own signature lines, in Python's types (numpy arrays, str
  // lists), instead of pybind11's C++-flavoured ones.
  pybind11::options options;
  options.disable_function_signatures();
  m.doc() = "The compiled part of the package ctopt (import ctopt, not this module).";
  m.attr("__version__") = ctopt::version();
  ctopt::python::bind_errors(m);
  ctopt::python::bind_spline(m);
  pybind11::module_ spacecraft =
      m.def_submodule("spacecraft", "Compiled part of ctopt.spacecraft (use ctopt.spacecraft).");
  ctopt::python::bind_spacecraft(spacecraft);
  pybind11::module_ imu = m.def_submodule("imu", "Compiled part of ctopt.imu (use ctopt.imu).");
  ctopt::python::bind_imu(imu);
  pybind11::module_ bench =
      m.def_submodule("_bench", "C++ timings for python/bench/overhead.py (internal; docs/PERFORMANCE.md).");
  ctopt::python::bind_bench(bench);
}

// python/src/bench_binding.cc — ctopt._ctopt._bench: the C++ side of the binding-overhead benchmark
// (python/bench/overhead.py, docs/PERFORMANCE.md "Python bindings"). Each function times, without
// the GIL, the C++ call that the corresponding Python call wraps, so that the script can put the two
// side by side: per repeat the wall time (std::chrono::steady_clock) and the process's CPU time
// (CLOCK_PROCESS_CPUTIME_ID, which other processes on a loaded machine do not inflate):
//
//   evaluate_seconds   SplineHandle::evaluate (the loop behind ctopt.Spline.evaluate) into freshly
//                      allocated, uninitialized buffers, as the binding's numpy.empty-like arrays;
//   estimate_seconds   Estimator::estimate on the readings simulate() gives for the seed, with the
//                      settings of the experiment (what ctopt.spacecraft.estimate runs).
#include <chrono>
#include <ctime>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "ctopt/experiments/spacecraft/experiment.hpp"
#include "ctopt/spacecraft/estimator.hpp"
#include "ctopt/spacecraft/simulation.hpp"
#include "spline_handle.hpp"

namespace ctopt::python {

namespace py = pybind11;
namespace sc = ctopt::spacecraft;

namespace {

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// (wall, CPU) seconds of one call of f.
template <class F>
std::pair<double, double> timed(F&& f) {
  const double cpu_start = cpu_seconds();
  const auto start = std::chrono::steady_clock::now();
  f();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return {wall, cpu_seconds() - cpu_start};
}

std::vector<std::pair<double, double>> evaluate_seconds(const SplineHandle& spline, const py::object& times_object,
                                     const std::vector<std::string>& names, int repeats) {
  const DoubleArray times = vector_argument(times_object, "times");
  std::vector<Quantity> what;
  for (const std::string& n : names) what.push_back(parse_quantity(n));
  const auto n = static_cast<std::size_t>(times.size());
  std::vector<std::pair<double, double>> seconds;
  py::gil_scoped_release release;
  for (int r = 0; r < repeats; ++r)
    seconds.push_back(timed([&] {
      std::vector<std::unique_ptr<double[]>> buffers;
      std::vector<double*> out;
      for (Quantity q : what) {
        buffers.emplace_back(new double[n * static_cast<std::size_t>(spline.columns(q))]);
        out.push_back(buffers.back().get());
      }
      spline.evaluate(values(times), what, out);
    }));
  return seconds;
}

std::vector<std::pair<double, double>> estimate_seconds(const sc::ExperimentConfig& config, std::uint64_t seed, const std::string& name,
                                     int repeats) {
  const sc::ExperimentConfig point = sc::point_config(config, 0);
  py::gil_scoped_release release;
  const sc::SimulatedData data = sc::simulate(sc::simulation_config(point), seed);
  sc::EstimatorSettings settings = sc::estimator_settings(point, data);
  settings.uncertainty_window = data.readings.duration;  // as ctopt.spacecraft.estimate computes σ
  std::vector<std::pair<double, double>> seconds;
  for (int r = 0; r < repeats; ++r) {
    sc::EstimateResult result;
    seconds.push_back(timed([&] { result = sc::make_estimator(name)->estimate(data.readings, settings); }));
    if (!result.converged) throw InvalidArgument("estimate_seconds: " + name + " did not converge: " + result.message);
  }
  return seconds;
}

}  // namespace

void bind_bench(py::module_& m) {
  m.def("evaluate_seconds", &evaluate_seconds, py::arg("spline"), py::arg("times"), py::arg("what"),
        py::arg("repeats"), "(wall, CPU) time of each of `repeats` C++ evaluations, s.");
  m.def("estimate_seconds", &estimate_seconds, py::arg("config"), py::arg("seed"), py::arg("estimator"),
        py::arg("repeats"), "(wall, CPU) time of each of `repeats` C++ estimates of the seed's readings, s.");
}

}  // namespace ctopt::python

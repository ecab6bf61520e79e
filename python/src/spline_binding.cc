// python/src/spline_binding.cc — ctopt.Spline: Lie-group B-splines of every group of the spline
// file format and every order 2 … 16 (spline_handle.hpp), and ctopt.uniform_knots.
#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/core/json.hpp"
#include "errors.hpp"
#include "spline_handle.hpp"

namespace ctopt::python {

namespace py = pybind11;

namespace {

constexpr const char* kSplineDoc = R"(A Lie-group B-spline g(t) of order O (degree O - 1), the cumulative spline of Eq. (12).

Spline(group, order, knots, control_vertices)

group             "S3" (unit quaternions q_BI as [x, y, z, w], vector part first), "SO3"
                  (rotation matrices, 9 numbers column-major), "SE3" (4 x 4 transforms,
                  16 numbers column-major) or "R1" ... "R16" (points x of R^n)
order             O, an integer 2 ... 16
knots             all I knots t_1 ... t_I, shape (I,), finite and nondecreasing (non-uniform
                  spacing and repeated knots allowed), I >= 2 O; the unit of time is the
                  knots' unit (s everywhere in ctopt)
control_vertices  the K = I - O vertices, shape (K, n) with n numbers per vertex as above
                  (S3 4, SO3 9, SE3 16, Rn n; for R1 also shape (K,))

The spline is defined on [t_min, t_max] = [t_O, t_{I-O+1}]. The same checks as the spline
file format apply (unit quaternions within 1e-8, orthonormal rotations within 1e-8, ...) and
raise ValueError naming the vertex and the problem. Values are numpy arrays in these file
coordinates; Spline.save / Spline.load write and read the spline file of `ctopt eval`.)";

constexpr const char* kEvaluateDoc = R"(evaluate(times, what="value") -> numpy.ndarray | dict[str, numpy.ndarray]

Evaluates the spline at many times in one call (the loop runs in C++, without the GIL).

times  shape (N,) (or a scalar), in the knots' unit of time (s), each in [t_min, t_max]
what   one quantity name (the result is an array), or a list of names (the result is a
       dict name -> array, in the given order); default "value":
         "value"           g(t): shape (N, n), n = 4 (S3: qx, qy, qz, qw), 9 (SO3), 16
                           (SE3), or n (Rn), as in the spline file
         "omega_body"      S3 only: omega_b = -2 W(dq/dt q^-1), rad/s, shape (N, 3) (Eq. 36)
         "omega_inertial"  S3 only: omega_a = -2 W(q^-1 dq/dt), rad/s, shape (N, 3) (Eq. 35)
         "alpha_body"      S3 only: alpha_b = d omega_b/dt, rad/s^2, shape (N, 3) (Eq. 37)
         "derivative_1", "derivative_2", "derivative_3"
                           d^k g/dt^k in the same coordinates as "value" (per s^k),
                           shape (N, n) (Eq. 15-17)
       (q = q_BI maps inertial to body coordinates, docs/CONVENTIONS.md.)
For a scalar time each array has one dimension less. The numbers are the ones `ctopt eval`
prints for the same spline file and times, bit for bit. A time outside [t_min, t_max] or not
finite, an unknown name or an S3-only quantity on another group raises ValueError.)";

constexpr const char* kFitDoc = R"(fit(group, order, knots, times, samples, accel_penalty=1e4, associate_signs=True) -> Spline

The initialization fit of Section III.G: a spline through samples g_k at times tau_k.

group, order, knots  as for Spline(...); the samples' times must lie in the valid range
times                tau_k, shape (N,), nondecreasing, s
samples              g_k in file coordinates, shape (N, n) (S3: [x, y, z, w] unit quaternions,
                     either sign: they are sign-associated first, Section III.K)
accel_penalty        lambda >= 0, the weight of the integral of |d^2 g_add/dt^2|^2 against the
                     squared errors (units: s^3 for samples in s; default 1e4, the paper's, for
                     1 Hz data over hours; docs/GUIDE.md discusses the choice)
associate_signs      S3 only: apply the sign association first (default True)

Fits the ambient B-spline by linear least squares with the acceleration penalty, projects its
control points into the group and returns that Spline. Raises ValueError for samples that are
not in the group (naming the row), times out of range or unsorted, or a singular system.)";

SplineFile file_from_arguments(const std::string& group, int order, const py::handle& knots,
                               const py::handle& control_vertices) {
  SplineFile file;
  file.group = group;
  file.order = order;
  const DoubleArray k = vector_argument(knots, "knots");
  file.knots.assign(k.data(), k.data() + k.size());
  DoubleArray v = as_double_array(control_vertices, "control_vertices");
  if (v.ndim() == 1 && group == "R1") v = v.reshape({v.shape(0), py::ssize_t{1}});
  if (v.ndim() != 2)
    throw InvalidArgument("control_vertices: expected shape (K, n) (n numbers per vertex), got " + shape_text(v));
  for (py::ssize_t r = 0; r < v.shape(0); ++r)
    file.control_vertices.emplace_back(v.data() + r * v.shape(1), v.data() + (r + 1) * v.shape(1));
  return file;
}

/// The quantities of `what` and whether it was a single name.
std::pair<std::vector<Quantity>, bool> parse_what(const py::handle& what) {
  if (py::isinstance<py::str>(what)) return {{parse_quantity(what.cast<std::string>())}, true};
  std::vector<Quantity> out;
  if (!py::isinstance<py::sequence>(what))
    throw InvalidArgument("what: expected a quantity name or a list of names, got " +
                          std::string(py::str(py::type::of(what).attr("__name__"))));
  for (const py::handle item : what) {
    if (!py::isinstance<py::str>(item))
      throw InvalidArgument("what: expected quantity names (str), got " +
                            std::string(py::str(py::type::of(item).attr("__name__"))));
    out.push_back(parse_quantity(item.cast<std::string>()));
  }
  if (out.empty()) throw InvalidArgument("what: empty list, expected at least one quantity name");
  return {out, false};
}

py::object evaluate(const SplineHandle& spline, const py::handle& times_object, const py::handle& what_object) {
  const DoubleArray times = vector_argument(times_object, "times", -1, true);
  const bool scalar_time = times.ndim() == 0;
  const auto [what, single] = parse_what(what_object);
  const auto n = static_cast<py::ssize_t>(times.size());
  std::vector<DoubleArray> results;
  std::vector<double*> out;
  for (Quantity q : what) {
    const py::ssize_t c = spline.columns(q);
    results.push_back(scalar_time ? new_array({c}) : new_array({n, c}));
    out.push_back(results.back().mutable_data());
  }
  {
    py::gil_scoped_release release;
    spline.evaluate(values(times), what, out);
  }
  if (single) return std::move(results.front());
  py::dict d;
  for (std::size_t k = 0; k < what.size(); ++k)
    d[py::str(quantity_names()[static_cast<std::size_t>(what[k])])] = std::move(results[k]);
  return d;
}

std::string repr(const SplineHandle& s) {
  return "ctopt.Spline(group='" + std::string(s.group()) + "', order=" + std::to_string(s.order()) + ", " +
         std::to_string(s.num_control_vertices()) + " control vertices, " + std::to_string(s.knots().num_knots()) +
         " knots, valid on [" + format_double(s.knots().t_min()) + ", " + format_double(s.knots().t_max()) + "])";
}

}  // namespace

void bind_spline(py::module_& m) {
  std::vector<std::string> groups = spline_groups();
  m.attr("SPLINE_GROUPS") = py::tuple(py::cast(groups));
  m.attr("QUANTITIES") = py::tuple(py::cast(quantity_names()));
  m.attr("MIN_ORDER") = kMinOrder;
  m.attr("MAX_ORDER") = kMaxOrder;

  py::class_<SplineHandle, std::shared_ptr<SplineHandle>> spline(m, "Spline", kSplineDoc);
  spline.def(py::init([](const std::string& group, int order, const py::object& knots,
                         const py::object& control_vertices) {
               return make_spline(file_from_arguments(group, order, knots, control_vertices), "ctopt.Spline");
             }),
             py::arg("group"), py::arg("order"), py::arg("knots"), py::arg("control_vertices"),
             "__init__(group, order, knots, control_vertices) -> None\n\nThe spline of these knots and control "
             "vertices (see help(ctopt.Spline)).");
  spline.def_property_readonly(
      "group", [](const SplineHandle& s) { return std::string(s.group()); },
      "The group: \"S3\", \"SO3\", \"SE3\" or \"R1\" ... \"R16\".");
  spline.def_property_readonly("order", &SplineHandle::order, "The order O = degree + 1, 2 ... 16.");
  spline.def_property_readonly(
      "knots", [](const SplineHandle& s) { return vector_result(s.knots().knots()); },
      "All I knots t_1 ... t_I, shape (I,), s (a copy).");
  spline.def_property_readonly(
      "control_vertices",
      [](const SplineHandle& s) {
        DoubleArray a = new_array({s.num_control_vertices(), s.vertex_size()});
        s.control_vertices(a.mutable_data());
        return a;
      },
      "The K control vertices in file coordinates, shape (K, n) (S3: [x, y, z, w]; a copy).");
  spline.def_property_readonly("num_control_vertices", &SplineHandle::num_control_vertices,
                               "K = I - O, the number of control vertices.");
  spline.def_property_readonly("vertex_size", &SplineHandle::vertex_size,
                               "n, the numbers per vertex and value: S3 4, SO3 9, SE3 16, Rn n.");
  spline.def_property_readonly(
      "t_min", [](const SplineHandle& s) { return s.knots().t_min(); }, "Start of the valid range, t_O, s.");
  spline.def_property_readonly(
      "t_max", [](const SplineHandle& s) { return s.knots().t_max(); },
      "End of the valid range, t_{I-O+1}, s (included).");
  spline.def("evaluate", &evaluate, py::arg("times"), py::arg("what") = "value", kEvaluateDoc);
  spline.def(
      "save",
      [](const SplineHandle& s, const std::string& path) {
        const SplineFile file = s.to_file();
        validate_spline_file(file, path);
        write_file(path, write_json(spline_file_to_json(file), 2));
      },
      py::arg("path"),
      "save(path) -> None\n\n"
      "Writes the spline file (JSON, the format of `ctopt eval`, README) to path, every number at\n"
      "round-trip precision: Spline.load(path) gives the same spline bit for bit. Raises OSError\n"
      "if the file cannot be written.");
  spline.def_static(
      "load",
      [](const std::string& path) {
        const std::string text = read_file(path);
        return make_spline(parse_spline_json(text, path), path);
      },
      py::arg("path"),
      "load(path) -> Spline\n\n"
      "Reads a spline file (JSON, README \"ctopt eval and the spline file format\"). Raises OSError\n"
      "(FileNotFoundError, ...) if it cannot be read and ValueError naming the line, column, field\n"
      "and problem if it is not a valid spline file.");
  spline.def_static(
      "fit",
      [](const std::string& group, int order, const py::object& knots, const py::object& times,
         const py::object& samples, double accel_penalty, bool associate_signs) {
        const DoubleArray k = vector_argument(knots, "knots");
        const KnotSequence sequence(std::vector<double>(k.data(), k.data() + k.size()), order);
        const DoubleArray t = vector_argument(times, "times");
        const py::ssize_t n = group_vertex_size(group);
        DoubleArray y = as_double_array(samples, "samples");
        if (y.ndim() == 1 && n == 1) y = y.reshape({y.shape(0), py::ssize_t{1}});
        if (y.ndim() != 2 || y.shape(0) != t.shape(0) || y.shape(1) != n)
          throw InvalidArgument("samples: expected shape (" + std::to_string(t.shape(0)) + ", " + std::to_string(n) +
                                ") (one row per time, group " + group + "), got " + shape_text(y));
        FitOptions options;
        options.acceleration_penalty = accel_penalty;
        options.associate_quaternion_signs = associate_signs;
        py::gil_scoped_release release;
        return fit_spline(group, sequence, values(t), values(y), options);
      },
      py::arg("group"), py::arg("order"), py::arg("knots"), py::arg("times"), py::arg("samples"),
      py::arg("accel_penalty") = FitOptions{}.acceleration_penalty,
      py::arg("associate_signs") = FitOptions{}.associate_quaternion_signs, kFitDoc);
  spline.def("__repr__", &repr);
  spline.def(
      "__eq__",
      [](const SplineHandle& a, const py::object& b) -> py::object {
        if (!py::isinstance<SplineHandle>(b)) return py::reinterpret_borrow<py::object>(Py_NotImplemented);
        return py::bool_(a.to_file() == b.cast<const SplineHandle&>().to_file());
      },
      py::is_operator(),
      "__eq__(other) -> bool\n\nSame group, order, knots and control vertices (exactly).");
  spline.attr("__hash__") = py::none();

  m.def(
      "uniform_knots",
      [](double t_begin, double t_end, int order, std::optional<double> spacing, std::optional<int> segments) {
        if (spacing.has_value() == segments.has_value())
          throw InvalidArgument("uniform_knots: give exactly one of spacing (s) and segments (a count)");
        const KnotSequence k = spacing ? KnotSequence::uniform(t_begin, t_end, *spacing, order)
                                       : KnotSequence::uniform_count(t_begin, t_end, *segments, order);
        return vector_result(k.knots());
      },
      py::arg("t_begin"), py::arg("t_end"), py::arg("order"), py::kw_only(), py::arg("spacing") = py::none(),
      py::arg("segments") = py::none(),
      R"(uniform_knots(t_begin, t_end, order, *, spacing=None, segments=None) -> numpy.ndarray

Uniform knots for a spline of the given order whose valid range starts at t_begin, shape (I,).

spacing   the knot spacing, s > 0: the valid range covers t_end (it ends at the first
          multiple of the spacing at or after t_end)
segments  the number of knot intervals instead: the valid range is exactly [t_begin, t_end]
Give exactly one of them. Raises ValueError for t_end <= t_begin, a spacing <= 0, order < 2.)");
}

}  // namespace ctopt::python

// python/src/spline_handle.hpp — a Lie-group spline of any group and order behind one interface,
// for the Python class ctopt.Spline (spline_binding.cc).
//
// A SplineHandle is a spline of one of the groups of the spline file format
// (ctopt/spline/spline_file.hpp): S3, SO3, SE3 (an AnySpline<G>) and R1 … R16 (AnySpline<R3> and
// AnySpline<Rn<1>> on the same knots, rn_spline_handle.hpp), and speaks in the file's coordinates:
// a value is its file coordinates (S3 [x, y, z, w]; SO3/SE3 the matrix column-major; Rn the point
// x), a time derivative d^k g/dt^k the same coordinates of the ambient derivative. Nothing here
// knows Python: the binding converts arrays and releases the GIL around evaluate() and fit_spline().
//
// evaluate() calls the same member functions per time as `ctopt eval` (app/eval_command.cc) —
// value(t), angular_velocity_body(t), angular_velocity_inertial(t), angular_acceleration_body(t) —
// so the results are the same doubles (python/tests/test_spline_cli.py checks it bit for bit).
//
// The group-specific code (TypedSplineHandle<G>, spline_handle_impl.hpp) is compiled in several
// translation units, spline_groups_*.cc, so that the 75 (group, order) splines of S3, SO3, SE3, R3
// and R1 build in parallel; an Rⁿ spline is made of R3 and R1 splines on the same knots
// (rn_spline_handle.hpp).
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ctopt/spline/any_spline.hpp"
#include "ctopt/spline/fit.hpp"
#include "ctopt/spline/knot_sequence.hpp"
#include "ctopt/spline/spline_file.hpp"

namespace ctopt::python {

/// A quantity Spline.evaluate computes at every time.
enum class Quantity {
  kValue,          ///< "value": g(t), file coordinates
  kOmegaBody,      ///< "omega_body": ω_b (Eq. 36), S3 only
  kOmegaInertial,  ///< "omega_inertial": ω_a (Eq. 35), S3 only
  kAlphaBody,      ///< "alpha_body": α_b (Eq. 37), S3 only
  kDerivative1,    ///< "derivative_1": dg/dt, file coordinates of the ambient derivative
  kDerivative2,    ///< "derivative_2": d²g/dt²
  kDerivative3,    ///< "derivative_3": d³g/dt³
};

/// The names of the quantities, in the order of the enum.
const std::vector<std::string>& quantity_names();

/// The quantity called `name`; throws ctopt::InvalidArgument naming it and the known names.
Quantity parse_quantity(std::string_view name);

/// The groups a spline can have, in the order "S3", "SO3", "SE3", "R1" … "R16".
const std::vector<std::string>& spline_groups();

/// Numbers per value of `group` (S3 4, SO3 9, SE3 16, Rn n); throws ctopt::InvalidArgument
/// "group '<group>' is not known, expected one of S3, SO3, ..." for another name.
int group_vertex_size(std::string_view group);

/// A spline of one group and order (see header).
class SplineHandle {
 public:
  virtual ~SplineHandle() = default;
  /// The group's name, e.g. "S3".
  virtual std::string_view group() const = 0;
  /// The order O, 2 … 16.
  virtual int order() const = 0;
  /// The knot sequence.
  virtual const KnotSequence& knots() const = 0;
  /// Numbers per control vertex and per value (S3 4, SO3 9, SE3 16, Rn n).
  virtual int vertex_size() const = 0;
  /// K, the number of control vertices.
  virtual int num_control_vertices() const = 0;
  /// Writes the K × vertex_size() file coordinates of the control vertices, row-major, to `out`.
  virtual void control_vertices(double* out) const = 0;
  /// Columns of `quantity` per time (vertex_size() or 3); throws ctopt::InvalidArgument if the
  /// group does not have it (the angular rates need S3).
  virtual int columns(Quantity quantity) const = 0;
  /// For every time i and every quantity k, writes what[k] at times[i] to out[k] + i · columns(what[k])
  /// (row-major n × columns blocks). Throws ctopt::InvalidArgument, before writing anything, for a
  /// quantity the group does not have or a time outside [t_min, t_max] (naming its index).
  virtual void evaluate(std::span<const double> times, std::span<const Quantity> what,
                        std::span<double* const> out) const = 0;
  /// The spline as a spline file (coefficients copied: file → spline → file is the identity).
  virtual SplineFile to_file() const = 0;
};

/// The spline of a validated spline file (its group and order); throws ctopt::InvalidArgument for
/// a file that fails validate_spline_file (messages start with `where`) or vertices that do not
/// form a spline.
std::shared_ptr<SplineHandle> make_spline(const SplineFile& file, std::string_view where);

/// The initialization fit of Section III.G (ctopt/spline/fit.hpp, fit_any_spline): `samples` holds
/// times.size() rows of the group's file coordinates, row-major. Throws ctopt::InvalidArgument for an
/// unknown group, a sample that is not in the group (naming its row) and everything the fit rejects.
std::shared_ptr<SplineHandle> fit_spline(std::string_view group, const KnotSequence& knots,
                                               std::span<const double> times, std::span<const double> samples,
                                               const FitOptions& options);

/// The handle of an S3 spline (the estimates of ctopt.spacecraft).
std::shared_ptr<SplineHandle> wrap_spline(AnySpline<S3> spline);

}  // namespace ctopt::python

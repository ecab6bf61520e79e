// python/src/spline_handle_impl.hpp — TypedSplineHandle<G>, the SplineHandle of one group
// (spline_handle.hpp), and the per-group entry points that spline_groups_*.cc instantiate.
//
// Include only from those translation units (and rn_spline_handle.cc, for the declarations): each
// compiles the code of a few groups for all orders 2 … 16 (for R1 also the LieSpline members
// themselves, which the library compiles only for S3, SO3, SE3 and R3; spline_groups_r1.cc includes
// ctopt/spline/lie_spline_impl.hpp for that).
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "spline_handle.hpp"

namespace ctopt::python {

/// The SplineHandle of an AnySpline<G> (see spline_handle.hpp).
template <LieGroup G>
class TypedSplineHandle final : public SplineHandle {
 public:
  /// Numbers of a value in file coordinates (Rn: the point x, without the ambient 1).
  static constexpr int kFileSize = detail::IsRn<G>::value ? G::kDof : G::kAmbientDim;

  /// Wraps `spline`.
  explicit TypedSplineHandle(AnySpline<G> spline) : spline_(std::move(spline)) {}

  std::string_view group() const override { return G::kName; }
  int order() const override { return spline_.order(); }
  const KnotSequence& knots() const override { return spline_.knots(); }
  int vertex_size() const override { return kFileSize; }
  int num_control_vertices() const override { return spline_.num_control_vertices(); }

  void control_vertices(double* out) const override {
    for (const G& g : spline_.control_vertices()) {
      write_value(g, out);
      out += kFileSize;
    }
  }

  int columns(Quantity quantity) const override {
    switch (quantity) {
      case Quantity::kOmegaBody:
      case Quantity::kOmegaInertial:
      case Quantity::kAlphaBody:
        if constexpr (std::is_same_v<G, S3>) {
          return 3;
        } else {
          throw InvalidArgument("what: '" + quantity_names()[static_cast<std::size_t>(quantity)] +
                                "' needs a unit-quaternion spline (group S3), but this spline has group " +
                                std::string(G::kName));
        }
      default:
        return kFileSize;
    }
  }

  void evaluate(std::span<const double> times, std::span<const Quantity> what,
                std::span<double* const> out) const override {
    std::vector<std::size_t> cols;
    for (Quantity q : what) cols.push_back(static_cast<std::size_t>(columns(q)));
    const KnotSequence& k = spline_.knots();
    for (std::size_t i = 0; i < times.size(); ++i) {
      const double t = times[i];
      if (!std::isfinite(t))
        throw InvalidArgument("times[" + std::to_string(i) + "] = " + std::to_string(t) +
                              " is not a finite number, expected a time in the valid range [" +
                              format_double(k.t_min()) + ", " + format_double(k.t_max()) + "]");
      if (!k.contains(t))
        throw InvalidArgument("times[" + std::to_string(i) + "] = " + format_double(t) +
                              " is outside the valid range [" + format_double(k.t_min()) + ", " +
                              format_double(k.t_max()) + "] of the spline");
    }
    spline_.visit([&](const auto& s) {
      for (std::size_t i = 0; i < times.size(); ++i) {
        const double t = times[i];
        for (std::size_t q = 0; q < what.size(); ++q) {
          double* row = out[q] + i * cols[q];
          switch (what[q]) {
            case Quantity::kValue:
              write_value(s.value(t), row);
              break;
            case Quantity::kDerivative1:
            case Quantity::kDerivative2:
            case Quantity::kDerivative3: {
              const int order = static_cast<int>(what[q]) - static_cast<int>(Quantity::kDerivative1) + 1;
              const typename G::Ambient d = s.derivative(t, order);
              std::copy_n(d.data(), kFileSize, row);
              break;
            }
            case Quantity::kOmegaBody:
              if constexpr (std::is_same_v<G, S3>) write_vector(s.angular_velocity_body(t), row);
              break;
            case Quantity::kOmegaInertial:
              if constexpr (std::is_same_v<G, S3>) write_vector(s.angular_velocity_inertial(t), row);
              break;
            case Quantity::kAlphaBody:
              if constexpr (std::is_same_v<G, S3>) write_vector(s.angular_acceleration_body(t), row);
              break;
          }
        }
      }
    });
  }

  SplineFile to_file() const override { return spline_file_from(spline_); }

 private:
  static void write_value(const G& g, double* out) { std::copy_n(g.coeffs().data(), kFileSize, out); }
  static void write_vector(const Eigen::Vector3d& v, double* out) { std::copy_n(v.data(), 3, out); }

  AnySpline<G> spline_;
};

/// The handle of the spline in a validated file of group G.
template <LieGroup G>
std::shared_ptr<SplineHandle> make_typed_spline(const SplineFile& file) {
  return std::make_shared<TypedSplineHandle<G>>(spline_from_file<G>(file));
}

/// fit_any_spline<G> on samples in file coordinates (see fit_spline in spline_handle.hpp).
template <LieGroup G>
std::shared_ptr<SplineHandle> fit_typed_spline(const KnotSequence& knots, std::span<const double> times,
                                                     std::span<const double> samples, const FitOptions& options) {
  constexpr auto n = static_cast<std::size_t>(TypedSplineHandle<G>::kFileSize);
  std::vector<G> values;
  values.reserve(times.size());
  for (std::size_t i = 0; i < times.size(); ++i) {
    const std::vector<double> row(samples.begin() + static_cast<std::ptrdiff_t>(i * n),
                                  samples.begin() + static_cast<std::ptrdiff_t>((i + 1) * n));
    try {
      values.push_back(group_from_spline_file_coordinates<G>(row));
    } catch (const InvalidArgument& e) {
      throw InvalidArgument("samples[" + std::to_string(i) + "]: " + e.what());
    }
  }
  return std::make_shared<TypedSplineHandle<G>>(
      fit_any_spline<G>(knots, times, std::span<const G>(values), options));
}

/// Declares (EXTERN = extern) or defines the explicit instantiations of the entry points for G.
#define CTOPT_PYTHON_SPLINE_GROUP(EXTERN, G)                                                         \
  EXTERN template std::shared_ptr<SplineHandle> make_typed_spline<G>(const SplineFile&);     \
  EXTERN template std::shared_ptr<SplineHandle> fit_typed_spline<G>(                         \
      const KnotSequence&, std::span<const double>, std::span<const double>, const FitOptions&);

/// Applies MACRO(EXTERN, G) to every group with a TypedSplineHandle: S3, SO3, SE3 and the two blocks
/// R3, R1 of which the Rⁿ splines are made (rn_spline_handle.hpp).
#define CTOPT_PYTHON_FOR_EACH_TYPED_GROUP(MACRO, EXTERN) \
  MACRO(EXTERN, S3) MACRO(EXTERN, SO3) MACRO(EXTERN, SE3) MACRO(EXTERN, Rn<1>) MACRO(EXTERN, Rn<3>)

CTOPT_PYTHON_FOR_EACH_TYPED_GROUP(CTOPT_PYTHON_SPLINE_GROUP, extern)

}  // namespace ctopt::python

/// \file
/// ctopt/spline/spline_file.hpp — the JSON spline file format (read by `ctopt eval`).
///
/// A spline file is one JSON object with exactly these four members (any order, no others):
///
///     {
///       "group": "S3",
///       "order": 4,
///       "knots": [t_1, t_2, ..., t_I],
///       "control_vertices": [[x, y, z, w], ...]
///     }
///
///  * "group": the Lie group of the control vertices and of the curve:
///      "S3"   unit quaternions q = [ε; η] = [x, y, z, w] (vector part first, Hamilton product);
///             4 numbers with | |q| − 1 | ≤ kSplineFileUnitTolerance (1e-8): write them with at least
///             9 significant digits (ctopt writes 17, the round-trip precision);
///      "SO3"  rotation matrices, 9 numbers in column-major order [C11, C21, C31, C12, ...],
///             orthonormal within kSplineFileUnitTolerance (max |CᵀC − 1|) with det C > 0;
///      "SE3"  homogeneous 4×4 transforms [[C, r]; [0, 0, 0, 1]], 16 numbers column-major, the
///             rotation block as for SO3 and the last row exactly 0, 0, 0, 1;
///      "R1" … "R16"  the additive group Rⁿ: n numbers per vertex, the point x itself (not the
///             ambient coordinates [x; 1] that ctopt::Rn uses internally).
///  * "order": the B-spline order O = degree + 1, an integer in 2 … 16.
///  * "knots": all I knots t_1 … t_I (nondecreasing, finite, I ≥ 2 O; see knot_sequence.hpp). The
///    spline is valid for t ∈ [t_O, t_{I−O+1}] (closed, see KnotSequence).
///  * "control_vertices": exactly K = I − O vertices, each an array of the group's length above.
///    The curve is the cumulative Lie-group B-spline of Eq. (12) through these vertices.
///
/// Numbers are plain JSON numbers (no NaN/inf). ctopt writes every double with full round-trip
/// precision, so save → load reproduces the control vertices and knots bit for bit.
///
/// Errors: parse_spline_json / load_spline_file throw ctopt::ParseError whose message starts with
/// "<source>:<line>:<column>: " (the position of the offending JSON value) and names the field and
/// array index and the problem: a missing or unknown field, a value of the wrong JSON type, an
/// unknown group, an order outside 2 … 16 or not an integer, invalid knots, K ≠ I − O, a vertex
/// of the wrong length for the group, a non-finite coefficient, a non-unit quaternion (the index
/// and its norm) or a non-orthonormal rotation. save_spline_file and the conversions below throw
/// ctopt::InvalidArgument for a SplineFile that would not pass the same checks.
///
/// Conversions (templates below, for G = S3, SO3, SE3 and Rn<N>; the file's group name is
/// G::kName): spline_from_file<G>(file) builds the AnySpline<G> (checking the group name; the
/// LieSpline constructor's checks apply, e.g. consecutive S3 vertices q_{k−1}⁻¹ q_k = −1 are
/// rejected), spline_file_from(spline) stores one. Coefficients are copied unchanged both ways,
/// so file → spline → file is the identity.
#pragma once

#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "ctopt/core/error.hpp"
#include "ctopt/core/json.hpp"
#include "ctopt/lie/rn.hpp"
#include "ctopt/spline/any_spline.hpp"

namespace ctopt {

/// Largest accepted | |q| − 1 | (S3) or max |CᵀC − 1| (SO3, SE3 rotation block) in a spline file.
inline constexpr double kSplineFileUnitTolerance = 1e-8;

/// The contents of a spline file, unconverted (see the header comment for the meaning of each
/// field). control_vertices[k] holds the group's file coordinates of vertex k.
struct SplineFile {
  std::string group;                                  ///< group name: "S3", "SO3", "SE3" or "R1" … "R16"
  int order = 0;                                      ///< spline order O
  std::vector<double> knots;                          ///< the knot sequence
  std::vector<std::vector<double>> control_vertices;  ///< file coordinates of each control vertex

  /// Field-by-field equality.
  friend bool operator==(const SplineFile&, const SplineFile&) = default;
};

/// Number of file coordinates of one control vertex of `group` ("S3" → 4, "SO3" → 9, "SE3" → 16,
/// "Rn" → n for n = 1 … 16); throws ctopt::InvalidArgument naming the group and the known groups.
int spline_file_vertex_size(std::string_view group);

/// Parses and validates a spline file's JSON text; `source_name` (e.g. the path) starts every
/// error message. Throws ctopt::ParseError (see the header comment).
SplineFile parse_spline_json(std::string_view text, std::string_view source_name);

/// Reads, parses and validates the spline file at `path`; throws ctopt::ParseError naming the
/// path (also if the file cannot be opened).
SplineFile load_spline_file(const std::string& path);

/// Checks every rule of the format; throws ctopt::InvalidArgument "<where>: <field>[<index>]: ...".
void validate_spline_file(const SplineFile& file, std::string_view where = "spline file");

/// The JSON value of a (validated) spline file; throws like validate_spline_file.
JsonValue spline_file_to_json(const SplineFile& file);

/// Validates and writes the spline file (pretty-printed JSON, full double precision) to `path`;
/// throws ctopt::InvalidArgument for an invalid file or if `path` cannot be written.
void save_spline_file(const std::string& path, const SplineFile& file);

namespace detail {
template <class G>
struct IsRn : std::false_type {};
template <int N>
struct IsRn<Rn<N>> : std::true_type {
  static constexpr int kN = N;
};
}  // namespace detail

/// The file coordinates of g: coeffs() for S3/SO3/SE3 (column-major matrices), x for Rn<N>.
template <LieGroup G>
std::vector<double> spline_file_coordinates(const G& g) {
  const auto& c = g.coeffs();
  const int n = detail::IsRn<G>::value ? G::kDof : G::kAmbientDim;  // Rn: drop the trailing 1
  return std::vector<double>(c.data(), c.data() + n);
}

/// The group element with the given file coordinates (G::from_coeffs, or [x; 1] for Rn<N>);
/// throws ctopt::InvalidArgument naming the problem (wrong length, not in G).
template <LieGroup G>
G group_from_spline_file_coordinates(const std::vector<double>& v) {
  const int n = detail::IsRn<G>::value ? G::kDof : G::kAmbientDim;
  if (static_cast<int>(v.size()) != n)
    throw InvalidArgument("spline file: control vertex with " + std::to_string(v.size()) +
                          " numbers, expected " + std::to_string(n) + " for group " +
                          std::string(G::kName));
  typename G::Ambient c;
  if constexpr (detail::IsRn<G>::value) {
    c.template head<G::kDof>() = Eigen::Map<const Eigen::Matrix<double, G::kDof, 1>>(v.data());
    c(G::kDof) = 1.0;
  } else {
    c = Eigen::Map<const typename G::Ambient>(v.data());
  }
  return G::from_coeffs(c);
}

/// The AnySpline<G> stored in a (validated) spline file. Throws ctopt::InvalidArgument if the
/// file's group is not G::kName or the vertices do not form a spline (see LieSpline).
template <LieGroup G>
AnySpline<G> spline_from_file(const SplineFile& file) {
  validate_spline_file(file);
  if (file.group != G::kName)
    throw InvalidArgument("spline file: group \"" + file.group + "\", expected \"" +
                          std::string(G::kName) + "\"");
  std::vector<G> vertices;
  vertices.reserve(file.control_vertices.size());
  for (const auto& v : file.control_vertices)
    vertices.push_back(group_from_spline_file_coordinates<G>(v));
  return AnySpline<G>(KnotSequence(file.knots, file.order), std::move(vertices));
}

/// The spline file of an AnySpline<G> (group G::kName, all knots, coefficients copied).
template <LieGroup G>
SplineFile spline_file_from(const AnySpline<G>& spline) {
  SplineFile file;
  file.group = std::string(G::kName);
  file.order = spline.order();
  file.knots = spline.knots().knots();
  file.control_vertices.reserve(spline.control_vertices().size());
  for (const G& g : spline.control_vertices())
    file.control_vertices.push_back(spline_file_coordinates(g));
  return file;
}

/// The spline file of a typed LieSpline<G, Order>.
template <LieGroup G, int Order>
SplineFile spline_file_from(const LieSpline<G, Order>& spline) {
  return spline_file_from(AnySpline<G>(spline));
}

}  // namespace ctopt

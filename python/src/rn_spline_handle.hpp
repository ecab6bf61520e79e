// python/src/rn_spline_handle.hpp — the SplineHandle of Rⁿ splines, n = 1 … 16, made of R³ and R¹
// splines that share the knots.
//
// A spline in Rⁿ is the classic vector-valued B-spline: every coordinate is the scalar B-spline of
// that coordinate of the control points (the cumulative form of Eq. 12 in Rⁿ is x_0 + Σ_j B̃_j (x_j −
// x_{j−1}), coordinate by coordinate). So an Rⁿ spline is n = 3a + b coordinates held as a splines
// in R³ and b ∈ {0, 1, 2} splines in R¹, the groups the module compiles (the library compiles R³ for
// every order, spline_groups_r1.cc compiles R¹). This costs the module 2 groups × 15 orders of
// spline code instead of 16 × 15 (docs/BUILDING.md, "The Python module's Rⁿ splines"); the
// evaluation of n > 3 coordinates computes the basis once per block.
//
// Everything the Python class sees is the spline of Rⁿ: its group name "R<n>", the n file
// coordinates per vertex and value, the file, and the error messages, which name the quantity,
// the time's index or the sample's index as for the other groups.
#pragma once

#include <memory>
#include <span>
#include <string>

#include "ctopt/spline/fit.hpp"
#include "ctopt/spline/knot_sequence.hpp"
#include "ctopt/spline/spline_file.hpp"
#include "spline_handle.hpp"

namespace ctopt::python {

/// The largest n of the groups R1 … R16 of the spline file format.
inline constexpr int kMaxRnDimension = 16;

/// The group name "R<n>" (built with += : GCC 12's -Wrestrict false positive on "R" + std::string).
inline std::string rn_group_name(int n) {
  std::string name = "R";
  name += std::to_string(n);
  return name;
}

/// The spline of a validated spline file of group "R<n>", 1 ≤ n ≤ 16 (validate_spline_file).
std::shared_ptr<SplineHandle> make_rn_spline(int n, const SplineFile& file);

/// The initialization fit of Section III.G (fit_additive_spline; the projection into Rⁿ is the
/// identity) of `samples`, times.size() rows of n coordinates, row-major. Throws
/// ctopt::InvalidArgument as fit_additive_spline does (naming the time or sample and its value).
std::shared_ptr<SplineHandle> fit_rn_spline(int n, const KnotSequence& knots, std::span<const double> times,
                                            std::span<const double> samples, const FitOptions& options);

}  // namespace ctopt::python

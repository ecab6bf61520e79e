/// \file
/// ctopt/spline/association.hpp — choosing the signs of a unit-quaternion time series (Section III.K).
///
/// A rotation corresponds to two antipodal unit quaternions q and −q (Eq. 31 maps both to the same
/// rotation matrix). Before the additive initialization fit of Section III.G (ctopt/spline/fit.hpp)
/// a time series of rotations must become a quaternion series without sign jumps, or the fitted
/// curve passes through (near) zero. The paper's "association step": walk through the series from
/// the first element and, for each element, keep the sign among ±q_k that minimizes the total
/// Euclidean distance in R⁴ to its (up to) `window` = 3 already chosen predecessors,
///
///     choose s_k ∈ {+1, −1} minimizing Σ_{m = max(0, k − window)}^{k − 1} |s_k q_k − q̂_m|,
///
/// with q̂_0 = q_0 (the first element keeps its sign). Using several predecessors makes the choice
/// robust against single outliers (a noisy sample does not flip the rest of the series). On a tie
/// (e.g. q_k orthogonal in R⁴ to every predecessor, i.e. a 180° rotation between them) the given
/// sign is kept. Only the sign changes, so every output element represents the same rotation as the
/// input element.
#pragma once

#include <span>
#include <vector>

#include "ctopt/lie/s3.hpp"

namespace ctopt {

/// Result of associate_quaternion_signs.
struct QuaternionAssociation {
  std::vector<S3> quaternions;  ///< the series with the chosen signs (same rotations as the input)
  std::vector<bool> flipped;    ///< flipped[k]: quaternions[k] = −input[k]
  int num_flipped = 0;          ///< number of true entries in flipped
};

/// Sign association of Section III.K: each q_k (k ≥ 1) is replaced by ±q_k, whichever has the
/// smaller total distance |±q_k − q̂_m| to the up to `window` previously chosen q̂_m; q_0 is kept.
/// Throws ctopt::InvalidArgument naming the value if window < 1.
QuaternionAssociation associate_quaternion_signs(std::span<const S3> quaternions, int window = 3);

}  // namespace ctopt

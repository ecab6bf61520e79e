#include "ctopt/spline/association.hpp"

#include <algorithm>
#include <string>

#include "ctopt/core/error.hpp"

namespace ctopt {

QuaternionAssociation associate_quaternion_signs(std::span<const S3> quaternions, int window) {
  if (window < 1)
    throw InvalidArgument("associate_quaternion_signs: window " + std::to_string(window) +
                          " is too small, expected at least 1 predecessor");
  QuaternionAssociation result;
  const std::size_t n = quaternions.size();
  result.quaternions.reserve(n);
  result.flipped.assign(n, false);
  const auto w = static_cast<std::size_t>(window);
  for (std::size_t k = 0; k < n; ++k) {
    const S3::Ambient q = quaternions[k].coeffs();
    double keep = 0.0, flip = 0.0;  // total distances for +q and -q
    for (std::size_t m = k > w ? k - w : 0; m < k; ++m) {
      const S3::Ambient& p = result.quaternions[m].coeffs();
      keep += (q - p).norm();
      flip += (q + p).norm();
    }
    if (flip < keep) {
      result.quaternions.push_back(S3::from_coeffs(-q));
      result.flipped[k] = true;
      ++result.num_flipped;
    } else {
      result.quaternions.push_back(quaternions[k]);
    }
  }
  return result;
}

}  // namespace ctopt

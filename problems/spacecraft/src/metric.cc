// MADE(ΔT), Eq. (64) (ctopt/spacecraft/metric.hpp).
#include "ctopt/spacecraft/metric.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"

namespace ctopt::spacecraft {

double angular_distance_deg(const S3& a, const S3& b) {
  const Eigen::Vector4d d = (a * b.inverse()).coeffs();
  // Rotation angle of d: 2 atan2(|ε|, |η|) ∈ [0, π], the same for d and −d.
  return 2.0 * std::atan2(d.head<3>().norm(), std::abs(d(3))) * 180.0 / 3.14159265358979323846;
}

double made(std::span<const TruthSample> truth, const AttitudeTrajectory& estimate, double T, double window) {
  if (!std::isfinite(window) || !(window > 0.0) || !std::isfinite(T)) {
    throw InvalidArgument("made: window = " + format_double(window) + " s at T = " + format_double(T) +
                          " s, expected a finite window > 0 and a finite T");
  }
  const std::vector<double> samples = estimate.sample_times();
  const auto has_sample = [&](double t) {
    if (samples.empty()) return true;
    const auto it = std::lower_bound(samples.begin(), samples.end(), t - 1e-6);
    return it != samples.end() && std::abs(*it - t) <= 1e-6;
  };
  double sum = 0.0;
  int count = 0;
  for (const TruthSample& s : truth) {
    if (!(s.t > T - window && s.t <= T + 1e-9) || !has_sample(s.t)) continue;
    const S3 q = estimate.attitude(s.t);
    if (!q.coeffs().allFinite()) {
      throw DomainError("made: the estimate at t = " + format_double(s.t) + " s is not finite");
    }
    sum += angular_distance_deg(q, s.attitude);
    ++count;
  }
  if (count == 0) {
    throw InvalidArgument("made: no ground-truth time in ]T - window, T] = ]" + format_double(T - window) + ", " +
                          format_double(T) + "] s" + (samples.empty() ? "" : " with an estimate") +
                          ", expected at least one");
  }
  return sum / count;
}

}  // namespace ctopt::spacecraft

/// \file
/// ctopt/spacecraft/sampled_trajectory.hpp — a discrete attitude trajectory: estimates at a finite
/// set of times only (the output of a filter such as the MEKF, ctopt/spacecraft/mekf.hpp).
///
///     SampledTrajectory x({0.0, 1.0, 2.0}, {q0, q1, q2});
///     x.attitude(1.0);        // q1 (any t within 1e-9 s of a sample time)
///     x.attitude(0.5);        // throws ctopt::InvalidArgument: 0.5 s is not a sample time
///     x.sample_times();       // {0, 1, 2}: MADE (metric.hpp) uses only these times
///
/// A filter's estimate is defined at its measurement times and nowhere in between (an
/// interpolation would be a different estimator), so attitude(t) answers only at one of
/// sample_times() within kTimeTolerance = 1e-9 s, as AttitudeTrajectory specifies for discrete
/// trajectories; the metric (made, Eq. 64) and the CSV dump then evaluate it only at the truth times
/// that are sample times. t_begin() and t_end() are the first and last sample time.
#pragma once

#include <vector>

#include "ctopt/lie/s3.hpp"
#include "ctopt/spacecraft/trajectory.hpp"

namespace ctopt::spacecraft {

/// q_BI at a strictly increasing sequence of times (see header).
class SampledTrajectory final : public AttitudeTrajectory {
 public:
  /// Largest |t − t_k| at which attitude(t) returns the sample at t_k, s.
  static constexpr double kTimeTolerance = 1e-9;

  /// The samples (times[k], attitudes[k]). Throws ctopt::InvalidArgument if the two have different
  /// sizes, are empty, or the times are not finite and strictly increasing (naming the offender).
  SampledTrajectory(std::vector<double> times, std::vector<S3> attitudes);

  /// The first sample time, s.
  double t_begin() const override { return times_.front(); }
  /// The last sample time, s.
  double t_end() const override { return times_.back(); }
  /// The sample at the sample time within kTimeTolerance of t; throws ctopt::InvalidArgument naming
  /// t (and the nearest sample time) if there is none.
  S3 attitude(double t) const override;
  /// The sample times, sorted.
  std::vector<double> sample_times() const override { return times_; }
  /// The samples, in the order of sample_times().
  const std::vector<S3>& attitudes() const { return attitudes_; }

 private:
  std::vector<double> times_;
  std::vector<S3> attitudes_;
};

}  // namespace ctopt::spacecraft

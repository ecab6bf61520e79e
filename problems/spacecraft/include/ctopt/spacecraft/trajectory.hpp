/// \file
/// ctopt/spacecraft/trajectory.hpp — an estimated attitude trajectory, whatever produced it.
///
/// Every estimator returns one (splines of any order, and later the MEKF and the Vandersteen
/// spline), so that metrics, the experiment runner and the CSV dump never special-case an estimator.
/// A continuous estimator is defined at every t in [t_begin, t_end]; a discrete one (a filter) only
/// at its sample_times(), which then also define the times of its MADE (Section V, Eq. 64).
#pragma once

#include <memory>
#include <vector>

#include "ctopt/lie/s3.hpp"
#include "ctopt/spline/any_spline.hpp"

namespace ctopt::spacecraft {

/// An estimated q_BI(t) (see header).
class AttitudeTrajectory {
 public:
  virtual ~AttitudeTrajectory() = default;
  /// First time with an estimate, s.
  virtual double t_begin() const = 0;
  /// Last time with an estimate, s.
  virtual double t_end() const = 0;
  /// The estimate q_BI(t). Throws ctopt::InvalidArgument naming t if it is outside [t_begin, t_end]
  /// (discrete trajectories: not one of sample_times() within 1e-9 s).
  virtual S3 attitude(double t) const = 0;
  /// Discrete estimators: the times with an estimate (sorted); empty for continuous ones.
  virtual std::vector<double> sample_times() const { return {}; }
};

/// An S3 spline as a continuous trajectory.
class SplineTrajectory final : public AttitudeTrajectory {
 public:
  /// The trajectory of `spline`, defined on its valid time range.
  explicit SplineTrajectory(AnySpline<S3> spline) : spline_(std::move(spline)) {}
  double t_begin() const override;
  double t_end() const override;
  S3 attitude(double t) const override;
  /// The spline itself (for spline files, rates, …).
  const AnySpline<S3>& spline() const { return spline_; }

 private:
  AnySpline<S3> spline_;
};

}  // namespace ctopt::spacecraft

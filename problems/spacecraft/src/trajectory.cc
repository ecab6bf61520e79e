// SplineTrajectory (ctopt/spacecraft/trajectory.hpp).
#include "ctopt/spacecraft/trajectory.hpp"

namespace ctopt::spacecraft {

double SplineTrajectory::t_begin() const { return spline_.t_min(); }
double SplineTrajectory::t_end() const { return spline_.t_max(); }
S3 SplineTrajectory::attitude(double t) const { return spline_.value(t); }

}  // namespace ctopt::spacecraft

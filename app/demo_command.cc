// `ctopt demo`: a short tour of lib/lie and lib/spline (grown into the spacecraft estimation by
// later issues).
#include <cmath>
#include <iomanip>
#include <ostream>
#include <vector>

#include "command.hpp"
#include "ctopt/lie/s3.hpp"
#include "ctopt/spline/fit.hpp"
#include "ctopt/spline/knot_sequence.hpp"
#include "ctopt/spline/lie_spline.hpp"

namespace ctopt::app {

int run_demo(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  for (const auto& a : args) {
    if (a == "--help" || a == "-h") {
      out << "usage: ctopt demo\n\nRuns a short demonstration of the library: unit-quaternion\n"
             "exp/log, rotation of a vector, the exp Jacobian in the left chart, and a unit-\n"
             "quaternion B-spline of order 4 fitted (Section III.G) to samples of a known\n"
             "rotation about a fixed axis, with its orientation and angular velocity.\n";
      return 0;
    }
    err << "ctopt demo: unknown option '" << a << "'\n";
    return 2;
  }
  constexpr double kDeg = M_PI / 180.0;
  out << std::setprecision(6) << std::fixed;
  out << "== lib/lie: unit quaternions q = [eps; eta] (Hamilton product) ==\n";
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 2.0, 2.0).normalized();
  const S3 q = S3::exp(0.5 * (90.0 * kDeg) * axis);  // rotation angle 2|phi| = 90 deg
  out << "q = exp(phi), phi = 45 deg * axis (1,2,2)/3: q = [" << q.coeffs().transpose() << "]\n";
  out << "rotation angle of q: " << q.rotation_angle() / kDeg << " deg\n";
  const Eigen::Vector3d x(1.0, 0.0, 0.0);
  out << "Rot_q([1,0,0]) = [" << q.act(x).transpose() << "]\n";
  out << "log(q) = [" << q.log().transpose() << "]\n";
  out << "S(phi) * L(q) =\n" << S3::exp_jacobian(q.log()) * q.log_jacobian() << "\n";

  // A quaternion spline: the truth is a rotation about `axis` at 10 deg/s, q(t) = exp(-w t/2 axis)
  // (q = q_BI; with Eq. 36 the body angular velocity is then +w axis). Sample it at 10 Hz for 10 s,
  // fit an order-4 spline with 1 s knot spacing (Section III.G; acceleration penalty 1e-2, as the
  // motion is much faster than the slow spacecraft the default 1e4 is meant for), and compare its
  // orientation and angular velocity with the truth.
  out << "\n== lib/spline: order-4 unit-quaternion spline fitted to a 10 deg/s rotation ==\n";
  const double w = 10.0 * kDeg;
  const auto truth = [&](double t) { return S3::exp(-0.5 * w * t * axis); };
  std::vector<double> times;
  std::vector<S3> samples;
  for (int k = 0; k <= 100; ++k) {
    times.push_back(0.1 * k);
    samples.push_back(truth(times.back()));
  }
  const KnotSequence knots = KnotSequence::uniform(0.0, 10.0, 1.0, 4);
  FitOptions fit_options;
  fit_options.acceleration_penalty = 1e-2;
  const LieSpline<S3, 4> spline = fit_spline<S3, 4>(knots, times, samples, fit_options);
  out << knots.num_knots() << " knots, " << spline.num_control_vertices()
      << " control vertices, valid for t in [" << std::setprecision(1) << spline.t_min() << ", "
      << spline.t_max() << std::setprecision(6)
      << "] s; truth omega_body = " << w / kDeg << " deg/s * axis (1,2,2)/3\n";
  for (double t : {0.0, 2.5, 5.0, 7.5, 10.0}) {
    const S3 qt = spline.value(t);
    const Eigen::Vector3d omega = spline.angular_velocity_body(t) / kDeg;
    out << "t = " << std::setw(4) << std::setprecision(1) << t << " s: q = ["
        << std::setprecision(6) << qt.coeffs().transpose() << "], error "
        << rotation_angle_between(qt, truth(t)) / kDeg << " deg; angular velocity (body) = ["
        << omega.transpose() << "] deg/s\n";
  }
  return 0;
}

}  // namespace ctopt::app

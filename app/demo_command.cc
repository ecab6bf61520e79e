// `ctopt demo`: a short tour of lib/lie (grown into the spacecraft estimation by later issues).
#include <cmath>
#include <iomanip>
#include <ostream>

#include "command.hpp"
#include "ctopt/lie/s3.hpp"

namespace ctopt::app {

int run_demo(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  for (const auto& a : args) {
    if (a == "--help" || a == "-h") {
      out << "usage: ctopt demo\n\nRuns a short demonstration of the library: unit-quaternion\n"
             "exp/log, rotation of a vector, and the exp Jacobian in the left chart.\n";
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
  return 0;
}

}  // namespace ctopt::app

// Orbit, geomagnetic field and sun direction of the simulated spacecraft (Section IV.C); every
// formula is stated in ctopt/spacecraft/environment.hpp.
#include "ctopt/spacecraft/environment.hpp"

#include <cmath>
#include <string>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"

namespace ctopt::spacecraft {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kEarthMu = 398600.4418;           // km³/s²
constexpr double kEarthRadius = 6378.137;          // km (equatorial, WGS-84)
constexpr double kDipoleRadius = 6371.2;           // km (IGRF reference radius)
constexpr double kJ2000 = 2451545.0;               // JD of J2000.0
constexpr double kSecondsPerDay = 86400.0;
// IGRF-13 degree-1 Gauss coefficients, epoch 2020, nT.
constexpr double kG10 = -29404.8;
constexpr double kG11 = -1450.9;
constexpr double kH11 = 4652.5;

// x reduced to [0, 360).
double wrap_degrees(double x) {
  double r = std::fmod(x, 360.0);
  if (r < 0.0) r += 360.0;
  return r >= 360.0 ? 0.0 : r;
}

}  // namespace

double Environment::orbit_radius_km() const { return kEarthRadius + altitude_km; }

double Environment::mean_motion() const {
  const double a = orbit_radius_km();
  return std::sqrt(kEarthMu / (a * a * a));
}

double Environment::julian_date(double t) const { return epoch_julian_date + t / kSecondsPerDay; }

Eigen::Vector3d Environment::position_inertial(double t) const {
  const double a = orbit_radius_km();
  const double u = mean_motion() * t;  // argument of latitude, 0 at t = 0
  const double i = inclination_deg * kDeg;
  const double su = std::sin(u);
  return a * Eigen::Vector3d(std::cos(u), su * std::cos(i), su * std::sin(i));
}

double Environment::gmst(double t) const {
  // Days since J2000.0, without forming the large Julian date (keeps the sub-second resolution).
  const double d = (epoch_julian_date - kJ2000) + t / kSecondsPerDay;
  // 360.98564736629° d = 360° d + 0.98564736629° d; the first term only matters modulo 360°,
  // i.e. through the fraction of d, which keeps the angle accurate far from J2000.
  const double frac_d = d - std::floor(d);
  const double theta_deg = wrap_degrees(280.46061837 + 360.0 * frac_d + 0.98564736629 * d);
  const double theta = theta_deg * kDeg;
  return theta < 2.0 * kPi ? theta : 0.0;
}

Eigen::Vector3d dipole_field_earth_fixed(const Eigen::Vector3d& r_ef) {
  const double r = r_ef.norm();
  if (!std::isfinite(r) || r == 0.0) {
    throw InvalidArgument("dipole_field_earth_fixed: position " + format_values(r_ef) +
                          " km, expected a finite nonzero vector");
  }
  const Eigen::Vector3d m(kG11, kH11, kG10);
  const Eigen::Vector3d r_hat = r_ef / r;
  const double ratio = kDipoleRadius / r;
  return ratio * ratio * ratio * (3.0 * m.dot(r_hat) * r_hat - m);
}

Eigen::Vector3d Environment::magnetic_field_inertial(double t) const {
  const double theta = gmst(t);
  const double c = std::cos(theta), s = std::sin(theta);
  const Eigen::Vector3d r_i = position_inertial(t);
  // r_ef = R_z(θ)ᵀ r_I with R_z(θ) = [c, −s, 0; s, c, 0; 0, 0, 1].
  const Eigen::Vector3d r_ef(c * r_i.x() + s * r_i.y(), -s * r_i.x() + c * r_i.y(), r_i.z());
  const Eigen::Vector3d b_ef = dipole_field_earth_fixed(r_ef);
  // B_I = R_z(θ) B_ef.
  return Eigen::Vector3d(c * b_ef.x() - s * b_ef.y(), s * b_ef.x() + c * b_ef.y(), b_ef.z());
}

Eigen::Vector3d Environment::sun_direction_inertial(double t) const {
  const double n = (epoch_julian_date - kJ2000) + t / kSecondsPerDay;
  const double mean_longitude = wrap_degrees(280.460 + 0.9856474 * n) * kDeg;  // L
  const double mean_anomaly = wrap_degrees(357.528 + 0.9856003 * n) * kDeg;    // g
  const double lambda = mean_longitude + (1.915 * std::sin(mean_anomaly) +
                                          0.020 * std::sin(2.0 * mean_anomaly)) * kDeg;
  const double epsilon = (23.439 - 4e-7 * n) * kDeg;
  const double sl = std::sin(lambda);
  return Eigen::Vector3d(std::cos(lambda), std::cos(epsilon) * sl, std::sin(epsilon) * sl).normalized();
}

}  // namespace ctopt::spacecraft

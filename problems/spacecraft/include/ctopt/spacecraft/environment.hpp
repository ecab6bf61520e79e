/// \file
/// ctopt/spacecraft/environment.hpp — orbit, geomagnetic field and sun direction (Section IV.C).
///
/// Time t is in seconds since the epoch of the simulation; the epoch is a Julian date (TT ≈ UT for
/// our purpose), by default kDefaultEpochJulianDate = 2451545.0 + 7305.0 = JD 2458850.0
/// (2020-01-01 12:00), the epoch of the IGRF-13 coefficients used below.
///
///  * Orbit: circular, altitude 350 km, inclination 35° (the TRMM-like case of Crassidis & Markley
///    2003), right ascension of the ascending node 0, argument of latitude 0 at t = 0; μ =
///    398600.4418 km³/s², earth radius 6378.137 km, so a = 6728.137 km and the mean motion is
///    n = √(μ/a³) ≈ 1.144e-3 rad/s. Position in the inertial (ECI, J2000-like) frame, km:
///        r(t) = a [cos u, sin u cos i, sin u sin i],   u = n t.
///  * Geomagnetic field: the tilted dipole of IGRF-13 (epoch 2020), in earth-fixed coordinates
///        B(r) = (R/|r|)³ [3 (m·r̂) r̂ − m],  m = (g11, h11, g10) = (−1450.9, 4652.5, −29404.8) nT,
///    R = 6371.2 km, rotated to inertial with the GMST angle
///        θ = 280.46061837° + 360.98564736629° (JD − 2451545.0):
///    r_ef = R_z(θ)ᵀ r_I, B_I = R_z(θ) B(r_ef). |B| is 25–50 µT at 350 km.
///  * Sun direction (low-precision almanac, ~0.01°), with n = JD − 2451545.0:
///        L = 280.460° + 0.9856474° n, g = 357.528° + 0.9856003° n,
///        λ = L + 1.915° sin g + 0.020° sin 2g, ε = 23.439° − 4e-7° n,
///        s_I = [cos λ, cos ε sin λ, sin ε sin λ] (unit vector, inertial).
///    Eclipses are ignored: the sun sensor reads at every sensor time (the paper does not mention
///    eclipses; docs/SPACECRAFT.md says so).
#pragma once

#include <Eigen/Core>

namespace ctopt::spacecraft {

/// JD 2458850.0 = 2020-01-01 12:00, the default simulation epoch (IGRF-13 epoch year).
inline constexpr double kDefaultEpochJulianDate = 2458850.0;

/// The environment of the simulated spacecraft (see header for every formula).
struct Environment {
  double epoch_julian_date = kDefaultEpochJulianDate;  ///< JD at t = 0
  double altitude_km = 350.0;                          ///< altitude of the circular orbit, km
  double inclination_deg = 35.0;                       ///< orbit inclination, deg

  /// Orbit radius a = earth radius + altitude, km.
  double orbit_radius_km() const;
  /// Mean motion √(μ/a³), rad/s.
  double mean_motion() const;
  /// Julian date at t seconds after the epoch (the functions below use epoch − 2451545.0 + t/86400
  /// directly, which keeps sub-millisecond resolution).
  double julian_date(double t) const;
  /// Spacecraft position in the inertial frame at t, km.
  Eigen::Vector3d position_inertial(double t) const;
  /// Greenwich mean sidereal time angle θ at t, rad (in [0, 2π)). Evaluated from the days d since
  /// J2000.0 as 280.46061837° + 360° frac(d) + 0.98564736629° d (equal modulo 360°, and accurate to
  /// round-off of d far from J2000.0).
  double gmst(double t) const;
  /// Geomagnetic field at the spacecraft, inertial frame, nT.
  Eigen::Vector3d magnetic_field_inertial(double t) const;
  /// Unit sun direction in the inertial frame at t.
  Eigen::Vector3d sun_direction_inertial(double t) const;
};

/// The IGRF-13 (2020) tilted-dipole field at earth-fixed position r_ef (km), earth-fixed frame, nT:
/// B = −∇V of the degree-1 potential V = R³ (m·r)/|r|³. Throws ctopt::InvalidArgument naming r_ef
/// if it is not finite or zero.
Eigen::Vector3d dipole_field_earth_fixed(const Eigen::Vector3d& r_ef);

}  // namespace ctopt::spacecraft

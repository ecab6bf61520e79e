// Tests of the spacecraft environment (ctopt/spacecraft/environment.hpp): orbit, IGRF-13 dipole,
// GMST and the almanac sun direction.
#include "ctopt/spacecraft/environment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "common/expect_error.hpp"

namespace ctopt::spacecraft {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Seconds after the default epoch (JD 2458850.0) of a Julian date.
double seconds_after_default_epoch(double jd) { return (jd - kDefaultEpochJulianDate) * 86400.0; }

// Angle between two vectors, rad.
double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

TEST(SpacecraftEnvironment, OrbitRadiusAndMeanMotion) {
  const Environment env;
  EXPECT_DOUBLE_EQ(env.orbit_radius_km(), 6728.137);
  const double a = 6728.137;
  EXPECT_DOUBLE_EQ(env.mean_motion(), std::sqrt(398600.4418 / (a * a * a)));
  EXPECT_NEAR(env.mean_motion(), 1.1440016e-3, 1e-9);
  // Orbital period ≈ 91.5 min.
  EXPECT_NEAR(2.0 * std::numbers::pi / env.mean_motion(), 5492.287, 1e-3);
}

TEST(SpacecraftEnvironment, JulianDateCountsDaysFromTheEpoch) {
  const Environment env;
  EXPECT_EQ(env.julian_date(0.0), kDefaultEpochJulianDate);
  EXPECT_DOUBLE_EQ(env.julian_date(86400.0 * 1.5), kDefaultEpochJulianDate + 1.5);
}

TEST(SpacecraftEnvironment, PositionIsACircleInTheInclinedPlane) {
  const Environment env;
  const double a = env.orbit_radius_km();
  const double period = 2.0 * std::numbers::pi / env.mean_motion();
  // Start at the ascending node (RAAN 0, argument of latitude 0).
  EXPECT_LT((env.position_inertial(0.0) - Eigen::Vector3d(a, 0.0, 0.0)).norm(), 1e-9);
  EXPECT_LT((env.position_inertial(period) - env.position_inertial(0.0)).norm(), 1e-6);
  const Eigen::Vector3d h_expected(0.0, -std::sin(35.0 * kDeg), std::cos(35.0 * kDeg));
  const double dt = 1e-2;
  for (int k = 0; k < 200; ++k) {
    const double t = k * period / 200.0 + 0.37;
    const Eigen::Vector3d r = env.position_inertial(t);
    EXPECT_NEAR(r.norm(), a, 1e-9);
    // Velocity by central differences; speed a n; angular momentum along the orbit normal.
    const Eigen::Vector3d v = (env.position_inertial(t + dt) - env.position_inertial(t - dt)) / (2.0 * dt);
    EXPECT_NEAR(v.norm(), a * env.mean_motion(), 1e-6);
    const Eigen::Vector3d h = r.cross(v).normalized();
    EXPECT_LT((h - h_expected).norm(), 1e-9);
    EXPECT_NEAR(std::acos(h.z()), 35.0 * kDeg, 1e-9);  // inclination
  }
  // The highest latitude reached is the inclination.
  const Eigen::Vector3d top = env.position_inertial(period / 4.0);
  EXPECT_NEAR(std::asin(top.z() / top.norm()), 35.0 * kDeg, 1e-12);
}

TEST(SpacecraftEnvironment, OtherAltitudeAndInclination) {
  Environment env;
  env.altitude_km = 600.0;
  env.inclination_deg = 97.0;
  EXPECT_DOUBLE_EQ(env.orbit_radius_km(), 6978.137);
  const Eigen::Vector3d r = env.position_inertial(0.25 * 2.0 * std::numbers::pi / env.mean_motion());
  EXPECT_NEAR(r.norm(), 6978.137, 1e-9);
  EXPECT_NEAR(std::atan2(r.z(), r.y()), 97.0 * kDeg, 1e-12);
}

TEST(SpacecraftEnvironment, DipoleMatchesHandComputedValues) {
  const double k = std::pow(6371.2 / 7000.0, 3);
  // On the x axis (r̂ = e_x, m·r̂ = g11): B = k (3 g11 e_x − m) = k (2 g11, −h11, −g10).
  const Eigen::Vector3d b_x = dipole_field_earth_fixed(Eigen::Vector3d(7000.0, 0.0, 0.0));
  EXPECT_LT((b_x - k * Eigen::Vector3d(-2901.8, -4652.5, 29404.8)).norm(), 1e-9);
  EXPECT_NEAR(b_x.x(), -2187.9483792058872, 1e-9);
  EXPECT_NEAR(b_x.z(), 22171.12981627723, 1e-9);
  // Over the north pole (m·r̂ = g10): B = k (−g11, −h11, 2 g10), pointing down (into the earth).
  const Eigen::Vector3d b_z = dipole_field_earth_fixed(Eigen::Vector3d(0.0, 0.0, 7000.0));
  EXPECT_LT((b_z - k * Eigen::Vector3d(1450.9, -4652.5, -58809.6)).norm(), 1e-9);
  // Scaling with (R/|r|)³.
  const Eigen::Vector3d r(3000.0, -4000.0, 5000.0);
  EXPECT_LT((dipole_field_earth_fixed(2.0 * r) - dipole_field_earth_fixed(r) / 8.0).norm(), 1e-10);
}

TEST(SpacecraftEnvironment, DipoleIsMinusTheGradientOfThePotential) {
  // V(r) = R³ (m·r)/|r|³ (degree-1 IGRF potential, nT km); B = −∇V by central differences.
  const Eigen::Vector3d m(-1450.9, 4652.5, -29404.8);
  const double radius = 6371.2;
  const auto potential = [&](const Eigen::Vector3d& r) {
    return radius * radius * radius * m.dot(r) / std::pow(r.norm(), 3);
  };
  for (const Eigen::Vector3d& r : {Eigen::Vector3d(3000.0, -4000.0, 5000.0), Eigen::Vector3d(-6000.0, 2500.0, -1200.0),
                                   Eigen::Vector3d(100.0, 6700.0, 300.0)}) {
    Eigen::Vector3d gradient;
    const double step = 1e-2;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(i) * step;
      gradient(i) = (potential(r + e) - potential(r - e)) / (2.0 * step);
    }
    const Eigen::Vector3d b = dipole_field_earth_fixed(r);
    EXPECT_LT((b + gradient).norm(), 1e-6 * b.norm()) << r.transpose();
  }
}

TEST(SpacecraftEnvironment, FieldStrengthAlongTheOrbitIs25To50MicroTesla) {
  const Environment env;
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (int k = 0; k <= 1440; ++k) {  // one day, every minute
    const double b = env.magnetic_field_inertial(60.0 * k).norm();
    lo = std::min(lo, b);
    hi = std::max(hi, b);
  }
  EXPECT_GT(lo, 25000.0);
  EXPECT_LT(hi, 50000.0);
  // The orbit crosses the magnetic equator (|B| ≈ |m| (R/a)³ = 25.3 µT) and reaches ~45° latitude.
  EXPECT_LT(lo, 26000.0);
  EXPECT_GT(hi, 35000.0);
}

TEST(SpacecraftEnvironment, InertialFieldIsTheEarthFixedFieldRotatedByGmst) {
  const Environment env;
  for (const double t : {0.0, 1234.5, 40000.0, 86400.0 * 3.3}) {
    const Eigen::Matrix3d rz = Eigen::AngleAxisd(env.gmst(t), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d expected = rz * dipole_field_earth_fixed(rz.transpose() * env.position_inertial(t));
    EXPECT_LT((env.magnetic_field_inertial(t) - expected).norm(), 1e-9) << t;
  }
}

TEST(SpacecraftEnvironment, GmstAtJ2000AndItsRate) {
  Environment env;
  env.epoch_julian_date = 2451545.0;
  EXPECT_NEAR(env.gmst(0.0), 280.46061837 * kDeg, 1e-14);
  // One solar day later: 360.98564736629° more, i.e. 0.98564736629° modulo a turn.
  EXPECT_NEAR(env.gmst(86400.0), (280.46061837 + 0.98564736629) * kDeg, 1e-12);
  // One sidereal day (360/360.98564736629 days) brings the angle back.
  const double sidereal_day = 86400.0 * 360.0 / 360.98564736629;
  EXPECT_NEAR(env.gmst(sidereal_day), env.gmst(0.0), 1e-11);
  // Default epoch: 280.46061837° + 360.98564736629° · 7305 = 280.61462911845° (mod 360°).
  const Environment env2020;
  EXPECT_NEAR(env2020.gmst(0.0), 280.61462911845 * kDeg, 1e-10);
  for (int k = 0; k < 100; ++k) {
    const double theta = env2020.gmst(977.0 * k);
    EXPECT_GE(theta, 0.0);
    EXPECT_LT(theta, 2.0 * std::numbers::pi);
  }
}

TEST(SpacecraftEnvironment, SunDirectionIsUnitAndAtTheEquinoxesAndSolstices) {
  const Environment env;
  for (int k = 0; k < 400; ++k) EXPECT_NEAR(env.sun_direction_inertial(86400.0 * k).norm(), 1.0, 1e-15);
  // 2020-03-20 03:50 UTC (March equinox): toward +x (vernal equinox direction).
  EXPECT_LT(angle_between(env.sun_direction_inertial(seconds_after_default_epoch(2458928.6597)),
                          Eigen::Vector3d::UnitX()),
            0.01 * kDeg);
  // 2020-09-22 13:31 UTC (September equinox): toward −x.
  EXPECT_LT(angle_between(env.sun_direction_inertial(seconds_after_default_epoch(2459115.0632)),
                          -Eigen::Vector3d::UnitX()),
            0.01 * kDeg);
  // 2020-06-20 21:44 UTC (June solstice): declination +ε ≈ 23.436°, right ascension 90°.
  const Eigen::Vector3d june = env.sun_direction_inertial(seconds_after_default_epoch(2459021.4056));
  EXPECT_NEAR(std::asin(june.z()) / kDeg, 23.436, 0.01);
  EXPECT_NEAR(std::atan2(june.y(), june.x()) / kDeg, 90.0, 0.01);
  // 2020-12-21 10:02 UTC (December solstice): declination −23.436°.
  const Eigen::Vector3d december = env.sun_direction_inertial(seconds_after_default_epoch(2459204.9181));
  EXPECT_NEAR(std::asin(december.z()) / kDeg, -23.436, 0.01);
  // The sun moves about 0.9856°/day along the ecliptic.
  const double daily = angle_between(env.sun_direction_inertial(0.0), env.sun_direction_inertial(86400.0));
  EXPECT_NEAR(daily / kDeg, 1.0, 0.05);
}

TEST(SpacecraftEnvironment, SunDirectionDependsOnTheEpoch) {
  Environment env;
  env.epoch_julian_date = 2459021.4056;
  const Environment reference;
  EXPECT_LT((env.sun_direction_inertial(100.0) -
             reference.sun_direction_inertial(seconds_after_default_epoch(2459021.4056) + 100.0)).norm(),
            1e-9);
}

TEST(SpacecraftEnvironment, DipoleRejectsZeroAndNonFinitePositions) {
  test_support::expect_invalid([] { (void)dipole_field_earth_fixed(Eigen::Vector3d::Zero()); },
                               "dipole_field_earth_fixed: position [0, 0, 0] km, expected a finite nonzero vector");
  test_support::expect_invalid(
      [] { (void)dipole_field_earth_fixed(Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 1.0, 2.0)); },
      "position [nan, 1, 2]");
  test_support::expect_invalid(
      [] { (void)dipole_field_earth_fixed(Eigen::Vector3d(std::numeric_limits<double>::infinity(), 1.0, 2.0)); },
      "expected a finite nonzero vector");
}

}  // namespace
}  // namespace ctopt::spacecraft

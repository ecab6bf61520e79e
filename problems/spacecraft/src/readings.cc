// The sensor noise of Section IV.C (values of Crassidis & Markley 2003, see readings.hpp).
#include "ctopt/spacecraft/readings.hpp"

#include <cmath>
#include <string>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"

namespace ctopt::spacecraft {

SensorNoise SensorNoise::paper(double noise_factor) {
  if (!std::isfinite(noise_factor) || noise_factor <= 0.0) {
    throw InvalidArgument("SensorNoise::paper: noise_factor = " + format_double(noise_factor) +
                          ", expected a finite value > 0");
  }
  const double sqrt10 = std::sqrt(10.0);
  SensorNoise n;
  n.gyro_rate = noise_factor * sqrt10 * 1e-7;        // R_gω = (0.3 µrad/s)² at 1 Hz (Eq. 46a)
  n.gyro_bias_walk = noise_factor * sqrt10 * 1e-10;  // Q_b corrected (Eq. 46b, NOTES.md)
  n.sun = noise_factor * 5e-3;                       // R_S = (5 mrad)²
  n.tam = noise_factor * 50.0;                       // R_B = (50 nT)²
  return n;
}

}  // namespace ctopt::spacecraft

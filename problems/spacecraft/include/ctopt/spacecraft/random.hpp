/// \file
/// ctopt/spacecraft/random.hpp — the deterministic random numbers of the spacecraft simulator.
///
/// The simulator must give bit-identical data for the same seed with any C++ standard library and
/// any number of threads, so it does not use the distributions of `<random>` (their algorithms are
/// unspecified and differ between libraries). Everything here is written out:
///
///  * splitmix64 (Steele, Lea, Flood 2014): the 64-bit finalizer mix64 and the Weyl-sequence
///    generator built on it. stream_seed(seed, stream) derives one 64-bit seed per named stream, so
///    every random quantity of a run (RandomStream) has its own independent sequence: adding a
///    draw to one stream never shifts another.
///  * xoshiro256** (Blackman, Vigna 2018): the generator of one stream, 256 bits of state filled
///    from the stream seed by four splitmix64 outputs (never all zero).
///  * uniform(): a double in [0, 1) from the top 53 bits of one output (exact multiples of 2⁻⁵³).
///  * normal(): standard normal variates by the Marsaglia polar method (pairs; the second of each
///    pair is kept for the next call).
///  * unit_vector(): uniform on the sphere S², Marsaglia's (1972) method from a point of the unit
///    disk; unit_quaternion(): uniform on S³ (hence Haar-uniform on SO(3)), Marsaglia's method from
///    two points of the unit disk. Both use only +, ×, ÷ and √ (correctly rounded in IEEE 754).
///
/// Reproducibility: the integer generators and uniform(), unit_vector(), unit_quaternion() are
/// bit-exact on every IEEE-754 machine; normal() also calls std::log, which comes from the
/// platform's math library (the same library gives the same bits; the simulator's sin/cos likewise).
#pragma once

#include <cmath>
#include <cstdint>

#include <Eigen/Core>

namespace ctopt::spacecraft {

/// The named random streams of one simulated run (ctopt/spacecraft/simulation.hpp); the value is
/// the stream id mixed with the seed by stream_seed. Never renumber: it would change every run.
enum class RandomStream : std::uint64_t {
  kInitialState = 1,   ///< initial attitude q_BI(0) and the direction of ω(0)
  kProcessNoise = 2,   ///< the process-noise torque w of Eq. (53), one draw per integration step
  kBiasWalk = 3,       ///< the gyro-bias random walk of Eq. (46b), one draw per integration step
  kGyroNoise = 4,      ///< gyroscope measurement noise n_gω (Eq. 46a)
  kSunNoise = 5,       ///< sun-sensor measurement noise (Eq. 43)
  kTamNoise = 6,       ///< magnetometer measurement noise (Eq. 43)
  kPriorMeanAxis = 7,  ///< the rotation axis of the prior-mean error (Section IV.E)
};

/// The splitmix64 finalizer: a bijection of 64-bit integers with good avalanche.
constexpr std::uint64_t splitmix64_mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// One step of the splitmix64 generator: advances `state` by the golden-ratio increment and
/// returns the mixed new state.
constexpr std::uint64_t splitmix64_next(std::uint64_t& state) {
  state += 0x9E3779B97F4A7C15ULL;
  return splitmix64_mix(state);
}

/// The seed of stream `stream` of run `seed`: the first splitmix64 output of a state made from the
/// run seed's own splitmix64 output and the stream id, so that nearby seeds and nearby stream ids
/// give unrelated streams.
constexpr std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t s = seed;
  std::uint64_t state = splitmix64_next(s) ^ splitmix64_mix(stream * 0xD1B54A32D192ED03ULL + 1);
  return splitmix64_next(state);
}

/// The seed of a named stream of run `seed`.
constexpr std::uint64_t stream_seed(std::uint64_t seed, RandomStream stream) {
  return stream_seed(seed, static_cast<std::uint64_t>(stream));
}

/// A xoshiro256** generator with the distributions the simulator needs (see header).
class Random {
 public:
  /// The generator of stream `stream` of run `seed`.
  Random(std::uint64_t seed, RandomStream stream) : Random(stream_seed(seed, stream)) {}

  /// A generator whose 256-bit state is four splitmix64 outputs starting at `seed`.
  explicit Random(std::uint64_t seed) {
    std::uint64_t state = seed;
    for (std::uint64_t& word : s_) word = splitmix64_next(state);
  }

  /// The next 64 random bits (xoshiro256**).
  std::uint64_t next_u64() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  /// A uniform double in [0, 1): the top 53 bits of next_u64() times 2⁻⁵³.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

  /// A uniform double in [-1, 1) (2 uniform() − 1, exact).
  double uniform_symmetric() { return 2.0 * uniform() - 1.0; }

  /// A standard normal variate (Marsaglia polar method): draw (u, v) uniform in the square
  /// [-1, 1)² until 0 < s = u² + v² < 1, then u·f and v·f with f = √(−2 ln s / s) are independent
  /// N(0, 1); the second is returned by the next call.
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u = 0.0, v = 0.0, s = 0.0;
    do {
      u = uniform_symmetric();
      v = uniform_symmetric();
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * f;
    has_spare_ = true;
    return u * f;
  }

  /// Three independent standard normals (x, y, z drawn in this order).
  Eigen::Vector3d normal3() {
    const double x = normal();
    const double y = normal();
    const double z = normal();
    return {x, y, z};
  }

  /// A uniformly random unit vector of R³ (Marsaglia 1972): (u, v) uniform in the unit disk,
  /// s = u² + v², then [2u√(1−s), 2v√(1−s), 1 − 2s].
  Eigen::Vector3d unit_vector() {
    double u = 0.0, v = 0.0, s = 0.0;
    do {
      u = uniform_symmetric();
      v = uniform_symmetric();
      s = u * u + v * v;
    } while (s >= 1.0);
    const double r = 2.0 * std::sqrt(1.0 - s);
    return Eigen::Vector3d(u * r, v * r, 1.0 - 2.0 * s).normalized();
  }

  /// The coefficients [x, y, z, w] of a uniformly random unit quaternion (Haar measure on S³,
  /// Marsaglia 1972): (x, y) uniform in the unit disk with s₁ = x² + y², (u, v) likewise with
  /// 0 < s₂ = u² + v², then [x, y, u√((1−s₁)/s₂), v√((1−s₁)/s₂)].
  Eigen::Vector4d unit_quaternion() {
    double x = 0.0, y = 0.0, s1 = 0.0;
    do {
      x = uniform_symmetric();
      y = uniform_symmetric();
      s1 = x * x + y * y;
    } while (s1 >= 1.0);
    double u = 0.0, v = 0.0, s2 = 0.0;
    do {
      u = uniform_symmetric();
      v = uniform_symmetric();
      s2 = u * u + v * v;
    } while (s2 >= 1.0 || s2 == 0.0);
    const double f = std::sqrt((1.0 - s1) / s2);
    return Eigen::Vector4d(x, y, u * f, v * f).normalized();
  }

 private:
  /// Left rotation of x by k bits (0 < k < 64).
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

  std::uint64_t s_[4] = {0, 0, 0, 0};  ///< xoshiro256** state
  double spare_ = 0.0;                 ///< the second normal of the last polar pair
  bool has_spare_ = false;             ///< whether spare_ is still unused
};

}  // namespace ctopt::spacecraft

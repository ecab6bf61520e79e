// The initial-state search (ctopt/spacecraft/initial_state_search.hpp).
#include "ctopt/spacecraft/initial_state_search.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/lie/skew.hpp"
#include "ctopt/spacecraft/mekf_model.hpp"

namespace ctopt::spacecraft {

namespace {

using mekf::Matrix6d;
using mekf::Vector6d;

constexpr double kPi = 3.14159265358979323846;
/// Readings closer than this are at the same time, s.
constexpr double kTimeMatch = 1e-9;
/// Longest RK4 substep of the dynamics form, s: the attitude moves by |ω| h per substep, and RK4's
/// local error (|ω| h)⁵/120 is below 1e-10 rad for |ω| h < 0.02 (1 deg/s) — far below the sensors.
constexpr double kMaxSubstep = 1.0;

/// A used bearing reading, whitened: e = (y − C(q) r) / σ.
struct Bearing {
  double t;
  Eigen::Vector3d measured;
  Eigen::Vector3d reference;
  double inverse_sigma;
};

/// A Gaussian prior on x₀ in the error-state chart: attitude N(mean, σ_q² 1) on the rotation vector
/// of q(0) mean⁻¹, rate N(mean, σ_r² 1) (inverse σ 0 = no rate term).
struct StatePrior {
  S3 attitude;
  double attitude_inverse_sigma = 0.0;
  Eigen::Vector3d rate = Eigen::Vector3d::Zero();
  double rate_inverse_sigma = 0.0;
};

/// J_l⁻¹(φ) of SO(3) for the rotation vector φ: d log(Exp(δ) g) / dδ at δ = 0 with φ = log g.
Eigen::Matrix3d left_jacobian_inverse(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const Eigen::Matrix3d p = skew(phi);
  if (theta < 1e-4) return Eigen::Matrix3d::Identity() - 0.5 * p + p * p / 12.0;
  const double c = 1.0 / (theta * theta) - (1.0 + std::cos(theta)) / (2.0 * theta * std::sin(theta));
  return Eigen::Matrix3d::Identity() - 0.5 * p + c * p * p;
}

/// The cost J (see header) and its Gauss–Newton normal equations over the readings up to a window.
class RigidBodyObjective {
 public:
  RigidBodyObjective(const SensorReadings& readings, const EstimatorSettings& settings, double t_end)
      : gyro_form_(settings.sensors.gyro), gyro_(readings.gyro), dynamics_(settings.model, kMaxSubstep) {
    const auto add = [&](const std::vector<BearingReading>& list, double sigma) {
      for (const BearingReading& r : list)
        if (r.t >= 0.0 && r.t <= t_end + kTimeMatch) bearings_.push_back({r.t, r.measured, r.reference, 1.0 / sigma});
    };
    if (settings.sensors.sun) add(readings.sun, settings.noise.sun);
    if (settings.sensors.tam) add(readings.tam, settings.noise.tam);
    std::stable_sort(bearings_.begin(), bearings_.end(), [](const Bearing& a, const Bearing& b) { return a.t < b.t; });
    if (bearings_.empty())
      throw InvalidArgument("search_initial_state: no reading of a used bearing sensor in [0, " + format_double(t_end) +
                            "] s, expected at least one");
    prior_.attitude = settings.prior_attitude_mean;
    prior_.attitude_inverse_sigma = 1.0 / settings.prior_attitude_sigma;
    if (gyro_form_) {
      prior_.rate = settings.prior_bias_mean;
      prior_.rate_inverse_sigma = 1.0 / settings.prior_bias_sigma;
      if (gyro_.empty()) throw InvalidArgument("search_initial_state: the gyro is used but has no reading");
    }
  }

  const std::vector<Bearing>& bearings() const { return bearings_; }
  bool gyro_form() const { return gyro_form_; }
  const StatePrior& prior() const { return prior_; }

  /// J over the bearings with t ≤ window (plus the priors and `anchor`), and if `h`, the normal
  /// equations H = Σ JᵀJ, g = Σ Jᵀe; with `sequence`, the attitude at every bearing time (and 0).
  double evaluate(const RigidBodyState& x, double window, const StatePrior* anchor, Matrix6d* h, Vector6d* g,
                  AttitudeSequence* sequence = nullptr) const {
    double cost = 0.0;
    if (h) {
      h->setZero();
      g->setZero();
    }
    add_prior(x, prior_, cost, h, g);
    if (anchor) add_prior(x, *anchor, cost, h, g);
    S3 q = x.attitude;
    Eigen::Vector3d omega = x.rate;  // dynamics form: the propagated rate
    Matrix6d phi = Matrix6d::Identity();
    double t = 0.0;
    std::size_t k = 0;  // gyro form: the reading at or before t
    if (sequence) {
      sequence->times.assign(1, 0.0);
      sequence->attitudes.assign(1, q);
    }
    const auto advance = [&](double t1) {
      if (!gyro_form_) {
        if (t1 > t) {
          const mekf::Propagation p = dynamics_.step(q, omega, t, t1 - t, false);
          q = p.attitude;
          omega = p.omega;
          phi = p.transition * phi;
        }
        t = t1;
        return;
      }
      while (t < t1 - kTimeMatch) {
        while (k + 1 < gyro_.size() && gyro_[k + 1].t <= t + kTimeMatch) ++k;
        const bool inside = k + 1 < gyro_.size() && gyro_[k].t <= t + kTimeMatch;
        const double next = inside ? std::min(gyro_[k + 1].t, t1) : t1;
        const Eigen::Vector3d rate = inside ? 0.5 * (gyro_[k].rate + gyro_[k + 1].rate) : gyro_[k].rate;
        const mekf::Propagation p = mekf::propagate_gyro(q, rate - x.rate, next - t, 0.0, 0.0);
        q = p.attitude;
        phi = p.transition * phi;
        t = next;
      }
    };
    for (const Bearing& b : bearings_) {
      if (b.t > window + kTimeMatch) break;
      advance(b.t);
      const Eigen::Vector3d predicted = q.act(b.reference);
      const Eigen::Vector3d e = b.inverse_sigma * (b.measured - predicted);
      cost += 0.5 * e.squaredNorm();
      if (h) {
        // e(δ) ≈ e + S [C(q̂) r]^× δθ(t), δθ(t) = Φ_θ δx₀ (the MEKF's H with the sign of e = y − h).
        const Eigen::Matrix<double, 3, 6> j = (b.inverse_sigma * skew(predicted)) * phi.topRows<3>();
        h->noalias() += j.transpose() * j;
        g->noalias() += j.transpose() * e;
      }
      if (sequence && b.t > sequence->times.back() + kTimeMatch) {
        sequence->times.push_back(b.t);
        sequence->attitudes.push_back(q);
      }
    }
    return cost;
  }

 private:
  static void add_prior(const RigidBodyState& x, const StatePrior& p, double& cost, Matrix6d* h, Vector6d* g) {
    if (p.attitude_inverse_sigma > 0.0) {
      S3 d = x.attitude * p.attitude.inverse();
      if (d.w() < 0.0) d = S3::from_coeffs(-d.coeffs());  // q and −q are one rotation
      const Eigen::Vector3d phi = mekf::rotation_log(d);
      const Eigen::Vector3d e = p.attitude_inverse_sigma * phi;
      cost += 0.5 * e.squaredNorm();
      if (h) {
        const Eigen::Matrix3d j = p.attitude_inverse_sigma * left_jacobian_inverse(phi);
        h->topLeftCorner<3, 3>().noalias() += j.transpose() * j;
        g->head<3>().noalias() += j.transpose() * e;
      }
    }
    if (p.rate_inverse_sigma > 0.0) {
      const Eigen::Vector3d e = p.rate_inverse_sigma * (x.rate - p.rate);
      cost += 0.5 * e.squaredNorm();
      if (h) {
        h->bottomRightCorner<3, 3>() += p.rate_inverse_sigma * p.rate_inverse_sigma * Eigen::Matrix3d::Identity();
        g->tail<3>() += p.rate_inverse_sigma * e;
      }
    }
  }

  bool gyro_form_;
  const std::vector<GyroReading>& gyro_;
  mekf::DynamicsPropagation dynamics_;
  std::vector<Bearing> bearings_;
  StatePrior prior_;
};

RigidBodyState updated(const RigidBodyState& x, const Vector6d& d) {
  return {(mekf::rotation_exp(d.head<3>()) * x.attitude).normalized(), x.rate + d.tail<3>()};
}

/// Levenberg–Marquardt (Marquardt's scaled diagonal, Nielsen's λ update) on x from its value;
/// returns J at the result.
double refine(const RigidBodyObjective& objective, RigidBodyState& x, double window, const StatePrior* anchor,
              int max_iterations) {
  Matrix6d h;
  Vector6d g;
  double cost = objective.evaluate(x, window, anchor, &h, &g);
  double lambda = 1e-3, nu = 2.0;
  for (int it = 0; it < max_iterations && std::isfinite(cost); ++it) {
    Matrix6d a = h;
    for (int i = 0; i < 6; ++i) a(i, i) += lambda * std::max(h(i, i), 1e-12);
    const Vector6d d = -a.ldlt().solve(g);
    if (!d.allFinite()) break;
    const RigidBodyState candidate = updated(x, d);
    Matrix6d h_new;
    Vector6d g_new;
    const double c = objective.evaluate(candidate, window, anchor, &h_new, &g_new);
    const double predicted = 0.5 * d.dot(lambda * h.diagonal().cwiseMax(1e-12).cwiseProduct(d) - g);
    if (std::isfinite(c) && c < cost) {
      const double rho = predicted > 0.0 ? (cost - c) / predicted : 0.0;
      const bool small = cost - c <= 1e-10 * cost || d.norm() <= 1e-12;
      x = candidate;
      cost = c;
      h = h_new;
      g = g_new;
      lambda *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
      nu = 2.0;
      if (small) break;
    } else {
      lambda *= nu;
      nu *= 2.0;
      if (lambda > 1e16) break;
    }
  }
  return cost;
}

/// q(0) of start i: Exp(ψ_i ŷ₀) q_a with C(q_a) b̂₀ = ŷ₀ (see header).
S3 base_attitude(const Bearing& first) {
  const Eigen::Vector3d y = first.measured.normalized(), r = first.reference.normalized();
  // The rotation matrix taking r to y: C(q_a) with C(q) x = q.act(x).
  const Eigen::Matrix3d c = Eigen::Quaterniond::FromTwoVectors(r, y).toRotationMatrix();
  return S3::from_rotation_matrix(c);
}

struct Start {
  RigidBodyState state;
  StatePrior cell;
  double cost = 0.0;
};

bool same_point(const RigidBodyState& a, const RigidBodyState& b) {
  S3 d = a.attitude * b.attitude.inverse();
  if (d.w() < 0.0) d = S3::from_coeffs(-d.coeffs());
  return mekf::rotation_log(d).norm() < 1e-3 && (a.rate - b.rate).norm() < 1e-5;
}

}  // namespace

void check_search_options(const InitialStateSearchOptions& o) {
  const auto positive_int = [](int v, const char* name) {
    if (v < 1)
      throw InvalidArgument(std::string("search.") + name + " = " + std::to_string(v) + ", expected an integer >= 1");
  };
  positive_int(o.attitude_starts, "attitude_starts");
  positive_int(o.iterations_per_window, "iterations_per_window");
  positive_int(o.final_iterations, "final_iterations");
  if (!std::isfinite(o.first_window) || !(o.first_window > 0.0))
    throw InvalidArgument("search.first_window = " + format_double(o.first_window) + " s, expected a finite value > 0");
  if (!std::isfinite(o.rate_prior_sigmas) || !(o.rate_prior_sigmas >= 0.0))
    throw InvalidArgument("search.rate_prior_sigmas = " + format_double(o.rate_prior_sigmas) +
                          ", expected a finite value >= 0");
  if (!std::isfinite(o.prune_threshold) || !(o.prune_threshold >= 0.0))
    throw InvalidArgument("search.prune_threshold = " + format_double(o.prune_threshold) +
                          ", expected a finite value >= 0");
}

AttitudeSequence rigid_body_sequence(const SensorReadings& readings, const EstimatorSettings& settings,
                                     const RigidBodyState& state, double t_end) {
  const RigidBodyObjective objective(readings, settings, t_end);
  AttitudeSequence sequence;
  objective.evaluate(state, t_end, nullptr, nullptr, nullptr, &sequence);
  return sequence;
}

double rigid_body_cost(const SensorReadings& readings, const EstimatorSettings& settings, const RigidBodyState& state,
                       double t_end) {
  const RigidBodyObjective objective(readings, settings, t_end);
  return objective.evaluate(state, t_end, nullptr, nullptr, nullptr);
}

InitialStateSearch search_initial_state(const SensorReadings& readings, const EstimatorSettings& settings,
                                        double t_end, const InitialStateSearchOptions& options) {
  if (!std::isfinite(t_end) || !(t_end > 0.0))
    throw InvalidArgument("search_initial_state: t_end = " + format_double(t_end) + " s, expected a finite value > 0");
  try {
    check_search_options(options);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(std::string("search_initial_state: ") + e.what());
  }
  const RigidBodyObjective objective(readings, settings, t_end);
  const bool gyro_form = objective.gyro_form();
  const double period = std::isfinite(readings.sensor_period) && readings.sensor_period > 0.0 ? readings.sensor_period : 1.0;
  const double first_window = std::min(t_end, std::max(options.first_window, 8.0 * period));

  // The grid of starts (see header).
  const Bearing& first = objective.bearings().front();
  const Eigen::Vector3d axis = first.measured.normalized();
  const S3 base = base_attitude(first);
  const double spacing = 1.0 / first_window;  // rad/s
  const double rate_sigma = gyro_form ? settings.prior_bias_sigma : settings.prior_rate_sigma;
  const int half = static_cast<int>(std::floor(options.rate_prior_sigmas * rate_sigma / spacing + 1e-9));
  const Eigen::Vector3d rate_mean = gyro_form ? settings.prior_bias_mean : Eigen::Vector3d::Zero();
  std::vector<Start> starts;
  for (int i = 0; i < options.attitude_starts; ++i) {
    const S3 q0 = (mekf::rotation_exp((2.0 * kPi * i / options.attitude_starts) * axis) * base).normalized();
    for (int j = -half; j <= half; ++j) {
      Start s;
      s.state = {q0, rate_mean + (j * spacing) * axis};
      s.cell.attitude = q0;
      s.cell.attitude_inverse_sigma = options.attitude_starts / kPi;
      s.cell.rate = s.state.rate;
      s.cell.rate_inverse_sigma = half > 0 ? 2.0 / spacing : 0.0;
      starts.push_back(s);
    }
  }

  InitialStateSearch result;
  result.starts = static_cast<int>(starts.size());
  for (double window = first_window;; window = std::min(2.0 * window, t_end)) {
    const bool last = window >= t_end;
    for (Start& s : starts) {
      const StatePrior* anchor = options.anchors && !last ? &s.cell : nullptr;
      s.cost = refine(objective, s.state, window, anchor, last ? options.final_iterations : options.iterations_per_window);
    }
    std::stable_sort(starts.begin(), starts.end(), [](const Start& a, const Start& b) { return a.cost < b.cost; });
    std::vector<Start> kept;
    for (const Start& s : starts) {
      if (!std::isfinite(s.cost) || s.cost > starts.front().cost + options.prune_threshold) break;
      if (std::none_of(kept.begin(), kept.end(), [&](const Start& k) { return same_point(k.state, s.state); }))
        kept.push_back(s);
    }
    if (kept.empty()) kept.push_back(starts.front());  // every cost non-finite: keep one to report
    starts = std::move(kept);
    result.windows.push_back(window);
    result.survivors.push_back(static_cast<int>(starts.size()));
    if (last) break;
  }
  for (const Start& s : starts) result.minima.push_back({s.state, s.cost});
  objective.evaluate(result.minima.front().state, t_end, nullptr, nullptr, nullptr, &result.sequence);
  return result;
}

}  // namespace ctopt::spacecraft

/// \file
/// bench/ceres/ceres_functors.hpp — the residuals of the spacecraft problems as Ceres autodiff
/// functors, the way a Ceres user would write them, on the same spline formula as ctopt.
///
/// Spline (seed paper Eq. 12, cumulative form): with the O active vertices g_0 … g_{O−1} at t and
/// the cumulative basis β_j(t) and its time derivatives (ctopt/spline/basis.hpp, precomputed per
/// residual when it is built, as ctopt does; only the quaternion algebra runs on Jets):
///
///     φ_j = log(g_{j−1}⁻¹ g_j),  P_0 = g_0,  P_j = P_{j−1} exp(β_j φ_j),  q(t) = P_{O−1},
///     a_j = Ad(P_{j−1}) φ_j,  w = Σ_j β̇_j a_j,  ẇ = Σ_j β̈_j a_j + β̇_j ad(w_{j−1}) a_j,
///     ω_b = −2 w (Eq. 36),  α_b = −2 ẇ (Eq. 37),  ad(x) y = 2 x × y (S3),
///
/// the body-rate recursion of ctopt/spline/segment_kernel.hpp (w_{j−1} the prefix sum before term j).
/// The bias spline is b(t) = Σ_j B_j(t) c_j with the (non-cumulative) basis B_j (Eq. 10).
///
/// Residuals (sqrt-information s = 1/σ, times sqrt(w_i) for a quadrature node; as ctopt's
/// residuals.hpp and spline_problem.hpp):
///
///     bearing   s (y − Rot_q(t)(b_I))                       O quaternion blocks          (Eq. 44)
///     gyro      s (ϖ − ω_b(t) − b(t))                       O quaternion + O bias blocks (Eq. 47)
///     bias rate s ḃ(t)                                      O bias blocks                (Eq. 49)
///     dynamics  s (I α_b + ω_b × I ω_b − u(t))              O quaternion blocks          (Eq. 54)
///     attitude prior  s 2 log(q(0) μ_A⁻¹)                   O quaternion blocks
///     bias prior      s (b(0) − μ_b)                        O bias blocks
///
/// Each is a ceres::AutoDiffCostFunction<F, 3, 4 … 4, 3 … 3> with one parameter block per vertex
/// (quaternion blocks of 4, bias blocks of 3), so the Jet dimension is 4 O, 3 O or 7 O. Included only
/// by ceres_o<O>.cc (one translation unit per order).
#pragma once

#include <array>
#include <cstddef>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <ceres/autodiff_cost_function.h>

#include "ceres_problem.hpp"
#include "ctopt/spline/basis.hpp"
#include "s3_jet.hpp"

namespace ctopt::bench {

namespace detail {

template <int I>
inline constexpr int kQuaternionBlock = 4;  ///< size of an attitude-vertex block (for pack expansion)
template <int I>
inline constexpr int kBiasBlock = 3;  ///< size of a bias-vertex block (for pack expansion)

/// ceres::AutoDiffCostFunction<F, 3, 4 × NQ, 3 × NB>.
template <class F, class QSeq, class BSeq>
struct AutoDiffFor;
template <class F, int... Q, int... B>
struct AutoDiffFor<F, std::integer_sequence<int, Q...>, std::integer_sequence<int, B...>> {
  using type = ceres::AutoDiffCostFunction<F, 3, kQuaternionBlock<Q>..., kBiasBlock<B>...>;
};

/// Ceres calls a functor with one `const T*` per parameter block and then `T* residuals`; this base
/// gathers the block pointers into an array and calls Derived::evaluate(blocks, residuals).
template <class Derived>
struct GatherBlocks {
  /// Called by Ceres with (block_0, …, block_{n−1}, residuals).
  template <typename... Args>
  bool operator()(Args... args) const {
    return gather(std::forward_as_tuple(args...), std::make_index_sequence<sizeof...(Args) - 1>{});
  }

 private:
  template <typename Tuple, std::size_t... I>
  bool gather(const Tuple& args, std::index_sequence<I...>) const {
    using ResidualPointer = std::tuple_element_t<sizeof...(I), Tuple>;
    using T = std::remove_pointer_t<std::remove_reference_t<ResidualPointer>>;
    const std::array<const T*, sizeof...(I)> blocks{std::get<I>(args)...};
    return static_cast<const Derived&>(*this).evaluate(blocks, std::get<sizeof...(I)>(args));
  }
};

/// The attitude spline at one time from the O quaternion blocks blocks[0 … O−1] (see header):
/// Level 0 the value, 1 also w, 2 also ẇ; NeedValue = false skips the last exp when only rates are
/// used. False if some g_{j−1}⁻¹ g_j = −1 (no logarithm).
template <int Level, bool NeedValue, int O, typename T, std::size_t N>
bool s3_spline(const std::array<const T*, N>& blocks, const Eigen::Matrix<double, O, 4>& beta,
               std::type_identity_t<Quat<T>>* value, std::type_identity_t<Vec3<T>>* w,
               std::type_identity_t<Vec3<T>>* w_dot) {
  Quat<T> previous = quat_at(blocks[0]);
  Quat<T> P = previous;
  Vec3<T> rate = Vec3<T>::Zero(), rate_dot = Vec3<T>::Zero();
  for (int j = 1; j < O; ++j) {
    const Quat<T> g = quat_at(blocks[j]);
    Vec3<T> phi;
    if (!s3_log(quat_product(quat_conjugate(previous), g), phi)) return false;
    if constexpr (Level >= 1) {
      const Vec3<T> a = quat_rotate(P, phi);  // Ad(P_{j−1}) φ_j
      if constexpr (Level >= 2) {
        const Vec3<T> ad_w_a = T(2.0) * rate.cross(a);  // ad(w_{j−1}) a_j
        rate_dot += T(beta(j, 2)) * a + T(beta(j, 1)) * ad_w_a;
      }
      rate += T(beta(j, 1)) * a;
    }
    if (NeedValue || j + 1 < O) P = quat_product(P, s3_exp<T>(T(beta(j, 0)) * phi));
    previous = g;
  }
  if (value != nullptr) *value = P;
  if (w != nullptr) *w = rate;
  if (w_dot != nullptr) *w_dot = rate_dot;
  return true;
}

/// Σ_j basis(j) c_j over the O bias blocks starting at blocks[First].
template <int First, int O, typename T, std::size_t N>
Vec3<T> bias_spline(const std::array<const T*, N>& blocks, const Eigen::Matrix<double, O, 1>& basis) {
  Vec3<T> v = Vec3<T>::Zero();
  for (int j = 0; j < O; ++j) {
    const T* c = blocks[First + j];
    v += T(basis(j)) * Vec3<T>(c[0], c[1], c[2]);
  }
  return v;
}

/// residuals[0 … 2] = s e.
template <typename T>
void write_residual(const Vec3<T>& e, double s, T* residuals) {
  for (int i = 0; i < 3; ++i) residuals[i] = T(s) * e(i);
}

}  // namespace detail

/// J_y: s (y − Rot_q(t)(b_I)) for one sun or TAM reading (Eq. 44).
template <int O>
struct BearingFunctor : detail::GatherBlocks<BearingFunctor<O>> {
  Eigen::Matrix<double, O, 4> beta;  ///< cumulative basis at t
  Eigen::Vector3d measured;          ///< y (body)
  Eigen::Vector3d reference;         ///< b_I (inertial)
  double s = 0.0;                    ///< 1/σ

  /// The residual from the O attitude blocks.
  template <typename T, std::size_t N>
  bool evaluate(const std::array<const T*, N>& blocks, T* residuals) const {
    Quat<T> q;
    if (!detail::s3_spline<0, true, O>(blocks, beta, &q, nullptr, nullptr)) return false;
    detail::write_residual<T>(measured.cast<T>() - quat_rotate(q, reference), s, residuals);
    return true;
  }
};

/// J_ω: s (ϖ − ω_b(t) − b(t)) for one gyro reading (Eq. 47).
template <int O>
struct GyroFunctor : detail::GatherBlocks<GyroFunctor<O>> {
  Eigen::Matrix<double, O, 4> beta;  ///< cumulative basis at t
  Eigen::Matrix<double, O, 1> basis; ///< bias-spline basis B_j(t)
  Eigen::Vector3d rate;              ///< ϖ
  double s = 0.0;                    ///< 1/σ_g

  /// The residual from the O attitude blocks and the O bias blocks.
  template <typename T, std::size_t N>
  bool evaluate(const std::array<const T*, N>& blocks, T* residuals) const {
    Vec3<T> w;
    if (!detail::s3_spline<1, false, O>(blocks, beta, nullptr, &w, nullptr)) return false;
    const Vec3<T> omega_b = T(-2.0) * w;
    detail::write_residual<T>(rate.cast<T>() - omega_b - detail::bias_spline<O, O>(blocks, basis), s, residuals);
    return true;
  }
};

/// J_b at one Simpson node: sqrt(w_i)/σ_u · ḃ(t) (Eq. 49).
template <int O>
struct BiasRateFunctor : detail::GatherBlocks<BiasRateFunctor<O>> {
  Eigen::Matrix<double, O, 1> basis_rate;  ///< dB_j/dt at the node
  double s = 0.0;                          ///< sqrt(w_i)/σ_u

  /// The residual from the O bias blocks.
  template <typename T, std::size_t N>
  bool evaluate(const std::array<const T*, N>& blocks, T* residuals) const {
    detail::write_residual<T>(detail::bias_spline<0, O>(blocks, basis_rate), s, residuals);
    return true;
  }
};

/// J_d at one Simpson node: sqrt(w_i)/σ_d · (I α_b + ω_b × I ω_b − u(t)) (Eq. 54).
template <int O>
struct DynamicsFunctor : detail::GatherBlocks<DynamicsFunctor<O>> {
  Eigen::Matrix<double, O, 4> beta;  ///< cumulative basis at the node
  Eigen::Matrix3d inertia;           ///< I, kg m²
  Eigen::Vector3d torque;            ///< u(t), N m
  double s = 0.0;                    ///< sqrt(w_i)/σ_d

  /// The residual from the O attitude blocks.
  template <typename T, std::size_t N>
  bool evaluate(const std::array<const T*, N>& blocks, T* residuals) const {
    Vec3<T> w, w_dot;
    if (!detail::s3_spline<2, false, O>(blocks, beta, nullptr, &w, &w_dot)) return false;
    const Vec3<T> omega = T(-2.0) * w, alpha = T(-2.0) * w_dot;
    const Eigen::Matrix<T, 3, 3> I = inertia.cast<T>();
    const Vec3<T> Iw = I * omega;
    detail::write_residual<T>(I * alpha + omega.cross(Iw) - torque.cast<T>(), s, residuals);
    return true;
  }
};

/// Attitude prior: s · 2 log(q(0) μ_A⁻¹).
template <int O>
struct AttitudePriorFunctor : detail::GatherBlocks<AttitudePriorFunctor<O>> {
  Eigen::Matrix<double, O, 4> beta;  ///< cumulative basis at t = 0
  Eigen::Vector4d mean_inverse;      ///< μ_A⁻¹ [x, y, z, w]
  double s = 0.0;                    ///< 1/σ_A

  /// The residual from the O attitude blocks.
  template <typename T, std::size_t N>
  bool evaluate(const std::array<const T*, N>& blocks, T* residuals) const {
    Quat<T> q;
    if (!detail::s3_spline<0, true, O>(blocks, beta, &q, nullptr, nullptr)) return false;
    Vec3<T> phi;
    if (!s3_log(quat_product(q, Quat<T>(mean_inverse.cast<T>())), phi)) return false;
    detail::write_residual<T>(T(2.0) * phi, s, residuals);
    return true;
  }
};

/// Bias prior: s (b(0) − μ_b).
template <int O>
struct BiasPriorFunctor : detail::GatherBlocks<BiasPriorFunctor<O>> {
  Eigen::Matrix<double, O, 1> basis;  ///< B_j(0)
  Eigen::Vector3d mean;               ///< μ_b
  double s = 0.0;                     ///< 1/σ_b

  /// The residual from the O bias blocks.
  template <typename T, std::size_t N>
  bool evaluate(const std::array<const T*, N>& blocks, T* residuals) const {
    detail::write_residual<T>(detail::bias_spline<0, O>(blocks, basis) - mean.cast<T>(), s, residuals);
    return true;
  }
};

template <int O>
void add_ceres_residuals(CeresSplineProblem& problem, const SideBySideProblem& spec) {
  using Quaternions = std::make_integer_sequence<int, O>;
  using None = std::make_integer_sequence<int, 0>;
  const KnotSequence& knots = spec.knots;
  const auto blocks = [&](int first, bool quaternions, bool biases) {
    std::vector<double*> list;
    for (int j = 0; j < O && quaternions; ++j) list.push_back(problem.q(first + j));
    for (int j = 0; j < O && biases; ++j) list.push_back(problem.b(first + j));
    return list;
  };
  ceres::Problem& p = problem.problem();
  for (const WeightedBearing& r : spec.bearings) {
    const CumulativeBasisValues<O> c = cumulative_basis<O>(knots, r.reading.t);
    auto* f = new BearingFunctor<O>;
    f->beta = c.beta;
    f->measured = r.reading.measured;
    f->reference = r.reading.reference;
    f->s = 1.0 / r.sigma;
    using Cost = typename detail::AutoDiffFor<BearingFunctor<O>, Quaternions, None>::type;
    p.AddResidualBlock(new Cost(f), nullptr, blocks(c.first_vertex, true, false));
  }
  {
    const CumulativeBasisValues<O> c = cumulative_basis<O>(knots, 0.0);
    auto* f = new AttitudePriorFunctor<O>;
    f->beta = c.beta;
    f->mean_inverse = spec.attitude_prior_mean.inverse().coeffs();
    f->s = 1.0 / spec.attitude_prior_sigma;
    using Cost = typename detail::AutoDiffFor<AttitudePriorFunctor<O>, Quaternions, None>::type;
    p.AddResidualBlock(new Cost(f), nullptr, blocks(c.first_vertex, true, false));
  }
  if (spec.gyro_based) {
    using Biases = std::make_integer_sequence<int, O>;
    for (const spacecraft::GyroReading& r : spec.gyro) {
      const CumulativeBasisValues<O> c = cumulative_basis<O>(knots, r.t);
      const BasisValues<O> b = basis_values<O>(knots, r.t);
      auto* f = new GyroFunctor<O>;
      f->beta = c.beta;
      f->basis = b.b.col(0);
      f->rate = r.rate;
      f->s = 1.0 / spec.gyro_sigma;
      using Cost = typename detail::AutoDiffFor<GyroFunctor<O>, Quaternions, Biases>::type;
      p.AddResidualBlock(new Cost(f), nullptr, blocks(c.first_vertex, true, true));
    }
    for (const expr::QuadraturePoint& node : spec.nodes) {
      const BasisValues<O> b = basis_values<O>(knots, node.t);
      auto* f = new BiasRateFunctor<O>;
      f->basis_rate = b.b.col(1);
      f->s = std::sqrt(node.weight) / spec.bias_walk_sigma;
      using Cost = typename detail::AutoDiffFor<BiasRateFunctor<O>, None, Biases>::type;
      p.AddResidualBlock(new Cost(f), nullptr, blocks(b.first_vertex, false, true));
    }
    {
      const BasisValues<O> b = basis_values<O>(knots, 0.0);
      auto* f = new BiasPriorFunctor<O>;
      f->basis = b.b.col(0);
      f->mean = spec.bias_prior_mean;
      f->s = 1.0 / spec.bias_prior_sigma;
      using Cost = typename detail::AutoDiffFor<BiasPriorFunctor<O>, None, Biases>::type;
      p.AddResidualBlock(new Cost(f), nullptr, blocks(b.first_vertex, false, true));
    }
  } else {
    for (const expr::QuadraturePoint& node : spec.nodes) {
      const CumulativeBasisValues<O> c = cumulative_basis<O>(knots, node.t);
      auto* f = new DynamicsFunctor<O>;
      f->beta = c.beta;
      f->inertia = spec.model.inertia;
      f->torque = spec.model.torque(node.t);
      f->s = std::sqrt(node.weight) / spec.model.torque_noise_density;
      using Cost = typename detail::AutoDiffFor<DynamicsFunctor<O>, Quaternions, None>::type;
      p.AddResidualBlock(new Cost(f), nullptr, blocks(c.first_vertex, true, false));
    }
  }
}

}  // namespace ctopt::bench

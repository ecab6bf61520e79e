// Group-valued (S3, left chart) parameter blocks: rotation averaging with known answers.
#include <cmath>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "ctopt/lie/s3.hpp"
#include "ctopt/solver/lie_group_manifold.hpp"
#include "ctopt/solver/solver.hpp"
#include "test_residuals.hpp"

namespace ctopt {
namespace {

using RowMatrix3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

/// r = log(z q⁻¹) for one S3 block q and a measurement z; left chart q ← exp(φ) q:
/// z (exp(φ) q)⁻¹ = g exp(−φ) with g = z q⁻¹, so J = −L(g) C(g) ... written out below.
class AbsoluteRotation final : public ResidualFunction {
 public:
  explicit AbsoluteRotation(const S3& z) : z_(z) {}
  int residual_dim() const override { return 3; }
  std::vector<ParameterBlockSize> parameter_block_sizes() const override { return {{4, 3}}; }
  bool evaluate(const double* const* p, double* r, double* const* j) const override {
    const S3 q = S3::project(Eigen::Map<const S3::Ambient>(p[0]));
    const S3 g = z_ * q.inverse();
    Eigen::Map<Eigen::Vector3d>{r} = g.log();
    // z q⁻¹ exp(−φ) = exp(−C(g) φ) g  ⇒  ∂log/∂φ = −L(g) C(g).
    if (j && j[0]) Eigen::Map<RowMatrix3>{j[0]} = -g.log_jacobian() * g.adjoint();
    return true;
  }

 private:
  S3 z_;
};

/// r = log(z_ij q_i q_j⁻¹) for blocks (q_i, q_j) and a relative measurement z_ij ≈ q_j q_i⁻¹.
class RelativeRotation final : public ResidualFunction {
 public:
  explicit RelativeRotation(const S3& z) : z_(z) {}
  int residual_dim() const override { return 3; }
  std::vector<ParameterBlockSize> parameter_block_sizes() const override { return {{4, 3}, {4, 3}}; }
  bool evaluate(const double* const* p, double* r, double* const* j) const override {
    const S3 qi = S3::project(Eigen::Map<const S3::Ambient>(p[0]));
    const S3 qj = S3::project(Eigen::Map<const S3::Ambient>(p[1]));
    const S3 g = z_ * qi * qj.inverse();
    Eigen::Map<Eigen::Vector3d>{r} = g.log();
    if (j) {
      const Eigen::Matrix3d l = g.log_jacobian();
      // z exp(φ) qi qj⁻¹ = exp(C(z) φ) g;   g (exp(φ) qj)⁻¹ = exp(−C(g) φ) g.
      if (j[0]) Eigen::Map<RowMatrix3>{j[0]} = l * z_.adjoint();
      if (j[1]) Eigen::Map<RowMatrix3>{j[1]} = -l * g.adjoint();
    }
    return true;
  }

 private:
  S3 z_;
};

Eigen::Vector3d random_vector(std::mt19937& rng, double sigma) {
  std::normal_distribution<double> n(0.0, sigma);
  return Eigen::Vector3d(n(rng), n(rng), n(rng));
}

TEST(RotationAveraging, JacobiansMatchFiniteDifferencesInTheLeftChart) {
  std::mt19937 rng(3);
  const S3 z = S3::exp(random_vector(rng, 0.5));
  const S3 qi = S3::exp(random_vector(rng, 0.5)), qj = S3::exp(random_vector(rng, 0.5));
  const RelativeRotation f(z);
  S3::Ambient ai = qi.coeffs(), aj = qj.coeffs();
  double r[3];
  RowMatrix3 ji, jj;
  double* jac[2] = {ji.data(), jj.data()};
  const double* params[2] = {ai.data(), aj.data()};
  ASSERT_TRUE(f.evaluate(params, r, jac));
  for (int which = 0; which < 2; ++which) {
    const auto residual_at = [&](const Eigen::VectorXd& phi) {
      S3::Ambient bi = ai, bj = aj;
      S3::Ambient& b = which == 0 ? bi : bj;
      b = (S3::exp(Eigen::Vector3d(phi)) * S3::from_coeffs(b)).coeffs();
      const double* pp[2] = {bi.data(), bj.data()};
      Eigen::VectorXd out(3);
      f.evaluate(pp, out.data(), nullptr);
      return out;
    };
    const Eigen::MatrixXd numeric = test::numeric_jacobian(residual_at, Eigen::VectorXd::Zero(3));
    const Eigen::Matrix3d analytic = which == 0 ? Eigen::Matrix3d(ji) : Eigen::Matrix3d(jj);
    EXPECT_NEAR((numeric - analytic).norm(), 0.0, 1e-8) << which;
  }
}

TEST(RotationAveraging, SymmetricMeasurementsAverageToTheTruth) {
  // z_k = exp(±ε_k) q_true: at q_true the residuals are ∓ε_k and the gradient Σ L(g)ᵀ r vanishes
  // (L(exp(v))ᵀ v = v), so the geodesic mean is exactly q_true.
  std::mt19937 rng(11);
  const S3 truth = S3::exp(Eigen::Vector3d(0.4, -0.9, 0.3));
  S3::Ambient q = S3::exp(Eigen::Vector3d(-0.5, 0.6, 0.9)).coeffs();  // far start (~ 110°)
  Problem p;
  const ParameterBlockId id = p.add_parameter_block(q.data(), 4, std::make_shared<LieGroupManifold<S3>>());
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector3d e = random_vector(rng, 0.2);
    p.add_residual_block(std::make_shared<AbsoluteRotation>(S3::exp(e) * truth), {id});
    p.add_residual_block(std::make_shared<AbsoluteRotation>(S3::exp(-e) * truth), {id});
  }
  SolverOptions o;
  o.function_tolerance = 1e-16;  // the optimal cost is not 0: stop on the step or gradient
  const Summary s = solve(p, o);
  EXPECT_TRUE(s.converged()) << s.full_report();
  EXPECT_NEAR(q.norm(), 1.0, 1e-14);
  // How close a cost-driven solve can get: at an error δ the cost exceeds the optimum F* (about
  // 0.2 here) by ½ H δ² with H of order 10, which falls below F*'s rounding ε F* once δ is a few
  // 1e-9; LM's accept/reject cannot tell such points apart, so the bound is 1e-8 (the clang
  // sanitizer build stops at 1.4e-9, the g++ Release build closer).
  EXPECT_LT(rotation_angle_between(S3::from_coeffs(q), truth), 1e-8);
}

TEST(RotationAveraging, NoiseFreeGraphWithOneFixedRotationRecoversAllRotations) {
  std::mt19937 rng(5);
  const int n = 40;
  std::vector<S3> truth;
  for (int i = 0; i < n; ++i) truth.push_back(S3::exp(random_vector(rng, 1.0)));
  std::vector<S3::Ambient> values(n);
  Problem p;
  const auto manifold = std::make_shared<LieGroupManifold<S3>>();
  std::vector<ParameterBlockId> ids;
  for (int i = 0; i < n; ++i) {
    values[static_cast<std::size_t>(i)] =
        i == 0 ? truth[0].coeffs() : (S3::exp(random_vector(rng, 0.15)) * truth[static_cast<std::size_t>(i)]).coeffs();
    ids.push_back(p.add_parameter_block(values[static_cast<std::size_t>(i)].data(), 4, manifold));
  }
  p.set_parameter_block_constant(ids[0]);  // gauge
  for (int i = 0; i < n; ++i) {
    for (int d : {1, 2, 5}) {
      const int j = (i + d) % n;
      const S3 z = truth[static_cast<std::size_t>(j)] * truth[static_cast<std::size_t>(i)].inverse();
      p.add_residual_block(std::make_shared<RelativeRotation>(z), {ids[static_cast<std::size_t>(i)], ids[static_cast<std::size_t>(j)]});
    }
  }
  SolverOptions o;
  o.num_threads = 2;
  const Summary s = solve(p, o);
  EXPECT_TRUE(s.converged()) << s.full_report();
  EXPECT_LT(s.final_cost, 1e-20);
  EXPECT_EQ(values[0], truth[0].coeffs());
  for (int i = 1; i < n; ++i) {
    EXPECT_LT(rotation_angle_between(S3::from_coeffs(values[static_cast<std::size_t>(i)]), truth[static_cast<std::size_t>(i)]), 1e-9) << i;
  }
}

}  // namespace
}  // namespace ctopt

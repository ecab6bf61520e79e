/// \file
/// ctopt/solver/lie_group_manifold.hpp — group-valued parameter blocks with the left chart.
///
/// A block stores the ambient coordinates of an element ḡ of a Lie group G (e.g. the quaternion
/// [ε; η] of S3, 4 numbers) and is updated by a step φ ∈ R^kDof on the LEFT,
///
///     ḡ ← exp(φ) ḡ        (seed paper Section III.D, Eq. 13, Algorithm 1 line 7),
///
/// the chart in which every Jacobian in ctopt is taken (see ctopt/lie/lie_group.hpp). After the
/// product the result is re-projected onto the group (G::project) so round-off does not let the
/// element drift off the group over many iterations. A ResidualFunction touching such a block must
/// report ∂r(exp(φ) ḡ)/∂φ at φ = 0 (residual_dim × kDof).
#pragma once

#include <Eigen/Core>

#include "ctopt/lie/lie_group.hpp"
#include "ctopt/solver/manifold.hpp"

namespace ctopt {

/// Manifold of a Lie group G with the left update exp(φ) ḡ and re-projection.
template <LieGroup G>
class LieGroupManifold final : public Manifold {
 public:
  int ambient_size() const override { return G::kAmbientDim; }
  int tangent_size() const override { return G::kDof; }
  /// x_plus = project(exp(δ) · project(x)) (Algorithm 1 line 7); x_plus may alias x.
  void plus(const double* x, const double* delta, double* x_plus) const override {
    const typename G::Ambient xa = Eigen::Map<const typename G::Ambient>(x);
    const typename G::Tangent d = Eigen::Map<const typename G::Tangent>(delta);
    const G updated = G::exp(d) * G::project(xa);
    Eigen::Map<typename G::Ambient> out(x_plus);
    out = G::project(updated.coeffs()).coeffs();
  }
};

}  // namespace ctopt

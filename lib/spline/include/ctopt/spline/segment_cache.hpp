/// \file
/// ctopt/spline/segment_cache.hpp — the per-segment quantities of a Lie-group spline that depend
/// only on its control vertices, computed once per state instead of once per residual.
///
/// A spline of order O evaluated at t combines the O active vertices g_{s(i)} … g_i through the
/// increments of consecutive vertices (segment_kernel.hpp, Eq. 12, 22, 24b):
///
///     d_k = g_{k−1}⁻¹ g_k,   φ_k = log d_k,   M_k = L(d_k) Ad(g_{k−1}⁻¹)      (k = 1 … K−1)
///
/// None of these depends on t. In an estimation problem every vertex pair is shared by the O
/// segments that contain it and by every residual (sensor reading, quadrature node) in those
/// segments, so SegmentKernel would compute each φ_k and M_k many times per solver iteration.
/// SegmentCache computes them once per state: refresh() reads the K vertices (ambient coordinates)
/// from the given memory and stores φ_k, M_k and a copy of the vertex values; SegmentKernel::compute
/// with the increments of lookup() then skips the logarithms and their Jacobians (the time-dependent
/// part — exp(β_j φ_j), its Jacobian and the products — is left).
///
/// Validity without an invalidation protocol: lookup(first, values) hands out the increments only
/// if the O vertex values it is given are bit-for-bit the values refresh() read (and, when Jacobians
/// are wanted, if refresh() computed M_k). Otherwise it returns nullptr and the caller evaluates
/// uncached. A stale cache (vertices changed since the last refresh, a trial point passed in other
/// memory, a finite-difference perturbation) is therefore never used, and a cached evaluation is
/// bit-identical to the uncached one: the same formulas on the same inputs. refresh() runs before
/// an evaluation pass (ctopt::EvaluationCallback, registered by expr::GroupSplineVariables::
/// cache_segments); lookup() only reads, so the evaluation can run on any number of threads.
///
/// A pair without a logarithm (S3: d_k = −1) is marked and never handed out: the uncached kernel
/// then throws its usual ctopt::DomainError. Cost: refresh O(K) logs and Jacobians, lookup O(O)
/// comparisons of kAmbientDim doubles. Memory: K (kAmbientDim + kDof + kDof²) doubles.
///
/// Errors: refresh() throws ctopt::InvalidArgument if the number of vertex pointers is not K or
/// one is null; a non-finite vertex value only makes its pairs uncacheable (the evaluation reports it).
#pragma once

#include <array>
#include <cmath>
#include <cstring>
#include <exception>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ctopt/core/error.hpp"
#include "ctopt/lie/lie_group.hpp"

namespace ctopt {

/// φ_k = log(g_{k−1}⁻¹ g_k) and M_k = L(d_k) Ad(g_{k−1}⁻¹) of one vertex pair (see header).
template <LieGroup G>
struct SegmentIncrement {
  typename G::Tangent phi;        ///< φ_k = log d_k
  typename G::TangentMatrix M;    ///< M_k = L(d_k) Ad(g_{k−1}⁻¹), with dφ_k = M_k (δ_k − δ_{k−1})
};

/// The increments of all K − 1 vertex pairs of a G-valued spline with K control vertices (see header).
template <LieGroup G>
class SegmentCache {
 public:
  static constexpr int kAmbientDim = G::kAmbientDim;  ///< doubles per vertex

  /// A cache for a spline with `num_vertices` control vertices (K ≥ 1); empty until refresh().
  explicit SegmentCache(int num_vertices) : num_vertices_(num_vertices) {
    if (num_vertices < 1) {
      throw InvalidArgument("SegmentCache: " + std::to_string(num_vertices) + " control vertices, expected >= 1");
    }
    const auto k = static_cast<std::size_t>(num_vertices);
    snapshot_.assign(k * kAmbientDim, std::nan(""));
    increments_.resize(k);  // index k = 1 … K−1 (0 unused)
    cacheable_.assign(k, 0);
  }

  /// The number K of control vertices.
  int num_vertices() const { return num_vertices_; }
  /// True if the last refresh() computed the Jacobian factors M_k.
  bool has_jacobians() const { return jacobians_; }
  /// How many refresh() calls ran (a counter for tests and benchmarks).
  long num_refreshes() const { return num_refreshes_; }

  /// Recomputes every φ_k (and M_k if `jacobians`) from the vertex values at vertices[k]
  /// (kAmbientDim doubles each) and keeps a copy of those values for lookup().
  void refresh(std::span<const double* const> vertices, bool jacobians) {
    if (static_cast<int>(vertices.size()) != num_vertices_) {
      throw InvalidArgument("SegmentCache::refresh: " + std::to_string(vertices.size()) + " vertex pointers, expected " +
                            std::to_string(num_vertices_));
    }
    for (std::size_t k = 0; k < vertices.size(); ++k) {
      if (vertices[k] == nullptr) {
        throw InvalidArgument("SegmentCache::refresh: vertex pointer " + std::to_string(k) + " is null");
      }
      std::memcpy(snapshot_.data() + k * kAmbientDim, vertices[k], sizeof(double) * kAmbientDim);
    }
    ++num_refreshes_;
    jacobians_ = jacobians;
    for (int k = 1; k < num_vertices_; ++k) {
      cacheable_[static_cast<std::size_t>(k)] = 0;
      const Eigen::Map<const typename G::Ambient> a(vertex(k - 1)), b(vertex(k));
      if (!a.allFinite() || !b.allFinite()) continue;
      // The same operations as the spline leaves and SegmentKernel::compute, so that cached results
      // are bit-identical. A vertex the leaf would reject (not a group element) or a pair without a
      // logarithm is left uncacheable: the uncached evaluation then reports it.
      try {
        const G g0 = G::from_coeffs(a), g1 = G::from_coeffs(b);
        const G d = g0.inverse() * g1;
        SegmentIncrement<G>& inc = increments_[static_cast<std::size_t>(k)];
        inc.phi = d.log();
        if (jacobians) inc.M = G::exp_jacobian_inverse(inc.phi) * g0.inverse().adjoint();
      } catch (const std::exception&) {
        continue;
      }
      cacheable_[static_cast<std::size_t>(k)] = 1;
    }
  }

  /// The increments of pairs first+1 … first+O−1 (result[j − 1] for pair (first + j − 1, first + j)),
  /// or nullptr unless the O vertex values at values[0 … O−1] equal those of the last refresh()
  /// bit for bit, every pair has a logarithm, and M_k is there if `jacobians`.
  template <int O>
  const SegmentIncrement<G>* lookup(int first, const std::array<const double*, O>& values, bool jacobians) const {
    if (first < 0 || first + O > num_vertices_ || (jacobians && !jacobians_)) return nullptr;
    for (int j = 0; j < O; ++j) {
      if (std::memcmp(values[static_cast<std::size_t>(j)], vertex(first + j), sizeof(double) * kAmbientDim) != 0) {
        return nullptr;
      }
      if (j > 0 && cacheable_[static_cast<std::size_t>(first + j)] == 0) return nullptr;
    }
    return increments_.data() + first + 1;
  }

 private:
  const double* vertex(int k) const { return snapshot_.data() + static_cast<std::size_t>(k) * kAmbientDim; }

  int num_vertices_;
  bool jacobians_ = false;
  long num_refreshes_ = 0;
  std::vector<double> snapshot_;                   // K × kAmbientDim, NaN until the first refresh
  std::vector<SegmentIncrement<G>> increments_;    // [k] for the pair (k − 1, k)
  std::vector<unsigned char> cacheable_;           // [k]: increment k is valid
};

}  // namespace ctopt

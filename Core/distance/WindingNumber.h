#pragma once
/// \file WindingNumber.h
/// Generalized winding number of a triangle soup (Jacobson, Kavan and
/// Sorkine-Hornung 2013): w(q) = sum over triangles of the signed solid angle
/// they subtend at q, over 4 pi. It is 1 inside and 0 outside a closed,
/// outward-oriented surface, and degrades gracefully (a smooth, harmonic
/// function away from the surface) on open, non-manifold or self-intersecting
/// meshes, where thresholding it at 1/2 gives a robust inside/outside.
///
/// The fast evaluation follows Barill, Dickson, Schmidt, Levin and Jacobson
/// (2018): a bounding volume hierarchy over the triangles whose nodes store the
/// moments of their area-weighted normals up to second order about the
/// area-weighted centre; a node at distance > beta * (its radius) from q is
/// replaced by its far-field (dipole) expansion to second order, the rest is
/// summed exactly (van Oosterom & Strackee's solid angle formula).
/// Cost: O(log T) nodes for a far query, more near the surface; the build is
/// O(T log T). Queries are const and thread-safe.

#include "mesh/TriangleMesh.h"

#include <memory>

namespace leaven {

/// Signed solid angle of triangle (a, b, c) seen from q, in [-2 pi, 2 pi];
/// positive when q is behind the triangle (on the side its normal points away from).
double solidAngle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& q);

class WindingNumber {
public:
  /// \p beta: accuracy parameter of the far-field test (larger is more exact
  /// and slower; 2 is Barill et al.'s choice). Degenerate triangles are kept
  /// (they contribute nothing). \throw InvalidInput for an empty mesh or beta <= 0.
  explicit WindingNumber(const TriangleMesh& mesh, double beta = 2.0);
  ~WindingNumber();
  WindingNumber(WindingNumber&&) noexcept;
  WindingNumber& operator=(WindingNumber&&) noexcept;

  /// Fast hierarchical approximation.
  double operator()(const Vec3& q) const;
  /// The inside test orientation * w(q) >= 1/2 at a fraction of the cost near
  /// the surface: a pass with beta = 1 (4x cheaper there) decides unless it
  /// lands within 1/4 of 1/2, else operator() does. Off a closed surface w is
  /// an integer, and near the shared meshes the beta = 1 pass stayed within
  /// 0.27 of the beta = 2 one, so the quick pass decides nearly always.
  bool atLeastHalf(const Vec3& q, double orientation = 1.0) const;
  /// Exact sum over every triangle, O(T): the reference the fast one is tested against.
  double exact(const Vec3& q) const;

  /// Upper bound on |grad w| over the ball B(q, radius), a ball the surface
  /// does not enter. Off the surface the gradient of a triangle's solid angle
  /// is the Biot-Savart field of a unit current around its edges, so the
  /// interior edges of a consistently wound mesh cancel and grad w is the
  /// field of the unbalanced edges alone (boundary, non-manifold or
  /// inconsistently wound: net count n_e of their two directions):
  /// |grad w(x)| <= sum_e |n_e| length_e / (4 pi dist(x, e)^2). 0 for a closed
  /// mesh (w is then constant off the surface); +infinity when an unbalanced
  /// edge may come within the ball. O(log E) for E unbalanced edges.
  double gradientBound(const Vec3& q, double radius) const;
  /// Number of unbalanced edges (the currents gradientBound() sums).
  std::size_t unbalancedEdges() const;

  double beta() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace leaven

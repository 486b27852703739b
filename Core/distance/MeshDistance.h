#pragma once
/// \file MeshDistance.h
/// Exact point-to-mesh distance on a CGAL AABB tree (searched with Leaven's
/// own traversal traits, see the .cxx). The tree is built and its
/// distance-query acceleration prepared in the constructor, so every query is a
/// const, thread-safe call. CGAL stays behind a pimpl: this header is light.

#include "mesh/TriangleMesh.h"

#include <memory>

namespace leaven {

class MeshDistance {
public:
  struct Closest {
    Vec3 point;                 ///< closest point on the mesh
    std::int32_t triangle = -1; ///< triangle it lies on
    double squaredDistance = 0.0;
    std::int32_t entry = -1; ///< the triangle's place in the tree (for hints)
  };

  /// Keeps a copy of the mesh geometry. Degenerate (zero-area) triangles are
  /// left out of the tree. \throw InvalidInput when no triangle is left.
  explicit MeshDistance(const TriangleMesh& mesh);
  ~MeshDistance();
  MeshDistance(MeshDistance&&) noexcept;
  MeshDistance& operator=(MeshDistance&&) noexcept;

  Closest closest(const Vec3& p) const;
  /// Same, starting the search from a point known to be near the answer (e.g. a
  /// previous query's result); faster for coherent queries.
  Closest closest(const Vec3& p, const Closest& hint) const;
  double distance(const Vec3& p) const;
  /// Whether some triangle comes closer than \p radius to \p p. Cheaper than
  /// distance(): the search is bounded by the radius and stops at the first hit.
  bool anyWithin(const Vec3& p, double radius) const;
  /// Same, trying first the triangle of \p hint (a nearby query's answer):
  /// when that one is within the radius, no search at all.
  bool anyWithin(const Vec3& p, double radius, const Closest& hint) const;

  /// Appends to \p entries the tree entries (see entryCount()) whose
  /// triangle's bounding box comes within \p radius of \p box (Euclidean
  /// distance between the boxes), in no particular order: a superset of the
  /// triangles within \p radius of any point of the box. O(log T + k) nodes.
  void trianglesNear(const Box3& box, double radius, std::vector<std::int32_t>& entries) const;
  /// The tree's triangles: the mesh's non-degenerate ones (non-zero area
  /// vector), in mesh order; entry e of closest() and trianglesNear() is the
  /// e-th of them.
  std::size_t entryCount() const;

  const TriangleMesh& mesh() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace leaven

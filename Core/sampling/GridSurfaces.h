#pragma once
/// \file GridSurfaces.h
/// The closed surfaces the grid sampler's points must be inside or outside
/// of (the mesh, the inverted mesh, obstacles): their triangles as the exact
/// distance tree sees them, and each brick's list of the triangles near it.
/// Internal to the grid sampler.

#include "distance/ClosestPoint.h"
#include "distance/SdfSign.h"
#include "sampling/GridLattice.h"
#include "sdf/SignedDistanceField.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace leaven::grid {

struct Triangle {
  Box3 box;       // what the filters read first
  Vec3 normal;    // unit
  Vec3 absNormal; // |normal| per component
  double offset;  // normal . a
  Vec3 a, b, c;
  std::int32_t id; // mesh triangle
};

/// The closest point of triangle t to p (the shared ClosestPoint.h).
inline ClosestOnTriangle closest(const Vec3& p, const Triangle& t) {
  return closestOnTriangle(p, t.a, t.b, t.c);
}

/// A lower bound of the distance between a box and a triangle: that of the
/// triangle's bounding box, and that of its plane.
inline bool mayComeWithin(const Triangle& t, const Box3& box, double band) {
  if (squaredDistance(t.box, box) > band * band)
    return false;
  const Vec3 c = box.center(), h = 0.5 * box.sizes();
  const double plane = std::abs(t.normal.dot(c) - t.offset) - t.absNormal.dot(h);
  return plane <= band;
}

/// What the sampler derives from a mesh for one run: its triangles as the
/// exact distance sees them (entry e of the field's MeshDistance is
/// triangles[e]), with the field's pseudonormals and orientation. O(T).
struct MeshData {
  std::vector<Triangle> triangles;             // non-degenerate ones, as MeshDistance keeps
  const sdf::PseudoNormals* normals = nullptr; // the field's, when it signs by pseudonormals
  double orientation = 1.0;                    // the field's: -1 for a mesh wound inward
};

std::shared_ptr<const MeshData> meshData(const SignedDistanceField& field);

/// One closed surface a point must be inside of (the mesh) or outside of (the
/// inverted mesh, an obstacle) with the clearance, and the triangle lists of
/// the bricks near it.
struct Surface {
  const SignedDistanceField* field = nullptr;
  const TriangleMesh* mesh = nullptr;
  bool wantInside = true;
  std::shared_ptr<const MeshData> data;
  const std::vector<Triangle>* triangles = nullptr;
  bool pseudoNormals() const { return data->normals != nullptr; } // else the field's winding number
  Box3 bounds;
  /// wantInside: a passing point lies in the bounds shrunk by the clearance;
  /// !wantInside: every point outside the bounds grown by it passes.
  Box3 quick;
  std::vector<std::uint32_t> binStart; // per brick (CSR)
  std::vector<std::int32_t> bins;      // triangle indices, sorted per brick
};

/// Lists, for each brick, the triangles that may come within band of its cells.
void binTriangles(Surface& s, const LatticeLayout& lattice, const BrickGrid& bricks, double band);

/// The surface of \p field, to be inside of (\p wantInside) or outside of, with the clearance.
Surface makeSurface(const SignedDistanceField& field, bool wantInside, double clearance);

} // namespace leaven::grid

#pragma once
/// \file SdfSign.h
/// Internal to the signed distance field: the inside/outside helpers.
///  - Suspect triangles: on a boundary, non-manifold or inconsistently oriented
///    edge, degenerate, duplicated, or self-intersecting; near them no local
///    sign test is trusted.
///  - Angle-weighted pseudonormals (Baerentzen & Aanaes 2005): with p's closest
///    point c on a clean closed mesh, sign((p - c) . n) is the side of p, where
///    n is the pseudonormal of the feature (face, edge or vertex) c lies on.

#include "mesh/TriangleMesh.h"

#include <array>
#include <cstdint>
#include <vector>

namespace leaven::sdf {

struct SuspectTriangles {
  std::vector<std::uint8_t> suspect;   ///< per triangle
  std::vector<std::uint8_t> localSafe; ///< not suspect, and no suspect triangle shares a vertex
  std::size_t count = 0;               ///< suspect triangles
};

/// O(T log T); the self-intersecting triangles come from \p report (validateMesh(mesh)).
SuspectTriangles findSuspectTriangles(const TriangleMesh& mesh, const MeshReport& report);

class PseudoNormals {
public:
  /// Edge pseudonormals sum the unit normals of every triangle on the edge,
  /// vertex pseudonormals weight them by the corner angle.
  explicit PseudoNormals(const TriangleMesh& mesh);

  /// The pseudonormal at \p c, a point on triangle \p t (a closest point).
  /// A barycentric coordinate below a relative 1e-7 counts as on the edge or
  /// vertex: using the edge's normal for a point just inside the face is
  /// still right, the reverse is not at sharp edges.
  Vec3 at(const TriangleMesh& mesh, std::int32_t t, const Vec3& c) const;

private:
  std::vector<Vec3> face_;
  std::vector<std::array<Vec3, 3>> edge_; // edge k joins corners k and k + 1
  std::vector<Vec3> vertex_;
};

} // namespace leaven::sdf

#pragma once
/// \file TriangleMesh.h
/// The core's triangle mesh: shared vertices and index triples, built from raw
/// arrays, plus a validation report that says what kind of surface it is.

#include "support/Geometry.h"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace leaven {

struct TriangleMesh {
  using Triangle = std::array<std::int32_t, 3>;

  std::vector<Vec3> vertices;
  std::vector<Triangle> triangles;

  /// Builds a mesh from \p numVertices xyz triples and \p numTriangles index
  /// triples. \throw InvalidInput for an index out of range, a non-finite
  /// coordinate, or more vertices than 32-bit indices can address. Messages
  /// name vertex i as \p vertexIds[i] when given (the caller's own numbering,
  /// e.g. the input's point ids before unused points were dropped), else as i.
  static TriangleMesh fromArrays(const double* xyz, std::size_t numVertices, const std::int64_t* indices,
                                 std::size_t numTriangles, const std::int64_t* vertexIds = nullptr);

  Vec3 corner(std::size_t t, int k) const { return vertices[triangles[t][k]]; }
  /// Twice the triangle's area times its unit normal (right-hand rule).
  Vec3 areaVector(std::size_t t) const;
  double triangleArea(std::size_t t) const { return 0.5 * areaVector(t).norm(); }
  /// A repeated corner, or an area negligible against the longest edge squared.
  /// The one degeneracy rule: a degenerate triangle is no part of the surface
  /// (not in the distance tree, no pseudonormal weight, counted by validateMesh()).
  bool isDegenerate(std::size_t t) const;
  /// Unit normal, or zero for a degenerate triangle.
  Vec3 unitNormal(std::size_t t) const;
  double area() const;
  Box3 bounds() const;
  /// Sum of the signed volumes of the tetrahedra (origin, a, b, c): the volume
  /// enclosed by a closed mesh, negative when it is wound inward. O(T).
  double signedVolume() const;
  double enclosedVolume() const { return std::abs(signedVolume()); }
};

/// A hash of the mesh's vertices and triangles (FNV-1a over the raw data): the
/// key of the fields cached and saved for a mesh.
std::uint64_t hashMesh(const TriangleMesh& mesh);

/// The weld tolerance of cleanMesh(), relative to the bounding-box diagonal.
/// 1e-9: far above the rounding of double coordinates (1e-16 relative, so
/// vertices a reader split or a transform rounded differently are merged),
/// far below any length the samplers resolve (their spacing is refused
/// below about 1e-6 of the box by the memory budget), so two distinct
/// vertices of a real mesh are never merged.
constexpr double kWeldTolerance = 1e-9;

/// What cleanMesh() changed.
struct MeshCleanup {
  std::size_t weldedVertices = 0;     ///< vertices merged into an earlier one within the tolerance
  std::size_t collapsedTriangles = 0; ///< triangles left with a repeated vertex by the weld (removed)
  std::size_t duplicateTriangles = 0; ///< same three vertices as an earlier triangle, same orientation (removed)
  std::size_t oppositeTriangles = 0;  ///< same three vertices as an earlier triangle, opposite orientation (removed)
  std::size_t unusedVertices = 0;     ///< vertices no triangle uses (dropped)
  /// For each triangle of the cleaned mesh, its index in the input mesh (increasing).
  std::vector<std::int32_t> sourceTriangle;
  /// For each vertex of the input mesh, its vertex in the cleaned mesh (-1: dropped).
  std::vector<std::int32_t> vertexMap;
};

/**
 * The mesh \p mesh stands for, without the artefacts of how it was stored:
 * vertices closer than \p relativeTolerance times the bounding-box diagonal
 * are welded (each to the first earlier vertex that near, so no chain of
 * merges moves a vertex farther than the tolerance; positions are kept, not
 * averaged); triangles the weld left with a repeated vertex are removed, and
 * of triangles with the same three vertices (either orientation) only the
 * first is kept, so volumes and winding numbers count each face once; unused
 * vertices are dropped. Vertices and triangles keep their input order.
 * \p report (optional) says what changed. Deterministic; O(V + T log T)
 * expected (a hash grid of cell 4 * tolerance, at most 8 cells per vertex).
 */
TriangleMesh cleanMesh(const TriangleMesh& mesh, double relativeTolerance = kWeldTolerance,
                       MeshCleanup* report = nullptr);

/// What validateMesh() found. Edges are undirected pairs of vertex indices.
struct MeshReport {
  std::size_t vertexCount = 0;
  std::size_t triangleCount = 0;
  std::size_t degenerateTriangles = 0; ///< zero area (repeated index or collinear corners)
  std::size_t duplicateTriangles = 0;  ///< same three vertices as an earlier triangle, any order
  std::size_t boundaryEdges = 0;       ///< used by one triangle
  std::size_t nonManifoldEdges = 0;    ///< used by three or more triangles
  std::size_t inconsistentEdges = 0;   ///< two triangles traverse it in the same direction
  /// Edges whose traversals do not cancel (as many in one direction as in the
  /// other): boundary edges, inconsistent ones, unmatched non-manifold ones.
  /// With none the triangles form a cycle: their winding number is an integer
  /// away from the surface, so its side is constant in any ball the surface
  /// does not enter, even where the mesh is non-manifold or crosses itself.
  std::size_t unbalancedEdges = 0;
  /// Triangles that cross another one (findSelfIntersections()), in increasing
  /// order; searched only when the mesh is otherwise clean and closed.
  std::vector<std::int32_t> selfIntersecting;
  bool closed = false;               ///< every edge used by exactly two triangles
  bool consistentlyOriented = false; ///< no inconsistent edge
  double signedVolume = 0.0;         ///< sum of signed tetrahedron volumes (meaningful when closed)
  double area = 0.0;

  /// Closed, manifold, consistently oriented, free of degenerate/duplicate triangles and not self-intersecting.
  bool isCleanClosed() const {
    return closed && consistentlyOriented && degenerateTriangles == 0 && duplicateTriangles == 0 &&
           selfIntersecting.empty();
  }
  /// A clean closed mesh whose normals point inward.
  bool woundInward() const { return isCleanClosed() && signedVolume < 0.0; }
  /// One line per finding, for logs and error messages.
  std::string summary() const;
};

/// O(T log T) in the number of triangles, plus findSelfIntersections() on a
/// mesh that is otherwise clean and closed.
MeshReport validateMesh(const TriangleMesh& mesh);

/// The triangles, in increasing order, that intersect another triangle other
/// than in their shared vertices and edges (CGAL Polygon Mesh Processing, exact
/// predicates). The triangles around a non-manifold vertex are split into fans
/// first, so fans that touch at that vertex count too. Needs every edge to be
/// used by exactly two triangles, consistently. CGAL's box intersection:
/// O(T log^3 T + K) at worst for K intersecting pairs, about O(T log T) in
/// practice (0.2 s on 100k triangles).
std::vector<std::int32_t> findSelfIntersections(const TriangleMesh& mesh);

} // namespace leaven

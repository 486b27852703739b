#include "TriangleMesh.h"

#include "Errors.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <tuple>

namespace leaven {

TriangleMesh TriangleMesh::fromArrays(const double* xyz, std::size_t numVertices,
                                      const std::int64_t* indices, std::size_t numTriangles) {
  if (numVertices > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw InvalidInput("mesh has too many vertices for 32-bit indices");
  TriangleMesh mesh;
  mesh.vertices.resize(numVertices);
  for (std::size_t i = 0; i < numVertices; ++i) {
    const Vec3 p(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    if (!p.allFinite())
      throw InvalidInput("vertex " + std::to_string(i) + " has a non-finite coordinate");
    mesh.vertices[i] = p;
  }
  mesh.triangles.resize(numTriangles);
  for (std::size_t t = 0; t < numTriangles; ++t) {
    for (int k = 0; k < 3; ++k) {
      const std::int64_t v = indices[3 * t + k];
      if (v < 0 || static_cast<std::size_t>(v) >= numVertices)
        throw InvalidInput("triangle " + std::to_string(t) + " refers to vertex " + std::to_string(v) +
                           ", but the mesh has " + std::to_string(numVertices) + " vertices");
      mesh.triangles[t][k] = static_cast<std::int32_t>(v);
    }
  }
  return mesh;
}

Vec3 TriangleMesh::areaVector(std::size_t t) const {
  const Vec3 a = corner(t, 0);
  return (corner(t, 1) - a).cross(corner(t, 2) - a);
}

bool TriangleMesh::isDegenerate(std::size_t t) const {
  const Triangle& tri = triangles[t];
  return tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0] ||
         areaVector(t).norm() <= 1e-14 * longestEdge2(corner(t, 0), corner(t, 1), corner(t, 2));
}

Vec3 TriangleMesh::unitNormal(std::size_t t) const {
  const Vec3 n = areaVector(t);
  const double len = n.norm();
  return len > 0.0 ? Vec3(n / len) : Vec3::Zero();
}

double TriangleMesh::area() const {
  double sum = 0.0;
  for (std::size_t t = 0; t < triangles.size(); ++t)
    sum += triangleArea(t);
  return sum;
}

Box3 TriangleMesh::bounds() const {
  Box3 box;
  for (const Triangle& tri : triangles)
    for (std::int32_t v : tri)
      box.extend(vertices[v]);
  return box;
}

MeshReport validateMesh(const TriangleMesh& mesh) {
  MeshReport report;
  report.vertexCount = mesh.vertices.size();
  report.triangleCount = mesh.triangles.size();

  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    if (mesh.isDegenerate(t))
      ++report.degenerateTriangles;
    report.area += mesh.triangleArea(t);
    const Vec3& a = mesh.vertices[tri[0]];
    report.signedVolume += a.dot(mesh.vertices[tri[1]].cross(mesh.vertices[tri[2]])) / 6.0;
  }

  // Duplicates: sort each triangle's indices, then the list of triples.
  std::vector<TriangleMesh::Triangle> sorted(mesh.triangles);
  for (auto& tri : sorted)
    std::sort(tri.begin(), tri.end());
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 1; i < sorted.size(); ++i)
    report.duplicateTriangles += sorted[i] == sorted[i - 1];

  // Edges: (low, high, +1 if traversed low->high else -1), sorted so equal edges are adjacent.
  struct HalfEdge {
    std::int32_t low, high;
    int direction;
  };
  std::vector<HalfEdge> edges;
  edges.reserve(3 * mesh.triangles.size());
  for (const auto& tri : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::int32_t a = tri[k], b = tri[(k + 1) % 3];
      if (a != b)
        edges.push_back(a < b ? HalfEdge{a, b, +1} : HalfEdge{b, a, -1});
    }
  std::sort(edges.begin(), edges.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return std::tie(x.low, x.high) < std::tie(y.low, y.high);
  });
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    int directionSum = 0;
    while (j < edges.size() && edges[j].low == edges[i].low && edges[j].high == edges[i].high)
      directionSum += edges[j++].direction;
    const std::size_t uses = j - i;
    report.unbalancedEdges += directionSum != 0;
    if (uses == 1)
      ++report.boundaryEdges;
    else if (uses > 2)
      ++report.nonManifoldEdges;
    else if (directionSum != 0)
      ++report.inconsistentEdges;
    i = j;
  }
  report.closed = !mesh.triangles.empty() && report.boundaryEdges == 0 && report.nonManifoldEdges == 0;
  report.consistentlyOriented = report.inconsistentEdges == 0;
  if (report.isCleanClosed()) // so far: selfIntersecting is still empty
    report.selfIntersecting = findSelfIntersections(mesh);
  return report;
}

std::vector<std::int32_t> findSelfIntersections(const TriangleMesh& mesh) {
  namespace PMP = CGAL::Polygon_mesh_processing;
  using Point = CGAL::Exact_predicates_inexact_constructions_kernel::Point_3;
  using Mesh = CGAL::Surface_mesh<Point>;
  // Face t is triangle t. add_face() refuses a non-manifold vertex: then the
  // soup route, which splits such vertices (it is slower, hence not the default).
  Mesh graph;
  graph.reserve(mesh.vertices.size(), 3 * mesh.triangles.size() / 2, mesh.triangles.size());
  for (const Vec3& v : mesh.vertices)
    graph.add_vertex(Point(v.x(), v.y(), v.z()));
  for (const auto& tri : mesh.triangles)
    if (graph.add_face(Mesh::Vertex_index(tri[0]), Mesh::Vertex_index(tri[1]), Mesh::Vertex_index(tri[2])) ==
        Mesh::null_face()) {
      std::vector<Point> points(graph.points().begin(), graph.points().end());
      std::vector<std::array<std::size_t, 3>> polygons;
      polygons.reserve(mesh.triangles.size());
      for (const auto& t : mesh.triangles)
        polygons.push_back({std::size_t(t[0]), std::size_t(t[1]), std::size_t(t[2])});
      PMP::orient_polygon_soup(points, polygons);
      graph.clear();
      PMP::polygon_soup_to_polygon_mesh(points, polygons, graph);
      break;
    }
  // Sequential: measured faster than CGAL's parallel version, whose shuffle loses locality.
  std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
  PMP::self_intersections(faces(graph), graph, std::back_inserter(pairs));
  std::vector<std::int32_t> out;
  out.reserve(2 * pairs.size());
  for (const auto& [f, g] : pairs) {
    out.push_back(static_cast<std::int32_t>(f.idx()));
    out.push_back(static_cast<std::int32_t>(g.idx()));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::string MeshReport::summary() const {
  std::ostringstream out;
  out << vertexCount << " vertices, " << triangleCount << " triangles, area " << area;
  if (closed)
    out << ", closed, signed volume " << signedVolume;
  else
    out << ", open (" << boundaryEdges << " boundary edges, " << nonManifoldEdges << " non-manifold edges)";
  if (degenerateTriangles)
    out << ", " << degenerateTriangles << " degenerate triangles";
  if (duplicateTriangles)
    out << ", " << duplicateTriangles << " duplicate triangles";
  if (!consistentlyOriented)
    out << ", " << inconsistentEdges << " inconsistently oriented edges";
  if (!selfIntersecting.empty())
    out << ", " << selfIntersecting.size() << " self-intersecting triangles";
  if (woundInward())
    out << ", wound inward (normals point inside)";
  return out.str();
}

} // namespace leaven

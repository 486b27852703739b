#include "mesh/TriangleMesh.h"

#include "support/Errors.h"
#include "support/Validation.h"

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
#include <unordered_map>

namespace leaven {

TriangleMesh TriangleMesh::fromArrays(const double* xyz, std::size_t numVertices, const std::int64_t* indices,
                                      std::size_t numTriangles, const std::int64_t* vertexIds) {
  if (numVertices > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw InvalidInput("the mesh has " + std::to_string(numVertices) +
                       " vertices, more than 32-bit indices can address");
  TriangleMesh mesh;
  mesh.vertices.resize(numVertices);
  for (std::size_t i = 0; i < numVertices; ++i) {
    const Vec3 p(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    if (!p.allFinite())
      throw InvalidInput("point " + std::to_string(vertexIds ? vertexIds[i] : static_cast<std::int64_t>(i)) +
                         " has a non-finite coordinate (" + formatNumber(p.x()) + ", " + formatNumber(p.y()) + ", " +
                         formatNumber(p.z()) + ")");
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

double TriangleMesh::signedVolume() const {
  double six = 0.0;
  for (std::size_t t = 0; t < triangles.size(); ++t)
    six += corner(t, 0).dot(corner(t, 1).cross(corner(t, 2)));
  return six / 6.0;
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

namespace {

/// Welds vertices closer than \p tolerance: returns for each vertex its
/// representative, the first earlier vertex within the tolerance (itself
/// when there is none). Representatives lie in a hash grid of cell 4 *
/// tolerance; a vertex looks into the cells its tolerance ball reaches.
std::vector<std::int32_t> weldMap(const std::vector<Vec3>& vertices, const std::vector<char>& used, const Vec3& origin,
                                  double tolerance) {
  struct CellHash {
    std::size_t operator()(const std::array<std::int64_t, 3>& c) const {
      return static_cast<std::size_t>((c[0] * 73856093) ^ (c[1] * 19349663) ^ (c[2] * 83492791));
    }
  };
  const std::size_t n = vertices.size();
  std::vector<std::int32_t> map(n);
  const double cell = 4.0 * tolerance, tol2 = tolerance * tolerance;
  std::unordered_map<std::array<std::int64_t, 3>, std::vector<std::int32_t>, CellHash> grid;
  grid.reserve(n);
  for (std::size_t v = 0; v < n; ++v) {
    map[v] = static_cast<std::int32_t>(v);
    if (!used[v] || !vertices[v].allFinite())
      continue; // only the vertices inside the bounds are welded
    const Vec3 p = (vertices[v] - origin) / cell;
    std::array<std::int64_t, 3> lo, hi;
    for (int a = 0; a < 3; ++a) {
      lo[a] = static_cast<std::int64_t>(std::floor(p[a] - 0.25));
      hi[a] = static_cast<std::int64_t>(std::floor(p[a] + 0.25));
    }
    std::int32_t found = -1;
    for (std::int64_t i = lo[0]; i <= hi[0]; ++i)
      for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
        for (std::int64_t k = lo[2]; k <= hi[2]; ++k) {
          const auto it = grid.find({i, j, k});
          if (it == grid.end())
            continue;
          for (std::int32_t r : it->second)
            if ((vertices[r] - vertices[v]).squaredNorm() <= tol2 && (found < 0 || r < found))
              found = r;
        }
    if (found >= 0) {
      map[v] = found;
      continue;
    }
    grid[{static_cast<std::int64_t>(std::floor(p[0])), static_cast<std::int64_t>(std::floor(p[1])),
          static_cast<std::int64_t>(std::floor(p[2]))}]
        .push_back(static_cast<std::int32_t>(v));
  }
  return map;
}

/// True when triangles \p a and \p b (the same vertex set) go round the same way.
bool sameOrientation(const TriangleMesh::Triangle& a, const TriangleMesh::Triangle& b) {
  for (int shift = 0; shift < 3; ++shift)
    if (a[0] == b[shift] && a[1] == b[(shift + 1) % 3] && a[2] == b[(shift + 2) % 3])
      return true;
  return false;
}

} // namespace

TriangleMesh cleanMesh(const TriangleMesh& mesh, double relativeTolerance, MeshCleanup* report) {
  MeshCleanup local;
  MeshCleanup& r = report ? *report : local;
  r = MeshCleanup();
  const std::size_t nv = mesh.vertices.size(), nt = mesh.triangles.size();

  // Weld, on the vertices triangles use (the bounds are theirs).
  const Box3 box = mesh.bounds();
  const double tolerance = box.isEmpty() ? 0.0 : relativeTolerance * box.diagonal().norm();
  std::vector<char> used(nv, 0);
  for (const auto& tri : mesh.triangles)
    for (std::int32_t v : tri)
      used[v] = 1;
  std::vector<std::int32_t> rep(nv);
  if (tolerance > 0.0 && std::isfinite(tolerance)) {
    rep = weldMap(mesh.vertices, used, box.min(), tolerance);
  } else {
    for (std::size_t v = 0; v < nv; ++v)
      rep[v] = static_cast<std::int32_t>(v);
  }

  // Triangles in welded indices; collapsed ones go.
  std::vector<TriangleMesh::Triangle> welded;
  std::vector<std::int32_t> source;
  welded.reserve(nt);
  source.reserve(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    const TriangleMesh::Triangle w{rep[tri[0]], rep[tri[1]], rep[tri[2]]};
    if (w[0] == w[1] || w[1] == w[2] || w[2] == w[0]) {
      r.collapsedTriangles += !(tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0]);
      continue;
    }
    welded.push_back(w);
    source.push_back(static_cast<std::int32_t>(t));
  }

  // Duplicates: sorted vertex triples, equal ones adjacent (ties by index: the first is kept).
  std::vector<std::pair<TriangleMesh::Triangle, std::int32_t>> keys(welded.size());
  for (std::size_t i = 0; i < welded.size(); ++i) {
    keys[i] = {welded[i], static_cast<std::int32_t>(i)};
    std::sort(keys[i].first.begin(), keys[i].first.end());
  }
  std::sort(keys.begin(), keys.end());
  std::vector<char> keep(welded.size(), 1);
  for (std::size_t i = 1; i < keys.size(); ++i) {
    std::size_t first = i - 1;
    while (first > 0 && keys[first - 1].first == keys[i].first)
      --first;
    if (keys[i].first != keys[i - 1].first)
      continue;
    const std::int32_t kept = keys[first].second, dropped = keys[i].second;
    keep[dropped] = 0;
    ++(sameOrientation(welded[kept], welded[dropped]) ? r.duplicateTriangles : r.oppositeTriangles);
  }

  // Compact: used representatives in input order.
  TriangleMesh out;
  r.vertexMap.assign(nv, -1);
  for (std::size_t i = 0; i < welded.size(); ++i)
    if (keep[i])
      for (std::int32_t v : welded[i])
        r.vertexMap[v] = 0;
  std::int32_t next = 0;
  for (std::size_t v = 0; v < nv; ++v)
    if (r.vertexMap[v] == 0) {
      r.vertexMap[v] = next++;
      out.vertices.push_back(mesh.vertices[v]);
    }
  for (std::size_t v = 0; v < nv; ++v)
    if (rep[v] != static_cast<std::int32_t>(v)) {
      ++r.weldedVertices;
      r.vertexMap[v] = r.vertexMap[rep[v]];
    }
  for (std::size_t v = 0; v < nv; ++v)
    r.unusedVertices += r.vertexMap[v] < 0;
  for (std::size_t i = 0; i < welded.size(); ++i)
    if (keep[i]) {
      const auto& w = welded[i];
      out.triangles.push_back({r.vertexMap[w[0]], r.vertexMap[w[1]], r.vertexMap[w[2]]});
      r.sourceTriangle.push_back(source[i]);
    }
  return out;
}

MeshReport validateMesh(const TriangleMesh& mesh) {
  MeshReport report;
  report.vertexCount = mesh.vertices.size();
  report.triangleCount = mesh.triangles.size();

  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (mesh.isDegenerate(t))
      ++report.degenerateTriangles;
    report.area += mesh.triangleArea(t);
  }
  report.signedVolume = mesh.signedVolume();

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
  std::sort(edges.begin(), edges.end(),
            [](const HalfEdge& x, const HalfEdge& y) { return std::tie(x.low, x.high) < std::tie(y.low, y.high); });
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

std::uint64_t hashMesh(const TriangleMesh& mesh) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  auto bytes = [&](const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= p[i];
      h *= 0x100000001b3ULL;
    }
  };
  const std::uint64_t counts[2] = {mesh.vertices.size(), mesh.triangles.size()};
  bytes(counts, sizeof counts);
  for (const Vec3& v : mesh.vertices)
    bytes(v.data(), 3 * sizeof(double));
  for (const auto& t : mesh.triangles)
    bytes(t.data(), 3 * sizeof(std::int32_t));
  return h;
}

} // namespace leaven

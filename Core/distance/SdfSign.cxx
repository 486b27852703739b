#include "distance/SdfSign.h"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace leaven::sdf {

namespace {

struct HalfEdge {
  std::int32_t low, high;
  std::int32_t triangle;
  std::int8_t local;     // edge k of the triangle: corners k, k + 1
  std::int8_t direction; // +1 when traversed low -> high
};

/// Every half-edge, sorted so that the uses of one undirected edge are adjacent.
std::vector<HalfEdge> sortedHalfEdges(const TriangleMesh& mesh) {
  std::vector<HalfEdge> edges;
  edges.reserve(3 * mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const std::int32_t a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
      if (a == b)
        continue;
      edges.push_back({std::min(a, b), std::max(a, b), static_cast<std::int32_t>(t), static_cast<std::int8_t>(k),
                       static_cast<std::int8_t>(a < b ? 1 : -1)});
    }
  std::sort(edges.begin(), edges.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return std::tie(x.low, x.high, x.triangle, x.local) < std::tie(y.low, y.high, y.triangle, y.local);
  });
  return edges;
}

} // namespace

SuspectTriangles findSuspectTriangles(const TriangleMesh& mesh, const MeshReport& report) {
  const std::size_t n = mesh.triangles.size();
  SuspectTriangles out;
  out.suspect.assign(n, 0);
  for (std::int32_t t : report.selfIntersecting)
    out.suspect[t] = 1;

  for (std::size_t t = 0; t < n; ++t)
    if (mesh.isDegenerate(t))
      out.suspect[t] = 1;
  // Duplicates: every triangle of a group with the same vertex set.
  {
    std::vector<std::pair<TriangleMesh::Triangle, std::int32_t>> keyed(n);
    for (std::size_t t = 0; t < n; ++t) {
      auto tri = mesh.triangles[t];
      std::sort(tri.begin(), tri.end());
      keyed[t] = {tri, static_cast<std::int32_t>(t)};
    }
    std::sort(keyed.begin(), keyed.end());
    for (std::size_t i = 0; i < n;) {
      std::size_t j = i + 1;
      while (j < n && keyed[j].first == keyed[i].first)
        ++j;
      if (j - i > 1)
        for (std::size_t k = i; k < j; ++k)
          out.suspect[keyed[k].second] = 1;
      i = j;
    }
  }
  // Edges used once, more than twice, or twice in the same direction.
  const std::vector<HalfEdge> edges = sortedHalfEdges(mesh);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    int directionSum = 0;
    while (j < edges.size() && edges[j].low == edges[i].low && edges[j].high == edges[i].high)
      directionSum += edges[j++].direction;
    if (j - i != 2 || directionSum != 0)
      for (std::size_t k = i; k < j; ++k)
        out.suspect[edges[k].triangle] = 1;
    i = j;
  }
  std::vector<std::uint8_t> vertexSuspect(mesh.vertices.size(), 0);
  for (std::size_t t = 0; t < n; ++t) {
    out.count += out.suspect[t];
    if (out.suspect[t])
      for (std::int32_t v : mesh.triangles[t])
        vertexSuspect[v] = 1;
  }
  out.localSafe.assign(n, 0);
  for (std::size_t t = 0; t < n; ++t) {
    const auto& tri = mesh.triangles[t];
    out.localSafe[t] = !out.suspect[t] && !vertexSuspect[tri[0]] && !vertexSuspect[tri[1]] && !vertexSuspect[tri[2]];
  }
  return out;
}

PseudoNormals::PseudoNormals(const TriangleMesh& mesh) {
  const std::size_t n = mesh.triangles.size();
  face_.resize(n);
  edge_.assign(n, {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()});
  vertex_.assign(mesh.vertices.size(), Vec3::Zero());
  for (std::size_t t = 0; t < n; ++t) {
    face_[t] = mesh.unitNormal(t);
    for (int k = 0; k < 3; ++k) {
      const Vec3 a = mesh.corner(t, k), b = mesh.corner(t, (k + 1) % 3), c = mesh.corner(t, (k + 2) % 3);
      const Vec3 u = b - a, v = c - a;
      const double nu = u.norm(), nv = v.norm();
      if (nu > 0.0 && nv > 0.0) {
        const double angle = std::acos(std::clamp(u.dot(v) / (nu * nv), -1.0, 1.0));
        vertex_[mesh.triangles[t][k]] += angle * face_[t];
      }
    }
  }
  const auto edges = sortedHalfEdges(mesh);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    Vec3 sum = Vec3::Zero();
    while (j < edges.size() && edges[j].low == edges[i].low && edges[j].high == edges[i].high)
      sum += face_[edges[j++].triangle];
    for (std::size_t k = i; k < j; ++k)
      edge_[edges[k].triangle][edges[k].local] = sum;
    i = j;
  }
}

Vec3 PseudoNormals::at(const TriangleMesh& mesh, std::int32_t t, const Vec3& c) const {
  const Vec3 a = mesh.corner(t, 0), b = mesh.corner(t, 1), cc = mesh.corner(t, 2);
  const Vec3 e0 = b - a, e1 = cc - a, d = c - a;
  const double d00 = e0.dot(e0), d01 = e0.dot(e1), d11 = e1.dot(e1), d20 = d.dot(e0), d21 = d.dot(e1);
  const double den = d00 * d11 - d01 * d01;
  if (!(den > 0.0))
    return face_[t];
  const double l1 = (d11 * d20 - d01 * d21) / den; // weight of corner 1
  const double l2 = (d00 * d21 - d01 * d20) / den; // weight of corner 2
  const double l0 = 1.0 - l1 - l2;
  constexpr double eps = 1e-7;
  const bool z0 = l0 < eps, z1 = l1 < eps, z2 = l2 < eps;
  const auto& tri = mesh.triangles[t];
  const int zeros = int(z0) + int(z1) + int(z2);
  if (zeros >= 2) {
    // At the corner whose weight is not small.
    const int k = !z0 ? 0 : (!z1 ? 1 : 2);
    return vertex_[tri[k]];
  }
  if (zeros == 1) {
    // On the edge opposite the small weight: edge k joins corners k and k + 1.
    if (z0)
      return edge_[t][1]; // corners 1-2
    if (z1)
      return edge_[t][2]; // corners 2-0
    return edge_[t][0];   // corners 0-1
  }
  return face_[t];
}

} // namespace leaven::sdf

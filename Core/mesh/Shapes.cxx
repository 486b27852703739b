#include "mesh/Shapes.h"

#include <cmath>
#include <map>
#include <utility>

namespace leaven::shapes {

TriangleMesh sphere(double radius, int subdivisions, const Vec3& centre) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleMesh m;
  m.vertices = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  m.triangles = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (Vec3& v : m.vertices)
    v.normalize();
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto [it, inserted] = midpoint.try_emplace(key, static_cast<int>(m.vertices.size()));
      if (inserted)
        m.vertices.push_back((m.vertices[a] + m.vertices[b]).normalized());
      return it->second;
    };
    std::vector<TriangleMesh::Triangle> next;
    next.reserve(4 * m.triangles.size());
    for (const auto& tri : m.triangles) {
      const int a = mid(tri[0], tri[1]), b = mid(tri[1], tri[2]), c = mid(tri[2], tri[0]);
      next.push_back({tri[0], a, c});
      next.push_back({tri[1], b, a});
      next.push_back({tri[2], c, b});
      next.push_back({a, b, c});
    }
    m.triangles = std::move(next);
  }
  for (Vec3& v : m.vertices)
    v = centre + radius * v;
  return m;
}

TriangleMesh torus(double major, double minor, int ringSegments, int tubeSegments) {
  TriangleMesh m;
  const double pi = std::acos(-1.0);
  for (int i = 0; i < ringSegments; ++i) {
    const double u = 2.0 * pi * i / ringSegments;
    for (int j = 0; j < tubeSegments; ++j) {
      const double v = 2.0 * pi * j / tubeSegments;
      const double rho = major + minor * std::cos(v);
      m.vertices.emplace_back(rho * std::cos(u), minor * std::sin(v), rho * std::sin(u));
    }
  }
  auto id = [&](int i, int j) { return (i % ringSegments) * tubeSegments + (j % tubeSegments); };
  for (int i = 0; i < ringSegments; ++i)
    for (int j = 0; j < tubeSegments; ++j) {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      m.triangles.push_back({a, c, b});
      m.triangles.push_back({a, d, c});
    }
  return m;
}

TriangleMesh box(const Vec3& min, const Vec3& max, int n) {
  TriangleMesh m;
  // For each axis and side: a grid of (n+1)^2 vertices on that face, wound outward.
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      const int base = static_cast<int>(m.vertices.size());
      for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
          Vec3 p;
          p[axis] = side ? max[axis] : min[axis];
          // The far side exactly max (min + (max - min) may differ from it by a rounding, and then no weld).
          p[u] = i == n ? max[u] : min[u] + (max[u] - min[u]) * i / n;
          p[v] = j == n ? max[v] : min[v] + (max[v] - min[v]) * j / n;
          m.vertices.push_back(p);
        }
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const int a = base + i * (n + 1) + j, b = a + (n + 1), c = b + 1, d = a + 1;
          // (u, v, axis) is right-handed: counter-clockwise in (u, v) faces +axis.
          if (side)
            m.triangles.push_back({a, b, c}), m.triangles.push_back({a, c, d});
          else
            m.triangles.push_back({a, c, b}), m.triangles.push_back({a, d, c});
        }
    }
  }
  // Weld the shared edge vertices so the box is closed.
  std::map<std::array<double, 3>, int> unique;
  std::vector<int> remap(m.vertices.size());
  std::vector<Vec3> welded;
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const std::array<double, 3> key{m.vertices[i].x(), m.vertices[i].y(), m.vertices[i].z()};
    auto [it, inserted] = unique.try_emplace(key, static_cast<int>(welded.size()));
    if (inserted)
      welded.push_back(m.vertices[i]);
    remap[i] = it->second;
  }
  for (auto& tri : m.triangles)
    for (auto& v : tri)
      v = remap[v];
  m.vertices = std::move(welded);
  return m;
}

} // namespace leaven::shapes

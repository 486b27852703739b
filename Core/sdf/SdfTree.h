#pragma once
/// \file SdfTree.h
/// Internal to the signed distance field: the packed octree. A grid of cubic
/// root cells covers the domain; node n of the tree is internal when
/// nodes[n] >= 0 (the index of its first of 8 consecutive children, child bit
/// 0 = +x half, bit 1 = +y, bit 2 = +z) and a leaf otherwise (leaf index
/// -1 - nodes[n]). Root cell (i, j, k) is node (i * ny + j) * nz + k.
/// Leaves hold a degree, an offset into one coefficient array (nested order,
/// see SdfBasis.h) and an error bound.

#include "support/Geometry.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace leaven::sdf {

struct Octree {
  Vec3 origin = Vec3::Zero();
  double rootSize = 1.0;
  std::array<int, 3> rootCount{1, 1, 1};
  int depthReached = 0;

  std::vector<std::int32_t> nodes;
  std::vector<std::uint8_t> degree;  ///< per leaf
  std::vector<std::uint64_t> offset; ///< per leaf, plus one past the end
  std::vector<double> coefficients;
  std::vector<double> bound; ///< per leaf, 8 values: one per octant (bit a set: +half along axis a)

  std::size_t leafCount() const { return degree.size(); }
  /// The octant of reference coordinates xi in [-1, 1]^3.
  static int octant(const Vec3& xi) { return int(xi.x() >= 0.0) | int(xi.y() >= 0.0) << 1 | int(xi.z() >= 0.0) << 2; }
  int rootIndex(int i, int j, int k) const { return (i * rootCount[1] + j) * rootCount[2] + k; }

  /// The leaf holding \p p (clamped into the domain), its size and the
  /// reference coordinates of p in it. O(depth): halving is exact in floating point.
  std::int32_t locate(const Vec3& p, Vec3& xi, double& size) const {
    Vec3 t = (p - origin) / rootSize;
    int r[3];
    for (int a = 0; a < 3; ++a) {
      r[a] = std::clamp(static_cast<int>(std::floor(t[a])), 0, rootCount[a] - 1);
      t[a] = std::clamp(t[a] - r[a], 0.0, 1.0);
    }
    std::int32_t node = rootIndex(r[0], r[1], r[2]);
    double s = rootSize;
    while (nodes[node] >= 0) {
      int octant = 0;
      for (int a = 0; a < 3; ++a) {
        t[a] *= 2.0;
        if (t[a] >= 1.0) {
          t[a] -= 1.0;
          octant |= 1 << a;
        }
      }
      node = nodes[node] + octant;
      s *= 0.5;
    }
    xi = 2.0 * t - Vec3::Ones();
    size = s;
    return -1 - nodes[node];
  }

  /// The deepest node of depth <= maxDepth that holds the finest-level integer
  /// cell (x, y, z) (units: rootSize / 2^depthReached), or -1 outside the domain.
  std::int32_t nodeAt(std::int64_t x, std::int64_t y, std::int64_t z, int maxDepth, int& depth) const {
    const std::int64_t c[3] = {x, y, z};
    int r[3];
    for (int a = 0; a < 3; ++a) {
      if (c[a] < 0)
        return -1;
      const std::int64_t root = c[a] >> depthReached;
      if (root >= rootCount[a])
        return -1;
      r[a] = static_cast<int>(root);
    }
    std::int32_t node = rootIndex(r[0], r[1], r[2]);
    depth = 0;
    while (nodes[node] >= 0 && depth < maxDepth) {
      const int bit = depthReached - depth - 1;
      const int octant = int((x >> bit) & 1) | int(((y >> bit) & 1) << 1) | int(((z >> bit) & 1) << 2);
      node = nodes[node] + octant;
      ++depth;
    }
    return node;
  }
};

/// A leaf's place: its depth and the finest-level integer coordinates of its minimum corner.
struct LeafCell {
  std::array<std::int64_t, 3> min{};
  int depth = 0;
};

} // namespace leaven::sdf

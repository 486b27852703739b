#pragma once
/// \file BallCover.h
/// Pieces of the fill passes of the surface and the blue-noise samplers:
/// does a pair of equal balls cover a convex piece of space (a sub-triangle,
/// a box)? A point is covered iff its nearer centre is within the radius, so
/// two balls cover a convex piece iff each covers its side of their bisector
/// plane: a convex piece whose corners are the piece's corners on that side
/// and the points where the piece's edges cross the plane.

#include "support/Geometry.h"

#include <array>

namespace leaven {

/// The K items nearest to a point, offered one at a time (ties keep the
/// earlier): item[0] is the nearest, item[size - 1] the farthest kept.
template <int K> struct Nearest {
  std::array<int, K> item{};
  std::array<double, K> distance2{}; ///< their squared distances
  int size = 0;

  void offer(int it, double d2) {
    int k = size < K ? size++ : K;
    for (; k > 0 && d2 < distance2[k - 1]; --k)
      if (k < K)
        item[k] = item[k - 1], distance2[k] = distance2[k - 1];
    if (k < K)
      item[k] = it, distance2[k] = d2;
  }
  bool full() const { return size == K; }
};

/// The edges of a triangle's corners (a, b, c) and of a box's corners in
/// Eigen's order (bit i of a corner's index: the maximum along axis i).
inline constexpr std::array<std::array<int, 2>, 3> kTriangleEdges{{{0, 1}, {1, 2}, {2, 0}}};
inline constexpr std::array<std::array<int, 2>, 12> kBoxEdges{
    {{0, 1}, {0, 2}, {0, 4}, {1, 3}, {1, 5}, {2, 3}, {2, 6}, {3, 7}, {4, 5}, {4, 6}, {5, 7}, {6, 7}}};

/// Whether the balls around \p a and \p b cover the convex piece with these
/// corners and edges together. covered(x, side) says whether point x of the
/// piece is covered by a (side < 0) or by b (side > 0); side 0 is a point on
/// the bisector plane, where the caller decides (for the Euclidean norm
/// either ball: both are equally near). Exact when covered() is, for a
/// metric whose balls are convex.
template <std::size_t Corners, std::size_t Edges, class Covered>
bool pairCovers(const std::array<Vec3, Corners>& corners, const std::array<std::array<int, 2>, Edges>& edges,
                const Vec3& a, const Vec3& b, const Covered& covered) {
  const Vec3 axis = b - a;
  const double middle = 0.5 * axis.dot(a + b);
  std::array<double, Corners> side;
  for (std::size_t k = 0; k < Corners; ++k) {
    side[k] = axis.dot(corners[k]) - middle;
    if (!covered(corners[k], side[k] <= 0.0 ? -1 : 1))
      return false;
  }
  for (const auto& [i, j] : edges)
    if ((side[i] < 0.0 && side[j] > 0.0) || (side[i] > 0.0 && side[j] < 0.0)) {
      const Vec3 x = corners[i] + (side[i] / (side[i] - side[j])) * (corners[j] - corners[i]);
      if (!covered(x, 0))
        return false;
    }
  return true;
}

} // namespace leaven

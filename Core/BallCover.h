#pragma once
/// \file BallCover.h
/// Pieces of the fill passes of the surface and the blue-noise samplers:
/// does a pair of equal balls cover a convex piece of space (a sub-triangle,
/// a box)? A point is covered iff its nearer centre is within the radius, so
/// two balls cover a convex piece iff each covers its side of their bisector
/// plane: a convex piece whose corners are the piece's corners on that side
/// and the points where the piece's edges cross the plane.

#include "Geometry.h"

#include <array>

namespace leaven {

/// The two items nearest to a point, offered one at a time (ties keep the earlier).
struct NearestTwo {
  int first = -1, second = -1;
  double first2 = 0.0, second2 = 0.0; ///< their squared distances

  void offer(int item, double distance2) {
    if (first < 0 || distance2 < first2) {
      second = first, second2 = first2;
      first = item, first2 = distance2;
    } else if (second < 0 || distance2 < second2) {
      second = item, second2 = distance2;
    }
  }
  bool full() const { return second >= 0; }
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

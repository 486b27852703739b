#pragma once
/// \file Geometry.h
/// Small geometric vocabulary shared by the core: points are Eigen vectors,
/// boxes are Eigen aligned boxes.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cstdint>

namespace leaven {

using Vec3 = Eigen::Vector3d;
using Box3 = Eigen::AlignedBox3d;

/// Index of the cell of side \p cellSize that holds coordinate \p x, for a grid
/// starting at \p origin: floor((x - origin) / cellSize), so negative offsets
/// land in negative cells. Without a library call: the cell grids ask it for
/// every candidate and query. \pre the index is far below 2^63 in magnitude.
inline std::int64_t cellIndex(double x, double origin, double cellSize) {
  const double t = (x - origin) / cellSize;
  const auto i = static_cast<std::int64_t>(t); // rounds toward zero
  return i - (static_cast<double>(i) > t);
}

/// Boxes. Eigen's own contains()/intersects() take an empty box (min > max)
/// at its word; these treat it as containing nothing.
inline Box3 grown(const Box3& box, double by) {
  return Box3(box.min().array() - by, box.max().array() + by);
}
inline bool containsPoint(const Box3& box, const Vec3& p) {
  return (box.min().array() <= p.array()).all() && (p.array() <= box.max().array()).all();
}
inline bool containsBox(const Box3& outer, const Box3& inner) {
  return !outer.isEmpty() && (outer.min().array() <= inner.min().array()).all() &&
         (inner.max().array() <= outer.max().array()).all();
}
inline bool intersects(const Box3& a, const Box3& b) {
  return !a.isEmpty() && !b.isEmpty() && (a.min().array() <= b.max().array()).all() &&
         (b.min().array() <= a.max().array()).all();
}
/// Squared distance from a point to a box (0 inside), and between two boxes.
inline double squaredDistance(const Box3& box, const Vec3& p) {
  return (box.min() - p).cwiseMax(p - box.max()).cwiseMax(0.0).squaredNorm();
}
inline double squaredDistance(const Box3& a, const Box3& b) {
  return (a.min() - b.max()).cwiseMax(b.min() - a.max()).cwiseMax(0.0).squaredNorm();
}

/// Squared length of the longest edge of triangle (a, b, c): its squared diameter.
inline double longestEdge2(const Vec3& a, const Vec3& b, const Vec3& c) {
  return std::max({(a - b).squaredNorm(), (b - c).squaredNorm(), (c - a).squaredNorm()});
}

} // namespace leaven

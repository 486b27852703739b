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

/// Squared length of the longest edge of triangle (a, b, c): its squared diameter.
inline double longestEdge2(const Vec3& a, const Vec3& b, const Vec3& c) {
  return std::max({(a - b).squaredNorm(), (b - c).squaredNorm(), (c - a).squaredNorm()});
}

} // namespace leaven

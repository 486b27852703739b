#pragma once
/// \file PointGrid.h
/// Distance queries on a fixed point set through a uniform hash grid: the
/// nearest point to a query, and the closest pair. Used to measure sampling
/// quality (minimum distance, coverage) in tests, benchmarks and filters.
/// Build O(n); a query within radius R visits O((R / cellSize)^3) cells.

#include "support/Geometry.h"

#include <array>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

namespace leaven {

class PointGrid {
public:
  /// \p cellSize should be about the typical query radius.
  PointGrid(const std::vector<Vec3>& points, double cellSize);

  /// Distance from \p q to the nearest point, if below \p maxDistance; else infinity.
  double nearestDistance(const Vec3& q, double maxDistance) const;
  /// Index of the nearest point within \p maxDistance, or -1.
  std::int64_t nearest(const Vec3& q, double maxDistance) const;
  /// Smallest distance between two points of the set, if below \p maxDistance; else infinity.
  /// Parallel over points.
  double minimumPairDistance(double maxDistance) const;

private:
  std::uint64_t keyOf(std::int64_t i, std::int64_t j, std::int64_t k) const;
  std::array<std::int64_t, 3> cellOf(const Vec3& p) const;

  const std::vector<Vec3>& points_;
  double cellSize_;
  Vec3 origin_;
  std::vector<std::uint32_t> order_; // point indices sorted by cell
  std::unordered_map<std::uint64_t, std::pair<std::uint32_t, std::uint32_t>> cells_;
};

} // namespace leaven

#include "support/PointGrid.h"

#include "support/Errors.h"
#include "support/Parallel.h"

#include <algorithm>
#include <cmath>

namespace leaven {

PointGrid::PointGrid(const std::vector<Vec3>& points, double cellSize) : points_(points), cellSize_(cellSize) {
  if (!(cellSize > 0.0))
    throw InvalidInput("PointGrid: the cell size must be positive");
  if (points.size() >= std::numeric_limits<std::uint32_t>::max())
    throw InvalidInput("PointGrid: too many points");
  Box3 box;
  for (const Vec3& p : points)
    box.extend(p);
  origin_ = points.empty() ? Vec3::Zero() : Vec3(box.min() - Vec3::Constant(cellSize));
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto c = cellOf(points[i]);
    keyed[i] = {keyOf(c[0], c[1], c[2]), static_cast<std::uint32_t>(i)};
  }
  std::sort(keyed.begin(), keyed.end());
  order_.resize(points.size());
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    order_[i] = keyed[i].second;
    if (i == 0 || keyed[i].first != keyed[i - 1].first)
      cells_[keyed[i].first] = {static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(i)};
    cells_[keyed[i].first].second = static_cast<std::uint32_t>(i + 1);
  }
}

std::uint64_t PointGrid::keyOf(std::int64_t i, std::int64_t j, std::int64_t k) const {
  // 21 bits per axis, offset so that small negative indices stay distinct.
  const auto u = [](std::int64_t v) { return static_cast<std::uint64_t>(v + (1 << 20)) & 0x1FFFFF; };
  return (u(k) << 42) | (u(j) << 21) | u(i);
}

std::array<std::int64_t, 3> PointGrid::cellOf(const Vec3& p) const {
  return {cellIndex(p.x(), origin_.x(), cellSize_), cellIndex(p.y(), origin_.y(), cellSize_),
          cellIndex(p.z(), origin_.z(), cellSize_)};
}

std::int64_t PointGrid::nearest(const Vec3& q, double maxDistance) const {
  const auto c = cellOf(q);
  const auto reach = static_cast<std::int64_t>(std::ceil(maxDistance / cellSize_));
  double best = maxDistance * maxDistance;
  std::int64_t bestIndex = -1;
  for (std::int64_t k = c[2] - reach; k <= c[2] + reach; ++k)
    for (std::int64_t j = c[1] - reach; j <= c[1] + reach; ++j)
      for (std::int64_t i = c[0] - reach; i <= c[0] + reach; ++i) {
        const auto it = cells_.find(keyOf(i, j, k));
        if (it == cells_.end())
          continue;
        for (std::uint32_t n = it->second.first; n < it->second.second; ++n) {
          const double d2 = (points_[order_[n]] - q).squaredNorm();
          if (d2 < best) {
            best = d2;
            bestIndex = order_[n];
          }
        }
      }
  return bestIndex;
}

double PointGrid::nearestDistance(const Vec3& q, double maxDistance) const {
  const std::int64_t i = nearest(q, maxDistance);
  return i < 0 ? std::numeric_limits<double>::infinity() : (points_[i] - q).norm();
}

double PointGrid::minimumPairDistance(double maxDistance) const {
  const std::size_t n = points_.size();
  std::vector<double> best(n, std::numeric_limits<double>::infinity());
  const auto reach = static_cast<std::int64_t>(std::ceil(maxDistance / cellSize_));
  parallelFor(
      0, n,
      [&](std::size_t p0, std::size_t p1) {
        for (std::size_t p = p0; p < p1; ++p) {
          const auto c = cellOf(points_[p]);
          double b = maxDistance * maxDistance;
          for (std::int64_t k = c[2] - reach; k <= c[2] + reach; ++k)
            for (std::int64_t j = c[1] - reach; j <= c[1] + reach; ++j)
              for (std::int64_t i = c[0] - reach; i <= c[0] + reach; ++i) {
                const auto it = cells_.find(keyOf(i, j, k));
                if (it == cells_.end())
                  continue;
                for (std::uint32_t m = it->second.first; m < it->second.second; ++m)
                  if (order_[m] != p)
                    b = std::min(b, (points_[order_[m]] - points_[p]).squaredNorm());
              }
          if (b < maxDistance * maxDistance)
            best[p] = std::sqrt(b);
        }
      },
      1024);
  return n ? *std::min_element(best.begin(), best.end()) : std::numeric_limits<double>::infinity();
}

} // namespace leaven

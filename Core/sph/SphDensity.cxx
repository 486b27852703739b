#include "sph/SphDensity.h"

#include "support/Errors.h"
#include "support/Parallel.h"
#include "support/RadixSort.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace leaven {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

CubicSplineKernel::CubicSplineKernel(double smoothingLength)
    : h(smoothingLength), sigma(1.0 / (kPi * smoothingLength * smoothingLength * smoothingLength)) {
  if (!(smoothingLength > 0.0) || !std::isfinite(smoothingLength))
    throw InvalidInput("the SPH smoothing length must be finite and positive");
}

Box3 NeighbourBins::layoutOf(const std::vector<Vec3>& points) {
  Box3 box;
  for (const Vec3& p : points)
    box.extend(p);
  if (points.empty())
    box.extend(Vec3::Zero()); // one block of empty bins, not an empty box's infinities
  return box;
}

NeighbourBins::NeighbourBins(const std::vector<Vec3>& points, double cell)
    : NeighbourBins(points, cell, layoutOf(points), points.size()) {}

NeighbourBins::NeighbourBins(const std::vector<Vec3>& points, double cell, const Box3& box, std::size_t layoutCount)
    : points_(points), cell_(cell) {
  if (!(cell > 0.0) || !std::isfinite(cell))
    throw InvalidInput("NeighbourBins: the bin size must be finite and positive");
  if (points.size() >= std::numeric_limits<std::uint32_t>::max())
    throw InvalidInput("NeighbourBins: too many points");
  if (!box.min().allFinite() || !box.max().allFinite())
    throw InvalidInput("NeighbourBins: a point has a coordinate that is not finite");
  const double limit = 8.0 * static_cast<double>(layoutCount) + 65536.0;
  for (;;) {
    double bins = 1.0;
    for (int a = 0; a < 3; ++a)
      bins *= std::floor(box.sizes()[a] / cell_) + 3.0;
    if (bins <= limit)
      break;
    cell_ *= 1.2599210498948732; // 2^(1/3): at most twice the bins' volume per step
  }
  origin_ = box.min() - Vec3::Constant(cell_);
  for (int a = 0; a < 3; ++a)
    dims_[a] = static_cast<std::int64_t>(std::floor(box.sizes()[a] / cell_)) + 3;
  std::vector<std::uint64_t> keys(points.size());
  parallelFor(
      0, points.size(),
      [&](std::size_t i0, std::size_t i1) {
        for (std::size_t i = i0; i < i1; ++i)
          keys[i] = linear(clampedBinOf(points[i]));
      },
      65536);
  start_.assign(static_cast<std::size_t>(dims_[0] * dims_[1] * dims_[2]) + 1, 0);
  for (std::uint64_t k : keys)
    ++start_[k + 1];
  for (std::size_t i = 1; i < start_.size(); ++i)
    start_[i] += start_[i - 1];
  order_ = radixSortedOrder(std::move(keys));
}

std::array<std::int64_t, 3> NeighbourBins::binOf(const Vec3& p) const {
  return {cellIndex(p.x(), origin_.x(), cell_), cellIndex(p.y(), origin_.y(), cell_),
          cellIndex(p.z(), origin_.z(), cell_)};
}

std::array<std::int64_t, 3> NeighbourBins::clampedBinOf(const Vec3& p) const {
  std::array<std::int64_t, 3> c;
  for (int a = 0; a < 3; ++a) {
    // Clamp in floating point first: a query far outside must not overflow the index.
    const double t = std::clamp((p[a] - origin_[a]) / cell_, 1.0, static_cast<double>(dims_[a] - 2));
    c[a] = static_cast<std::int64_t>(std::floor(t));
  }
  return c;
}

std::int64_t NeighbourBins::nearest(const Vec3& p, std::int64_t self) const {
  if (!p.allFinite())
    return -1;
  // p's own bin, unclamped but limited to a range where the index arithmetic
  // is safe; a query beyond it is farther than the grid is wide, which only
  // makes the first rings empty.
  std::array<std::int64_t, 3> c;
  for (int a = 0; a < 3; ++a) {
    const double t = std::clamp((p[a] - origin_[a]) / cell_, -4.0 * dims_[a], 5.0 * dims_[a]);
    c[a] = static_cast<std::int64_t>(std::floor(t));
  }
  double best2 = std::numeric_limits<double>::infinity();
  std::int64_t best = -1;
  auto visit = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    const std::uint64_t b = linear({i, j, k});
    for (std::uint32_t n = start_[b]; n < start_[b + 1]; ++n) {
      const std::int64_t q = order_[n];
      if (q == self)
        continue;
      const double d2 = (points_[static_cast<std::size_t>(q)] - p).squaredNorm();
      if (d2 < best2 || (d2 == best2 && q < best)) {
        best2 = d2;
        best = q;
      }
    }
  };
  // Chebyshev distance from c to the grid's bins, and to its farthest bin.
  std::int64_t first = 0, last = 0;
  for (int a = 0; a < 3; ++a) {
    first = std::max({first, -c[a], c[a] - (dims_[a] - 1)});
    last = std::max({last, c[a], dims_[a] - 1 - c[a]});
  }
  for (std::int64_t ring = first; ring <= last; ++ring) {
    // Bins at Chebyshev distance >= ring + 1 are at least ring * cell from p.
    const std::int64_t k0 = std::max<std::int64_t>(0, c[2] - ring), k1 = std::min(dims_[2] - 1, c[2] + ring);
    const std::int64_t j0 = std::max<std::int64_t>(0, c[1] - ring), j1 = std::min(dims_[1] - 1, c[1] + ring);
    for (std::int64_t k = k0; k <= k1; ++k)
      for (std::int64_t j = j0; j <= j1; ++j) {
        const bool shell = std::abs(k - c[2]) == ring || std::abs(j - c[1]) == ring;
        if (shell) {
          for (std::int64_t i = std::max<std::int64_t>(0, c[0] - ring); i <= std::min(dims_[0] - 1, c[0] + ring); ++i)
            visit(i, j, k);
        } else {
          if (c[0] - ring >= 0 && c[0] - ring < dims_[0])
            visit(c[0] - ring, j, k);
          if (ring > 0 && c[0] + ring >= 0 && c[0] + ring < dims_[0])
            visit(c[0] + ring, j, k);
        }
      }
    const double reach = static_cast<double>(ring) * cell_;
    if (best >= 0 && best2 <= reach * reach)
      break;
  }
  return best;
}

std::vector<double> kernelSums(const std::vector<Vec3>& x, const NeighbourBins& bins, const CubicSplineKernel& w) {
  if (bins.cell() < w.support())
    throw InvalidInput("kernelSums: the bins must be at least as wide as the kernel's support");
  std::vector<double> sum(x.size());
  const double support2 = w.support() * w.support();
  parallelFor(
      0, x.size(),
      [&](std::size_t i0, std::size_t i1) {
        for (std::size_t i = i0; i < i1; ++i) {
          double s = 0.0;
          bins.forNeighbours(x[i], [&](std::uint32_t j) {
            // Most of the 27 bins lie beyond the support: W = 0 there, no square root.
            const double d2 = (x[i] - x[j]).squaredNorm();
            if (d2 < support2)
              s += w.value(std::sqrt(d2));
          });
          sum[i] = s;
        }
      },
      256);
  return sum;
}

std::vector<double> sphDensities(const std::vector<Vec3>& x, const NeighbourBins& bins, const SphMeasure& measure) {
  std::vector<double> rho = kernelSums(x, bins, measure.kernel());
  const double m = measure.mass();
  for (double& v : rho)
    v *= m;
  return rho;
}

DensityStatistics densityStatistics(const std::vector<double>& rho, const std::vector<char>& interior) {
  DensityStatistics s;
  double sum = 0.0, sum2 = 0.0;
  for (std::size_t i = 0; i < rho.size(); ++i)
    if (interior[i]) {
      ++s.interior;
      sum += rho[i];
      sum2 += rho[i] * rho[i];
    }
  if (s.interior) {
    s.mean = sum / s.interior;
    s.relativeSpread = std::sqrt(std::max(0.0, sum2 / s.interior - s.mean * s.mean)) / s.mean;
  }
  return s;
}

} // namespace leaven

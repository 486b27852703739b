#pragma once
/// \file SphDensity.h
/// The project's one SPH density measure, used by the blue-noise sampler's
/// statistics and relaxation, the particle volumes (ParticleVolume.h) and the
/// sampling quality measure (SamplingQuality.h):
///  - kernel: Monaghan's cubic spline (M4) in 3D with smoothing length h,
///    W(q) = sigma (1 - 3/2 q^2 + 3/4 q^3) for q = |x| / h < 1,
///    sigma / 4 (2 - q)^3 for 1 <= q < 2, 0 beyond (support 2h),
///    sigma = 1 / (pi h^3), so that W integrates to 1;
///  - h = the spacing s, the intended minimum distance between centres (2r for
///    volume particles, d for surface ones): support 2s;
///  - mass m = rho_0 s^3 (the simple cubic lattice's volume per particle times
///    the rest density), rho_i = m sum_j W(x_i - x_j) over every particle j,
///    i itself included. Without a rest density (rho_0 = 0) the densities are
///    relative: rho_i / rho_0 = s^3 sum_j W.
///  - interior: the statistics (mean, spread = standard deviation / mean) are
///    over the particles deeper than 2h (the support) below the surface, so
///    that no kernel reaches past it; with h = 2r, deeper than 4r. The
///    blue-noise sampler (also the surface of obstacles and, inverted, the
///    box's walls) and the Sampling Quality filter count the same particles.
/// For a simulation to start at rest density with this measure, a particle's
/// mass is rho_0 / mean sum_j W over the interior (volume 1 / mean sum_j W),
/// reported by the blue-noise sampler as SuggestedMass and RestVolume.

#include "support/Geometry.h"
#include "support/Uninitialized.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace leaven {

/// Monaghan's M4 cubic spline in 3D, smoothing length h, support 2h.
struct CubicSplineKernel {
  double h, sigma;
  explicit CubicSplineKernel(double smoothingLength);
  double support() const { return 2.0 * h; }
  double value(double dist) const {
    const double q = dist / h;
    if (q >= 2.0)
      return 0.0;
    return sigma * (q < 1.0 ? 1.0 - 1.5 * q * q + 0.75 * q * q * q : 0.25 * (2.0 - q) * (2.0 - q) * (2.0 - q));
  }
  /// dW/d(dist)
  double derivative(double dist) const {
    const double q = dist / h;
    if (q >= 2.0)
      return 0.0;
    return sigma / h * (q < 1.0 ? -3.0 * q + 2.25 * q * q : -0.75 * (2.0 - q) * (2.0 - q));
  }
};

/// The measure above for spacing \p s and rest density \p rho_0 (0: relative).
struct SphMeasure {
  double spacing = 0.0;
  double restDensity = 0.0;
  CubicSplineKernel kernel() const { return CubicSplineKernel(spacing); }
  /// rho_0 s^3, or s^3 without a rest density (densities relative to rho_0).
  double mass() const { return (restDensity > 0.0 ? restDensity : 1.0) * spacing * spacing * spacing; }
  /// Interior particles are at least this deep below the surface: 2h, the kernel's support.
  double interiorDepth() const { return 2.0 * spacing; }
};

/// Points binned in a dense grid of cubic bins, for neighbour sums and
/// nearest-neighbour queries. The bins' side is at least the requested one;
/// it grows (by factors of 2^(1/3)) while the points' box would need more than
/// 8 n + 2^16 bins, so far outliers cost time, never memory. Build O(n +
/// bins) (a radix sort); keeps a reference to \p points.
class NeighbourBins {
public:
  NeighbourBins(const std::vector<Vec3>& points, double cell);
  /// Bins laid out as for a set of \p layoutCount points bounded by \p layout
  /// (which holds \p points): a subset of that set sees its neighbours in the
  /// same order as the whole set does (a piece of a distributed sampling).
  NeighbourBins(const std::vector<Vec3>& points, double cell, const Box3& layout, std::size_t layoutCount);
  /// The bounds the first constructor lays its bins out by.
  static Box3 layoutOf(const std::vector<Vec3>& points);

  double cell() const { return cell_; }

  /// Calls f(j) for every point j in the 27 bins around \p p, in a fixed
  /// order: every point within cell() of p, and some farther ones.
  template <class F> void forNeighbours(const Vec3& p, const F& f) const {
    const auto c = clampedBinOf(p);
    for (std::int64_t k = c[2] - 1; k <= c[2] + 1; ++k)
      for (std::int64_t j = c[1] - 1; j <= c[1] + 1; ++j) {
        const std::uint64_t b = linear({c[0] - 1, j, k});
        for (std::uint32_t n = start_[b]; n < start_[b + 3]; ++n)
          f(order_[n]);
      }
  }

  /// Calls f(j) for every point j in the (2 rings + 1)^3 bins around \p p, in
  /// a fixed order: every point within rings * cell() of p, and some farther
  /// ones. Smaller bins with more rings test fewer points for a given reach.
  template <class F> void forNeighbours(const Vec3& p, int rings, const F& f) const {
    const auto c = clampedBinOf(p);
    const std::int64_t i0 = std::max<std::int64_t>(0, c[0] - rings), i1 = std::min(dims_[0] - 1, c[0] + rings);
    for (std::int64_t k = std::max<std::int64_t>(0, c[2] - rings); k <= std::min(dims_[2] - 1, c[2] + rings); ++k)
      for (std::int64_t j = std::max<std::int64_t>(0, c[1] - rings); j <= std::min(dims_[1] - 1, c[1] + rings); ++j) {
        const std::uint64_t b = linear({i0, j, k});
        for (std::uint32_t n = start_[b]; n < start_[b + static_cast<std::uint64_t>(i1 - i0 + 1)]; ++n)
          f(order_[n]);
      }
  }

  /// The point nearest to \p p other than point \p self (-1: none excluded),
  /// or -1 when there is none; ties go to the lower index. Searches rings of
  /// bins outward until no unvisited bin can hold a nearer point: O(1) rings
  /// when the nearest point is within a few bins, O(bins) at worst.
  std::int64_t nearest(const Vec3& p, std::int64_t self = -1) const;

private:
  std::array<std::int64_t, 3> binOf(const Vec3& p) const; // unclamped
  std::array<std::int64_t, 3> clampedBinOf(const Vec3& p) const;
  std::uint64_t linear(const std::array<std::int64_t, 3>& c) const {
    return static_cast<std::uint64_t>((c[2] * dims_[1] + c[1]) * dims_[0] + c[0]);
  }
  const std::vector<Vec3>& points_;
  double cell_;
  Vec3 origin_;
  std::array<std::int64_t, 3> dims_;
  BufferVector<std::uint32_t> order_; ///< point indices by bin
  std::vector<std::uint32_t> start_;  ///< first entry of order_ of each bin, and a last one
};

/// sum_j W(x_i - x_j) for every i (j = i included), \p bins built on \p x with
/// a cell of at least the kernel's support. Parallel, O(n k) for k points in
/// 27 bins; the result does not depend on the thread count.
std::vector<double> kernelSums(const std::vector<Vec3>& x, const NeighbourBins& bins, const CubicSplineKernel& w);

/// rho_i = mass * kernelSums(), the measure's density.
std::vector<double> sphDensities(const std::vector<Vec3>& x, const NeighbourBins& bins, const SphMeasure& measure);

/// Density statistics over the particles flagged interior.
struct DensityStatistics {
  std::size_t interior = 0;
  double mean = 0.0;
  double relativeSpread = 0.0; ///< standard deviation / mean
};

DensityStatistics densityStatistics(const std::vector<double>& rho, const std::vector<char>& interior);

} // namespace leaven

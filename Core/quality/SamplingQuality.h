#pragma once
/// \file SamplingQuality.h
/// How sampling quality is measured (tests, benchmark programs and the
/// Sampling Quality filter use these): random probe points on a surface,
/// coverage (largest distance from a probe to its nearest sample, over a
/// length scale: a maximal sampling has <= 1), the minimum pair distance ratio
/// (>= 1 for a valid Poisson-disk set), and measureSamplingQuality(): all of
/// it, per particle and summarised, for any particle set and optionally its mesh.

#include "mesh/TriangleMesh.h"
#include "sph/SphDensity.h"
#include "support/PointGrid.h"
#include "support/Progress.h"
#include "support/RandomStream.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace leaven {

/// \p n area-weighted random points on \p mesh, from random stream (seed, stream).
inline std::vector<Vec3> surfaceProbes(const TriangleMesh& mesh, std::size_t n, std::uint64_t seed,
                                       std::uint64_t stream) {
  std::vector<double> cdf;
  double area = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    cdf.push_back(area += mesh.triangleArea(t));
  RandomStream rng(seed, stream);
  std::vector<Vec3> out(n);
  for (Vec3& p : out) {
    const auto t = std::min<std::size_t>(
        static_cast<std::size_t>(std::upper_bound(cdf.begin(), cdf.end(), rng.uniform() * area) - cdf.begin()),
        cdf.size() - 1);
    const double s = std::sqrt(rng.uniform()), u = 1 - s, v = rng.uniform() * s;
    p = u * mesh.corner(t, 0) + v * mesh.corner(t, 1) + (1 - u - v) * mesh.corner(t, 2);
  }
  return out;
}

/// Largest distance from a probe to its nearest sample, over \p scale
/// (searched up to 4 * scale: a larger gap reads as infinity).
inline double coverage(const std::vector<Vec3>& samples, const std::vector<Vec3>& probes, double scale) {
  const PointGrid grid(samples, scale);
  double worst = 0;
  for (const Vec3& q : probes)
    worst = std::max(worst, grid.nearestDistance(q, 4 * scale));
  return worst / scale;
}

/// Smallest pairwise distance over \p scale (infinity when no pair is within 2 * scale).
inline double minimumDistanceRatio(const std::vector<Vec3>& samples, double scale) {
  return PointGrid(samples, scale).minimumPairDistance(2 * scale) / scale;
}

class SignedDistanceField;

/// What a particle set samples, which decides where the gap probes go.
enum class ParticleSetKind {
  Automatic,     ///< Surface when at least half the particles lie on the mesh (within 1e-6 s), else
                 ///< Volume when at least half are inside it, else InvertedVolume
  Surface,       ///< samples of the mesh's surface: probes on the surface, area-weighted
  Volume,        ///< particles inside the mesh: probes where a centre may go (inside, surfaceClearance r deep)
  InvertedVolume ///< particles outside the mesh (a sampler's Invert): probes outside it, as deep, in the
                 ///< particles' bounding box grown by the clearance (the sampler's box, as far as it was filled)
};
const char* particleSetKindName(ParticleSetKind kind);

struct SamplingQualityOptions {
  double spacing = 0.0;     ///< s: the intended minimum distance between centres; required (> 0)
  double radius = 0.0;      ///< r, for Clearance and the volume probes' depth; 0 = s / 2
  double restDensity = 0.0; ///< rho_0 of the densities; 0: relative densities rho / rho_0
  /// Random probes for the largest gap (with a mesh only): on the surface for a surface set, or
  /// where a centre may go for a volume set (uniform candidates in a box, the first this many inside).
  std::size_t probes = 100000;
  std::uint64_t seed = 0; ///< of the probes
  ParticleSetKind kind = ParticleSetKind::Automatic;
  /// Volume probes (and fractionInDomain): at least surfaceClearance * r from the surface, the
  /// samplers' rule, less a relative 1e-6 (radii read from float arrays).
  double surfaceClearance = 1.0;
  int threads = 0; ///< 0 = all
};

/// Per particle (in the input order) and summaries; lengths in the particles' unit.
struct SamplingQualityReport {
  std::vector<double> spacingRatio;   ///< distance to the nearest other particle / s (NaN for a lone particle)
  std::vector<double> density;        ///< SPH density, the measure of SphDensity.h with spacing s
  std::vector<double> signedDistance; ///< with a mesh: exact distance to it, negative inside; else empty
  std::vector<double> clearance;      ///< with a mesh: |signedDistance| / r; else empty

  ParticleSetKind kind = ParticleSetKind::Automatic; ///< as resolved (Automatic without a mesh)
  double minimumSpacingRatio = 0.0; ///< smallest spacingRatio (>= 1: the spacing holds); NaN below 2 particles
  double meanSpacingRatio = 0.0;
  std::size_t probes = 0;              ///< probes used (0 without a mesh, or when no candidate lies in the domain)
  double largestGap = 0.0;             ///< largest distance from a probe to its nearest particle (NaN without probes)
  double largestGapRatio = 0.0;        ///< largestGap / s: <= 1 for a maximal set
  double fractionInside = 0.0;         ///< particles with signedDistance < 0, over all (with a mesh)
  double fractionInDomain = 0.0;       ///< particles where the set's rule puts them: on the surface (within
                                       ///< 1e-6 s), or on their side with the probes' clearance (with a mesh)
  double maximumSurfaceDistance = 0.0; ///< largest |signedDistance| (with a mesh)
  /// Density over the interior particles: with a mesh and a volume set, those
  /// at least the kernel's support (2s) from the surface (and, inverted, from
  /// the box's walls); otherwise all particles.
  DensityStatistics densityStats;
  double interiorDepth = 0.0; ///< the depth above (0: all particles)
  double secondsNeighbours = 0.0, secondsDistance = 0.0, secondsProbes = 0.0;
};

/// Measures \p positions against the spacing, the SPH measure and, when
/// \p mesh is given (a field of the mesh, same coordinates as the particles),
/// the surface. Parallel and deterministic (same output for any thread count).
/// Cost: O(n k) for the neighbours and densities (k points in 27 bins of side
/// 2s), n exact closest-point queries (hinted by the previous particle) and
/// signs (from the field where its bound decides), and per probe one
/// nearest-particle search (O(1) bins when the gap is below a few s); volume
/// probe candidates are sorted by cell and decided by the 1-Lipschitz bound
/// from the last exactly measured one, so exact queries are made only near
/// the clearance surface.
/// \throw InvalidInput for a spacing that is not finite and positive, a
/// negative or non-finite radius, rest density or clearance, or a non-finite
/// position; Aborted.
SamplingQualityReport measureSamplingQuality(const std::vector<Vec3>& positions, const SamplingQualityOptions& options,
                                             const SignedDistanceField* mesh = nullptr, const Progress& progress = {});

} // namespace leaven

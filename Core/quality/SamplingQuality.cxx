#include "quality/SamplingQuality.h"

#include "sdf/SignedDistanceField.h"
#include "sph/ParticleVolume.h"
#include "support/Errors.h"
#include "support/Parallel.h"
#include "support/RadixSort.h"

#include <array>
#include <chrono>
#include <limits>

namespace leaven {

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kOnSurface = 1e-6; ///< a particle within kOnSurface * s of the mesh lies on it

void validate(const std::vector<Vec3>& positions, const SamplingQualityOptions& o) {
  if (!(o.spacing > 0.0) || !std::isfinite(o.spacing))
    throw InvalidInput("Spacing must be finite and positive, got " + std::to_string(o.spacing));
  if (!(o.radius >= 0.0) || !std::isfinite(o.radius))
    throw InvalidInput("Radius must be finite and not negative (0: half the spacing), got " + std::to_string(o.radius));
  if (!(o.restDensity >= 0.0) || !std::isfinite(o.restDensity))
    throw InvalidInput("RestDensity must be finite and not negative (0: none), got " + std::to_string(o.restDensity));
  if (!(o.surfaceClearance >= 0.0) || !std::isfinite(o.surfaceClearance))
    throw InvalidInput("SurfaceClearance must be finite and not negative, got " + std::to_string(o.surfaceClearance));
  for (const Vec3& p : positions)
    if (!p.allFinite())
      throw InvalidInput("a particle has a coordinate that is not finite");
}

/// Nearest other particle's distance / s, per particle.
std::vector<double> spacingRatios(const std::vector<Vec3>& x, const NeighbourBins& bins, double s) {
  std::vector<double> ratio(x.size());
  parallelFor(
      0, x.size(),
      [&](std::size_t i0, std::size_t i1) {
        for (std::size_t i = i0; i < i1; ++i) {
          const std::int64_t j = bins.nearest(x[i], static_cast<std::int64_t>(i));
          ratio[i] = j < 0 ? kNaN : (x[static_cast<std::size_t>(j)] - x[i]).norm() / s;
        }
      },
      256);
  return ratio;
}

/// Exact signed distances of points visited in order, by one task: the
/// unsigned distance from the AABB tree, hinted by the previous point's
/// closest point; the side from a recent point whose surface-free ball
/// (radius its distance) holds this one when the mesh is closed (its side is
/// constant there), else from the field where its value clears its error
/// bound, else from the robust sign. A point within 1e-12 of the mesh's
/// diagonal from it lies on it (a surface sample): its distance is returned
/// unsigned. Coherent orders (the samplers' cell order, or points sorted by
/// cell) make the shortcuts pay.
class SignedDistanceWalk {
public:
  explicit SignedDistanceWalk(const SignedDistanceField& field)
      : field_(field), closed_(!field.stats().signJumpsOffSurface),
        onSurface_(1e-12 * field.meshBounds().diagonal().norm()) {}

  double operator()(const Vec3& p) {
    hint_ = field_.exact().closest(p, hint_);
    const double u = std::sqrt(hint_.squaredDistance);
    if (u <= onSurface_)
      return u; // on the surface (a surface sample): no side to tell
    for (int k = 0; k < kBalls && closed_; ++k)
      if ((p - recent_[k].centre).squaredNorm() < recent_[k].radius2)
        return recent_[k].inside ? -u : u;
    double bound = 0.0;
    const double v = field_.valueAndBound(p, bound);
    const bool inside = std::abs(v) > bound ? v < 0.0 : field_.exactInside(p, hint_);
    recent_[next_] = {p, u * u * (1.0 - 1e-12), inside};
    next_ = (next_ + 1) % kBalls;
    return inside ? -u : u;
  }

  /// True when the signed distance is 1-Lipschitz (a closed mesh).
  bool closed() const { return closed_; }

private:
  static constexpr int kBalls = 4;
  struct Ball {
    Vec3 centre = Vec3::Zero();
    double radius2 = -1.0;
    bool inside = false;
  };
  const SignedDistanceField& field_;
  bool closed_;
  double onSurface_; ///< 1e-12 of the mesh's diagonal: rounding of a point on a triangle
  MeshDistance::Closest hint_;
  std::array<Ball, kBalls> recent_{};
  int next_ = 0;
};

/// Exact signed distance of every particle (SignedDistanceWalk per block).
std::vector<double> signedDistances(const std::vector<Vec3>& x, const SignedDistanceField& field) {
  std::vector<double> sd(x.size());
  parallelFor(
      0, x.size(),
      [&](std::size_t i0, std::size_t i1) {
        SignedDistanceWalk walk(field);
        for (std::size_t i = i0; i < i1; ++i)
          sd[i] = walk(x[i]);
      },
      256);
  return sd;
}

ParticleSetKind resolveKind(ParticleSetKind kind, const std::vector<double>& sd, double s) {
  if (kind != ParticleSetKind::Automatic)
    return kind;
  std::size_t on = 0, inside = 0;
  for (double v : sd) {
    on += std::abs(v) <= kOnSurface * s;
    inside += v < 0.0;
  }
  if (2 * on >= sd.size())
    return ParticleSetKind::Surface;
  return 2 * inside >= sd.size() ? ParticleSetKind::Volume : ParticleSetKind::InvertedVolume;
}

/// Where a volume set's particles may go: on their side of the mesh, at least
/// the clearance from it (inverted: also within the particles' bounding box,
/// which stands for the sampler's box and walls). Volume probes are drawn in
/// the mesh's bounding box (inverted: the particles' box).
struct ProbeDomain {
  bool inverted = false;
  double clearance = 0.0; ///< less a relative 1e-6: radii read from float arrays
  Box3 box;               ///< where probes are drawn
  Box3 walls;             ///< inverted: where a centre may go

  bool holds(const Vec3& p, double sd) const {
    return inverted ? sd >= clearance && walls.contains(p) : (clearance > 0.0 ? sd <= -clearance : sd < 0.0);
  }
};

ProbeDomain probeDomain(const SignedDistanceField& field, const std::vector<Vec3>& x, ParticleSetKind kind,
                        double clearance) {
  ProbeDomain d;
  d.inverted = kind == ParticleSetKind::InvertedVolume;
  d.clearance = clearance * (1.0 - 1e-6);
  for (const Vec3& p : x)
    d.walls.extend(p);
  d.box = d.inverted ? Box3(d.walls.min() - Vec3::Constant(clearance), d.walls.max() + Vec3::Constant(clearance))
                     : field.meshBounds();
  return d;
}

/// Cell coordinates (below 2^21 each) interleaved: nearby cells get nearby keys in all three directions.
std::uint64_t mortonKey(const std::int64_t c[3]) {
  std::uint64_t key = 0;
  for (int bit = 0; bit < 21; ++bit)
    for (int a = 0; a < 3; ++a)
      key |= ((static_cast<std::uint64_t>(c[a]) >> bit) & 1u) << (3 * bit + a);
  return key;
}

Vec3 volumeCandidate(const Box3& box, std::uint64_t seed, std::size_t i) {
  RandomStream rng(seed, i);
  const double u = rng.uniform(), v = rng.uniform(), w = rng.uniform();
  return box.min() + box.sizes().cwiseProduct(Vec3(u, v, w));
}

/// Which of candidates [first, last) lie in the domain. They are visited in
/// the Morton order of their cells (of side \p cell) by blocks. A candidate
/// needs no exact query when one of the last four exactly measured ones of
/// the block is farther from the clearance threshold than from it (the signed
/// distance of a closed mesh is 1-Lipschitz), or when the field's value is
/// farther from the threshold than its error bound: exact queries are made
/// only near the clearance surface (on the bunny x2 at r = 0.02, 7 % of the
/// candidates). The answers do not depend on the order or the blocks.
std::vector<char> inProbeDomain(const ProbeDomain& domain, const SignedDistanceField& field, std::uint64_t seed,
                                std::size_t first, std::size_t last, double cell) {
  const std::size_t n = last - first;
  std::vector<Vec3> p(n);
  std::vector<std::uint64_t> keys(n);
  std::int64_t dims[3];
  for (int a = 0; a < 3; ++a)
    dims[a] = std::clamp<std::int64_t>(static_cast<std::int64_t>(domain.box.sizes()[a] / cell) + 1, 1, 1 << 20);
  parallelFor(
      0, n,
      [&](std::size_t i0, std::size_t i1) {
        for (std::size_t i = i0; i < i1; ++i) {
          p[i] = volumeCandidate(domain.box, seed, first + i);
          std::int64_t c[3];
          for (int a = 0; a < 3; ++a)
            c[a] = std::clamp<std::int64_t>(cellIndex(p[i][a], domain.box.min()[a], domain.box.sizes()[a] / dims[a]), 0,
                                            dims[a] - 1);
          keys[i] = mortonKey(c);
        }
      },
      4096);
  const BufferVector<std::uint32_t> order = radixSortedOrder(std::move(keys));
  std::vector<char> inside(n);
  const double threshold = domain.inverted ? domain.clearance : -domain.clearance;
  parallelFor(
      0, n,
      [&](std::size_t k0, std::size_t k1) {
        SignedDistanceWalk walk(field);
        // The last exactly measured candidates of the block, a ring.
        constexpr int kKept = 4;
        std::array<Vec3, kKept> kept;
        kept.fill(Vec3::Constant(std::numeric_limits<double>::infinity()));
        std::array<double, kKept> keptSd{};
        int next = 0;
        for (std::size_t k = k0; k < k1; ++k) {
          const Vec3& q = p[order[k]];
          double sd = 0.0, bound = 0.0;
          int known = -1;
          for (int m = 0; m < kKept && walk.closed() && known < 0; ++m)
            if (std::abs(keptSd[m] - threshold) > (q - kept[m]).norm())
              known = m;
          if (known >= 0) {
            sd = keptSd[known]; // farther from the threshold than from q: q is on its side
          } else if (sd = field.valueAndBound(q, bound); std::abs(sd - threshold) > bound) {
            // the field's value is on the right side of the threshold
          } else {
            sd = walk(q);
            kept[next] = q;
            keptSd[next] = sd;
            next = (next + 1) % kKept;
          }
          inside[order[k]] = domain.holds(q, sd);
        }
      },
      256);
  return inside;
}

/// The first \p n candidates (in index order) in the domain; fewer when none
/// of the first 16 n (at least 4096) is, or 1000 n were drawn.
std::vector<Vec3> volumeProbes(const ProbeDomain& domain, const SignedDistanceField& field, std::size_t n,
                               std::uint64_t seed, double cell) {
  std::vector<Vec3> out;
  // A first batch for the acceptance the mesh's volume predicts, with a margin.
  const double mesh = field.exact().mesh().enclosedVolume(), box = domain.box.volume();
  const double inside = domain.inverted ? box - mesh : mesh;
  const double expected = inside > 0.0 && box > 0.0 ? std::clamp(inside / box, 0.01, 1.0) : 1.0;
  std::size_t drawn = 0, batch = static_cast<std::size_t>(1.1 * static_cast<double>(n) / expected) + 256;
  const std::size_t emptyAfter = std::max<std::size_t>(16 * n, 4096), limit = 1000 * n;
  while (out.size() < n && drawn < limit && !(out.empty() && drawn >= emptyAfter)) {
    batch = std::min(batch, limit - drawn);
    const std::vector<char> inside = inProbeDomain(domain, field, seed, drawn, drawn + batch, cell);
    for (std::size_t i = 0; i < batch && out.size() < n; ++i)
      if (inside[i])
        out.push_back(volumeCandidate(domain.box, seed, drawn + i));
    drawn += batch;
    // Enough for the rest at the acceptance seen so far, with a margin.
    const double rate = static_cast<double>(std::max<std::size_t>(out.size(), 1)) / static_cast<double>(drawn);
    batch = static_cast<std::size_t>(1.2 * static_cast<double>(n - out.size()) / rate) + 256;
  }
  return out;
}

/// Largest distance from a probe to its nearest particle (infinite without particles, NaN without probes).
double largestGap(const std::vector<Vec3>& probes, const std::vector<Vec3>& x, const NeighbourBins& bins) {
  std::vector<double> gap(probes.size(), 0.0);
  parallelFor(
      0, probes.size(),
      [&](std::size_t i0, std::size_t i1) {
        for (std::size_t i = i0; i < i1; ++i) {
          const std::int64_t j = bins.nearest(probes[i]);
          gap[i] =
              j < 0 ? std::numeric_limits<double>::infinity() : (x[static_cast<std::size_t>(j)] - probes[i]).norm();
        }
      },
      256);
  double worst = probes.empty() ? kNaN : 0.0;
  for (double g : gap)
    worst = std::max(worst, g);
  return worst;
}

/// Interior particles of a volume set: at least \p depth inside their side, and (inverted) from the walls.
std::vector<char> interiorFlags(const std::vector<Vec3>& x, const std::vector<double>& sd, const ProbeDomain& domain,
                                double depth) {
  std::vector<char> interior(x.size());
  const Box3& box = domain.box; // the walls grown by the clearance: the sampler's box
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!domain.inverted)
      interior[i] = -sd[i] >= depth;
    else
      interior[i] = sd[i] >= depth && (x[i] - box.min()).minCoeff() >= depth && (box.max() - x[i]).minCoeff() >= depth;
  }
  return interior;
}

void summariseSpacing(SamplingQualityReport& q) {
  double minimum = std::numeric_limits<double>::infinity(), sum = 0.0;
  for (double v : q.spacingRatio) {
    minimum = std::min(minimum, v);
    sum += v;
  }
  const bool some = q.spacingRatio.size() >= 2;
  q.minimumSpacingRatio = some ? minimum : kNaN;
  q.meanSpacingRatio = some ? sum / static_cast<double>(q.spacingRatio.size()) : kNaN;
}

/// Signed distances, kind, clearance, fractions, probes and the interior, with the mesh.
std::vector<char> measureAgainstMesh(SamplingQualityReport& q, const std::vector<Vec3>& x,
                                     const SamplingQualityOptions& o, double r, const SignedDistanceField& field,
                                     const NeighbourBins& bins, const Progress& progress) {
  const double s = o.spacing;
  auto t0 = Clock::now();
  q.signedDistance = signedDistances(x, field);
  q.kind = resolveKind(o.kind, q.signedDistance, s);
  q.secondsDistance = secondsSince(t0);
  progress.report(0.6);

  std::vector<char> interior(x.size(), 1);
  std::size_t inside = 0, inDomain = 0;
  q.clearance.resize(x.size());
  t0 = Clock::now();
  if (q.kind == ParticleSetKind::Surface) {
    for (std::size_t i = 0; i < x.size(); ++i)
      inDomain += std::abs(q.signedDistance[i]) <= kOnSurface * s;
    const std::vector<Vec3> probes = surfaceProbes(field.exact().mesh(), o.probes, o.seed, 1);
    q.probes = probes.size();
    q.largestGap = largestGap(probes, x, bins);
  } else {
    const ProbeDomain domain = probeDomain(field, x, q.kind, o.surfaceClearance * r);
    for (std::size_t i = 0; i < x.size(); ++i)
      inDomain += domain.holds(x[i], q.signedDistance[i]);
    const std::vector<Vec3> probes = volumeProbes(domain, field, o.probes, o.seed, s);
    q.probes = probes.size();
    q.largestGap = largestGap(probes, x, bins);
    q.interiorDepth = 2.0 * s; // the kernel's support
    interior = interiorFlags(x, q.signedDistance, domain, q.interiorDepth);
  }
  q.secondsProbes = secondsSince(t0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double v = q.signedDistance[i];
    inside += v < 0.0;
    q.clearance[i] = std::abs(v) / r;
    q.maximumSurfaceDistance = std::max(q.maximumSurfaceDistance, std::abs(v));
  }
  const double n = static_cast<double>(std::max<std::size_t>(x.size(), 1));
  q.fractionInside = static_cast<double>(inside) / n;
  q.fractionInDomain = static_cast<double>(inDomain) / n;
  q.largestGapRatio = q.largestGap / s;
  return interior;
}

} // namespace

const char* particleSetKindName(ParticleSetKind kind) {
  switch (kind) {
  case ParticleSetKind::Surface:
    return "Surface";
  case ParticleSetKind::Volume:
    return "Volume";
  case ParticleSetKind::InvertedVolume:
    return "InvertedVolume";
  default:
    return "Automatic";
  }
}

SamplingQualityReport measureSamplingQuality(const std::vector<Vec3>& x, const SamplingQualityOptions& o,
                                             const SignedDistanceField* mesh, const Progress& progress) {
  validate(x, o);
  const double s = o.spacing, r = o.radius > 0.0 ? o.radius : 0.5 * s;
  const SphMeasure measure{s, o.restDensity};
  SamplingQualityReport q;
  q.largestGap = q.largestGapRatio = kNaN;
  withThreads(o.threads, [&] {
    const auto t0 = Clock::now();
    const NeighbourBins bins(x, measure.kernel().support());
    q.spacingRatio = spacingRatios(x, bins, s);
    q.density = sphDensities(x, bins, measure);
    summariseSpacing(q);
    q.secondsNeighbours = secondsSince(t0);
    progress.report(0.3);
    std::vector<char> interior(x.size(), 1);
    if (mesh)
      interior = measureAgainstMesh(q, x, o, r, *mesh, bins, progress);
    q.densityStats = densityStatistics(q.density, interior);
  });
  progress.report(1.0);
  return q;
}

} // namespace leaven

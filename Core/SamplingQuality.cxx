#include "SamplingQuality.h"

#include "Errors.h"
#include "Parallel.h"
#include "RadixSort.h"
#include "SignedDistanceField.h"
#include "VolumeDomain.h"

#include <chrono>
#include <limits>

namespace leaven {

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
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
  parallelFor(0, x.size(), [&](std::size_t i0, std::size_t i1) {
    for (std::size_t i = i0; i < i1; ++i) {
      const std::int64_t j = bins.nearest(x[i], static_cast<std::int64_t>(i));
      ratio[i] = j < 0 ? kNaN : (x[static_cast<std::size_t>(j)] - x[i]).norm() / s;
    }
  }, 256);
  return ratio;
}

/// Exact signed distance of every particle: the unsigned distance from the
/// AABB tree (hinted by the previous particle of the block), the side from
/// the field where its value clears its error bound, else from its robust sign.
std::vector<double> signedDistances(const std::vector<Vec3>& x, const SignedDistanceField& field) {
  std::vector<double> sd(x.size());
  parallelFor(0, x.size(), [&](std::size_t i0, std::size_t i1) {
    MeshDistance::Closest hint;
    for (std::size_t i = i0; i < i1; ++i) {
      hint = field.exact().closest(x[i], hint);
      double bound = 0.0;
      const double v = field.valueAndBound(x[i], bound);
      const bool inside = std::abs(v) > bound ? v < 0.0 : field.exactInside(x[i], hint);
      const double u = std::sqrt(hint.squaredDistance);
      sd[i] = inside ? -u : u;
    }
  }, 256);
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

/// The domain volume probes are drawn in: where the set's sampler may put a centre.
VolumeDomain probeDomain(const SignedDistanceField& field, const std::vector<Vec3>& x, ParticleSetKind kind,
                         double r, double clearance) {
  VolumeDomainOptions o;
  o.radius = r;
  // A relative 1e-6 of slack: a particle touching the clearance surface, whose
  // radius came through a float array, is still in the domain.
  o.surfaceClearance = clearance * (1.0 - 1e-6);
  o.invert = kind == ParticleSetKind::InvertedVolume;
  if (o.invert) {
    // The padded box that holds the particles' box grown by the clearance.
    Box3 box;
    for (const Vec3& p : x)
      box.extend(p);
    const Box3& mesh = field.meshBounds();
    double pad = 0.0;
    for (int a = 0; a < 3; ++a)
      pad = std::max({pad, mesh.min()[a] - box.min()[a], box.max()[a] - mesh.max()[a]});
    o.boxPadding = (pad + clearance * r) / r;
  }
  return VolumeDomain(field, o);
}

/// Candidate i of the volume probes: stream i of the seed, uniform in \p box.
Vec3 volumeCandidate(const Box3& box, std::uint64_t seed, std::size_t i) {
  RandomStream rng(seed, i);
  const double u = rng.uniform(), v = rng.uniform(), w = rng.uniform();
  return box.min() + box.sizes().cwiseProduct(Vec3(u, v, w));
}

/// Which of candidates [first, last) lie in the domain. They are classified
/// in the order of their cells (of side \p cell), so that each task's memo
/// serves nearby queries; the answers do not depend on the order.
std::vector<char> inDomain(const VolumeDomain& domain, std::uint64_t seed, std::size_t first, std::size_t last,
                           double cell) {
  const Box3& box = domain.samplingBox();
  const std::size_t n = last - first;
  std::vector<Vec3> p(n);
  std::vector<std::uint64_t> keys(n);
  std::int64_t dims[3];
  for (int a = 0; a < 3; ++a)
    dims[a] = std::clamp<std::int64_t>(static_cast<std::int64_t>(box.sizes()[a] / cell) + 1, 1, 1 << 20);
  parallelFor(0, n, [&](std::size_t i0, std::size_t i1) {
    for (std::size_t i = i0; i < i1; ++i) {
      p[i] = volumeCandidate(box, seed, first + i);
      std::int64_t c[3];
      for (int a = 0; a < 3; ++a)
        c[a] = std::clamp<std::int64_t>(cellIndex(p[i][a], box.min()[a], box.sizes()[a] / dims[a]), 0, dims[a] - 1);
      keys[i] = static_cast<std::uint64_t>((c[2] * dims[1] + c[1]) * dims[0] + c[0]);
    }
  }, 4096);
  const BufferVector<std::uint32_t> order = radixSortedOrder(std::move(keys));
  std::vector<char> inside(n);
  parallelFor(0, n, [&](std::size_t k0, std::size_t k1) {
    VolumeDomain::SideMemo memo;
    for (std::size_t k = k0; k < k1; ++k)
      inside[order[k]] = domain.contains(p[order[k]], memo);
  }, 256);
  return inside;
}

/// The first \p n candidates (in index order) that lie in the domain; fewer
/// when none of the first 16 n (at least 4096) does, or 1000 n were drawn.
std::vector<Vec3> volumeProbes(const VolumeDomain& domain, std::size_t n, std::uint64_t seed, double cell) {
  std::vector<Vec3> out;
  std::size_t drawn = 0, batch = n;
  const std::size_t emptyAfter = std::max<std::size_t>(16 * n, 4096), limit = 1000 * n;
  while (out.size() < n && drawn < limit && !(out.empty() && drawn >= emptyAfter)) {
    batch = std::min(batch, limit - drawn);
    const std::vector<char> inside = inDomain(domain, seed, drawn, drawn + batch, cell);
    for (std::size_t i = 0; i < batch && out.size() < n; ++i)
      if (inside[i])
        out.push_back(volumeCandidate(domain.samplingBox(), seed, drawn + i));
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
  parallelFor(0, probes.size(), [&](std::size_t i0, std::size_t i1) {
    for (std::size_t i = i0; i < i1; ++i) {
      const std::int64_t j = bins.nearest(probes[i]);
      gap[i] = j < 0 ? std::numeric_limits<double>::infinity() : (x[static_cast<std::size_t>(j)] - probes[i]).norm();
    }
  }, 256);
  double worst = probes.empty() ? kNaN : 0.0;
  for (double g : gap)
    worst = std::max(worst, g);
  return worst;
}

/// Interior particles of a volume set: at least \p depth inside their side, and (inverted) from the box's walls.
std::vector<char> interiorFlags(const std::vector<Vec3>& x, const std::vector<double>& sd, ParticleSetKind kind,
                                const VolumeDomain& domain, double depth) {
  std::vector<char> interior(x.size());
  const Box3& box = domain.samplingBox();
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (kind == ParticleSetKind::Volume)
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
    const VolumeDomain domain = probeDomain(field, x, q.kind, r, o.surfaceClearance);
    std::vector<char> ok(x.size());
    parallelFor(0, x.size(), [&](std::size_t i0, std::size_t i1) {
      VolumeDomain::SideMemo memo;
      for (std::size_t i = i0; i < i1; ++i)
        ok[i] = domain.contains(x[i], memo);
    }, 256);
    for (char c : ok)
      inDomain += c;
    const std::vector<Vec3> probes = volumeProbes(domain, o.probes, o.seed, s);
    q.probes = probes.size();
    q.largestGap = largestGap(probes, x, bins);
    q.interiorDepth = 2.0 * s; // the kernel's support
    interior = interiorFlags(x, q.signedDistance, q.kind, domain, q.interiorDepth);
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

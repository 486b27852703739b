#include "SamplingQuality.h"

#include "Errors.h"
#include "Parallel.h"
#include "SignedDistanceField.h"
#include "VolumeDomain.h"

#include <array>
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
/// AABB tree (hinted by the previous particle of the block); the side from a
/// recent particle of the block whose surface-free ball (radius its distance)
/// holds this one, when the mesh is closed (its side is constant there), else
/// from the field where its value clears its error bound, else from the
/// robust sign. Particles in cell order (the samplers') make both pay.
std::vector<double> signedDistances(const std::vector<Vec3>& x, const SignedDistanceField& field) {
  const bool closed = field.stats().unboundedLeaves == 0;
  std::vector<double> sd(x.size());
  parallelFor(0, x.size(), [&](std::size_t i0, std::size_t i1) {
    MeshDistance::Closest hint;
    struct Ball {
      Vec3 centre;
      double radius2 = -1.0;
      bool inside = false;
    };
    std::array<Ball, 4> recent{};
    int next = 0;
    for (std::size_t i = i0; i < i1; ++i) {
      hint = field.exact().closest(x[i], hint);
      const double u = std::sqrt(hint.squaredDistance);
      int known = -1;
      for (int k = 0; k < 4 && closed && known < 0; ++k)
        if ((x[i] - recent[k].centre).squaredNorm() < recent[k].radius2)
          known = k;
      bool inside;
      if (known >= 0) {
        inside = recent[known].inside;
      } else {
        double bound = 0.0;
        const double v = field.valueAndBound(x[i], bound);
        inside = std::abs(v) > bound ? v < 0.0 : field.exactInside(x[i], hint);
        recent[next] = {x[i], u * u * (1.0 - 1e-12), inside};
        next = (next + 1) % 4;
      }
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

/// Largest distance from a probe to its nearest particle, over \p n probes
/// drawn uniformly in the domain's sampling box (probe i from stream i of the
/// seed) that lie in the domain. Cheap first: the field's verdict alone on
/// every probe (a point box: no exact query), and the gap (nearest particle)
/// of those it does not put outside; the largest gap of the probes the field
/// puts inside is a lower bound, and only the undecided probes with a larger
/// gap are tested exactly, largest first, until one passes. O(n) nearest searches and field values, plus the exact
/// tests. NaN when no probe lies in the domain; infinity without particles.
double largestVolumeGap(const VolumeDomain& domain, std::size_t n, std::uint64_t seed, const std::vector<Vec3>& x,
                        const NeighbourBins& bins) {
  const Box3& box = domain.samplingBox();
  std::vector<double> gap(n);
  std::vector<char> region(n);
  parallelFor(0, n, [&](std::size_t i0, std::size_t i1) {
    for (std::size_t i = i0; i < i1; ++i) {
      RandomStream rng(seed, i);
      const double u = rng.uniform(), v = rng.uniform(), w = rng.uniform();
      const Vec3 p = box.min() + box.sizes().cwiseProduct(Vec3(u, v, w));
      region[i] = static_cast<char>(domain.classify(Box3(p, p)));
      if (region[i] == static_cast<char>(VolumeDomain::Region::Outside))
        continue; // no search from far outside: it would sweep the empty bins around it
      const std::int64_t j = bins.nearest(p);
      gap[i] = j < 0 ? std::numeric_limits<double>::infinity() : (x[static_cast<std::size_t>(j)] - p).norm();
    }
  }, 1024);
  double best = -1.0;
  std::vector<std::size_t> undecided;
  for (std::size_t i = 0; i < n; ++i) {
    const auto r = static_cast<VolumeDomain::Region>(region[i]);
    if (r == VolumeDomain::Region::Inside)
      best = std::max(best, gap[i]);
    else if (r == VolumeDomain::Region::Mixed)
      undecided.push_back(i);
  }
  undecided.erase(std::remove_if(undecided.begin(), undecided.end(), [&](std::size_t i) { return gap[i] <= best; }),
                  undecided.end());
  std::sort(undecided.begin(), undecided.end(),
            [&](std::size_t a, std::size_t b) { return gap[a] > gap[b] || (gap[a] == gap[b] && a < b); });
  for (std::size_t i : undecided) {
    RandomStream rng(seed, i);
    const double u = rng.uniform(), v = rng.uniform(), w = rng.uniform();
    if (domain.contains(box.min() + box.sizes().cwiseProduct(Vec3(u, v, w)))) {
      best = gap[i];
      break;
    }
  }
  return best < 0.0 ? kNaN : best;
}

/// The probes to draw in the sampling box so that about \p n fall in the domain.
std::size_t probesInBox(const VolumeDomain& domain, std::size_t n) {
  const double box = domain.samplingBox().volume(), volume = domain.volume();
  const double draw = volume > 0.0 ? static_cast<double>(n) * box / volume : 0.0;
  return static_cast<std::size_t>(std::min(draw, 100.0 * static_cast<double>(n)));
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
    q.probes = probesInBox(domain, o.probes);
    q.largestGap = largestVolumeGap(domain, q.probes, o.seed, x, bins);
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

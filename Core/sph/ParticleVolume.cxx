#include "sph/ParticleVolume.h"

#include "sph/SphDensity.h"
#include "support/Errors.h"
#include "support/Parallel.h"

#include <chrono>
#include <cmath>

namespace leaven {

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Output-frame volume of a unit prepared-frame volume.
double volumeUnit(const AxisAlignedMap& toPrepared, OutputFrame frame) {
  return frame == OutputFrame::InputUnits ? 1.0 / toPrepared.scale.prod() : 1.0;
}

/// The particles in the prepared frame.
std::vector<Vec3> preparedPositions(const std::vector<Vec3>& positions, const AxisAlignedMap& toPrepared,
                                    OutputFrame frame) {
  if (frame == OutputFrame::Prepared)
    return positions;
  std::vector<Vec3> out(positions.size());
  parallelFor(
      0, positions.size(),
      [&](std::size_t i0, std::size_t i1) {
        for (std::size_t i = i0; i < i1; ++i)
          out[i] = toPrepared.apply(positions[i]);
      },
      65536);
  return out;
}

void checkLength(double length, const char* name) {
  if (!(length > 0.0) || !std::isfinite(length))
    throw InvalidInput(std::string(name) + " must be finite and positive, got " + std::to_string(length));
}

/// 1 / sum_j W_ij with the cubic spline of smoothing length h, in the prepared frame.
std::vector<double> inverseKernelSums(const std::vector<Vec3>& prepared, double h) {
  const CubicSplineKernel w(h);
  const NeighbourBins bins(prepared, w.support());
  std::vector<double> v = kernelSums(prepared, bins, w);
  for (double& x : v)
    x = 1.0 / x; // >= W(0) > 0: the particle itself is in its sum
  return v;
}

double sumOf(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v)
    s += x;
  return s;
}

/// Whether \p field's surface comes closer than \p reach to \p p: from the
/// field where its error bound decides, else by a bounded exact search.
bool surfaceWithin(const SignedDistanceField& field, const Vec3& p, double reach) {
  double bound = 0.0;
  const double v = std::abs(field.valueAndBound(p, bound));
  if (v - bound >= reach)
    return false;
  if (v + bound < reach)
    return true;
  return field.exact().anyWithin(p, reach);
}

/// The first layer: particles closer than the clearance plus one spacing to
/// the surface, to an obstacle or (invert) to the box's walls.
std::vector<char> firstLayer(const std::vector<Vec3>& prepared, const SignedDistanceField& field,
                             const VolumeDomain& domain, double spacing) {
  const VolumeDomainOptions& o = domain.options();
  const double reach = domain.clearance() + spacing;
  const Box3& walls = domain.wallBox();
  std::vector<char> layer(prepared.size());
  parallelFor(
      0, prepared.size(),
      [&](std::size_t i0, std::size_t i1) {
        for (std::size_t i = i0; i < i1; ++i) {
          const Vec3& p = prepared[i];
          bool near = o.invert && std::min((p - walls.min()).minCoeff(), (walls.max() - p).minCoeff()) < spacing;
          near = near || surfaceWithin(field, p, reach);
          for (std::size_t k = 0; k < o.obstacles.size() && !near; ++k)
            near = surfaceWithin(*o.obstacles[k], p, reach);
          layer[i] = near;
        }
      },
      256);
  return layer;
}

} // namespace

ParticleVolumes latticeVolumes(std::size_t count, double volumePerPoint, const AxisAlignedMap& toPrepared,
                               OutputFrame frame) {
  checkLength(volumePerPoint, "the lattice's volume per point");
  ParticleVolumes out;
  out.method = "Lattice";
  const double v = volumePerPoint * volumeUnit(toPrepared, frame);
  out.volume.assign(count, v);
  out.sum = static_cast<double>(count) * v;
  return out;
}

ParticleVolumes blueNoiseVolumes(const std::vector<Vec3>& positions, const SignedDistanceField& field,
                                 const VolumeDomainOptions& domainOptions, const AxisAlignedMap& toPrepared,
                                 OutputFrame frame, int threads) {
  const auto t0 = Clock::now();
  const VolumeDomain domain(field, domainOptions);
  double target = domain.volume();
  for (const auto& obstacle : domainOptions.obstacles)
    target -= obstacle->exact().mesh().enclosedVolume();
  ParticleVolumes out;
  out.method = "SphNumberDensity";
  out.kernel = "CubicSplineM4";
  out.smoothingLength = 2.0 * domainOptions.radius;
  out.support = 2.0 * out.smoothingLength;
  const double unit = volumeUnit(toPrepared, frame);
  out.target = target * unit;
  if (positions.empty())
    return out;
  if (!(target > 0.0) || !std::isfinite(target))
    throw InvalidInput("the sampled volume (" + std::to_string(target) +
                       ", the domain's less the obstacles') must be positive to share it among the particles");
  std::vector<char> layer;
  withThreads(threads, [&] {
    const std::vector<Vec3> prepared = preparedPositions(positions, toPrepared, frame);
    out.volume = inverseKernelSums(prepared, out.smoothingLength);
    layer = firstLayer(prepared, field, domain, out.smoothingLength);
  });
  double inLayer = 0.0;
  for (std::size_t i = 0; i < layer.size(); ++i)
    if (layer[i]) {
      inLayer += out.volume[i];
      ++out.boundaryParticles;
    }
  out.rawSum = sumOf(out.volume);
  // The first layer takes what the interior's volumes leave of the target.
  const double factor = inLayer > 0.0 ? 1.0 + (target - out.rawSum) / inLayer : 0.0;
  if (factor > 0.0) {
    out.scale = factor;
    for (std::size_t i = 0; i < layer.size(); ++i)
      out.volume[i] *= (layer[i] ? factor : 1.0) * unit;
  } else {
    out.boundaryParticles = 0;
    out.scale = target / out.rawSum;
    for (double& v : out.volume)
      v *= out.scale * unit;
  }
  out.rawSum *= unit;
  out.sum = sumOf(out.volume);
  out.seconds = secondsSince(t0);
  return out;
}

ParticleVolumes boundaryVolumes(const std::vector<Vec3>& positions, double spacing, const AxisAlignedMap& toPrepared,
                                OutputFrame frame, int threads) {
  const auto t0 = Clock::now();
  checkLength(spacing, "the surface spacing");
  ParticleVolumes out;
  out.method = "AkinciBoundary";
  out.kernel = "CubicSplineM4";
  out.smoothingLength = spacing;
  out.support = 2.0 * spacing;
  withThreads(threads, [&] {
    out.volume = inverseKernelSums(preparedPositions(positions, toPrepared, frame), out.smoothingLength);
  });
  const double unit = volumeUnit(toPrepared, frame);
  for (double& v : out.volume)
    v *= unit;
  out.sum = sumOf(out.volume);
  out.seconds = secondsSince(t0);
  return out;
}

std::vector<double> particleMasses(const std::vector<double>& volume, double restDensity) {
  if (!(restDensity > 0.0) || !std::isfinite(restDensity))
    throw InvalidInput("the rest density must be finite and positive, got " + std::to_string(restDensity));
  std::vector<double> mass(volume.size());
  for (std::size_t i = 0; i < volume.size(); ++i)
    mass[i] = restDensity * volume[i];
  return mass;
}

} // namespace leaven

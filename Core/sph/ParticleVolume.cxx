#include "sph/ParticleVolume.h"

#include "sph/SphDensity.h"
#include "support/Errors.h"
#include "support/Parallel.h"
#include "support/PieceExchange.h"

#include <chrono>
#include <cmath>
#include <cstring>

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

/// 1 / sum_j W_ij with the cubic spline of smoothing length h, in the prepared
/// frame; with \p layout, the bins are laid out for \p layoutCount points in it.
std::vector<double> inverseKernelSums(const std::vector<Vec3>& prepared, double h, const Box3* layout = nullptr,
                                      std::size_t layoutCount = 0) {
  const CubicSplineKernel w(h);
  const NeighbourBins bins =
      layout ? NeighbourBins(prepared, w.support(), *layout, layoutCount) : NeighbourBins(prepared, w.support());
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

namespace {
/// One step of \p exchange with \p peers, sending doubles; returns what each sent.
std::vector<std::vector<double>> exchangeValues(PieceExchange& exchange, const std::vector<int>& peers,
                                                const std::vector<double>& values) {
  std::vector<char> bytes(values.size() * sizeof(double));
  if (!values.empty())
    std::memcpy(bytes.data(), values.data(), bytes.size());
  std::vector<std::vector<char>> incoming;
  if (exchange.exchange(peers, std::vector<std::vector<char>>(peers.size(), bytes), incoming, 0) &
      PieceExchange::kFailed)
    throw PieceFailed();
  std::vector<std::vector<double>> out(incoming.size());
  for (std::size_t i = 0; i < incoming.size(); ++i) {
    out[i].resize(incoming[i].size() / sizeof(double));
    if (!out[i].empty())
      std::memcpy(out[i].data(), incoming[i].data(), out[i].size() * sizeof(double));
  }
  return out;
}
} // namespace

ParticleVolumes blueNoiseVolumesOfPiece(const std::vector<Vec3>& positions, std::size_t first, std::size_t count,
                                        const SignedDistanceField& field, const VolumeDomainOptions& domainOptions,
                                        const AxisAlignedMap& toPrepared, OutputFrame frame, int piece, int pieces,
                                        PieceExchange* exchange, int threads) {
  const auto t0 = Clock::now();
  if (first > positions.size() || count > positions.size() - first)
    throw InvalidInput("blueNoiseVolumesOfPiece: the piece's range lies outside the positions");
  if (exchange && (pieces < 1 || piece < 0 || piece >= pieces))
    throw InvalidInput("blueNoiseVolumesOfPiece: piece " + std::to_string(piece) + " of " + std::to_string(pieces));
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
  std::vector<int> others;
  for (int q = 0; exchange && q < pieces; ++q)
    if (q != piece)
      others.push_back(q);

  std::vector<Vec3> prepared;
  withThreads(threads, [&] { prepared = preparedPositions(positions, toPrepared, frame); });
  // The whole set's layout and count: the pieces' own, from every piece.
  Box3 layout;
  std::size_t total = 0;
  if (exchange) {
    const std::vector<Vec3> mine(prepared.begin() + static_cast<std::ptrdiff_t>(first),
                                 prepared.begin() + static_cast<std::ptrdiff_t>(first + count));
    Box3 own;
    for (const Vec3& p : mine)
      own.extend(p);
    layout = own;
    total = count;
    const std::vector<std::vector<double>> theirs =
        exchangeValues(*exchange, others,
                       count ? std::vector<double>{own.min().x(), own.min().y(), own.min().z(), own.max().x(),
                                                   own.max().y(), own.max().z(), static_cast<double>(count)}
                             : std::vector<double>{});
    for (const std::vector<double>& v : theirs)
      if (v.size() == 7) {
        layout.extend(Vec3(v[0], v[1], v[2]));
        layout.extend(Vec3(v[3], v[4], v[5]));
        total += static_cast<std::size_t>(v[6]);
      }
  } else {
    layout = NeighbourBins::layoutOf(prepared);
    total = prepared.size();
  }
  if (total == 0)
    return out;
  if (!(target > 0.0) || !std::isfinite(target))
    throw InvalidInput("the sampled volume (" + std::to_string(target) +
                       ", the domain's less the obstacles') must be positive to share it among the particles");
  std::vector<char> layer;
  withThreads(threads, [&] {
    const std::vector<double> all = inverseKernelSums(prepared, out.smoothingLength, &layout, total);
    // Without an exchange this process has every particle: it sums them all.
    const std::size_t from = exchange ? first : 0, to = exchange ? first + count : prepared.size();
    out.volume.assign(all.begin() + static_cast<std::ptrdiff_t>(from), all.begin() + static_cast<std::ptrdiff_t>(to));
    if (from == 0 && to == prepared.size())
      layer = firstLayer(prepared, field, domain, out.smoothingLength);
    else
      layer = firstLayer(std::vector<Vec3>(prepared.begin() + static_cast<std::ptrdiff_t>(from),
                                           prepared.begin() + static_cast<std::ptrdiff_t>(to)),
                         field, domain, out.smoothingLength);
  });
  // The sums, folded in the whole set's order: piece p continues piece p - 1's.
  double sums[3] = {0.0, 0.0, 0.0}; // inLayer, rawSum, particles in the layer
  const auto fold = [&] {
    for (std::size_t i = 0; i < layer.size(); ++i)
      if (layer[i]) {
        sums[0] += out.volume[i];
        sums[2] += 1.0;
      }
    for (const double v : out.volume)
      sums[1] += v;
  };
  if (!exchange) {
    fold();
  } else {
    if (piece == 0)
      fold();
    for (int k = 0; k + 1 < pieces; ++k) {
      const std::vector<int> peers = piece == k       ? std::vector<int>{k + 1}
                                     : piece == k + 1 ? std::vector<int>{k}
                                                      : std::vector<int>{};
      const std::vector<std::vector<double>> got =
          exchangeValues(*exchange, peers, piece == k ? std::vector<double>(sums, sums + 3) : std::vector<double>{});
      if (piece == k + 1) {
        if (got.size() != 1 || got[0].size() != 3)
          throw Error("the distributed volumes received no running sums");
        std::copy(got[0].begin(), got[0].end(), sums);
        fold();
      }
    }
    // The last piece's totals to every piece.
    const int last = pieces - 1;
    const std::vector<std::vector<double>> got =
        exchangeValues(*exchange, piece == last ? others : std::vector<int>{last},
                       piece == last ? std::vector<double>(sums, sums + 3) : std::vector<double>{});
    if (piece != last) {
      if (got.size() != 1 || got[0].size() != 3)
        throw Error("the distributed volumes received no totals");
      std::copy(got[0].begin(), got[0].end(), sums);
    }
  }
  const double inLayer = sums[0];
  out.rawSum = sums[1];
  out.boundaryParticles = static_cast<std::size_t>(sums[2]);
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
  if (!exchange) {
    // This process's slab of the whole set.
    out.volume.erase(out.volume.begin() + static_cast<std::ptrdiff_t>(first + count), out.volume.end());
    out.volume.erase(out.volume.begin(), out.volume.begin() + static_cast<std::ptrdiff_t>(first));
  }
  out.rawSum *= unit;
  out.sum = sumOf(out.volume);
  out.seconds = secondsSince(t0);
  return out;
}

ParticleVolumes blueNoiseVolumes(const std::vector<Vec3>& positions, const SignedDistanceField& field,
                                 const VolumeDomainOptions& domainOptions, const AxisAlignedMap& toPrepared,
                                 OutputFrame frame, int threads) {
  return blueNoiseVolumesOfPiece(positions, 0, positions.size(), field, domainOptions, toPrepared, frame, 0, 1, nullptr,
                                 threads);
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

Box3 preparedLayout(const std::vector<Vec3>& positions, const AxisAlignedMap& toPrepared, OutputFrame frame) {
  if (positions.empty())
    return Box3(); // empty: the union with the other pieces' is theirs
  return NeighbourBins::layoutOf(preparedPositions(positions, toPrepared, frame));
}

ParticleVolumes boundaryVolumesOfPiece(const std::vector<Vec3>& positions, std::size_t first, std::size_t count,
                                       const Box3& layout, std::size_t total, double spacing,
                                       const AxisAlignedMap& toPrepared, OutputFrame frame, int threads) {
  const auto t0 = Clock::now();
  checkLength(spacing, "the surface spacing");
  if (first > positions.size() || count > positions.size() - first)
    throw InvalidInput("boundaryVolumesOfPiece: the piece's range lies outside the positions");
  ParticleVolumes out;
  out.method = "AkinciBoundary";
  out.kernel = "CubicSplineM4";
  out.smoothingLength = spacing;
  out.support = 2.0 * spacing;
  withThreads(threads, [&] {
    const std::vector<double> all =
        inverseKernelSums(preparedPositions(positions, toPrepared, frame), out.smoothingLength, &layout, total);
    out.volume.assign(all.begin() + static_cast<std::ptrdiff_t>(first),
                      all.begin() + static_cast<std::ptrdiff_t>(first + count));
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

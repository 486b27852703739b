#include "sph/SphRelaxation.h"

#include "support/Parallel.h"
#include "support/RadixSort.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace leaven {

namespace {

/// Whether \p p lies at least \p depth below \p field's surface on the domain's
/// side (known: the particles are in the domain): the field's value where its
/// error bound decides, else whether a triangle comes closer (exact).
bool deepBelow(const SignedDistanceField& field, const Vec3& p, double side, double depth) {
  double bound = 0.0;
  const double v = side * field.valueAndBound(p, bound);
  if (v - bound >= depth)
    return true;
  if (v + bound < depth)
    return false;
  return !field.exact().anyWithin(p, depth); // a bounded search, stopped at the first triangle
}

/// Whether \p p lies at least \p depth inside the sampled region (from the
/// mesh's surface, the obstacles' and, inverted, the padded box's walls).
bool deepInDomain(const VolumeDomain& domain, const Vec3& p, double depth) {
  const VolumeDomainOptions& o = domain.options();
  if (o.invert) {
    const Box3& walls = domain.samplingBox();
    if ((p - walls.min()).minCoeff() < depth || (walls.max() - p).minCoeff() < depth)
      return false;
  }
  if (!deepBelow(domain.field(), p, o.invert ? 1.0 : -1.0, depth))
    return false;
  for (std::size_t k = 0; k < o.obstacles.size(); ++k)
    if (!deepBelow(*o.obstacles[k], p, 1.0, depth))
      return false;
  return true;
}

/// Morton code of the cell of side \p cell holding \p p, counted from \p origin.
std::uint64_t mortonKey(const Vec3& p, const Vec3& origin, double cell) {
  std::uint64_t key = 0;
  for (int a = 0; a < 3; ++a) {
    const double t = std::clamp(std::floor((p[a] - origin[a]) / cell), 0.0, double((1 << 21) - 1));
    std::uint64_t v = static_cast<std::uint64_t>(t);
    // Spread 21 bits three apart.
    v = (v | v << 32) & 0x1f00000000ffffull;
    v = (v | v << 16) & 0x1f0000ff0000ffull;
    v = (v | v << 8) & 0x100f00f00f00f00full;
    v = (v | v << 4) & 0x10c30c30c30c30c3ull;
    v = (v | v << 2) & 0x1249249249249249ull;
    key |= v << a;
  }
  return key;
}

/// The pairs closer than a reach, per particle, in the order of NeighbourBins.
/// Built in blocks of particles, each into its own list, then joined: one
/// pass over the bins, and the same lists on any number of threads.
struct PairList {
  std::vector<std::size_t> first; ///< pairs of particle i: [first[i], first[i + 1])
  std::vector<std::uint32_t> other;
  /// The first near[i] pairs of particle i are the ones closer than the near reach.
  std::vector<std::uint32_t> near;

  void build(const std::vector<Vec3>& x, double reach, double nearReach, const Progress& progress) {
    const NeighbourBins bins(x, reach);
    const double reach2 = reach * reach, near2 = nearReach * nearReach;
    near.assign(x.size(), 0);
    constexpr std::size_t kBlock = 4096;
    const std::size_t blocks = (x.size() + kBlock - 1) / kBlock;
    std::vector<std::vector<std::uint32_t>> perBlock(blocks);
    first.assign(x.size() + 1, 0);
    progress.report(0.1);
    // Seconds on a million particles: report (and answer an abort) between chunks.
    parallelForWithProgress(
        blocks,
        [&](std::size_t b0, std::size_t b1) {
          for (std::size_t b = b0; b < b1; ++b) {
            std::vector<std::uint32_t>& list = perBlock[b];
            for (std::size_t i = b * kBlock; i < std::min(x.size(), (b + 1) * kBlock); ++i) {
              const std::size_t before = list.size();
              bins.forNeighbours(x[i], [&](std::uint32_t j) {
                const double d2 = (x[i] - x[j]).squaredNorm();
                if (j != i && d2 < reach2) {
                  list.push_back(j);
                  if (d2 < near2) { // near pairs first, in their order
                    std::swap(list[before + near[i]], list.back());
                    ++near[i];
                  }
                }
              });
              first[i + 1] = list.size() - before;
            }
          }
        },
        progress.sub(0.1, 0.9), 1);
    for (std::size_t i = 0; i < x.size(); ++i)
      first[i + 1] += first[i];
    other.resize(first.back());
    parallelFor(
        0, blocks,
        [&](std::size_t b0, std::size_t b1) {
          for (std::size_t b = b0; b < b1; ++b) {
            std::copy(perBlock[b].begin(), perBlock[b].end(),
                      other.begin() + static_cast<std::ptrdiff_t>(first[b * kBlock]));
            std::vector<std::uint32_t>().swap(perBlock[b]);
          }
        },
        1);
  }
};

} // namespace

std::vector<char> interiorParticles(const std::vector<Vec3>& x, const VolumeDomain& domain, double depth,
                                    const Progress& progress) {
  std::vector<char> interior(x.size());
  parallelForWithProgress(
      x.size(),
      [&](std::size_t i0, std::size_t i1) {
        for (std::size_t i = i0; i < i1; ++i)
          interior[i] = deepInDomain(domain, x[i], depth);
      },
      progress, 256);
  return interior;
}

SphRelaxationStats relaxSphDensity(std::vector<Vec3>& positions, const VolumeDomain& domain, const SphMeasure& measure,
                                   const SphRelaxationOptions& options, const Progress& progress) {
  SphRelaxationStats stats;
  const std::size_t n = positions.size();
  if (n == 0 || options.iterations <= 0)
    return stats;
  const double r = domain.options().radius;
  const CubicSplineKernel w = measure.kernel();
  const double mass = measure.mass(), depth = measure.interiorDepth();
  const double inverseH = 1.0 / w.h, slopeScale = 0.75 * w.sigma / w.h; // W'(q >= 1) = -slopeScale (2 - q)^2
  const double skin = options.skin * r, halfSkin = 0.5 * skin;
  const double cap = options.maximumStep * r;
  const double minimum2 = 4.0 * r * r;
  const double support2 = w.support() * w.support();

  // The particles in Morton order of cells of the support's side: neighbours
  // lie close in memory. Written back in their own order at the end.
  BufferVector<std::uint32_t> order;
  {
    Box3 box;
    for (const Vec3& p : positions)
      box.extend(p);
    std::vector<std::uint64_t> keys(n);
    parallelFor(
        0, n,
        [&](std::size_t i0, std::size_t i1) {
          for (std::size_t i = i0; i < i1; ++i)
            keys[i] = mortonKey(positions[i], box.min(), w.support());
        },
        65536);
    order = radixSortedOrder(std::move(keys));
  }
  std::vector<Vec3> x(n);
  for (std::size_t i = 0; i < n; ++i)
    x[i] = positions[order[i]];

  // Interior flags, and how far each particle may travel from its start:
  // half the skin when the ball of the clearance plus half the skin around
  // it lies in the sampled region (decided exactly), so the domain needs no
  // query while relaxing; else nothing (the first layer stays, as the wall).
  std::vector<char> interior(n);
  std::vector<double> room(n);
  const std::vector<Vec3> start = x;
  const double reach = domain.clearance() + halfSkin;
  // Shares of the progress: the depths below, the pair list, then the iterations.
  constexpr double kDepthsShare = 0.2, kPairsShare = 0.1;
  // Seconds on a million particles (a bounded triangle search each): report between chunks.
  parallelForWithProgress(
      n,
      [&](std::size_t i0, std::size_t i1) {
        for (std::size_t i = i0; i < i1; ++i) {
          interior[i] = deepInDomain(domain, x[i], depth);
          room[i] = interior[i] || deepInDomain(domain, x[i], reach) ? halfSkin * (1.0 - 1e-9) : 0.0;
        }
      },
      progress.sub(0.0, kDepthsShare), 256);
  for (char c : interior)
    stats.interior += c != 0;

  // The pairs within the support plus the skin, listed once: no particle
  // travels farther than half the skin (its room is capped there).
  PairList pairs;
  pairs.build(x, w.support() + skin, 2.0 * r + skin, progress.sub(kDepthsShare, kDepthsShare + kPairsShare));
  std::vector<float> factor(pairs.other.size()); // per pair: W'(|d|) / |d| / -slopeScale
  std::vector<double> rho(n), lambda(n);
  std::vector<Vec3> proposed(n);
  std::vector<char> undo(n), conflict(n); // undo: undone in the last round
  for (int it = 0; it < options.iterations; ++it) {
    // Densities and sum_k |grad_k C_i|^2 (times rho_bar^2 / m^2: rho_bar is not
    // known yet); each pair's W' / |d| is kept for the moves. Pairs are at least
    // h = 2r apart (q >= 1): the spline's outer piece, without branches.
    parallelFor(
        0, n,
        [&](std::size_t i0, std::size_t i1) {
          for (std::size_t i = i0; i < i1; ++i) {
            double sum = 0.0, squares = 0.0;
            Vec3 gradient = Vec3::Zero();
            for (std::size_t k = pairs.first[i]; k < pairs.first[i + 1]; ++k) {
              const Vec3 d = x[i] - x[pairs.other[k]];
              const double d2 = d.squaredNorm();
              if (d2 >= support2) { // the skin's pairs: no square root
                factor[k] = 0.0f;
                continue;
              }
              const double len = std::sqrt(d2);
              double value, slope;
              if (len >= w.h) {
                const double t = std::max(0.0, 2.0 - len * inverseH);
                value = t * t * t;   // W = sigma / 4 value
                slope = t * t / len; // W' / |d| = -slopeScale slope
              } else if (len > 0.0) {
                value = 4.0 * w.value(len) / w.sigma;
                slope = -w.derivative(len) / slopeScale / len;
              } else {
                value = 4.0; // W(0)
                slope = 0.0;
              }
              sum += value;
              factor[k] = static_cast<float>(slope);
              gradient += slope * d;
              squares += slope * slope * len * len;
            }
            rho[i] = mass * (w.value(0.0) + 0.25 * w.sigma * sum);
            lambda[i] = slopeScale * slopeScale * (gradient.squaredNorm() + squares);
          }
        },
        256);
    if (it == 0)
      stats.before = densityStatistics(rho, interior);
    double total = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      if (interior[i])
        total += rho[i];
    if (stats.interior == 0)
      break;
    const double mean = total / static_cast<double>(stats.interior);
    // lambda_i = -C_i / sum_k |grad_k C_i|^2, grad_k C_i = (m / rho_bar) grad W.
    const double scale = mass / mean;
    parallelFor(
        0, n,
        [&](std::size_t i0, std::size_t i1) {
          for (std::size_t i = i0; i < i1; ++i) {
            const double g2 = lambda[i] * scale * scale;
            lambda[i] = interior[i] && g2 > 0.0 ? -(rho[i] / mean - 1.0) / g2 : 0.0;
          }
        },
        4096);
    // dx_i = omega (m / rho_bar) sum_j (lambda_i + lambda_j) grad W, capped and
    // kept within the particle's room.
    const double stepScale = -options.relaxationFactor * scale * slopeScale;
    parallelFor(
        0, n,
        [&](std::size_t i0, std::size_t i1) {
          for (std::size_t i = i0; i < i1; ++i) {
            proposed[i] = x[i];
            Vec3 step = Vec3::Zero();
            for (std::size_t k = pairs.first[i]; k < pairs.first[i + 1]; ++k) {
              const std::uint32_t j = pairs.other[k];
              step += ((lambda[i] + lambda[j]) * static_cast<double>(factor[k])) * (x[i] - x[j]);
            }
            step *= stepScale;
            const double length = step.norm();
            if (!(length > 0.0))
              continue;
            if (length > cap)
              step *= cap / length;
            for (double f = 1.0; f >= 0.25; f *= 0.5)
              if ((x[i] + f * step - start[i]).squaredNorm() < room[i] * room[i]) {
                proposed[i] = x[i] + f * step;
                break;
              }
          }
        },
        256);
    // No pair may end closer than 2r (nor closer than it was): the moves that
    // would are undone, again (around the undone ones) until none does; each
    // round undoes at least one move, and no move at all is a valid state. The
    // listed pairs hold every pair within 2r: no particle is farther than half
    // the skin from its listed position.
    std::vector<std::uint32_t> moving, undone;
    for (std::size_t i = 0; i < n; ++i)
      if (proposed[i] != x[i])
        moving.push_back(static_cast<std::uint32_t>(i));
    for (bool first = true; !moving.empty(); first = false) {
      parallelFor(
          0, moving.size(),
          [&](std::size_t m0, std::size_t m1) {
            for (std::size_t m = m0; m < m1; ++m) {
              const std::uint32_t i = moving[m];
              const std::size_t k0 = pairs.first[i], k1 = k0 + pairs.near[i];
              conflict[m] = 0;
              bool again = first; // later rounds: only next to a move just undone
              for (std::size_t k = k0; k < k1 && !again; ++k)
                again = undo[pairs.other[k]] != 0;
              for (std::size_t k = k0; again && k < k1 && !conflict[m]; ++k) {
                const std::uint32_t j = pairs.other[k];
                conflict[m] =
                    (proposed[i] - proposed[j]).squaredNorm() < std::min(minimum2, (x[i] - x[j]).squaredNorm());
              }
            }
          },
          256);
      for (std::uint32_t i : undone)
        undo[i] = 0;
      undone.clear();
      std::size_t kept = 0;
      for (std::size_t m = 0; m < moving.size(); ++m) {
        const std::uint32_t i = moving[m];
        if (conflict[m]) {
          proposed[i] = x[i];
          undo[i] = 1;
          undone.push_back(i);
        } else {
          moving[kept++] = i;
        }
      }
      moving.resize(kept);
      stats.undoneMoves += undone.size();
      if (undone.empty())
        break;
    }
    for (std::uint32_t i : undone)
      undo[i] = 0;
    bool moved = false;
    for (std::size_t i = 0; i < n && !moved; ++i)
      moved = proposed[i] != x[i];
    x.swap(proposed);
    ++stats.iterations;
    progress.report(kDepthsShare + kPairsShare + (1.0 - kDepthsShare - kPairsShare) * (it + 1) / options.iterations);
    if (!moved)
      break;
  }
  for (std::size_t i = 0; i < n; ++i)
    positions[order[i]] = x[i];
  return stats;
}

} // namespace leaven

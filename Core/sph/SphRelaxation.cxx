#include "sph/SphRelaxation.h"

#include "support/Errors.h"
#include "support/Parallel.h"
#include "support/RadixSort.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace leaven {

namespace {

/// For each of \p depths: whether \p p lies at least that deep below \p
/// field's surface on the domain's side (known: the particles are in the
/// domain), and-ed into \p deep. One value of the field; where its error bound
/// leaves a depth undecided, whether a triangle comes closer (exact: a search
/// stopped at the first triangle), deepest first (deep there: deep at the
/// shallower ones too).
template <std::size_t K>
void deepBelow(const SignedDistanceField& field, const Vec3& p, double side, const std::array<double, K>& depths,
               std::array<bool, K>& deep) {
  double bound = 0.0;
  const double v = side * field.valueAndBound(p, bound);
  std::array<bool, K> undecided{};
  for (std::size_t k = 0; k < K; ++k)
    if (deep[k] && v + bound < depths[k])
      deep[k] = false;
    else if (deep[k] && v - bound < depths[k])
      undecided[k] = true;
  std::array<std::size_t, K> byDepth;
  for (std::size_t k = 0; k < K; ++k)
    byDepth[k] = k;
  std::sort(byDepth.begin(), byDepth.end(), [&](std::size_t a, std::size_t b) { return depths[a] > depths[b]; });
  double clear = -1.0; // no triangle within this distance
  for (std::size_t k : byDepth) {
    if (!undecided[k])
      continue;
    if (clear >= depths[k])
      continue; // deep[k] stays true
    if (field.exact().anyWithin(p, depths[k]))
      deep[k] = false;
    else
      clear = depths[k];
  }
}

/// For each of \p depths: whether \p p lies at least that deep inside the
/// sampled region (from the mesh's surface, the obstacles' and, inverted, the
/// padded box's walls).
template <std::size_t K>
std::array<bool, K> deepInDomain(const VolumeDomain& domain, const Vec3& p, const std::array<double, K>& depths) {
  std::array<bool, K> deep;
  deep.fill(true);
  const VolumeDomainOptions& o = domain.options();
  if (o.invert) {
    const Box3& walls = domain.samplingBox();
    const double toWalls = std::min((p - walls.min()).minCoeff(), (walls.max() - p).minCoeff());
    for (std::size_t k = 0; k < K; ++k)
      deep[k] = toWalls >= depths[k];
  }
  const auto any = [&] { return std::find(deep.begin(), deep.end(), true) != deep.end(); };
  if (any())
    deepBelow(domain.field(), p, o.invert ? 1.0 : -1.0, depths, deep);
  for (std::size_t k = 0; k < o.obstacles.size() && any(); ++k)
    deepBelow(*o.obstacles[k], p, 1.0, depths, deep);
  return deep;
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

  /// Rows only for the particles with \p wanted set (the others' stay empty).
  void build(const std::vector<Vec3>& x, const std::vector<char>& wanted, double reach, double nearReach,
             const Progress& progress) {
    const NeighbourBins bins(x, 0.5 * reach); // 5^3 bins of half the reach: 40 % fewer points tested than 3^3
    const int rings = static_cast<int>(std::ceil(reach / bins.cell() - 1e-9));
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
              if (!wanted[i])
                continue; // first[i + 1] is 0 already
              bins.forNeighbours(x[i], rings, [&](std::uint32_t j) {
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
          interior[i] = deepInDomain(domain, x[i], std::array<double, 1>{depth})[0];
      },
      progress, 256);
  return interior;
}

namespace {

/// Appends to \p out the particles within \p reach of those in \p from whose
/// level is 0, and gives them \p level. Neighbours are listed in parallel
/// (per block, in order), then marked in order: the same on any thread count.
void dilate(const std::vector<Vec3>& x, const NeighbourBins& bins, double reach, const std::vector<std::uint32_t>& from,
            std::vector<char>& levels, char level, std::vector<std::uint32_t>& out) {
  constexpr std::size_t kBlock = 1024;
  const std::size_t blocks = (from.size() + kBlock - 1) / kBlock;
  std::vector<std::vector<std::uint32_t>> found(blocks);
  const double reach2 = reach * reach;
  parallelFor(
      0, blocks,
      [&](std::size_t b0, std::size_t b1) {
        for (std::size_t b = b0; b < b1; ++b)
          for (std::size_t m = b * kBlock; m < std::min(from.size(), (b + 1) * kBlock); ++m) {
            const Vec3& p = x[from[m]];
            bins.forNeighbours(p, [&](std::uint32_t j) {
              if (levels[j] == 0 && (x[j] - p).squaredNorm() < reach2)
                found[b].push_back(j);
            });
          }
      },
      1);
  for (const auto& list : found)
    for (std::uint32_t j : list)
      if (levels[j] == 0) {
        levels[j] = level;
        out.push_back(j);
      }
}

} // namespace

SphRelaxationStats relaxSphDensity(std::vector<Vec3>& positions, const VolumeDomain& domain, const SphMeasure& measure,
                                   const SphRelaxationOptions& options, const Progress& progress,
                                   const std::vector<char>& movable) {
  SphRelaxationStats stats;
  if (positions.empty() || options.iterations <= 0)
    return stats;
  const double r = domain.options().radius;
  const CubicSplineKernel w = measure.kernel();
  const double mass = measure.mass(), depth = measure.interiorDepth();
  const double inverseH = 1.0 / w.h, slopeScale = 0.75 * w.sigma / w.h; // W'(q >= 1) = -slopeScale (2 - q)^2
  const double skin = options.skin * r, halfSkin = 0.5 * skin;
  const double cap = options.maximumStep * r;
  const double minimum2 = 4.0 * r * r;
  const double listReach = w.support() + skin;

  // The particles relaxed: all, or (with a mask) the movable ones, those
  // within the list's reach of them (their densities change: constrained),
  // and those within that reach of the constrained (their neighbours, fixed).
  // levels: 3 movable, 2 constrained, 1 neighbour, 0 left out.
  std::vector<char> levels;
  std::vector<std::uint32_t> subset;
  if (!movable.empty()) {
    if (movable.size() != positions.size())
      throw InvalidInput("relaxSphDensity: the movable mask must have one entry per particle");
    levels.assign(positions.size(), 0);
    std::vector<std::uint32_t> moving, constrained, neighbours;
    for (std::size_t i = 0; i < positions.size(); ++i)
      if (movable[i]) {
        levels[i] = 3;
        moving.push_back(static_cast<std::uint32_t>(i));
      }
    if (moving.empty())
      return stats;
    const NeighbourBins bins(positions, listReach);
    dilate(positions, bins, listReach, moving, levels, 2, constrained);
    dilate(positions, bins, listReach, constrained, levels, 1, neighbours);
    subset.reserve(moving.size() + constrained.size() + neighbours.size());
    for (std::size_t i = 0; i < positions.size(); ++i)
      if (levels[i])
        subset.push_back(static_cast<std::uint32_t>(i));
  }
  const bool all = movable.empty();
  const std::size_t n = all ? positions.size() : subset.size();
  const auto original = [&](std::size_t i) -> std::size_t { return all ? i : subset[i]; };

  // The particles in Morton order of cells of the support's side: neighbours
  // lie close in memory. Written back in their own order at the end.
  BufferVector<std::uint32_t> order;
  {
    Box3 box;
    for (std::size_t i = 0; i < n; ++i)
      box.extend(positions[original(i)]);
    std::vector<std::uint64_t> keys(n);
    parallelFor(
        0, n,
        [&](std::size_t i0, std::size_t i1) {
          for (std::size_t i = i0; i < i1; ++i)
            keys[i] = mortonKey(positions[original(i)], box.min(), w.support());
        },
        65536);
    order = radixSortedOrder(std::move(keys));
  }
  std::vector<Vec3> x(n);
  std::vector<char> level(n, 3);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = positions[original(order[i])];
    if (!all)
      level[i] = levels[original(order[i])];
  }

  // Which particles carry a density constraint, and how far each may travel
  // from its start: half the skin when the ball of the clearance plus half
  // the skin around it lies in the sampled region (decided exactly), so the
  // domain needs no query while relaxing; else nothing (the first layer
  // stays, as the wall). The constrained particles are those that may end
  // deeper than the interior depth (deeper than it less half the skin at the
  // start), so every particle the statistics count afterwards was relaxed;
  // the statistics before are over those deeper than the depth itself.
  std::vector<char> constrained(n), measured(n);
  std::vector<double> room(n, 0.0);
  const std::vector<Vec3> start = x;
  const double reach = domain.clearance() + halfSkin;
  // Shares of the progress: the depths below, the pair list, then the iterations.
  constexpr double kDepthsShare = 0.2, kPairsShare = 0.1;
  // Seconds on a million particles (a bounded triangle search each): report between chunks.
  parallelForWithProgress(
      n,
      [&](std::size_t i0, std::size_t i1) {
        for (std::size_t i = i0; i < i1; ++i) {
          if (level[i] < 2)
            continue;
          const auto deep = deepInDomain(domain, x[i], std::array<double, 3>{depth, depth - halfSkin, reach});
          measured[i] = deep[0];
          constrained[i] = deep[0] || deep[1];
          if (level[i] == 3)
            room[i] = deep[2] ? halfSkin * (1.0 - 1e-9) : 0.0;
        }
      },
      progress.sub(0.0, kDepthsShare), 256);
  std::size_t constraints = 0;
  for (std::size_t i = 0; i < n; ++i) {
    stats.interior += measured[i] != 0;
    constraints += constrained[i] != 0;
  }
  if (constraints == 0)
    return stats;

  // The pairs within the support plus the skin, listed once: no particle
  // travels farther than half the skin (its room is capped there).
  PairList pairs;
  std::vector<char> rows(n);
  for (std::size_t i = 0; i < n; ++i)
    rows[i] = level[i] >= 2;
  pairs.build(x, rows, listReach, 2.0 * r + skin, progress.sub(kDepthsShare, kDepthsShare + kPairsShare));
  std::vector<float> factor(pairs.other.size()); // per pair: W'(|d|) / |d| / -slopeScale
  std::vector<double> rho(n), lambda(n);
  std::vector<Vec3> proposed(n);
  std::vector<char> yield(n);
  std::vector<std::uint32_t> check, changedList;
  std::vector<std::vector<std::uint32_t>> blockYields;
  // The sums below read single-precision copies of the positions (relative
  // to the subset's centre): half the memory traffic, and no branch per pair.
  // Spacing, room and moves stay in double precision.
  Vec3 centre = Vec3::Zero();
  {
    Box3 box;
    for (const Vec3& p : x)
      box.extend(p);
    centre = box.center();
  }
  std::vector<float> fx(n), fy(n), fz(n), flambda(n);
  const auto copyPositions = [&] {
    parallelFor(
        0, n,
        [&](std::size_t i0, std::size_t i1) {
          for (std::size_t i = i0; i < i1; ++i) {
            fx[i] = static_cast<float>(x[i].x() - centre.x());
            fy[i] = static_cast<float>(x[i].y() - centre.y());
            fz[i] = static_cast<float>(x[i].z() - centre.z());
          }
        },
        4096);
  };
  copyPositions();
  const float inverseHf = static_cast<float>(inverseH), hf = static_cast<float>(w.h);
  std::vector<Vec3> previous(n, Vec3::Zero()); // the moves of the last iteration (0 where undone)
  for (int it = 0; it < options.iterations; ++it) {
    // Densities and sum_k |grad_k C_i|^2 (times rho_bar^2 / m^2: rho_bar is not
    // known yet) of the constrained particles; each pair's W' / |d| is kept
    // for the moves (of the rows of particles that may move). Pairs are at
    // least h = 2r apart (q >= 1): the spline's outer piece, W = sigma / 4 t^3
    // and W' / |d| = -slopeScale t^2 / |d| with t = max(0, 2 - q), which is 0
    // on the skin's pairs. A row with a pair nearer than h (only an input
    // closer than 2r has one) is summed again exactly, in double precision.
    parallelFor(
        0, n,
        [&](std::size_t i0, std::size_t i1) {
          for (std::size_t i = i0; i < i1; ++i) {
            if (!constrained[i] && room[i] == 0.0)
              continue;
            const std::size_t k0 = pairs.first[i], k1 = pairs.first[i + 1];
            const float xi = fx[i], yi = fy[i], zi = fz[i];
            float sum = 0.0f, squares = 0.0f, gx = 0.0f, gy = 0.0f, gz = 0.0f;
            bool inner = false;
            for (std::size_t k = k0; k < k1; ++k) {
              const std::uint32_t j = pairs.other[k];
              const float dx = xi - fx[j], dy = yi - fy[j], dz = zi - fz[j];
              const float len = std::sqrt(dx * dx + dy * dy + dz * dz);
              const float t = std::max(0.0f, 2.0f - len * inverseHf);
              const float t2 = t * t, slope = t2 / len;
              inner |= len < hf;
              sum += t2 * t;
              squares += t2 * t2; // (slope |d|)^2
              factor[k] = slope;
              gx += slope * dx;
              gy += slope * dy;
              gz += slope * dz;
            }
            double total = sum, squareSum = squares;
            Vec3 gradient(gx, gy, gz);
            if (inner) {
              total = squareSum = 0.0;
              gradient.setZero();
              for (std::size_t k = k0; k < k1; ++k) {
                const Vec3 d = x[i] - x[pairs.other[k]];
                const double len = d.norm();
                double value = 0.0, slope = 0.0;
                if (len >= w.h) {
                  const double t = std::max(0.0, 2.0 - len * inverseH);
                  value = t * t * t;
                  slope = t * t / len;
                } else if (len > 0.0) {
                  value = 4.0 * w.value(len) / w.sigma;
                  slope = -w.derivative(len) / slopeScale / len;
                } else {
                  value = 4.0; // W(0)
                }
                total += value;
                factor[k] = static_cast<float>(slope);
                gradient += slope * d;
                squareSum += slope * slope * len * len;
              }
            }
            rho[i] = mass * (w.value(0.0) + 0.25 * w.sigma * total);
            lambda[i] = slopeScale * slopeScale * (gradient.squaredNorm() + squareSum);
          }
        },
        256);
    double total = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      if (constrained[i])
        total += rho[i];
    if (it == 0)
      stats.before = densityStatistics(rho, measured);
    const double mean = total / static_cast<double>(constraints);
    stats.mean = mean;
    // lambda_i = -C_i / sum_k |grad_k C_i|^2, grad_k C_i = (m / rho_bar) grad W.
    const double scale = mass / mean;
    parallelFor(
        0, n,
        [&](std::size_t i0, std::size_t i1) {
          for (std::size_t i = i0; i < i1; ++i) {
            const double g2 = lambda[i] * scale * scale;
            lambda[i] = constrained[i] && g2 > 0.0 ? -(rho[i] / mean - 1.0) / g2 : 0.0;
            flambda[i] = static_cast<float>(lambda[i]);
          }
        },
        4096);
    // dx_i = omega (m / rho_bar) sum_j (lambda_i + lambda_j) grad W, capped and
    // kept within the particle's room (halved twice, else dropped).
    const double stepScale = -options.relaxationFactor * scale * slopeScale;
    parallelFor(
        0, n,
        [&](std::size_t i0, std::size_t i1) {
          for (std::size_t i = i0; i < i1; ++i) {
            proposed[i] = x[i];
            if (room[i] == 0.0)
              continue;
            const float xi = fx[i], yi = fy[i], zi = fz[i], li = flambda[i];
            float sx = 0.0f, sy = 0.0f, sz = 0.0f;
            for (std::size_t k = pairs.first[i]; k < pairs.first[i + 1]; ++k) {
              const std::uint32_t j = pairs.other[k];
              const float f = (li + flambda[j]) * factor[k];
              sx += f * (xi - fx[j]);
              sy += f * (yi - fy[j]);
              sz += f * (zi - fz[j]);
            }
            Vec3 step(sx, sy, sz);
            step *= stepScale;
            step += options.momentum * previous[i]; // heavy ball: a share of the last iteration's move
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
    // No pair may end closer than 2r (nor closer than it was). Of a pair that
    // would, the particle that moves farther (the higher index on a tie)
    // yields: its move is undone. Again, next to the moves just undone, until
    // none yields: each round undoes at least one move (a pair of which one
    // stays is never in conflict), and no move at all is a valid state. The
    // listed near pairs hold every pair within 2r: no particle is farther
    // than half the skin from its listed position.
    check.clear();
    for (std::size_t i = 0; i < n; ++i)
      if (proposed[i] != x[i])
        check.push_back(static_cast<std::uint32_t>(i));
    // First round: every moving particle against its near pairs.
    parallelFor(
        0, check.size(),
        [&](std::size_t m0, std::size_t m1) {
          for (std::size_t m = m0; m < m1; ++m) {
            const std::uint32_t i = check[m];
            const std::size_t k0 = pairs.first[i], k1 = k0 + pairs.near[i];
            const double di = (proposed[i] - x[i]).squaredNorm();
            char yields = 0;
            for (std::size_t k = k0; k < k1 && !yields; ++k) {
              const std::uint32_t j = pairs.other[k];
              if ((proposed[i] - proposed[j]).squaredNorm() < std::min(minimum2, (x[i] - x[j]).squaredNorm())) {
                const double dj = (proposed[j] - x[j]).squaredNorm();
                yields = di > dj || (di == dj && i > j);
              }
            }
            yield[i] = yields;
          }
        },
        256);
    changedList.clear();
    for (std::uint32_t i : check)
      if (yield[i]) {
        yield[i] = 0;
        changedList.push_back(i);
      }
    // Later rounds: a pair in conflict now holds a particle just sent back
    // (the others' pairs are as they were: clear, or with a yielder that has
    // yielded), and of such a pair the one still moving yields. So only the
    // near pairs of the particles just sent back are checked.
    constexpr std::size_t kBlock = 256;
    while (!changedList.empty()) {
      for (std::uint32_t i : changedList)
        proposed[i] = x[i];
      stats.undoneMoves += changedList.size();
      const std::size_t blocks = (changedList.size() + kBlock - 1) / kBlock;
      blockYields.resize(blocks);
      parallelFor(
          0, blocks,
          [&](std::size_t b0, std::size_t b1) {
            for (std::size_t b = b0; b < b1; ++b) {
              blockYields[b].clear();
              for (std::size_t m = b * kBlock; m < std::min(changedList.size(), (b + 1) * kBlock); ++m) {
                const std::uint32_t i = changedList[m];
                for (std::size_t k = pairs.first[i]; k < pairs.first[i] + pairs.near[i]; ++k) {
                  const std::uint32_t j = pairs.other[k];
                  if (proposed[j] != x[j] &&
                      (proposed[j] - x[i]).squaredNorm() < std::min(minimum2, (x[j] - x[i]).squaredNorm()))
                    blockYields[b].push_back(j);
                }
              }
            }
          },
          1);
      changedList.clear();
      for (std::size_t b = 0; b < blocks; ++b)
        for (std::uint32_t j : blockYields[b])
          if (!yield[j]) {
            yield[j] = 1;
            changedList.push_back(j);
          }
      for (std::uint32_t j : changedList)
        yield[j] = 0;
    }
    bool moved = false;
    for (std::size_t i = 0; i < n && !moved; ++i)
      moved = proposed[i] != x[i];
    for (std::size_t i = 0; i < n; ++i)
      previous[i] = proposed[i] - x[i];
    x.swap(proposed);
    copyPositions();
    ++stats.iterations;
    progress.report(kDepthsShare + kPairsShare + (1.0 - kDepthsShare - kPairsShare) * (it + 1) / options.iterations);
    if (!moved)
      break;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t o = original(order[i]);
    if (positions[o] != x[i]) {
      positions[o] = x[i];
      ++stats.moved;
    }
  }
  return stats;
}

} // namespace leaven

#include "sampling/VolumeBlueNoiseSampler.h"

#include "sampling/BallCover.h"
#include "sampling/LatticeSlabs.h"
#include "sampling/PieceLink.h"
#include "sampling/PoissonGrid.h"
#include "sph/SphDensity.h"
#include "sph/SphRelaxation.h"
#include "support/Errors.h"
#include "support/Memory.h"
#include "support/Parallel.h"
#include "support/PointGrid.h"
#include "support/RadixSort.h"
#include "support/RandomStream.h"
#include "support/Validation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace leaven {

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Bytes per cell the domain may reach: its brick's state (144 bytes for
/// 27 cells), key and slots in the grid, the fill's pending list and gap.
constexpr double kBytesPerCell = 48.0;
/// Bytes per particle: the grid's copy (32), the result (24), the SPH
/// statistics' bins and densities (24); relaxation adds its buffers (about
/// 220, with the positions before each round) and its pair list (8 bytes for
/// each of about 45 neighbours).
constexpr double kBytesPerParticle = 80.0, kRelaxBytesPerParticle = 600.0;
/// Relaxation runs in this many rounds, each followed by the fill (with Maximal).
constexpr int kRelaxCycles = 3;
/// After the first round, the particles within this many r of one the fill added move.
constexpr double kActiveReach = 4.0;

/// The iterations of the first \p done of \p cycles rounds, out of \p total:
/// in three rounds a half, then three tenths, then a fifth (20: 10, 6, 4),
/// at least one each; the later rounds move fewer particles and need fewer.
int roundIterations(int total, int cycles, int done) {
  if (cycles != kRelaxCycles)
    return total * done / cycles;
  constexpr double kShare[kRelaxCycles + 1] = {0.0, 0.5, 0.8, 1.0};
  const int rounded = static_cast<int>(std::lround(total * kShare[done]));
  return std::clamp(rounded, done, total - (cycles - done));
}

/// Which cells of a brick the domain may reach, and which it holds entirely.
struct BrickState {
  std::uint64_t key;
  std::uint32_t inside;      ///< bit l: cell l entirely in the domain (no per-candidate test)
  std::uint32_t outside;     ///< bit l: cell l entirely outside (never sampled)
  std::uint32_t blocked = 0; ///< bit l: one particle covers all of cell l, so its later candidates would fail
  /// The particle that rejected cell l's last candidate (brick index * 32 +
  /// local cell, or ~0): tested first for the next one, it is most often in
  /// the way again (a saved neighbourhood scan).
  std::array<std::uint32_t, 27> rejectedBy{};
  // The other cells are Mixed: a candidate there needs a point query. (Their
  // octants are not classified ahead: measured, that costs more exact queries
  // than it saves, now that only candidates clear of every particle are tested.)
};

constexpr std::uint32_t kAllCells = (1u << PoissonGrid::kPhases) - 1;

/// Bricks of the grid the domain may reach, classified hierarchically: blocks
/// of 4^3 bricks, then bricks, then the cells of bricks that are Mixed.
/// O(bricks near the boundary * 27 + interior / 64) classifications.
/// Only the bricks of layers [layerFrom, layerTo) are kept (the blocks are
/// the same whatever the range, so each brick is classified as in a run on
/// the whole grid).
std::vector<BrickState> classifyBricks(const PoissonGrid& grid, const VolumeDomain& domain, const Progress& progress,
                                       std::int64_t layerFrom, std::int64_t layerTo) {
  const Box3& box = domain.samplingBox();
  const auto lo = grid.cellCoordinates(box.min()), hi = grid.cellCoordinates(box.max());
  std::array<std::int64_t, 3> blo{}, bcount{};
  for (int a = 0; a < 3; ++a) {
    blo[a] = lo[a] / 3;
    bcount[a] = hi[a] / 3 - blo[a] + 1;
  }
  constexpr std::int64_t kBlock = 4;
  const std::int64_t nb[3] = {(bcount[0] + kBlock - 1) / kBlock, (bcount[1] + kBlock - 1) / kBlock,
                              (bcount[2] + kBlock - 1) / kBlock};
  const std::size_t blocks = static_cast<std::size_t>(nb[0] * nb[1] * nb[2]);
  const double h = grid.cellSize();
  auto brickBox = [&](std::int64_t bi, std::int64_t bj, std::int64_t bk, std::int64_t n) {
    const Box3 first = grid.cellBox(PoissonGrid::brickKeyOf({3 * bi, 3 * bj, 3 * bk}), 0);
    return Box3(first.min(), first.min() + Vec3::Constant(3.0 * h * static_cast<double>(n)));
  };
  std::vector<std::vector<BrickState>> perBlock(blocks);
  parallelForWithProgress(
      blocks,
      [&](std::size_t b0, std::size_t b1) {
        for (std::size_t b = b0; b < b1; ++b) {
          const std::int64_t I = static_cast<std::int64_t>(b) % nb[0],
                             J = (static_cast<std::int64_t>(b) / nb[0]) % nb[1],
                             K = static_cast<std::int64_t>(b) / (nb[0] * nb[1]);
          const std::int64_t bi0 = blo[0] + I * kBlock, bj0 = blo[1] + J * kBlock, bk0 = blo[2] + K * kBlock;
          if (bk0 + kBlock <= layerFrom || bk0 >= layerTo)
            continue;
          VolumeDomain::SideMemo memo; // the boxes below are nested: sides carry over
          const VolumeDomain::Region blockRegion = domain.classify(brickBox(bi0, bj0, bk0, kBlock), memo);
          if (blockRegion == VolumeDomain::Region::Outside)
            continue;
          for (std::int64_t bk = std::max(bk0, layerFrom); bk < std::min({bk0 + kBlock, blo[2] + bcount[2], layerTo});
               ++bk)
            for (std::int64_t bj = bj0; bj < std::min(bj0 + kBlock, blo[1] + bcount[1]); ++bj)
              for (std::int64_t bi = bi0; bi < std::min(bi0 + kBlock, blo[0] + bcount[0]); ++bi) {
                const std::uint64_t key = PoissonGrid::brickKeyOf({3 * bi, 3 * bj, 3 * bk});
                VolumeDomain::Region region = blockRegion;
                if (region == VolumeDomain::Region::Mixed)
                  region = domain.classify(brickBox(bi, bj, bk, 1), memo);
                if (region == VolumeDomain::Region::Outside)
                  continue;
                BrickState state{key, region == VolumeDomain::Region::Inside ? kAllCells : 0u, 0u};
                state.rejectedBy.fill(~0u);
                if (region == VolumeDomain::Region::Mixed)
                  for (int l = 0; l < PoissonGrid::kPhases; ++l) {
                    const VolumeDomain::Region cell = domain.classify(grid.cellBox(key, l), memo);
                    if (cell == VolumeDomain::Region::Inside)
                      state.inside |= 1u << l;
                    else if (cell == VolumeDomain::Region::Outside)
                      state.outside |= 1u << l;
                  }
                if (state.outside != kAllCells)
                  perBlock[b].push_back(state);
              }
        }
      },
      progress, 1);
  std::vector<BrickState> all;
  for (auto& v : perBlock)
    all.insert(all.end(), v.begin(), v.end());
  parallelSort(all.begin(), all.end(), [](const BrickState& x, const BrickState& y) { return x.key < y.key; });
  return all;
}

/// Draw t of cell (brick key, local): candidates of a cell are uniform in it.
struct CellCandidates {
  const PoissonGrid& grid;
  std::uint64_t seed;
  double density;

  std::uint64_t streamOf(std::uint64_t key, int local) const { return key * PoissonGrid::kPhases + local; }
  /// floor(density + u): rho_V on average.
  int count(std::uint64_t key, int local) const {
    RandomStream rng(seed, streamOf(key, local));
    return static_cast<int>(std::floor(density + rng.uniform()));
  }
  /// \pre \p cell = grid.cellBox(key, local)
  Vec3 draw(std::uint64_t key, int local, const Box3& cell, int t) const {
    RandomStream rng(seed, streamOf(key, local));
    rng.discard(1 + 3 * static_cast<std::uint64_t>(t));
    const Vec3 u(rng.uniform(), rng.uniform(), rng.uniform());
    return cell.min() + cell.sizes().cwiseProduct(u);
  }
};

struct NearSample {
  Vec3 p;
};
constexpr int kMaximumNear = 128; // > the 116 cells of a conflict stencil

/// What findGap() knows of a box's place in the domain.
enum class Known {
  Inside, ///< entirely in the domain: no domain test below
  Mixed,  ///< classified Mixed already: its children are not
  Unknown ///< classify before going on
};

/// Squared distance from p to the farthest corner of \p box: a ball around p
/// holds the box iff it holds that corner (per axis, the farther face).
double farthestCorner2(const Box3& box, const Vec3& p) {
  const Vec3 lo = box.min() - p, hi = box.max() - p;
  return std::max(lo.x() * lo.x(), hi.x() * hi.x()) + std::max(lo.y() * lo.y(), hi.y() * hi.y()) +
         std::max(lo.z() * lo.z(), hi.z() * hi.z());
}

/// Finds a point of \p box (a cell or part of one) that lies in the domain and
/// that none of the \p count samples in \p near covers (closer than 2r). A
/// box is covered when one sample is within 2r of its 8 corners (balls are
/// convex), or (above the leaves) when the two samples nearest its centre
/// cover it together (pairCovers() of BallCover.h, exact); otherwise it is split in 8, down
/// to \p depth levels, where a box
/// whose corners and centre are each covered, or outside the domain, is taken
/// as covered (a hole inside would be a sliver between balls, deeper than 2r
/// by a fraction of order (leaf / 2r)^2 only).
bool findGap(const Box3& box, int depth, const NearSample* near, int count, double reach, const VolumeDomain& domain,
             VolumeDomain::SideMemo& memo, Known known, Vec3& gap) {
  const double r2 = reach * reach;
  const Vec3 centre = box.center();
  const double half = 0.5 * box.sizes().norm();
  std::array<NearSample, kMaximumNear> relevant;
  int kept = 0;
  const double keep2 = (reach + half) * (reach + half);
  Nearest<2> nearest; // the two relevant samples nearest to the centre
  for (int i = 0; i < count; ++i) {
    const double toCentre2 = (near[i].p - centre).squaredNorm();
    if (toCentre2 >= keep2)
      continue;
    if (farthestCorner2(box, near[i].p) < r2)
      return false;
    nearest.offer(kept, toCentre2);
    relevant[kept++] = near[i];
  }
  // Two balls often cover a box none covers alone (a box across the boundary
  // of one ball, inside the other): decided here, not by the leaves below.
  if (depth > 0 && nearest.full()) {
    const Vec3 &a = relevant[nearest.item[0]].p, &b = relevant[nearest.item[1]].p;
    std::array<Vec3, 8> corners;
    for (int k = 0; k < 8; ++k)
      corners[k] = box.corner(static_cast<Box3::CornerType>(k));
    if (pairCovers(corners, kBoxEdges, a, b,
                   [&](const Vec3& x, int side) { return (x - (side > 0 ? b : a)).squaredNorm() < r2; }))
      return false;
  }
  if (known == Known::Unknown) {
    const VolumeDomain::Region region = domain.classify(box, memo);
    if (region == VolumeDomain::Region::Outside)
      return false;
    known = region == VolumeDomain::Region::Inside ? Known::Inside : Known::Mixed;
  }
  const bool mixed = known == Known::Mixed;
  if (depth == 0) {
    std::array<Vec3, 9> points;
    points[0] = centre;
    for (int k = 0; k < 8; ++k)
      points[k + 1] = box.corner(static_cast<Box3::CornerType>(k));
    for (const Vec3& x : points) {
      bool covered = false;
      for (int i = 0; i < kept && !covered; ++i)
        covered = (x - relevant[i].p).squaredNorm() < r2;
      if (!covered && (!mixed || domain.contains(x, memo))) {
        gap = x;
        return true;
      }
    }
    return false;
  }
  for (int k = 0; k < 8; ++k) {
    const Vec3 corner = box.corner(static_cast<Box3::CornerType>(k));
    if (findGap(Box3(centre.cwiseMin(corner), centre.cwiseMax(corner)), depth - 1, relevant.data(), kept, reach, domain,
                memo, mixed ? Known::Unknown : Known::Inside, gap))
      return true;
  }
  return false;
}

/// Per particle of \p x: whether it lies within \p reach of one of \p seeds.
/// O(n + seeds k), k the particles within reach.
std::vector<char> nearParticles(const std::vector<Vec3>& x, const std::vector<std::uint32_t>& seeds, double reach) {
  std::vector<char> near(x.size(), 0);
  const NeighbourBins bins(x, reach);
  const double reach2 = reach * reach;
  for (std::uint32_t s : seeds)
    bins.forNeighbours(x[s], [&](std::uint32_t j) {
      if ((x[j] - x[s]).squaredNorm() < reach2)
        near[j] = 1;
    });
  return near;
}

} // namespace

VolumeDomainOptions makeDomainOptions(const VolumeBlueNoiseOptions& options) {
  VolumeDomainOptions domain;
  domain.radius = options.radius;
  domain.surfaceClearance = options.surfaceClearance;
  domain.invert = options.invert;
  domain.boxPadding = options.boxPadding;
  domain.obstacles = options.obstacles;
  return domain;
}

DensityStatistics sphDensity(const std::vector<Vec3>& positions, const VolumeDomain& domain, double restDensity) {
  const SphMeasure measure{2.0 * domain.options().radius, restDensity};
  const double support = measure.kernel().support();
  const NeighbourBins bins(positions, support);
  return densityStatistics(sphDensities(positions, bins, measure),
                           interiorParticles(positions, domain, measure.interiorDepth()));
}

std::vector<std::string> validateOptions(const VolumeBlueNoiseOptions& o) {
  std::vector<std::string> warnings;
  VolumeDomainOptions domain;
  domain.radius = o.radius;
  domain.surfaceClearance = o.surfaceClearance;
  domain.boxPadding = o.boxPadding;
  domain.obstacles = o.obstacles;
  validateOptions(domain);
  requirePositive("Density", o.density);
  requireAtLeast("Trials", o.trials, 1);
  requireAtLeast("RelaxIterations", o.relaxIterations, 0);
  requireNonNegative("RestDensity", o.restDensity); // 0: none given (relative densities, no Mass)
  requireAtLeast("MaximumParticles", static_cast<long long>(std::min<std::uint64_t>(o.maximumParticles, 1ull << 62)),
                 1);
  checkThreads("NumberOfThreads", o.threads, warnings);
  validateOutputMapping(o.toPrepared, o.outputFrame);
  requireAtLeast("number of pieces", o.pieces, 1);
  requireInRange("piece", o.piece, 0, o.pieces - 1);
  return warnings;
}

VolumeBlueNoiseSamples sampleVolumeBlueNoise(const SignedDistanceField& field, const VolumeBlueNoiseOptions& options,
                                             const Progress& progress) {
  validateOptions(options);
  const VolumeDomain domain(field, makeDomainOptions(options));
  const double r = options.radius, d = 2.0 * r;

  VolumeBlueNoiseSamples result;
  result.stats.volume = domain.volume();
  // A random close packing holds fewer particles than a simple cubic lattice; refuse before trying.
  const double estimate = result.stats.volume / (d * d * d);
  const std::string what = describeLength("Radius", r, options.toPrepared) + " gives about " + formatNumber(estimate) +
                           " particles in a volume of " + formatNumber(result.stats.volume) + " (prepared frame)";
  if (estimate > static_cast<double>(options.maximumParticles))
    throw LimitExceeded(what + ", above MaximumParticles " + std::to_string(options.maximumParticles) +
                        "; raise the radius or the limit");
  PoissonGrid grid(domain.samplingBox(), d);
  const std::int64_t layers = grid.brickLayers();
  const bool distributed = options.pieces > 1 && options.exchange && !options.relax;
  std::vector<double> work;
  if (options.pieces > 1) {
    // Work per brick layer: the cells in the mesh's cross-section at its
    // middle, and those near its contour (where candidates need exact tests).
    PlaneWorkOptions w;
    const double side = grid.layerBottom(1) - grid.layerBottom(0);
    w.z0 = grid.layerBottom(0) + 0.5 * side;
    w.dz = side;
    w.planes = layers;
    w.pointArea = grid.cellSize() * grid.cellSize() / 3.0; // a layer is 3 cells thick
    w.bandWidth = d;
    w.invert = options.invert;
    w.boxArea = domain.samplingBox().sizes().x() * domain.samplingBox().sizes().y();
    work = planeWork(field.exact().mesh(), w);
  }
  PieceLink link(options.piece, options.pieces, distributed ? options.exchange : nullptr, layers, work,
                 kBlueNoiseGhostLayers);

  withThreads(options.threads, [&] {
    const auto t0 = Clock::now();
    std::vector<BrickState> states;
    // First step: the memory check (this piece's share) and the bricks of its
    // slab and of the ghost layers around it.
    link.step([&](std::vector<std::vector<char>>&) {
      // Cells of side 2r / sqrt(3) over the sampling box, those the domain may reach.
      const double cell = d / std::sqrt(3.0);
      const Vec3 sizes = domain.samplingBox().sizes();
      const double cells = std::min((sizes.x() / cell + 2) * (sizes.y() / cell + 2) * (sizes.z() / cell + 2),
                                    2.0 * result.stats.volume / (cell * cell * cell) +
                                        2.0 * domain.field().exact().mesh().area() / (cell * cell) * 2.0);
      const double perParticle = kBytesPerParticle + (options.relax ? kRelaxBytesPerParticle : 0.0) +
                                 static_cast<double>(options.extraBytesPerParticle);
      checkMemory(what + " and " + formatNumber(cells) + " cells, which",
                  link.share() * (cells * kBytesPerCell + estimate * perParticle), options.memoryLimit);
      states = distributed
                   ? classifyBricks(grid, domain, progress.sub(0.0, 0.05), link.firstLayer() - kBlueNoiseGhostLayers,
                                    link.lastLayer() + kBlueNoiseGhostLayers)
                   : classifyBricks(grid, domain, progress.sub(0.0, 0.05), 0, layers);
      return 0u;
    });
    std::vector<std::uint64_t> keys(states.size());
    std::vector<char> owned(states.size(), 1);
    std::vector<std::size_t> border; // own bricks whose particles a peer sees
    for (std::size_t b = 0; b < states.size(); ++b) {
      keys[b] = states[b].key;
      if (distributed) {
        owned[b] = link.owns(states[b].key);
        if (owned[b] && link.nearAnyPeer(states[b].key))
          border.push_back(b);
      }
      if (!owned[b])
        continue;
      result.stats.cells += static_cast<std::size_t>(__builtin_popcount(~states[b].outside & kAllCells));
      result.stats.insideCells += static_cast<std::size_t>(__builtin_popcount(states[b].inside));
    }
    grid.setBricks(keys); // states[b] now describes brick b of the grid
    const CellCandidates candidates{grid, options.seed, options.density};
    result.stats.secondsSetup = secondsSince(t0);
    progress.report(0.05);
    // After a phase: the particles of the border bricks' cell \p local that are new go to the peers.
    std::vector<char> wasOccupied(border.size());
    const auto noteBorder = [&](int local) {
      for (std::size_t i = 0; i < border.size(); ++i)
        wasOccupied[i] = grid.occupied({static_cast<std::int32_t>(border[i]), local});
    };
    const auto sendBorder = [&](int local, std::vector<std::vector<char>>& out) {
      for (std::size_t i = 0; i < border.size(); ++i) {
        const PoissonGrid::Cell c{static_cast<std::int32_t>(border[i]), local};
        if (!wasOccupied[i] && grid.occupied(c))
          link.send(out, states[border[i]].key, local, grid.sample(c), 0);
      }
    };

    const auto t1 = Clock::now();
    const double d2 = d * d;
    const Progress trialProgress = progress.sub(0.05, options.maximal ? 0.5 : 0.9);
    // A particle closer than 2r to the cell's farthest corner is closer than 2r
    // to all of the cell: when it rejects a candidate, the cell is blocked and
    // skips its later trials (it would reject them all), and the fill skips it.
    for (int t = 0; t < options.trials; ++t) {
      for (int local = 0; local < PoissonGrid::kPhases; ++local) {
        link.step([&](std::vector<std::vector<char>>& out) {
          // A trial takes about a second on a million particles: report (and answer an abort) per phase.
          trialProgress.report((t + static_cast<double>(local) / PoissonGrid::kPhases) / options.trials);
          noteBorder(local);
          parallelFor(
              0, states.size(),
              [&](std::size_t b0, std::size_t b1) {
                VolumeDomain::SideMemo memo;
                for (std::size_t b = b0; b < b1; ++b) {
                  BrickState& s = states[b]; // only this thread touches brick b in this phase
                  const PoissonGrid::Cell cell{static_cast<std::int32_t>(b), local};
                  if (!owned[b] || (((s.outside | s.blocked) >> local) & 1u) || grid.occupied(cell) ||
                      t >= candidates.count(s.key, local))
                    continue;
                  const Box3 cellBox = grid.cellBox(s.key, local);
                  const Vec3 p = candidates.draw(s.key, local, cellBox, t);
                  // The conflict test first: it is cheap, and most late candidates fail it,
                  // which spares them the domain test (an exact query near the surface).
                  PoissonGrid::Cell blocker{-1, 0};
                  const std::uint32_t last = s.rejectedBy[local];
                  if (last != ~0u) {
                    const PoissonGrid::Cell c{static_cast<std::int32_t>(last >> 5), static_cast<int>(last & 31u)};
                    if ((p - grid.sample(c)).squaredNorm() < d2)
                      blocker = c;
                  }
                  if (blocker.brick < 0)
                    blocker = grid.firstNeighbour(
                        cell, [&](const Vec3& q, std::int32_t) { return (p - q).squaredNorm() < d2; });
                  if (blocker.brick >= 0) {
                    s.rejectedBy[local] =
                        static_cast<std::uint32_t>(blocker.brick) << 5 | static_cast<std::uint32_t>(blocker.local);
                    if (farthestCorner2(cellBox, grid.sample(blocker)) < d2)
                      s.blocked |= 1u << local;
                    continue;
                  }
                  if (((s.inside >> local) & 1u) || domain.contains(p, memo))
                    grid.place(cell, p, 0);
                }
              },
              256);
          sendBorder(local, out);
          if (local + 1 == PoissonGrid::kPhases)
            trialProgress.report(static_cast<double>(t + 1) / options.trials);
          return 0u;
        });
        if (distributed)
          link.placeReceived(grid);
      }
    }
    const std::uint64_t firstKey = PoissonGrid::layerKey(distributed ? link.firstLayer() : 0);
    const std::uint64_t lastKey = PoissonGrid::layerKey(distributed ? link.lastLayer() : layers);
    const auto ownCount = [&] {
      std::size_t n = 0;
      grid.forEachSample(firstKey, lastKey, [&](const Vec3&, std::int32_t, std::uint64_t, int) { ++n; });
      return n;
    };
    result.stats.afterTrials = ownCount();
    result.stats.secondsTrials = secondsSince(t1);

    // Rounds: find one uncovered domain point in every empty cell, throw it
    // as a dart (27 phases), again with the cells that had a gap. After the
    // trials, and again after relaxation (its moves may open gaps).
    // The cells searched first: those of \p masks (per brick, a bit per
    // cell; none: every cell); the darts placed with \p tag.
    const auto fillGaps = [&](int& rounds, const Progress& fillProgress, const std::vector<std::uint32_t>* masks,
                              std::int32_t tag) {
      std::vector<PoissonGrid::Cell> pending;
      for (std::size_t b = 0; b < states.size(); ++b)
        for (int l = 0; l < PoissonGrid::kPhases; ++l)
          if (owned[b] && !((states[b].outside >> l) & 1u) && (!masks || (((*masks)[b] >> l) & 1u)))
            pending.push_back({static_cast<std::int32_t>(b), l});
      constexpr int kMaximumRounds = 64;
      constexpr int kDepth = 3; // leaves of an eighth of a cell
      // Distributed, every piece runs the same rounds: until no piece finds a gap.
      while ((distributed || !pending.empty()) && rounds < kMaximumRounds) {
        ++rounds;
        std::vector<Vec3> gaps(pending.size());
        std::vector<char> hasGap(pending.size(), 0);
        // The search is most of a round: report (and answer an abort) within it.
        const auto fillFraction = [](int done) { return std::min(1.0, done / 4.0); };
        const Progress searchProgress = fillProgress.sub(fillFraction(rounds - 1), fillFraction(rounds));
        std::size_t found = 0;
        const unsigned all = link.step([&](std::vector<std::vector<char>>&) {
          parallelForWithProgress(
              pending.size(),
              [&](std::size_t i0, std::size_t i1) {
                std::array<NearSample, kMaximumNear> near;
                VolumeDomain::SideMemo memo;
                for (std::size_t i = i0; i < i1; ++i) {
                  const PoissonGrid::Cell& c = pending[i];
                  if (grid.occupied(c) || ((states[c.brick].blocked >> c.local) & 1u))
                    continue; // its own particle, or another one, covers all of it
                  int n = 0;
                  grid.anyNeighbour(c, [&](const Vec3& q, std::int32_t) {
                    near[n++] = {q};
                    return false;
                  });
                  // The setup classified this cell: start from there.
                  const bool inside = (states[c.brick].inside >> c.local) & 1u;
                  hasGap[i] = findGap(grid.cellBox(c), kDepth, near.data(), n, d, domain, memo,
                                      inside ? Known::Inside : Known::Mixed, gaps[i]);
                }
              },
              searchProgress, 256);
          for (std::size_t i = 0; i < pending.size(); ++i)
            found += hasGap[i] ? 1 : 0;
          return found > 0 ? PieceLink::kHasGaps : 0u;
        });
        if (!(all & PieceLink::kHasGaps))
          break;
        std::array<std::vector<std::size_t>, PoissonGrid::kPhases> byPhase;
        for (std::size_t i = 0; i < pending.size(); ++i)
          if (hasGap[i])
            byPhase[pending[i].local].push_back(i);
        for (int local = 0; local < PoissonGrid::kPhases; ++local) {
          const auto& phase = byPhase[local];
          link.step([&](std::vector<std::vector<char>>& out) {
            noteBorder(local);
            parallelFor(
                0, phase.size(),
                [&](std::size_t k0, std::size_t k1) {
                  for (std::size_t k = k0; k < k1; ++k) {
                    const std::size_t i = phase[k];
                    const Vec3& p = gaps[i];
                    const bool conflict = grid.anyNeighbour(
                        pending[i], [&](const Vec3& q, std::int32_t) { return (p - q).squaredNorm() < d2; });
                    if (!conflict)
                      grid.place(pending[i], p, tag);
                  }
                },
                256);
            sendBorder(local, out);
            if (local + 1 == PoissonGrid::kPhases)
              fillProgress.report(fillFraction(rounds));
            return 0u;
          });
          if (distributed)
            link.placeReceived(grid);
        }
        std::vector<PoissonGrid::Cell> next;
        next.reserve(found);
        for (std::size_t i = 0; i < pending.size(); ++i)
          if (hasGap[i])
            next.push_back(pending[i]);
        pending.swap(next);
      }
    };
    if (options.maximal) {
      const auto t2 = Clock::now();
      fillGaps(result.stats.fillRounds, progress.sub(0.5, 0.9), nullptr, 0);
      result.stats.secondsFill = secondsSince(t2);
    }
    result.stats.afterFill = ownCount();
    result.positions.reserve(result.stats.afterFill);
    grid.forEachSample(firstKey, lastKey,
                       [&](const Vec3& p, std::int32_t, std::uint64_t, int) { result.positions.push_back(p); });
    if (distributed)
      link.collectNeighbours(grid, kBlueNoiseGhostLayers, result.neighboursBefore, result.neighboursAfter);
    // One process sampling everything for pieces > 1: its slab's particles, by
    // layer (the output is in brick order) or, when relaxation without the
    // fill keeps the order of the particles it moved, by their place before.
    std::size_t sliceBegin = 0, sliceEnd = result.positions.size();
    const auto layerOf = [&](const Vec3& p) { return grid.cellCoordinates(p)[2] / 3; };
    const auto sliceByLayer = [&] {
      const auto below = [&](std::int64_t layer) {
        return static_cast<std::size_t>(std::partition_point(result.positions.begin(), result.positions.end(),
                                                             [&](const Vec3& p) { return layerOf(p) < layer; }) -
                                        result.positions.begin());
      };
      sliceBegin = below(link.firstLayer());
      sliceEnd = below(link.lastLayer());
    };
    if (!distributed && options.pieces > 1)
      sliceByLayer();

    const SphMeasure measure{d, options.restDensity};
    const bool relaxing = options.relax && options.relaxIterations > 0 && !result.positions.empty();
    if (relaxing) {
      // Relaxation and refill alternate: each fill closes the gaps the moves
      // opened. The first round moves every particle and the fill searches
      // every cell; the next ones relax around the particles the fill just
      // added (they disturb the density there), moving only those within
      // kActiveReach of one, and the fill searches only the cells within 2r
      // of where a particle moved from (a gap can only open there: the
      // packing was maximal). The last fill leaves the packing maximal.
      const int cycles = options.maximal ? std::min(kRelaxCycles, options.relaxIterations) : 1;
      std::vector<char> added; // per particle: placed by the last fill
      for (int cycle = 0; cycle < cycles; ++cycle) {
        const auto t3 = Clock::now();
        SphRelaxationOptions ro;
        ro.iterations = roundIterations(options.relaxIterations, cycles, cycle + 1) -
                        roundIterations(options.relaxIterations, cycles, cycle);
        std::vector<char> movable;
        if (cycle > 0) {
          std::vector<std::uint32_t> seeds;
          for (std::size_t i = 0; i < added.size(); ++i)
            if (added[i])
              seeds.push_back(static_cast<std::uint32_t>(i));
          if (seeds.empty())
            break; // nothing was added: the packing is relaxed and maximal
          movable = nearParticles(result.positions, seeds, kActiveReach * r);
        }
        const std::vector<Vec3> before = result.positions;
        const SphRelaxationStats rs =
            relaxSphDensity(result.positions, domain, measure, ro,
                            progress.sub(0.9 + 0.09 * cycle / cycles, 0.9 + 0.09 * (cycle + 0.8) / cycles), movable);
        if (cycle == 0)
          result.stats.before = rs.before;
        result.stats.relaxIterations += rs.iterations;
        result.stats.secondsRelax += secondsSince(t3);
        if (options.maximal) {
          // The moved particles go back into the grid (a cell's diagonal is 2r:
          // still one per cell), and the fill closes the gaps the moves opened.
          const auto t4 = Clock::now();
          const Progress refillProgress =
              progress.sub(0.9 + 0.09 * (cycle + 0.8) / cycles, 0.9 + 0.09 * (cycle + 1) / cycles);
          grid.clearSamples();
          for (BrickState& s : states)
            s.blocked = 0; // their blockers moved
          // Per particle, in parallel: its cell, the cells next to it that it
          // covers entirely (blocked again: the fill skips them) and, in the
          // local rounds, the cells within 2r of where it was if it moved (5 x
          // 5 x 5 cells around its old cell), the ones the fill searches. Then
          // placed and marked in order.
          struct BrickBits {
            std::int32_t brick;
            std::uint32_t bits;
          };
          const std::size_t count = result.positions.size();
          constexpr std::size_t kBlock = 4096;
          const std::size_t blocks = (count + kBlock - 1) / kBlock;
          std::vector<PoissonGrid::Cell> cells(count);
          std::vector<std::vector<BrickBits>> blockedBits(blocks), nearBits(blocks);
          // Seconds on a million particles: answer an abort within.
          parallelForWithProgress(
              blocks,
              [&](std::size_t b0, std::size_t b1) {
                for (std::size_t blk = b0; blk < b1; ++blk)
                  for (std::size_t i = blk * kBlock; i < std::min(count, (blk + 1) * kBlock); ++i) {
                    const Vec3& p = result.positions[i];
                    const auto c = grid.cellCoordinates(p);
                    cells[i] = {grid.findBrick(PoissonGrid::brickKeyOf(c)), PoissonGrid::localOf(c)};
                    for (int k = -1; k <= 1; ++k)
                      for (int j = -1; j <= 1; ++j)
                        for (int l = -1; l <= 1; ++l) {
                          const std::array<std::int64_t, 3> nc{c[0] + l, c[1] + j, c[2] + k};
                          const std::uint64_t key = PoissonGrid::brickKeyOf(nc);
                          const int local = PoissonGrid::localOf(nc);
                          if (farthestCorner2(grid.cellBox(key, local), p) >= d2)
                            continue;
                          const std::int32_t nb = grid.findBrick(key);
                          if (nb >= 0)
                            blockedBits[blk].push_back({nb, 1u << local});
                        }
                    if (cycle == 0 || p == before[i])
                      continue;
                    const auto o = grid.cellCoordinates(before[i]);
                    for (std::int64_t bk = (o[2] - 2) / 3; bk <= (o[2] + 2) / 3; ++bk)
                      for (std::int64_t bj = (o[1] - 2) / 3; bj <= (o[1] + 2) / 3; ++bj)
                        for (std::int64_t bi = (o[0] - 2) / 3; bi <= (o[0] + 2) / 3; ++bi) {
                          const std::int32_t nb = grid.findBrick(PoissonGrid::brickKeyOf({3 * bi, 3 * bj, 3 * bk}));
                          if (nb < 0)
                            continue;
                          std::uint32_t mask = 0;
                          for (int l = 0; l < PoissonGrid::kPhases; ++l) {
                            const std::int64_t ci = 3 * bi + l % 3, cj = 3 * bj + (l / 3) % 3, ck = 3 * bk + l / 9;
                            if (std::abs(ci - o[0]) <= 2 && std::abs(cj - o[1]) <= 2 && std::abs(ck - o[2]) <= 2)
                              mask |= 1u << l;
                          }
                          nearBits[blk].push_back({nb, mask});
                        }
                  }
              },
              refillProgress.sub(0.0, 0.2), 1);
          for (std::size_t i = 0; i < count; ++i) {
            if (cells[i].brick < 0 || grid.occupied(cells[i]))
              throw std::logic_error("relaxation: a particle left the sampled cells, or two share a cell");
            grid.place(cells[i], result.positions[i], 0);
          }
          std::vector<std::uint32_t> near(cycle > 0 ? states.size() : 0, 0u);
          for (std::size_t blk = 0; blk < blocks; ++blk) {
            for (const BrickBits& e : blockedBits[blk])
              states[static_cast<std::size_t>(e.brick)].blocked |= e.bits;
            for (const BrickBits& e : nearBits[blk])
              near[static_cast<std::size_t>(e.brick)] |= e.bits;
          }
          fillGaps(result.stats.refillRounds, refillProgress.sub(0.2, 1.0), cycle > 0 ? &near : nullptr, 1);
          result.stats.refilled += grid.sampleCount() - result.positions.size();
          result.positions.clear();
          added.clear();
          grid.forEachSample([&](const Vec3& p, std::int32_t tag) {
            result.positions.push_back(p);
            added.push_back(tag == 1);
          });
          result.stats.secondsRefill += secondsSince(t4);
        }
      }
      if (options.maximal && options.pieces > 1)
        sliceByLayer();
      result.stats.minimumDistanceAfterRelax =
          PointGrid(result.positions, 2 * d).minimumPairDistance(2 * d) / d; // cells of 2d: 27 to search
      progress.report(0.993);
    }
    if (!distributed && options.pieces > 1) {
      result.neighboursBefore.assign(result.positions.begin(),
                                     result.positions.begin() + static_cast<std::ptrdiff_t>(sliceBegin));
      result.neighboursAfter.assign(result.positions.begin() + static_cast<std::ptrdiff_t>(sliceEnd),
                                    result.positions.end());
      if (relaxing || options.computeDensityStatistics) {
        // The statistics of the whole set, as this process has it.
      } else {
        result.positions.erase(result.positions.begin() + static_cast<std::ptrdiff_t>(sliceEnd),
                               result.positions.end());
        result.positions.erase(result.positions.begin(),
                               result.positions.begin() + static_cast<std::ptrdiff_t>(sliceBegin));
      }
    }
    if (relaxing || options.computeDensityStatistics) {
      const auto t5 = Clock::now();
      // Distributed: this piece's particles, with their neighbours from the others.
      std::vector<Vec3> near = result.neighboursBefore;
      const std::size_t own = distributed ? near.size() : 0;
      if (distributed) {
        near.insert(near.end(), result.positions.begin(), result.positions.end());
        near.insert(near.end(), result.neighboursAfter.begin(), result.neighboursAfter.end());
      }
      const std::vector<Vec3>& all = distributed ? near : result.positions;
      const NeighbourBins bins(all, measure.kernel().support());
      std::vector<double> densities = sphDensities(all, bins, measure);
      if (distributed)
        densities = std::vector<double>(densities.begin() + static_cast<std::ptrdiff_t>(own),
                                        densities.begin() + static_cast<std::ptrdiff_t>(own + result.positions.size()));
      progress.report(0.996); // the statistics take seconds on a million particles: answer an abort between
      result.stats.after = densityStatistics(
          densities, interiorParticles(result.positions, domain, measure.interiorDepth(), progress.sub(0.996, 1.0)));
      if (!relaxing)
        result.stats.before = result.stats.after;
      // The volume per particle that puts the interior at rest density by this
      // measure: m / mean rho = 1 / mean sum_j W.
      if (result.stats.after.mean > 0.0)
        result.stats.restVolume = measure.mass() / result.stats.after.mean;
      result.stats.secondsStatistics = secondsSince(t5);
    }
    if (!distributed && options.pieces > 1 && (relaxing || options.computeDensityStatistics)) {
      result.positions.erase(result.positions.begin() + static_cast<std::ptrdiff_t>(sliceEnd), result.positions.end());
      result.positions.erase(result.positions.begin(),
                             result.positions.begin() + static_cast<std::ptrdiff_t>(sliceBegin));
    }
  });
  result.stats.exchangeSteps = link.steps();
  result.stats.exchangeBuffers = link.buffers();
  result.stats.exchangeBytes = link.bytes();
  result.stats.ghostParticles = link.received();
  result.firstLayer = link.firstLayer();
  result.layers = link.lastLayer() - link.firstLayer();
  result.peers = link.peers();
  result.distributed = distributed;

  const std::size_t count = result.positions.size();
  result.stats.latticeRatio = result.stats.volume > 0 ? count * d * d * d / result.stats.volume : 0.0;
  if (options.outputFrame == OutputFrame::InputUnits) // a prepared volume over scale_x scale_y scale_z
    result.stats.restVolume /= options.toPrepared.scale.prod();
  result.stats.suggestedMass = options.restDensity * result.stats.restVolume;
  mapToFrame(result.positions, options.toPrepared, options.outputFrame);
  mapToFrame(result.neighboursBefore, options.toPrepared, options.outputFrame);
  mapToFrame(result.neighboursAfter, options.toPrepared, options.outputFrame);
  const bool prepared = options.outputFrame == OutputFrame::Prepared;
  result.radius = prepared ? r : r / options.toPrepared.scale.maxCoeff();
  progress.report(1.0);
  return result;
}

} // namespace leaven

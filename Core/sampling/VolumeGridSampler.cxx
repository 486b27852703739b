#include "sampling/VolumeGridSampler.h"

#include "sampling/GridClassification.h"
#include "sampling/GridLattice.h"
#include "sampling/GridSurfaces.h"
#include "sampling/LatticeSlabs.h"
#include "support/Errors.h"
#include "support/Memory.h"
#include "support/Parallel.h"
#include "support/Stopwatch.h"
#include "support/Validation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace leaven {

using namespace grid;

namespace {

/// offset[r] = particles in the rows before r (offset.back() = all).
std::vector<std::uint64_t> rowOffsets(const LatticeLayout& lattice, const std::vector<std::uint64_t>& bits) {
  const std::size_t rows = static_cast<std::size_t>(lattice.rows());
  const std::size_t wpr = static_cast<std::size_t>(lattice.wordsPerRow);
  std::vector<std::uint64_t> offset(rows + 1, 0);
  parallelFor(
      0, rows,
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t r = begin; r < end; ++r) {
          std::uint64_t c = 0;
          for (std::size_t w = 0; w < wpr; ++w)
            c += static_cast<std::uint64_t>(__builtin_popcountll(bits[r * wpr + w]));
          offset[r + 1] = c;
        }
      },
      256);
  for (std::size_t r = 0; r < rows; ++r)
    offset[r + 1] += offset[r];
  return offset;
}

/// The output, written brick by brick: a brick's row segment starts at its
/// row's offset plus the particles of the row before it, so bricks write
/// disjoint ranges, in lattice order (k, j, i, m) whatever the thread count.
struct Emission {
  const LatticeLayout& lattice;
  const BrickGrid& bricks;
  const std::vector<std::uint64_t>& bits;
  const std::vector<std::uint64_t>& offset;
  bool inputUnits;
  AxisAlignedMap toPrepared;
  /// With signedDistance non-empty: each brick's values (see classifyBricks()), or
  /// null to compute them here (exact distance to \p mesh, negative when \p inside).
  const std::vector<std::vector<double>>* brickDistances = nullptr;
  const SignedDistanceField* mesh = nullptr;
  bool inside = true;
  std::vector<Vec3> positions{};
  std::vector<double> signedDistance{};

  void run(const Progress& progress) {
    parallelForWithProgress(
        bricks.size(),
        [&](std::size_t begin, std::size_t end) {
          MeshDistance::Closest hint;
          for (std::size_t id = begin; id < end; ++id)
            brick(id, hint);
        },
        progress, 8);
  }

  static int popcount(std::uint64_t w) { return __builtin_popcountll(w); }

  void brick(std::size_t id, MeshDistance::Closest& hint) {
    const Block b = bricks.block(lattice, id);
    const bool distances = !signedDistance.empty();
    const double* values = distances && brickDistances ? (*brickDistances)[id].data() : nullptr;
    const std::int64_t from = b.lo[0] * lattice.sites, to = b.hi[0] * lattice.sites;
    const std::size_t wpr = static_cast<std::size_t>(lattice.wordsPerRow);
    for (std::int64_t k = b.lo[2]; k < b.hi[2]; ++k)
      for (std::int64_t j = b.lo[1]; j < b.hi[1]; ++j) {
        const std::size_t r = static_cast<std::size_t>(k * lattice.count[1] + j);
        const std::uint64_t* row = bits.data() + r * wpr;
        const std::int64_t w0 = from / 64, w1 = (to - 1) / 64;
        std::size_t o = static_cast<std::size_t>(offset[r]);
        for (std::int64_t w = 0; w < w0; ++w)
          o += static_cast<std::size_t>(popcount(row[w]));
        o += static_cast<std::size_t>(popcount(row[w0] & ((std::uint64_t(1) << (from % 64)) - 1)));
        for (std::int64_t w = w0; w <= w1; ++w) {
          std::uint64_t word = row[w];
          if (w == w0)
            word &= ~((std::uint64_t(1) << (from % 64)) - 1);
          if (w == w1 && to - w * 64 < 64)
            word &= (std::uint64_t(1) << (to - w * 64)) - 1;
          for (; word; word &= word - 1) {
            const std::int64_t bit = w * 64 + __builtin_ctzll(word);
            const Vec3 p = lattice.position(bit / lattice.sites, j, k, static_cast<int>(bit % lattice.sites));
            if (values)
              signedDistance[o] = *values++;
            else if (distances)
              signedDistance[o] = exactSigned(p, hint);
            positions[o++] = inputUnits ? toPrepared.invert(p) : p;
          }
        }
      }
  }

  double exactSigned(const Vec3& p, MeshDistance::Closest& hint) const {
    hint = mesh->exact().closest(p, hint);
    const double d = std::sqrt(hint.squaredDistance);
    return inside ? -d : d;
  }
};
} // namespace

const char* latticeName(Lattice lattice) {
  switch (lattice) {
  case Lattice::SimpleCubic:
    return "SimpleCubic";
  case Lattice::BodyCenteredCubic:
    return "BodyCenteredCubic";
  case Lattice::FaceCenteredCubic:
    return "FaceCenteredCubic";
  case Lattice::HexagonalClosePacked:
    return "HexagonalClosePacked";
  }
  return "unknown";
}

LatticeGeometry latticeGeometry(Lattice lattice, double radius) {
  requirePositive("Radius", radius);
  const double d = 2.0 * radius; // nearest-neighbour distance
  LatticeGeometry g;
  g.nearestNeighbour = d;
  // Sites are shifted off the cell faces (the same lattice, translated) so that
  // lattices anchored at two abutting boxes' shared face continue each other.
  switch (lattice) {
  case Lattice::SimpleCubic:
    g.cell = Vec3::Constant(d);
    g.sites = {{0.5, 0.5, 0.5}};
    break;
  case Lattice::BodyCenteredCubic: // neighbours along the body diagonal: a sqrt(3) / 2 = d
    g.cell = Vec3::Constant(2.0 * d / std::sqrt(3.0));
    g.sites = {{0.25, 0.25, 0.25}, {0.75, 0.75, 0.75}};
    break;
  case Lattice::FaceCenteredCubic: // neighbours along the face diagonals: a / sqrt(2) = d
    g.cell = Vec3::Constant(d * std::sqrt(2.0));
    g.sites = {{0.25, 0.25, 0.25}, {0.75, 0.75, 0.25}, {0.75, 0.25, 0.75}, {0.25, 0.75, 0.75}};
    break;
  case Lattice::HexagonalClosePacked:
    // Triangular layers (x spacing d, rows sqrt(3) d / 2 apart) stacked ABAB
    // along z with layer distance sqrt(2/3) d; B sits over A's triangle centres.
    g.cell = Vec3(d, std::sqrt(3.0) * d, 2.0 * std::sqrt(2.0 / 3.0) * d);
    g.sites = {{0.25, 1.0 / 6.0, 0.25}, {0.75, 2.0 / 3.0, 0.25}, {0.75, 1.0 / 3.0, 0.75}, {0.25, 5.0 / 6.0, 0.75}};
    break;
  default:
    requireInRange("Lattice", static_cast<long long>(lattice), 0, 3);
  }
  return g;
}

namespace {
/// Bytes per output particle: its position and signed distance, and the caller's.
double particleBytes(const VolumeGridOptions& options) {
  return 24.0 + (options.signedDistance ? 8.0 : 0.0) + static_cast<double>(options.extraBytesPerParticle);
}
} // namespace

VolumeDomainOptions makeDomainOptions(const VolumeGridOptions& options) {
  VolumeDomainOptions d;
  d.radius = options.radius;
  d.surfaceClearance = options.surfaceClearance;
  d.invert = options.invert;
  d.boxPadding = options.boxPadding;
  d.obstacles = options.obstacles;
  return d;
}

std::vector<std::string> validateOptions(const VolumeGridOptions& o) {
  std::vector<std::string> warnings;
  validateOptions(makeDomainOptions(o));
  requireInRange("Lattice", static_cast<long long>(o.lattice), 0, 3);
  requireInRange("LatticeOrigin", static_cast<long long>(o.origin), 0, 1);
  requireAtLeast("MaximumParticles", static_cast<long long>(std::min<std::uint64_t>(o.maximumParticles, 1ull << 62)),
                 1);
  checkThreads("NumberOfThreads", o.threads, warnings);
  validateOutputMapping(o.toPrepared, o.outputFrame);
  requireAtLeast("number of pieces", o.pieces, 1);
  requireInRange("piece", o.piece, 0, o.pieces - 1);
  return warnings;
}

namespace {

/// The lattice over the domain's sampling box, with one spare cell on each
/// side (the rule, not the range, decides the boundary); \p points is set to
/// its number of lattice points.
LatticeLayout layLattice(const VolumeDomain& domain, const VolumeGridOptions& options, double& points) {
  LatticeLayout lattice;
  lattice.geometry = latticeGeometry(options.lattice, options.radius);
  lattice.sites = static_cast<int>(lattice.geometry.sites.size());
  lattice.siteMin = lattice.siteMax = lattice.geometry.sites[0];
  for (const Vec3& s : lattice.geometry.sites) {
    lattice.siteMin = lattice.siteMin.cwiseMin(s);
    lattice.siteMax = lattice.siteMax.cwiseMax(s);
  }
  const Box3& box = domain.samplingBox();
  lattice.anchor = options.origin == LatticeOrigin::World ? Vec3::Zero() : box.min();
  points = static_cast<double>(lattice.sites);
  for (int a = 0; a < 3; ++a) {
    const double lo = std::floor((box.min()[a] - lattice.anchor[a]) / lattice.geometry.cell[a]) - 1.0;
    const double hi = std::ceil((box.max()[a] - lattice.anchor[a]) / lattice.geometry.cell[a]) + 1.0;
    if (!(std::isfinite(lo) && std::isfinite(hi) && std::abs(lo) < 0x1p52 && std::abs(hi) < 0x1p52 && hi - lo < 0x1p40))
      throw LimitExceeded(describeLength("Radius", options.radius, options.toPrepared) +
                          " is too small for the size of the sampling box (" + formatNumber(box.sizes()[a]) +
                          " along axis " + std::to_string(a) + ", prepared frame)");
    lattice.first[a] = static_cast<std::int64_t>(lo);
    lattice.count[a] = static_cast<std::int64_t>(hi - lo);
    points *= hi - lo;
  }
  lattice.wordsPerRow = (lattice.count[0] * lattice.sites + 63) / 64;
  return lattice;
}

/// Keeps this piece's slab of whole planes (LatticeSlabs.h), the rest of the
/// lattice being other pieces'; scales the particle and point estimates to it.
void keepPieceSlab(LatticeLayout& lattice, const SignedDistanceField& field, const VolumeDomain& domain,
                   const VolumeGridOptions& options, double& estimate, double& points) {
  const Box3& box = domain.samplingBox();
  PlaneWorkOptions w;
  w.z0 = lattice.coordinate(2, 0, 0.5);
  w.dz = lattice.geometry.cell.z();
  w.planes = lattice.count[2];
  w.pointArea = lattice.geometry.cell.x() * lattice.geometry.cell.y() / lattice.sites;
  w.bandWidth = 2.0 * 1.01 * std::max(domain.clearance(), lattice.geometry.nearestNeighbour);
  w.invert = options.invert;
  w.boxArea = box.sizes().x() * box.sizes().y();
  const std::vector<double> work = planeWork(field.exact().mesh(), w);
  const std::vector<std::int64_t> bounds = splitByWork(work, options.pieces);
  const std::int64_t k0 = bounds[options.piece], k1 = bounds[options.piece + 1];
  double total = 0.0, mine = 0.0;
  for (std::int64_t k = 0; k < lattice.count[2]; ++k) {
    total += work[k];
    mine += k >= k0 && k < k1 ? work[k] : 0.0;
  }
  estimate *= total > 0.0 ? mine / total : 0.0;
  points *= static_cast<double>(k1 - k0) / static_cast<double>(lattice.count[2]);
  lattice.first[2] += k0;
  lattice.count[2] = k1 - k0;
}

/// Refuses, before any allocation, a run whose estimated particles or lattice
/// points exceed MaximumParticles or the memory budget.
void checkEstimates(const VolumeGridOptions& options, double volume, double estimate, double points) {
  const double limit = static_cast<double>(options.maximumParticles);
  const std::string what = describeLength("Radius", options.radius, options.toPrepared) + " gives about " +
                           formatNumber(estimate) + " particles (" + latticeName(options.lattice) +
                           ") in a volume of " + formatNumber(volume) + " (prepared frame)";
  // The estimate ignores the clearance shell, so it is high: refuse early only
  // when it is clearly above the limit; the exact count is checked later.
  if (estimate > 1.25 * limit)
    throw LimitExceeded(what + ", above MaximumParticles " + std::to_string(options.maximumParticles) +
                        "; use a larger radius or raise the limit");
  // The bitset takes one bit per lattice point: refuse more than 8 bytes per allowed particle.
  if (points > 64.0 * limit)
    throw LimitExceeded("the sampling box holds " + formatNumber(points) + " lattice points (a bitset of " +
                        formatBytes(points / 8.0) + "), more than 64 per allowed particle (MaximumParticles " +
                        std::to_string(options.maximumParticles) + "); use a larger radius or raise the limit");
  checkMemory(what + " and " + formatNumber(points) + " lattice points, which",
              points / 8.0 + estimate * particleBytes(options), options.memoryLimit);
}

/// The brick-by-brick classification (GridClassification.h) against the mesh
/// and the obstacles, each surface's triangles binned to the bricks first.
void classifyNearSurfaces(const LatticeLayout& lattice, const BrickGrid& bricks, const SignedDistanceField& field,
                          const VolumeDomain& domain, const VolumeGridOptions& options,
                          std::vector<std::uint64_t>& bits, std::vector<std::vector<double>>& distances,
                          VolumeGridSamples::Stats& st, const Progress& progress) {
  // Points closer than band to a surface get their exact distance from a
  // complete candidate list; band exceeds the clearance and the nearest-
  // neighbour distance, so a point farther than band shares the side of its
  // lattice neighbours (their surface-free balls overlap), which lie in the
  // neighbouring cells.
  const double clearance = domain.clearance();
  const bool signOnly = options.surfaceClearance == 0.0;
  const double band = 1.01 * std::max(clearance, lattice.geometry.nearestNeighbour);
  const auto t0 = Clock::now();
  std::vector<Surface> surfaces;
  surfaces.push_back(makeSurface(field, !options.invert, clearance));
  for (const auto& o : options.obstacles)
    surfaces.push_back(makeSurface(*o, false, clearance));
  for (Surface& s : surfaces)
    binTriangles(s, lattice, bricks, band);
  progress.report(0.06);
  st.secondsBins = secondsSince(t0);
  const auto t1 = Clock::now();
  if (options.signedDistance)
    distances.resize(bricks.size());
  classifyBricks(lattice, bricks, surfaces, domain, clearance, band, signOnly, bits,
                 options.signedDistance ? &distances : nullptr, st, progress.sub(0.06, 1.0));
  st.secondsClassify = secondsSince(t1);
}

} // namespace

VolumeGridSamples sampleVolumeGrid(const SignedDistanceField& field, const VolumeGridOptions& options,
                                   const Progress& progress) {
  // Check everything before any parallel work.
  validateOptions(options);
  const VolumeDomain domain(field, makeDomainOptions(options));
  double points = 0.0;
  LatticeLayout lattice = layLattice(domain, options, points);

  VolumeGridSamples out;
  auto& st = out.stats;
  st.volume = domain.volume();
  double estimate = std::max(0.0, st.volume) / lattice.geometry.volumePerPoint();
  if (options.pieces > 1)
    keepPieceSlab(lattice, field, domain, options, estimate, points);
  checkEstimates(options, st.volume, estimate, points);
  const double perParticle = particleBytes(options);
  st.estimatedCount = static_cast<std::uint64_t>(std::min(estimate, 0x1p63));
  st.latticePoints = static_cast<std::uint64_t>(points); // < 64 * MaximumParticles

  out.lattice = lattice.geometry;
  out.anchor = lattice.anchor;
  for (int a = 0; a < 3; ++a) {
    out.firstIndex[a] = lattice.first[a];
    out.cellCount[a] = lattice.count[a];
  }
  const bool inputUnits = options.outputFrame == OutputFrame::InputUnits;
  out.radius =
      inputUnits && options.toPrepared.isUniform() ? options.radius / options.toPrepared.scale.x() : options.radius;
  if (lattice.count[2] == 0)
    return out; // a piece with no plane (more pieces than planes)

  // A field whose sign may change away from its surface (an open mesh, its
  // winding number 1/2 across a hole) breaks the surface-free-ball argument:
  // then every lattice point is decided on its own (VolumeDomain::contains(),
  // the SDF with the exact fall-back), which is slower but still exact.
  bool openSurface = field.stats().signJumpsOffSurface;
  for (const auto& o : options.obstacles)
    openSurface = openSurface || o->stats().signJumpsOffSurface;
  st.pointByPoint = openSurface;

  withThreads(options.threads, [&] {
    BrickGrid bricks;
    for (int a = 0; a < 3; ++a)
      bricks.n[a] = (lattice.count[a] + kBrickCells - 1) / kBrickCells;
    std::vector<std::uint64_t> bits(
        static_cast<std::size_t>(lattice.rows() * static_cast<std::uint64_t>(lattice.wordsPerRow)), 0);
    std::vector<std::vector<double>> distances; // per brick, with signedDistance: its passing points' values
    if (openSurface) {
      const auto t1 = Clock::now();
      classifyPointByPoint(lattice, domain, bits, progress.sub(0.0, 0.85));
      st.exactSigns = domain.exactQueries();
      st.secondsClassify = secondsSince(t1);
    } else {
      classifyNearSurfaces(lattice, bricks, field, domain, options, bits, distances, st, progress.sub(0.0, 0.85));
    }

    // Count per row, then emit brick by brick at the rows' offsets (lattice order k, j, i, m).
    const auto t2 = Clock::now();
    const std::vector<std::uint64_t> offset = rowOffsets(lattice, bits);
    st.count = offset.back();
    if (st.count > options.maximumParticles)
      throw LimitExceeded(std::to_string(st.count) + " particles are above MaximumParticles " +
                          std::to_string(options.maximumParticles) + "; use a larger radius or raise the limit");
    checkMemory(describeLength("Radius", options.radius, options.toPrepared) + " gives " + std::to_string(st.count) +
                    " particles, which",
                static_cast<double>(bits.size()) * 8.0 + static_cast<double>(st.count) * perParticle,
                options.memoryLimit);
    Emission e{lattice, bricks, bits, offset, inputUnits, options.toPrepared};
    e.positions.resize(static_cast<std::size_t>(st.count));
    if (options.signedDistance) {
      e.signedDistance.resize(static_cast<std::size_t>(st.count));
      e.brickDistances = openSurface ? nullptr : &distances;
      e.mesh = &field;
      e.inside = !options.invert;
    }
    e.run(progress.sub(0.85, 1.0));
    out.positions = std::move(e.positions);
    out.signedDistance = std::move(e.signedDistance);
    st.secondsEmit = secondsSince(t2);
  });
  st.densityRatio =
      st.volume > 0.0 ? static_cast<double>(st.count) * lattice.geometry.volumePerPoint() / st.volume : 0.0;
  return out;
}

} // namespace leaven

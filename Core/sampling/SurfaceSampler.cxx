#include "sampling/SurfaceSampler.h"

#include "sampling/BallCover.h"
#include "sampling/PieceLink.h"
#include "sampling/PoissonGrid.h"
#include "support/Errors.h"
#include "support/Memory.h"
#include "support/Parallel.h"
#include "support/RadixSort.h"
#include "support/RandomStream.h"
#include "support/Uninitialized.h"
#include "support/Validation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <limits>
#include <string>

namespace leaven {

double geodesicDistance(const Vec3& p, const Vec3& np, const Vec3& q, const Vec3& nq) {
  const Vec3 v = q - p;
  const double len = v.norm();
  if (len == 0.0)
    return 0.0;
  const double c1 = std::clamp(np.dot(v) / len, -1.0, 1.0);
  const double c2 = std::clamp(nq.dot(v) / len, -1.0, 1.0);
  if (std::abs(c1 - c2) < 1e-6) {
    const double s = std::sqrt(std::max(0.0, 1.0 - c1 * c1));
    return s > 0.0 ? len / s : std::numeric_limits<double>::infinity();
  }
  return len * (std::asin(c1) - std::asin(c2)) / (c1 - c2);
}

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// "Closer than d" in the chosen norm. The geodesic approximation is never
/// shorter than the Euclidean distance, so it is only evaluated below d.
class SurfaceMetric {
public:
  SurfaceMetric(DistanceNorm norm, const std::vector<Vec3>& normals, double d)
      : norm_(norm), normals_(normals), d_(d), d2_(d * d) {}

  bool closer(const Vec3& p, std::int32_t tp, const Vec3& q, std::int32_t tq) const {
    const Vec3 v = q - p;
    const double e2 = v.squaredNorm();
    if (e2 >= d2_)
      return false;
    if (norm_ == DistanceNorm::Euclidean)
      return true;
    // The geodesic approximation is e / sqrt(1 - x^2) for some x between c1 and c2
    // (mean value theorem), so it is below d without any asin when e^2 < d^2 (1 - max c^2).
    const double c1 = normals_[tp].dot(v), c2 = normals_[tq].dot(v);
    if (e2 * e2 < d2_ * (e2 - std::max(c1 * c1, c2 * c2)))
      return true;
    return geodesicDistance(p, normals_[tp], q, normals_[tq]) < d_;
  }

private:
  DistanceNorm norm_;
  const std::vector<Vec3>& normals_;
  double d_, d2_;
};

struct Candidate {
  Vec3 p;
  std::int32_t triangle;
};

/// A non-empty cell of the grid with its run of candidates, and the sample
/// that rejected its last candidate: it is tested first for the next one,
/// and is most often in the way again (a saved neighbourhood scan).
struct CandidateCell {
  PoissonGrid::Cell cell;
  PoissonGrid::Cell rejectedBy;
  std::size_t begin, end;
};

struct CellKey {
  std::uint64_t brick;
  std::uint32_t local;
  std::uint64_t order; // ties: index of the point in its list
  bool operator<(const CellKey& o) const {
    return brick != o.brick ? brick < o.brick : local != o.local ? local < o.local : order < o.order;
  }
};

/// Bytes per candidate while the trials run: the candidate (32), its phase
/// key (8), its place in the sort order (4) and the radix sort's scratch (8).
constexpr double kBytesPerCandidate = 52.0;
/// Bytes per sample: the grid's copy and slot (40), the result's position,
/// normal and triangle (52).
constexpr double kBytesPerSample = 92.0;
/// The candidates are indexed with 32 bits.
constexpr double kMaximumCandidates = 4.0e9;

/// The part of a planar triangle's area below height z, for its corners'
/// heights lo <= mid <= hi: its cross-sections grow linearly from lo to mid
/// and shrink linearly to hi, so the part is piecewise quadratic in z.
double areaFractionBelow(double z, double lo, double mid, double hi) {
  if (z <= lo)
    return 0.0;
  if (z >= hi)
    return 1.0;
  const double span = hi - lo;
  if (z <= mid)
    return (z - lo) * (z - lo) / (span * (mid - lo));
  return 1.0 - (hi - z) * (hi - z) / (span * (hi - mid));
}

/// The Surface Sampler's work per brick layer: the surface area in it (the
/// trials' candidates and the fill's pieces are in proportion), plus a little
/// per layer.
std::vector<double> surfaceLayerWork(const PoissonGrid& grid, const TriangleMesh& mesh,
                                     const std::vector<double>& areas) {
  const std::int64_t layers = grid.brickLayers();
  std::vector<double> work(static_cast<std::size_t>(layers), 0.0);
  const double side = grid.layerBottom(1) - grid.layerBottom(0);
  double total = 0.0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    double z[3] = {mesh.corner(t, 0).z(), mesh.corner(t, 1).z(), mesh.corner(t, 2).z()};
    std::sort(z, z + 3);
    const auto layerOf = [&](double h) {
      return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((h - grid.layerBottom(0)) / side)), 0,
                                      layers - 1);
    };
    double below = 0.0;
    const std::int64_t top = layerOf(z[2]);
    for (std::int64_t k = layerOf(z[0]); k <= top; ++k) {
      const double next = k == top ? 1.0 : areaFractionBelow(grid.layerBottom(k + 1), z[0], z[1], z[2]);
      work[static_cast<std::size_t>(k)] += areas[t] * (next - below);
      below = next;
    }
    total += areas[t];
  }
  for (double& w : work)
    w += 1e-6 * total / static_cast<double>(layers);
  return work;
}

/// Random candidates on the surface (paper, section 3.1): about
/// \p expected of them, spread over the triangles in proportion to their area
/// (stochastic rounding of each triangle's share), uniform on each triangle.
/// Triangle t draws from its own stream, so the set depends only on the seed.
/// Returns the candidates in triangle order; \p order lists them by cell in
/// phase order (phaseSortKey), in random order within a cell, and
/// \p cellKeys holds their phase keys in that order. (Reading candidates
/// through \p order costs the trials less than gathering a sorted copy.)
/// With \p link distributed, only the candidates in its slab are kept, in the
/// same order: the triangles outside it are skipped (each draws from its own
/// stream), the others' candidates outside it dropped.
BufferVector<Candidate> generateCandidates(const TriangleMesh& mesh, const std::vector<double>& areas, double area,
                                           double expected, std::uint64_t seed, const PoissonGrid& grid,
                                           std::vector<std::uint64_t>& cellKeys, BufferVector<std::uint32_t>& order,
                                           const PieceLink& link) {
  const std::size_t nt = mesh.triangles.size();
  const bool slab = link.distributed();
  // A cell of margin: rounding puts a point on a layer's border either way.
  const double zLow = grid.layerBottom(link.firstLayer()) - grid.cellSize();
  const double zHigh = grid.layerBottom(link.lastLayer()) + grid.cellSize();
  std::vector<std::size_t> offset(nt + 1, 0);
  for (std::size_t t = 0; t < nt; ++t) {
    RandomStream rng(seed, t);
    std::size_t n = static_cast<std::size_t>(std::floor(expected * areas[t] / area + rng.uniform()));
    if (slab) {
      const double z0 = mesh.corner(t, 0).z(), z1 = mesh.corner(t, 1).z(), z2 = mesh.corner(t, 2).z();
      if (std::max({z0, z1, z2}) < zLow || std::min({z0, z1, z2}) > zHigh)
        n = 0;
    }
    offset[t + 1] = offset[t] + n;
  }
  std::size_t count = offset[nt];
  BufferVector<Candidate> raw(count);
  std::vector<std::uint64_t> keys(count);
  parallelFor(
      0, nt,
      [&](std::size_t t0, std::size_t t1) {
        for (std::size_t t = t0; t < t1; ++t) {
          RandomStream rng(seed, t);
          rng.discard(1);
          const Vec3 a = mesh.corner(t, 0), b = mesh.corner(t, 1), c = mesh.corner(t, 2);
          for (std::size_t i = offset[t]; i < offset[t + 1]; ++i) {
            const double s = std::sqrt(rng.uniform());
            const double u = 1.0 - s, v = rng.uniform() * s, w = 1.0 - u - v;
            const Vec3 p = u * a + v * b + w * c;
            raw[i] = {p, static_cast<std::int32_t>(t)};
            keys[i] = grid.phaseSortKey(grid.cellCoordinates(p));
          }
        }
      },
      64);
  if (slab) {
    std::size_t kept = 0;
    for (std::size_t i = 0; i < count; ++i)
      if (link.owns(PoissonGrid::brickKeyOf(grid.cellCoordinates(raw[i].p)))) {
        raw[kept] = raw[i];
        keys[kept++] = keys[i];
      }
    count = kept;
    raw.resize(count);
    keys.resize(count);
  }

  order = radixSortedOrder(std::move(keys), &cellKeys);
  // Within a cell the radix sort keeps triangle order: shuffle each run with
  // the cell's own stream. A block shuffles the runs that start in it.
  parallelFor(
      0, count,
      [&](std::size_t i0, std::size_t i1) {
        std::size_t i = i0;
        while (i > 0 && i < i1 && cellKeys[i] == cellKeys[i - 1])
          ++i;
        while (i < i1) {
          std::size_t j = i + 1;
          while (j < count && cellKeys[j] == cellKeys[i])
            ++j;
          if (j - i > 1) {
            RandomStream rng(seed ^ 0xC2B2AE3D27D4EB4FULL, grid.cellSortKeyOfPhaseKey(cellKeys[i]));
            for (std::size_t k = i; k + 1 < j; ++k)
              std::swap(order[k], order[k + rng.below(j - k)]);
          }
          i = j;
        }
      },
      16384);
  return raw;
}

struct NearSample {
  Vec3 p;
  std::int32_t triangle;
};

/// A sub-triangle (a, b, c) of mesh triangle `triangle`, reached by
/// subdivision path `path` (which also draws the order of its children).
struct Piece {
  Vec3 a, b, c;
  std::int32_t triangle;
  std::uint64_t path;
};

/// Finds points of one mesh triangle that no nearby sample covers, by
/// recursive subdivision. A sub-triangle is covered when one sample is closer
/// than d to its three corners (exact for the Euclidean norm: balls are
/// convex), or when the two samples nearest its centre cover it together
/// (pairCovers() of BallCover.h), or the three nearest (each its part of the
/// sub-triangle nearer to it than to the other two: coveredByNearest());
/// otherwise it is split in four. Each level keeps, at the end of the sample
/// list, only the samples that can reach it, so the lists shrink as the
/// triangles do. The pair and triple tests are exact for the Euclidean norm;
/// for the geodesic one they are the same corner rule as the single test.
///
/// Below diameter `settle` a sub-triangle is decided whole when it can be
/// (decide()): a point is covered iff its nearest sample is closer than d, so
/// it is covered iff, for each sample s, the part of it nearer to s than to
/// the others (the sub-triangle clipped by bisector planes: a restricted
/// Voronoi cell) has its corners closer than d to s. That is exact for the
/// Euclidean norm up to kMaximumVoronoi samples, and finds the thin slivers
/// between balls that sampling points would miss. Only a few gap points per
/// region are needed for darts: such a sub-triangle stops at its first gap
/// point (a dart there covers all of it), tried first at a random point of it
/// so that darts do not sit on a lattice. What stays undecided (the geodesic
/// norm, where a point's nearest sample need not be the one that covers it,
/// or too many samples) is split again, down to leaves of diameter `leaf`,
/// where undecided counts as covered. Children are visited in an order drawn
/// from the seed. The pieces where it found gaps (those of diameter `settle`
/// or below at their top, or wholly uncovered ones) are kept: a later round
/// needs to look at them only, the rest being covered for good.
class GapSearch {
public:
  GapSearch(const SurfaceMetric& metric, double d, double leaf, double settle, std::uint64_t seed)
      : metric_(metric), d_(d), leaf2_(leaf * leaf), settle2_(settle * settle), seed_(seed) {}

  /// A distributed piece searches only the sub-triangles that meet the heights
  /// [low, high] (its slab widened by more than the settle diameter): a
  /// settled sub-triangle that meets the slab lies within the band whole, so
  /// every sub-triangle whose outcome decides a gap point in the slab is still
  /// searched as alone; the others would only find points of other slabs.
  void setZone(double low, double high) {
    zoned_ = true;
    zLow_ = low;
    zHigh_ = high;
  }

  /// The gap points of \p piece, given the samples that may cover it, are
  /// appended to \p gaps, and the pieces of it that hold them to \p open.
  void run(const Piece& piece, std::vector<NearSample>& near, std::vector<Vec3>& gaps, std::vector<Piece>& open) {
    tri_ = piece.triangle;
    near_ = &near;
    gaps_ = &gaps;
    open_ = &open;
    const Vec3 &a = piece.a, &b = piece.b, &c = piece.c;
    const std::size_t count = near.size();
    if (outsideZone(a, b, c))
      return;
    const double diam2 = longestEdge2(a, b, c);
    // The samples were gathered with this piece's reach: a piece no ball
    // covers (two seldom do) goes straight to its children.
    if (diam2 > 4.0 * d_ * d_)
      split(a, b, c, diam2, 0, count, piece.path);
    else
      search(a, b, c, 0, count, piece.path, std::numeric_limits<double>::infinity());
  }

private:
  /// Whether it found a gap in (a, b, c), given the samples near[begin, begin + count);
  /// \p parent2: the squared diameter of its parent.
  bool search(const Vec3& a, const Vec3& b, const Vec3& c, std::size_t begin, std::size_t count, std::uint64_t path,
              double parent2) {
    if (outsideZone(a, b, c))
      return false;
    std::vector<NearSample>& near = *near_;
    const double diam2 = longestEdge2(a, b, c);
    const bool single = diam2 <= 4.0 * d_ * d_; // else no ball can hold its corners
    const Vec3 centre = (a + b + c) / 3.0;
    // Every point of the triangle is within `spread` of its centre (convexity).
    const double spread2 =
        std::max({(a - centre).squaredNorm(), (b - centre).squaredNorm(), (c - centre).squaredNorm()});
    const double reach = d_ + std::sqrt(spread2);
    const std::size_t start = near.size();
    Nearest<3> nearest; // the kept samples nearest to the centre (offsets from start)
    for (std::size_t i = begin; i < begin + count; ++i) {
      const NearSample s = near[i]; // a copy: push_back below may move the buffer
      const double toCentre2 = (s.p - centre).squaredNorm();
      if (toCentre2 >= reach * reach)
        continue;
      // Covering the corners means covering the centre, which is nearer than d then.
      if (single && toCentre2 < d_ * d_ && metric_.closer(a, tri_, s.p, s.triangle) &&
          metric_.closer(b, tri_, s.p, s.triangle) && metric_.closer(c, tri_, s.p, s.triangle)) {
        near.resize(start);
        return false;
      }
      nearest.offer(static_cast<int>(near.size() - start), toCentre2);
      near.push_back(s);
    }
    const std::size_t kept = near.size() - start;
    const NearSample* kept0 = near.data() + start;
    if (diam2 > leaf2_ && nearest.size >= 2) {
      // Two samples often cover together a sub-triangle neither covers alone
      // (one straddling the boundary of one ball, inside the other).
      const NearSample &s = kept0[nearest.item[0]], &q = kept0[nearest.item[1]];
      const auto coveredBy = [&](const Vec3& x, int side) {
        return (side > 0 || metric_.closer(x, tri_, s.p, s.triangle)) &&
               (side < 0 || metric_.closer(x, tri_, q.p, q.triangle));
      };
      bool covered = pairCovers(std::array<Vec3, 3>{a, b, c}, kTriangleEdges, s.p, q.p, coveredBy);
      // Above `settle`, where decide() does not look, three often do (around
      // the point where three balls meet).
      if (!covered && diam2 > settle2_ && nearest.full()) {
        const std::array<NearSample, 3> three{s, q, kept0[nearest.item[2]]};
        Vec3 unused;
        covered = coveredByNearest(a, b, c, three.data(), 3, unused);
      }
      if (covered) {
        near.resize(start);
        return false;
      }
    }
    bool found = false, ended = true; // ended: decided here, not by children
    Vec3 gap;
    Verdict verdict = Verdict::Undecided;
    if (kept == 0 && diam2 <= d_ * d_) {
      gaps_->push_back(centre); // wholly uncovered
      found = true;
    } else if (diam2 <= settle2_ && (verdict = decide(a, b, c, centre, kept0, kept, path, gap)) != Verdict::Undecided) {
      found = verdict == Verdict::Gap;
      if (found)
        gaps_->push_back(gap);
    } else if (diam2 > leaf2_) {
      found = split(a, b, c, diam2, start, kept, path);
      ended = false;
    }
    // Below `settle` only the first child with a gap is searched: the piece
    // is kept whole, at its top.
    if (found && ((diam2 <= settle2_ && parent2 > settle2_) || (ended && diam2 > settle2_)))
      open_->push_back({a, b, c, tri_, path});
    near.resize(start);
    return found;
  }

  /// search() of the four halved children of (a, b, c), in an order drawn
  /// from \p path; below `settle`, up to the first that finds a gap.
  bool split(const Vec3& a, const Vec3& b, const Vec3& c, double diam2, std::size_t begin, std::size_t count,
             std::uint64_t path) {
    const Vec3 ab = 0.5 * (a + b), bc = 0.5 * (b + c), ca = 0.5 * (c + a);
    const std::array<std::array<const Vec3*, 3>, 4> children{
        {{&a, &ab, &ca}, {&ab, &b, &bc}, {&ca, &bc, &c}, {&ab, &bc, &ca}}};
    const bool settle = diam2 <= settle2_;
    const int first = static_cast<int>(mix64(path) & 3);
    bool found = false;
    for (int k = 0; k < 4 && !(found && settle); ++k) {
      const int child = (first + k) & 3;
      const auto& t = children[child];
      found |= search(*t[0], *t[1], *t[2], begin, count, path * 4 + static_cast<std::uint64_t>(child) + 1, diam2);
    }
    return found;
  }

  enum class Verdict { Covered, Gap, Undecided };

  /// Whether s[0, n) cover (a, b, c), or a point \p gap of it that none
  /// covers: a random point of it, its centre or a corner when uncovered, else
  /// a corner of a restricted Voronoi cell found uncovered (see the class).
  Verdict decide(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& centre, const NearSample* s, std::size_t n,
                 std::uint64_t path, Vec3& gap) const {
    auto uncovered = [&](const Vec3& x) {
      for (std::size_t i = 0; i < n; ++i)
        if (metric_.closer(x, tri_, s[i].p, s[i].triangle))
          return false;
      return true;
    };
    RandomStream rng(seed_ ^ mix64(path), static_cast<std::uint64_t>(tri_));
    const double root = std::sqrt(rng.uniform()), v = rng.uniform() * root;
    const Vec3 random = (1.0 - root) * a + v * b + (root - v) * c;
    for (const Vec3* x : {&random, &centre, &a, &b, &c})
      if (uncovered(*x)) {
        gap = *x;
        return Verdict::Gap;
      }
    if (n < 2) // the corners are covered by the one sample
      return Verdict::Covered;
    if (n > kMaximumVoronoi)
      return Verdict::Undecided;
    if (coveredByNearest(a, b, c, s, n, gap))
      return Verdict::Covered;
    return uncovered(gap) ? Verdict::Gap : Verdict::Undecided;
  }

  /// Whether every point of (a, b, c) is covered by its nearest sample of
  /// s[0, n); if not, \p uncovered receives a point that is not.
  /// O(n^2) half-space clips of polygons of at most n + 2 corners.
  bool coveredByNearest(const Vec3& a, const Vec3& b, const Vec3& c, const NearSample* s, std::size_t n,
                        Vec3& uncovered) const {
    for (std::size_t i = 0; i < n; ++i) {
      std::array<Vec3, kMaximumVoronoi + 2> poly{a, b, c}, next;
      int m = 3;
      for (std::size_t j = 0; j < n && m > 0; ++j) {
        if (j == i)
          continue;
        // Keep the side nearer to s[i]: (x - midpoint) . (s[j] - s[i]) <= 0.
        const Vec3 axis = s[j].p - s[i].p;
        const double bound = 0.5 * axis.dot(s[j].p + s[i].p);
        int k = 0;
        for (int v = 0; v < m; ++v) {
          const Vec3& p = poly[v];
          const Vec3& q = poly[v + 1 < m ? v + 1 : 0];
          const double fp = axis.dot(p) - bound, fq = axis.dot(q) - bound;
          if (fp <= 0.0)
            next[k++] = p;
          if ((fp < 0.0 && fq > 0.0) || (fp > 0.0 && fq < 0.0))
            next[k++] = p + (fp / (fp - fq)) * (q - p);
        }
        m = k;
        poly.swap(next);
      }
      for (int v = 0; v < m; ++v)
        if (!metric_.closer(poly[v], tri_, s[i].p, s[i].triangle)) {
          uncovered = poly[v];
          return false;
        }
    }
    return true;
  }

  static constexpr std::size_t kMaximumVoronoi = 12; ///< more samples than this: subdivide instead

  bool outsideZone(const Vec3& a, const Vec3& b, const Vec3& c) const {
    return zoned_ && (std::max({a.z(), b.z(), c.z()}) < zLow_ || std::min({a.z(), b.z(), c.z()}) > zHigh_);
  }
  bool zoned_ = false;
  double zLow_ = 0.0, zHigh_ = 0.0;

  const SurfaceMetric& metric_;
  double d_, leaf2_, settle2_;
  std::uint64_t seed_;
  std::int32_t tri_ = -1;
  std::vector<NearSample>* near_ = nullptr;
  std::vector<Vec3>* gaps_ = nullptr;
  std::vector<Piece>* open_ = nullptr;
};

/// The fill pass: finds the parts of the surface no sample covers and throws
/// darts there, round after round, until none is left. A round walks the
/// pieces of the surface that may still have gaps (at first all triangles):
/// each gathers once the samples that can reach it and GapSearch subdivides
/// it. A covered piece stays covered (samples are only added), so a round
/// looks again only at the small pieces where the one before found gaps.
/// Cost per round: O(sum over the pieces of subdivision nodes x samples
/// within reach), with the lists shrinking level by level.
class GapFiller {
public:
  static constexpr double kLeafFraction = 1.0 / 16.0; ///< leaf diameter / d (see GapSearch)
  static constexpr double kSettleFraction =
      1.0 / 2.0; ///< below this diameter / d, sub-triangles are decided whole (see GapSearch)
  static constexpr int kGapPointsPerCell = 8;
  static constexpr int kMaximumRounds = 64;

  /// A distributed piece (\p link) fills the gaps of its slab only (see sampleSurface()).
  GapFiller(const TriangleMesh& mesh, const std::vector<Vec3>& normals, PoissonGrid& grid, const SurfaceMetric& metric,
            std::uint64_t seed, PieceLink& link)
      : mesh_(mesh), normals_(normals), grid_(grid), metric_(metric), seed_(seed), link_(link),
        zoned_(link.distributed()) {
    // The slab widened by d and two cells: more than the settle diameter d / 2
    // plus the rounding of points to cells.
    const double margin = grid.minimumDistance() + 2.0 * grid.cellSize();
    zLow_ = grid.layerBottom(link.firstLayer()) - margin;
    zHigh_ = grid.layerBottom(link.lastLayer()) + margin;
  }

  /// Triangles and pieces examined, over all rounds.
  std::size_t examined() const { return examined_; }

  /// Returns the number of rounds.
  int run(const Progress& progress) {
    // Triangles in the grid's brick order, so that neighbours in the list
    // read the same bricks (mesh order can be anything).
    std::vector<std::int32_t> triangles;
    std::vector<std::uint64_t> keys;
    for (std::size_t t = 0; t < mesh_.triangles.size(); ++t)
      if (!normals_[t].isZero() && !outsideZone(mesh_.corner(t, 0), mesh_.corner(t, 1), mesh_.corner(t, 2))) {
        triangles.push_back(static_cast<std::int32_t>(t));
        const Vec3 centre = (mesh_.corner(t, 0) + mesh_.corner(t, 1) + mesh_.corner(t, 2)) / 3.0;
        keys.push_back(grid_.cellSortKey(grid_.cellCoordinates(centre)));
      }
    std::vector<Piece> pieces;
    {
      const BufferVector<std::uint32_t> order = radixSortedOrder(std::move(keys));
      pieces.reserve(order.size());
      for (const std::uint32_t i : order) {
        const std::int32_t t = triangles[i];
        pieces.push_back({mesh_.corner(t, 0), mesh_.corner(t, 1), mesh_.corner(t, 2), t,
                          mix64(seed_ ^ static_cast<std::uint64_t>(t))});
      }
    }
    int round = 0;
    // Distributed, every piece runs the same rounds: until no piece has a gap.
    while ((zoned_ || !pieces.empty()) && round < kMaximumRounds) {
      ++round;
      examined_ += pieces.size();
      // Round r reports in [1 - 2^(1-r), 1 - 2^-r): the first does most of the work.
      const double done = 1.0 - std::ldexp(1.0, 1 - round);
      std::vector<std::vector<Vec3>> found;
      std::vector<std::vector<Piece>> open;
      std::vector<CellGaps> gaps;
      // The bricks of the gap cells near a peer go to it, which makes them too.
      const unsigned all = link_.step([&](std::vector<std::vector<char>>& out) {
        findAllGaps(pieces, round, found, open, progress.sub(done, done + 0.5 * (1.0 - done)));
        gaps = gapsByCell(pieces, found, round);
        for (const CellGaps& g : gaps)
          link_.sendKey(out, g.brick);
        return gaps.empty() ? 0u : PieceLink::kHasGaps;
      });
      if (!(all & PieceLink::kHasGaps))
        break;
      const std::vector<std::uint64_t> ghostBricks = zoned_ ? link_.receivedKeys() : std::vector<std::uint64_t>{};
      std::vector<Piece> left;
      for (const std::vector<Piece>& o : open)
        for (const Piece& q : o)
          if (!outsideZone(q.a, q.b, q.c))
            left.push_back(q);
      pieces.swap(left);
      throwDarts(gaps, ghostBricks);
    }
    return round;
  }

private:
  struct CellGaps {
    std::uint64_t brick;
    int local;
    std::vector<Candidate> points;
  };

  /// found[i]: gap points of pieces[i], in a fixed order; open[i]: the pieces of it that hold them.
  void findAllGaps(const std::vector<Piece>& pieces, int round, std::vector<std::vector<Vec3>>& found,
                   std::vector<std::vector<Piece>>& open, const Progress& progress) const {
    found.assign(pieces.size(), {});
    open.assign(pieces.size(), {});
    const double d = grid_.minimumDistance();
    // The samples that may cover a piece: those within d of its box, and of
    // its plane, and within d + spread of its centre. Pieces next to each
    // other in the list whose centres share a brick gather them together
    // once (the same list for each piece as alone: every test is per point).
    auto centreOf = [](const Piece& q) -> Vec3 { return (q.a + q.b + q.c) / 3.0; };
    auto reachOf = [&](const Piece& q) {
      Box3 box;
      for (const Vec3& x : {q.a, q.b, q.c})
        box.extend(x);
      return Box3(box.min() - Vec3::Constant(d), box.max() + Vec3::Constant(d));
    };
    parallelForWithProgress(
        pieces.size(),
        [&](std::size_t i0, std::size_t i1) {
          std::vector<NearSample> near, group;
          GapSearch search(metric_, d, kLeafFraction * d, kSettleFraction * d, seed_ ^ round);
          if (zoned_)
            search.setZone(zLow_, zHigh_);
          for (std::size_t i = i0; i < i1;) {
            const std::uint64_t brick = PoissonGrid::brickKeyOf(grid_.cellCoordinates(centreOf(pieces[i])));
            std::size_t j = i + 1;
            Box3 all = reachOf(pieces[i]);
            while (j < i1 && PoissonGrid::brickKeyOf(grid_.cellCoordinates(centreOf(pieces[j]))) == brick)
              all.extend(reachOf(pieces[j++]));
            group.clear();
            grid_.forEachSampleNear(all, [&](const Vec3& p, std::int32_t tag) { group.push_back({p, tag}); });
            for (; i < j; ++i) {
              const Piece& piece = pieces[i];
              const Vec3& n = normals_[piece.triangle];
              const Box3 box = reachOf(piece);
              const Vec3 centre = centreOf(piece);
              const double spread =
                  std::sqrt(std::max({(piece.a - centre).squaredNorm(), (piece.b - centre).squaredNorm(),
                                      (piece.c - centre).squaredNorm()}));
              const double reach2 = (d + spread) * (d + spread);
              near.clear();
              for (const NearSample& q : group)
                if (box.contains(q.p) && std::abs(n.dot(q.p - piece.a)) < d && (q.p - centre).squaredNorm() < reach2)
                  near.push_back(q);
              search.run(piece, near, found[i], open[i]);
            }
          }
        },
        progress, 16);
  }

  /// The gap points grouped by cell, a few per cell chosen at random (seeded
  /// by cell and round); cells that hold a sample already are left out.
  std::vector<CellGaps> gapsByCell(const std::vector<Piece>& pieces, const std::vector<std::vector<Vec3>>& found,
                                   int round) const {
    std::vector<CellKey> keys;
    std::vector<Candidate> points;
    for (std::size_t i = 0; i < pieces.size(); ++i)
      for (const Vec3& p : found[i]) {
        const auto cell = grid_.cellCoordinates(p);
        keys.push_back(
            {PoissonGrid::brickKeyOf(cell), static_cast<std::uint32_t>(PoissonGrid::localOf(cell)), points.size()});
        points.push_back({p, pieces[i].triangle});
      }
    std::sort(keys.begin(), keys.end());
    std::vector<CellGaps> result;
    for (std::size_t i = 0; i < keys.size();) {
      std::size_t j = i + 1;
      while (j < keys.size() && keys[j].brick == keys[i].brick && keys[j].local == keys[i].local)
        ++j;
      const std::int32_t brick = grid_.findBrick(keys[i].brick);
      const int local = static_cast<int>(keys[i].local);
      if ((brick < 0 || !grid_.occupied({brick, local})) && (!zoned_ || link_.owns(keys[i].brick))) {
        RandomStream rng(seed_ ^ 0x5bd1e995u, (keys[i].brick * 27 + keys[i].local) * 131 + round);
        CellGaps cell{keys[i].brick, local, {}};
        const std::size_t n = j - i, keep = std::min<std::size_t>(kGapPointsPerCell, n);
        for (std::size_t k = 0; k < keep; ++k) {
          std::swap(keys[i + k], keys[i + k + rng.below(n - k)]);
          cell.points.push_back(points[keys[i + k].order]);
        }
        result.push_back(std::move(cell));
      }
      i = j;
    }
    return result;
  }

  /// Darts in the gap cells, phase by phase; distributed, the peers' new
  /// samples near this slab arrive after each phase (\p ghostBricks: the
  /// bricks they may be in).
  void throwDarts(const std::vector<CellGaps>& gaps, const std::vector<std::uint64_t>& ghostBricks) {
    std::vector<std::uint64_t> keys;
    keys.reserve(gaps.size() + ghostBricks.size());
    for (const CellGaps& g : gaps)
      keys.push_back(g.brick);
    keys.insert(keys.end(), ghostBricks.begin(), ghostBricks.end());
    grid_.setBricks(std::move(keys));
    std::array<std::vector<std::size_t>, PoissonGrid::kPhases> byPhase;
    for (std::size_t i = 0; i < gaps.size(); ++i)
      byPhase[gaps[i].local].push_back(i);
    for (const auto& phase : byPhase) {
      link_.step([&](std::vector<std::vector<char>>& out) {
        throwPhase(gaps, phase);
        if (zoned_)
          for (const std::size_t i : phase) {
            const CellGaps& g = gaps[i];
            const PoissonGrid::Cell cell{grid_.findBrick(g.brick), g.local};
            if (grid_.occupied(cell) && link_.nearAnyPeer(g.brick))
              link_.send(out, g.brick, g.local, grid_.sample(cell), grid_.tag(cell));
          }
        return 0u;
      });
      if (zoned_)
        link_.placeReceived(grid_);
    }
  }

  void throwPhase(const std::vector<CellGaps>& gaps, const std::vector<std::size_t>& phase) {
    parallelFor(
        0, phase.size(),
        [&](std::size_t i0, std::size_t i1) {
          for (std::size_t i = i0; i < i1; ++i) {
            const CellGaps& g = gaps[phase[i]];
            const PoissonGrid::Cell cell{grid_.findBrick(g.brick), g.local};
            for (const Candidate& cand : g.points) {
              const bool conflict = grid_.anyNeighbour(
                  cell, [&](const Vec3& q, std::int32_t tq) { return metric_.closer(cand.p, cand.triangle, q, tq); });
              if (!conflict) {
                grid_.place(cell, cand.p, cand.triangle);
                break;
              }
            }
          }
        },
        64);
  }

  bool outsideZone(const Vec3& a, const Vec3& b, const Vec3& c) const {
    return zoned_ && (std::max({a.z(), b.z(), c.z()}) < zLow_ || std::min({a.z(), b.z(), c.z()}) > zHigh_);
  }

  const TriangleMesh& mesh_;
  const std::vector<Vec3>& normals_;
  PoissonGrid& grid_;
  const SurfaceMetric& metric_;
  std::uint64_t seed_;
  PieceLink& link_;
  bool zoned_;
  double zLow_ = 0.0, zHigh_ = 0.0;
  std::size_t examined_ = 0;
};

/// The cells of each phase (the keys are phase-major), each phase in brick
/// order: where each phase's keys begin, and per cell its brick key and its
/// first candidate.
struct PhaseTables {
  std::array<std::size_t, PoissonGrid::kPhases + 1> begin{};
  std::array<std::vector<std::uint64_t>, PoissonGrid::kPhases> bricks;
  std::array<std::vector<std::size_t>, PoissonGrid::kPhases> runs;
};

/// From the candidates' sorted phase keys; the phases are independent, so
/// they are built in parallel. O(candidates).
PhaseTables phaseTables(const std::vector<std::uint64_t>& keys, const PoissonGrid& grid) {
  constexpr int kPhases = PoissonGrid::kPhases;
  PhaseTables t;
  for (int p = 0; p <= kPhases; ++p)
    t.begin[p] =
        static_cast<std::size_t>(std::lower_bound(keys.begin(), keys.end(), grid.firstPhaseKey(p)) - keys.begin());
  parallelFor(0, kPhases, [&](std::size_t p0, std::size_t p1) {
    for (std::size_t p = p0; p < p1; ++p)
      for (std::size_t i = t.begin[p]; i < t.begin[p + 1]; ++i)
        if (i == t.begin[p] || keys[i] != keys[i - 1]) {
          t.runs[p].push_back(i);
          t.bricks[p].push_back(grid.brickKeyOfSortKey(grid.cellSortKeyOfPhaseKey(keys[i])));
        }
  });
  return t;
}

/// The union of sorted lists, merged pairwise in parallel. O(n log lists).
std::vector<std::uint64_t> unionOfSorted(std::vector<std::vector<std::uint64_t>> lists) {
  while (lists.size() > 1) {
    std::vector<std::vector<std::uint64_t>> merged((lists.size() + 1) / 2);
    parallelFor(
        0, merged.size(),
        [&](std::size_t m0, std::size_t m1) {
          for (std::size_t m = m0; m < m1; ++m) {
            if (2 * m + 1 == lists.size()) {
              merged[m].swap(lists[2 * m]);
              continue;
            }
            const auto &x = lists[2 * m], &y = lists[2 * m + 1];
            merged[m].reserve(std::max(x.size(), y.size()));
            std::set_union(x.begin(), x.end(), y.begin(), y.end(), std::back_inserter(merged[m]));
          }
        },
        1);
    lists.swap(merged);
  }
  return lists.empty() ? std::vector<std::uint64_t>{} : std::move(lists.front());
}

/// Per phase, the indices of its cells in the cell list.
using PhaseCells = std::array<std::vector<std::uint32_t>, PoissonGrid::kPhases>;

/// The candidate cells, phase after phase, each with its brick in \p grid
/// (whose bricks are set) and its run of candidates; \p byPhase lists them.
BufferVector<CandidateCell> candidateCells(const PhaseTables& phases, const PoissonGrid& grid, PhaseCells& byPhase) {
  constexpr int kPhases = PoissonGrid::kPhases;
  std::array<std::size_t, kPhases + 1> cellBegin{};
  for (int p = 0; p < kPhases; ++p)
    cellBegin[p + 1] = cellBegin[p] + phases.runs[p].size();
  BufferVector<CandidateCell> cells(cellBegin[kPhases]);
  parallelFor(0, kPhases, [&](std::size_t p0, std::size_t p1) {
    for (std::size_t p = p0; p < p1; ++p) {
      const std::vector<std::size_t>& runs = phases.runs[p];
      // The bricks of one phase come in key order: a merge walk finds them.
      std::size_t b = 0;
      for (std::size_t r = 0; r < runs.size(); ++r) {
        while (grid.brickKey(b) != phases.bricks[p][r])
          ++b;
        const std::size_t end = r + 1 < runs.size() ? runs[r + 1] : phases.begin[p + 1];
        cells[cellBegin[p] + r] = {{static_cast<std::int32_t>(b), static_cast<int>(p)}, {-1, 0}, runs[r], end};
        byPhase[p].push_back(static_cast<std::uint32_t>(cellBegin[p] + r));
      }
    }
  });
  return cells;
}

/// The trials of paper Algorithm 1: in trial t every empty cell tries its
/// t-th candidate, phase after phase (cells of one phase never neighbour
/// each other, so they run in parallel); distributed, the samples placed near
/// a peer go to it after each phase. O(trials * cells * neighbours).
void runTrials(int trials, BufferVector<CandidateCell>& cells, PhaseCells& byPhase,
               const BufferVector<Candidate>& candidates, const BufferVector<std::uint32_t>& order, PoissonGrid& grid,
               const SurfaceMetric& metric, PieceLink& link, const Progress& trialProgress) {
  constexpr int kPhases = PoissonGrid::kPhases;
  constexpr std::size_t kPrefetch = 8;
  for (int t = 0; t < trials; ++t) {
    for (int p = 0; p < kPhases; ++p) {
      const auto& phase = byPhase[p];
      link.step([&](std::vector<std::vector<char>>& out) {
        parallelFor(
            0, phase.size(),
            [&](std::size_t i0, std::size_t i1) {
              for (std::size_t i = i0; i < i1; ++i) {
                if (i + kPrefetch < i1) { // candidates lie in triangle order: fetch ahead
                  const CandidateCell& ahead = cells[phase[i + kPrefetch]];
                  if (ahead.begin + static_cast<std::size_t>(t) < ahead.end)
                    __builtin_prefetch(&candidates[order[ahead.begin + static_cast<std::size_t>(t)]]);
                }
                CandidateCell& c = cells[phase[i]];
                const std::size_t k = c.begin + static_cast<std::size_t>(t);
                if (k >= c.end || grid.occupied(c.cell))
                  continue;
                const Candidate& cand = candidates[order[k]];
                const PoissonGrid::Cell last = c.rejectedBy;
                if (last.brick >= 0 && metric.closer(cand.p, cand.triangle, grid.sample(last), grid.tag(last)))
                  continue;
                c.rejectedBy = grid.firstNeighbour(c.cell, [&](const Vec3& q, std::int32_t tq) {
                  return metric.closer(cand.p, cand.triangle, q, tq);
                });
                if (c.rejectedBy.brick < 0)
                  grid.place(c.cell, cand.p, cand.triangle);
              }
            },
            256);
        // The phase's cells were empty when the trial began: the occupied ones are new.
        if (link.distributed())
          for (const std::uint32_t i : phase) {
            const CandidateCell& c = cells[i];
            const std::uint64_t key = grid.brickKey(static_cast<std::size_t>(c.cell.brick));
            if (grid.occupied(c.cell) && link.nearAnyPeer(key))
              link.send(out, key, c.cell.local, grid.sample(c.cell), grid.tag(c.cell));
          }
        if (p + 1 == kPhases)
          trialProgress.report(static_cast<double>(t + 1) / trials);
        return 0u;
      });
      if (link.distributed())
        link.placeReceived(grid);
    }
    // Cells that got a sample or have no candidate left drop out of the later trials.
    parallelFor(0, kPhases, [&](std::size_t p0, std::size_t p1) {
      for (std::size_t p = p0; p < p1; ++p)
        byPhase[p].erase(std::remove_if(byPhase[p].begin(), byPhase[p].end(),
                                        [&](std::uint32_t c) {
                                          return grid.occupied(cells[c].cell) ||
                                                 cells[c].begin + static_cast<std::size_t>(t) + 1 >= cells[c].end;
                                        }),
                         byPhase[p].end());
    });
  }
}

/// The slab's samples (all of them for one piece) into \p result, in brick
/// order, with the other pieces' samples next to the slab when there are
/// pieces (the Volume array needs them).
void collectSamples(const PoissonGrid& grid, const PieceLink& link, int pieces, SurfaceSamples& result) {
  const std::uint64_t firstKey = PoissonGrid::layerKey(link.firstLayer());
  const std::uint64_t lastKey = PoissonGrid::layerKey(link.lastLayer());
  result.positions.reserve(result.stats.afterFill);
  grid.forEachSample(firstKey, lastKey, [&](const Vec3& p, std::int32_t tri, std::uint64_t, int) {
    result.positions.push_back(p);
    result.triangles.push_back(tri);
  });
  if (pieces > 1) {
    // The other pieces' samples next to the slab (all of them when this
    // process sampled everything).
    const std::int64_t reach = link.distributed() ? SurfaceSamples::kNeighbourLayers : grid.brickLayers();
    link.collectNeighbours(grid, reach, result.neighboursBefore, result.neighboursAfter);
  }
}

} // namespace

std::vector<std::string> validateOptions(const SurfaceOptions& o) {
  std::vector<std::string> warnings;
  resolveLength(o.minimumDistance, Box3(Vec3::Zero(), Vec3::Ones()),
                "MinimumDistance"); // sign and finiteness; 0 = automatic
  requirePositive("Density", o.density);
  requireAtLeast("Trials", o.trials, 1);
  requireInRange("DistanceNorm", static_cast<long long>(o.norm), 0, 1);
  checkThreads("NumberOfThreads", o.threads, warnings);
  validateOptions(o.preparation);
  requireInRange("OutputFrame", static_cast<long long>(o.outputFrame), 0, 1);
  requireAtLeast("number of pieces", o.pieces, 1);
  requireInRange("piece", o.piece, 0, o.pieces - 1);
  return warnings;
}

SurfaceSamples sampleSurface(const TriangleMesh& input, const SurfaceOptions& options, const Progress& progress) {
  validateOptions(options);
  const PreparedMesh prepared = prepareMesh(input, options.preparation);
  const TriangleMesh& mesh = prepared.mesh;
  const double d = resolveLength(options.minimumDistance, mesh.bounds(), "MinimumDistance");

  SurfaceSamples result;
  result.toPrepared = prepared.toPrepared;
  result.minimumDistance = d;

  std::vector<double> areas(mesh.triangles.size());
  std::vector<Vec3> normals(mesh.triangles.size());
  double area = 0.0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    areas[t] = mesh.triangleArea(t);
    area += areas[t];
    normals[t] = mesh.unitNormal(t);
  }
  if (!(area > 0.0))
    throw InvalidInput("the mesh has no surface area");
  result.stats.area = area;

  constexpr double kPi = 3.14159265358979323846;
  const double wanted = std::ceil(options.density * area / (kPi * d * d));
  // A d-separated set on the surface holds at most about one sample per
  // sqrt(3)/2 d^2 (the hexagonal packing of discs of diameter d).
  const double samples = area / (0.5 * std::sqrt(3.0) * d * d);
  const std::string what = describeLength("MinimumDistance", d, prepared.toPrepared) + " on a surface of area " +
                           formatNumber(area) + " (prepared frame) gives about " + formatNumber(wanted) +
                           " candidates (Density " + formatNumber(options.density) + ") and up to " +
                           formatNumber(samples) + " samples";
  if (wanted > kMaximumCandidates)
    throw LimitExceeded(what + ", more than the " + formatNumber(kMaximumCandidates) +
                        " candidates the sampler can index; raise MinimumDistance or lower Density");
  const SurfaceMetric metric(options.norm, normals, d);
  PoissonGrid grid(mesh.bounds(), d);
  PieceLink link(options.piece, options.pieces, options.exchange, grid.brickLayers(),
                 options.pieces > 1 ? surfaceLayerWork(grid, mesh, areas) : std::vector<double>{}, kGhostLayers);

  // Distributed (link.distributed()): this piece tries the candidates of its
  // slab's cells only, in the same phases and trials; after each phase it
  // sends the samples it placed within kGhostLayers layers of a peer's slab to
  // that peer, which places them in its ghost bricks before the next phase.
  // A cell's test then sees exactly the samples it sees in a one-piece run,
  // so the slab's samples are the one-piece run's. The fill pass does the same
  // for its darts; its gap search needs every sample within about 14 d of the
  // sub-triangles that decide a gap point of the slab (the sub-triangles no
  // sample set can cover are at most 6 d across, and reach d beyond their
  // spread), hence kGhostLayers layers of sqrt(3) d.
  withThreads(options.threads, [&] {
    const auto t0 = Clock::now();
    std::vector<std::uint64_t> keys;
    BufferVector<std::uint32_t> order;
    BufferVector<Candidate> candidates;
    PhaseTables phases;
    std::vector<std::uint64_t> bricks;
    // First step: the candidates and bricks of this piece; the bricks near a
    // peer go to it, which makes them as ghost bricks.
    link.step([&](std::vector<std::vector<char>>& out) {
      checkMemory(what + ", which",
                  link.share() * (wanted * kBytesPerCandidate +
                                  samples * (kBytesPerSample + static_cast<double>(options.extraBytesPerSample))),
                  options.memoryLimit);
      candidates = generateCandidates(mesh, areas, area, wanted, options.seed, grid, keys, order, link);
      progress.report(0.2);

      phases = phaseTables(keys, grid);
      bricks = unionOfSorted(std::vector<std::vector<std::uint64_t>>(phases.bricks.begin(), phases.bricks.end()));
      if (link.distributed())
        for (const std::uint64_t key : bricks)
          link.sendKey(out, key);
      return 0u;
    });
    if (link.distributed()) {
      const std::vector<std::uint64_t> ghosts = link.receivedKeys();
      bricks.insert(bricks.end(), ghosts.begin(), ghosts.end());
    }
    grid.setBricks(std::move(bricks));

    PhaseCells byPhase;
    BufferVector<CandidateCell> cells = candidateCells(phases, grid, byPhase);
    std::vector<std::uint64_t>().swap(keys);
    result.stats.candidates = candidates.size();
    result.stats.cells = cells.size();
    progress.report(0.25);

    // Algorithm 1: in trial t every empty cell tries its t-th candidate.
    runTrials(options.trials, cells, byPhase, candidates, order, grid, metric, link,
              progress.sub(0.25, options.fillGaps ? 0.6 : 0.95));
    BufferVector<Candidate>().swap(candidates);
    const std::uint64_t firstKey = PoissonGrid::layerKey(link.firstLayer());
    const std::uint64_t lastKey = PoissonGrid::layerKey(link.lastLayer());
    const auto ownSamples = [&] {
      std::size_t n = 0;
      grid.forEachSample(firstKey, lastKey, [&](const Vec3&, std::int32_t, std::uint64_t, int) { ++n; });
      return n;
    };
    result.stats.afterTrials = ownSamples();
    result.stats.secondsTrials = secondsSince(t0);

    if (options.fillGaps) {
      const auto t1 = Clock::now();
      GapFiller filler(mesh, normals, grid, metric, options.seed, link);
      result.stats.fillRounds = filler.run(progress.sub(0.6, 0.95));
      result.stats.fillPieceVisits = filler.examined();
      result.stats.secondsFill = secondsSince(t1);
    }
    result.stats.afterFill = ownSamples();

    collectSamples(grid, link, options.pieces, result);
  });
  result.stats.exchangeSteps = link.steps();
  result.stats.exchangeBuffers = link.buffers();
  result.stats.exchangeBytes = link.bytes();
  result.stats.ghostSamples = link.received();
  result.firstLayer = link.firstLayer();
  result.layers = link.lastLayer() - link.firstLayer();
  result.peers = link.peers();

  const bool prepared_frame = options.outputFrame == OutputFrame::Prepared;
  result.normals.reserve(result.triangles.size());
  for (std::int32_t t : result.triangles)
    result.normals.push_back(prepared_frame ? normals[t] : input.unitNormal(t));
  mapToFrame(result.positions, prepared.toPrepared, options.outputFrame);
  mapToFrame(result.neighboursBefore, prepared.toPrepared, options.outputFrame);
  mapToFrame(result.neighboursAfter, prepared.toPrepared, options.outputFrame);
  // Pairwise distances in the input frame are at least d / (largest scale factor).
  result.radius = prepared_frame ? d : d / prepared.toPrepared.scale.maxCoeff();
  progress.report(1.0);
  return result;
}

} // namespace leaven

#include "sampling/GridClassification.h"

#include "sampling/GridFarDistances.h"
#include "support/Parallel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

namespace leaven::grid {

namespace {

struct Counters {
  std::uint64_t bandBricks = 0, evaluated = 0, groups = 0, fieldSigns = 0, exactSigns = 0;
  std::uint64_t farPoints = 0, farEvaluations = 0;
  void add(const Counters& o) {
    bandBricks += o.bandBricks;
    evaluated += o.evaluated;
    groups += o.groups;
    fieldSigns += o.fieldSigns;
    exactSigns += o.exactSigns;
    farPoints += o.farPoints;
    farEvaluations += o.farEvaluations;
  }
};

/// Decides the points of one brick for each surface; reusable scratch.
class BrickWorker {
public:
  /// With \p distances, run() also gives the mesh's exact signed distance of
  /// the points that pass (distances()).
  BrickWorker(const LatticeLayout& lattice, const BrickGrid& bricks, const std::vector<Surface>& surfaces,
              const VolumeDomain& domain, const std::vector<std::vector<Neighbour>>& neighbours, double clearance,
              double band, bool signOnly, bool distances)
      : lattice_(lattice), bricks_(bricks), surfaces_(surfaces), domain_(domain), neighbours_(neighbours),
        clearance_(clearance), band_(band), signOnly_(signOnly), distances_(distances),
        far_(lattice, *surfaces.front().triangles, surfaces.front().field->exact()) {}

  /// Fills alive() (one byte per point of the brick) with the decisions.
  /// Returns false when no point of the brick passes.
  bool run(std::size_t brickId, Counters& n) {
    if (!classify(brickId, n))
      return false;
    if (distances_)
      signedDistances(n);
    return true;
  }

  /// The signed distances to the mesh of the brick's passing points, in local order (distances only).
  std::vector<double>& distances() { return sd_; }

  /// Every point of the brick passes (alive() is then not filled).
  bool all() const { return all_; }
  const std::vector<std::uint8_t>& alive() const { return alive_; }
  const Block& brick() const { return brick_; }
  std::size_t localIndex(std::int64_t i, std::int64_t j, std::int64_t k, int m) const {
    return static_cast<std::size_t>(
        (((k - brick_.lo[2]) * dims_[1] + (j - brick_.lo[1])) * dims_[0] + (i - brick_.lo[0])) * lattice_.sites + m);
  }

private:
  bool classify(std::size_t brickId, Counters& n) {
    brick_ = bricks_.block(lattice_, brickId);
    brickId_ = brickId;
    for (int a = 0; a < 3; ++a)
      dims_[a] = brick_.cells(a);
    points_ = static_cast<std::size_t>(brick_.cellCount()) * static_cast<std::size_t>(lattice_.sites);
    const Box3 box = siteBox(lattice_, brick_);
    const bool invert = domain_.options().invert;
    if (invert && !intersects(domain_.wallBox(), box))
      return false;
    all_ = true; // alive_ is filled only once a point fails
    if (invert && !containsBox(domain_.wallBox(), box)) {
      materialize();
      forEachPoint(brick_, [&](std::size_t idx, const Vec3& p) {
        if (!containsPoint(domain_.wallBox(), p))
          alive_[idx] = 0;
      });
    }
    if (distances_)
      meshDistance_.assign(points_, -1.0); // unknown
    for (const Surface& s : surfaces_)
      if (!surfacePass(s, box, n))
        return false;
    return true;
  }

  /// sd_ for the passing points: the band's exact distances where the mesh
  /// pass found them, FarDistances for the others; negative where the mesh's
  /// inside is wanted (the points that pass are then inside).
  void signedDistances(Counters& n) {
    need_.assign(points_, 0);
    std::size_t count = 0, far = 0;
    for (std::size_t idx = 0; idx < points_; ++idx)
      if (all_ || alive_[idx]) {
        ++count;
        if (meshDistance_[idx] < 0.0) {
          need_[idx] = 1;
          ++far;
        }
      }
    if (far > 0) {
      const std::uint64_t before = far_.evaluations();
      far_.run(brick_, need_, meshDistance_);
      n.farPoints += far;
      n.farEvaluations += far_.evaluations() - before;
    }
    const double sign = surfaces_.front().wantInside ? -1.0 : 1.0;
    sd_.clear();
    sd_.reserve(count);
    for (std::size_t idx = 0; idx < points_; ++idx)
      if (all_ || alive_[idx])
        sd_.push_back(sign * meshDistance_[idx]);
  }

  enum : std::uint8_t { kFar = 1, kNear = 2 }; // d > band / d <= band known exactly

  template <class F> void forEachPoint(const Block& b, F&& f) const {
    for (std::int64_t k = b.lo[2]; k < b.hi[2]; ++k)
      for (std::int64_t j = b.lo[1]; j < b.hi[1]; ++j)
        for (std::int64_t i = b.lo[0]; i < b.hi[0]; ++i)
          for (int m = 0; m < lattice_.sites; ++m)
            f(localIndex(i, j, k, m), lattice_.position(i, j, k, m));
  }

  bool passes(const Surface& s, int sign) const { return s.wantInside ? sign < 0 : sign > 0; }

  void materialize() {
    if (all_) {
      alive_.assign(points_, 1);
      all_ = false;
    }
  }

  /// The side of a surface-free point or box centre: the SDF where its value
  /// is farther from 0 than its bound, else the robust sign.
  int freeSign(const Surface& s, const Vec3& p, Counters& n) const {
    if (s.field->isExact()) {
      ++n.exactSigns;
      return s.field->exactInside(p) ? -1 : 1;
    }
    double e = 0.0;
    const double v = s.field->valueAndBound(p, e);
    if (std::abs(v) > e) {
      ++n.fieldSigns;
      return v < 0.0 ? -1 : 1;
    }
    ++n.exactSigns;
    return s.field->exactInside(p) ? -1 : 1;
  }

  /// The side of a point whose closest point is known: the pseudonormal test
  /// the field's exact sign uses (0 when the field signs by winding number).
  int closestSign(const Surface& s, std::size_t idx, const Vec3& p) {
    if (sign_[idx] != 0 || state_[idx] != kNear || tri_[idx] < 0 || !s.pseudoNormals())
      return sign_[idx];
    const Vec3& q = closest_[idx];
    const Triangle& tri = (*s.triangles)[tri_[idx]];
    // Inside the face the pseudonormal is the face normal (the same unit vector).
    const Vec3 normal = interior_[idx] ? tri.normal : s.data->normals->at(*s.mesh, tri.id, q);
    sign_[idx] = s.data->orientation * (p - q).dot(normal) < 0.0 ? -1 : 1;
    return sign_[idx];
  }

  /// Applies surface \p s to the brick; false when nothing survives.
  bool surfacePass(const Surface& s, const Box3& box, Counters& n) {
    if (s.wantInside && !intersects(s.quick, box))
      return false;
    if (!s.wantInside && !intersects(s.quick, box))
      return true;
    const std::uint32_t b0 = s.binStart[brickId_], b1 = s.binStart[brickId_ + 1];
    if (b0 == b1) // the brick and band around it are free of this surface: one side
      return passes(s, freeSign(s, box.center(), n));
    ++n.bandBricks;
    materialize();
    sign_.assign(points_, 0);
    state_.assign(points_, 0);
    dist_.resize(points_);
    tri_.resize(points_);
    closest_.resize(points_);
    interior_.resize(points_);
    groups_.clear();
    cand_.assign(s.bins.begin() + b0, s.bins.begin() + b1);
    visit(s, brick_, 0, cand_.size(), n); // the brick's list: a superset for its site box
    resolveGroups(s, n);
    bool any = false;
    const bool mesh = distances_ && &s == &surfaces_.front();
    forEachIndex(brick_, [&](std::size_t idx, std::int64_t i, std::int64_t j, std::int64_t k, int m) {
      if (!alive_[idx])
        return;
      if (mesh && state_[idx] == kNear)
        meshDistance_[idx] = dist_[idx]; // exact: the point's candidate list was complete
      const bool distanceOk = signOnly_ || state_[idx] == kFar || dist_[idx] >= clearance_;
      alive_[idx] =
          distanceOk && passes(s, sign_[idx] != 0 ? sign_[idx] : closestSign(s, idx, lattice_.position(i, j, k, m)));
      any |= alive_[idx] != 0;
    });
    return any;
  }

  /// Candidates cand_[cb, ce) are those that may come within band of block b's points.
  void visit(const Surface& s, const Block& b, std::size_t cb, std::size_t ce, Counters& n) {
    if (ce == cb) { // no triangle within band of the block: one side, to be found
      forEachIndex(b, [&](std::size_t idx, std::int64_t, std::int64_t, std::int64_t, int) {
        state_[idx] = kFar;
        dist_[idx] = band_;
      });
      groups_.push_back({b, false, band_, 0, Vec3::Zero()});
      return;
    }
    if (b.cellCount() * lattice_.sites <= kLeafPoints || b.cellCount() == 1) {
      evaluateLeaf(s, b, cb, ce, n);
      return;
    }
    // Split the axes at least half as long as the longest (physically).
    const BlockSplit halves(lattice_, b);
    const Block(&child)[8] = halves.child;
    const bool(&exists)[8] = halves.exists;
    const bool(&split)[3] = halves.split;
    Box3 childBox[8];
    for (int c = 0; c < 8; ++c)
      if (exists[c])
        childBox[c] = siteBox(lattice_, child[c]);
    // One pass over the candidates hands each to the children it may reach.
    const std::vector<Triangle>& tris = *s.triangles;
    const double band2 = band_ * band_;
    const std::size_t base = cand_.size();
    std::size_t count[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    mask_.resize(std::max(mask_.size(), ce));
    for (std::size_t k = cb; k < ce; ++k) {
      const Triangle& tri = tris[cand_[k]];
      double gap[3][2];
      for (int a = 0; a < 3; ++a)
        for (int side = 0; side < 2; ++side) {
          const Box3& cbx = childBox[side ? (1 << a) * split[a] : 0];
          const double g = std::max({0.0, tri.box.min()[a] - cbx.max()[a], cbx.min()[a] - tri.box.max()[a]});
          gap[a][side] = g * g;
        }
      std::uint8_t m = 0;
      for (int c = 0; c < 8; ++c) {
        if (!exists[c])
          continue;
        const double d2 = gap[0][c & 1] + gap[1][(c >> 1) & 1] + gap[2][(c >> 2) & 1];
        if (d2 > band2)
          continue;
        const Vec3 centre = childBox[c].center(), half = 0.5 * childBox[c].sizes();
        if (std::abs(tri.normal.dot(centre) - tri.offset) - tri.absNormal.dot(half) > band_)
          continue;
        m |= std::uint8_t(1u << c);
        ++count[c];
      }
      mask_[k] = m;
    }
    std::size_t start[8];
    std::size_t total = base;
    for (int c = 0; c < 8; ++c) {
      start[c] = total;
      total += count[c];
    }
    cand_.resize(total);
    std::size_t fill[8];
    std::copy(start, start + 8, fill);
    for (std::size_t k = cb; k < ce; ++k)
      for (std::uint8_t m = mask_[k]; m; m &= static_cast<std::uint8_t>(m - 1)) {
        const int c = __builtin_ctz(m);
        cand_[fill[c]++] = cand_[k];
      }
    for (int c = 0; c < 8; ++c)
      if (exists[c])
        visit(s, child[c], start[c], start[c] + count[c], n);
    cand_.resize(base);
  }

  template <class F> void forEachIndex(const Block& b, F&& f) const {
    for (std::int64_t k = b.lo[2]; k < b.hi[2]; ++k)
      for (std::int64_t j = b.lo[1]; j < b.hi[1]; ++j)
        for (std::int64_t i = b.lo[0]; i < b.hi[0]; ++i)
          for (int m = 0; m < lattice_.sites; ++m)
            f(localIndex(i, j, k, m), i, j, k, m);
  }

  /// Exact distance of each point of a small block over its candidates,
  /// nearest candidates (by bounding box) first so the others are skipped.
  void evaluateLeaf(const Surface& s, const Block& b, std::size_t cb, std::size_t ce, Counters& n) {
    const std::vector<Triangle>& tris = *s.triangles;
    const Box3 box = siteBox(lattice_, b);
    order_.clear();
    for (std::size_t k = cb; k < ce; ++k)
      order_.push_back({squaredDistance(tris[cand_[k]].box, box), cand_[k]});
    std::sort(order_.begin(), order_.end(),
              [](const std::pair<double, std::int32_t>& x, const std::pair<double, std::int32_t>& y) { return x < y; });
    leaf_.clear();
    for (const auto& o : order_)
      leaf_.push_back({o.first, tris[o.second].box, o.second});
    // A point closer than the clearance fails whatever its side: stop at the first such triangle.
    const double failBelow = signOnly_ ? -1.0 : clearance_ * clearance_;
    std::int32_t previous = -1; // the last point's closest triangle: usually this one's too
    forEachPoint(b, [&](std::size_t idx, const Vec3& p) {
      ++n.evaluated;
      double best = band_ * band_;
      std::int32_t bestTri = -1;
      ClosestOnTriangle bestPoint;
      if (previous >= 0 && squaredDistance(tris[previous].box, p) <= best) {
        const ClosestOnTriangle c = closest(p, tris[previous]);
        if (c.squaredDistance <= best) {
          best = c.squaredDistance;
          bestTri = previous;
          bestPoint = c;
        }
      }
      for (const LeafCandidate& c : leaf_) {
        if (best < failBelow)
          break;
        if (c.bound > best) // this and every later candidate are farther from the block
          break;
        if (squaredDistance(c.box, p) > best)
          continue;
        if (c.triangle == previous)
          continue;
        const ClosestOnTriangle q = closest(p, tris[c.triangle]);
        // Ties keep the earlier triangle: the order is fixed, so is the result.
        if (q.squaredDistance < best || (bestTri < 0 && q.squaredDistance <= best)) {
          best = q.squaredDistance;
          bestTri = c.triangle;
          bestPoint = q;
        }
      }
      previous = bestTri;
      if (bestTri < 0) { // farther than band from the surface
        state_[idx] = kFar;
        dist_[idx] = band_;
        groups_.push_back({b, true, band_, idx, p});
        return;
      }
      state_[idx] = kNear;
      dist_[idx] = std::sqrt(best);
      if (best < failBelow) { // fails; its closest point is not known (nor needed)
        tri_[idx] = -1;
        return;
      }
      tri_[idx] = bestTri;
      closest_[idx] = bestPoint.point;
      interior_[idx] = bestPoint.faceInterior;
      // With winding-number signs a point whose side matters finds it from neighbours.
      if (!s.pseudoNormals())
        groups_.push_back({b, true, dist_[idx], idx, p});
    });
  }

  struct LeafCandidate {
    double bound; // squared distance between the triangle's box and the block's
    Box3 box;     // the triangle's, copied for locality
    std::int32_t triangle;
  };

  struct Group {
    Block block;       // a surface-free block, or (single) the block holding the point
    bool single;       // one point
    double radius;     // every point of the group is at least this far from the surface
    std::size_t point; // single: its local index
    Vec3 position;     // single: its position
  };

  /// Gives each group a side: that of a point whose surface-free ball meets
  /// the group's (in the neighbouring cells); else the SDF or the robust sign.
  void resolveGroups(const Surface& s, Counters& n) {
    n.groups += groups_.size();
    done_.assign(groups_.size(), 0);
    auto propagate = [&] {
      for (bool progress = true; progress;) {
        progress = false;
        for (std::size_t g = 0; g < groups_.size(); ++g) {
          if (done_[g])
            continue;
          const int found = groups_[g].single ? pointNeighbourSign(s, groups_[g]) : blockNeighbourSign(s, groups_[g]);
          if (found != 0) {
            assign(groups_[g], found);
            done_[g] = 1;
            progress = true;
          }
        }
      }
    };
    propagate();
    // A group no known side reaches (a component of its own in this brick):
    // decide it directly, then let its side spread.
    for (std::size_t g = 0; g < groups_.size(); ++g)
      if (!done_[g]) {
        const Group& gr = groups_[g];
        assign(gr, freeSign(s, gr.single ? gr.position : siteBox(lattice_, gr.block).center(), n));
        done_[g] = 1;
        propagate();
      }
  }

  void assign(const Group& g, int sign) {
    if (g.single)
      sign_[g.point] = static_cast<std::int8_t>(sign);
    else
      forEachPoint(g.block, [&](std::size_t idx, const Vec3&) { sign_[idx] = static_cast<std::int8_t>(sign); });
  }

  /// A known side among points within reach: the balls of radius (group
  /// radius) around the group and (distance bound) around the point overlap.
  int signIfReaching(const Surface& s, std::int64_t i, std::int64_t j, std::int64_t k, int m, const Box3& box,
                     double radius) {
    if (i < brick_.lo[0] || i >= brick_.hi[0] || j < brick_.lo[1] || j >= brick_.hi[1] || k < brick_.lo[2] ||
        k >= brick_.hi[2])
      return 0;
    const std::size_t idx = localIndex(i, j, k, m);
    if (state_[idx] == 0)
      return 0;
    const Vec3 p = lattice_.position(i, j, k, m);
    const double reach = radius + dist_[idx];
    if (!(squaredDistance(box, p) < reach * reach))
      return 0;
    return closestSign(s, idx, p);
  }

  int pointNeighbourSign(const Surface& s, const Group& g) {
    const std::size_t cell = g.point / static_cast<std::size_t>(lattice_.sites);
    const int m = static_cast<int>(g.point % static_cast<std::size_t>(lattice_.sites));
    const std::int64_t i = brick_.lo[0] + static_cast<std::int64_t>(cell % static_cast<std::size_t>(dims_[0]));
    const std::int64_t j = brick_.lo[1] + static_cast<std::int64_t>((cell / static_cast<std::size_t>(dims_[0])) %
                                                                    static_cast<std::size_t>(dims_[1]));
    const std::int64_t k =
        brick_.lo[2] + static_cast<std::int64_t>(cell / static_cast<std::size_t>(dims_[0] * dims_[1]));
    const Box3 box(g.position, g.position);
    for (const Neighbour& nb : neighbours_[m])
      if (const int found = signIfReaching(s, i + nb.di, j + nb.dj, k + nb.dk, nb.site, box, g.radius))
        return found;
    return 0;
  }

  /// Scans the layer of cells just outside each face of the block.
  int blockNeighbourSign(const Surface& s, const Group& g) {
    const Box3 box = siteBox(lattice_, g.block);
    for (int a = 0; a < 3; ++a)
      for (int side = 0; side < 2; ++side) {
        Block layer = g.block;
        layer.lo[a] = side ? g.block.hi[a] : g.block.lo[a] - 1;
        layer.hi[a] = layer.lo[a] + 1;
        for (std::int64_t k = layer.lo[2]; k < layer.hi[2]; ++k)
          for (std::int64_t j = layer.lo[1]; j < layer.hi[1]; ++j)
            for (std::int64_t i = layer.lo[0]; i < layer.hi[0]; ++i)
              for (int m = 0; m < lattice_.sites; ++m)
                if (const int found = signIfReaching(s, i, j, k, m, box, g.radius))
                  return found;
      }
    return 0;
  }

  const LatticeLayout& lattice_;
  const BrickGrid& bricks_;
  const std::vector<Surface>& surfaces_;
  const VolumeDomain& domain_;
  const std::vector<std::vector<Neighbour>>& neighbours_;
  const double clearance_, band_;
  const bool signOnly_, distances_;
  FarDistances far_;
  std::vector<double> meshDistance_; // distances only: per point, the exact distance to the mesh or -1
  std::vector<std::uint8_t> need_;
  std::vector<double> sd_;

  Block brick_{};
  std::size_t brickId_ = 0;
  std::int64_t dims_[3] = {0, 0, 0};
  std::size_t points_ = 0;
  bool all_ = true;
  std::vector<std::uint8_t> alive_, state_;
  std::vector<std::int8_t> sign_;
  std::vector<double> dist_;
  std::vector<std::int32_t> tri_;
  std::vector<Vec3> closest_;
  std::vector<std::uint8_t> interior_;
  std::vector<std::int32_t> cand_;
  std::vector<LeafCandidate> leaf_;
  std::vector<std::pair<double, std::int32_t>> order_;
  std::vector<std::uint8_t> mask_;
  std::vector<Group> groups_;
  std::vector<char> done_;
};

/// ORs bits [from, to) into a row whose words neighbouring bricks share.
void setBits(std::uint64_t* row, std::int64_t from, std::int64_t to) {
  for (std::int64_t w = from / 64; w <= (to - 1) / 64; ++w) {
    const std::int64_t a0 = std::max(from, w * 64) - w * 64, a1 = std::min(to, w * 64 + 64) - w * 64;
    const std::uint64_t mask = a1 - a0 == 64 ? ~std::uint64_t(0) : ((std::uint64_t(1) << (a1 - a0)) - 1) << a0;
    __atomic_fetch_or(row + w, mask, __ATOMIC_RELAXED);
  }
}

/// Writes a brick's decisions into the bitset (atomic OR: words are shared).
void storeBrick(const LatticeLayout& lattice, const BrickWorker& worker, std::vector<std::uint64_t>& bits) {
  const Block& b = worker.brick();
  auto row = [&](std::int64_t j, std::int64_t k) {
    return bits.data() + static_cast<std::size_t>(k * lattice.count[1] + j) * lattice.wordsPerRow;
  };
  if (worker.all()) { // whole rows of bits [lo * M, hi * M)
    for (std::int64_t k = b.lo[2]; k < b.hi[2]; ++k)
      for (std::int64_t j = b.lo[1]; j < b.hi[1]; ++j)
        setBits(row(j, k), b.lo[0] * lattice.sites, b.hi[0] * lattice.sites);
    return;
  }
  const auto& alive = worker.alive();
  for (std::int64_t k = b.lo[2]; k < b.hi[2]; ++k)
    for (std::int64_t j = b.lo[1]; j < b.hi[1]; ++j) {
      std::uint64_t* r = row(j, k);
      std::uint64_t word = 0;
      std::int64_t wordIndex = -1;
      for (std::int64_t i = b.lo[0]; i < b.hi[0]; ++i)
        for (int m = 0; m < lattice.sites; ++m) {
          if (!alive[worker.localIndex(i, j, k, m)])
            continue;
          const std::int64_t bit = i * lattice.sites + m;
          if (bit / 64 != wordIndex) {
            if (wordIndex >= 0)
              __atomic_fetch_or(r + wordIndex, word, __ATOMIC_RELAXED);
            wordIndex = bit / 64;
            word = 0;
          }
          word |= std::uint64_t(1) << (bit % 64);
        }
      if (wordIndex >= 0)
        __atomic_fetch_or(r + wordIndex, word, __ATOMIC_RELAXED);
    }
}

} // namespace

void classifyPointByPoint(const LatticeLayout& lattice, const VolumeDomain& domain, std::vector<std::uint64_t>& bits,
                          const Progress& progress) {
  parallelForWithProgress(
      static_cast<std::size_t>(lattice.rows()),
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t r = begin; r < end; ++r) {
          const std::int64_t j = static_cast<std::int64_t>(r) % lattice.count[1];
          const std::int64_t k = static_cast<std::int64_t>(r) / lattice.count[1];
          std::uint64_t* row = bits.data() + r * static_cast<std::size_t>(lattice.wordsPerRow);
          for (std::int64_t i = 0; i < lattice.count[0]; ++i)
            for (int m = 0; m < lattice.sites; ++m)
              if (domain.contains(lattice.position(i, j, k, m))) {
                const std::int64_t bit = i * lattice.sites + m;
                row[bit / 64] |= std::uint64_t(1) << (bit % 64);
              }
        }
      },
      progress, 16);
}

void classifyBricks(const LatticeLayout& lattice, const BrickGrid& bricks, const std::vector<Surface>& surfaces,
                    const VolumeDomain& domain, double clearance, double band, bool signOnly,
                    std::vector<std::uint64_t>& bits, std::vector<std::vector<double>>* distances,
                    VolumeGridSamples::Stats& st, const Progress& progress) {
  const auto neighbours = nearestNeighbours(lattice);
  std::mutex mutex;
  Counters total;
  parallelForWithProgress(
      bricks.size(),
      [&](std::size_t begin, std::size_t end) {
        BrickWorker worker(lattice, bricks, surfaces, domain, neighbours, clearance, band, signOnly,
                           distances != nullptr);
        Counters n;
        for (std::size_t id = begin; id < end; ++id) {
          if (!worker.run(id, n))
            continue;
          storeBrick(lattice, worker, bits);
          if (distances)
            (*distances)[id] = std::move(worker.distances());
        }
        std::lock_guard<std::mutex> lock(mutex);
        total.add(n);
      },
      progress, 8); // a chunk of bricks shares one worker's scratch
  st.bricks = bricks.size();
  st.bandBricks = total.bandBricks;
  st.exactDistances = total.evaluated;
  st.freeGroups = total.groups;
  st.fieldSigns = total.fieldSigns;
  st.exactSigns = total.exactSigns;
  st.farDistances = total.farPoints;
  st.farEvaluations = total.farEvaluations;
}

} // namespace leaven::grid

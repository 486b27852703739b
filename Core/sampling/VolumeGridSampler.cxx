#include "sampling/VolumeGridSampler.h"

#include "support/Errors.h"
#include "sampling/LatticeSlabs.h"
#include "support/Memory.h"
#include "support/Parallel.h"
#include "distance/ClosestPoint.h"
#include "distance/SdfSign.h"
#include "sdf/SignedDistanceField.h"
#include "support/Validation.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <string>

namespace leaven {

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

constexpr std::int64_t kBrickCells = 16; // brick edge, in cells
constexpr int kLeafPoints = 8;            // blocks with at most this many points are evaluated point by point

// ------------------------------------------------------------------ lattice

/// The lattice laid over the sampling box. Cells are indexed locally from 0
/// (global index = first + local). The bitset holds one bit per lattice point,
/// rows of wordsPerRow words per (j, k) line of cells, M = sites bits per cell.
struct LatticeLayout {
  LatticeGeometry geometry;
  Vec3 anchor = Vec3::Zero();
  std::int64_t first[3] = {0, 0, 0};
  std::int64_t count[3] = {0, 0, 0};
  int sites = 1;
  std::int64_t wordsPerRow = 0;
  Vec3 siteMin = Vec3::Zero(), siteMax = Vec3::Zero(); // component-wise extremes of the site fractions

  std::uint64_t rows() const { return static_cast<std::uint64_t>(count[1]) * static_cast<std::uint64_t>(count[2]); }
  /// anchor + (index + fraction) * cell, never accumulated; monotone in c and f.
  double coordinate(int axis, std::int64_t c, double f) const {
    return anchor[axis] + (static_cast<double>(first[axis] + c) + f) * geometry.cell[axis];
  }
  Vec3 position(std::int64_t i, std::int64_t j, std::int64_t k, int m) const {
    const Vec3& s = geometry.sites[m];
    return Vec3(coordinate(0, i, s.x()), coordinate(1, j, s.y()), coordinate(2, k, s.z()));
  }
};

/// A box of cells [lo, hi) (local indices).
struct Block {
  std::int64_t lo[3];
  std::int64_t hi[3];
  std::int64_t cells(int a) const { return hi[a] - lo[a]; }
  std::int64_t cellCount() const { return cells(0) * cells(1) * cells(2); }
};

/// How a block is split: the axes at least half as long as the longest
/// (physically) are halved. child[c] for c in [0, 8) (bit a: the upper half
/// along axis a) exists only when every upper bit lies on a split axis;
/// split[a] says which axes are split.
struct BlockSplit {
  Block child[8];
  bool exists[8];
  bool split[3];

  BlockSplit(const LatticeLayout& lattice, const Block& b) {
    double longest = 0.0;
    for (int a = 0; a < 3; ++a)
      longest = std::max(longest, static_cast<double>(b.cells(a)) * lattice.geometry.cell[a]);
    for (int a = 0; a < 3; ++a)
      split[a] = b.cells(a) > 1 && 2.0 * static_cast<double>(b.cells(a)) * lattice.geometry.cell[a] >= longest;
    for (int c = 0; c < 8; ++c) {
      child[c] = b;
      exists[c] = true;
      for (int a = 0; a < 3; ++a) {
        const bool upper = (c >> a) & 1;
        if (!split[a]) {
          exists[c] = exists[c] && !upper;
          continue;
        }
        const std::int64_t mid = b.lo[a] + b.cells(a) / 2;
        (upper ? child[c].lo[a] : child[c].hi[a]) = mid;
      }
    }
  }
};

/// The box spanned by a block's lattice points (contains every computed position).
Box3 siteBox(const LatticeLayout& lattice, const Block& b) {
  return Box3(Vec3(lattice.coordinate(0, b.lo[0], lattice.siteMin.x()), lattice.coordinate(1, b.lo[1], lattice.siteMin.y()),
                   lattice.coordinate(2, b.lo[2], lattice.siteMin.z())),
              Vec3(lattice.coordinate(0, b.hi[0] - 1, lattice.siteMax.x()), lattice.coordinate(1, b.hi[1] - 1, lattice.siteMax.y()),
                   lattice.coordinate(2, b.hi[2] - 1, lattice.siteMax.z())));
}
/// The box of a block's cells (contains its site box).
Box3 cellBox(const LatticeLayout& lattice, const Block& b) {
  return Box3(Vec3(lattice.coordinate(0, b.lo[0], 0.0), lattice.coordinate(1, b.lo[1], 0.0), lattice.coordinate(2, b.lo[2], 0.0)),
              Vec3(lattice.coordinate(0, b.hi[0], 0.0), lattice.coordinate(1, b.hi[1], 0.0), lattice.coordinate(2, b.hi[2], 0.0)));
}


// ------------------------------------------------------------ the surfaces

struct Triangle {
  Box3 box;        // what the filters read first
  Vec3 normal;     // unit
  Vec3 absNormal;  // |normal| per component
  double offset;   // normal . a
  Vec3 a, b, c;
  std::int32_t id; // mesh triangle
};

/// The closest point of triangle t to p (the shared ClosestPoint.h).
ClosestOnTriangle closest(const Vec3& p, const Triangle& t) { return closestOnTriangle(p, t.a, t.b, t.c); }

/// A lower bound of the distance between a box and a triangle: that of the
/// triangle's bounding box, and that of its plane.
bool mayComeWithin(const Triangle& t, const Box3& box, double band) {
  if (squaredDistance(t.box, box) > band * band)
    return false;
  const Vec3 c = box.center(), h = 0.5 * box.sizes();
  const double plane = std::abs(t.normal.dot(c) - t.offset) - t.absNormal.dot(h);
  return plane <= band;
}

/// What the sampler derives from a mesh for one run: its triangles as the
/// exact distance sees them (entry e of the field's MeshDistance is
/// triangles[e]), with the field's pseudonormals and orientation. O(T).
struct MeshData {
  std::vector<Triangle> triangles;                 // non-degenerate ones, as MeshDistance keeps
  const sdf::PseudoNormals* normals = nullptr;     // the field's, when it signs by pseudonormals
  double orientation = 1.0;                        // the field's: -1 for a mesh wound inward
};

std::shared_ptr<const MeshData> meshData(const SignedDistanceField& field) {
  const TriangleMesh& mesh = field.exact().mesh();
  auto data = std::make_shared<MeshData>();
  data->orientation = field.orientation();
  if (field.stats().sign == SignMethod::PseudoNormal)
    data->normals = field.pseudoNormals();
  data->triangles.reserve(field.exact().entryCount());
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Vec3 area = mesh.areaVector(i);
    if (mesh.isDegenerate(i)) // no part of the surface, nor of the distance tree
      continue;
    Triangle tri;
    tri.a = mesh.corner(i, 0);
    tri.b = mesh.corner(i, 1);
    tri.c = mesh.corner(i, 2);
    tri.box = Box3(tri.a);
    tri.box.extend(tri.b);
    tri.box.extend(tri.c);
    tri.normal = area.normalized();
    tri.absNormal = tri.normal.cwiseAbs();
    tri.offset = tri.normal.dot(tri.a);
    tri.id = static_cast<std::int32_t>(i);
    data->triangles.push_back(tri);
  }
  if (data->triangles.size() != field.exact().entryCount() ||
      (field.stats().sign == SignMethod::PseudoNormal && !data->normals))
    throw Error("internal: the grid sampler's triangles do not match the field's distance tree");
  return data;
}

/// One closed surface a point must be inside of (the mesh) or outside of (the
/// inverted mesh, an obstacle) with the clearance, and the triangle lists of
/// the bricks near it.
struct Surface {
  const SignedDistanceField* field = nullptr;
  const TriangleMesh* mesh = nullptr;
  bool wantInside = true;
  std::shared_ptr<const MeshData> data;
  const std::vector<Triangle>* triangles = nullptr;
  bool pseudoNormals() const { return data->normals != nullptr; } // else the field's winding number
  Box3 bounds;
  /// wantInside: a passing point lies in the bounds shrunk by the clearance;
  /// !wantInside: every point outside the bounds grown by it passes.
  Box3 quick;
  std::vector<std::uint32_t> binStart; // per brick (CSR)
  std::vector<std::int32_t> bins;      // triangle indices, sorted per brick
};

// ------------------------------------------------------------------ bricks

struct BrickGrid {
  std::int64_t n[3] = {0, 0, 0};
  std::size_t size() const { return static_cast<std::size_t>(n[0] * n[1] * n[2]); }
  std::size_t index(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return static_cast<std::size_t>((k * n[1] + j) * n[0] + i);
  }
  Block block(const LatticeLayout& lattice, std::size_t id) const {
    const std::int64_t b = static_cast<std::int64_t>(id);
    const std::int64_t bi = b % n[0], bj = (b / n[0]) % n[1], bk = b / (n[0] * n[1]);
    return Block{{bi * kBrickCells, bj * kBrickCells, bk * kBrickCells},
                 {std::min(lattice.count[0], (bi + 1) * kBrickCells), std::min(lattice.count[1], (bj + 1) * kBrickCells),
                  std::min(lattice.count[2], (bk + 1) * kBrickCells)}};
  }
};

/// Lists, for each brick, the triangles that may come within band of its cells.
void binTriangles(Surface& s, const LatticeLayout& lattice, const BrickGrid& bricks, double band) {
  const std::vector<Triangle>& triangles = *s.triangles;
  const std::size_t nt = triangles.size();
  auto brickRange = [&](const Triangle& t, std::int64_t lo[3], std::int64_t hi[3]) {
    for (int a = 0; a < 3; ++a) {
      const double first = static_cast<double>(lattice.first[a]); // |first| < 2^52: exact
      const double c0 = std::floor((t.box.min()[a] - band - lattice.anchor[a]) / lattice.geometry.cell[a]) - first;
      const double c1 = std::floor((t.box.max()[a] + band - lattice.anchor[a]) / lattice.geometry.cell[a]) - first;
      const double b0 = std::floor(c0 / kBrickCells), b1 = std::floor(c1 / kBrickCells);
      lo[a] = static_cast<std::int64_t>(std::clamp(b0, 0.0, static_cast<double>(bricks.n[a])));
      hi[a] = static_cast<std::int64_t>(std::clamp(b1 + 1.0, 0.0, static_cast<double>(bricks.n[a])));
    }
  };
  auto forBricks = [&](std::size_t t, auto&& f) {
    std::int64_t lo[3], hi[3];
    brickRange(triangles[t], lo, hi);
    for (std::int64_t k = lo[2]; k < hi[2]; ++k)
      for (std::int64_t j = lo[1]; j < hi[1]; ++j)
        for (std::int64_t i = lo[0]; i < hi[0]; ++i) {
          const std::size_t id = bricks.index(i, j, k);
          if (mayComeWithin(triangles[t], cellBox(lattice, bricks.block(lattice, id)), band))
            f(id);
        }
  };
  std::vector<std::atomic<std::uint32_t>> counts(bricks.size());
  for (auto& c : counts)
    c.store(0, std::memory_order_relaxed);
  parallelFor(0, nt, [&](std::size_t begin, std::size_t end) {
    for (std::size_t t = begin; t < end; ++t)
      forBricks(t, [&](std::size_t id) { counts[id].fetch_add(1, std::memory_order_relaxed); });
  }, 256);
  s.binStart.assign(bricks.size() + 1, 0);
  std::uint64_t total = 0;
  for (std::size_t b = 0; b < bricks.size(); ++b) {
    s.binStart[b] = static_cast<std::uint32_t>(total);
    total += counts[b].load(std::memory_order_relaxed);
    if (total > std::numeric_limits<std::uint32_t>::max())
      throw InvalidInput("too many triangle-brick pairs for the lattice; use a larger radius");
    counts[b].store(static_cast<std::uint32_t>(s.binStart[b]), std::memory_order_relaxed);
  }
  s.binStart[bricks.size()] = static_cast<std::uint32_t>(total);
  s.bins.resize(static_cast<std::size_t>(total));
  parallelFor(0, nt, [&](std::size_t begin, std::size_t end) {
    for (std::size_t t = begin; t < end; ++t)
      forBricks(t, [&](std::size_t id) {
        s.bins[counts[id].fetch_add(1, std::memory_order_relaxed)] = static_cast<std::int32_t>(t);
      });
  }, 256);
  // Sorted, so ties between equidistant triangles break the same way every run.
  parallelFor(0, bricks.size(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t b = begin; b < end; ++b)
      std::sort(s.bins.begin() + s.binStart[b], s.bins.begin() + s.binStart[b + 1]);
  }, 64);
}

Surface makeSurface(const SignedDistanceField& field, bool wantInside, double clearance) {
  Surface s;
  s.field = &field;
  s.mesh = &field.exact().mesh();
  s.wantInside = wantInside;
  s.data = meshData(field);
  s.triangles = &s.data->triangles;
  s.bounds = field.meshBounds();
  s.quick = grown(s.bounds, wantInside ? -clearance : clearance);
  return s;
}

// ------------------------------------------- exact distances off the band

/// Exact distances from a brick's lattice points to a mesh, for the points
/// the classification left farther than band from it (the SignedDistance
/// output). The brick is cut into top blocks of about 64 points; each gets
/// from the distance tree the triangles whose box lies within d(c) + h of it
/// (c its centre, d(c) from one closest-point query, h its half diagonal):
/// every point's closest triangle is among them. At a block's centre c each
/// candidate's exact distance d and unit gradient g bound it on the block:
/// the distance to a triangle is convex, and at most the distance to the
/// triangle's point nearest c, so for p = c + delta
///   d + g . delta  <=  d_T(p)  <=  min(d + g . delta + |delta|^2 / (2 d), d + |delta|).
/// A child block keeps the candidates whose lower bound comes below the upper
/// bound of the candidate nearest c somewhere in it. In a leaf block (at most
/// kLeafPoints points) the candidates are sorted by d; a point evaluates
/// exactly the one of least upper bound, then those whose lower bound is
/// below that value (d - |delta| above it ends the scan).
/// Cost, measured on the shared meshes at r = 0.02: 20 to 45 point-triangle
/// distances per point, most of them at the block centres; a top block's
/// tree query and list (hundreds of triangles on dense meshes) the rest.
class FarDistances {
public:
  FarDistances(const LatticeLayout& lattice, const std::vector<Triangle>& triangles, const MeshDistance& tree)
      : lattice_(lattice), tris_(triangles), tree_(tree),
        top_(std::max<std::int64_t>(1, static_cast<std::int64_t>(std::cbrt(64.0 / lattice.sites + 1e-9)))) {}

  /// dist[idx] = exact distance for every point of \p brick with need[idx]
  /// != 0, idx its local index (k, j, i, m order within the brick).
  void run(const Block& brick, const std::vector<std::uint8_t>& need, std::vector<double>& dist) {
    need_ = &need;
    dist_ = &dist;
    brick_ = brick;
    for (std::int64_t k = brick.lo[2]; k < brick.hi[2]; k += top_)
      for (std::int64_t j = brick.lo[1]; j < brick.hi[1]; j += top_)
        for (std::int64_t i = brick.lo[0]; i < brick.hi[0]; i += top_) {
          const Block b{{i, j, k},
                        {std::min(i + top_, brick.hi[0]), std::min(j + top_, brick.hi[1]), std::min(k + top_, brick.hi[2])}};
          if (!needed(b))
            continue;
          const Box3 box = siteBox(lattice_, b);
          const Vec3 c = box.center();
          hint_ = tree_.closest(c, hint_);
          const double reach = (std::sqrt(hint_.squaredDistance) + 0.5 * box.diagonal().norm()) * (1.0 + 1e-9);
          cand_.clear();
          tree_.trianglesNear(box, reach + slack(c, reach), cand_);
          visit(b, 0, cand_.size());
        }
  }

  std::uint64_t evaluations() const { return evaluations_; }

private:
  /// Rounding slack for comparisons of distances near \p c: far above the
  /// error of a point-triangle distance, far below any lattice length.
  static double slack(const Vec3& c, double length) { return 1e-10 * (c.cwiseAbs().maxCoeff() + length); }

  std::size_t index(std::int64_t i, std::int64_t j, std::int64_t k, int m) const {
    return static_cast<std::size_t>((((k - brick_.lo[2]) * brick_.cells(1) + (j - brick_.lo[1])) * brick_.cells(0) +
                                     (i - brick_.lo[0])) * lattice_.sites + m);
  }

  bool needed(const Block& b) const {
    for (std::int64_t k = b.lo[2]; k < b.hi[2]; ++k)
      for (std::int64_t j = b.lo[1]; j < b.hi[1]; ++j)
        for (std::int64_t i = b.lo[0]; i < b.hi[0]; ++i)
          for (int m = 0; m < lattice_.sites; ++m)
            if ((*need_)[index(i, j, k, m)])
              return true;
    return false;
  }

  /// The candidates' distance and gradient at c (arrays beside cand_); returns the nearest one's place.
  std::size_t centreData(const Vec3& c, std::size_t cb, std::size_t ce) {
    for (auto* v : {&distance_, &gx_, &gy_, &gz_, &inv2d_})
      v->resize(std::max(v->size(), ce));
    std::size_t nearest = cb;
    for (std::size_t k = cb; k < ce; ++k) {
      const ClosestOnTriangle q = closest(c, tris_[cand_[k]]);
      const double d = std::sqrt(q.squaredDistance);
      const Vec3 g = d > 0.0 ? Vec3((c - q.point) / d) : Vec3::Zero();
      distance_[k] = d;
      inv2d_[k] = d > 0.0 ? 0.5 / d : std::numeric_limits<double>::infinity();
      gx_[k] = g.x();
      gy_[k] = g.y();
      gz_[k] = g.z();
      if (d < distance_[nearest])
        nearest = k;
    }
    evaluations_ += ce - cb;
    return nearest;
  }

  /// cand_[cb, ce) is complete for block b's points.
  void visit(const Block& b, std::size_t cb, std::size_t ce) {
    if (ce == cb || !needed(b))
      return;
    const Vec3 c = siteBox(lattice_, b).center();
    const std::size_t nearest = centreData(c, cb, ce);
    if (b.cellCount() * lattice_.sites <= kLeafPoints || b.cellCount() == 1) {
      leaf(b, c, cb, ce, nearest);
      return;
    }
    const std::size_t base = cand_.size();
    forEachChild(b, [&](const Block& child) {
      keepFor(child, c, cb, ce, nearest);
      visit(child, base, cand_.size());
      cand_.resize(base);
    });
  }

  /// The candidate of least upper bound at c + offset (the one to compare the
  /// others with in a child block centred there). Only candidates with
  /// d - |offset| below the nearest's upper bound can have it.
  std::size_t reference(const Vec3& offset, std::size_t cb, std::size_t ce, std::size_t nearest) const {
    const double offset2 = offset.squaredNorm(), offsetNorm = std::sqrt(offset2);
    auto upper = [&](std::size_t k) {
      return std::min(distance_[k] + gx_[k] * offset.x() + gy_[k] * offset.y() + gz_[k] * offset.z() + offset2 * inv2d_[k],
                      distance_[k] + offsetNorm);
    };
    std::size_t best = nearest;
    double least = upper(nearest);
    for (std::size_t k = cb; k < ce; ++k)
      if (distance_[k] - offsetNorm <= least) {
        const double u = upper(k);
        if (u < least) {
          least = u;
          best = k;
        }
      }
    return best;
  }

  /// Appends to cand_ the candidates of [cb, ce) that may be the closest somewhere in \p child.
  void keepFor(const Block& child, const Vec3& c, std::size_t cb, std::size_t ce, std::size_t nearest) {
    const Box3 box = siteBox(lattice_, child);
    const Vec3 offset = box.center() - c, half = 0.5 * box.sizes();
    const double far = (offset.cwiseAbs() + half).norm(); // the largest |delta| in the child
    const std::size_t ref = reference(offset, cb, ce, nearest);
    const double d0 = distance_[ref], g0x = gx_[ref], g0y = gy_[ref], g0z = gz_[ref];
    const double quadratic = far * far * inv2d_[ref], eps = slack(c, d0 + far);
    for (std::size_t k = cb; k < ce; ++k) {
      // min over the child of (the lower bound of k) - (each upper bound of the nearest) must not be positive
      const double ax = gx_[k] - g0x, ay = gy_[k] - g0y, az = gz_[k] - g0z;
      const double belowQuadratic = (distance_[k] - d0) + ax * offset.x() + ay * offset.y() + az * offset.z() -
                                    std::abs(ax) * half.x() - std::abs(ay) * half.y() - std::abs(az) * half.z() -
                                    quadratic;
      if (belowQuadratic > eps)
        continue;
      const double belowLipschitz = distance_[k] + gx_[k] * offset.x() + gy_[k] * offset.y() + gz_[k] * offset.z() -
                                    std::abs(gx_[k]) * half.x() - std::abs(gy_[k]) * half.y() -
                                    std::abs(gz_[k]) * half.z() - d0 - far;
      if (belowLipschitz <= eps)
        cand_.push_back(cand_[k]);
    }
  }

  void leaf(const Block& b, const Vec3& c, std::size_t cb, std::size_t ce, std::size_t nearest) {
    order_.clear();
    for (std::size_t k = cb; k < ce; ++k)
      order_.push_back({distance_[k], k});
    std::sort(order_.begin(), order_.end());
    const double eps = slack(c, distance_[nearest] + 0.5 * siteBox(lattice_, b).diagonal().norm());
    for (std::int64_t k = b.lo[2]; k < b.hi[2]; ++k)
      for (std::int64_t j = b.lo[1]; j < b.hi[1]; ++j)
        for (std::int64_t i = b.lo[0]; i < b.hi[0]; ++i)
          for (int m = 0; m < lattice_.sites; ++m) {
            const std::size_t idx = index(i, j, k, m);
            if ((*need_)[idx])
              (*dist_)[idx] = pointDistance(lattice_.position(i, j, k, m), c, eps);
          }
  }

  /// The exact distance at p over the leaf's candidates (order_, by distance at c).
  double pointDistance(const Vec3& p, const Vec3& c, double eps) {
    const Vec3 delta = p - c;
    const double delta2 = delta.squaredNorm(), deltaNorm = std::sqrt(delta2);
    auto linear = [&](std::size_t k) { return distance_[k] + gx_[k] * delta.x() + gy_[k] * delta.y() + gz_[k] * delta.z(); };
    // The least upper bound: candidates with d - |delta| above it cannot have it (upper >= exact >= d - |delta|).
    std::size_t first = order_.front().second;
    double leastUpper = std::numeric_limits<double>::infinity();
    for (const auto& [d, k] : order_) {
      if (d - deltaNorm > leastUpper)
        break;
      const double upper = std::min(linear(k) + delta2 * inv2d_[k], d + deltaNorm);
      if (upper < leastUpper) {
        leastUpper = upper;
        first = k;
      }
    }
    double best2 = closest(p, tris_[cand_[first]]).squaredDistance;
    double best = std::sqrt(best2);
    ++evaluations_;
    for (const auto& [d, k] : order_) {
      if (d - deltaNorm > best + eps)
        break;
      if (k == first || linear(k) > best + eps)
        continue;
      const double d2 = closest(p, tris_[cand_[k]]).squaredDistance;
      ++evaluations_;
      if (d2 < best2) {
        best2 = d2;
        best = std::sqrt(d2);
      }
    }
    return best;
  }

  /// Calls f for each child of b, split as BrickWorker::visit() splits (BlockSplit).
  template <class F> void forEachChild(const Block& b, F&& f) const {
    const BlockSplit split(lattice_, b);
    for (int c = 0; c < 8; ++c)
      if (split.exists[c])
        f(split.child[c]);
  }

  const LatticeLayout& lattice_;
  const std::vector<Triangle>& tris_;
  const MeshDistance& tree_;
  const std::int64_t top_; // top block edge, in cells: about 64 points
  const std::vector<std::uint8_t>* need_ = nullptr;
  std::vector<double>* dist_ = nullptr;
  Block brick_{};
  MeshDistance::Closest hint_;
  std::vector<std::int32_t> cand_;                 // a stack of candidate lists, one per open block
  std::vector<double> distance_, gx_, gy_, gz_, inv2d_;  // beside cand_: the data at the block centre
  std::vector<std::pair<double, std::size_t>> order_;
  std::uint64_t evaluations_ = 0;
};

// ---------------------------------------------------------- brick worker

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

/// A lattice neighbour of site m: cell offset and site.
struct Neighbour {
  int di, dj, dk, site;
};

/// The nearest neighbours (distance 2r) of each site, found by brute force
/// over the surrounding cells.
std::vector<std::vector<Neighbour>> nearestNeighbours(const LatticeLayout& lattice) {
  const auto& g = lattice.geometry;
  std::vector<std::vector<Neighbour>> out(g.sites.size());
  for (std::size_t m = 0; m < g.sites.size(); ++m) {
    const Vec3 p = g.sites[m].cwiseProduct(g.cell);
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di)
          for (std::size_t n = 0; n < g.sites.size(); ++n) {
            const Vec3 q = (g.sites[n] + Vec3(di, dj, dk)).cwiseProduct(g.cell);
            if (std::abs((q - p).norm() - g.nearestNeighbour) <= 1e-9 * g.nearestNeighbour)
              out[m].push_back({di, dj, dk, static_cast<int>(n)});
          }
  }
  return out;
}

/// Decides the points of one brick for each surface; reusable scratch.
class BrickWorker {
public:
  /// With \p distances, run() also gives the mesh's exact signed distance of
  /// the points that pass (distances()).
  BrickWorker(const LatticeLayout& lattice, const BrickGrid& bricks, const std::vector<Surface>& surfaces,
              const VolumeDomain& domain, const std::vector<std::vector<Neighbour>>& neighbours, double clearance, double band,
              bool signOnly, bool distances)
      : lattice_(lattice), bricks_(bricks), surfaces_(surfaces), domain_(domain), neighbours_(neighbours), clearance_(clearance), band_(band),
        signOnly_(signOnly), distances_(distances),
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
    return static_cast<std::size_t>((((k - brick_.lo[2]) * dims_[1] + (j - brick_.lo[1])) * dims_[0] +
                                     (i - brick_.lo[0])) * lattice_.sites + m);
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
      alive_[idx] = distanceOk && passes(s, sign_[idx] != 0 ? sign_[idx] : closestSign(s, idx, lattice_.position(i, j, k, m)));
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
    const Block (&child)[8] = halves.child;
    const bool (&exists)[8] = halves.exists;
    const bool (&split)[3] = halves.split;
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
    std::sort(order_.begin(), order_.end(), [](const std::pair<double, std::int32_t>& x,
                                                const std::pair<double, std::int32_t>& y) { return x < y; });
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
          const int found =
            groups_[g].single ? pointNeighbourSign(s, groups_[g]) : blockNeighbourSign(s, groups_[g]);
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
    const std::int64_t j =
      brick_.lo[1] + static_cast<std::int64_t>((cell / static_cast<std::size_t>(dims_[0])) % static_cast<std::size_t>(dims_[1]));
    const std::int64_t k = brick_.lo[2] + static_cast<std::int64_t>(cell / static_cast<std::size_t>(dims_[0] * dims_[1]));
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


// ------------------------------------------------------------- the passes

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

/// Every lattice point by VolumeDomain::contains(): for fields whose sign may jump off the surface.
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

/// Decides every brick into the bitset; with \p distances, also keeps each
/// brick's signed distances (of its passing points, in local order).
void classifyBricks(const LatticeLayout& lattice, const BrickGrid& bricks, const std::vector<Surface>& surfaces,
                    const VolumeDomain& domain, double clearance, double band, bool signOnly, std::vector<std::uint64_t>& bits,
                    std::vector<std::vector<double>>* distances, VolumeGridSamples::Stats& st,
                    const Progress& progress) {
  const auto neighbours = nearestNeighbours(lattice);
  std::mutex mutex;
  Counters total;
  parallelForWithProgress(
      bricks.size(),
      [&](std::size_t begin, std::size_t end) {
        BrickWorker worker(lattice, bricks, surfaces, domain, neighbours, clearance, band, signOnly, distances != nullptr);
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

/// offset[r] = particles in the rows before r (offset.back() = all).
std::vector<std::uint64_t> rowOffsets(const LatticeLayout& lattice, const std::vector<std::uint64_t>& bits) {
  const std::size_t rows = static_cast<std::size_t>(lattice.rows());
  const std::size_t wpr = static_cast<std::size_t>(lattice.wordsPerRow);
  std::vector<std::uint64_t> offset(rows + 1, 0);
  parallelFor(0, rows, [&](std::size_t begin, std::size_t end) {
    for (std::size_t r = begin; r < end; ++r) {
      std::uint64_t c = 0;
      for (std::size_t w = 0; w < wpr; ++w)
        c += static_cast<std::uint64_t>(__builtin_popcountll(bits[r * wpr + w]));
      offset[r + 1] = c;
    }
  }, 256);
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
    parallelForWithProgress(bricks.size(), [&](std::size_t begin, std::size_t end) {
      MeshDistance::Closest hint;
      for (std::size_t id = begin; id < end; ++id)
        brick(id, hint);
    }, progress, 8);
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
  case Lattice::SimpleCubic: return "SimpleCubic";
  case Lattice::BodyCenteredCubic: return "BodyCenteredCubic";
  case Lattice::FaceCenteredCubic: return "FaceCenteredCubic";
  case Lattice::HexagonalClosePacked: return "HexagonalClosePacked";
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
  requireAtLeast("MaximumParticles", static_cast<long long>(std::min<std::uint64_t>(o.maximumParticles, 1ull << 62)), 1);
  checkThreads("NumberOfThreads", o.threads, warnings);
  validateOutputMapping(o.toPrepared, o.outputFrame);
  requireAtLeast("number of pieces", o.pieces, 1);
  requireInRange("piece", o.piece, 0, o.pieces - 1);
  return warnings;
}

VolumeGridSamples sampleVolumeGrid(const SignedDistanceField& field, const VolumeGridOptions& options,
                                   const Progress& progress) {
  // Check everything before any parallel work.
  validateOptions(options);
  const VolumeDomain domain(field, makeDomainOptions(options));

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
  double points = static_cast<double>(lattice.sites);
  for (int a = 0; a < 3; ++a) {
    // One spare cell on each side: the rule, not the range, decides the boundary.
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

  VolumeGridSamples out;
  auto& st = out.stats;
  st.volume = domain.volume();
  double estimate = std::max(0.0, st.volume) / lattice.geometry.volumePerPoint();
  if (options.pieces > 1) {
    // This piece's slab of whole planes: the rest of the lattice is another piece's.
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
  const double limit = static_cast<double>(options.maximumParticles);
  const std::string what = describeLength("Radius", options.radius, options.toPrepared) + " gives about " +
                           formatNumber(estimate) + " particles (" + latticeName(options.lattice) +
                           ") in a volume of " + formatNumber(st.volume) + " (prepared frame)";
  // The estimate ignores the clearance shell, so it is high: refuse early only
  // when it is clearly above the limit; the exact count is checked below.
  if (estimate > 1.25 * limit)
    throw LimitExceeded(what + ", above MaximumParticles " + std::to_string(options.maximumParticles) +
                        "; use a larger radius or raise the limit");
  // The bitset takes one bit per lattice point: refuse more than 8 bytes per allowed particle.
  if (points > 64.0 * limit)
    throw LimitExceeded("the sampling box holds " + formatNumber(points) + " lattice points (a bitset of " +
                        formatBytes(points / 8.0) + "), more than 64 per allowed particle (MaximumParticles " +
                        std::to_string(options.maximumParticles) + "); use a larger radius or raise the limit");
  const double perParticle = particleBytes(options);
  checkMemory(what + " and " + formatNumber(points) + " lattice points, which",
              points / 8.0 + estimate * perParticle, options.memoryLimit);
  st.estimatedCount = static_cast<std::uint64_t>(std::min(estimate, 0x1p63));
  st.latticePoints = static_cast<std::uint64_t>(points); // < 64 * limit

  out.lattice = lattice.geometry;
  out.anchor = lattice.anchor;
  for (int a = 0; a < 3; ++a) {
    out.firstIndex[a] = lattice.first[a];
    out.cellCount[a] = lattice.count[a];
  }
  const bool inputUnits = options.outputFrame == OutputFrame::InputUnits;
  out.radius = inputUnits && options.toPrepared.isUniform() ? options.radius / options.toPrepared.scale.x()
                                                            : options.radius;
  if (lattice.count[2] == 0)
    return out; // a piece with no plane (more pieces than planes)

  // Points closer than band to a surface get their exact distance from a
  // complete candidate list; band exceeds the clearance and the nearest-
  // neighbour distance, so a point farther than band shares the side of its
  // lattice neighbours (their surface-free balls overlap), which lie in the
  // neighbouring cells.
  const double clearance = domain.clearance();
  const bool signOnly = options.surfaceClearance == 0.0;
  const double band = 1.01 * std::max(clearance, lattice.geometry.nearestNeighbour);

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
    std::vector<std::uint64_t> bits(static_cast<std::size_t>(lattice.rows() * static_cast<std::uint64_t>(lattice.wordsPerRow)), 0);
    std::vector<std::vector<double>> distances; // per brick, with signedDistance: its passing points' values
    if (openSurface) {
      const auto t1 = Clock::now();
      classifyPointByPoint(lattice, domain, bits, progress.sub(0.0, 0.85));
      st.exactSigns = domain.exactQueries();
      st.secondsClassify = secondsSince(t1);
    } else {
      const auto t0 = Clock::now();
      std::vector<Surface> surfaces;
      surfaces.push_back(makeSurface(field, !options.invert, clearance));
      for (const auto& o : options.obstacles)
        surfaces.push_back(makeSurface(*o, false, clearance));
      for (Surface& s : surfaces)
        binTriangles(s, lattice, bricks, band);
      progress.report(0.05);
      st.secondsBins = secondsSince(t0);
      const auto t1 = Clock::now();
      if (options.signedDistance)
        distances.resize(bricks.size());
      classifyBricks(lattice, bricks, surfaces, domain, clearance, band, signOnly, bits, options.signedDistance ? &distances : nullptr,
                     st, progress.sub(0.05, 0.85));
      st.secondsClassify = secondsSince(t1);
    }

    // Count per row, then emit brick by brick at the rows' offsets (lattice order k, j, i, m).
    const auto t2 = Clock::now();
    const std::vector<std::uint64_t> offset = rowOffsets(lattice, bits);
    st.count = offset.back();
    if (st.count > options.maximumParticles)
      throw LimitExceeded(std::to_string(st.count) + " particles are above MaximumParticles " +
                          std::to_string(options.maximumParticles) + "; use a larger radius or raise the limit");
    checkMemory(describeLength("Radius", options.radius, options.toPrepared) + " gives " +
                    std::to_string(st.count) + " particles, which",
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
  st.densityRatio = st.volume > 0.0 ? static_cast<double>(st.count) * lattice.geometry.volumePerPoint() / st.volume : 0.0;
  return out;
}

} // namespace leaven

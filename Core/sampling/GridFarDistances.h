#pragma once
/// \file GridFarDistances.h
/// The grid sampler's exact distances away from the surface band, for its
/// SignedDistance output. Internal to the grid sampler (GridClassification.cxx).

#include "distance/MeshDistance.h"
#include "sampling/GridSurfaces.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace leaven::grid {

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
          const Block b{
              {i, j, k},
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
    return static_cast<std::size_t>(
        (((k - brick_.lo[2]) * brick_.cells(1) + (j - brick_.lo[1])) * brick_.cells(0) + (i - brick_.lo[0])) *
            lattice_.sites +
        m);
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
      return std::min(distance_[k] + gx_[k] * offset.x() + gy_[k] * offset.y() + gz_[k] * offset.z() +
                          offset2 * inv2d_[k],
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
    auto linear = [&](std::size_t k) {
      return distance_[k] + gx_[k] * delta.x() + gy_[k] * delta.y() + gz_[k] * delta.z();
    };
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
  std::vector<std::int32_t> cand_;                      // a stack of candidate lists, one per open block
  std::vector<double> distance_, gx_, gy_, gz_, inv2d_; // beside cand_: the data at the block centre
  std::vector<std::pair<double, std::size_t>> order_;
  std::uint64_t evaluations_ = 0;
};

} // namespace leaven::grid

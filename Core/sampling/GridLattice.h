#pragma once
/// \file GridLattice.h
/// The grid sampler's lattice (paper Algorithm 2) laid over the sampling box:
/// its layout, blocks of cells and bricks, and each site's nearest
/// neighbours. Internal to the grid sampler.

#include "sampling/VolumeGridSampler.h"
#include "support/Geometry.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace leaven::grid {

constexpr std::int64_t kBrickCells = 16; // brick edge, in cells
constexpr int kLeafPoints = 8;           // blocks with at most this many points are evaluated point by point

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
inline Box3 siteBox(const LatticeLayout& lattice, const Block& b) {
  return Box3(Vec3(lattice.coordinate(0, b.lo[0], lattice.siteMin.x()),
                   lattice.coordinate(1, b.lo[1], lattice.siteMin.y()),
                   lattice.coordinate(2, b.lo[2], lattice.siteMin.z())),
              Vec3(lattice.coordinate(0, b.hi[0] - 1, lattice.siteMax.x()),
                   lattice.coordinate(1, b.hi[1] - 1, lattice.siteMax.y()),
                   lattice.coordinate(2, b.hi[2] - 1, lattice.siteMax.z())));
}
/// The box of a block's cells (contains its site box).
inline Box3 cellBox(const LatticeLayout& lattice, const Block& b) {
  return Box3(Vec3(lattice.coordinate(0, b.lo[0], 0.0), lattice.coordinate(1, b.lo[1], 0.0),
                   lattice.coordinate(2, b.lo[2], 0.0)),
              Vec3(lattice.coordinate(0, b.hi[0], 0.0), lattice.coordinate(1, b.hi[1], 0.0),
                   lattice.coordinate(2, b.hi[2], 0.0)));
}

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
                 {std::min(lattice.count[0], (bi + 1) * kBrickCells),
                  std::min(lattice.count[1], (bj + 1) * kBrickCells),
                  std::min(lattice.count[2], (bk + 1) * kBrickCells)}};
  }
};

/// A lattice neighbour of site m: cell offset and site.
struct Neighbour {
  int di, dj, dk, site;
};

/// The nearest neighbours (distance 2r) of each site, found by brute force
/// over the surrounding cells.
inline std::vector<std::vector<Neighbour>> nearestNeighbours(const LatticeLayout& lattice) {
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

} // namespace leaven::grid

#pragma once
/// \file PoissonGrid.h
/// The cell grid behind Poisson-disk dart throwing (Algorithm 1 of the paper,
/// after Wei 2008), shared by the surface and the blue-noise volume samplers.
///
/// Cells have side h = minimumDistance / sqrt(3), so a cell's diagonal is the
/// minimum distance and a cell holds at most one sample; a sample can only
/// conflict with samples in the 5x5x5 cells around it (116 of them: the eight
/// corner cells are exactly d away). Cells are stored in bricks of 3x3x3, so
/// every brick holds exactly one cell of each of the 27 phase groups
/// (i mod 3, j mod 3, k mod 3): processing "cell P of every brick" in parallel
/// never lets two threads touch conflicting cells, and the result does not
/// depend on the thread count. Only bricks that may hold samples exist; each
/// knows its 26 neighbours and an occupancy mask, so a conflict test reads
/// the masks of the 8 to 27 bricks its stencil reaches and only the samples
/// that are there: no hashing.
///
/// Bricks are numbered in the order they are made: the first setBricks()
/// numbers its bricks in key order, later ones append theirs, so the samples
/// placed so far never move. A sorted index finds a brick by its key.
///
/// Samples are stored apart, in the order they are placed, and each brick
/// holds the numbers of its cells' samples: a surface meets few of a brick's
/// 27 cells, so 27 positions per brick would be mostly empty memory. (The
/// storage order depends on the threads; nothing reads it: every query goes
/// through the bricks.)
///
/// Memory: O(bricks + samples). Building B bricks costs O(B log B); adding m
/// bricks to B costs O(B + m log B).

#include "support/Geometry.h"
#include "support/Parallel.h"
#include "support/Uninitialized.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

namespace leaven {

class PoissonGrid {
public:
  static constexpr int kPhases = 27;
  static constexpr int kBitsPerAxis = 21; ///< brick coordinates per axis: < 2^21

  /// A cell: brick number and local cell = phase.
  struct Cell {
    std::int32_t brick;
    int local;
  };

  /// Cells of side minimumDistance / sqrt(3) covering \p bounds (plus a margin).
  /// \throw InvalidInput when an axis would need more cells than the packing holds.
  PoissonGrid(const Box3& bounds, double minimumDistance);

  double minimumDistance() const { return minimumDistance_; }
  double cellSize() const { return cellSize_; }

  /// Integer cell coordinates of a point (inside the grid's bounds).
  std::array<std::int64_t, 3> cellCoordinates(const Vec3& p) const {
    return {cellIndex(p.x(), origin_.x(), cellSize_), cellIndex(p.y(), origin_.y(), cellSize_),
            cellIndex(p.z(), origin_.z(), cellSize_)};
  }
  /// Brick key and local cell (0..26) of integer cell coordinates.
  static std::uint64_t brickKeyOf(const std::array<std::int64_t, 3>& cell) {
    return packBrickKey(cell[0] / 3, cell[1] / 3, cell[2] / 3);
  }
  static int localOf(const std::array<std::int64_t, 3>& cell) {
    return static_cast<int>(cell[0] % 3 + 3 * (cell[1] % 3) + 9 * (cell[2] % 3));
  }
  /// A key that orders cells brick by brick (bricks in key order), then by
  /// local cell: dense in [0, 27 * bricks of the grid's box).
  std::uint64_t cellSortKey(const std::array<std::int64_t, 3>& cell) const {
    return brickOrdinal(cell) * kPhases + static_cast<std::uint64_t>(localOf(cell));
  }
  /// The same cells ordered phase by phase (local cell, then brick), so that
  /// a sweep over one phase reads its cells in memory order: dense in
  /// [0, 27 * bricks of the grid's box).
  std::uint64_t phaseSortKey(const std::array<std::int64_t, 3>& cell) const {
    return static_cast<std::uint64_t>(localOf(cell)) * brickOrdinals_ + brickOrdinal(cell);
  }
  /// The smallest phaseSortKey() of the cells of phase (local cell) \p local.
  std::uint64_t firstPhaseKey(int local) const { return static_cast<std::uint64_t>(local) * brickOrdinals_; }
  /// The cellSortKey() of a phaseSortKey().
  std::uint64_t cellSortKeyOfPhaseKey(std::uint64_t phaseKey) const {
    return (phaseKey % brickOrdinals_) * kPhases + phaseKey / brickOrdinals_;
  }
  /// The brick key and local cell of a cellSortKey().
  std::uint64_t brickKeyOfSortKey(std::uint64_t sortKey) const;

  /// Corner-to-corner box of a cell.
  Box3 cellBox(std::uint64_t brickKey, int local) const;
  Box3 cellBox(const Cell& c) const { return cellBox(keys_[c.brick], c.local); }

  /// Makes the bricks of these keys exist (any order, duplicates allowed).
  /// The first call numbers its bricks in key order; later calls number the
  /// bricks they add after the existing ones, whose samples stay in place.
  void setBricks(std::vector<std::uint64_t> keys);
  std::size_t brickCount() const { return keys_.size(); }
  std::uint64_t brickKey(std::size_t b) const { return keys_[b]; }
  /// Number of a brick, or -1.
  std::int32_t findBrick(std::uint64_t key) const;

  bool occupied(const Cell& c) const { return (occupancy_[c.brick].load(std::memory_order_relaxed) >> c.local) & 1u; }
  const Vec3& sample(const Cell& c) const { return samples_[slots_[c.brick][c.local]].p; }
  std::int32_t tag(const Cell& c) const { return samples_[slots_[c.brick][c.local]].tag; }
  /// Puts a sample in an empty cell. \p tag >= 0 (e.g. a triangle id). During
  /// a phase, threads may place samples in cell P of different bricks at once.
  void place(const Cell& c, const Vec3& p, std::int32_t tag) {
    const std::size_t n = placed_.fetch_add(1, std::memory_order_relaxed); // < 27 x bricks: one per cell
    samples_[n] = {p, tag};
    slots_[c.brick][c.local] = static_cast<std::uint32_t>(n);
    occupancy_[c.brick].fetch_or(1u << c.local, std::memory_order_relaxed);
  }

  /// Calls f(position, tag) for the samples that may lie closer than the
  /// minimum distance to a point of cell c, until f returns true. Returns
  /// whether it did. The brick-key overload also serves cells of bricks that
  /// do not exist.
  template <class F> bool anyNeighbour(const Cell& c, const F& f) const {
    return firstNeighbourOf(neighbours_[c.brick], c.local, f).brick >= 0;
  }
  template <class F> bool anyNeighbour(std::uint64_t brickKey, int local, const F& f) const {
    const std::int32_t b = findBrick(brickKey);
    return (b >= 0 ? firstNeighbourOf(neighbours_[b], local, f) : firstNeighbourOf(neighbourBricks(brickKey), local, f))
               .brick >= 0;
  }
  /// The cell of the first sample found for which f returns true, or brick -1.
  template <class F> Cell firstNeighbour(const Cell& c, const F& f) const {
    return firstNeighbourOf(neighbours_[c.brick], c.local, f);
  }

  /// Calls f(position, tag) for every sample of the bricks that meet \p box
  /// (a superset of the samples inside it). The rows of bricks (j, k) of the
  /// box come in increasing key order, so each is found by galloping from the
  /// one before: O(rows x log(bricks between rows) + bricks met + samples).
  template <class F> void forEachSampleNear(const Box3& box, const F& f) const {
    const auto lo = brickCoordinates(box.min()), hi = brickCoordinates(box.max());
    auto it = sortedKeys_.begin();
    for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
      for (std::int64_t j = lo[1]; j <= hi[1]; ++j) {
        // The bricks of one row have consecutive keys.
        it = gallop(it, packBrickKey(lo[0], j, k));
        const std::uint64_t last = packBrickKey(hi[0], j, k);
        for (; it != sortedKeys_.end() && *it <= last; ++it) {
          const std::int32_t b = sortedBricks_[static_cast<std::size_t>(it - sortedKeys_.begin())];
          std::uint32_t bits = occupancy_[b].load(std::memory_order_relaxed);
          while (bits) {
            const int l = __builtin_ctz(bits);
            bits &= bits - 1;
            const Sample& s = samples_[slots_[b][l]];
            f(s.p, s.tag);
          }
        }
      }
  }

  /// Samples in brick-key and local order (the fixed output order).
  template <class F> void forEachSample(const F& f) const {
    forEachSample(0, ~std::uint64_t{0}, [&](const Vec3& p, std::int32_t tag, std::uint64_t, int) { f(p, tag); });
  }
  /// The same for the bricks of keys in [firstKey, lastKey) only (keys are
  /// z-major: layerKey() bounds a slab of brick layers), as f(position, tag,
  /// brick key, local cell).
  template <class F> void forEachSample(std::uint64_t firstKey, std::uint64_t lastKey, const F& f) const {
    const auto lo = std::lower_bound(sortedKeys_.begin(), sortedKeys_.end(), firstKey);
    const auto hi = std::lower_bound(lo, sortedKeys_.end(), lastKey);
    for (auto it = lo; it != hi; ++it) {
      const std::int32_t b = sortedBricks_[static_cast<std::size_t>(it - sortedKeys_.begin())];
      for (std::uint32_t bits = occupancy_[b].load(std::memory_order_relaxed); bits; bits &= bits - 1) {
        const int l = __builtin_ctz(bits);
        const Sample& s = samples_[slots_[b][l]];
        f(s.p, s.tag, *it, l);
      }
    }
  }

  /// Brick layers along z (the grid's box), the layer (brick z) of a brick
  /// key, the smallest key of a layer, and the z where a layer begins.
  std::int64_t brickLayers() const { return static_cast<std::int64_t>(brickCounts_[2]); }
  static std::int64_t layerOfKey(std::uint64_t key) { return static_cast<std::int64_t>(key >> (2 * kBitsPerAxis)); }
  static std::uint64_t layerKey(std::int64_t layer) { return packBrickKey(0, 0, layer); }
  double layerBottom(std::int64_t layer) const { return origin_.z() + 3.0 * cellSize_ * static_cast<double>(layer); }
  std::size_t sampleCount() const { return placed_.load(); }
  /// Empties every cell; the bricks stay (for placing moved samples anew).
  void clearSamples() {
    for (std::size_t b = 0; b < keys_.size(); ++b)
      occupancy_[b].store(0, std::memory_order_relaxed);
    placed_.store(0);
  }

private:
  using BrickNeighbours = std::array<std::int32_t, 27>; // index 13 is the brick itself

  /// The neighbour bricks of a cell's conflict stencil: slot[i] (0..26, 13 =
  /// own brick) holds the cells mask[i] of it, for i < count; own brick
  /// first, then face, edge and corner neighbours, so that near conflicts are
  /// found early. A cell in a brick's corner reaches 8 bricks, one in its
  /// middle all 27.
  struct Stencil {
    int count = 0;
    std::array<std::uint8_t, 27> slot{};
    std::array<std::uint32_t, 27> mask{};
  };
  static const std::array<Stencil, kPhases>& stencils();

  BrickNeighbours neighbourBricks(std::uint64_t key) const;
  /// Position of a cell's brick in the grid's box, x fastest.
  std::uint64_t brickOrdinal(const std::array<std::int64_t, 3>& cell) const {
    return (static_cast<std::uint64_t>(cell[2] / 3) * brickCounts_[1] + static_cast<std::uint64_t>(cell[1] / 3)) *
               brickCounts_[0] +
           static_cast<std::uint64_t>(cell[0] / 3);
  }
  /// The first key >= \p key at or after \p from (exponential, then binary search).
  std::vector<std::uint64_t>::const_iterator gallop(std::vector<std::uint64_t>::const_iterator from,
                                                    std::uint64_t key) const {
    std::size_t step = 1;
    auto lo = from;
    while (static_cast<std::size_t>(sortedKeys_.end() - lo) > step && lo[step] < key) {
      lo += step;
      step *= 2;
    }
    const auto hi = static_cast<std::size_t>(sortedKeys_.end() - lo) > step ? lo + step + 1 : sortedKeys_.end();
    return std::lower_bound(lo, hi, key);
  }
  /// Brick coordinates of a point, clamped to the grid's box.
  std::array<std::int64_t, 3> brickCoordinates(const Vec3& p) const;
  static std::uint64_t packBrickKey(std::int64_t bi, std::int64_t bj, std::int64_t bk) {
    return (static_cast<std::uint64_t>(bk) << (2 * kBitsPerAxis)) | (static_cast<std::uint64_t>(bj) << kBitsPerAxis) |
           static_cast<std::uint64_t>(bi);
  }

  template <class F> Cell firstNeighbourOf(const BrickNeighbours& nb, int local, const F& f) const {
    const Stencil& stencil = stencils()[local];
    for (int i = 0; i < stencil.count; ++i) {
      const std::int32_t b = nb[stencil.slot[i]];
      if (b < 0)
        continue;
      std::uint32_t bits = occupancy_[b].load(std::memory_order_relaxed) & stencil.mask[i];
      while (bits) {
        const int l = __builtin_ctz(bits);
        bits &= bits - 1;
        const Sample& s = samples_[slots_[b][l]];
        if (f(s.p, s.tag))
          return {b, l};
      }
    }
    return {-1, 0};
  }

  Vec3 origin_;
  std::array<std::uint64_t, 3> brickCounts_; // bricks per axis over the grid's box
  std::uint64_t brickOrdinals_;              // their product
  double minimumDistance_;
  double cellSize_;
  struct Sample {
    Vec3 p;
    std::int32_t tag;
  };

  std::vector<std::uint64_t> keys_;        // key of brick b
  std::vector<std::uint64_t> sortedKeys_;  // the keys in increasing order
  std::vector<std::int32_t> sortedBricks_; // the brick of sortedKeys_[i]
  BufferVector<BrickNeighbours> neighbours_;
  BufferVector<std::array<std::uint32_t, kPhases>> slots_;  // sample numbers, set when placed (see occupancy_)
  std::unique_ptr<std::atomic<std::uint32_t>[]> occupancy_; // bit l: cell l holds a sample
  std::unique_ptr<Sample[]> samples_;                       // room for 27 x bricks, touched as placed
  std::atomic<std::size_t> placed_{0};
};

} // namespace leaven

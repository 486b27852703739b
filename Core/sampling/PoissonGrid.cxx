#include "sampling/PoissonGrid.h"

#include "support/Errors.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace leaven {

namespace {
constexpr std::uint64_t kAxisMask = (1ULL << PoissonGrid::kBitsPerAxis) - 1;

std::array<std::int64_t, 3> unpackBrickKey(std::uint64_t key) {
  return {static_cast<std::int64_t>(key & kAxisMask),
          static_cast<std::int64_t>((key >> PoissonGrid::kBitsPerAxis) & kAxisMask),
          static_cast<std::int64_t>(key >> (2 * PoissonGrid::kBitsPerAxis))};
}
} // namespace

PoissonGrid::PoissonGrid(const Box3& bounds, double minimumDistance)
    : minimumDistance_(minimumDistance), cellSize_(minimumDistance / std::sqrt(3.0)) {
  if (!(minimumDistance > 0.0) || !std::isfinite(minimumDistance))
    throw InvalidInput("the minimum distance must be positive");
  // Two bricks of margin on every side: points on the bounds, rounded either
  // way, have bricks >= 1, so neighbour bricks never underflow.
  origin_ = bounds.min() - Vec3::Constant(6.0 * cellSize_);
  const Vec3 extent = bounds.sizes();
  for (int a = 0; a < 3; ++a) {
    const double bricks = std::ceil(extent[a] / (3.0 * cellSize_)) + 5.0;
    brickCounts_[a] = static_cast<std::uint64_t>(bricks);
    if (!(bricks < static_cast<double>(kAxisMask)))
      throw InvalidInput("the minimum distance " + std::to_string(minimumDistance) +
                         " is too small for an object of size " + std::to_string(extent[a]) + ": more than " +
                         std::to_string(kAxisMask) + " bricks along one axis");
  }
  if (static_cast<double>(brickCounts_[0]) * brickCounts_[1] * brickCounts_[2] * kPhases > 1.8e19)
    throw InvalidInput("the minimum distance " + std::to_string(minimumDistance) + " is too small for this object");
  brickOrdinals_ = brickCounts_[0] * brickCounts_[1] * brickCounts_[2];
}

std::uint64_t PoissonGrid::brickKeyOfSortKey(std::uint64_t sortKey) const {
  const std::uint64_t brick = sortKey / kPhases;
  return packBrickKey(static_cast<std::int64_t>(brick % brickCounts_[0]),
                      static_cast<std::int64_t>((brick / brickCounts_[0]) % brickCounts_[1]),
                      static_cast<std::int64_t>(brick / (brickCounts_[0] * brickCounts_[1])));
}

std::array<std::int64_t, 3> PoissonGrid::brickCoordinates(const Vec3& p) const {
  const auto c = cellCoordinates(p);
  std::array<std::int64_t, 3> b;
  for (int a = 0; a < 3; ++a)
    b[a] = std::clamp<std::int64_t>(c[a], 0, 3 * static_cast<std::int64_t>(brickCounts_[a]) - 1) / 3;
  return b;
}

Box3 PoissonGrid::cellBox(std::uint64_t brickKey, int local) const {
  const auto b = unpackBrickKey(brickKey);
  const Vec3 cell(static_cast<double>(3 * b[0] + local % 3), static_cast<double>(3 * b[1] + (local / 3) % 3),
                  static_cast<double>(3 * b[2] + local / 9));
  const Vec3 lo = origin_ + cellSize_ * cell;
  return Box3(lo, lo + Vec3::Constant(cellSize_));
}

std::int32_t PoissonGrid::findBrick(std::uint64_t key) const {
  const auto it = std::lower_bound(sortedKeys_.begin(), sortedKeys_.end(), key);
  return (it != sortedKeys_.end() && *it == key) ? sortedBricks_[static_cast<std::size_t>(it - sortedKeys_.begin())]
                                                 : -1;
}

PoissonGrid::BrickNeighbours PoissonGrid::neighbourBricks(std::uint64_t key) const {
  const auto b = unpackBrickKey(key);
  BrickNeighbours nb;
  int n = 0;
  for (int dk = -1; dk <= 1; ++dk)
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di)
        nb[n++] = (b[0] + di < 0 || b[1] + dj < 0 || b[2] + dk < 0)
                      ? -1
                      : findBrick(packBrickKey(b[0] + di, b[1] + dj, b[2] + dk));
  return nb;
}

void PoissonGrid::setBricks(std::vector<std::uint64_t> keys) {
  // Bricks that exist already change nothing; in the fill passes most do.
  if (!keys_.empty())
    keys.erase(std::remove_if(keys.begin(), keys.end(), [&](std::uint64_t k) { return findBrick(k) >= 0; }),
               keys.end());
  if (!std::is_sorted(keys.begin(), keys.end()))
    parallelSort(keys.begin(), keys.end(), [](std::uint64_t x, std::uint64_t y) { return x < y; });
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  if (keys.empty())
    return;

  const std::size_t old = keys_.size(), total = old + keys.size();
  if (total * kPhases >= static_cast<std::size_t>(std::numeric_limits<std::uint32_t>::max())) // sample numbers
    throw InvalidInput("too many grid bricks (" + std::to_string(total) + "): raise the minimum distance");
  if (old == 0) {
    // Room for the few bricks the fill passes add, so that they move nothing.
    const std::size_t room = total + total / 32 + 64;
    keys_.reserve(room);
    slots_.reserve(room);
    neighbours_.reserve(room);
  }
  keys_.insert(keys_.end(), keys.begin(), keys.end());
  slots_.resize(total);
  neighbours_.resize(total);
  auto occupancy = std::make_unique<std::atomic<std::uint32_t>[]>(total);
  for (std::size_t b = 0; b < old; ++b)
    occupancy[b].store(occupancy_[b].load(std::memory_order_relaxed), std::memory_order_relaxed);
  occupancy_ = std::move(occupancy);
  // Room for one sample per cell; the pages are only touched as samples come.
  auto samples = std::unique_ptr<Sample[]>(new Sample[kPhases * total]);
  std::copy(samples_.get(), samples_.get() + placed_.load(), samples.get());
  samples_ = std::move(samples);

  // The sorted index: the new keys merged into the old ones.
  std::vector<std::uint64_t> sortedKeys(total);
  std::vector<std::int32_t> sortedBricks(total);
  for (std::size_t i = 0, n = 0, out = 0; out < total; ++out)
    if (n == keys.size() || (i < old && sortedKeys_[i] < keys[n])) {
      sortedKeys[out] = sortedKeys_[i];
      sortedBricks[out] = sortedBricks_[i++];
    } else {
      sortedKeys[out] = keys[n];
      sortedBricks[out] = static_cast<std::int32_t>(old + n++);
    }
  sortedKeys_.swap(sortedKeys);
  sortedBricks_.swap(sortedBricks);

  if (old > 0) {
    // A few bricks added: look up their neighbours, and tell those they are
    // theirs (slot s seen from the other side is slot 26 - s).
    for (std::size_t b = old; b < total; ++b) {
      neighbours_[b] = neighbourBricks(keys_[b]);
      for (int slot = 0; slot < 27; ++slot)
        if (const std::int32_t n = neighbours_[b][slot]; n >= 0)
          neighbours_[n][26 - slot] = static_cast<std::int32_t>(b);
    }
    return;
  }
  // All bricks new, numbered in key order: neighbour (di, dj, dk) of brick key
  // k is key k + delta, monotone in k, so each of the 27 offsets is one
  // merge-like sweep over the sorted keys.
  parallelFor(
      0, total,
      [&](std::size_t first, std::size_t last) {
        int slot = 0;
        for (int dk = -1; dk <= 1; ++dk)
          for (int dj = -1; dj <= 1; ++dj)
            for (int di = -1; di <= 1; ++di, ++slot) {
              const std::int64_t delta =
                  di + dj * (std::int64_t{1} << kBitsPerAxis) + dk * (std::int64_t{1} << (2 * kBitsPerAxis));
              auto valid = [&](std::size_t b) {
                const auto c = unpackBrickKey(keys_[b]);
                return c[0] + di >= 0 && c[1] + dj >= 0 && c[2] + dk >= 0;
              };
              auto target = [&](std::size_t b) {
                return static_cast<std::uint64_t>(static_cast<std::int64_t>(keys_[b]) + delta);
              };
              std::size_t p = static_cast<std::size_t>(
                  std::lower_bound(keys_.begin(), keys_.end(), valid(first) ? target(first) : 0) - keys_.begin());
              for (std::size_t b = first; b < last; ++b) {
                if (!valid(b)) { // a brick on the grid's edge (the margin makes this rare)
                  neighbours_[b][slot] = -1;
                  continue;
                }
                const std::uint64_t t = target(b);
                while (p < total && keys_[p] < t)
                  ++p;
                neighbours_[b][slot] = (p < total && keys_[p] == t) ? static_cast<std::int32_t>(p) : -1;
              }
            }
      },
      4096);
}

const std::array<PoissonGrid::Stencil, PoissonGrid::kPhases>& PoissonGrid::stencils() {
  static const auto table = [] {
    std::array<std::array<std::uint32_t, 27>, kPhases> masks{};
    for (int local = 0; local < kPhases; ++local) {
      const int a[3] = {local % 3, (local / 3) % 3, local / 9};
      for (int dk = -2; dk <= 2; ++dk)
        for (int dj = -2; dj <= 2; ++dj)
          for (int di = -2; di <= 2; ++di) {
            const int d[3] = {di, dj, dk};
            int gap = 0;
            for (int x : d) {
              const int g = std::max(std::abs(x) - 1, 0);
              gap += g * g;
            }
            // Cells whose closest points are >= d apart (gap >= 3 cell sides squared) never conflict.
            if ((di == 0 && dj == 0 && dk == 0) || gap >= 3)
              continue;
            int slot = 0, loc = 0, stride = 1;
            for (int axis = 0; axis < 3; ++axis) {
              const int c = a[axis] + d[axis];              // -2..4
              const int bo = c < 0 ? -1 : (c >= 3 ? 1 : 0); // brick offset
              slot += (bo + 1) * stride;
              loc += (c - 3 * bo) * stride;
              stride *= 3;
            }
            masks[local][slot] |= 1u << loc;
          }
    }
    // Own brick first, then face, edge and corner neighbours.
    std::array<std::uint8_t, 27> order{};
    for (int i = 0; i < 27; ++i)
      order[i] = static_cast<std::uint8_t>(i);
    auto rank = [](int s) { return std::abs(s % 3 - 1) + std::abs((s / 3) % 3 - 1) + std::abs(s / 9 - 1); };
    std::stable_sort(order.begin(), order.end(), [&](std::uint8_t x, std::uint8_t y) { return rank(x) < rank(y); });
    std::array<Stencil, kPhases> stencils{};
    for (int local = 0; local < kPhases; ++local)
      for (const std::uint8_t slot : order)
        if (masks[local][slot]) {
          Stencil& st = stencils[local];
          st.slot[st.count] = slot;
          st.mask[st.count++] = masks[local][slot];
        }
    return stencils;
  }();
  return table;
}

} // namespace leaven

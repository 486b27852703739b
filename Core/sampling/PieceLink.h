#pragma once
/// \file PieceLink.h
/// Internal to the samplers that run distributed on the Poisson grid
/// (SurfaceSampler.cxx, VolumeBlueNoiseSampler.cxx): a piece's slab of brick
/// layers, its peers, and the steps of its PieceExchange. Not installed API.

#include "sampling/LatticeSlabs.h"
#include "sampling/PoissonGrid.h"
#include "support/Errors.h"
#include "support/PieceExchange.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

namespace leaven {

/// A sample on the wire: its brick and cell, its triangle and position.
struct WireSample {
  std::uint64_t key;
  std::int32_t local;
  std::int32_t tag;
  double x, y, z;
};

template <class T> void appendRecord(std::vector<char>& buffer, const T& record) {
  const std::size_t n = buffer.size();
  buffer.resize(n + sizeof(T));
  std::memcpy(buffer.data() + n, &record, sizeof(T));
}

template <class T, class F> void forEachRecord(const std::vector<char>& buffer, const F& f) {
  if (buffer.size() % sizeof(T) != 0)
    throw Error("a distributed sampling received a truncated message");
  for (std::size_t at = 0; at < buffer.size(); at += sizeof(T)) {
    T record;
    std::memcpy(&record, buffer.data() + at, sizeof(T));
    f(record);
  }
}

/// This piece's part of a distributed sampling: its slab of brick layers
/// (whole layers of 3 x 3 x 3 cells, so that a phase's cells are split between
/// the pieces as they are between threads, and the z-major output order
/// makes the slabs' outputs consecutive), its peers (the pieces whose slabs
/// are within the ghost layers of its own), and the steps of the exchange.
/// With one piece, or none to talk to, steps only run their work.
class PieceLink {
public:
  /// Bit of a step's flags: this piece has gap cells to fill this round.
  static constexpr unsigned kHasGaps = 2u;

  /// Piece \p piece of \p pieces, over \p layers brick layers whose estimated
  /// work is \p work (one value per layer; unused for one piece); a piece
  /// receives the samples within \p ghostLayers layers of its slab.
  PieceLink(int piece, int pieces, PieceExchange* exchange, std::int64_t layers, const std::vector<double>& work,
            std::int64_t ghostLayers)
      : piece_(piece), pieces_(std::max(pieces, 1)), exchange_(pieces > 1 ? exchange : nullptr) {
    bounds_ = {0, layers};
    if (pieces_ > 1) {
      bounds_ = splitByWork(work, pieces_);
      if (exchange_) {
        // This piece's slab and the ghost layers around it.
        double mine = 0.0, total = 0.0;
        for (std::int64_t k = 0; k < layers; ++k) {
          total += work[static_cast<std::size_t>(k)];
          if (k >= bounds_[piece_] - ghostLayers && k < bounds_[piece_ + 1] + ghostLayers)
            mine += work[static_cast<std::size_t>(k)];
        }
        share_ = std::min(1.0, mine / std::max(total, 1e-300));
      }
    }
    first_ = bounds_[pieces_ > 1 ? piece_ : 0];
    last_ = bounds_[pieces_ > 1 ? piece_ + 1 : 1];
    if (!exchange_ || first_ >= last_)
      return;
    for (int q = 0; q < pieces_; ++q) {
      const std::int64_t q0 = bounds_[q], q1 = bounds_[q + 1];
      if (q == piece_ || q0 >= q1 || q1 + ghostLayers <= first_ || q0 >= last_ + ghostLayers)
        continue;
      peers_.push_back(q);
      sendFirst_.push_back(std::max(first_, q0 - ghostLayers));
      sendLast_.push_back(std::min(last_, q1 + ghostLayers));
    }
  }

  /// Whether the pieces talk (else this process samples everything).
  bool distributed() const { return exchange_ != nullptr; }
  std::int64_t firstLayer() const { return first_; }
  std::int64_t lastLayer() const { return last_; }
  const std::vector<int>& peers() const { return peers_; }
  /// The samples of \p grid within \p reach brick layers below the slab
  /// (into \p before) and above it (into \p after), in output order: the
  /// other pieces' particles next to this one's.
  void collectNeighbours(const PoissonGrid& grid, std::int64_t reach, std::vector<Vec3>& before,
                         std::vector<Vec3>& after) const {
    const auto collect = [&](std::int64_t from, std::int64_t to, std::vector<Vec3>& into) {
      grid.forEachSample(PoissonGrid::layerKey(std::max<std::int64_t>(from, 0)),
                         PoissonGrid::layerKey(std::max<std::int64_t>(to, 0)),
                         [&](const Vec3& p, std::int32_t, std::uint64_t, int) { into.push_back(p); });
    };
    collect(first_ - reach, first_, before);
    collect(last_, last_ + reach, after);
  }
  /// The fraction of the whole work this process does (for the memory estimate).
  double share() const { return share_; }
  bool owns(std::uint64_t brickKey) const {
    const std::int64_t layer = PoissonGrid::layerOfKey(brickKey);
    return layer >= first_ && layer < last_;
  }
  /// Whether peer \p i is to see the samples of this brick.
  bool sendsTo(std::size_t i, std::uint64_t brickKey) const {
    const std::int64_t layer = PoissonGrid::layerOfKey(brickKey);
    return layer >= sendFirst_[i] && layer < sendLast_[i];
  }
  bool nearAnyPeer(std::uint64_t brickKey) const {
    for (std::size_t i = 0; i < peers_.size(); ++i)
      if (sendsTo(i, brickKey))
        return true;
    return false;
  }

  /// Runs work(outgoing), which fills one buffer per peer and returns this
  /// piece's flags, then exchanges the buffers and the flags. An exception of the work is sent to every piece as
  /// a failure and rethrown; another piece's failure throws PieceFailed here.
  /// Returns the OR of every piece's flags.
  template <class Work> unsigned step(const Work& work) {
    std::vector<std::vector<char>> outgoing(peers_.size());
    if (!exchange_)
      return work(outgoing);
    std::exception_ptr error;
    unsigned flags = 0;
    try {
      flags = work(outgoing);
    } catch (...) {
      error = std::current_exception();
      outgoing.assign(peers_.size(), {});
    }
    incoming_.clear();
    const unsigned all =
        exchange_->exchange(peers_, outgoing, incoming_, flags | (error ? PieceExchange::kFailed : 0u));
    ++steps_;
    for (const std::vector<char>& b : outgoing) {
      ++buffers_;
      bytes_ += b.size();
    }
    if (error)
      std::rethrow_exception(error);
    if (all & PieceExchange::kFailed)
      throw PieceFailed();
    if (incoming_.size() != peers_.size())
      throw Error("a distributed sampling received " + std::to_string(incoming_.size()) + " messages from " +
                  std::to_string(peers_.size()) + " peers");
    return all;
  }

  /// Adds a sample of this piece's brick to the buffers of the peers that are to see it.
  void send(std::vector<std::vector<char>>& outgoing, std::uint64_t key, int local, const Vec3& p,
            std::int32_t tag) const {
    for (std::size_t i = 0; i < peers_.size(); ++i)
      if (sendsTo(i, key))
        appendRecord(outgoing[i], WireSample{key, local, tag, p.x(), p.y(), p.z()});
  }
  /// Adds a brick key to the buffers of the peers that are to see its samples.
  void sendKey(std::vector<std::vector<char>>& outgoing, std::uint64_t key) const {
    for (std::size_t i = 0; i < peers_.size(); ++i)
      if (sendsTo(i, key))
        appendRecord(outgoing[i], key);
  }
  /// The brick keys the last step received.
  std::vector<std::uint64_t> receivedKeys() const {
    std::vector<std::uint64_t> keys;
    for (const std::vector<char>& b : incoming_)
      forEachRecord<std::uint64_t>(b, [&](std::uint64_t k) { keys.push_back(k); });
    return keys;
  }
  /// Places the samples the last step received in their (existing) bricks.
  void placeReceived(PoissonGrid& grid) {
    for (const std::vector<char>& b : incoming_)
      forEachRecord<WireSample>(b, [&](const WireSample& s) {
        const std::int32_t brick = grid.findBrick(s.key);
        if (brick < 0 || s.local < 0 || s.local >= PoissonGrid::kPhases || grid.occupied({brick, s.local}))
          throw Error("a distributed sampling received a sample for a cell it cannot hold");
        grid.place({brick, s.local}, Vec3(s.x, s.y, s.z), s.tag);
        ++received_;
      });
  }

  /// Steps taken, buffers and bytes sent, samples received.
  std::size_t steps() const { return steps_; }
  std::size_t buffers() const { return buffers_; }
  std::size_t bytes() const { return bytes_; }
  std::size_t received() const { return received_; }

private:
  int piece_, pieces_;
  PieceExchange* exchange_;
  std::vector<std::int64_t> bounds_;
  std::int64_t first_ = 0, last_ = 0;
  double share_ = 1.0;
  std::vector<int> peers_;
  std::vector<std::int64_t> sendFirst_, sendLast_;
  std::vector<std::vector<char>> incoming_;
  std::size_t steps_ = 0, buffers_ = 0, bytes_ = 0, received_ = 0;
};

} // namespace leaven

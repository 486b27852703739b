#pragma once
/// \file RandomStream.h
/// A seeded, counter-based random source. Each stream is identified by
/// (seed, stream id) -- typically a cell or an item index -- and draw k of a
/// stream is a pure function of (seed, stream id, k). Results therefore do not
/// depend on the standard library, on the order in which streams are used, or
/// on the number of threads.
///
/// The bits come from the SplitMix64 finaliser (Steele, Lea, Flood 2014) applied
/// to a Weyl sequence keyed by the stream; floating point conversion is done
/// here, not by <random>.

#include <cstdint>

namespace leaven {

/// SplitMix64's 64-bit finaliser: a bijective, well-avalanching mixer.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

class RandomStream {
public:
  /// Stream \p stream of the family selected by \p seed.
  constexpr RandomStream(std::uint64_t seed, std::uint64_t stream)
      : key_(mix64(mix64(seed + 0x632BE59BD9B4E019ULL) ^ (stream * 0x9E3779B97F4A7C15ULL + 0xD1B54A32D192ED03ULL))) {}

  /// Skips \p n draws: draw k of a stream is reachable in O(1).
  constexpr void discard(std::uint64_t n) { counter_ += n; }

  /// The next 64 random bits.
  constexpr std::uint64_t bits() {
    ++counter_;
    return mix64(key_ + counter_ * 0x9E3779B97F4A7C15ULL);
  }

  /// Uniform double in [0, 1), 53 random bits.
  constexpr double uniform() { return static_cast<double>(bits() >> 11) * 0x1.0p-53; }

  /// Uniform double in [lo, hi).
  constexpr double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  /// Uniform integer in [0, n), n > 0 (Lemire's multiply-shift; the bias is below 2^-64 * n).
  std::uint64_t below(std::uint64_t n) {
    return static_cast<std::uint64_t>((static_cast<unsigned __int128>(bits()) * n) >> 64);
  }

private:
  std::uint64_t key_;
  std::uint64_t counter_ = 0;
};

} // namespace leaven

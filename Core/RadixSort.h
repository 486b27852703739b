#pragma once
/// \file RadixSort.h
/// Stable least-significant-digit radix sort of 64-bit keys, returning the
/// permutation. O(n * p) for p = ceil(bits of the largest key / 11) passes;
/// equal keys keep their input order, so the result is deterministic.

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace leaven {

namespace detail {

/// Stable LSD passes of 11 bits over bits [first, last) of \p values.
inline void radixPasses(std::vector<std::uint64_t>& values, int first, int last) {
  constexpr int kBits = 11;
  constexpr std::size_t kBuckets = std::size_t{1} << kBits;
  std::vector<std::uint64_t> next(values.size());
  std::vector<std::size_t> count(kBuckets);
  for (int shift = first; shift < last; shift += kBits) {
    std::fill(count.begin(), count.end(), 0);
    for (std::uint64_t v : values)
      ++count[(v >> shift) & (kBuckets - 1)];
    std::size_t sum = 0;
    for (std::size_t& c : count)
      sum += std::exchange(c, sum);
    for (std::uint64_t v : values)
      next[count[(v >> shift) & (kBuckets - 1)]++] = v;
    values.swap(next);
  }
}

inline int bitWidth(std::uint64_t x) { return x ? 64 - __builtin_clzll(x) : 0; }

} // namespace detail

/// order[i] = index of the i-th smallest key. \pre keys.size() < 2^32.
inline std::vector<std::uint32_t> radixSortedOrder(const std::vector<std::uint64_t>& keys) {
  const std::size_t n = keys.size();
  const std::uint64_t largest = n ? *std::max_element(keys.begin(), keys.end()) : 0;
  const int keyBits = detail::bitWidth(largest);
  std::vector<std::uint32_t> order(n);
  if (keyBits <= 32) {
    // Key and index packed in one word: the passes stream through memory
    // instead of gathering keys[order[i]], and only the key bits are sorted
    // (the indices start in order and the passes are stable).
    std::vector<std::uint64_t> packed(n);
    for (std::size_t i = 0; i < n; ++i)
      packed[i] = keys[i] << 32 | i;
    detail::radixPasses(packed, 32, 32 + keyBits);
    for (std::size_t i = 0; i < n; ++i)
      order[i] = static_cast<std::uint32_t>(packed[i]);
    return order;
  }
  // Wide keys: sort (key, index) through the permutation.
  constexpr int kBits = 11;
  constexpr std::size_t kBuckets = std::size_t{1} << kBits;
  std::vector<std::uint32_t> next(n);
  for (std::size_t i = 0; i < n; ++i)
    order[i] = static_cast<std::uint32_t>(i);
  std::vector<std::size_t> count(kBuckets);
  for (int shift = 0; shift < keyBits; shift += kBits) {
    std::fill(count.begin(), count.end(), 0);
    for (std::size_t i = 0; i < n; ++i)
      ++count[(keys[i] >> shift) & (kBuckets - 1)];
    std::size_t sum = 0;
    for (std::size_t& c : count)
      sum += std::exchange(c, sum);
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t idx = order[i];
      next[count[(keys[idx] >> shift) & (kBuckets - 1)]++] = idx;
    }
    order.swap(next);
  }
  return order;
}

} // namespace leaven

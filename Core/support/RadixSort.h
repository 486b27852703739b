#pragma once
/// \file RadixSort.h
/// Stable least-significant-digit radix sort of 64-bit keys, returning the
/// permutation. O(n * p) for p = ceil(bits of the largest key / 12) passes;
/// equal keys keep their input order, so the result is deterministic.

#include "support/Parallel.h"
#include "support/Uninitialized.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace leaven {

namespace detail {

constexpr int kMaximumRadixBits = 12; ///< digits of up to 4096 values: the counts stay in cache

/// Stable LSD passes over \p items for the digits of keys below 2^keyBits;
/// digitOf(item, shift, mask) is the item's key >> shift, masked. The fewest
/// passes of at most kMaximumRadixBits bits, all of the same width.
/// Each pass counts and scatters a fixed set of chunks in parallel (chunk c
/// writes after every chunk before it for the same digit), so the output is
/// the unique stable order whatever the thread count.
template <class Vector, class Digit> void radixPasses(Vector& items, int keyBits, const Digit& digitOf) {
  using T = typename Vector::value_type;
  const int passes = (keyBits + kMaximumRadixBits - 1) / kMaximumRadixBits;
  if (passes == 0)
    return;
  const int width = (keyBits + passes - 1) / passes;
  const std::size_t digits = std::size_t{1} << width;
  const std::uint64_t mask = digits - 1;
  const std::size_t n = items.size();
  const std::size_t chunks = std::clamp<std::size_t>(n / 65536, 1, 16);
  const std::size_t chunkSize = (n + chunks - 1) / chunks;
  BufferVector<T> buffer(n);
  T* from = items.data();
  T* to = buffer.data();
  std::vector<std::size_t> count(chunks * digits);
  for (int shift = 0; shift < passes * width; shift += width) {
    parallelFor(0, chunks, [&](std::size_t c0, std::size_t c1) {
      for (std::size_t c = c0; c < c1; ++c) {
        std::size_t* local = count.data() + c * digits;
        std::fill(local, local + digits, 0);
        for (std::size_t i = c * chunkSize; i < std::min(n, (c + 1) * chunkSize); ++i)
          ++local[digitOf(from[i], shift, mask)];
      }
    });
    std::size_t sum = 0; // exclusive prefix over (digit, chunk)
    for (std::size_t digit = 0; digit < digits; ++digit)
      for (std::size_t c = 0; c < chunks; ++c)
        sum += std::exchange(count[c * digits + digit], sum);
    parallelFor(0, chunks, [&](std::size_t c0, std::size_t c1) {
      for (std::size_t c = c0; c < c1; ++c) {
        std::size_t* local = count.data() + c * digits;
        for (std::size_t i = c * chunkSize; i < std::min(n, (c + 1) * chunkSize); ++i)
          to[local[digitOf(from[i], shift, mask)]++] = from[i];
      }
    });
    std::swap(from, to);
  }
  if (from != items.data()) // an odd number of passes
    parallelFor(
        0, n, [&](std::size_t i0, std::size_t i1) { std::copy(from + i0, from + i1, items.data() + i0); }, 65536);
}

inline int bitWidth(std::uint64_t x) {
  return x ? 64 - __builtin_clzll(x) : 0;
}

} // namespace detail

/// order[i] = index of the i-th smallest key; when \p sortedKeys is given it
/// receives keys[order[i]]. The keys are taken by value: their buffer is
/// reused for the sort (pass them with std::move when done with them).
/// \pre keys.size() < 2^32.
inline BufferVector<std::uint32_t> radixSortedOrder(std::vector<std::uint64_t> keys,
                                                    std::vector<std::uint64_t>* sortedKeys = nullptr) {
  const std::size_t n = keys.size();
  const std::uint64_t largest = n ? *std::max_element(keys.begin(), keys.end()) : 0;
  const int keyBits = detail::bitWidth(largest);
  BufferVector<std::uint32_t> order(n);
  if (keyBits <= 32) {
    // Key and index packed in one word: the passes stream through memory
    // instead of gathering keys[order[i]], and only the key bits are sorted
    // (the indices start in order and the passes are stable).
    parallelFor(
        0, n,
        [&](std::size_t i0, std::size_t i1) {
          for (std::size_t i = i0; i < i1; ++i)
            keys[i] = keys[i] << 32 | i;
        },
        65536);
    detail::radixPasses(keys, keyBits,
                        [](std::uint64_t v, int shift, std::uint64_t mask) { return (v >> (32 + shift)) & mask; });
    parallelFor(
        0, n,
        [&](std::size_t i0, std::size_t i1) {
          for (std::size_t i = i0; i < i1; ++i) {
            order[i] = static_cast<std::uint32_t>(keys[i]);
            keys[i] >>= 32;
          }
        },
        65536);
    if (sortedKeys)
      *sortedKeys = std::move(keys);
    return order;
  }
  // Wide keys: sort the indices, reading each key through them.
  for (std::size_t i = 0; i < n; ++i)
    order[i] = static_cast<std::uint32_t>(i);
  detail::radixPasses(order, keyBits,
                      [&](std::uint32_t i, int shift, std::uint64_t mask) { return (keys[i] >> shift) & mask; });
  if (sortedKeys) {
    sortedKeys->resize(n);
    for (std::size_t i = 0; i < n; ++i)
      (*sortedKeys)[i] = keys[order[i]];
  }
  return order;
}

} // namespace leaven

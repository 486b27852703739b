#pragma once
/// \file Memory.h
/// The memory budget: every sampler and the signed distance field estimate
/// what they will allocate (their own buffers and, through the options'
/// extraBytesPerParticle, what the caller adds per output particle) and refuse
/// (LimitExceeded) before allocating when the estimate exceeds the limit.
///
/// The limit is an option (memoryLimit, bytes; the filters' MemoryLimit
/// property, in megabytes). 0 stands for the default: kDefaultMemoryFraction
/// of the memory this process may use, the smallest of the physical memory,
/// the control group's limit (cgroup v2 memory.max, v1 memory.limit_in_bytes)
/// and the address space left under RLIMIT_AS (ulimit -v).

#include <cstdint>
#include <string>

namespace leaven {

/// Half the usable memory: a sampling then leaves room for the rest of the
/// application (ParaView's own copy of the output, the renderer).
constexpr double kDefaultMemoryFraction = 0.5;

/// Bytes this process may use (see the file comment); recomputed per call.
std::uint64_t usableMemoryBytes();

/// \p requested when > 0, else kDefaultMemoryFraction * usableMemoryBytes().
std::uint64_t resolveMemoryLimit(std::uint64_t requested);

/// "5.52 GB (5523000000 bytes)": decimal units, and the exact count.
std::string formatBytes(double bytes);

/**
 * \throw LimitExceeded when \p bytes exceeds the resolved limit, with a message
 * that begins with \p what (say, "Radius 0.0006 gives about 1.2e+08 particles,
 * which"), then says how much memory that needs and the limit, and how to
 * raise it (MemoryLimit). The limit is resolved with resolveMemoryLimit().
 */
void checkMemory(const std::string& what, double bytes, std::uint64_t requestedLimit);

} // namespace leaven

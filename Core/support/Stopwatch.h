#pragma once
/// \file Stopwatch.h
/// Wall-clock seconds for the statistics the samplers report.

#include <chrono>

namespace leaven {

using Clock = std::chrono::steady_clock;

/// Seconds since \p start.
inline double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

} // namespace leaven

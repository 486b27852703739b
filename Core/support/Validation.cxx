#include "support/Validation.h"

#include "support/Errors.h"
#include "support/Parallel.h"

#include <cmath>
#include <cstdio>

namespace leaven {

std::string formatNumber(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", value);
  return buffer;
}

namespace {
[[noreturn]] void fail(const std::string& name, const std::string& range, const std::string& got) {
  throw InvalidInput(name + " must be " + range + ", got " + got);
}
} // namespace

void requirePositive(const std::string& name, double value) {
  if (!(std::isfinite(value) && value > 0.0))
    fail(name, "finite and > 0", formatNumber(value));
}

void requireNonNegative(const std::string& name, double value) {
  if (!(std::isfinite(value) && value >= 0.0))
    fail(name, "finite and >= 0", formatNumber(value));
}

void requireInInterval(const std::string& name, double value, double lo, double hi, bool openBelow) {
  const bool above = openBelow ? value > lo : value >= lo;
  if (!(std::isfinite(value) && above && value <= hi))
    fail(name, std::string("in ") + (openBelow ? "(" : "[") + formatNumber(lo) + ", " + formatNumber(hi) + "]",
         formatNumber(value));
}

void requireInRange(const std::string& name, long long value, long long lo, long long hi) {
  if (value < lo || value > hi)
    fail(name, "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", std::to_string(value));
}

void requireAtLeast(const std::string& name, long long value, long long lo) {
  if (value < lo)
    fail(name, ">= " + std::to_string(lo), std::to_string(value));
}

int hardwareThreads() {
  return effectiveThreadCount(0);
}

void checkThreads(const std::string& name, int threads, std::vector<std::string>& warnings) {
  if (threads < 0)
    fail(name, ">= 0 (0 = all " + std::to_string(hardwareThreads()) + " available)", std::to_string(threads));
  if (threads > hardwareThreads())
    warnings.push_back(name + " " + std::to_string(threads) + " is more than the " + std::to_string(hardwareThreads()) +
                       " threads available; using " + std::to_string(hardwareThreads()));
}

} // namespace leaven

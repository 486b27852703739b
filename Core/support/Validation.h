#pragma once
/// \file Validation.h
/// Checks of option values shared by the samplers' validateOptions(): each
/// throws InvalidInput naming the option (as the filters' property is named),
/// the value it got and the valid range, with numbers in a readable form.

#include <string>
#include <vector>

namespace leaven {

/// A number as %g prints it (6 significant digits): 0.02, 1e-09, 2.9951e+19,
/// nan, inf. Never 0.000000 for a tiny value, never 20 digits for a huge one.
std::string formatNumber(double value);

/// \throw InvalidInput unless \p value is finite and > 0.
void requirePositive(const std::string& name, double value);
/// \throw InvalidInput unless \p value is finite and >= 0.
void requireNonNegative(const std::string& name, double value);
/// \throw InvalidInput unless \p value is finite and in [lo, hi] (or (lo, hi] when \p openBelow).
void requireInInterval(const std::string& name, double value, double lo, double hi, bool openBelow = false);
/// \throw InvalidInput unless lo <= \p value <= hi.
void requireInRange(const std::string& name, long long value, long long lo, long long hi);
/// \throw InvalidInput unless \p value >= lo.
void requireAtLeast(const std::string& name, long long value, long long lo);

/// A thread count: 0 = all, negative is an error (InvalidInput), and above
/// the threads available (hardwareThreads()) it is clamped by
/// effectiveThreadCount(), which adds a warning to \p warnings.
void checkThreads(const std::string& name, int threads, std::vector<std::string>& warnings);

/// The threads this process may run on (TBB's default concurrency, which
/// follows the CPU affinity mask); 1 without TBB.
int hardwareThreads();

} // namespace leaven

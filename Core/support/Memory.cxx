#include "support/Memory.h"

#include "support/Errors.h"
#include "support/Validation.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>

#include <sys/resource.h>
#include <unistd.h>

namespace leaven {

namespace {

std::uint64_t physicalMemory() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page)
                               : std::numeric_limits<std::uint64_t>::max();
}

/// The first number in \p path, or max when absent or "max".
std::uint64_t readLimit(const char* path) {
  std::ifstream in(path);
  std::string word;
  if (!(in >> word) || word == "max")
    return std::numeric_limits<std::uint64_t>::max();
  try {
    return std::stoull(word);
  } catch (const std::exception&) {
    return std::numeric_limits<std::uint64_t>::max();
  }
}

/// Address space left under RLIMIT_AS: the limit less what is mapped already.
std::uint64_t addressSpaceLeft() {
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY)
    return std::numeric_limits<std::uint64_t>::max();
  std::ifstream statm("/proc/self/statm");
  std::uint64_t pages = 0;
  statm >> pages;
  const std::uint64_t used = pages * static_cast<std::uint64_t>(sysconf(_SC_PAGE_SIZE));
  const auto cap = static_cast<std::uint64_t>(limit.rlim_cur);
  return cap > used ? cap - used : 0;
}

} // namespace

std::uint64_t usableMemoryBytes() {
  return std::min({physicalMemory(), readLimit("/sys/fs/cgroup/memory.max"),
                   readLimit("/sys/fs/cgroup/memory/memory.limit_in_bytes"), addressSpaceLeft()});
}

std::uint64_t resolveMemoryLimit(std::uint64_t requested) {
  return requested > 0 ? requested : static_cast<std::uint64_t>(kDefaultMemoryFraction * usableMemoryBytes());
}

std::string formatBytes(double bytes) {
  static const char* const units[] = {"bytes", "kB", "MB", "GB", "TB", "PB", "EB"};
  int u = 0;
  double v = bytes;
  while (v >= 1000.0 && u < 6) {
    v /= 1000.0;
    ++u;
  }
  char buffer[96];
  if (u == 0)
    std::snprintf(buffer, sizeof buffer, "%.0f bytes", bytes);
  else
    std::snprintf(buffer, sizeof buffer, "%.3g %s (%.0f bytes)", v, units[u], bytes);
  return buffer;
}

void checkMemory(const std::string& what, double bytes, std::uint64_t requestedLimit) {
  const std::uint64_t limit = resolveMemoryLimit(requestedLimit);
  if (!(bytes > static_cast<double>(limit)))
    return;
  const std::string whose =
      requestedLimit > 0 ? "the MemoryLimit set" : "MemoryLimit's default, half of the memory this process may use";
  throw LimitExceeded(what + " needs about " + formatBytes(bytes) + " of memory, more than " + formatBytes(limit) +
                      " (" + whose + "); raise MemoryLimit if the machine has the memory, or coarsen the sampling");
}

} // namespace leaven

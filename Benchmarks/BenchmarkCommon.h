#pragma once
// Shared by the benchmark programs: the paper's Table 1 cases, timing,
// memory, and the quality measures.
#include "quality/SamplingQuality.h"

#include <algorithm>
#include <chrono>
#include <string>
#include <sys/resource.h>
#include <sys/stat.h>
#include <vector>

namespace leaven::bench {

struct Case {
  std::string name, path;
  double scale;
};

/// The paper's Table 1 setting: normalise, then scale bunny x2, squirrel x3,
/// armadillo x6, dragon x12. Cases whose file is missing are left out.
inline std::vector<Case> paperCases(const std::string& folder) {
  const std::vector<Case> all = {{"bunny", folder + "/bunny.obj", 2.0},
                                 {"squirrel", folder + "/squirrel_demo_low.obj", 3.0},
                                 {"armadillo", folder + "/armadillo.obj", 6.0},
                                 {"dragon", folder + "/dragon.obj", 12.0}};
  std::vector<Case> present;
  struct stat st {};
  for (const Case& c : all)
    if (stat(c.path.c_str(), &st) == 0)
      present.push_back(c);
  return present;
}

inline double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Peak resident memory of this process so far.
inline double peakMemoryMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

using leaven::coverage;
using leaven::surfaceProbes;

} // namespace leaven::bench

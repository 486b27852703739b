#pragma once
// Helpers shared by the core tests: the quality measures (SamplingQuality.h)
// and the optional folder of real meshes.
#include "quality/SamplingQuality.h"

#include <algorithm>
#include <string>
#include <sys/stat.h>

namespace leaven::testing {

using leaven::coverage;
using leaven::minimumDistanceRatio;

/// The tests' probe points: stream 99 of the seed (the benchmarks use stream 1).
inline std::vector<Vec3> surfaceProbes(const TriangleMesh& m, std::size_t n, std::uint64_t seed) {
  return leaven::surfaceProbes(m, n, seed, 99);
}

/// The two meshes as one (b's vertices after a's), e.g. two interpenetrating shapes.
inline TriangleMesh joined(const TriangleMesh& a, const TriangleMesh& b) {
  TriangleMesh m = a;
  const auto shift = static_cast<std::int32_t>(a.vertices.size());
  m.vertices.insert(m.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (auto t : b.triangles)
    m.triangles.push_back({t[0] + shift, t[1] + shift, t[2] + shift});
  return m;
}

/// The shared folder of real meshes, or "" when it is absent.
inline std::string sharedMesh(const std::string& name) {
  const std::string path = std::string(LEAVEN_SHARED_MESHES) + "/" + name;
  struct stat st {};
  return stat(path.c_str(), &st) == 0 ? path : std::string();
}

} // namespace leaven::testing

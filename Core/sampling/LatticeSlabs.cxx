#include "sampling/LatticeSlabs.h"

#include <algorithm>
#include <cmath>

namespace leaven {

std::vector<double> planeWork(const TriangleMesh& mesh, const PlaneWorkOptions& o) {
  const auto planes = static_cast<std::size_t>(std::max<std::int64_t>(o.planes, 0));
  std::vector<double> area(planes, 0.0), perimeter(planes, 0.0);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Vec3 v[3] = {mesh.corner(t, 0), mesh.corner(t, 1), mesh.corner(t, 2)};
    const Vec3 normal = (v[1] - v[0]).cross(v[2] - v[0]);
    const double lo = std::min({v[0].z(), v[1].z(), v[2].z()}), hi = std::max({v[0].z(), v[1].z(), v[2].z()});
    // Planes z0 + k dz with lo <= z < hi.
    const auto first = static_cast<std::int64_t>(std::max(0.0, std::ceil((lo - o.z0) / o.dz)));
    const auto last = std::min<std::int64_t>(o.planes - 1, static_cast<std::int64_t>(std::floor((hi - o.z0) / o.dz)));
    for (std::int64_t k = first; k <= last; ++k) {
      const double z = o.z0 + static_cast<double>(k) * o.dz;
      if (z < lo || z >= hi)
        continue;
      // The segment where the plane cuts the triangle: its two crossing edges.
      Vec3 ends[2];
      int found = 0;
      for (int e = 0; e < 3 && found < 2; ++e) {
        const Vec3 &a = v[e], &b = v[(e + 1) % 3];
        if ((a.z() <= z) != (b.z() <= z))
          ends[found++] = a + (b - a) * ((z - a.z()) / (b.z() - a.z()));
      }
      if (found < 2)
        continue;
      // Oriented counter-clockwise around the inside (viewed from +z): along z x n.
      if ((ends[1] - ends[0]).dot(Vec3::UnitZ().cross(normal)) < 0.0)
        std::swap(ends[0], ends[1]);
      area[k] += 0.5 * (ends[0].x() * ends[1].y() - ends[0].y() * ends[1].x());
      perimeter[k] += (ends[1] - ends[0]).norm();
    }
  }
  std::vector<double> work(planes);
  for (std::size_t k = 0; k < planes; ++k) {
    const double mesh = std::abs(area[k]); // the sign says how the mesh is wound
    const double inside = o.invert ? std::max(0.0, o.boxArea - mesh) : mesh;
    const double band = perimeter[k] * o.bandWidth;
    work[k] = (inside + kBandCost * band) / o.pointArea + 1.0; // + 1: an empty plane still costs its scan
  }
  return work;
}

std::vector<std::int64_t> splitByWork(const std::vector<double>& work, int pieces) {
  pieces = std::max(pieces, 1);
  double total = 0.0;
  for (double w : work)
    total += w;
  std::vector<std::int64_t> bounds(static_cast<std::size_t>(pieces) + 1, 0);
  bounds.back() = static_cast<std::int64_t>(work.size());
  double sum = 0.0;
  std::size_t k = 0;
  for (int p = 1; p < pieces; ++p) {
    const double target = total * p / pieces;
    // The first plane whose cumulative work, counted to its middle, reaches the target.
    while (k < work.size() && sum + 0.5 * work[k] < target)
      sum += work[k++];
    bounds[p] = static_cast<std::int64_t>(k);
  }
  return bounds;
}

} // namespace leaven

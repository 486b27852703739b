#include "sampling/GridSurfaces.h"

#include "support/Errors.h"
#include "support/Parallel.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

namespace leaven::grid {

std::shared_ptr<const MeshData> meshData(const SignedDistanceField& field) {
  const TriangleMesh& mesh = field.exact().mesh();
  auto data = std::make_shared<MeshData>();
  data->orientation = field.orientation();
  if (field.stats().sign == SignMethod::PseudoNormal)
    data->normals = field.pseudoNormals();
  data->triangles.reserve(field.exact().entryCount());
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Vec3 area = mesh.areaVector(i);
    if (mesh.isDegenerate(i)) // no part of the surface, nor of the distance tree
      continue;
    Triangle tri;
    tri.a = mesh.corner(i, 0);
    tri.b = mesh.corner(i, 1);
    tri.c = mesh.corner(i, 2);
    tri.box = Box3(tri.a);
    tri.box.extend(tri.b);
    tri.box.extend(tri.c);
    tri.normal = area.normalized();
    tri.absNormal = tri.normal.cwiseAbs();
    tri.offset = tri.normal.dot(tri.a);
    tri.id = static_cast<std::int32_t>(i);
    data->triangles.push_back(tri);
  }
  if (data->triangles.size() != field.exact().entryCount() ||
      (field.stats().sign == SignMethod::PseudoNormal && !data->normals))
    throw Error("internal: the grid sampler's triangles do not match the field's distance tree");
  return data;
}

void binTriangles(Surface& s, const LatticeLayout& lattice, const BrickGrid& bricks, double band) {
  const std::vector<Triangle>& triangles = *s.triangles;
  const std::size_t nt = triangles.size();
  auto brickRange = [&](const Triangle& t, std::int64_t lo[3], std::int64_t hi[3]) {
    for (int a = 0; a < 3; ++a) {
      const double first = static_cast<double>(lattice.first[a]); // |first| < 2^52: exact
      const double c0 = std::floor((t.box.min()[a] - band - lattice.anchor[a]) / lattice.geometry.cell[a]) - first;
      const double c1 = std::floor((t.box.max()[a] + band - lattice.anchor[a]) / lattice.geometry.cell[a]) - first;
      const double b0 = std::floor(c0 / kBrickCells), b1 = std::floor(c1 / kBrickCells);
      lo[a] = static_cast<std::int64_t>(std::clamp(b0, 0.0, static_cast<double>(bricks.n[a])));
      hi[a] = static_cast<std::int64_t>(std::clamp(b1 + 1.0, 0.0, static_cast<double>(bricks.n[a])));
    }
  };
  auto forBricks = [&](std::size_t t, auto&& f) {
    std::int64_t lo[3], hi[3];
    brickRange(triangles[t], lo, hi);
    for (std::int64_t k = lo[2]; k < hi[2]; ++k)
      for (std::int64_t j = lo[1]; j < hi[1]; ++j)
        for (std::int64_t i = lo[0]; i < hi[0]; ++i) {
          const std::size_t id = bricks.index(i, j, k);
          if (mayComeWithin(triangles[t], cellBox(lattice, bricks.block(lattice, id)), band))
            f(id);
        }
  };
  std::vector<std::atomic<std::uint32_t>> counts(bricks.size());
  for (auto& c : counts)
    c.store(0, std::memory_order_relaxed);
  parallelFor(
      0, nt,
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t t = begin; t < end; ++t)
          forBricks(t, [&](std::size_t id) { counts[id].fetch_add(1, std::memory_order_relaxed); });
      },
      256);
  s.binStart.assign(bricks.size() + 1, 0);
  std::uint64_t total = 0;
  for (std::size_t b = 0; b < bricks.size(); ++b) {
    s.binStart[b] = static_cast<std::uint32_t>(total);
    total += counts[b].load(std::memory_order_relaxed);
    if (total > std::numeric_limits<std::uint32_t>::max())
      throw InvalidInput("too many triangle-brick pairs for the lattice; use a larger radius");
    counts[b].store(static_cast<std::uint32_t>(s.binStart[b]), std::memory_order_relaxed);
  }
  s.binStart[bricks.size()] = static_cast<std::uint32_t>(total);
  s.bins.resize(static_cast<std::size_t>(total));
  parallelFor(
      0, nt,
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t t = begin; t < end; ++t)
          forBricks(t, [&](std::size_t id) {
            s.bins[counts[id].fetch_add(1, std::memory_order_relaxed)] = static_cast<std::int32_t>(t);
          });
      },
      256);
  // Sorted, so ties between equidistant triangles break the same way every run.
  parallelFor(
      0, bricks.size(),
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t b = begin; b < end; ++b)
          std::sort(s.bins.begin() + s.binStart[b], s.bins.begin() + s.binStart[b + 1]);
      },
      64);
}

Surface makeSurface(const SignedDistanceField& field, bool wantInside, double clearance) {
  Surface s;
  s.field = &field;
  s.mesh = &field.exact().mesh();
  s.wantInside = wantInside;
  s.data = meshData(field);
  s.triangles = &s.data->triangles;
  s.bounds = field.meshBounds();
  s.quick = grown(s.bounds, wantInside ? -clearance : clearance);
  return s;
}

} // namespace leaven::grid

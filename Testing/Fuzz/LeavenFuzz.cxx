// Fuzz target of the core: each input is decoded into a triangle mesh (a
// random soup, or a jittered, rescaled, possibly inverted box, sphere or
// torus) and the parameters of one sampler (surface, grid, blue noise) or of
// the signed distance field, which then runs. An input passes when the core
// either throws one of its own errors (leaven::Error: bad input, a limit) or
// returns output that keeps the guarantees, checked here by brute force:
//  - surface: samples on their triangle, pairwise at least the minimum
//    distance apart (the Euclidean or the geodesic one);
//  - grid and blue noise: particles inside (or, inverted, outside) the mesh
//    with their clearance from the surface, pairwise at least 2r apart (blue
//    noise after relaxation: inside and clearance only);
//  - field: exactSignedDistance() is the distance to the nearest triangle with
//    the field's own sign (exactInside()), value() is finite.
// Anything else (a crash, a sanitizer report, another exception, a violated
// guarantee) aborts. Built with libFuzzer when the compiler has it; else
// FuzzDriver.cxx feeds it seeded random inputs.

#include "domain/VolumeDomain.h"
#include "mesh/MeshPreparation.h"
#include "mesh/Shapes.h"
#include "mesh/TriangleMesh.h"
#include "sampling/SurfaceSampler.h"
#include "sampling/VolumeBlueNoiseSampler.h"
#include "sampling/VolumeGridSampler.h"
#include "sdf/SignedDistanceField.h"
#include "support/Errors.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <new>
#include <unordered_map>
#include <vector>

using namespace leaven;

namespace {

/// Reads the input as a stream of small values; zeros once it runs out, so
/// every input (also the empty one) decodes to something. The rarer variants
/// (a hole, invert, relax) take large bytes: a short input gives a closed box.
class Reader {
public:
  Reader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  std::uint32_t u16() { return static_cast<std::uint32_t>(byte()) | static_cast<std::uint32_t>(byte()) << 8; }
  /// An integer in [lo, hi].
  int integer(int lo, int hi) { return lo + static_cast<int>(u16() % static_cast<std::uint32_t>(hi - lo + 1)); }
  /// A number in [lo, hi] (65536 steps).
  double number(double lo, double hi) { return lo + (hi - lo) * (u16() / 65535.0); }
  bool flag() { return byte() & 1; }
  std::uint64_t seed() {
    std::uint64_t s = 0;
    for (int i = 0; i < 4; ++i)
      s = s << 8 | byte();
    return s;
  }

private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

[[noreturn]] void fail(const char* what, double a = 0.0, double b = 0.0) {
  std::fprintf(stderr, "LeavenFuzz: guarantee violated: %s (%.17g vs %.17g)\n", what, a, b);
  std::abort();
}

// --- brute force ------------------------------------------------------------

/// Closest point to p on triangle (a, b, c) (Ericson, Real-Time Collision Detection 5.1.5).
Vec3 closestOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0)
    return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3)
    return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0)
    return a + ab * (d1 / (d1 - d3));
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6)
    return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0)
    return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

double distanceToMesh(const TriangleMesh& mesh, const Vec3& p) {
  double best = INFINITY;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    best = std::min(best,
                    (p - closestOnTriangle(p, mesh.corner(t, 0), mesh.corner(t, 1), mesh.corner(t, 2))).squaredNorm());
  return std::sqrt(best);
}

/// The smallest distance between two of \p points (a hash grid of cell
/// \p cell: pairs closer than it are found), or infinity.
template <class Distance>
double smallestPairDistance(const std::vector<Vec3>& points, double cell, const Distance& distance) {
  auto key = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    return static_cast<std::uint64_t>(i) * 73856093u ^ static_cast<std::uint64_t>(j) * 19349663u ^
           static_cast<std::uint64_t>(k) * 83492791u;
  };
  auto index = [&](double x) { return static_cast<std::int64_t>(std::floor(x / cell)); };
  std::unordered_multimap<std::uint64_t, std::size_t> grid;
  double best = INFINITY;
  for (std::size_t n = 0; n < points.size(); ++n) {
    const Vec3& p = points[n];
    const std::int64_t i = index(p.x()), j = index(p.y()), k = index(p.z());
    for (std::int64_t di = -1; di <= 1; ++di)
      for (std::int64_t dj = -1; dj <= 1; ++dj)
        for (std::int64_t dk = -1; dk <= 1; ++dk) {
          auto range = grid.equal_range(key(i + di, j + dj, k + dk));
          for (auto it = range.first; it != range.second; ++it)
            best = std::min(best, distance(it->second, n));
        }
    grid.emplace(key(i, j, k), n);
  }
  return best;
}

// --- inputs -------------------------------------------------------------------

TriangleMesh decodeMesh(Reader& in) {
  TriangleMesh mesh;
  const int kind = in.integer(0, 3);
  if (kind == 3) {
    // A soup: vertices on a coarse lattice (so some coincide or line up),
    // triangles of any three of them (degenerate, duplicated, crossing ...).
    const int vertices = in.integer(3, 24), triangles = in.integer(1, 32);
    std::vector<double> xyz;
    for (int v = 0; v < 3 * vertices; ++v)
      xyz.push_back(in.integer(-4, 4) * 0.25 + (in.flag() ? in.number(-1e-3, 1e-3) : 0.0));
    std::vector<std::int64_t> indices;
    for (int t = 0; t < 3 * triangles; ++t)
      indices.push_back(in.integer(0, vertices - 1));
    mesh = TriangleMesh::fromArrays(xyz.data(), static_cast<std::size_t>(vertices), indices.data(),
                                    static_cast<std::size_t>(triangles));
  } else {
    if (kind == 0)
      mesh = shapes::box(Vec3(-in.number(0.05, 1), -in.number(0.05, 1), -in.number(0.05, 1)),
                         Vec3(in.number(0.05, 1), in.number(0.05, 1), in.number(0.05, 1)), in.integer(1, 3));
    else if (kind == 1)
      mesh = shapes::sphere(in.number(0.1, 1), in.integer(0, 2));
    else
      mesh = shapes::torus(1.0, in.number(0.1, 0.6), in.integer(3, 16), in.integer(3, 10));
    // Jitter, a non-uniform scale, an inward orientation, a dropped triangle (a hole).
    const double jitter = in.flag() ? in.number(0, 0.05) : 0.0;
    const Vec3 scale(in.number(0.2, 3), in.number(0.2, 3), in.number(0.2, 3));
    for (Vec3& v : mesh.vertices)
      v = (v + jitter * Vec3(in.number(-1, 1), in.number(-1, 1), in.number(-1, 1))).cwiseProduct(scale);
    if (in.flag())
      for (TriangleMesh::Triangle& t : mesh.triangles)
        std::swap(t[1], t[2]);
    if (in.byte() >= 240 && mesh.triangles.size() > 1)
      mesh.triangles.erase(mesh.triangles.begin() + in.integer(0, static_cast<int>(mesh.triangles.size()) - 1));
  }
  return mesh;
}

PreparationOptions decodePreparation(Reader& in) {
  PreparationOptions p;
  p.normalize = in.flag();
  if (in.flag())
    p.scale = Vec3(in.number(0.5, 2), in.number(0.5, 2), in.number(0.5, 2));
  return p;
}

constexpr std::uint64_t kMemoryLimit = 512ull << 20;
/// What a fuzz function returns when the mesh did not qualify (not closed).
constexpr std::size_t kNotRun = ~std::size_t(0);

// --- samplers -----------------------------------------------------------------

std::size_t fuzzSurface(Reader& in, const TriangleMesh& mesh) {
  SurfaceOptions o;
  o.preparation = decodePreparation(in);
  o.density = in.number(1, 40);
  o.trials = in.integer(1, 12);
  o.norm = in.flag() ? DistanceNorm::Geodesic : DistanceNorm::Euclidean;
  o.seed = in.seed();
  o.fillGaps = in.flag();
  o.threads = in.integer(1, 2);
  o.outputFrame = OutputFrame::Prepared;
  o.memoryLimit = kMemoryLimit;
  const PreparedMesh prepared = prepareMesh(mesh, o.preparation);
  const double side = prepared.mesh.bounds().sizes().maxCoeff();
  o.minimumDistance = in.flag() ? 0.0 : in.number(0.04, 0.5) * side;
  const SurfaceSamples s = sampleSurface(mesh, o);

  if (s.normals.size() != s.positions.size() || s.triangles.size() != s.positions.size())
    fail("surface: one normal and one triangle per sample", double(s.normals.size()), double(s.positions.size()));
  const double d = s.minimumDistance, scale = std::max(side, d);
  for (std::size_t n = 0; n < s.positions.size(); ++n) {
    const std::int32_t t = s.triangles[n];
    if (t < 0 || static_cast<std::size_t>(t) >= mesh.triangles.size())
      fail("surface: input triangle id in range", t, double(mesh.triangles.size()));
    const Vec3& p = s.positions[n];
    const Vec3 a = prepared.mesh.corner(t, 0), b = prepared.mesh.corner(t, 1), c = prepared.mesh.corner(t, 2);
    const double off = (p - closestOnTriangle(p, a, b, c)).norm();
    if (!(off <= 1e-9 * scale))
      fail("surface: sample on its triangle", off, 1e-9 * scale);
  }
  const bool geodesic = o.norm == DistanceNorm::Geodesic;
  // The geodesic approximation is at least the chord, so pairs closer than d
  // in either norm are closer than d in Euclidean distance: the grid finds them.
  const double closest = smallestPairDistance(s.positions, d, [&](std::size_t i, std::size_t j) {
    return geodesic ? geodesicDistance(s.positions[i], s.normals[i], s.positions[j], s.normals[j])
                    : (s.positions[i] - s.positions[j]).norm();
  });
  if (!(closest >= d * (1 - 1e-9)))
    fail("surface: samples at least MinimumDistance apart", closest, d);
  return s.positions.size();
}

struct Field {
  PreparedMesh prepared;
  SignedDistanceField field;
};

/// The mesh's field, when the mesh is closed (every edge's traversals cancel:
/// the volume samplers' precondition); else null.
std::unique_ptr<Field> closedField(Reader& in, const TriangleMesh& mesh, double tolerance) {
  TriangleMesh cleaned = cleanMesh(mesh);
  if (validateMesh(cleaned).unbalancedEdges != 0)
    return nullptr;
  PreparedMesh prepared = prepareMesh(cleaned, decodePreparation(in));
  SdfOptions s;
  s.tolerance = tolerance;
  s.maximumDepth = in.integer(1, 4);
  s.maximumDegree = in.integer(2, 4);
  s.threads = in.integer(1, 2);
  s.memoryLimit = kMemoryLimit;
  SignedDistanceField field(prepared.mesh, s);
  return std::unique_ptr<Field>(new Field{std::move(prepared), std::move(field)});
}

/// Every particle in the domain (inside the mesh, or outside it in the
/// padded box when inverted) and at least \p clearance from the surface.
void checkVolume(const char* sampler, const Field& f, const std::vector<Vec3>& particles, double r,
                 double surfaceClearance, bool invert) {
  const double clearance = surfaceClearance * r * (1 - 1e-9);
  const double scale = f.field.meshBounds().sizes().maxCoeff();
  for (const Vec3& p : particles) {
    const double distance = distanceToMesh(f.prepared.mesh, p);
    if (!(distance >= clearance - 1e-12 * scale)) {
      std::fprintf(stderr, "LeavenFuzz: %s\n", sampler);
      fail("volume: particle clear of the surface", distance, clearance);
    }
    if (distance > 1e-9 * scale && f.field.exactInside(p) == invert) {
      std::fprintf(stderr, "LeavenFuzz: %s\n", sampler);
      fail(invert ? "volume: particle outside the mesh (invert)" : "volume: particle inside the mesh", distance, 0);
    }
  }
}

std::size_t fuzzGrid(Reader& in, const TriangleMesh& mesh) {
  std::unique_ptr<Field> f = closedField(in, mesh, in.flag() ? 0.0 : in.number(1e-2, 0.2));
  if (!f)
    return kNotRun;
  VolumeGridOptions o;
  const double side = f->field.meshBounds().sizes().maxCoeff();
  o.radius = in.number(0.05, 0.3) * side;
  o.lattice = static_cast<Lattice>(in.integer(0, 3));
  o.surfaceClearance = in.flag() ? 0.0 : in.number(0, 2);
  o.invert = in.byte() >= 208;
  o.boxPadding = in.number(0, 3);
  o.origin = in.flag() ? LatticeOrigin::World : LatticeOrigin::BoundingBox;
  o.signedDistance = in.flag();
  o.maximumParticles = 8000;
  o.threads = in.integer(1, 2);
  o.memoryLimit = kMemoryLimit;
  o.toPrepared = f->prepared.toPrepared;
  o.outputFrame = OutputFrame::Prepared;
  const VolumeGridSamples s = sampleVolumeGrid(f->field, o);
  checkVolume("grid", *f, s.positions, o.radius, o.surfaceClearance, o.invert);
  if (o.signedDistance) {
    if (s.signedDistance.size() != s.positions.size())
      fail("grid: one signed distance per particle", double(s.signedDistance.size()), double(s.positions.size()));
    for (std::size_t n = 0; n < s.positions.size(); ++n) {
      const double exact = distanceToMesh(f->prepared.mesh, s.positions[n]);
      if (!(std::abs(std::abs(s.signedDistance[n]) - exact) <= 1e-9 * side))
        fail("grid: SignedDistance is the distance to the surface", s.signedDistance[n], exact);
    }
  }
  const double closest = smallestPairDistance(s.positions, 2 * o.radius, [&](std::size_t i, std::size_t j) {
    return (s.positions[i] - s.positions[j]).norm();
  });
  if (!(closest >= 2 * o.radius * (1 - 1e-9)))
    fail("grid: particles at least 2r apart", closest, 2 * o.radius);
  return s.positions.size();
}

std::size_t fuzzBlueNoise(Reader& in, const TriangleMesh& mesh) {
  std::unique_ptr<Field> f = closedField(in, mesh, in.number(1e-2, 0.2));
  if (!f)
    return kNotRun;
  VolumeBlueNoiseOptions o;
  const double side = f->field.meshBounds().sizes().maxCoeff();
  o.radius = in.number(0.05, 0.3) * side;
  o.density = in.number(1, 10);
  o.trials = in.integer(1, 10);
  o.seed = in.seed();
  o.surfaceClearance = in.flag() ? 0.0 : in.number(0, 2);
  o.invert = in.byte() >= 208;
  o.boxPadding = in.number(0, 3);
  o.maximal = in.flag();
  o.relax = in.byte() >= 224;
  o.relaxIterations = in.integer(1, 3);
  o.maximumParticles = 8000;
  o.threads = in.integer(1, 2);
  o.memoryLimit = kMemoryLimit;
  o.toPrepared = f->prepared.toPrepared;
  o.outputFrame = OutputFrame::Prepared;
  const VolumeBlueNoiseSamples s = sampleVolumeBlueNoise(f->field, o);
  checkVolume(o.relax ? "blue noise, relaxed" : "blue noise", *f, s.positions, o.radius, o.surfaceClearance, o.invert);
  if (!o.relax) {
    const double closest = smallestPairDistance(s.positions, 2 * o.radius, [&](std::size_t i, std::size_t j) {
      return (s.positions[i] - s.positions[j]).norm();
    });
    if (!(closest >= 2 * o.radius * (1 - 1e-9)))
      fail("blue noise: particles at least 2r apart", closest, 2 * o.radius);
  }
  return s.positions.size();
}

std::size_t fuzzField(Reader& in, const TriangleMesh& mesh) {
  const TriangleMesh cleaned = cleanMesh(mesh);
  const PreparedMesh prepared = prepareMesh(cleaned, decodePreparation(in));
  SdfOptions s;
  const int tolerance = in.integer(0, 3);
  s.tolerance = tolerance == 0 ? 0.0 : std::pow(10.0, -tolerance);
  s.maximumDepth = in.integer(1, 4);
  s.maximumDegree = in.integer(1, 4);
  s.initialDegree = in.integer(1, s.maximumDegree);
  s.continuity = in.flag();
  s.sign = static_cast<SignChoice>(in.integer(0, 2));
  s.threads = in.integer(1, 2);
  s.memoryLimit = kMemoryLimit;
  const SignedDistanceField field(prepared.mesh, s);
  const Box3 domain = field.domain();
  const double diagonal = domain.diagonal().norm();
  for (int q = 0; q < 24; ++q) {
    // Points in the padded box and a little beyond it.
    const Vec3 t(in.number(-0.1, 1.1), in.number(-0.1, 1.1), in.number(-0.1, 1.1));
    const Vec3 p = domain.min() + t.cwiseProduct(domain.sizes());
    const double exact = field.exactSignedDistance(p), distance = distanceToMesh(prepared.mesh, p);
    if (!(std::abs(std::abs(exact) - distance) <= 1e-9 * diagonal))
      fail("field: |exactSignedDistance| is the distance to the surface", exact, distance);
    if (distance > 1e-9 * diagonal && (exact < 0) != field.exactInside(p))
      fail("field: exactSignedDistance's sign is exactInside()", exact, field.exactInside(p));
    double bound = 0.0;
    const double value = field.valueAndBound(p, bound);
    if (!std::isfinite(value) || !(bound >= 0))
      fail("field: finite value, non-negative bound", value, bound);
  }
  return 24;
}

// Per sampler: inputs, outputs checked, particles checked, refusals (for
// LEAVEN_FUZZ_STATS=1, printed at exit).
struct Counts {
  std::size_t inputs = 0, checked = 0, particles = 0, refused = 0;
};
Counts counts[4];
const char* const kSamplerNames[4] = {"surface", "grid", "blue noise", "field"};

void printCounts() {
  for (int s = 0; s < 4; ++s)
    std::fprintf(stderr, "LeavenFuzz: %-10s %zu inputs, %zu outputs checked (%zu particles or queries), %zu refused\n",
                 kSamplerNames[s], counts[s].inputs, counts[s].checked, counts[s].particles, counts[s].refused);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool stats = [] {
    const char* env = std::getenv("LEAVEN_FUZZ_STATS");
    if (env && *env == '1')
      std::atexit(printCounts);
    return true;
  }();
  (void)stats;
  Reader in(data, size);
  const int sampler = in.integer(0, 3);
  ++counts[sampler].inputs;
  try {
    const TriangleMesh mesh = decodeMesh(in);
    std::size_t checked = 0;
    switch (sampler) {
    case 0:
      checked = fuzzSurface(in, mesh);
      break;
    case 1:
      checked = fuzzGrid(in, mesh);
      break;
    case 2:
      checked = fuzzBlueNoise(in, mesh);
      break;
    default:
      checked = fuzzField(in, mesh);
      break;
    }
    if (checked != kNotRun) {
      ++counts[sampler].checked;
      counts[sampler].particles += checked;
    }
  } catch (const leaven::Error&) {
    // Refused input or a limit: an answer, not a failure.
    ++counts[sampler].refused;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "LeavenFuzz: unexpected exception: %s\n", e.what());
    std::abort();
  }
  return 0;
}

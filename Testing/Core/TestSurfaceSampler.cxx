// Surface Poisson-disk sampling: spacing, on-surface, determinism, coverage, errors.
#include "TestUtilities.h"
#include "distance/MeshDistance.h"
#include "mesh/MeshIO.h"
#include "mesh/Shapes.h"
#include "sampling/SurfaceSampler.h"
#include "support/Errors.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace leaven;
using namespace leaven::testing;

namespace {

SurfaceOptions unprepared(double d) {
  SurfaceOptions o;
  o.minimumDistance = d;
  o.preparation.normalize = false;
  return o;
}

/// Smallest geodesic-approximation distance over all pairs closer than d in space.
double minimumGeodesic(const SurfaceSamples& s, double d) {
  const PointGrid grid(s.positions, d);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s.positions.size(); ++i)
    for (std::size_t j = 0; j < s.positions.size(); ++j) {
      if (i == j || (s.positions[i] - s.positions[j]).norm() >= d)
        continue;
      best = std::min(best, geodesicDistance(s.positions[i], s.normals[i], s.positions[j], s.normals[j]));
    }
  return best;
}

} // namespace

TEST(SurfaceSampler, SphereSpacingOnSurfaceAndMaximal) {
  const TriangleMesh sphere = shapes::sphere(1.0, 5);
  const double d = 0.05;
  const SurfaceSamples s = sampleSurface(sphere, unprepared(d));
  ASSERT_GT(s.positions.size(), 1000u);
  EXPECT_GE(minimumDistanceRatio(s.positions, d), 1.0);

  const MeshDistance dist(sphere);
  for (const Vec3& p : s.positions)
    ASSERT_LT(dist.distance(p), 1e-9 * 2.0);

  // A maximal sampling leaves no point of the surface farther than d (up to the fill's leaf size).
  EXPECT_LE(coverage(s.positions, surfaceProbes(sphere, 200000, 3), d), 1.0 + 1.0 / 64);
  EXPECT_GT(s.stats.afterFill, s.stats.afterTrials);
  EXPECT_EQ(s.positions.size(), s.stats.afterFill);
  EXPECT_EQ(s.normals.size(), s.positions.size());
  EXPECT_EQ(s.triangles.size(), s.positions.size());
  for (std::size_t i = 0; i < s.positions.size(); ++i)
    ASSERT_NEAR(s.normals[i].dot(s.positions[i].normalized()), 1.0, 0.01);
}

TEST(SurfaceSampler, TrialsAloneLeaveHoles) {
  const TriangleMesh sphere = shapes::sphere(1.0, 5);
  SurfaceOptions o = unprepared(0.05);
  o.fillGaps = false;
  const SurfaceSamples s = sampleSurface(sphere, o);
  EXPECT_GE(minimumDistanceRatio(s.positions, 0.05), 1.0);
  EXPECT_EQ(s.stats.afterFill, s.stats.afterTrials);
  EXPECT_GT(coverage(s.positions, surfaceProbes(sphere, 200000, 3), 0.05), 1.05);
}

TEST(SurfaceSampler, SameSeedSameOutputOnAnyThreadCount) {
  const TriangleMesh torus = shapes::torus(1.0, 0.3, 96, 48);
  SurfaceOptions o = unprepared(0.04);
  o.threads = 1;
  const SurfaceSamples one = sampleSurface(torus, o);
  o.threads = 2;
  const SurfaceSamples two = sampleSurface(torus, o);
  EXPECT_EQ(one.positions, two.positions);
  EXPECT_EQ(one.triangles, two.triangles);
  o.seed = 1;
  const SurfaceSamples other = sampleSurface(torus, o);
  EXPECT_NE(one.positions, other.positions);
}

TEST(SurfaceSampler, GeodesicNormKeepsGeodesicSpacingOnAThinPlate) {
  // A thin plate: its two faces are 0.04 apart, closer than d but farther than a
  // cell side (d / sqrt(3)), so each face has cells of its own.
  const TriangleMesh plate = shapes::box({0, 0, 0}, {1, 1, 0.04}, 8);
  const double d = 0.05;
  SurfaceOptions o = unprepared(d);
  const SurfaceSamples euclid = sampleSurface(plate, o);
  EXPECT_GE(minimumDistanceRatio(euclid.positions, d), 1.0);
  o.norm = DistanceNorm::Geodesic;
  const SurfaceSamples geo = sampleSurface(plate, o);
  EXPECT_GE(minimumGeodesic(geo, d), d);
  // Across the plate the geodesic approximation is longer than the straight
  // line, so the two faces conflict less and get more samples.
  EXPECT_GT(geo.positions.size(), euclid.positions.size());
  const MeshDistance dist(plate);
  for (const Vec3& p : geo.positions)
    ASSERT_LT(dist.distance(p), 1e-9);
}

TEST(SurfaceSampler, DefaultsAreInInputUnitsWithAnAutomaticSpacing) {
  // A sphere of diameter 20 far from the origin: the default output overlays
  // it, and the automatic d is 0.02 of its longest side.
  const TriangleMesh sphere = shapes::sphere(10.0, 3, Vec3(500, 0, 0));
  const SurfaceSamples s = sampleSurface(sphere, SurfaceOptions{});
  EXPECT_DOUBLE_EQ(s.minimumDistance, 0.02 * sphere.bounds().sizes().maxCoeff());
  EXPECT_DOUBLE_EQ(s.radius, s.minimumDistance);
  const MeshDistance dist(sphere);
  for (const Vec3& p : s.positions)
    ASSERT_LT(dist.distance(p), 1e-9 * 500);
  EXPECT_GE(minimumDistanceRatio(s.positions, s.radius), 1.0 - 1e-12);
  // The same count as the normalised run at d = 0.02 (same shape, scaled).
  SurfaceOptions normalised;
  normalised.preparation.normalize = true;
  normalised.minimumDistance = 0.02;
  const SurfaceSamples n = sampleSurface(sphere, normalised);
  const double ratio = static_cast<double>(s.positions.size()) / static_cast<double>(n.positions.size());
  EXPECT_NEAR(ratio, 1.0, 0.03);
}

TEST(SurfaceSampler, SharpCubeAndInputUnits) {
  const TriangleMesh cube = shapes::box({100, 200, 300}, {102, 202, 302}, 2);
  SurfaceOptions o;
  o.preparation.normalize = true; // the cube becomes [-0.5, 0.5]^3
  o.minimumDistance = 0.05;
  o.outputFrame = OutputFrame::InputUnits;
  const SurfaceSamples s = sampleSurface(cube, o);
  EXPECT_DOUBLE_EQ(s.radius, 0.1);
  EXPECT_GE(minimumDistanceRatio(s.positions, s.radius), 1.0 - 1e-12);
  const MeshDistance dist(cube);
  for (const Vec3& p : s.positions)
    ASSERT_LT(dist.distance(p), 1e-9 * 2);
  EXPECT_LE(coverage(s.positions, surfaceProbes(cube, 100000, 5), s.radius), 1.0 + 1.0 / 64);
}

TEST(SurfaceSampler, RejectsBadInput) {
  const TriangleMesh sphere = shapes::sphere(1.0, 1);
  SurfaceOptions o;
  o.minimumDistance = -0.1;
  EXPECT_THROW(sampleSurface(sphere, o), InvalidInput);
  o.minimumDistance = std::nan("");
  EXPECT_THROW(sampleSurface(sphere, o), InvalidInput);
  o = SurfaceOptions{};
  o.trials = 0;
  EXPECT_THROW(sampleSurface(sphere, o), InvalidInput);
  o = SurfaceOptions{};
  o.density = -1;
  EXPECT_THROW(sampleSurface(sphere, o), InvalidInput);
  EXPECT_THROW(sampleSurface(TriangleMesh{}, SurfaceOptions{}), InvalidInput);
  o = SurfaceOptions{};
  o.minimumDistance = 1e-9; // would need ~10^19 candidates
  EXPECT_THROW(sampleSurface(sphere, o), InvalidInput);
}

TEST(SurfaceSampler, AbortsWhenAsked) {
  const TriangleMesh sphere = shapes::sphere(1.0, 3);
  int calls = 0;
  const Progress stop([&](double) { return ++calls < 2; });
  EXPECT_THROW(sampleSurface(sphere, SurfaceOptions{}, stop), Aborted);
  double last = -1;
  bool increasing = true;
  const Progress watch([&](double f) {
    increasing = increasing && f >= last;
    last = f;
    return true;
  });
  sampleSurface(sphere, SurfaceOptions{}, watch);
  EXPECT_TRUE(increasing);
  EXPECT_DOUBLE_EQ(last, 1.0);
}

TEST(SurfaceSampler, RealMeshBunny) {
  const std::string path = sharedMesh("bunny.obj");
  if (path.empty())
    GTEST_SKIP() << "shared meshes not present";
  const TriangleMesh bunny = readMesh(path);
  SurfaceOptions o; // the paper's Table 1 setting
  o.preparation = normalisedPreparation(2.0);
  o.minimumDistance = 0.02;
  o.outputFrame = OutputFrame::Prepared;
  const SurfaceSamples s = sampleSurface(bunny, o);
  EXPECT_GE(minimumDistanceRatio(s.positions, o.minimumDistance), 1.0);
  const PreparedMesh p = prepareMesh(bunny, o.preparation);
  EXPECT_LE(coverage(s.positions, surfaceProbes(p.mesh, 100000, 1), o.minimumDistance), 1.0 + 1.0 / 64);
}

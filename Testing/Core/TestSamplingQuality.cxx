// measureSamplingQuality() on cases with known answers: a simple cubic block
// (spacing ratio 1, the lattice's density, largest gap = the cell centre's
// distance), a hole cut into a packing, surface samples of a sphere, exact
// signed distances of a cube, inverted sets, determinism and errors.
#include "mesh/Shapes.h"
#include "quality/SamplingQuality.h"
#include "sampling/SurfaceSampler.h"
#include "sampling/VolumeBlueNoiseSampler.h"
#include "sampling/VolumeGridSampler.h"
#include "sdf/SignedDistanceField.h"
#include "support/Errors.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace leaven;

namespace {

constexpr double kPi = 3.14159265358979323846;

const SignedDistanceField& cubeField() {
  static const SignedDistanceField field(shapes::box(Vec3::Zero(), Vec3::Ones()), SdfOptions{});
  return field;
}

/// A simple cubic block of spacing s = 2r filling the unit cube with clearance r.
std::vector<Vec3> cubeLattice(int n) {
  const double s = 1.0 / n;
  std::vector<Vec3> x;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        x.push_back(s * Vec3(i + 0.5, j + 0.5, k + 0.5));
  return x;
}

double boxSignedDistance(const Vec3& p) { // unit cube, inside negative
  const Vec3 q = (p - Vec3::Constant(0.5)).cwiseAbs() - Vec3::Constant(0.5);
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

} // namespace

TEST(SamplingQuality, LatticeBlockWithoutMesh) {
  const std::vector<Vec3> x = cubeLattice(10);
  SamplingQualityOptions o;
  o.spacing = 0.1;
  const SamplingQualityReport q = measureSamplingQuality(x, o);
  ASSERT_EQ(q.spacingRatio.size(), x.size());
  for (double v : q.spacingRatio)
    ASSERT_NEAR(v, 1.0, 1e-12);
  EXPECT_NEAR(q.minimumSpacingRatio, 1.0, 1e-12);
  EXPECT_TRUE(q.signedDistance.empty());
  EXPECT_EQ(q.probes, 0u);
  EXPECT_TRUE(std::isnan(q.largestGap));
  EXPECT_EQ(q.densityStats.interior, x.size()); // no mesh: every particle
  // An interior particle has the simple cubic lattice's relative density (TestSphDensity).
  const double lattice =
      (1.0 + 1.5 + 3.0 * std::pow(2.0 - std::sqrt(2.0), 3) + 2.0 * std::pow(2.0 - std::sqrt(3.0), 3)) / kPi;
  EXPECT_NEAR(q.density[5 + 10 * 5 + 100 * 5], lattice, 1e-12);
  // Half the spacing: every ratio 2.
  o.spacing = 0.05;
  EXPECT_NEAR(measureSamplingQuality(x, o).minimumSpacingRatio, 2.0, 1e-12);
}

TEST(SamplingQuality, LatticeBlockInItsCube) {
  const std::vector<Vec3> x = cubeLattice(10);
  SamplingQualityOptions o;
  o.spacing = 0.1;
  o.restDensity = 1000.0;
  o.probes = 100000;
  const SamplingQualityReport q = measureSamplingQuality(x, o, &cubeField());
  EXPECT_EQ(q.kind, ParticleSetKind::Volume);
  for (std::size_t i = 0; i < x.size(); ++i) {
    ASSERT_NEAR(q.signedDistance[i], boxSignedDistance(x[i]), 1e-12);
    ASSERT_NEAR(q.clearance[i], std::abs(boxSignedDistance(x[i])) / 0.05, 1e-9);
  }
  EXPECT_EQ(q.fractionInside, 1.0);
  EXPECT_EQ(q.fractionInDomain, 1.0);
  EXPECT_NEAR(q.maximumSurfaceDistance, 0.5 - 0.05, 1e-12);
  // Probes fill [r, 1 - r]^3: the largest gap is a cell's centre, sqrt3 / 2 s
  // from its 8 particles, which 1e5 probes come within 8 % of.
  EXPECT_EQ(q.probes, 100000u);
  EXPECT_LE(q.largestGapRatio, std::sqrt(3.0) / 2 + 1e-12);
  EXPECT_GE(q.largestGapRatio, 0.8);
  // Interior: 2s deep, the 6^3 particles of the inner block; rho = rho_0 times the lattice's ratio.
  EXPECT_EQ(q.densityStats.interior, 216u);
  EXPECT_DOUBLE_EQ(q.interiorDepth, 0.2);
  EXPECT_NEAR(q.densityStats.relativeSpread, 0.0, 1e-6);
  EXPECT_NEAR(q.densityStats.mean,
              1000.0 * (1.0 + 1.5 + 3.0 * std::pow(2.0 - std::sqrt(2.0), 3) + 2.0 * std::pow(2.0 - std::sqrt(3.0), 3)) /
                  kPi,
              1e-9);
}

TEST(SamplingQuality, AHoleIsFoundByTheProbes) {
  VolumeBlueNoiseOptions b;
  b.radius = 0.03;
  const VolumeBlueNoiseSamples s = sampleVolumeBlueNoise(cubeField(), b);
  SamplingQualityOptions o;
  o.spacing = 2 * b.radius;
  const SamplingQualityReport full = measureSamplingQuality(s.positions, o, &cubeField());
  EXPECT_EQ(full.kind, ParticleSetKind::Volume);
  EXPECT_GE(full.minimumSpacingRatio, 1.0);
  EXPECT_LE(full.largestGapRatio, 1.0); // maximal: no gap wider than 2r
  EXPECT_EQ(full.fractionInDomain, 1.0);
  // Remove every particle within 0.15 of the centre: a gap of at least 0.15.
  std::vector<Vec3> holed;
  for (const Vec3& p : s.positions)
    if ((p - Vec3::Constant(0.5)).norm() >= 0.15)
      holed.push_back(p);
  const SamplingQualityReport q = measureSamplingQuality(holed, o, &cubeField());
  EXPECT_GE(q.largestGap, 0.14); // the probes nearest the centre are within 0.01 of it
  EXPECT_LE(q.largestGap, 0.15 + 2 * o.spacing);
}

TEST(SamplingQuality, SurfaceSamplesOfASphere) {
  const TriangleMesh sphere = shapes::sphere(1.0, 4);
  SurfaceOptions so;
  so.minimumDistance = 0.08;
  so.preparation.normalize = false;
  const SurfaceSamples s = sampleSurface(sphere, so);
  const SignedDistanceField field(sphere, SdfOptions{});
  SamplingQualityOptions o;
  o.spacing = so.minimumDistance;
  o.radius = so.minimumDistance;
  const SamplingQualityReport q = measureSamplingQuality(s.positions, o, &field);
  EXPECT_EQ(q.kind, ParticleSetKind::Surface);
  EXPECT_GE(q.minimumSpacingRatio, 1.0);
  EXPECT_LE(q.largestGapRatio, 1.0 + 1.0 / 64); // maximal (the fill's leaf tolerance)
  EXPECT_GT(q.largestGapRatio, 0.6);
  EXPECT_EQ(q.fractionInDomain, 1.0);
  EXPECT_LT(q.maximumSurfaceDistance, 1e-9);
  EXPECT_EQ(q.densityStats.interior, s.positions.size());
  // Forcing Volume on surface samples: the probes inside find the centre empty.
  o.kind = ParticleSetKind::Volume;
  EXPECT_GT(measureSamplingQuality(s.positions, o, &field).largestGap, 0.8);
}

TEST(SamplingQuality, InvertedSetAroundACube) {
  // A simple cubic lattice around the unit cube, in the box grown by 10 r: its
  // points lie on the planes -0.45 + 0.1 k, so every cell of the probes'
  // domain keeps its 8 corners and the largest gap is sqrt3 / 2 s again.
  VolumeGridOptions g;
  g.radius = 0.05;
  g.invert = true;
  g.boxPadding = 10;
  const VolumeGridSamples s = sampleVolumeGrid(cubeField(), g);
  SamplingQualityOptions o;
  o.spacing = 0.1;
  const SamplingQualityReport q = measureSamplingQuality(s.positions, o, &cubeField());
  EXPECT_EQ(q.kind, ParticleSetKind::InvertedVolume);
  EXPECT_EQ(q.fractionInside, 0.0);
  EXPECT_EQ(q.fractionInDomain, 1.0);
  EXPECT_EQ(q.probes, o.probes);
  EXPECT_LE(q.largestGapRatio, std::sqrt(3.0) / 2 + 1e-9);
  EXPECT_GE(q.largestGapRatio, 0.8);
  for (std::size_t i = 0; i < s.positions.size(); ++i) {
    ASSERT_NEAR(q.signedDistance[i], boxSignedDistance(s.positions[i]), 1e-12);
    ASSERT_GE(q.clearance[i], 1.0 - 1e-9);
  }
  // Interior: 0.2 from the cube and from the walls of [-0.5, 1.5]^3.
  std::size_t interior = 0;
  for (const Vec3& p : s.positions)
    interior += boxSignedDistance(p) >= 0.2 && p.minCoeff() >= -0.3 && p.maxCoeff() <= 1.3;
  EXPECT_GT(interior, 100u);
  EXPECT_EQ(q.densityStats.interior, interior);
}

TEST(SamplingQuality, SameResultOnOneAndTwoThreads) {
  VolumeBlueNoiseOptions b;
  b.radius = 0.05;
  const VolumeBlueNoiseSamples s = sampleVolumeBlueNoise(cubeField(), b);
  SamplingQualityOptions o;
  o.spacing = 0.1;
  o.probes = 5000;
  o.threads = 1;
  const SamplingQualityReport a = measureSamplingQuality(s.positions, o, &cubeField());
  o.threads = 2;
  const SamplingQualityReport c = measureSamplingQuality(s.positions, o, &cubeField());
  EXPECT_EQ(a.spacingRatio, c.spacingRatio);
  EXPECT_EQ(a.density, c.density);
  EXPECT_EQ(a.signedDistance, c.signedDistance);
  EXPECT_EQ(a.largestGap, c.largestGap);
}

TEST(SamplingQuality, LoneAndEmptySetsAndErrors) {
  SamplingQualityOptions o;
  o.spacing = 0.1;
  const SamplingQualityReport lone = measureSamplingQuality({Vec3(0.5, 0.5, 0.5)}, o, &cubeField());
  EXPECT_TRUE(std::isnan(lone.spacingRatio[0]));
  EXPECT_TRUE(std::isnan(lone.minimumSpacingRatio));
  const SamplingQualityReport none = measureSamplingQuality({}, o, &cubeField());
  EXPECT_TRUE(none.spacingRatio.empty());
  EXPECT_TRUE(std::isinf(none.largestGap));
  o.spacing = 0.0;
  EXPECT_THROW(measureSamplingQuality({Vec3::Zero()}, o), InvalidInput);
  o.spacing = 0.1;
  o.restDensity = -1.0;
  EXPECT_THROW(measureSamplingQuality({Vec3::Zero()}, o), InvalidInput);
  o.restDensity = 0.0;
  EXPECT_THROW(measureSamplingQuality({Vec3(0, std::nan(""), 0)}, o), InvalidInput);
}

// The blue-noise sampler's density measure and relaxation: the reported
// statistics against an independent brute-force sum, the same interior as the
// Sampling Quality measure, and the guarantees after relaxation (spacing 2r,
// inside with the clearance, maximal, deterministic over thread counts).
#include "TestUtilities.h"
#include "mesh/MeshIO.h"
#include "mesh/MeshPreparation.h"
#include "mesh/Shapes.h"
#include "quality/SamplingQuality.h"
#include "sampling/VolumeBlueNoiseSampler.h"
#include "sdf/SignedDistanceField.h"
#include "sph/SphRelaxation.h"
#include "support/Errors.h"
#include "support/Parallel.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace leaven;
using namespace leaven::testing;

namespace {

const SignedDistanceField& sphereField() {
  static const SignedDistanceField field(shapes::sphere(1.0, 4), SdfOptions{});
  return field;
}

/// The measure as the README states it, summed over all pairs: Monaghan's M4
/// with h = 2r (support 4r), mass (2r)^3 (densities relative to rho_0), over
/// the particles at least 2h = 4r inside the mesh (exact distance).
DensityStatistics bruteForce(const std::vector<Vec3>& x, const SignedDistanceField& field, double r) {
  const double h = 2.0 * r, sigma = 1.0 / (M_PI * h * h * h), mass = h * h * h;
  DensityStatistics s;
  double sum = 0.0, sum2 = 0.0;
  for (const Vec3& p : x) {
    if (!field.exactInside(p) || field.exact().distance(p) < 2.0 * h)
      continue;
    double rho = 0.0;
    for (const Vec3& q : x) {
      const double t = (p - q).norm() / h;
      rho += t < 1.0 ? 1.0 - 1.5 * t * t + 0.75 * t * t * t : t < 2.0 ? 0.25 * std::pow(2.0 - t, 3) : 0.0;
    }
    rho *= mass * sigma;
    ++s.interior;
    sum += rho;
    sum2 += rho * rho;
  }
  s.mean = sum / static_cast<double>(s.interior);
  s.relativeSpread = std::sqrt(sum2 / static_cast<double>(s.interior) - s.mean * s.mean) / s.mean;
  return s;
}

/// Random points where a particle may go.
std::vector<Vec3> domainProbes(const VolumeDomain& domain, std::size_t n) {
  const Box3& box = domain.samplingBox();
  RandomStream rng(11, 7);
  std::vector<Vec3> out;
  while (out.size() < n) {
    const Vec3 p = box.min() + box.sizes().cwiseProduct(Vec3(rng.uniform(), rng.uniform(), rng.uniform()));
    if (domain.contains(p))
      out.push_back(p);
  }
  return out;
}

void expectRelaxedGuarantees(const VolumeBlueNoiseSamples& s, const SignedDistanceField& field,
                             const VolumeBlueNoiseOptions& o) {
  const double r = o.radius;
  EXPECT_GE(minimumDistanceRatio(s.positions, 2 * r), 1.0);
  EXPECT_NEAR(s.stats.minimumDistanceAfterRelax, minimumDistanceRatio(s.positions, 2 * r), 1e-12);
  const VolumeDomain domain(field, makeDomainOptions(o));
  for (const Vec3& p : s.positions)
    ASSERT_TRUE(domain.contains(p)) << p.transpose();
  for (const Vec3& p : s.positions) {
    ASSERT_TRUE(field.exactInside(p)) << p.transpose();
    ASSERT_GE(field.exact().distance(p), o.surfaceClearance * r * (1 - 1e-9)) << p.transpose();
  }
  // Maximal again: no probe farther than 2r from a particle.
  EXPECT_LE(coverage(s.positions, domainProbes(domain, 100000), 2 * r), 1.0);
}

} // namespace

TEST(SphRelaxation, ReportedStatisticsMatchABruteForceSum) {
  const SignedDistanceField& field = sphereField();
  VolumeBlueNoiseOptions o;
  o.radius = 0.08;
  o.computeDensityStatistics = true;
  for (bool relax : {false, true}) {
    o.relax = relax;
    const VolumeBlueNoiseSamples s = sampleVolumeBlueNoise(field, o);
    const DensityStatistics expected = bruteForce(s.positions, field, o.radius);
    SCOPED_TRACE(relax ? "relaxed" : "not relaxed");
    ASSERT_GT(expected.interior, 200u);
    EXPECT_EQ(s.stats.after.interior, expected.interior);
    EXPECT_NEAR(s.stats.after.mean, expected.mean, 1e-9 * expected.mean);
    EXPECT_NEAR(s.stats.after.relativeSpread, expected.relativeSpread, 1e-9);
    // The volume that starts the interior at rest density: m / mean rho.
    const double m = std::pow(2 * o.radius, 3);
    EXPECT_NEAR(s.stats.restVolume, m / expected.mean, 1e-9 * s.stats.restVolume);
    EXPECT_EQ(s.stats.suggestedMass, 0.0); // no rest density given

    // The Sampling Quality measure counts the same particles and finds the same spread.
    SamplingQualityOptions q;
    q.spacing = 2 * o.radius;
    q.probes = 1000;
    const SamplingQualityReport report = measureSamplingQuality(s.positions, q, &field);
    EXPECT_EQ(report.densityStats.interior, expected.interior);
    EXPECT_NEAR(report.densityStats.relativeSpread, expected.relativeSpread, 1e-9);
  }
}

TEST(SphRelaxation, StatisticsOnlyOnRequestAndTheSameParticles) {
  const SignedDistanceField& field = sphereField();
  VolumeBlueNoiseOptions o;
  o.radius = 0.07;
  o.restDensity = 1000.0;
  const VolumeBlueNoiseSamples plain = sampleVolumeBlueNoise(field, o);
  EXPECT_EQ(plain.stats.after.interior, 0u);
  EXPECT_EQ(plain.stats.after.mean, 0.0);
  EXPECT_EQ(plain.stats.suggestedMass, 0.0);
  o.computeDensityStatistics = true;
  const VolumeBlueNoiseSamples measured = sampleVolumeBlueNoise(field, o);
  EXPECT_EQ(measured.positions, plain.positions);
  EXPECT_GT(measured.stats.after.interior, 100u);
  EXPECT_EQ(measured.stats.before.relativeSpread, measured.stats.after.relativeSpread);
  // The suggested mass is rho_0 times the rest volume, and it puts the interior's mean at rho_0
  // (densities scale with the mass: the statistics use rho_0 (2r)^3).
  EXPECT_NEAR(measured.stats.suggestedMass, 1000.0 * measured.stats.restVolume, 1e-12);
  const double statisticsMass = 1000.0 * std::pow(2 * o.radius, 3);
  EXPECT_NEAR(measured.stats.after.mean * measured.stats.suggestedMass / statisticsMass, 1000.0, 1e-9);
}

TEST(SphRelaxation, RelaxedPackingIsEvenSpacedInsideAndMaximal) {
  const SignedDistanceField& field = sphereField();
  VolumeBlueNoiseOptions o;
  o.radius = 0.05;
  o.relax = true;
  const VolumeBlueNoiseSamples s = sampleVolumeBlueNoise(field, o);
  EXPECT_GT(s.stats.before.interior, 1000u);
  EXPECT_LT(s.stats.after.relativeSpread, 0.4 * s.stats.before.relativeSpread);
  EXPECT_EQ(s.stats.relaxIterations, o.relaxIterations);
  EXPECT_EQ(s.positions.size(), s.stats.afterFill + s.stats.refilled);
  expectRelaxedGuarantees(s, field, o);
}

TEST(SphRelaxation, RelaxedWithObstacleAndCentreInsideRule) {
  const SignedDistanceField field(shapes::box(Vec3(-1, -1, -1), Vec3(1, 1, 1)), SdfOptions{});
  VolumeBlueNoiseOptions o;
  o.radius = 0.07;
  o.relax = true;
  o.relaxIterations = 12;
  o.obstacles.push_back(std::make_shared<SignedDistanceField>(shapes::sphere(0.4, 3), SdfOptions{}));
  const VolumeBlueNoiseSamples s = sampleVolumeBlueNoise(field, o);
  expectRelaxedGuarantees(s, field, o);
  for (const Vec3& p : s.positions)
    ASSERT_GE(o.obstacles[0]->exact().distance(p), o.radius * (1 - 1e-9));
  o.obstacles.clear();
  o.surfaceClearance = 0.0; // centres anywhere inside
  expectRelaxedGuarantees(sampleVolumeBlueNoise(field, o), field, o);
}

TEST(SphRelaxation, InvertedRelaxationStaysBetweenMeshAndWalls) {
  const SignedDistanceField field(shapes::sphere(0.5, 3), SdfOptions{});
  VolumeBlueNoiseOptions o;
  o.radius = 0.05;
  o.invert = true;
  o.boxPadding = 10.0;
  o.relax = true;
  o.relaxIterations = 9;
  const VolumeBlueNoiseSamples s = sampleVolumeBlueNoise(field, o);
  const VolumeDomain domain(field, makeDomainOptions(o));
  EXPECT_GT(s.stats.after.interior, 100u);
  EXPECT_LT(s.stats.after.relativeSpread, s.stats.before.relativeSpread);
  for (const Vec3& p : s.positions) {
    ASSERT_TRUE(domain.contains(p));
    ASSERT_FALSE(field.exactInside(p));
    ASSERT_GE(field.exact().distance(p), o.radius * (1 - 1e-9));
  }
  EXPECT_GE(minimumDistanceRatio(s.positions, 2 * o.radius), 1.0);
  EXPECT_LE(coverage(s.positions, domainProbes(domain, 50000), 2 * o.radius), 1.0);
}

TEST(SphRelaxation, SameOutputOnAnyNumberOfThreads) {
  const SignedDistanceField& field = sphereField();
  VolumeBlueNoiseOptions o;
  o.radius = 0.06;
  o.relax = true;
  o.relaxIterations = 9;
  o.seed = 3;
  o.threads = 1;
  const VolumeBlueNoiseSamples one = sampleVolumeBlueNoise(field, o);
  for (int threads : {2, 3}) {
    o.threads = threads;
    const VolumeBlueNoiseSamples more = sampleVolumeBlueNoise(field, o);
    EXPECT_EQ(more.positions, one.positions) << threads << " threads";
    EXPECT_EQ(more.stats.after.relativeSpread, one.stats.after.relativeSpread);
  }
}

TEST(SphRelaxation, MaskedRelaxationMovesOnlyTheMaskedParticles) {
  // The later rounds relax around the particles the fill added: only the
  // masked particles move, with the same guarantees, on any thread count.
  const SignedDistanceField& field = sphereField();
  VolumeBlueNoiseOptions o;
  o.radius = 0.06;
  const std::vector<Vec3> start = sampleVolumeBlueNoise(field, o).positions;
  const VolumeDomain domain(field, makeDomainOptions(o));
  std::vector<char> movable(start.size());
  for (std::size_t i = 0; i < start.size(); ++i)
    movable[i] = start[i].x() > 0.2 && start[i].norm() < 0.6;
  SphRelaxationOptions ro;
  ro.iterations = 6;
  std::vector<Vec3> one = start;
  const SphRelaxationStats stats = withThreads(1, [&] {
    return relaxSphDensity(one, domain, SphMeasure{2 * o.radius, 0.0}, ro, {}, movable);
  });
  EXPECT_GT(stats.moved, 20u);
  for (std::size_t i = 0; i < start.size(); ++i) {
    if (!movable[i]) {
      ASSERT_EQ(one[i], start[i]) << i;
    }
  }
  EXPECT_GE(minimumDistanceRatio(one, 2 * o.radius), 1.0);
  for (const Vec3& p : one)
    ASSERT_TRUE(domain.contains(p)) << p.transpose();
  std::vector<Vec3> two = start;
  withThreads(2, [&] { relaxSphDensity(two, domain, SphMeasure{2 * o.radius, 0.0}, ro, {}, movable); });
  EXPECT_EQ(two, one);
  EXPECT_THROW(relaxSphDensity(two, domain, SphMeasure{2 * o.radius, 0.0}, ro, {}, std::vector<char>(3, 1)),
               InvalidInput);
}

TEST(SphRelaxation, WithoutTheFillRelaxationAddsNoParticle) {
  const SignedDistanceField& field = sphereField();
  VolumeBlueNoiseOptions o;
  o.radius = 0.07;
  o.maximal = false;
  o.relax = true;
  o.relaxIterations = 6;
  const VolumeBlueNoiseSamples s = sampleVolumeBlueNoise(field, o);
  EXPECT_EQ(s.positions.size(), s.stats.afterTrials);
  EXPECT_EQ(s.stats.refilled, 0u);
  EXPECT_LT(s.stats.after.relativeSpread, s.stats.before.relativeSpread);
  EXPECT_GE(minimumDistanceRatio(s.positions, 2 * o.radius), 1.0);
}

TEST(SphRelaxation, InteriorParticlesAreDeeperThanTheDepth) {
  const SignedDistanceField& field = sphereField();
  VolumeDomainOptions d;
  d.radius = 0.05;
  const VolumeDomain domain(field, d);
  std::vector<Vec3> x;
  for (double z = 0.0; z < 0.9; z += 0.01) // in the domain (interiorParticles() presumes it)
    x.emplace_back(0.0, 0.0, z);
  const std::vector<char> interior = interiorParticles(x, domain, 0.2);
  for (std::size_t i = 0; i < x.size(); ++i)
    EXPECT_EQ(interior[i] != 0, field.exactSignedDistance(x[i]) <= -0.2) << x[i].z();
}

TEST(SphRelaxation, SharedMeshesReachTheRestState) {
  // The bunny of the paper's Table 1 (normalised, x2, r = 0.02): a spread of at most 2 % after relaxation.
  const std::string path = sharedMesh("bunny.obj");
  if (path.empty())
    GTEST_SKIP() << "shared meshes not found at " << LEAVEN_SHARED_MESHES;
  const PreparedMesh prepared = prepareMesh(readMesh(path), normalisedPreparation(2.0));
  SdfOptions so;
  so.tolerance = kBlueNoiseFieldTolerance;
  const SignedDistanceField field(prepared.mesh, so);
  VolumeBlueNoiseOptions o;
  o.relax = true;
  const VolumeBlueNoiseSamples s = sampleVolumeBlueNoise(field, o);
  EXPECT_GT(s.stats.before.relativeSpread, 0.05);
  EXPECT_LE(s.stats.after.relativeSpread, 0.02);
  expectRelaxedGuarantees(s, field, o);
}

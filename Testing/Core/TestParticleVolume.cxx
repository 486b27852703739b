// Per-particle volumes and masses (ParticleVolume.h) on cases with known
// answers: a lattice block (exact cell volumes, summing to the block), regular
// and sampled planes (Akinci's volume against the lattice sum and the
// continuum value), a cube filled with blue noise (the volumes sum to the cube,
// with and without an obstacle), frames, masses and errors.
#include "TestUtilities.h"
#include "mesh/Shapes.h"
#include "sampling/SurfaceSampler.h"
#include "sampling/VolumeBlueNoiseSampler.h"
#include "sampling/VolumeGridSampler.h"
#include "sdf/SignedDistanceField.h"
#include "sph/ParticleVolume.h"
#include "sph/SphDensity.h"
#include "support/Errors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

using namespace leaven;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::shared_ptr<SignedDistanceField> fieldOf(const TriangleMesh& mesh) {
  SdfOptions o;
  o.tolerance = 1e-2;
  return std::make_shared<SignedDistanceField>(mesh, o);
}

/// A square [0, side]^2 in the plane z = 0, two triangles.
TriangleMesh square(double side) {
  TriangleMesh m;
  m.vertices = {Vec3(0, 0, 0), Vec3(side, 0, 0), Vec3(side, side, 0), Vec3(0, side, 0)};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

/// 1 / sum_k W, summed over every sample (brute force, no bins).
double bruteAkinci(const std::vector<Vec3>& x, std::size_t b, double d) {
  const CubicSplineKernel w(d);
  double sum = 0.0;
  for (const Vec3& y : x)
    sum += w.value((x[b] - y).norm());
  return 1.0 / sum;
}

bool awayFromEdges(const Vec3& p, double side, double margin) {
  return p.x() >= margin && p.y() >= margin && p.x() <= side - margin && p.y() <= side - margin;
}

} // namespace

// ------------------------------------------------------------------ lattice

TEST(ParticleVolume, LatticeBlockVolumesAreExactAndSumToTheBlock) {
  // 10 x 6 x 4 simple cubic cells of side 2r fill the box exactly (clearance r).
  const double r = 0.025;
  const Vec3 lo(0.2, -0.3, 1.0);
  const auto field = fieldOf(shapes::box(lo, lo + 2 * r * Vec3(10, 6, 4)));
  VolumeGridOptions o;
  o.radius = r;
  const VolumeGridSamples s = sampleVolumeGrid(*field, o);
  ASSERT_EQ(s.positions.size(), 240u);
  const ParticleVolumes v = latticeVolumes(s.positions.size(), s.lattice.volumePerPoint(), o.toPrepared, o.outputFrame);
  EXPECT_EQ(v.method, "Lattice");
  ASSERT_EQ(v.volume.size(), 240u);
  for (double x : v.volume)
    ASSERT_NEAR(x, 8 * r * r * r, 1e-18);
  EXPECT_NEAR(v.sum, (2 * r * 10) * (2 * r * 6) * (2 * r * 4), 1e-15);
  EXPECT_NEAR(v.sum, s.stats.volume, 1e-12);
  EXPECT_TRUE(latticeVolumes(0, 1.0, o.toPrepared, o.outputFrame).volume.empty());
}

TEST(ParticleVolume, LatticeVolumesPerLattice) {
  const double r = 0.03;
  const double expected[] = {8 * r * r * r, 32 * r * r * r / (3 * std::sqrt(3.0)), 4 * std::sqrt(2.0) * r * r * r,
                             4 * std::sqrt(2.0) * r * r * r};
  const Lattice lattices[] = {Lattice::SimpleCubic, Lattice::BodyCenteredCubic, Lattice::FaceCenteredCubic,
                              Lattice::HexagonalClosePacked};
  for (int l = 0; l < 4; ++l) {
    const ParticleVolumes v =
        latticeVolumes(5, latticeGeometry(lattices[l], r).volumePerPoint(), {}, OutputFrame::Prepared);
    EXPECT_NEAR(v.volume[3], expected[l], 1e-15) << latticeName(lattices[l]);
  }
}

TEST(ParticleVolume, InputUnitsDivideByTheMapsJacobian) {
  AxisAlignedMap map;
  map.scale = Vec3(2.0, 4.0, 0.5); // prepared = scale * input + t
  map.translation = Vec3(1, 2, 3);
  const ParticleVolumes v = latticeVolumes(3, 1.0, map, OutputFrame::InputUnits);
  EXPECT_DOUBLE_EQ(v.volume[0], 0.25);
  // Akinci volumes of particles given in input units equal the prepared ones over the Jacobian.
  std::vector<Vec3> prepared;
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i)
      prepared.push_back(Vec3(0.1 * i, 0.1 * j, 0.0));
  std::vector<Vec3> input;
  for (const Vec3& p : prepared)
    input.push_back(map.invert(p));
  const ParticleVolumes a = boundaryVolumes(prepared, 0.1, map, OutputFrame::Prepared);
  const ParticleVolumes b = boundaryVolumes(input, 0.1, map, OutputFrame::InputUnits);
  for (std::size_t i = 0; i < prepared.size(); ++i)
    ASSERT_NEAR(b.volume[i], a.volume[i] / 4.0, 1e-12 * a.volume[i]);
}

// ------------------------------------------------------------------ surface

TEST(ParticleVolume, AkinciVolumeOfRegularPlaneLatticesIsTheAnalyticSum) {
  // h = d, support 2d: a square lattice's neighbours within 2d are 4 at d and
  // 4 at sqrt2 d; a hexagonal one's 6 at d and 6 at sqrt3 d (those at 2d
  // have W = 0). V = 1 / sum W = pi d^3 / (1 + n1 / 4 + n2 (2 - q2)^3 / 4).
  const double d = 0.05;
  std::vector<Vec3> squareLattice, hexLattice;
  for (int j = -10; j <= 10; ++j)
    for (int i = -10; i <= 10; ++i) {
      squareLattice.push_back(d * Vec3(i, j, 0));
      hexLattice.push_back(d * Vec3(i + 0.5 * (j & 1), j * std::sqrt(3.0) / 2, 0));
    }
  const double vSquare = kPi * d * d * d / (1 + 1 + std::pow(2 - std::sqrt(2.0), 3));
  const double vHex = kPi * d * d * d / (1 + 1.5 + 1.5 * std::pow(2 - std::sqrt(3.0), 3));
  const ParticleVolumes sq = boundaryVolumes(squareLattice, d, {}, OutputFrame::Prepared);
  const ParticleVolumes hx = boundaryVolumes(hexLattice, d, {}, OutputFrame::Prepared);
  EXPECT_EQ(sq.method, "AkinciBoundary");
  EXPECT_EQ(sq.kernel, "CubicSplineM4");
  EXPECT_DOUBLE_EQ(sq.support, 2 * d);
  for (std::size_t n = 0; n < squareLattice.size(); ++n) {
    if (squareLattice[n].cwiseAbs().maxCoeff() <= 8 * d + 1e-12) {
      ASSERT_NEAR(sq.volume[n], vSquare, 1e-12 * vSquare);
    }
    if (std::abs(hexLattice[n].x()) <= 8 * d && std::abs(hexLattice[n].y()) <= 7 * d) {
      ASSERT_NEAR(hx.volume[n], vHex, 1e-12 * vHex);
    }
  }
  // The continuum value V = a d / 0.7 (a = area per particle; 0.7 = 2 pi int_0^2 W q dq
  // in units of 1 / (pi h^2), for h = d) matches both within 0.5 % (0.1 % and 0.4 %).
  EXPECT_NEAR(vSquare, d * d * d / 0.7, 2e-3 * vSquare);
  EXPECT_NEAR(vHex, std::sqrt(3.0) / 2 * d * d * d / 0.7, 5e-3 * vHex);
  // A corner particle misses three quarters of its neighbours: a larger volume.
  EXPECT_GT(sq.volume[0], 1.3 * vSquare);
}

TEST(ParticleVolume, AkinciVolumeOfASampledPlane) {
  const double side = 2.0, d = 0.05;
  SurfaceOptions o;
  o.minimumDistance = d;
  o.preparation.normalize = false;
  const SurfaceSamples s = sampleSurface(square(side), o);
  ASSERT_GT(s.positions.size(), 1000u);
  const ParticleVolumes v = boundaryVolumes(s.positions, d, s.toPrepared, o.outputFrame);
  ASSERT_EQ(v.volume.size(), s.positions.size());
  double sum = 0.0;
  std::size_t interior = 0, sampled = 0;
  for (std::size_t b = 0; b < s.positions.size(); ++b) {
    if (!awayFromEdges(s.positions[b], side, 2 * d))
      continue;
    ++interior;
    sum += v.volume[b];
    if (b % 5 == 0) {
      ASSERT_NEAR(v.volume[b], bruteAkinci(s.positions, b, d), 1e-12 * v.volume[b]);
      ++sampled;
    }
  }
  ASSERT_GT(sampled, 100u);
  // Known answer: the continuum value area-per-sample * d / 0.7, exact within
  // 0.2 % for lattices; a Poisson-disk set has no neighbour closer than d,
  // which the continuum ignores: within 5 % (measured 1.8 %).
  const double perSample = side * side / static_cast<double>(s.positions.size());
  EXPECT_NEAR(sum / interior, perSample * d / 0.7, 0.05 * perSample * d / 0.7);
}

// --------------------------------------------------------------- blue noise

TEST(ParticleVolume, BlueNoiseVolumesOfACubeSumToTheCube) {
  const auto field = fieldOf(shapes::box(Vec3::Zero(), Vec3::Ones()));
  VolumeBlueNoiseOptions o;
  o.radius = 0.035;
  const VolumeBlueNoiseSamples s = sampleVolumeBlueNoise(*field, o);
  ASSERT_GT(s.positions.size(), 1000u);
  EXPECT_NEAR(s.stats.volume, 1.0, 1e-12); // the exact domain volume
  const ParticleVolumes v = blueNoiseVolumes(s.positions, *field, makeDomainOptions(o), o.toPrepared, o.outputFrame);
  EXPECT_EQ(v.method, "SphNumberDensity");
  EXPECT_DOUBLE_EQ(v.smoothingLength, 2 * o.radius);
  EXPECT_DOUBLE_EQ(v.support, 4 * o.radius);
  EXPECT_NEAR(v.sum, 1.0, 1e-12);
  EXPECT_NEAR(v.target, 1.0, 1e-12);
  // The first layer: the particles less than 2r deeper than the clearance r, and only those.
  const CubicSplineKernel w(2 * o.radius);
  std::size_t layer = 0;
  double innerRaw = 0.0;
  for (std::size_t i = 0; i < s.positions.size(); ++i) {
    const Vec3& p = s.positions[i];
    const double depth = std::min(p.minCoeff(), 1.0 - p.maxCoeff());
    double sum = 0.0;
    for (const Vec3& q : s.positions)
      sum += w.value((p - q).norm());
    if (depth < 3 * o.radius * (1 - 1e-12)) {
      ++layer;
      ASSERT_NEAR(v.volume[i], v.scale / sum, 1e-12 * v.volume[i]);
    } else {
      ASSERT_NEAR(v.volume[i], 1.0 / sum, 1e-12 * v.volume[i]); // the interior keeps 1 / sum W
    }
    if (p.minCoeff() >= 0.25 && p.maxCoeff() < 0.75)
      innerRaw += v.volume[i];
  }
  EXPECT_EQ(v.boundaryParticles, layer);
  // The first layer stands for itself and the clearance layer r thick in front of it.
  EXPECT_GT(v.scale, 1.05);
  EXPECT_LT(v.scale, 1.6);
  EXPECT_NEAR(v.rawSum, 1.0, 0.1);
  // Local: the interior particles of the inner cube [0.25, 0.75]^3 carry its
  // volume (0.125) within 3 % (a few hundred particles, cut by its faces;
  // measured 1.4 % short).
  EXPECT_NEAR(innerRaw, 0.125, 0.03 * 0.125);
  // Masses.
  const std::vector<double> m = particleMasses(v.volume, 1000.0);
  for (std::size_t i = 0; i < m.size(); ++i)
    ASSERT_DOUBLE_EQ(m[i], 1000.0 * v.volume[i]);
  EXPECT_THROW(particleMasses(v.volume, 0.0), InvalidInput);
  // Same volumes on one thread.
  EXPECT_EQ(blueNoiseVolumes(s.positions, *field, makeDomainOptions(o), o.toPrepared, o.outputFrame, 1).volume,
            v.volume);
}

TEST(ParticleVolume, BlueNoiseVolumesLeaveOutTheObstacles) {
  const auto field = fieldOf(shapes::box(Vec3::Zero(), Vec3::Ones()));
  const TriangleMesh ball = shapes::sphere(0.25, 3, Vec3::Constant(0.5));
  VolumeBlueNoiseOptions o;
  o.radius = 0.04;
  o.obstacles = {fieldOf(ball)};
  const VolumeBlueNoiseSamples s = sampleVolumeBlueNoise(*field, o);
  const ParticleVolumes v = blueNoiseVolumes(s.positions, *field, makeDomainOptions(o), o.toPrepared, o.outputFrame);
  const double ballVolume = ball.enclosedVolume();
  EXPECT_NEAR(ballVolume, 4.0 / 3.0 * kPi * std::pow(0.25, 3), 0.02 * ballVolume); // the icosphere is inscribed
  EXPECT_NEAR(v.sum, 1.0 - ballVolume, 1e-12);
  EXPECT_GT(v.scale, 1.05);
  // The particles next to the ball are in the first layer too (scaled), those
  // clear of the ball and of the cube's faces are not. (The icosphere lies
  // within 0.004 inside the sphere.) Their 1 / sum W: Akinci's sum with h = 2r.
  const std::vector<double> raw = boundaryVolumes(s.positions, 2 * o.radius, o.toPrepared, o.outputFrame).volume;
  std::size_t nearBall = 0, clear = 0;
  for (std::size_t i = 0; i < s.positions.size(); ++i) {
    const Vec3& p = s.positions[i];
    const double toBall = (p - Vec3::Constant(0.5)).norm() - 0.25;
    const double toFaces = std::min(p.minCoeff(), 1.0 - p.maxCoeff());
    if (toBall < 0.1) {
      ++nearBall;
      ASSERT_NEAR(v.volume[i], v.scale * raw[i], 1e-12 * v.volume[i]);
    } else if (toBall > 0.13 && toFaces > 0.13) {
      ++clear;
      ASSERT_NEAR(v.volume[i], raw[i], 1e-12 * v.volume[i]);
    }
  }
  EXPECT_GT(nearBall, 50u);
  EXPECT_GT(clear, 50u);
  // Invert: between the cube and its padded box, which has walls.
  VolumeBlueNoiseOptions inv;
  inv.radius = 0.05;
  inv.invert = true;
  inv.boxPadding = 6;
  const VolumeBlueNoiseSamples si = sampleVolumeBlueNoise(*field, inv);
  const ParticleVolumes vi =
      blueNoiseVolumes(si.positions, *field, makeDomainOptions(inv), inv.toPrepared, inv.outputFrame);
  EXPECT_NEAR(vi.target, std::pow(1.0 + 2 * 6 * 0.05, 3) - 1.0, 1e-9);
  EXPECT_NEAR(vi.sum, vi.target, 1e-12 * vi.target);
  EXPECT_GT(vi.scale, 1.05);
  // Errors and empty sets.
  EXPECT_TRUE(blueNoiseVolumes({}, *field, makeDomainOptions(o), o.toPrepared, o.outputFrame).volume.empty());
  VolumeDomainOptions bad = makeDomainOptions(o);
  bad.radius = 0.0;
  EXPECT_THROW(blueNoiseVolumes(s.positions, *field, bad, o.toPrepared, o.outputFrame), InvalidInput);
  EXPECT_THROW(boundaryVolumes(s.positions, -1.0, o.toPrepared, o.outputFrame), InvalidInput);
}

TEST(ParticleVolume, EnclosedVolumeOfABox) {
  EXPECT_NEAR(shapes::box(Vec3(-1, 0, 2), Vec3(2, 0.5, 2.25), 3).enclosedVolume(), 3 * 0.5 * 0.25, 1e-14);
}

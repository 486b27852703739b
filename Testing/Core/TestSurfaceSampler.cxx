// Surface Poisson-disk sampling: spacing, on-surface, determinism, coverage, errors.
#include "LocalPieces.h"
#include "TestUtilities.h"
#include "distance/MeshDistance.h"
#include "mesh/MeshIO.h"
#include "mesh/Shapes.h"
#include "sampling/SurfaceSampler.h"
#include "support/Errors.h"
#include "support/PieceExchange.h"

#include <gtest/gtest.h>

#include <algorithm>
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

/// The pieces' samples concatenated in piece order (the pieces as threads).
struct PieceRun {
  SurfaceSamples all;
  std::vector<SurfaceSamples> pieces;
};
PieceRun sampleInPieces(const TriangleMesh& mesh, SurfaceOptions o, int pieces, bool exchange = true) {
  LocalPieces local(pieces);
  PieceRun run;
  run.pieces.resize(static_cast<std::size_t>(pieces));
  o.pieces = pieces;
  local.run([&](int p) {
    SurfaceOptions mine = o;
    mine.piece = p;
    mine.exchange = exchange ? local.exchange(p) : nullptr;
    run.pieces[static_cast<std::size_t>(p)] = sampleSurface(mesh, mine);
  });
  for (const SurfaceSamples& s : run.pieces) {
    run.all.positions.insert(run.all.positions.end(), s.positions.begin(), s.positions.end());
    run.all.normals.insert(run.all.normals.end(), s.normals.begin(), s.normals.end());
    run.all.triangles.insert(run.all.triangles.end(), s.triangles.begin(), s.triangles.end());
  }
  return run;
}

void expectSameSamples(const SurfaceSamples& one, const SurfaceSamples& pieces, const std::string& what) {
  EXPECT_EQ(one.positions.size(), pieces.positions.size()) << what;
  EXPECT_TRUE(one.positions == pieces.positions) << what;
  EXPECT_TRUE(one.triangles == pieces.triangles) << what;
  EXPECT_TRUE(one.normals == pieces.normals) << what;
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

// Distributed sampling (pieces as threads, the exchange in memory): the pieces'
// samples in piece order are the one-piece run's, bit for bit, whatever the
// number of pieces and threads, for both norms, with and without the fill,
// on fine meshes and on one of a few large triangles (which span every slab).
TEST(SurfaceSamplerPieces, UnionIsTheOnePieceRun) {
  struct Case {
    const char* name;
    TriangleMesh mesh;
    double d;
    DistanceNorm norm;
    bool fill;
  };
  const std::vector<Case> cases = {
      {"torus", shapes::torus(1.0, 0.3, 96, 48), 0.04, DistanceNorm::Euclidean, true},
      {"torus geodesic", shapes::torus(1.0, 0.3, 96, 48), 0.04, DistanceNorm::Geodesic, true},
      {"cube of 12 triangles", shapes::box({0, 0, 0}, {1, 1, 1}, 1), 0.03, DistanceNorm::Euclidean, true},
      {"plate geodesic", shapes::box({0, 0, 0}, {1, 1, 0.04}, 8), 0.05, DistanceNorm::Geodesic, true},
      {"sphere, trials only", shapes::sphere(1.0, 5), 0.05, DistanceNorm::Euclidean, false},
  };
  for (const Case& c : cases) {
    SurfaceOptions o = unprepared(c.d);
    o.norm = c.norm;
    o.fillGaps = c.fill;
    o.seed = 7;
    o.threads = 2;
    const SurfaceSamples one = sampleSurface(c.mesh, o);
    for (const int pieces : {2, 3, 5}) {
      o.threads = pieces == 3 ? 1 : 2;
      const PieceRun run = sampleInPieces(c.mesh, o, pieces);
      expectSameSamples(one, run.all, std::string(c.name) + ", " + std::to_string(pieces) + " pieces");
      std::int64_t layer = 0;
      for (const SurfaceSamples& s : run.pieces) {
        EXPECT_EQ(s.firstLayer, layer) << c.name;
        layer += s.layers;
        EXPECT_GT(s.stats.exchangeSteps, 27u * static_cast<std::size_t>(o.trials)) << c.name;
        EXPECT_EQ(s.stats.fillRounds, one.stats.fillRounds) << c.name;
      }
    }
  }
}

// Without an exchange each piece samples everything and keeps its slab: the same output.
TEST(SurfaceSamplerPieces, WithoutAnExchangeEachPieceKeepsItsSlab) {
  const TriangleMesh torus = shapes::torus(1.0, 0.3, 64, 32);
  const SurfaceOptions o = unprepared(0.05);
  const SurfaceSamples one = sampleSurface(torus, o);
  const PieceRun run = sampleInPieces(torus, o, 3, false);
  expectSameSamples(one, run.all, "3 pieces without an exchange");
  for (const SurfaceSamples& s : run.pieces)
    EXPECT_EQ(s.stats.exchangeSteps, 0u);
  // Every other sample is a neighbour then, in output order.
  std::vector<Vec3> middle = run.pieces[1].neighboursBefore;
  middle.insert(middle.end(), run.pieces[1].positions.begin(), run.pieces[1].positions.end());
  middle.insert(middle.end(), run.pieces[1].neighboursAfter.begin(), run.pieces[1].neighboursAfter.end());
  EXPECT_TRUE(middle == one.positions);
}

// The neighbours a piece reports are the other pieces' samples next to its slab.
TEST(SurfaceSamplerPieces, NeighboursAreTheOtherPiecesSamplesNearTheSlab) {
  const TriangleMesh sphere = shapes::sphere(1.0, 5);
  const SurfaceOptions o = unprepared(0.05);
  const PieceRun run = sampleInPieces(sphere, o, 3);
  const SurfaceSamples& middle = run.pieces[1];
  ASSERT_FALSE(middle.neighboursBefore.empty());
  ASSERT_FALSE(middle.neighboursAfter.empty());
  const std::vector<Vec3>& below = run.pieces[0].positions;
  const std::vector<Vec3>& above = run.pieces[2].positions;
  // A suffix of the piece below and a prefix of the piece above (z-major order).
  ASSERT_LE(middle.neighboursBefore.size(), below.size());
  EXPECT_TRUE(std::equal(middle.neighboursBefore.begin(), middle.neighboursBefore.end(),
                         below.end() - static_cast<std::ptrdiff_t>(middle.neighboursBefore.size())));
  ASSERT_LE(middle.neighboursAfter.size(), above.size());
  EXPECT_TRUE(std::equal(middle.neighboursAfter.begin(), middle.neighboursAfter.end(), above.begin()));
  // They reach farther than twice d beyond the slab's samples.
  double lowest = 1e300, highest = -1e300;
  for (const Vec3& p : middle.positions) {
    lowest = std::min(lowest, p.z());
    highest = std::max(highest, p.z());
  }
  EXPECT_LT(middle.neighboursBefore.front().z(), lowest - 2.0 * o.minimumDistance);
  EXPECT_GT(middle.neighboursAfter.back().z(), highest + 2.0 * o.minimumDistance);
}

// A piece that fails (here: aborts) makes every piece stop at the same step, none waits forever.
TEST(SurfaceSamplerPieces, OnePieceFailingStopsThemAll) {
  const TriangleMesh torus = shapes::torus(1.0, 0.3, 64, 32);
  SurfaceOptions o = unprepared(0.04);
  o.pieces = 3;
  LocalPieces local(3);
  std::vector<int> outcome(3, 0); // 1: Aborted, 2: PieceFailed
  local.run([&](int p) {
    SurfaceOptions mine = o;
    mine.piece = p;
    mine.exchange = local.exchange(p);
    const Progress progress([p](double f) { return p != 1 || f < 0.4; });
    try {
      sampleSurface(torus, mine, progress);
    } catch (const Aborted&) {
      outcome[static_cast<std::size_t>(p)] = 1;
    } catch (const PieceFailed&) {
      outcome[static_cast<std::size_t>(p)] = 2;
    }
  });
  EXPECT_EQ(outcome, (std::vector<int>{2, 1, 2}));
  EXPECT_EQ(local.steps(0), local.steps(1));
  EXPECT_EQ(local.steps(2), local.steps(1));
}

// A real mesh in 2, 3 and 4 pieces, both norms: the union is the one-piece run.
TEST(SurfaceSamplerPieces, RealMeshBunnyUnionIsTheOnePieceRun) {
  const std::string path = sharedMesh("bunny.obj");
  if (path.empty())
    GTEST_SKIP() << "shared meshes not present";
  const TriangleMesh bunny = readMesh(path);
  SurfaceOptions o;
  o.preparation = normalisedPreparation(2.0);
  o.minimumDistance = 0.02;
  for (const DistanceNorm norm : {DistanceNorm::Euclidean, DistanceNorm::Geodesic}) {
    o.norm = norm;
    o.threads = 2;
    const SurfaceSamples one = sampleSurface(bunny, o);
    for (const int pieces : {2, 3, 4}) {
      o.threads = 1;
      expectSameSamples(one, sampleInPieces(bunny, o, pieces).all,
                        std::string(norm == DistanceNorm::Geodesic ? "geodesic, " : "euclidean, ") +
                            std::to_string(pieces) + " pieces");
    }
  }
}

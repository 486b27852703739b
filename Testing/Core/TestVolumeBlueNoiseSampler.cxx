// Blue-noise volume sampling: spacing, inside with clearance, maximal coverage,
// determinism, obstacles, invert, relaxation, reuse of the field, errors.
#include "LocalPieces.h"
#include "TestUtilities.h"
#include "distance/MeshDistance.h"
#include "mesh/Shapes.h"
#include "sampling/VolumeBlueNoiseSampler.h"
#include "sdf/SignedDistanceField.h"
#include "sph/ParticleVolume.h"
#include "support/Errors.h"
#include "support/PieceExchange.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>

using namespace leaven;
using namespace leaven::testing;

namespace {

/// Random points where the domain says a particle may go.
std::vector<Vec3> domainProbes(const VolumeDomain& domain, std::size_t n, std::uint64_t seed) {
  const Box3& box = domain.samplingBox();
  RandomStream rng(seed, 5);
  std::vector<Vec3> out;
  while (out.size() < n) {
    const Vec3 p = box.min() + box.sizes().cwiseProduct(Vec3(rng.uniform(), rng.uniform(), rng.uniform()));
    if (domain.contains(p))
      out.push_back(p);
  }
  return out;
}

VolumeDomain domainOf(const SignedDistanceField& field, const VolumeBlueNoiseOptions& o) {
  VolumeDomainOptions d;
  d.radius = o.radius;
  d.surfaceClearance = o.surfaceClearance;
  d.invert = o.invert;
  d.boxPadding = o.boxPadding;
  d.obstacles = o.obstacles;
  return VolumeDomain(field, d);
}

/// Every particle inside the mesh (robust sign) and at least clearance * r from its surface.
void expectInsideWithClearance(const std::vector<Vec3>& particles, const SignedDistanceField& field, double clearance) {
  for (const Vec3& p : particles) {
    ASSERT_TRUE(field.exactInside(p)) << p.transpose();
    ASSERT_GE(field.exact().distance(p), clearance * (1 - 1e-9)) << p.transpose();
  }
}

const SignedDistanceField& sphereField() {
  static const SignedDistanceField field(shapes::sphere(1.0, 4), SdfOptions{});
  return field;
}

} // namespace

TEST(VolumeBlueNoiseSampler, SphereSpacingClearanceAndMaximal) {
  const SignedDistanceField& field = sphereField();
  VolumeBlueNoiseOptions o;
  o.radius = 0.06;
  const VolumeBlueNoiseSamples s = sampleVolumeBlueNoise(field, o);
  ASSERT_GT(s.positions.size(), 1000u);
  EXPECT_GE(minimumDistanceRatio(s.positions, 2 * o.radius), 1.0);
  expectInsideWithClearance(s.positions, field, o.radius);
  EXPECT_GT(s.stats.afterFill, s.stats.afterTrials);
  const VolumeDomain domain = domainOf(field, o);
  // Maximal: every domain point within 2r of a particle, up to the fill's sliver bound.
  EXPECT_LE(coverage(s.positions, domainProbes(domain, 100000, 1), 2 * o.radius), 1.01);

  o.maximal = false;
  const VolumeBlueNoiseSamples trials = sampleVolumeBlueNoise(field, o);
  EXPECT_EQ(trials.positions.size(), s.stats.afterTrials);
  EXPECT_GT(coverage(trials.positions, domainProbes(domain, 100000, 1), 2 * o.radius), 1.05);
}

TEST(VolumeBlueNoiseSampler, TorusMaximalAndDeterministic) {
  const SignedDistanceField field(shapes::torus(1.0, 0.35, 64, 32), SdfOptions{});
  VolumeBlueNoiseOptions o;
  o.radius = 0.04;
  o.threads = 1;
  const VolumeBlueNoiseSamples one = sampleVolumeBlueNoise(field, o);
  o.threads = 2;
  const VolumeBlueNoiseSamples two = sampleVolumeBlueNoise(field, o);
  EXPECT_EQ(one.positions, two.positions);
  EXPECT_GE(minimumDistanceRatio(one.positions, 2 * o.radius), 1.0);
  expectInsideWithClearance(one.positions, field, o.radius);
  EXPECT_LE(coverage(one.positions, domainProbes(domainOf(field, o), 100000, 2), 2 * o.radius), 1.01);
  o.seed = 9;
  EXPECT_NE(sampleVolumeBlueNoise(field, o).positions, one.positions);
}

TEST(VolumeBlueNoiseSampler, ObstaclesAreRespected) {
  const SignedDistanceField& field = sphereField();
  auto obstacle = std::make_shared<const SignedDistanceField>(shapes::sphere(0.4, 3, Vec3(0.2, 0, 0)), SdfOptions{});
  VolumeBlueNoiseOptions o;
  o.radius = 0.05;
  o.obstacles = {obstacle};
  const VolumeBlueNoiseSamples s = sampleVolumeBlueNoise(field, o);
  ASSERT_GT(s.positions.size(), 500u);
  for (const Vec3& p : s.positions) {
    ASSERT_FALSE(obstacle->exactInside(p));
    ASSERT_GE(obstacle->exact().distance(p), o.radius * (1 - 1e-9));
  }
  EXPECT_GE(minimumDistanceRatio(s.positions, 2 * o.radius), 1.0);
  expectInsideWithClearance(s.positions, field, o.radius);
}

TEST(VolumeBlueNoiseSampler, InvertFillsABoxAroundASphere) {
  const SignedDistanceField field(shapes::sphere(0.5, 3), SdfOptions{});
  VolumeBlueNoiseOptions o;
  o.radius = 0.05;
  o.invert = true;
  o.boxPadding = 4.0;
  const VolumeBlueNoiseSamples s = sampleVolumeBlueNoise(field, o);
  ASSERT_GT(s.positions.size(), 500u);
  const VolumeDomain domain = domainOf(field, o);
  for (const Vec3& p : s.positions) {
    ASSERT_FALSE(field.exactInside(p));
    ASSERT_GE(field.exact().distance(p), o.radius * (1 - 1e-9));
    ASSERT_TRUE(domain.samplingBox().contains(p));
  }
  EXPECT_GE(minimumDistanceRatio(s.positions, 2 * o.radius), 1.0);
  EXPECT_LE(coverage(s.positions, domainProbes(domain, 50000, 3), 2 * o.radius), 1.01);
}

TEST(VolumeBlueNoiseSampler, RelaxationEvensTheDensityAndKeepsParticlesInside) {
  const SignedDistanceField& field = sphereField();
  VolumeBlueNoiseOptions o;
  o.radius = 0.06;
  o.relax = true;
  const VolumeBlueNoiseSamples s = sampleVolumeBlueNoise(field, o);
  EXPECT_GT(s.stats.before.interior, 100u);
  EXPECT_LT(s.stats.after.relativeSpread, 0.5 * s.stats.before.relativeSpread);
  expectInsideWithClearance(s.positions, field, o.radius);
  EXPECT_GE(s.stats.minimumDistanceAfterRelax, 1.0);
  EXPECT_NEAR(s.stats.minimumDistanceAfterRelax, minimumDistanceRatio(s.positions, 2 * o.radius), 1e-12);
}

TEST(VolumeBlueNoiseSampler, ReusesTheFieldAndRejectsBadOptions) {
  const SignedDistanceField& field = sphereField();
  const std::size_t builds = SignedDistanceField::buildCount();
  VolumeBlueNoiseOptions o;
  o.radius = 0.08;
  const std::size_t coarse = sampleVolumeBlueNoise(field, o).positions.size();
  o.radius = 0.07;
  const std::size_t fine = sampleVolumeBlueNoise(field, o).positions.size();
  EXPECT_GT(fine, coarse);
  EXPECT_EQ(SignedDistanceField::buildCount(), builds);

  o.radius = 0;
  EXPECT_THROW(sampleVolumeBlueNoise(field, o), InvalidInput);
  o.radius = 0.05;
  o.trials = 0;
  EXPECT_THROW(sampleVolumeBlueNoise(field, o), InvalidInput);
  o.trials = 10;
  o.maximumParticles = 10;
  EXPECT_THROW(sampleVolumeBlueNoise(field, o), InvalidInput);
  int calls = 0;
  o.maximumParticles = 1000000;
  EXPECT_THROW(sampleVolumeBlueNoise(field, o, Progress([&](double) { return ++calls < 3; })), Aborted);
}

TEST(VolumeBlueNoiseSampler, AnObjectTooThinGivesNoParticle) {
  // 0.01 thick: thinner than 2r plus the clearance; also with relaxation and without the fill.
  const SignedDistanceField field(shapes::box(Vec3(-0.5, -0.5, -0.005), Vec3(0.5, 0.5, 0.005)), SdfOptions{});
  VolumeBlueNoiseOptions o;
  for (bool relax : {false, true}) {
    o.relax = relax;
    o.maximal = !relax;
    const VolumeBlueNoiseSamples s = sampleVolumeBlueNoise(field, o);
    EXPECT_TRUE(s.positions.empty());
    EXPECT_EQ(s.stats.afterFill, 0u);
    EXPECT_EQ(s.stats.before.interior, 0u);
    EXPECT_EQ(s.stats.suggestedMass, 0.0);
    EXPECT_GT(s.stats.volume, 0.0);
  }
}

namespace {
/// The pieces (as threads) of a distributed blue-noise sampling, each with its volumes.
struct BlueNoisePieces {
  std::vector<Vec3> positions;
  std::vector<double> volumes;
  std::vector<VolumeBlueNoiseSamples> pieces;
};
BlueNoisePieces blueNoiseInPieces(const SignedDistanceField& field, VolumeBlueNoiseOptions o, int pieces,
                                  bool exchange = true) {
  LocalPieces local(pieces);
  BlueNoisePieces run;
  run.pieces.resize(static_cast<std::size_t>(pieces));
  std::vector<std::vector<double>> volumes(static_cast<std::size_t>(pieces));
  o.pieces = pieces;
  local.run([&](int p) {
    VolumeBlueNoiseOptions mine = o;
    mine.piece = p;
    mine.exchange = exchange ? local.exchange(p) : nullptr;
    VolumeBlueNoiseSamples s = sampleVolumeBlueNoise(field, mine);
    std::vector<Vec3> near = s.neighboursBefore;
    near.insert(near.end(), s.positions.begin(), s.positions.end());
    near.insert(near.end(), s.neighboursAfter.begin(), s.neighboursAfter.end());
    volumes[static_cast<std::size_t>(p)] =
        blueNoiseVolumesOfPiece(near, s.neighboursBefore.size(), s.positions.size(), field, makeDomainOptions(mine),
                                mine.toPrepared, mine.outputFrame, p, pieces, s.distributed ? mine.exchange : nullptr)
            .volume;
    run.pieces[static_cast<std::size_t>(p)] = std::move(s);
  });
  for (int p = 0; p < pieces; ++p) {
    const VolumeBlueNoiseSamples& s = run.pieces[static_cast<std::size_t>(p)];
    run.positions.insert(run.positions.end(), s.positions.begin(), s.positions.end());
    run.volumes.insert(run.volumes.end(), volumes[static_cast<std::size_t>(p)].begin(),
                       volumes[static_cast<std::size_t>(p)].end());
  }
  return run;
}
} // namespace

// Distributed (pieces as threads): the union in piece order is the one-piece
// run bit for bit, particles and volumes, for any number of pieces and
// threads, with and without the fill, inverted, with obstacles; with Relax
// each piece samples everything and keeps its slab, the same output again.
TEST(VolumeBlueNoiseSamplerPieces, UnionIsTheOnePieceRun) {
  const SignedDistanceField& field = sphereField();
  const auto obstacle = std::make_shared<const SignedDistanceField>(shapes::sphere(0.3, 3), SdfOptions{});
  struct Case {
    const char* name;
    bool maximal, invert, relax, obstacle;
  };
  for (const Case& c : {Case{"maximal", true, false, false, false}, Case{"trials only", false, false, false, false},
                        Case{"inverted", true, true, false, false}, Case{"obstacle", true, false, false, true},
                        Case{"relaxed", true, false, true, false}}) {
    VolumeBlueNoiseOptions o;
    o.radius = 0.05;
    o.seed = 5;
    o.maximal = c.maximal;
    o.invert = c.invert;
    o.relax = c.relax;
    o.relaxIterations = 4;
    if (c.obstacle)
      o.obstacles.push_back(obstacle);
    o.threads = 2;
    const VolumeBlueNoiseSamples one = sampleVolumeBlueNoise(field, o);
    const std::vector<double> volumes =
        blueNoiseVolumes(one.positions, field, makeDomainOptions(o), o.toPrepared, o.outputFrame).volume;
    ASSERT_GT(one.positions.size(), 1000u) << c.name;
    for (const int pieces : {2, 3, 4}) {
      o.threads = pieces == 3 ? 1 : 2;
      const BlueNoisePieces run = blueNoiseInPieces(field, o, pieces);
      const std::string what = std::string(c.name) + ", " + std::to_string(pieces) + " pieces";
      EXPECT_EQ(run.positions.size(), one.positions.size()) << what;
      EXPECT_TRUE(run.positions == one.positions) << what;
      EXPECT_TRUE(run.volumes == volumes) << what;
      for (const VolumeBlueNoiseSamples& s : run.pieces) {
        EXPECT_EQ(s.distributed, !c.relax) << what;
        if (!c.relax) {
          EXPECT_EQ(s.stats.fillRounds, one.stats.fillRounds) << what;
        }
      }
    }
  }
}

// A piece that fails makes every piece stop, none waits forever.
TEST(VolumeBlueNoiseSamplerPieces, OnePieceFailingStopsThemAll) {
  VolumeBlueNoiseOptions o;
  o.radius = 0.05;
  o.pieces = 3;
  LocalPieces local(3);
  std::vector<int> outcome(3, 0);
  local.run([&](int p) {
    VolumeBlueNoiseOptions mine = o;
    mine.piece = p;
    mine.exchange = local.exchange(p);
    const Progress progress([p](double f) { return p != 2 || f < 0.3; });
    try {
      sampleVolumeBlueNoise(sphereField(), mine, progress);
    } catch (const Aborted&) {
      outcome[static_cast<std::size_t>(p)] = 1;
    } catch (const PieceFailed&) {
      outcome[static_cast<std::size_t>(p)] = 2;
    }
  });
  EXPECT_EQ(outcome, (std::vector<int>{2, 2, 1}));
}

// Without an exchange (or with Relax) each piece samples everything and keeps
// its slab: by brick layer, or, relaxed without the fill (the particles keep
// their order, not their cells), by their place before relaxation.
TEST(VolumeBlueNoiseSamplerPieces, SampledWholeEachPieceKeepsItsSlab) {
  const SignedDistanceField& field = sphereField();
  for (const bool relax : {false, true}) {
    VolumeBlueNoiseOptions o;
    o.radius = 0.06;
    o.relax = relax;
    o.maximal = !relax;
    o.relaxIterations = 3;
    const VolumeBlueNoiseSamples one = sampleVolumeBlueNoise(field, o);
    const std::vector<double> volumes =
        blueNoiseVolumes(one.positions, field, makeDomainOptions(o), o.toPrepared, o.outputFrame).volume;
    const BlueNoisePieces run = blueNoiseInPieces(field, o, 3, relax);
    EXPECT_TRUE(run.positions == one.positions) << (relax ? "relaxed" : "no exchange");
    EXPECT_TRUE(run.volumes == volumes) << (relax ? "relaxed" : "no exchange");
    for (const VolumeBlueNoiseSamples& s : run.pieces) {
      EXPECT_FALSE(s.distributed);
      EXPECT_GT(s.positions.size(), 0u);
      EXPECT_EQ(s.neighboursBefore.size() + s.positions.size() + s.neighboursAfter.size(), one.positions.size());
    }
  }
}

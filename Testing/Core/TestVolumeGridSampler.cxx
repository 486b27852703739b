// Tests of leaven::sampleVolumeGrid: exact counts against brute-force
// enumeration of lattice points, spacing, clearance, invert, world anchoring,
// obstacles, SDF reuse, determinism across thread counts and input errors.

#include "TestUtilities.h"
#include "distance/MeshDistance.h"
#include "mesh/MeshIO.h"
#include "mesh/MeshPreparation.h"
#include "mesh/Shapes.h"
#include "sampling/LatticeSlabs.h"
#include "sampling/VolumeGridSampler.h"
#include "sdf/SignedDistanceField.h"
#include "support/Errors.h"
#include "support/PointGrid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

namespace {

using leaven::Box3;
using leaven::Lattice;
using leaven::LatticeGeometry;
using leaven::LatticeOrigin;
using leaven::SignedDistanceField;
using leaven::TriangleMesh;
using leaven::Vec3;
using leaven::VolumeGridOptions;

const Lattice kLattices[] = {Lattice::SimpleCubic, Lattice::BodyCenteredCubic, Lattice::FaceCenteredCubic,
                             Lattice::HexagonalClosePacked};

/// The enforced clearance, as documented: touching counts as clear up to a relative 1e-9.
double enforced(double clearance, double r) {
  return clearance * r * (1.0 - 1e-9);
}

/// Coarse by default: the samplers' output does not depend on the tolerance (tested below), and it builds fast.
std::shared_ptr<SignedDistanceField> makeField(const TriangleMesh& mesh, double tolerance = 1e-2) {
  leaven::SdfOptions o;
  o.tolerance = tolerance;
  return std::make_shared<SignedDistanceField>(mesh, o);
}

Box3 grown(const Box3& b, double by) {
  return Box3(b.min().array() - by, b.max().array() + by);
}

/// Every lattice point (origin + (index + site) * cell) within \p region,
/// enumerated independently of the sampler.
std::vector<Vec3> latticePointsIn(const LatticeGeometry& g, const Vec3& anchor, const Box3& region) {
  std::int64_t lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = static_cast<std::int64_t>(std::floor((region.min()[a] - anchor[a]) / g.cell[a])) - 2;
    hi[a] = static_cast<std::int64_t>(std::ceil((region.max()[a] - anchor[a]) / g.cell[a])) + 2;
  }
  std::vector<Vec3> out;
  for (std::int64_t k = lo[2]; k < hi[2]; ++k)
    for (std::int64_t j = lo[1]; j < hi[1]; ++j)
      for (std::int64_t i = lo[0]; i < hi[0]; ++i)
        for (const Vec3& s : g.sites) {
          const Vec3 p(anchor.x() + (static_cast<double>(i) + s.x()) * g.cell.x(),
                       anchor.y() + (static_cast<double>(j) + s.y()) * g.cell.y(),
                       anchor.z() + (static_cast<double>(k) + s.z()) * g.cell.z());
          if (region.contains(p))
            out.push_back(p);
        }
  return out;
}

bool lexLess(const Vec3& a, const Vec3& b) {
  return std::make_tuple(a.z(), a.y(), a.x()) < std::make_tuple(b.z(), b.y(), b.x());
}
std::vector<Vec3> sorted(std::vector<Vec3> v) {
  std::sort(v.begin(), v.end(), lexLess);
  return v;
}
void expectSameSet(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  const auto sa = sorted(a), sb = sorted(b);
  ASSERT_EQ(sa.size(), sb.size());
  for (std::size_t i = 0; i < sa.size(); ++i)
    ASSERT_TRUE(sa[i] == sb[i]) << "point " << i << ": " << sa[i].transpose() << " vs " << sb[i].transpose();
}

/// Brute force with the exact rule: exact distance, robust sign.
std::vector<Vec3> bruteForce(const SignedDistanceField& field, const VolumeGridOptions& o) {
  const double r = o.radius, t = enforced(o.surfaceClearance, r);
  const Box3 box = o.invert ? grown(field.meshBounds(), o.boxPadding * r) : field.meshBounds();
  const Vec3 anchor = o.origin == LatticeOrigin::World ? Vec3::Zero() : box.min();
  const Box3 walls = o.surfaceClearance == 0.0 ? box : grown(box, -t);
  std::vector<Vec3> kept;
  for (const Vec3& p : latticePointsIn(leaven::latticeGeometry(o.lattice, r), anchor, box)) {
    auto passes = [&](const SignedDistanceField& f, bool wantInside) {
      if (o.surfaceClearance == 0.0)
        return f.exactInside(p) == wantInside;
      const double s = f.exactSignedDistance(p);
      return wantInside ? s <= -t : s >= t;
    };
    bool ok = passes(field, !o.invert);
    if (o.invert)
      ok = ok && walls.contains(p);
    for (const auto& obstacle : o.obstacles)
      ok = ok && passes(*obstacle, false);
    if (ok)
      kept.push_back(p);
  }
  return kept;
}

/// Smallest distance between two points of \p points (grid-accelerated).
double minimumSpacing(const std::vector<Vec3>& points, double around) {
  const leaven::PointGrid grid(points, around);
  return grid.minimumPairDistance(2.0 * around);
}

VolumeGridOptions options(double r, Lattice lattice, double clearance = 1.0) {
  VolumeGridOptions o;
  o.radius = r;
  o.lattice = lattice;
  o.surfaceClearance = clearance;
  return o;
}

// ---------------------------------------------------------------- lattices

TEST(VolumeGridLattice, NearestNeighbourIsExactlyTwoRadii) {
  const double r = 0.37;
  for (Lattice lattice : kLattices) {
    const LatticeGeometry g = leaven::latticeGeometry(lattice, r);
    // Points of 3x3x3 cells; the nearest neighbours of the central cell's points lie within.
    std::vector<Vec3> pts = latticePointsIn(g, Vec3::Zero(), Box3(-g.cell, 2.0 * g.cell));
    double best = 1e300;
    int atBest = 0;
    for (const Vec3& s : g.sites) {
      const Vec3 p = (s + Vec3::Ones()).cwiseProduct(g.cell) - g.cell; // a central-cell point
      for (const Vec3& q : pts) {
        const double d = (p - q).norm();
        if (d < 1e-12)
          continue;
        if (d < best * (1 - 1e-12))
          best = d, atBest = 0;
        if (std::abs(d - best) <= 1e-12 * best)
          ++atBest;
      }
    }
    EXPECT_NEAR(best, 2 * r, 1e-12) << leaven::latticeName(lattice);
    // Coordination: 6 (SC), 8 (BCC), 12 (FCC, HCP) per point.
    const int coordination = lattice == Lattice::SimpleCubic ? 6 : lattice == Lattice::BodyCenteredCubic ? 8 : 12;
    EXPECT_EQ(atBest, coordination * static_cast<int>(g.sites.size())) << leaven::latticeName(lattice);
    for (const Vec3& s : g.sites)
      EXPECT_TRUE((s.array() > 0.0).all() && (s.array() < 1.0).all()) << "no site on a cell face";
  }
  EXPECT_NEAR(leaven::latticeGeometry(Lattice::SimpleCubic, r).volumePerPoint(), 8 * r * r * r, 1e-12);
  EXPECT_NEAR(leaven::latticeGeometry(Lattice::FaceCenteredCubic, r).volumePerPoint(), 4 * std::sqrt(2.0) * r * r * r,
              1e-12);
  EXPECT_NEAR(leaven::latticeGeometry(Lattice::HexagonalClosePacked, r).volumePerPoint(),
              4 * std::sqrt(2.0) * r * r * r, 1e-12);
  EXPECT_NEAR(leaven::latticeGeometry(Lattice::BodyCenteredCubic, r).volumePerPoint(),
              32 / (3 * std::sqrt(3.0)) * r * r * r, 1e-12);
}

// ------------------------------------------------------------ exact counts

TEST(VolumeGridSampler, BoxWithSidesMultipleOfTwoRadiiIsFilledExactly) {
  const double r = 0.02;
  // 12 x 8 x 5 cells of side 2r, away from the origin.
  const Vec3 lo(0.3, -1.1, 2.0);
  const Vec3 hi = lo + Vec3(12 * 2 * r, 8 * 2 * r, 5 * 2 * r);
  const auto field = makeField(leaven::shapes::box(lo, hi));
  for (double clearance : {1.0, 0.0, 0.5}) {
    const auto res = leaven::sampleVolumeGrid(*field, options(r, Lattice::SimpleCubic, clearance));
    EXPECT_EQ(res.positions.size(), 12u * 8u * 5u) << "clearance " << clearance;
    EXPECT_EQ(res.stats.count, res.positions.size());
    if (clearance == 1.0) {
      EXPECT_NEAR(res.stats.densityRatio, 1.0, 1e-9);
    }
  }
  // Clearance 1.5 removes the outer layer: (12 - 2) x (8 - 2) x (5 - 2).
  EXPECT_EQ(leaven::sampleVolumeGrid(*field, options(r, Lattice::SimpleCubic, 1.5)).positions.size(), 10u * 6u * 3u);
}

TEST(VolumeGridSampler, BoxCountsMatchAnalyticEnumerationForEveryLattice) {
  const double r = 0.03;
  const Vec3 lo(-0.41, 0.2, -0.33), hi(0.523, 0.81, 0.4); // no lattice point on a face
  const auto field = makeField(leaven::shapes::box(lo, hi));
  for (Lattice lattice : kLattices)
    for (double clearance : {1.0, 0.0, 0.7}) {
      const auto res = leaven::sampleVolumeGrid(*field, options(r, lattice, clearance));
      // For a box the clearance of an inside point is its distance to the nearest face.
      const LatticeGeometry g = leaven::latticeGeometry(lattice, r);
      std::vector<Vec3> expected;
      for (const Vec3& p : latticePointsIn(g, lo, Box3(lo, hi))) {
        const double d = std::min((p - lo).minCoeff(), (hi - p).minCoeff());
        if (clearance == 0.0 ? d > 0.0 : d >= enforced(clearance, r))
          expected.push_back(p);
      }
      SCOPED_TRACE(std::string(leaven::latticeName(lattice)) + " clearance " + std::to_string(clearance));
      EXPECT_GT(expected.size(), 100u);
      expectSameSet(res.positions, expected);
    }
}

TEST(VolumeGridSampler, SphereCountsMatchBruteForceForEveryLattice) {
  const auto field = makeField(leaven::shapes::sphere(0.5, 3, Vec3(0.1, -0.2, 0.05)));
  for (Lattice lattice : kLattices)
    for (double clearance : {1.0, 0.0}) {
      const auto o = options(0.025, lattice, clearance);
      const auto res = leaven::sampleVolumeGrid(*field, o);
      SCOPED_TRACE(std::string(leaven::latticeName(lattice)) + " clearance " + std::to_string(clearance));
      expectSameSet(res.positions, bruteForce(*field, o));
      // About volume / (volume per point); the clearance shell costs ~ 3 r / R of it.
      const double ball = 4.0 / 3.0 * M_PI * 0.125;
      EXPECT_NEAR(static_cast<double>(res.positions.size()) * res.lattice.volumePerPoint() / ball,
                  clearance == 0 ? 1.0 : 0.86, 0.08);
    }
}

// ------------------------------------------------------ spacing, clearance

TEST(VolumeGridSampler, NoPairCloserThanTwoRadiiAndEveryParticleClear) {
  const auto torus = leaven::shapes::torus(0.6, 0.22, 48, 24);
  const auto field = makeField(torus);
  const leaven::MeshDistance distance(torus);
  const double r = 0.018;
  for (Lattice lattice : kLattices)
    for (double clearance : {1.0, 0.5}) {
      auto o = options(r, lattice, clearance);
      o.signedDistance = true;
      const auto res = leaven::sampleVolumeGrid(*field, o);
      SCOPED_TRACE(std::string(leaven::latticeName(lattice)) + " clearance " + std::to_string(clearance));
      ASSERT_GT(res.positions.size(), 1000u);
      const double spacing = minimumSpacing(res.positions, 2 * r);
      EXPECT_GE(spacing, 2 * r * (1 - 1e-12));
      EXPECT_LE(spacing, 2 * r * (1 + 1e-12)) << "a lattice, not something sparser";
      ASSERT_EQ(res.signedDistance.size(), res.positions.size());
      for (std::size_t i = 0; i < res.positions.size(); ++i) {
        const Vec3& p = res.positions[i];
        ASSERT_TRUE(field->exactInside(p));
        ASSERT_GE(distance.distance(p), enforced(clearance, r));
        ASSERT_NEAR(res.signedDistance[i], field->exactSignedDistance(p), 1e-14) << "exact, not the field's value";
      }
    }
}

TEST(VolumeGridSampler, OutputIsSortedByLatticeIndex) {
  const auto field = makeField(leaven::shapes::torus(0.6, 0.22, 48, 24));
  for (Lattice lattice : kLattices) {
    const auto res = leaven::sampleVolumeGrid(*field, options(0.03, lattice));
    std::array<std::int64_t, 4> previous{};
    for (std::size_t n = 0; n < res.positions.size(); ++n) {
      // Recover (k, j, i, m) from the position.
      const Vec3 f = (res.positions[n] - res.anchor).cwiseQuotient(res.lattice.cell);
      const Vec3 cell = f.array().floor();
      int m = -1;
      for (std::size_t s = 0; s < res.lattice.sites.size(); ++s)
        if ((f - cell - res.lattice.sites[s]).norm() < 1e-9)
          m = static_cast<int>(s);
      ASSERT_GE(m, 0);
      const std::array<std::int64_t, 4> key{static_cast<std::int64_t>(cell.z()), static_cast<std::int64_t>(cell.y()),
                                            static_cast<std::int64_t>(cell.x()), m};
      if (n > 0) {
        ASSERT_LT(previous, key) << leaven::latticeName(lattice) << " at " << n;
      }
      previous = key;
    }
  }
}

// ------------------------------------------------------------------ invert

TEST(VolumeGridSampler, InvertSamplesBetweenSphereAndPaddedBox) {
  const auto field = makeField(leaven::shapes::sphere(0.4, 3));
  for (Lattice lattice : {Lattice::SimpleCubic, Lattice::FaceCenteredCubic})
    for (double padding : {1.0, 3.5}) {
      auto o = options(0.03, lattice);
      o.invert = true;
      o.boxPadding = padding;
      const auto res = leaven::sampleVolumeGrid(*field, o);
      SCOPED_TRACE(std::string(leaven::latticeName(lattice)) + " padding " + std::to_string(padding));
      expectSameSet(res.positions, bruteForce(*field, o));
      const Box3 box = grown(field->meshBounds(), padding * o.radius);
      for (const Vec3& p : res.positions) {
        ASSERT_FALSE(field->exactInside(p));
        ASSERT_GE(field->exact().distance(p), enforced(1.0, o.radius));
        ASSERT_TRUE(grown(box, -enforced(1.0, o.radius)).contains(p)) << "spheres stay inside the box";
      }
      const double expectedVolume = box.volume() - 4.0 / 3.0 * M_PI * 0.064;
      EXPECT_NEAR(res.stats.volume, expectedVolume, 0.01 * expectedVolume);
    }
}

// --------------------------------------------------------- world anchoring

TEST(VolumeGridSampler, WorldOriginLatticesOfAbuttingBoxesLineUp) {
  const double r = 0.02;
  for (Lattice lattice : kLattices) {
    const LatticeGeometry g = leaven::latticeGeometry(lattice, r);
    // The shared face at x = 7 cells: lattice planes stay >= a quarter cell
    // (>= r / 2) away from it, so clearance 0.25 r cuts nothing extra there.
    const double a = 7 * g.cell.x();
    const Vec3 lo(0.0, -0.13, 0.05), hi(2 * a, 0.31, 0.4), mid(a, hi.y(), hi.z()), mid2(a, lo.y(), lo.z());
    const auto left = makeField(leaven::shapes::box(lo, mid));
    const auto right = makeField(leaven::shapes::box(mid2, hi));
    const auto both = makeField(leaven::shapes::box(lo, hi));
    for (double clearance : {lattice == Lattice::SimpleCubic ? 1.0 : 0.25, 0.25}) {
      auto o = options(r, lattice, clearance);
      o.origin = LatticeOrigin::World;
      auto u = leaven::sampleVolumeGrid(*left, o).positions;
      const auto v = leaven::sampleVolumeGrid(*right, o).positions;
      SCOPED_TRACE(std::string(leaven::latticeName(lattice)) + " clearance " + std::to_string(clearance));
      ASSERT_FALSE(u.empty());
      ASSERT_FALSE(v.empty());
      u.insert(u.end(), v.begin(), v.end());
      EXPECT_GE(minimumSpacing(u, 2 * r), 2 * r * (1 - 1e-12));
      expectSameSet(u, leaven::sampleVolumeGrid(*both, o).positions);
    }
  }
}

TEST(VolumeGridSampler, BoundingBoxAnchorStartsAtTheBoxCorner) {
  const Vec3 lo(0.013, 0.027, -0.5);
  const auto field = makeField(leaven::shapes::box(lo, lo + Vec3(0.4, 0.4, 0.4)));
  const auto res = leaven::sampleVolumeGrid(*field, options(0.02, Lattice::SimpleCubic));
  ASSERT_FALSE(res.positions.empty());
  EXPECT_TRUE(res.anchor == lo);
  EXPECT_TRUE(res.positions.front() == Vec3(lo.x() + 0.5 * 0.04, lo.y() + 0.5 * 0.04, lo.z() + 0.5 * 0.04));
}

// ------------------------------------------------ exactness, coarse fields

TEST(VolumeGridSampler, IdenticalToBruteForceExactClassificationAtCoarseTolerance) {
  const auto torus = leaven::shapes::torus(0.6, 0.22, 40, 20);
  for (double tolerance : {3e-2, 1e-3}) {
    const auto field = makeField(torus, tolerance);
    for (Lattice lattice : kLattices)
      for (double clearance : {1.0, 0.0})
        for (bool invert : {false, true}) {
          auto o = options(0.021, lattice, clearance);
          o.invert = invert;
          const auto res = leaven::sampleVolumeGrid(*field, o);
          SCOPED_TRACE(std::string(leaven::latticeName(lattice)) + " clearance " + std::to_string(clearance) +
                       (invert ? " inverted" : "") + " tolerance " + std::to_string(tolerance));
          expectSameSet(res.positions, bruteForce(*field, o));
          EXPECT_GT(res.stats.exactDistances, 0u);
          EXPECT_LT(res.stats.exactSigns, res.stats.exactDistances / 10 + 10) << "sides mostly from neighbours";
        }
  }
}

TEST(VolumeGridSampler, AnExactFieldGivesTheSameParticlesAndExactSignedDistances) {
  // Tolerance 0: no octree; the sampler decides the same points (it never
  // trusted the field's values) and every signed distance is the exact one.
  const auto torus = leaven::shapes::torus(0.6, 0.22, 40, 20);
  const auto coarse = makeField(torus, 3e-2), exact = makeField(torus, 0.0);
  ASSERT_TRUE(exact->isExact());
  for (Lattice lattice : kLattices)
    for (double clearance : {1.0, 0.0, 2.5})
      for (bool invert : {false, true}) {
        auto o = options(0.021, lattice, clearance);
        o.invert = invert;
        o.signedDistance = true;
        const auto a = leaven::sampleVolumeGrid(*coarse, o), b = leaven::sampleVolumeGrid(*exact, o);
        SCOPED_TRACE(std::string(leaven::latticeName(lattice)) + " clearance " + std::to_string(clearance) +
                     (invert ? " inverted" : ""));
        ASSERT_TRUE(a.positions == b.positions);
        EXPECT_TRUE(a.signedDistance == b.signedDistance);
        EXPECT_GT(b.stats.farDistances, 0u);
        for (std::size_t i = 0; i < b.positions.size(); ++i) {
          const double d = exact->exact().distance(b.positions[i]);
          ASSERT_NEAR(b.signedDistance[i], invert ? d : -d, 1e-14);
        }
      }
}

TEST(VolumeGridSampler, SignedDistancesOnlyOnRequest) {
  const auto field = makeField(leaven::shapes::sphere(0.5, 3), 0.0);
  auto o = options(0.03, Lattice::SimpleCubic);
  EXPECT_FALSE(o.signedDistance) << "off by default: the particles do not need them";
  auto res = leaven::sampleVolumeGrid(*field, o);
  EXPECT_TRUE(res.signedDistance.empty());
  EXPECT_EQ(res.stats.farDistances, 0u);
  o.signedDistance = true;
  const auto with = leaven::sampleVolumeGrid(*field, o);
  EXPECT_TRUE(with.positions == res.positions);
  ASSERT_EQ(with.signedDistance.size(), with.positions.size());
  for (std::size_t i = 0; i < with.positions.size(); ++i)
    EXPECT_NEAR(with.signedDistance[i], with.positions[i].norm() - 0.5, 0.01); // the mesh approximates the sphere
}

TEST(VolumeGridSampler, IdenticalToBruteForceWithWindingNumberSigns) {
  // The field signs by generalized winding number (as for non-clean meshes):
  // the sampler then takes sides from neighbours and the field's exactInside().
  leaven::SdfOptions o;
  o.tolerance = 1e-2;
  o.sign = leaven::SignChoice::WindingNumber;
  const auto field = std::make_shared<SignedDistanceField>(leaven::shapes::torus(0.6, 0.22, 40, 20), o);
  ASSERT_EQ(field->stats().sign, leaven::SignMethod::WindingNumber);
  for (Lattice lattice : {Lattice::SimpleCubic, Lattice::FaceCenteredCubic})
    for (double clearance : {1.0, 0.0})
      for (bool invert : {false, true}) {
        auto opt = options(0.03, lattice, clearance);
        opt.invert = invert;
        const auto res = leaven::sampleVolumeGrid(*field, opt);
        SCOPED_TRACE(std::string(leaven::latticeName(lattice)) + " clearance " + std::to_string(clearance) +
                     (invert ? " inverted" : ""));
        expectSameSet(res.positions, bruteForce(*field, opt));
      }
}

TEST(VolumeGridSampler, IdenticalToBruteForceOnSharedMeshes) {
  for (const char* name : {"bunny.obj", "fertility.obj"}) {
    const std::string path = leaven::testing::sharedMesh(name);
    if (path.empty())
      GTEST_SKIP() << "shared meshes not found at " << LEAVEN_SHARED_MESHES;
    leaven::PreparationOptions normalised;
    normalised.normalize = true;
    const auto prepared = leaven::prepareMesh(leaven::readMesh(path), normalised);
    const auto field = makeField(prepared.mesh);
    for (Lattice lattice : {Lattice::SimpleCubic, Lattice::HexagonalClosePacked}) {
      const auto o = options(0.025, lattice);
      const auto res = leaven::sampleVolumeGrid(*field, o);
      SCOPED_TRACE(std::string(name) + " " + leaven::latticeName(lattice));
      EXPECT_GT(res.positions.size(), 150u);
      expectSameSet(res.positions, bruteForce(*field, o));
    }
  }
}

TEST(VolumeGridSampler, OpenMeshIsDecidedPointByPointAndStillExact) {
  // A sphere with a hole: the winding number is 1/2 across the hole, so the
  // field's sign changes away from its triangles.
  TriangleMesh open = leaven::shapes::sphere(0.5, 3);
  std::vector<TriangleMesh::Triangle> kept;
  for (std::size_t t = 0; t < open.triangles.size(); ++t) {
    const Vec3 c = (open.corner(t, 0) + open.corner(t, 1) + open.corner(t, 2)) / 3.0;
    if (c.z() < 0.42)
      kept.push_back(open.triangles[t]);
  }
  ASSERT_LT(kept.size(), open.triangles.size());
  open.triangles = kept;
  // The octree field finds the sign change; the exact one knows it from the open edges.
  for (double tolerance : {1e-2, 0.0}) {
    const auto field = makeField(open, tolerance);
    ASSERT_EQ(field->stats().sign, leaven::SignMethod::WindingNumber);
    ASSERT_TRUE(field->stats().signJumpsOffSurface) << "tolerance " << tolerance;
    for (double clearance : {1.0, 0.0})
      for (bool invert : {false, true}) {
        auto o = options(0.04, Lattice::SimpleCubic, clearance);
        o.invert = invert;
        o.boxPadding = 3.0;
        o.signedDistance = true;
        const auto res = leaven::sampleVolumeGrid(*field, o);
        EXPECT_TRUE(res.stats.pointByPoint);
        SCOPED_TRACE("clearance " + std::to_string(clearance) + (invert ? " inverted" : "") + " tolerance " +
                     std::to_string(tolerance));
        EXPECT_GT(res.positions.size(), 500u);
        expectSameSet(res.positions, bruteForce(*field, o));
        for (std::size_t i = 0; i < res.positions.size(); ++i) {
          const double d = field->exact().distance(res.positions[i]);
          ASSERT_NEAR(res.signedDistance[i], invert ? d : -d, 1e-14);
        }
      }
  }
}

TEST(VolumeGridSampler, ExactDistancesOnlyNearTheSurface) {
  const auto field = makeField(leaven::shapes::sphere(0.5, 4));
  for (Lattice lattice : kLattices) {
    const auto res = leaven::sampleVolumeGrid(*field, options(0.008, lattice));
    // A ball of radius 0.5 holds ~ 0.52 / (volume per point) points; the band
    // within rho ~ 2r of the sphere is ~ 6 * 2r / 0.5 of them, a few percent
    // of the lattice points of the box.
    SCOPED_TRACE(leaven::latticeName(lattice));
    EXPECT_GT(res.stats.count, 100000u);
    EXPECT_LT(res.stats.exactDistances, res.stats.latticePoints / 5);
    EXPECT_GT(res.stats.bricks, res.stats.bandBricks) << "some bricks without any triangle";
  }
}

// --------------------------------------------------------------- obstacles

TEST(VolumeGridSampler, ObstaclesAreAvoidedWithClearance) {
  const auto container = makeField(leaven::shapes::box(Vec3(-0.5, -0.5, -0.5), Vec3(0.5, 0.5, 0.5)));
  const auto ball = makeField(leaven::shapes::sphere(0.2, 3, Vec3(0.1, 0.0, -0.05)));
  const auto rod = makeField(leaven::shapes::box(Vec3(-0.45, -0.1, -0.1), Vec3(-0.2, 0.1, 0.6)));
  for (Lattice lattice : {Lattice::SimpleCubic, Lattice::HexagonalClosePacked}) {
    auto o = options(0.025, lattice);
    o.obstacles = {ball, rod};
    const auto res = leaven::sampleVolumeGrid(*container, o);
    SCOPED_TRACE(leaven::latticeName(lattice));
    expectSameSet(res.positions, bruteForce(*container, o));
    for (const Vec3& p : res.positions)
      for (const auto& obstacle : o.obstacles) {
        ASSERT_FALSE(obstacle->exactInside(p));
        ASSERT_GE(obstacle->exact().distance(p), enforced(1.0, o.radius));
      }
    const auto free = leaven::sampleVolumeGrid(*container, options(0.025, lattice));
    EXPECT_LT(res.positions.size() + 400, free.positions.size()) << "the obstacles removed particles";
  }
}

// -------------------------------------------------------------- SDF reuse

TEST(VolumeGridSampler, ChangingRadiusOrLatticeDoesNotRebuildTheField) {
  const auto field = makeField(leaven::shapes::sphere(0.5, 3));
  const std::size_t builds = SignedDistanceField::buildCount();
  std::vector<std::size_t> counts;
  for (double r : {0.04, 0.03, 0.025})
    for (Lattice lattice : kLattices)
      for (double clearance : {1.0, 0.0})
        counts.push_back(leaven::sampleVolumeGrid(*field, options(r, lattice, clearance)).positions.size());
  EXPECT_EQ(SignedDistanceField::buildCount(), builds);
  EXPECT_GT(counts.back(), counts.front()) << "the samplings did differ";
}

// ----------------------------------------------------------- determinism

TEST(VolumeGridSampler, OneAndTwoThreadsGiveIdenticalOutput) {
  const auto field = makeField(leaven::shapes::torus(0.6, 0.22, 48, 24));
  const auto obstacle = makeField(leaven::shapes::sphere(0.15, 2, Vec3(0.6, 0.0, 0.0)));
  for (Lattice lattice : kLattices) {
    auto o = options(0.012, lattice);
    o.obstacles = {obstacle};
    o.signedDistance = true;
    o.threads = 1;
    const auto a = leaven::sampleVolumeGrid(*field, o);
    o.threads = 2;
    const auto b = leaven::sampleVolumeGrid(*field, o);
    ASSERT_GT(a.positions.size(), 10000u);
    EXPECT_TRUE(a.positions == b.positions) << leaven::latticeName(lattice);
    ASSERT_EQ(a.signedDistance.size(), a.positions.size());
    EXPECT_TRUE(a.signedDistance == b.signedDistance);
    EXPECT_EQ(a.stats.farEvaluations, b.stats.farEvaluations);
    EXPECT_EQ(a.stats.exactDistances, b.stats.exactDistances);
    EXPECT_EQ(a.stats.exactSigns, b.stats.exactSigns);
  }
}

TEST(VolumeGridSampler, PiecesConcatenatedAreTheOnePieceOutput) {
  // Slabs of planes along z: piece by piece, in piece order, the serial
  // output, positions and signed distances, for every lattice, inverted, with
  // an obstacle, an open mesh (point by point), and more pieces than planes.
  const auto torus = makeField(leaven::shapes::torus(0.6, 0.22, 48, 24), 0.0);
  const auto obstacle = makeField(leaven::shapes::sphere(0.15, 2, Vec3(0.6, 0.0, 0.0)), 0.0);
  TriangleMesh open = leaven::shapes::sphere(0.5, 3);
  open.triangles.resize(open.triangles.size() - 6);
  const auto openField = makeField(open, 0.0);
  struct Case {
    const SignedDistanceField* field;
    Lattice lattice;
    bool invert, withObstacle;
    double radius;
  };
  const Case cases[] = {{torus.get(), Lattice::SimpleCubic, false, true, 0.02},
                        {torus.get(), Lattice::BodyCenteredCubic, true, false, 0.03},
                        {torus.get(), Lattice::FaceCenteredCubic, false, false, 0.02},
                        {torus.get(), Lattice::HexagonalClosePacked, false, true, 0.025},
                        {openField.get(), Lattice::SimpleCubic, false, false, 0.04},
                        {torus.get(), Lattice::SimpleCubic, false, false, 0.1}}; // 19 planes
  for (const Case& c : cases) {
    auto o = options(c.radius, c.lattice);
    o.invert = c.invert;
    if (c.withObstacle)
      o.obstacles = {obstacle};
    o.signedDistance = true;
    const auto whole = leaven::sampleVolumeGrid(*c.field, o);
    ASSERT_GT(whole.positions.size(), 0u);
    for (int pieces : {2, 3, 7, 40}) {
      if (pieces == 40 && c.radius < 0.1)
        continue; // more pieces than planes: on the coarse case only
      std::vector<Vec3> positions;
      std::vector<double> distances;
      std::int64_t planes = 0;
      for (int piece = 0; piece < pieces; ++piece) {
        o.piece = piece;
        o.pieces = pieces;
        o.threads = 1 + piece % 2;
        const auto part = leaven::sampleVolumeGrid(*c.field, o);
        EXPECT_EQ(part.firstIndex[2], whole.firstIndex[2] + planes) << "slabs are contiguous";
        planes += part.cellCount[2];
        positions.insert(positions.end(), part.positions.begin(), part.positions.end());
        distances.insert(distances.end(), part.signedDistance.begin(), part.signedDistance.end());
      }
      o.piece = 0;
      o.pieces = 1;
      SCOPED_TRACE(std::string(leaven::latticeName(c.lattice)) + " in " + std::to_string(pieces) + " pieces");
      EXPECT_EQ(planes, whole.cellCount[2]);
      ASSERT_EQ(positions.size(), whole.positions.size());
      EXPECT_TRUE(positions == whole.positions);
      EXPECT_TRUE(distances == whole.signedDistance);
    }
  }
  auto o = options(0.02, Lattice::SimpleCubic);
  o.pieces = 2;
  o.piece = 2;
  EXPECT_THROW(leaven::sampleVolumeGrid(*torus, o), leaven::InvalidInput);
}

TEST(LatticeSlabs, SplitBalancesTheWorkOfASphereCrossSection) {
  // The cross-section of a sphere of radius R at height z: pi (R^2 - z^2).
  const double R = 0.5;
  const TriangleMesh sphere = leaven::shapes::sphere(R, 5);
  leaven::PlaneWorkOptions w;
  w.z0 = -0.6;
  w.dz = 0.012;
  w.planes = 100;
  w.pointArea = 1e-4;
  const std::vector<double> work = leaven::planeWork(sphere, w);
  for (int k : {30, 50, 60, 75}) {
    const double z = w.z0 + k * w.dz;
    const double disc = M_PI * (R * R - z * z);
    EXPECT_NEAR((work[k] - 1.0) * w.pointArea, disc, 0.01 * disc) << "plane " << k;
  }
  EXPECT_EQ(work[0], 1.0); // below the sphere: an empty plane
  // Inverted within a box of cross-section 1: the box minus the disc.
  w.invert = true;
  w.boxArea = 1.0;
  EXPECT_NEAR((leaven::planeWork(sphere, w)[50] - 1.0) * w.pointArea, 1.0 - M_PI * R * R, 0.01);
  w.invert = false;
  const auto bounds = leaven::splitByWork(work, 4);
  ASSERT_EQ(bounds.size(), 5u);
  EXPECT_EQ(bounds.front(), 0);
  EXPECT_EQ(bounds.back(), 100);
  double total = 0.0;
  for (double x : work)
    total += x;
  for (int p = 0; p < 4; ++p) {
    double part = 0.0;
    for (std::int64_t k = bounds[p]; k < bounds[p + 1]; ++k)
      part += work[k];
    EXPECT_NEAR(part / total, 0.25, 0.03) << "piece " << p;
  }
  // Symmetric about z = 0, so the middle boundary is the middle plane.
  EXPECT_NEAR(static_cast<double>(bounds[2]), 50.0, 1.0);
  EXPECT_EQ(leaven::splitByWork(std::vector<double>(3, 1.0), 5), (std::vector<std::int64_t>{0, 1, 1, 2, 2, 3}));
  EXPECT_EQ(leaven::splitByWork(work, 1), (std::vector<std::int64_t>{0, 100}));
}

// ----------------------------------------------------- frames and progress

TEST(VolumeGridSampler, InputUnitsMapBackThroughThePreparation) {
  const TriangleMesh input = leaven::shapes::sphere(3.0, 3, Vec3(10, 20, 30));
  leaven::PreparationOptions prep;
  prep.normalize = true;
  prep.scale = Vec3::Constant(2.0);
  const auto prepared = leaven::prepareMesh(input, prep);
  const auto field = makeField(prepared.mesh);
  auto o = options(0.03, Lattice::FaceCenteredCubic);
  o.outputFrame = leaven::OutputFrame::Prepared;
  const auto inPrepared = leaven::sampleVolumeGrid(*field, o);
  o.toPrepared = prepared.toPrepared;
  o.outputFrame = leaven::OutputFrame::InputUnits;
  const auto inInput = leaven::sampleVolumeGrid(*field, o);
  ASSERT_EQ(inPrepared.positions.size(), inInput.positions.size());
  EXPECT_NEAR(inInput.radius, 0.03 * 6.0 / 2.0, 1e-12); // input diameter 6 -> prepared 2
  for (std::size_t i = 0; i < inInput.positions.size(); ++i)
    ASSERT_LT((prepared.toPrepared.apply(inInput.positions[i]) - inPrepared.positions[i]).norm(), 1e-12);
}

TEST(VolumeGridSampler, ProgressIsMonotoneAndAbortStops) {
  const auto field = makeField(leaven::shapes::sphere(0.5, 3));
  std::vector<double> seen;
  leaven::Progress progress([&](double f) {
    seen.push_back(f);
    return true;
  });
  leaven::sampleVolumeGrid(*field, options(0.01, Lattice::SimpleCubic), progress);
  ASSERT_GT(seen.size(), 4u);
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);
  int calls = 0;
  leaven::Progress abort([&](double) { return ++calls < 3; });
  EXPECT_THROW(leaven::sampleVolumeGrid(*field, options(0.01, Lattice::SimpleCubic), abort), leaven::Aborted);
  EXPECT_EQ(calls, 3);
}

// ----------------------------------------------------------------- errors

TEST(VolumeGridSampler, BadInputThrowsInvalidInput) {
  const auto field = makeField(leaven::shapes::sphere(0.5, 2));
  auto o = options(0.02, Lattice::SimpleCubic);
  for (double bad : {0.0, -0.01, std::nan("")}) {
    o.radius = bad;
    EXPECT_THROW(leaven::sampleVolumeGrid(*field, o), leaven::InvalidInput);
  }
  o.radius = 0.02;
  o.surfaceClearance = -1;
  EXPECT_THROW(leaven::sampleVolumeGrid(*field, o), leaven::InvalidInput);
  o.surfaceClearance = 1;
  o.obstacles = {nullptr};
  EXPECT_THROW(leaven::sampleVolumeGrid(*field, o), leaven::InvalidInput);
  o.obstacles.clear();
  o.threads = -2;
  EXPECT_THROW(leaven::sampleVolumeGrid(*field, o), leaven::InvalidInput);
  o.threads = 0;
  // About 0.52 / (2r)^3 = 65 million particles at r = 1e-3: refused, before any allocation.
  o.radius = 1e-3;
  o.maximumParticles = 1'000'000;
  EXPECT_THROW(leaven::sampleVolumeGrid(*field, o), leaven::InvalidInput);
  // The exact count is checked: N particles pass a limit of N, not of N - 1.
  o.radius = 0.02;
  o.maximumParticles = 1'000'000;
  const std::uint64_t n = leaven::sampleVolumeGrid(*field, o).stats.count;
  o.maximumParticles = n;
  EXPECT_EQ(leaven::sampleVolumeGrid(*field, o).positions.size(), n);
  o.maximumParticles = n - 1;
  try {
    leaven::sampleVolumeGrid(*field, o);
    ADD_FAILURE() << "expected InvalidInput";
  } catch (const leaven::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("limit"), std::string::npos) << e.what();
  }
  // Tiny radius on a huge box: counts beyond 32 bits are refused, not wrapped.
  o.maximumParticles = ~std::uint64_t(0) >> 8;
  o.radius = 1e-7;
  EXPECT_THROW(leaven::sampleVolumeGrid(*field, o), leaven::InvalidInput);
}

TEST(VolumeGridSampler, ObjectThinnerThanTheSpacingGivesAnEmptyResult) {
  const auto field = makeField(leaven::shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 0.01)));
  const auto res = leaven::sampleVolumeGrid(*field, options(0.02, Lattice::SimpleCubic));
  EXPECT_TRUE(res.positions.empty());
  EXPECT_TRUE(res.signedDistance.empty());
  EXPECT_EQ(res.stats.count, 0u);
  // With the centre-inside rule the sheet's middle plane holds points.
  const auto plain = leaven::sampleVolumeGrid(*field, options(0.005, Lattice::SimpleCubic, 0.0));
  EXPECT_EQ(plain.positions.size(), 100u * 100u);
}

} // namespace

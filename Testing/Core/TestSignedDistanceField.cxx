// Tests of the hp-adaptive signed distance field and the winding number.
#include "TestUtilities.h"
#include "distance/WindingNumber.h"
#include "mesh/MeshIO.h"
#include "mesh/MeshPreparation.h"
#include "mesh/Shapes.h"
#include "sdf/SignedDistanceField.h"
#include "support/Errors.h"
#include "support/RandomStream.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

using namespace leaven;

namespace {

/// Exact signed distance of the analytic torus of shapes::torus() (around y).
double torusDistance(const Vec3& p, double major = 1.0, double minor = 0.25) {
  const double ring = std::hypot(p.x(), p.z()) - major;
  return std::hypot(ring, p.y()) - minor;
}

/// Exact signed distance of an axis-aligned box.
double boxDistance(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  const Vec3 c = 0.5 * (lo + hi), h = 0.5 * (hi - lo);
  const Vec3 q = (p - c).cwiseAbs() - h;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

std::vector<Vec3> randomPoints(const Box3& box, std::size_t n, std::uint64_t seed) {
  RandomStream rng(seed, 0);
  std::vector<Vec3> out(n);
  for (Vec3& p : out)
    for (int a = 0; a < 3; ++a)
      p[a] = rng.uniform(box.min()[a], box.max()[a]);
  return out;
}

/// Points within \p radius of the surface: a surface point plus a random offset in a ball.
std::vector<Vec3> nearSurface(const TriangleMesh& mesh, std::size_t n, double radius, std::uint64_t seed) {
  std::vector<Vec3> out = leaven::testing::surfaceProbes(mesh, n, seed);
  RandomStream rng(seed, 1);
  for (Vec3& p : out) {
    Vec3 d;
    do
      for (int a = 0; a < 3; ++a)
        d[a] = rng.uniform(-1.0, 1.0);
    while (d.squaredNorm() > 1.0);
    p += radius * d;
  }
  return out;
}

SdfOptions withTolerance(double tolerance) {
  SdfOptions o;
  o.tolerance = tolerance;
  return o;
}

/// The largest |value - exact| over points with |exact| < band, and checks the bound everywhere.
double checkAgainstExact(const SignedDistanceField& f, const std::vector<Vec3>& points, double band) {
  double worst = 0.0;
  for (const Vec3& p : points) {
    double bound = 0.0;
    const double v = f.valueAndBound(p, bound);
    const double e = f.exactSignedDistance(p);
    EXPECT_LE(std::abs(v - e), bound) << "bound violated at " << p.transpose() << ": value " << v << " exact " << e;
    if (std::abs(e) < band)
      worst = std::max(worst, std::abs(v - e));
  }
  return worst;
}

} // namespace

TEST(WindingNumber, ClosedMeshIsOneInsideZeroOutside) {
  const TriangleMesh sphere = shapes::sphere(1.0, 3);
  const WindingNumber w(sphere);
  for (const Vec3& p : randomPoints(Box3(Vec3::Constant(-2), Vec3::Constant(2)), 2000, 1)) {
    const double r = p.norm();
    if (std::abs(r - 1.0) < 0.05)
      continue;
    EXPECT_NEAR(w.exact(p), r < 1.0 ? 1.0 : 0.0, 1e-9) << p.transpose();
    EXPECT_NEAR(w(p), r < 1.0 ? 1.0 : 0.0, 1e-2) << p.transpose(); // beta = 2, second order
  }
  // Wound inward: -1 inside.
  TriangleMesh flipped = sphere;
  for (auto& t : flipped.triangles)
    std::swap(t[1], t[2]);
  EXPECT_NEAR(WindingNumber(flipped)(Vec3(0.1, 0.2, 0.3)), -1.0, 2e-3);
}

TEST(WindingNumber, FastMatchesExactOnAnOpenMesh) {
  // A torus with a band of triangles removed: the winding number is fractional near the gap.
  TriangleMesh open = shapes::torus(1.0, 0.3, 48, 24);
  open.triangles.erase(open.triangles.begin(), open.triangles.begin() + 6 * 2 * 24);
  const WindingNumber w(open);
  double worst = 0.0;
  for (const Vec3& p : randomPoints(Box3(Vec3(-1.6, -0.6, -1.6), Vec3(1.6, 0.6, 1.6)), 3000, 2))
    worst = std::max(worst, std::abs(w(p) - w.exact(p)));
  EXPECT_LT(worst, 2e-2);
  // Higher beta is more exact.
  const WindingNumber precise(open, 4.0);
  double worstPrecise = 0.0;
  for (const Vec3& p : randomPoints(Box3(Vec3(-1.6, -0.6, -1.6), Vec3(1.6, 0.6, 1.6)), 3000, 2))
    worstPrecise = std::max(worstPrecise, std::abs(precise(p) - precise.exact(p)));
  EXPECT_LT(worstPrecise, worst);
  EXPECT_THROW(WindingNumber(open, 0.0), InvalidInput);
  EXPECT_THROW(WindingNumber(TriangleMesh{}), InvalidInput);
}

TEST(WindingNumber, GradientBoundHoldsOffTheSurface) {
  // Closed: w is constant off the surface, the bound is 0.
  const TriangleMesh sphere = shapes::sphere(1.0, 3);
  EXPECT_EQ(WindingNumber(sphere).unbalancedEdges(), 0u);
  EXPECT_EQ(WindingNumber(sphere).gradientBound(Vec3(0.2, 0.1, 0.0), 0.5), 0.0);
  // A sphere with a cap removed: the bound holds between any two points of a
  // ball the surface does not enter, and is infinite at the hole's rim.
  TriangleMesh open = shapes::sphere(1.0, 4);
  decltype(open.triangles) kept;
  for (std::size_t t = 0; t < open.triangles.size(); ++t)
    if ((open.corner(t, 0) + open.corner(t, 1) + open.corner(t, 2)).z() / 3.0 < 0.7)
      kept.push_back(open.triangles[t]);
  open.triangles = kept;
  const WindingNumber w(open);
  ASSERT_GT(w.unbalancedEdges(), 10u);
  const MeshDistance distance(open);
  std::size_t checked = 0, tight = 0;
  for (const Vec3& p : randomPoints(Box3(Vec3::Constant(-1.5), Vec3::Constant(1.5)), 3000, 3)) {
    const double free = std::sqrt(distance.closest(p).squaredDistance);
    if (free < 1e-3)
      continue;
    const Vec3 step = randomPoints(Box3(Vec3::Constant(-1), Vec3::Constant(1)), 1, checked + 5)[0];
    const Vec3 q = p + 0.99 * free * step.normalized();
    const double radius = (q - p).norm();
    const double bound = w.gradientBound(p, radius);
    ASSERT_GE(bound, 0.0);
    EXPECT_LE(std::abs(w.exact(q) - w.exact(p)), radius * bound + 1e-12) << p.transpose();
    ++checked;
    tight += radius * bound < 0.5;
  }
  EXPECT_GT(checked, 2000u);
  EXPECT_GT(tight, checked / 4);                    // often tight enough to fix a side
  Vec3 onRim = open.vertices[open.triangles[0][0]]; // the highest vertex left lies on the hole's rim
  for (const auto& t : open.triangles)
    for (std::int32_t v : t)
      if (open.vertices[v].z() > onRim.z())
        onRim = open.vertices[v];
  EXPECT_TRUE(std::isinf(w.gradientBound(onRim + Vec3(0, 0, 1e-3), 0.01)));
}

TEST(SignedDistanceField, SphereWithinToleranceOfExactAndAnalytic) {
  const TriangleMesh sphere = shapes::sphere(1.0, 5);
  const double tolerance = 1e-3;
  const SignedDistanceField f(sphere, withTolerance(tolerance));
  const double D = f.meshBounds().diagonal().norm();
  EXPECT_EQ(f.stats().sign, SignMethod::PseudoNormal);
  EXPECT_EQ(f.stats().suspectTriangles, 0u);
  EXPECT_TRUE(f.domain().contains(f.meshBounds()));

  const auto near = nearSurface(sphere, 4000, 0.05 * D, 3);
  EXPECT_LE(checkAgainstExact(f, near, 0.05 * D), tolerance * D);
  // Against the analytic sphere: the mesh's own error is its largest sagitta.
  double meshError = 0.0;
  for (std::size_t t = 0; t < sphere.triangles.size(); ++t)
    meshError =
        std::max(meshError, 1.0 - ((sphere.corner(t, 0) + sphere.corner(t, 1) + sphere.corner(t, 2)) / 3.0).norm());
  double worst = 0.0;
  for (const Vec3& p : near)
    worst = std::max(worst, std::abs(f.value(p) - (p.norm() - 1.0)));
  EXPECT_LE(worst, tolerance * D + meshError);
}

TEST(SignedDistanceField, BoxAndTorusWithinToleranceAndBoundsHold) {
  const Vec3 lo(-1.0, -0.5, -0.25), hi(1.0, 0.5, 0.25);
  const TriangleMesh box = shapes::box(lo, hi, 4);
  const TriangleMesh torus = shapes::torus();
  const double tolerance = 1e-3;
  for (int shape = 0; shape < 2; ++shape) {
    const TriangleMesh& mesh = shape == 0 ? box : torus;
    const SignedDistanceField f(mesh, withTolerance(tolerance));
    const double D = f.meshBounds().diagonal().norm();
    SCOPED_TRACE(shape == 0 ? "box" : "torus");
    // Cells are cubes even on the elongated box: the domain is a whole number of root cubes
    // per axis, and covers the padded box.
    const Vec3 sizes = f.domain().sizes();
    const double root = f.stats().rootCellSize;
    for (int a = 0; a < 3; ++a)
      EXPECT_NEAR(sizes[a], f.stats().rootCells[a] * root, 1e-12 * root);
    if (shape == 0) {
      EXPECT_GT(f.stats().rootCells[0], f.stats().rootCells[2]);
    }
    const double pad = 0.1 * f.meshBounds().sizes().maxCoeff();
    EXPECT_TRUE(f.domain().contains(Box3(f.meshBounds().min().array() - pad, f.meshBounds().max().array() + pad)));

    // Where the distance is smooth (the box's medial planes meet its edges,
    // and outside, the distance is only C1 at an edge: there errorBound() is
    // what holds), within the allowance tolerance * D + farFieldSlope * |d|.
    std::vector<Vec3> near;
    for (const Vec3& p : nearSurface(mesh, 6000, 0.01 * D, 4)) {
      if (shape == 0) {
        Vec3 depth = (p - lo).cwiseMin(hi - p); // signed distances to the three slabs' nearer faces
        std::sort(depth.data(), depth.data() + 3);
        if (depth[1] < 0.05 * D || depth[1] - depth[0] < 0.05 * D)
          continue; // near an edge, or near a medial plane
      }
      near.push_back(p);
    }
    ASSERT_GT(near.size(), 1000u);
    checkAgainstExact(f, near, 0.0);
    double meshError = 0.0, worst = 0.0;
    if (shape == 1)
      for (const Vec3& v : nearSurface(mesh, 20000, 0.0, 9))
        meshError = std::max(meshError, std::abs(torusDistance(v)));
    const SdfOptions defaults;
    for (const Vec3& p : near) {
      const double exact = f.exactSignedDistance(p);
      const double allowance = tolerance * D + defaults.farFieldSlope * std::abs(exact);
      worst = std::max(worst, std::abs(f.value(p) - exact) / allowance);
      // Against the analytic shape (the box mesh is exact; the torus mesh approximates it).
      const double a = shape == 0 ? boxDistance(p, lo, hi) : torusDistance(p);
      EXPECT_LE(std::abs(f.value(p) - a), allowance + 1.05 * meshError) << p.transpose();
    }
    EXPECT_LE(worst, 1.0);
    // The bound everywhere in the domain.
    checkAgainstExact(f, randomPoints(f.domain(), 20000, 5), 0.0);
  }
}

TEST(SignedDistanceField, GradientIsUnitAwayFromTheMedialAxis) {
  const TriangleMesh sphere = shapes::sphere(1.0, 5);
  const SignedDistanceField f(sphere, withTolerance(1e-3));
  RandomStream rng(6, 0);
  double worstNorm = 0.0, worstDirection = 0.0;
  for (int i = 0; i < 5000; ++i) {
    Vec3 dir(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    if (dir.squaredNorm() < 1e-6)
      continue;
    dir.normalize();
    const double r = i % 2 ? rng.uniform(0.5, 0.97) : rng.uniform(1.03, 1.5);
    Vec3 g;
    f.value(r * dir, g);
    worstNorm = std::max(worstNorm, std::abs(g.norm() - 1.0));
    worstDirection = std::max(worstDirection, (g.normalized() - dir).norm());
  }
  EXPECT_LT(worstNorm, 0.05);
  EXPECT_LT(worstDirection, 0.05);
}

TEST(SignedDistanceField, SignCorrectOnADenseGrid) {
  const TriangleMesh torus = shapes::torus();
  const SignedDistanceField f(torus, withTolerance(1e-3));
  const Box3& dom = f.domain();
  const int n = 48;
  std::size_t undecided = 0;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      for (int k = 0; k <= n; ++k) {
        const Vec3 t(double(i) / n, double(j) / n, double(k) / n);
        const Vec3 p = dom.min() + t.cwiseProduct(dom.sizes());
        const bool inside = f.exactInside(p);
        const double exact = f.exactSignedDistance(p);
        ASSERT_EQ(inside, exact < 0.0) << p.transpose();
        // The robust sign against the analytic torus, away from the polygonal approximation.
        if (std::abs(torusDistance(p)) > 5e-3) {
          ASSERT_EQ(inside, torusDistance(p) < 0.0) << p.transpose();
        }
        double bound = 0.0;
        const double v = f.valueAndBound(p, bound);
        if (std::abs(exact) > bound)
          ASSERT_EQ(v < 0.0, inside) << p.transpose();
        else
          ++undecided;
      }
  EXPECT_LT(undecided, std::size_t(n * n * n / 8)); // the bound is tight enough to decide most points
}

TEST(SignedDistanceField, SaveLoadRoundTripIsBitIdentical) {
  const TriangleMesh torus = shapes::torus();
  const SignedDistanceField f(torus, withTolerance(3e-3));
  std::stringstream file;
  f.save(file);
  const std::size_t builds = SignedDistanceField::buildCount();
  const SignedDistanceField g = SignedDistanceField::load(file, torus);
  EXPECT_EQ(SignedDistanceField::buildCount(), builds); // a load is not a build
  EXPECT_EQ(g.stats().leaves, f.stats().leaves);
  EXPECT_EQ(g.stats().coefficients, f.stats().coefficients);
  EXPECT_EQ(g.stats().sign, f.stats().sign);
  EXPECT_EQ(g.meshHash(), hashMesh(torus));
  EXPECT_TRUE(g.domain().isApprox(f.domain(), 0.0));
  for (const Vec3& p : randomPoints(f.domain(), 5000, 7)) {
    Vec3 gf, gg;
    EXPECT_EQ(f.value(p, gf), g.value(p, gg));
    EXPECT_EQ(gf, gg);
    EXPECT_EQ(f.errorBound(p), g.errorBound(p));
    EXPECT_EQ(f.exactSignedDistance(p), g.exactSignedDistance(p));
  }
  // Saving the loaded field gives the same bytes.
  std::stringstream again;
  g.save(again);
  EXPECT_EQ(again.str(), file.str());
}

TEST(SignedDistanceField, LoadRejectsOtherMeshesAndBadFiles) {
  const TriangleMesh torus = shapes::torus();
  const SignedDistanceField f(torus, withTolerance(3e-2));
  std::stringstream file;
  f.save(file);
  const std::string bytes = file.str();

  TriangleMesh moved = torus;
  moved.vertices[0].x() += 1e-12;
  std::stringstream a(bytes);
  EXPECT_THROW(SignedDistanceField::load(a, moved), InvalidInput);
  std::stringstream b(bytes);
  EXPECT_THROW(SignedDistanceField::load(b, shapes::sphere()), InvalidInput);

  std::string badMagic = bytes;
  badMagic[0] = 'X';
  std::stringstream c(badMagic);
  EXPECT_THROW(SignedDistanceField::load(c, torus), InvalidInput);
  std::string badVersion = bytes;
  badVersion[8] = static_cast<char>(badVersion[8] + 1);
  std::stringstream d(badVersion);
  EXPECT_THROW(SignedDistanceField::load(d, torus), InvalidInput);
  std::stringstream e(bytes.substr(0, bytes.size() / 2));
  EXPECT_THROW(SignedDistanceField::load(e, torus), InvalidInput);
  std::stringstream ok(bytes);
  EXPECT_NO_THROW(SignedDistanceField::load(ok, torus));
}

TEST(SignedDistanceField, ExactFieldAnswersExactlyWithoutAnOctree) {
  const TriangleMesh torus = shapes::torus();
  const SignedDistanceField f(torus, withTolerance(0.0));
  EXPECT_TRUE(f.isExact());
  EXPECT_EQ(f.stats().leaves, 0u);
  EXPECT_EQ(f.stats().coefficients, 0u);
  EXPECT_EQ(f.stats().distanceQueries, 0u);
  EXPECT_FALSE(f.stats().signJumpsOffSurface);
  EXPECT_EQ(f.stats().sign, SignMethod::PseudoNormal);
  // The domain is the padded box an octree would cover.
  const double longest = f.meshBounds().sizes().maxCoeff();
  EXPECT_TRUE(f.domain().min().isApprox(f.meshBounds().min() - Vec3::Constant(0.1 * longest), 1e-12));
  for (const Vec3& p : randomPoints(f.domain(), 3000, 31)) {
    double bound = -1.0;
    Vec3 g;
    const double e = f.exactSignedDistance(p);
    EXPECT_EQ(f.valueAndBound(p, bound), e);
    EXPECT_EQ(bound, 0.0);
    EXPECT_EQ(f.errorBound(p), 0.0);
    EXPECT_EQ(f.value(p, g), e);
    EXPECT_NEAR(f.value(p), torusDistance(p), 2e-2); // the mesh approximates the analytic torus
    if (std::abs(e) > 1e-6) {
      EXPECT_NEAR(g.norm(), 1.0, 1e-9);
    }
  }
  // Save and load keep it exact.
  std::stringstream file;
  f.save(file);
  const SignedDistanceField g = SignedDistanceField::load(file, torus);
  EXPECT_TRUE(g.isExact());
  for (const Vec3& p : randomPoints(f.domain(), 500, 32))
    EXPECT_EQ(g.value(p), f.value(p));
  std::stringstream again;
  g.save(again);
  EXPECT_EQ(again.str(), file.str());
}

TEST(SignedDistanceField, ExactFieldKnowsWhenItsSignJumpsOffTheSurface) {
  TriangleMesh open = shapes::sphere(1.0, 3);
  open.triangles.resize(open.triangles.size() - 4);
  const MeshReport report = validateMesh(open);
  ASSERT_GT(report.unbalancedEdges, 0u);
  const SignedDistanceField f(open, withTolerance(0.0));
  EXPECT_EQ(f.stats().sign, SignMethod::WindingNumber);
  EXPECT_TRUE(f.stats().signJumpsOffSurface);
  EXPECT_TRUE(f.exactInside(Vec3(0, 0, 0)));
  // Closed but crossing itself: winding-number sign, constant off the surface.
  const TriangleMesh both = leaven::testing::joined(shapes::box(Vec3(-1, -0.5, -0.5), Vec3(0.3, 0.5, 0.5), 2),
                                                    shapes::box(Vec3(-0.3, -0.35, -0.4), Vec3(1, 0.45, 0.6), 2));
  EXPECT_EQ(validateMesh(both).unbalancedEdges, 0u);
  const SignedDistanceField g(both, withTolerance(0.0));
  EXPECT_EQ(g.stats().sign, SignMethod::WindingNumber);
  EXPECT_FALSE(g.stats().signJumpsOffSurface);
  EXPECT_TRUE(g.value(Vec3(-0.15, 0, 0.54)) < 0.0); // inside only the second box, nearest to the first's face
}

TEST(SignedDistanceField, OpenMeshGetsTheWindingNumberSign) {
  // A sphere with a cap of triangles around the +z pole removed.
  TriangleMesh open = shapes::sphere(1.0, 4);
  std::vector<TriangleMesh::Triangle> kept;
  for (std::size_t t = 0; t < open.triangles.size(); ++t) {
    const Vec3 c = (open.corner(t, 0) + open.corner(t, 1) + open.corner(t, 2)) / 3.0;
    if (c.z() < 0.94)
      kept.push_back(open.triangles[t]);
  }
  ASSERT_LT(kept.size(), open.triangles.size());
  open.triangles = kept;
  ASSERT_FALSE(validateMesh(open).isCleanClosed());

  const SignedDistanceField f(open, withTolerance(2e-3));
  EXPECT_EQ(f.stats().sign, SignMethod::WindingNumber);
  EXPECT_GT(f.stats().suspectTriangles, 0u);
  const WindingNumber reference(open);
  std::size_t wrong = 0, count = 0;
  for (const Vec3& p : randomPoints(f.domain(), 4000, 8)) {
    const double r = p.norm();
    if (std::abs(r - 1.0) < 0.02)
      continue;
    ++count;
    // Deep inside and outside are unambiguous, including just under the hole.
    const bool inside = f.exactInside(p);
    if (r < 0.9 || r > 1.1) {
      EXPECT_EQ(inside, r < 1.0) << p.transpose();
    }
    wrong += inside != (reference.exact(p) >= 0.5);
    double bound = 0.0;
    const double v = f.valueAndBound(p, bound);
    const double e = f.exactSignedDistance(p);
    EXPECT_LE(std::abs(v - e), bound) << p.transpose();
  }
  EXPECT_LE(wrong, count / 500);                // the fast winding number agrees with the brute-force one
  EXPECT_TRUE(f.exactInside(Vec3(0, 0, 0.9)));  // under the hole
  EXPECT_FALSE(f.exactInside(Vec3(0, 0, 1.1))); // above it
}

TEST(SignedDistanceField, SelfIntersectingMeshGetsTheWindingNumberSign) {
  // Two interpenetrating boxes in one closed, consistently oriented mesh: inside is their union.
  const Vec3 aLo(-1, -0.5, -0.5), aHi(0.3, 0.5, 0.5), bLo(-0.3, -0.35, -0.4), bHi(1, 0.45, 0.6);
  const TriangleMesh both = leaven::testing::joined(shapes::box(aLo, aHi, 2), shapes::box(bLo, bHi, 2));
  const SignedDistanceField f(both, withTolerance(2e-3));
  EXPECT_EQ(f.stats().sign, SignMethod::WindingNumber);
  EXPECT_EQ(f.stats().suspectTriangles, validateMesh(both).selfIntersecting.size());
  EXPECT_GT(f.stats().suspectTriangles, 0u);
  // (-0.15, 0, 0.54) is inside only b, nearest to a's top face (its pseudonormal says outside).
  for (const Vec3& p :
       {Vec3(0, 0, 0), Vec3(0.2, 0.4, 0.45), Vec3(-0.7, 0, 0), Vec3(-0.15, 0, 0.54), Vec3(0.7, 0, 0),
        Vec3(0.5, 0.1, 0.55), Vec3(0, 0.8, 0), Vec3(0.6, 0.48, 0), Vec3(-0.5, 0, 0.56), Vec3(1.1, 0, 0)}) {
    const bool inside = boxDistance(p, aLo, aHi) < 0.0 || boxDistance(p, bLo, bHi) < 0.0;
    EXPECT_EQ(f.exactInside(p), inside) << p.transpose();
    EXPECT_EQ(f.value(p) < 0.0, inside) << p.transpose();
  }
  // Random points away from every face: the field's sign is the union's.
  std::size_t checked = 0;
  for (const Vec3& p : randomPoints(f.domain(), 4000, 21)) {
    const double a = boxDistance(p, aLo, aHi), b = boxDistance(p, bLo, bHi);
    if (std::abs(f.exactSignedDistance(p)) < 0.01)
      continue;
    ++checked;
    EXPECT_EQ(f.value(p) < 0.0, a < 0.0 || b < 0.0) << p.transpose();
  }
  EXPECT_GT(checked, 3000u);
}

TEST(SignedDistanceField, InwardWoundMeshIsStillNegativeInside) {
  TriangleMesh flipped = shapes::sphere(1.0, 3);
  for (auto& t : flipped.triangles)
    std::swap(t[1], t[2]);
  const SignedDistanceField f(flipped, withTolerance(3e-3));
  EXPECT_TRUE(f.exactInside(Vec3(0.1, 0.2, 0.3)));
  EXPECT_LT(f.value(Vec3(0.1, 0.2, 0.3)), 0.0);
  EXPECT_GT(f.value(Vec3(1.2, 0.0, 0.0)), 0.0);
  // The winding-number path agrees.
  SdfOptions o = withTolerance(3e-3);
  o.sign = SignChoice::WindingNumber;
  const SignedDistanceField g(flipped, o);
  EXPECT_EQ(g.stats().sign, SignMethod::WindingNumber);
  EXPECT_TRUE(g.exactInside(Vec3(0.1, 0.2, 0.3)));
  EXPECT_FALSE(g.exactInside(Vec3(1.2, 0.0, 0.0)));
}

TEST(SignedDistanceField, SameFieldForOneAndTwoThreads) {
  const TriangleMesh torus = shapes::torus();
  SdfOptions one = withTolerance(1e-3), two = one;
  one.threads = 1;
  two.threads = 2;
  const SignedDistanceField a(torus, one), b(torus, two);
  EXPECT_EQ(a.stats().leaves, b.stats().leaves);
  EXPECT_EQ(a.stats().coefficients, b.stats().coefficients);
  EXPECT_EQ(a.stats().distanceQueries, b.stats().distanceQueries);
  const auto points = randomPoints(a.domain(), 5000, 10);
  std::vector<double> va, vb;
  a.values(points, va);
  b.values(points, vb);
  for (std::size_t i = 0; i < points.size(); ++i) {
    ASSERT_EQ(va[i], vb[i]);
    ASSERT_EQ(a.errorBound(points[i]), b.errorBound(points[i]));
    ASSERT_EQ(va[i], a.value(points[i])); // the batch query equals the single one
  }
}

TEST(SignedDistanceField, BuildCountIncrementsOncePerBuild) {
  const TriangleMesh sphere = shapes::sphere(1.0, 2);
  const std::size_t before = SignedDistanceField::buildCount();
  const SignedDistanceField f(sphere, withTolerance(1e-2));
  EXPECT_EQ(SignedDistanceField::buildCount(), before + 1);
  f.value(Vec3::Zero());
  f.exactSignedDistance(Vec3::Zero());
  // Non-finite points: NaN values, no bound, not inside.
  const Vec3 bad(NAN, 0.0, 0.0);
  EXPECT_TRUE(std::isnan(f.value(bad)));
  EXPECT_TRUE(std::isnan(f.exactSignedDistance(bad)));
  EXPECT_TRUE(std::isinf(f.errorBound(bad)));
  EXPECT_FALSE(f.exactInside(bad));
  // Outside the domain the value is exact and the bound zero.
  const Vec3 far(10.0, 0.0, 0.0);
  EXPECT_EQ(f.value(far), f.exactSignedDistance(far));
  EXPECT_EQ(f.errorBound(far), 0.0);
  const SignedDistanceField moved = SignedDistanceField(sphere, withTolerance(2e-2));
  EXPECT_EQ(SignedDistanceField::buildCount(), before + 2);
}

TEST(SignedDistanceField, ContinuityRemovesSeams) {
  const TriangleMesh torus = shapes::torus();
  SdfOptions off = withTolerance(1e-3);
  off.continuity = false;
  const SignedDistanceField smooth(torus, withTolerance(1e-3)), raw(torus, off);
  EXPECT_GT(smooth.stats().continuityIterations, 0);
  EXPECT_LT(smooth.stats().jumpAfter, 0.3 * smooth.stats().jumpBefore);
  // The largest jump over tiny steps along random segments near the surface.
  auto worstStep = [&](const SignedDistanceField& f) {
    RandomStream rng(11, 0);
    double worst = 0.0;
    const double step = 1e-4;
    for (const Vec3& start : nearSurface(torus, 300, 0.05, 12)) {
      Vec3 dir(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
      dir.normalize();
      double previous = f.value(start);
      for (int s = 1; s <= 1000; ++s) {
        const double v = f.value(start + s * step * dir);
        worst = std::max(worst, std::abs(v - previous) - 1.2 * step);
        previous = v;
      }
    }
    return worst;
  };
  const double withPost = worstStep(smooth), without = worstStep(raw);
  EXPECT_LT(withPost, 0.5 * without);
  EXPECT_LT(withPost, 1e-3 * smooth.meshBounds().diagonal().norm());
}

TEST(SignedDistanceField, OptionsAreCheckedAndAbortWorks) {
  const TriangleMesh sphere = shapes::sphere(1.0, 2);
  for (auto change : std::vector<void (*)(SdfOptions&)>{
           [](SdfOptions& o) { o.tolerance = -1e-3; }, [](SdfOptions& o) { o.tolerance = NAN; },
           [](SdfOptions& o) { o.maximumDepth = -1; }, [](SdfOptions& o) { o.maximumDepth = 17; },
           [](SdfOptions& o) { o.maximumDegree = 0; }, [](SdfOptions& o) { o.maximumDegree = 11; },
           [](SdfOptions& o) { o.initialDegree = 7; }, [](SdfOptions& o) { o.padding = -0.1; },
           [](SdfOptions& o) { o.maximumCoefficients = 0; }, [](SdfOptions& o) { o.boundSafety = 0.5; }}) {
    SdfOptions o;
    change(o);
    EXPECT_THROW(SignedDistanceField(sphere, o), InvalidInput);
  }
  EXPECT_THROW(SignedDistanceField(TriangleMesh{}, SdfOptions{}), InvalidInput);

  std::vector<double> reported;
  const SignedDistanceField f(sphere, withTolerance(1e-3), Progress([&](double x) {
                                reported.push_back(x);
                                return true;
                              }));
  ASSERT_FALSE(reported.empty());
  EXPECT_DOUBLE_EQ(reported.back(), 1.0);
  for (std::size_t i = 1; i < reported.size(); ++i)
    EXPECT_GE(reported[i], reported[i - 1] - 1e-12);
  int calls = 0;
  EXPECT_THROW(SignedDistanceField(sphere, withTolerance(1e-3), Progress([&](double) { return ++calls < 3; })),
               Aborted);
}

TEST(SignedDistanceField, BudgetAndDepthLimitsAreRespected) {
  const TriangleMesh torus = shapes::torus();
  SdfOptions o = withTolerance(1e-5);
  o.maximumCoefficients = 5000;
  const SignedDistanceField budget(torus, o);
  EXPECT_TRUE(budget.stats().budgetReached);
  EXPECT_LE(budget.stats().coefficients, 5000u);
  o = withTolerance(1e-5);
  o.maximumDepth = 2;
  o.maximumDegree = 3;
  const SignedDistanceField shallow(torus, o);
  EXPECT_LE(shallow.stats().depthReached, 2);
  EXPECT_EQ(shallow.stats().degreeHistogram.size(), 4u);
  EXPECT_GT(shallow.stats().leavesAboveTarget, 0u);
  // The bound still holds on a coarse field.
  checkAgainstExact(shallow, randomPoints(shallow.domain(), 5000, 13), 0.0);
}

TEST(SignedDistanceField, RealMeshBoundsHold) {
  const std::string path = leaven::testing::sharedMesh("bunny.obj");
  if (path.empty())
    GTEST_SKIP() << "shared meshes absent";
  const TriangleMesh bunny = prepareMesh(readMesh(path), normalisedPreparation()).mesh;
  const SignedDistanceField f(bunny, withTolerance(1e-3));
  EXPECT_EQ(f.stats().sign, SignMethod::PseudoNormal);
  const double D = f.meshBounds().diagonal().norm();
  checkAgainstExact(f, randomPoints(f.domain(), 10000, 14), 0.0);
  const double worst = checkAgainstExact(f, nearSurface(bunny, 10000, 0.02 * D, 15), 0.02 * D);
  EXPECT_LT(worst, 10e-3 * D);
}

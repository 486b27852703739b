// Core foundation: mesh type and validation, preparation, exact distance,
// random streams, parallel loops.
#include "TestUtilities.h"
#include "distance/MeshDistance.h"
#include "mesh/MeshPreparation.h"
#include "mesh/Shapes.h"
#include "mesh/TriangleMesh.h"
#include "sampling/BallCover.h"
#include "sampling/PoissonGrid.h"
#include "support/Errors.h"
#include "support/Parallel.h"
#include "support/RadixSort.h"
#include "support/RandomStream.h"
#include "support/Uninitialized.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <algorithm>
#include <atomic>
#include <cmath>

using namespace leaven;

TEST(TriangleMesh, FromArraysChecksIndicesAndCoordinates) {
  const double xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const std::int64_t good[] = {0, 1, 2};
  const std::int64_t bad[] = {0, 1, 3};
  EXPECT_EQ(TriangleMesh::fromArrays(xyz, 3, good, 1).triangles.size(), 1u);
  EXPECT_THROW(TriangleMesh::fromArrays(xyz, 3, bad, 1), InvalidInput);
  const double nan[] = {0, 0, 0, 1, 0, NAN, 0, 1, 0};
  EXPECT_THROW(TriangleMesh::fromArrays(nan, 3, good, 1), InvalidInput);
}

TEST(MeshReport, ClosedShapesAreCleanWithTheRightVolume) {
  const MeshReport box = validateMesh(shapes::box({-1, -1, -1}, {1, 1, 1}, 3));
  EXPECT_TRUE(box.isCleanClosed()) << box.summary();
  EXPECT_NEAR(box.signedVolume, 8.0, 1e-12);
  EXPECT_NEAR(box.area, 24.0, 1e-12);

  const MeshReport sphere = validateMesh(shapes::sphere(1.0, 4));
  EXPECT_TRUE(sphere.isCleanClosed()) << sphere.summary();
  EXPECT_NEAR(sphere.signedVolume, 4.0 / 3.0 * M_PI, 0.02);

  const MeshReport torus = validateMesh(shapes::torus(1.0, 0.25, 64, 32));
  EXPECT_TRUE(torus.isCleanClosed()) << torus.summary();
  EXPECT_NEAR(torus.signedVolume, 2 * M_PI * M_PI * 1.0 * 0.25 * 0.25, 0.01);
  EXPECT_FALSE(torus.woundInward());
}

TEST(MeshReport, FindsDefects) {
  TriangleMesh m = shapes::sphere(1.0, 2);
  // Inward winding: flip every triangle.
  TriangleMesh flipped = m;
  for (auto& t : flipped.triangles)
    std::swap(t[1], t[2]);
  EXPECT_TRUE(validateMesh(flipped).woundInward());

  // Open: remove one triangle -> three boundary edges.
  TriangleMesh open = m;
  open.triangles.pop_back();
  MeshReport r = validateMesh(open);
  EXPECT_FALSE(r.closed);
  EXPECT_EQ(r.boundaryEdges, 3u);
  EXPECT_EQ(r.unbalancedEdges, 3u);
  EXPECT_EQ(validateMesh(m).unbalancedEdges, 0u);

  // Duplicate + one flipped triangle: non-manifold and inconsistent.
  TriangleMesh dup = m;
  dup.triangles.push_back(m.triangles[0]);
  r = validateMesh(dup);
  EXPECT_EQ(r.duplicateTriangles, 1u);
  EXPECT_EQ(r.nonManifoldEdges, 3u);
  EXPECT_EQ(r.unbalancedEdges, 3u); // three traversals in one direction, two in the other
  EXPECT_FALSE(r.isCleanClosed());
  // A reversed and a straight copy of one triangle: the traversals cancel (a cycle), non-manifold as it is.
  TriangleMesh pair = dup;
  std::swap(pair.triangles.back()[1], pair.triangles.back()[2]);
  pair.triangles.push_back(m.triangles[0]);
  EXPECT_EQ(validateMesh(pair).unbalancedEdges, 0u);

  TriangleMesh one = m;
  std::swap(one.triangles[5][1], one.triangles[5][2]);
  r = validateMesh(one);
  EXPECT_TRUE(r.closed);
  EXPECT_FALSE(r.consistentlyOriented);
  EXPECT_EQ(r.inconsistentEdges, 3u);
  EXPECT_EQ(r.unbalancedEdges, 3u);

  TriangleMesh degenerate = m;
  degenerate.triangles.push_back({0, 0, 1});
  EXPECT_EQ(validateMesh(degenerate).degenerateTriangles, 1u);
}

TEST(MeshReport, FindsSelfIntersections) {
  const TriangleMesh a = shapes::box({-1, -0.5, -0.5}, {0.3, 0.5, 0.5}, 2);
  EXPECT_TRUE(validateMesh(leaven::testing::joined(a, shapes::box({2, 0, 0}, {3, 1, 1}))).isCleanClosed());

  // Two interpenetrating boxes: closed and consistent, but not clean.
  const TriangleMesh both = leaven::testing::joined(a, shapes::box({-0.3, -0.35, -0.4}, {1, 0.45, 0.6}, 2));
  MeshReport r = validateMesh(both);
  EXPECT_TRUE(r.closed && r.consistentlyOriented);
  EXPECT_FALSE(r.selfIntersecting.empty());
  EXPECT_FALSE(r.isCleanClosed());
  EXPECT_NE(r.summary().find("self-intersecting"), std::string::npos) << r.summary();
  for (std::int32_t t : r.selfIntersecting) {
    // Only faces on planes that cross the other box: a's x = 0.3 and z = 0.5, the other's x = -0.3, y = -0.35,
    // y = 0.45 and z = -0.4.
    const Vec3 c = (both.corner(t, 0) + both.corner(t, 1) + both.corner(t, 2)) / 3.0;
    const bool first = t < static_cast<std::int32_t>(a.triangles.size());
    auto on = [&](int axis, double x) { return std::abs(c[axis] - x) < 1e-12; };
    EXPECT_TRUE(first ? on(0, 0.3) || on(2, 0.5) : on(0, -0.3) || on(1, -0.35) || on(1, 0.45) || on(2, -0.4))
        << c.transpose();
  }

  // Two boxes sharing one corner vertex (a non-manifold vertex, no face graph):
  // the faces that touch at it count.
  const TriangleMesh low = shapes::box({-1, -1, -1}, {0, 0, 0}), high = shapes::box({0, 0, 0}, {1, 1, 1});
  TriangleMesh pinched = leaven::testing::joined(low, high);
  auto origin = [](const TriangleMesh& m) {
    return static_cast<std::int32_t>(std::find(m.vertices.begin(), m.vertices.end(), Vec3::Zero()) -
                                     m.vertices.begin());
  };
  const std::int32_t shared = origin(low), replaced = static_cast<std::int32_t>(low.vertices.size()) + origin(high);
  for (auto& t : pinched.triangles)
    std::replace(t.begin(), t.end(), replaced, shared);
  r = validateMesh(pinched);
  EXPECT_TRUE(r.closed && r.consistentlyOriented);
  EXPECT_FALSE(r.selfIntersecting.empty());
}

TEST(MeshPreparation, AutomaticLengthFollowsTheLongestSide) {
  const Box3 box(Vec3(10, 20, 30), Vec3(14, 22, 31));
  EXPECT_DOUBLE_EQ(resolveLength(0.0, box, "Radius"), kAutomaticLengthFraction * 4.0);
  EXPECT_DOUBLE_EQ(resolveLength(0.25, box, "Radius"), 0.25);
  for (double bad : {-1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    try {
      resolveLength(bad, box, "Radius");
      ADD_FAILURE() << "no error for " << bad;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("Radius must be positive, or 0 for automatic"), std::string::npos)
          << e.what();
    }
  }
  EXPECT_THROW(resolveLength(0.0, Box3(Vec3::Ones(), Vec3::Ones()), "Radius"), InvalidInput);
  AxisAlignedMap map;
  map.scale = Vec3(2, 3, 4);
  map.translation = Vec3(1, 1, 1);
  const Box3 mapped = mapBox(box, map);
  EXPECT_TRUE(mapped.min().isApprox(Vec3(21, 61, 121)));
  EXPECT_TRUE(mapped.max().isApprox(Vec3(29, 67, 125)));
}

TEST(MeshPreparation, NormalisesAndScales) {
  const TriangleMesh m = shapes::box({10, 20, 30}, {14, 22, 31});
  PreparationOptions o;
  EXPECT_FALSE(o.normalize); // by default lengths stay in the input's units
  o.normalize = true;
  PreparedMesh p = prepareMesh(m, o);
  const Box3 b = p.mesh.bounds();
  EXPECT_NEAR(b.sizes().maxCoeff(), 1.0, 1e-12);
  EXPECT_NEAR(b.center().norm(), 0.0, 1e-12);
  EXPECT_NEAR(b.sizes().y(), 0.5, 1e-12);

  o.scale = Vec3(2, 3, 4);
  p = prepareMesh(m, o);
  EXPECT_NEAR(p.mesh.bounds().sizes().x(), 2.0, 1e-12);
  EXPECT_NEAR(p.mesh.bounds().sizes().y(), 1.5, 1e-12);
  EXPECT_NEAR(p.mesh.bounds().sizes().z(), 1.0, 1e-12);
  for (std::size_t i = 0; i < m.vertices.size(); ++i)
    EXPECT_LT((p.toPrepared.invert(p.mesh.vertices[i]) - m.vertices[i]).norm(), 1e-12);

  o.normalize = false;
  o.scale = Vec3::Ones();
  p = prepareMesh(m, o);
  EXPECT_EQ(p.mesh.vertices, m.vertices);

  o.scale = Vec3(1, 0, 1);
  EXPECT_THROW(prepareMesh(m, o), InvalidInput);
  EXPECT_THROW(prepareMesh(TriangleMesh{}, PreparationOptions{}), InvalidInput);
}

TEST(MeshDistance, ExactOnABoxAndThreadSafe) {
  const MeshDistance dist(shapes::box({-1, -1, -1}, {1, 1, 1}, 2));
  EXPECT_NEAR(dist.distance({0, 0, 0}), 1.0, 1e-12);
  EXPECT_NEAR(dist.distance({3, 0, 0}), 2.0, 1e-12);
  EXPECT_NEAR(dist.distance({2, 2, 0}), std::sqrt(2.0), 1e-12);
  const auto c = dist.closest({0.2, 0.3, 5});
  EXPECT_LT((c.point - Vec3(0.2, 0.3, 1)).norm(), 1e-12);
  EXPECT_GE(c.triangle, 0);
  EXPECT_LT((dist.closest({0.2, 0.3, 4.9}, c).point - Vec3(0.2, 0.3, 1)).norm(), 1e-12);

  // Many threads at once give the serial answers.
  std::vector<Vec3> q(20000);
  RandomStream rng(7, 0);
  for (Vec3& p : q)
    p = Vec3(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3));
  std::vector<double> serial(q.size()), parallel(q.size());
  for (std::size_t i = 0; i < q.size(); ++i)
    serial[i] = dist.distance(q[i]);
  withThreads(2, [&] {
    parallelFor(0, q.size(), [&](std::size_t a, std::size_t b) {
      for (std::size_t i = a; i < b; ++i)
        parallel[i] = dist.distance(q[i]);
    });
  });
  EXPECT_EQ(serial, parallel);
  EXPECT_THROW(MeshDistance(TriangleMesh{}), InvalidInput);
}

TEST(MeshDistance, ClosestAgreesWithCgalAndAnyWithinSeesWholeParts) {
  // A torus (many ties on its symmetry planes) and a small sphere apart from it.
  const TriangleMesh mesh = leaven::testing::joined(shapes::torus(), shapes::sphere(0.05, 2, Vec3(0, 0.8, 0)));
  const MeshDistance dist(mesh);
  RandomStream rng(8, 0);
  MeshDistance::Closest previous = dist.closest(Vec3::Zero());
  for (int i = 0; i < 5000; ++i) {
    const Vec3 p(rng.uniform(-1.5, 1.5), rng.uniform(-1, 1), rng.uniform(-1.5, 1.5));
    const double d = dist.distance(p); // CGAL's own search
    for (const auto& c : {dist.closest(p), dist.closest(p, previous)}) {
      EXPECT_NEAR(std::sqrt(c.squaredDistance), d, 1e-14) << p.transpose();
      EXPECT_NEAR((c.point - p).squaredNorm(), c.squaredDistance, 1e-14);
      previous = c;
    }
    EXPECT_EQ(dist.anyWithin(p, 1.01 * d), true);
    EXPECT_EQ(dist.anyWithin(p, 0.99 * d), false);
  }
  // The whole sphere lies inside a ball around its centre that reaches no other triangle.
  EXPECT_TRUE(dist.anyWithin(Vec3(0, 0.8, 0), 0.2));
  EXPECT_FALSE(dist.anyWithin(Vec3(0, 0.8, 0), 0.04));
}

TEST(RandomStream, CounterBasedAndUniform) {
  RandomStream a(42, 7), b(42, 7), c(42, 8), d(43, 7);
  const auto x = a.bits();
  EXPECT_EQ(x, b.bits());
  EXPECT_NE(x, c.bits());
  EXPECT_NE(x, d.bits());
  RandomStream skip(42, 7);
  skip.discard(10);
  RandomStream walk(42, 7);
  for (int i = 0; i < 10; ++i)
    walk.bits();
  EXPECT_EQ(skip.bits(), walk.bits());

  RandomStream u(1, 2);
  double sum = 0, lo = 1, hi = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double v = u.uniform();
    ASSERT_GE(v, 0.0);
    ASSERT_LT(v, 1.0);
    sum += v;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  EXPECT_NEAR(sum / n, 0.5, 0.005);
  EXPECT_LT(lo, 1e-4);
  EXPECT_GT(hi, 1 - 1e-4);
  for (int i = 0; i < 1000; ++i)
    ASSERT_LT(u.below(3), 3u);
}

TEST(Parallel, ThreadCountsAndCoverage) {
  EXPECT_GE(effectiveThreadCount(0), 1);
  EXPECT_EQ(effectiveThreadCount(1), 1);
  for (int threads : {1, 2}) {
    std::vector<std::atomic<int>> hits(10000);
    withThreads(threads, [&] {
      parallelFor(0, hits.size(), [&](std::size_t a, std::size_t b) {
        for (std::size_t i = a; i < b; ++i)
          ++hits[i];
      });
    });
    for (auto& h : hits)
      ASSERT_EQ(h.load(), 1);
  }
  int reports = 0;
  const Progress stop([&](double) { return ++reports < 3; });
  EXPECT_THROW(parallelForWithProgress(
                   100, [](std::size_t, std::size_t) {}, stop),
               Aborted);
  EXPECT_EQ(reports, 3);
}

TEST(BufferVector, FillsWhatIsGivenAndKeepsContents) {
  BufferVector<int> sevens(5, 7); // a value given: it is used
  EXPECT_EQ(std::count(sevens.begin(), sevens.end(), 7), 5);
  BufferVector<std::uint64_t> v(1000); // none given: left unset, written next
  for (std::size_t i = 0; i < v.size(); ++i)
    v[i] = i * i;
  v.resize(5000);
  v.push_back(42);
  for (std::size_t i = 0; i < 1000; i += 37)
    ASSERT_EQ(v[i], i * i);
  EXPECT_EQ(v.back(), 42u);
  EXPECT_EQ(v.size(), 5001u);
}

TEST(PoissonGrid, BricksAddedLaterKeepSamplesAndSeeTheirNeighbours) {
  const double d = 0.1;
  PoissonGrid grid(Box3(Vec3::Zero(), Vec3::Ones()), d);
  auto cellOf = [&](const Vec3& p) {
    const auto c = grid.cellCoordinates(p);
    return std::pair{PoissonGrid::brickKeyOf(c), PoissonGrid::localOf(c)};
  };
  const Vec3 a(0.30, 0.30, 0.30), b(0.30 + 0.9 * d, 0.30, 0.30), far(0.8, 0.8, 0.8);
  const auto [ka, la] = cellOf(a);
  const auto [kb, lb] = cellOf(b);
  const auto [kf, lf] = cellOf(far);
  ASSERT_NE(ka, kb);            // a and b lie in neighbouring bricks
  grid.setBricks({kf, ka, kf}); // any order, duplicates
  EXPECT_EQ(grid.brickCount(), 2u);
  EXPECT_EQ(grid.brickKey(0), std::min(ka, kf)); // the first call numbers in key order
  const PoissonGrid::Cell ca{grid.findBrick(ka), la}, cf{grid.findBrick(kf), lf};
  grid.place(ca, a, 1);
  grid.place(cf, far, 2);
  EXPECT_LT(grid.findBrick(kb), 0);
  auto closer = [&](const Vec3& p) { return [&p, d](const Vec3& q, std::int32_t) { return (q - p).norm() < d; }; };
  // A cell of a brick that does not exist yet still sees its neighbours.
  EXPECT_TRUE(grid.anyNeighbour(kb, lb, closer(b)));

  grid.setBricks({kb, ka}); // one new brick, one old
  ASSERT_EQ(grid.brickCount(), 3u);
  const PoissonGrid::Cell cb{grid.findBrick(kb), lb};
  EXPECT_EQ(cb.brick, 2); // appended: the old bricks keep their numbers and samples
  EXPECT_EQ(grid.findBrick(ka), ca.brick);
  EXPECT_TRUE(grid.occupied(ca));
  EXPECT_EQ(grid.sample(ca), a);
  EXPECT_EQ(grid.tag(cf), 2);
  EXPECT_TRUE(grid.anyNeighbour(cb, closer(b))); // the new brick knows the old one ...
  grid.place(cb, b, 3);
  EXPECT_TRUE(grid.anyNeighbour(ca, closer(a))); // ... and the old one the new
  EXPECT_EQ(grid.sampleCount(), 3u);
  // Output order: by brick key, whatever the numbering.
  std::vector<std::int32_t> tags;
  grid.forEachSample([&](const Vec3&, std::int32_t t) { tags.push_back(t); });
  std::vector<std::pair<std::uint64_t, std::int32_t>> expected{{ka, 1}, {kb, 3}, {kf, 2}};
  std::sort(expected.begin(), expected.end());
  ASSERT_EQ(tags.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_EQ(tags[i], expected[i].second);
  std::vector<std::int32_t> near;
  grid.forEachSampleNear(Box3(a - Vec3::Constant(d), a + Vec3::Constant(d)),
                         [&](const Vec3&, std::int32_t t) { near.push_back(t); });
  std::sort(near.begin(), near.end());
  EXPECT_EQ(near, (std::vector<std::int32_t>{1, 3}));
}

TEST(RadixSort, StableLikeStdStableSortForNarrowAndWideKeys) {
  RandomStream rng(3, 4);
  // 300000 keys make several chunks per pass (the parallel path), on 1 and 2 threads.
  for (const std::size_t n : {std::size_t{20000}, std::size_t{300000}})
    for (const std::uint64_t range :
         {std::uint64_t{1}, std::uint64_t{1000}, std::uint64_t{1} << 20, std::uint64_t{1} << 32, ~std::uint64_t{0}}) {
      std::vector<std::uint64_t> keys(n);
      for (std::uint64_t& k : keys)
        k = range == ~std::uint64_t{0} ? rng.bits() : rng.below(range);
      BufferVector<std::uint32_t> expected(keys.size());
      for (std::size_t i = 0; i < keys.size(); ++i)
        expected[i] = static_cast<std::uint32_t>(i);
      std::stable_sort(expected.begin(), expected.end(),
                       [&](std::uint32_t a, std::uint32_t b) { return keys[a] < keys[b]; });
      for (const int threads : {1, 2}) {
        std::vector<std::uint64_t> sortedKeys;
        const BufferVector<std::uint32_t> order =
            withThreads(threads, [&] { return radixSortedOrder(keys, &sortedKeys); });
        EXPECT_EQ(order, expected) << n << " keys below " << range << ", " << threads << " threads";
        ASSERT_EQ(sortedKeys.size(), n);
        for (std::size_t i = 0; i < n; i += 997)
          ASSERT_EQ(sortedKeys[i], keys[expected[i]]) << i;
      }
    }
  EXPECT_TRUE(radixSortedOrder({}).empty());
}

TEST(BallCover, PairCoversBoxesExactlyAsDenseSamplingSees) {
  // Two balls of radius 1 whose union covers a box neither covers alone, a
  // box with a gap between them, then random pairs: a "covered" verdict must
  // hold at every point of a dense lattice over the box.
  const double r2 = 1.0;
  auto covers = [&](const Box3& box, const Vec3& a, const Vec3& b) {
    std::array<Vec3, 8> corners;
    for (int k = 0; k < 8; ++k)
      corners[k] = box.corner(static_cast<Box3::CornerType>(k));
    return pairCovers(corners, kBoxEdges, a, b,
                      [&](const Vec3& x, int side) { return (x - (side > 0 ? b : a)).squaredNorm() < r2; });
  };
  auto uncoveredPoints = [&](const Box3& box, const Vec3& a, const Vec3& b) {
    int uncovered = 0;
    constexpr int n = 24;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j)
        for (int k = 0; k <= n; ++k) {
          const Vec3 x = box.min() + box.sizes().cwiseProduct(Vec3(i, j, k) / n);
          uncovered += (x - a).squaredNorm() >= r2 && (x - b).squaredNorm() >= r2;
        }
    return uncovered;
  };
  const Box3 box(Vec3(-0.3, -0.3, -0.3), Vec3(0.3, 0.3, 0.3));
  EXPECT_TRUE(covers(box, Vec3(-0.4, 0, 0), Vec3(0.4, 0, 0)));  // neither ball holds the box alone
  EXPECT_FALSE(covers(box, Vec3(-1.1, 0, 0), Vec3(1.1, 0, 0))); // a slab around x = 0 is uncovered
  EXPECT_GT(uncoveredPoints(box, Vec3(-1.1, 0, 0), Vec3(1.1, 0, 0)), 0);
  RandomStream rng(11, 12);
  int covered = 0, open = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Vec3 a(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const Vec3 b(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const bool verdict = covers(box, a, b);
    const int holes = uncoveredPoints(box, a, b);
    if (verdict) {
      EXPECT_EQ(holes, 0) << "trial " << trial;
    }
    (verdict ? covered : open) += 1;
  }
  EXPECT_GT(covered, 20); // both verdicts occur
  EXPECT_GT(open, 20);
}

TEST(BallCover, NearestKeepsTheNearestInOrder) {
  Nearest<3> three;
  EXPECT_FALSE(three.full());
  for (const auto& [item, d2] : {std::pair{0, 5.0}, {1, 3.0}, {2, 4.0}, {3, 3.0}, {4, 9.0}, {5, 0.5}})
    three.offer(item, d2);
  EXPECT_TRUE(three.full());
  EXPECT_EQ(three.item[0], 5);
  EXPECT_EQ(three.item[1], 1); // ties keep the earlier
  EXPECT_EQ(three.item[2], 3);
  EXPECT_EQ(three.distance2[2], 3.0);
  Nearest<2> two;
  two.offer(7, 1.0);
  EXPECT_FALSE(two.full());
  EXPECT_EQ(two.size, 1);
  EXPECT_EQ(two.item[0], 7);
}

// Tests of leaven::VolumeDomain: exact point decisions, conservative box
// classification, the sampling box, the volume and input errors.

#include "domain/VolumeDomain.h"
#include "mesh/Shapes.h"
#include "sdf/SignedDistanceField.h"
#include "support/Errors.h"
#include "support/RandomStream.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

namespace {

using leaven::Box3;
using leaven::SignedDistanceField;
using leaven::Vec3;
using leaven::VolumeDomain;
using leaven::VolumeDomainOptions;

std::shared_ptr<SignedDistanceField> makeField(const leaven::TriangleMesh& mesh, double tolerance = 1e-2) {
  leaven::SdfOptions o;
  o.tolerance = tolerance;
  return std::make_shared<SignedDistanceField>(mesh, o);
}

Vec3 randomIn(leaven::RandomStream& rng, const Box3& box) {
  return Vec3(rng.uniform(box.min().x(), box.max().x()), rng.uniform(box.min().y(), box.max().y()),
              rng.uniform(box.min().z(), box.max().z()));
}

/// The rule, spelled out with exact queries only.
bool exactRule(const SignedDistanceField& field, const VolumeDomainOptions& o, const Vec3& p) {
  const double t = o.surfaceClearance * o.radius * (1 - 1e-9);
  auto passes = [&](const SignedDistanceField& f, bool wantInside) {
    if (o.surfaceClearance == 0)
      return f.exactInside(p) == wantInside;
    const double s = f.exactSignedDistance(p);
    return wantInside ? s <= -t : s >= t;
  };
  bool ok = passes(field, !o.invert);
  if (o.invert) {
    const Box3& b = field.meshBounds();
    const double pad = o.boxPadding * o.radius - (o.surfaceClearance == 0 ? 0.0 : t);
    ok = ok && Box3(b.min().array() - pad, b.max().array() + pad).contains(p);
  }
  for (const auto& obstacle : o.obstacles)
    ok = ok && passes(*obstacle, false);
  return ok;
}

std::vector<VolumeDomainOptions> variants(const std::shared_ptr<SignedDistanceField>& obstacle) {
  std::vector<VolumeDomainOptions> all;
  for (double clearance : {1.0, 0.0, 2.5})
    for (bool invert : {false, true})
      for (bool withObstacle : {false, true}) {
        VolumeDomainOptions o;
        o.radius = 0.04;
        o.surfaceClearance = clearance;
        o.invert = invert;
        o.boxPadding = 2.0;
        if (withObstacle)
          o.obstacles = {obstacle};
        all.push_back(o);
      }
  return all;
}

TEST(VolumeDomain, ContainsIsTheExactRule) {
  const auto field = makeField(leaven::shapes::torus(0.6, 0.22, 40, 20), 2e-2);
  const auto obstacle = makeField(leaven::shapes::sphere(0.2, 2, Vec3(0.6, 0.1, 0.0)));
  leaven::RandomStream rng(7, 0);
  for (const auto& o : variants(obstacle)) {
    const VolumeDomain domain(*field, o);
    const Box3 around(domain.samplingBox().min().array() - 0.1, domain.samplingBox().max().array() + 0.1);
    std::size_t kept = 0;
    for (int n = 0; n < 4000; ++n) {
      // Half the points near the tube's surface, where the SDF alone cannot decide.
      Vec3 p = randomIn(rng, around);
      if (n % 2) {
        const double u = rng.uniform(0, 2 * M_PI), v = rng.uniform(0, 2 * M_PI);
        const double rho = 0.22 + rng.uniform(-0.15, 0.15);
        p = Vec3((0.6 + rho * std::cos(v)) * std::cos(u), rho * std::sin(v), (0.6 + rho * std::cos(v)) * std::sin(u));
      }
      const bool expected = exactRule(*field, o, p);
      ASSERT_EQ(domain.contains(p), expected)
          << p.transpose() << " clearance " << o.surfaceClearance << (o.invert ? " inverted" : "");
      kept += expected;
    }
    EXPECT_GT(kept, 100u);
    EXPECT_LT(kept, 3900u);
    // At this coarse tolerance many near-surface points need the exact query; copies share the counter.
    EXPECT_GT(domain.exactQueries(), 20u);
    const VolumeDomain copy = domain;
    EXPECT_EQ(copy.exactQueries(), domain.exactQueries());
  }
}

TEST(VolumeDomain, ClassifyIsConservative) {
  const auto field = makeField(leaven::shapes::torus(0.6, 0.22, 40, 20), 1e-2);
  const auto obstacle = makeField(leaven::shapes::sphere(0.2, 2, Vec3(0.6, 0.1, 0.0)));
  leaven::RandomStream rng(11, 0);
  for (const auto& o : variants(obstacle)) {
    const VolumeDomain domain(*field, o);
    std::size_t decided[3] = {0, 0, 0};
    for (int n = 0; n < 600; ++n) {
      const Vec3 c = randomIn(rng, domain.samplingBox());
      const double size = rng.uniform();
      const Vec3 half = Vec3(rng.uniform(), rng.uniform(), rng.uniform()) * (0.3 * size * size);
      const Box3 box(c - half, c + half);
      VolumeDomain::ConstraintMask pending = domain.allConstraints();
      const auto region = domain.classify(box, pending);
      ASSERT_EQ(region, domain.classify(box));
      if (region != VolumeDomain::Region::Outside) {
        ASSERT_EQ(region == VolumeDomain::Region::Mixed, pending != 0);
      }
      ++decided[static_cast<int>(region)];
      for (int k = 0; k < 20; ++k) {
        const Vec3 p = randomIn(rng, box);
        if (region == VolumeDomain::Region::Inside)
          ASSERT_TRUE(exactRule(*field, o, p)) << "Inside box holds a failing point";
        else if (region == VolumeDomain::Region::Outside)
          ASSERT_FALSE(exactRule(*field, o, p)) << "Outside box holds a passing point";
        else // the constraints the box already passes need not be checked again
          ASSERT_EQ(domain.contains(p, pending), exactRule(*field, o, p));
      }
    }
    SCOPED_TRACE(std::to_string(o.surfaceClearance) + (o.invert ? " inverted" : "") +
                 (o.obstacles.empty() ? "" : " obstacle"));
    EXPECT_GT(decided[static_cast<int>(VolumeDomain::Region::Outside)], 10u);
    EXPECT_GT(decided[static_cast<int>(VolumeDomain::Region::Mixed)], 10u);
    if (o.surfaceClearance <= 1.0 || o.invert) {
      EXPECT_GT(decided[static_cast<int>(VolumeDomain::Region::Inside)], 10u);
    }
  }
}

TEST(VolumeDomain, SideMemoChangesNoAnswer) {
  // Winding-number signs (the expensive robust sign a memo saves) and a random
  // walk near the tube's surface, so the memo's balls are hit often.
  leaven::SdfOptions so;
  so.tolerance = 2e-2;
  so.sign = leaven::SignChoice::WindingNumber;
  const SignedDistanceField field(leaven::shapes::torus(0.6, 0.22, 40, 20), so);
  const auto obstacle = makeField(leaven::shapes::sphere(0.2, 2, Vec3(0.6, 0.1, 0.0)));
  leaven::RandomStream rng(13, 0);
  for (const auto& o : variants(obstacle)) {
    const VolumeDomain domain(field, o);
    VolumeDomain::SideMemo memo;
    Vec3 p(0.6, 0.0, 0.0);
    for (int n = 0; n < 3000; ++n) {
      p += 0.03 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
      p = p.cwiseMax(domain.samplingBox().min()).cwiseMin(domain.samplingBox().max());
      ASSERT_EQ(domain.contains(p, memo), exactRule(field, o, p)) << p.transpose();
      const Box3 box(p - Vec3::Constant(0.02), p + Vec3::Constant(0.02 + 0.01 * (n % 3)));
      ASSERT_EQ(domain.classify(box, memo), domain.classify(box)) << p.transpose();
    }
  }
}

TEST(VolumeDomain, OpenMeshBoxesAreDecidedWhereTheSideIsShownToHold) {
  // A sphere with a cap removed: its winding number passes 1/2 across the
  // hole, so the side is not constant in surface-free balls there. Boxes
  // away from the hole are still decided (the winding number's gradient
  // bound), and every decision, with a memo or without, matches the rule.
  leaven::TriangleMesh open = leaven::shapes::sphere(0.5, 4);
  decltype(open.triangles) kept;
  for (std::size_t t = 0; t < open.triangles.size(); ++t)
    if ((open.corner(t, 0) + open.corner(t, 1) + open.corner(t, 2)).z() / 3.0 < 0.3)
      kept.push_back(open.triangles[t]);
  open.triangles = kept;
  for (double tolerance : {0.0, 2e-2}) {
    const auto field = makeField(open, tolerance);
    ASSERT_TRUE(field->stats().signJumpsOffSurface);
    VolumeDomainOptions o;
    o.radius = 0.02;
    const VolumeDomain domain(*field, o);
    VolumeDomain::SideMemo memo;
    leaven::RandomStream rng(17, 0);
    std::size_t decided[3] = {0, 0, 0};
    for (int n = 0; n < 1500; ++n) {
      const Vec3 c = randomIn(rng, domain.samplingBox());
      const Vec3 half = Vec3::Constant(rng.uniform(0.005, 0.05));
      const Box3 box(c - half, c + half);
      const auto region = domain.classify(box);
      ASSERT_EQ(domain.classify(box, memo), region) << c.transpose();
      ++decided[static_cast<int>(region)];
      for (int k = 0; k < 10; ++k) {
        const Vec3 p = randomIn(rng, box);
        const bool expected = exactRule(*field, o, p);
        if (region == VolumeDomain::Region::Inside) {
          ASSERT_TRUE(expected) << "Inside box holds a failing point " << p.transpose() << ", tolerance " << tolerance
                                << ", box centre " << c.transpose();
        } else if (region == VolumeDomain::Region::Outside) {
          ASSERT_FALSE(expected) << "Outside box holds a passing point " << p.transpose();
        }
        ASSERT_EQ(domain.contains(p, memo), expected) << p.transpose();
      }
    }
    SCOPED_TRACE("tolerance " + std::to_string(tolerance));
    EXPECT_GT(decided[static_cast<int>(VolumeDomain::Region::Inside)], 100u);
    EXPECT_GT(decided[static_cast<int>(VolumeDomain::Region::Outside)], 100u);
    EXPECT_GT(decided[static_cast<int>(VolumeDomain::Region::Mixed)], 10u);
  }
}

TEST(VolumeDomain, SamplingBoxClearanceVolumeAndCounters) {
  const Vec3 lo(-0.5, -0.25, 0.0), hi(0.5, 0.25, 2.0);
  const auto field = makeField(leaven::shapes::box(lo, hi));
  VolumeDomainOptions o;
  o.radius = 0.05;
  const VolumeDomain normal(*field, o);
  EXPECT_TRUE(normal.samplingBox().min() == lo && normal.samplingBox().max() == hi);
  EXPECT_NEAR(normal.volume(), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(normal.clearance(), 0.05 * (1 - 1e-9));
  EXPECT_EQ(normal.allConstraints(), 2u) << "the mesh only";
  EXPECT_EQ(&normal.field(), field.get());

  o.invert = true;
  o.boxPadding = 3.0;
  o.obstacles = {makeField(leaven::shapes::sphere(0.1, 1, Vec3(2, 2, 2)))};
  const VolumeDomain inverted(*field, o);
  EXPECT_NEAR(inverted.samplingBox().min().x(), -0.65, 1e-15);
  EXPECT_NEAR(inverted.samplingBox().max().z(), 2.15, 1e-15);
  EXPECT_NEAR(inverted.volume(), 1.3 * 0.8 * 2.3 - 1.0, 1e-12);
  EXPECT_EQ(inverted.allConstraints(), 7u) << "walls, mesh, one obstacle";
  EXPECT_EQ(inverted.options().boxPadding, 3.0);

  o.surfaceClearance = 0;
  EXPECT_EQ(VolumeDomain(*field, o).clearance(), 0.0);

  // Touching counts as clear; poking out by 1e-7 does not.
  o = VolumeDomainOptions();
  o.radius = 0.05;
  const VolumeDomain domain(*field, o);
  EXPECT_TRUE(domain.contains(Vec3(0.0, 0.0, 1.0)));
  EXPECT_TRUE(domain.contains(Vec3(0.45, 0.0, 1.0)));
  EXPECT_FALSE(domain.contains(Vec3(0.4500001, 0.0, 1.0)));
  EXPECT_TRUE(domain.contains(Vec3(0.2, -0.2, 1.95)));
  EXPECT_FALSE(domain.contains(Vec3(0.2, -0.2000001, 1.95)));
  EXPECT_FALSE(domain.contains(Vec3(0.6, 0.0, 1.0)));
}

TEST(VolumeDomain, BadOptionsThrow) {
  const auto field = makeField(leaven::shapes::sphere(0.5, 1));
  VolumeDomainOptions o;
  o.radius = 0;
  EXPECT_THROW(VolumeDomain(*field, o), leaven::InvalidInput);
  o.radius = std::numeric_limits<double>::infinity();
  EXPECT_THROW(VolumeDomain(*field, o), leaven::InvalidInput);
  o.radius = 0.02;
  o.surfaceClearance = -0.5;
  EXPECT_THROW(VolumeDomain(*field, o), leaven::InvalidInput);
  o.surfaceClearance = 1;
  o.boxPadding = -1;
  EXPECT_THROW(VolumeDomain(*field, o), leaven::InvalidInput);
  o.boxPadding = 1;
  o.obstacles = {nullptr};
  EXPECT_THROW(VolumeDomain(*field, o), leaven::InvalidInput);
  o.obstacles.assign(63, field);
  EXPECT_THROW(VolumeDomain(*field, o), leaven::InvalidInput);
  o.obstacles.assign(62, field);
  EXPECT_NO_THROW(VolumeDomain(*field, o));
}

} // namespace

#include "distance/MeshDistance.h"

#include "distance/ClosestPoint.h"
#include "support/Errors.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace leaven {

namespace {
using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Triangle = Kernel::Triangle_3;
using TriangleList = std::vector<Triangle>;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, TriangleList::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

Point toCgal(const Vec3& p) {
  return Point(p.x(), p.y(), p.z());
}
Vec3 fromCgal(const Point& p) {
  return Vec3(p.x(), p.y(), p.z());
}

Vec3 closestOnTriangle(const Vec3& p, const Triangle& t) {
  return leaven::closestOnTriangle(p, fromCgal(t.vertex(0)), fromCgal(t.vertex(1)), fromCgal(t.vertex(2))).point;
}

/// CGAL traversal traits of the closest-point query, in place of CGAL's own
/// (measured: half the time per query in a field's build): the nearer child
/// first, a node pruned when its box is no nearer than the best triangle so
/// far, and Ericson's closest point instead of CGAL's generic projection. The
/// same answer up to rounding (a tie may pick another triangle through an
/// equally close point). Same complexity as CGAL's: O(log T) nodes plus those
/// whose box is nearer than the answer. With \p firstHit, stops at the first
/// triangle nearer than the starting bound (anyWithin()).
struct ClosestTraits {
  using Priority = double;
  Vec3 query;
  Vec3 point;
  double squaredDistance;
  TriangleList::const_iterator best;
  bool firstHit = false;
  bool found = false;

  double squaredDistanceTo(const CGAL::Bbox_3& b) const {
    double s = 0.0;
    for (int a = 0; a < 3; ++a) {
      const double gap = std::max({b.min(a) - query[a], query[a] - b.max(a), 0.0});
      s += gap * gap;
    }
    return s;
  }
  bool go_further() const { return !(firstHit && found); }
  template <class Node> bool do_intersect(const Point&, const Node& node) const {
    return squaredDistanceTo(node.bbox()) < squaredDistance;
  }
  template <class Node> std::pair<bool, Priority> do_intersect_with_priority(const Point&, const Node& node) const {
    const double s = squaredDistanceTo(node.bbox());
    return {s < squaredDistance, -s};
  }
  void intersection(const Point&, const Primitive& primitive) {
    const Vec3 c = closestOnTriangle(query, *primitive.id());
    const double s = (c - query).squaredNorm();
    if (s < squaredDistance) {
      point = c;
      squaredDistance = s;
      best = primitive.id();
      found = true;
    }
  }
};
} // namespace

struct MeshDistance::Impl {
  TriangleMesh mesh;
  TriangleList triangles;           // non-degenerate triangles, in tree order
  std::vector<std::int32_t> meshId; // triangles[i] is mesh triangle meshId[i]
  Tree tree;

  std::int32_t idOf(TriangleList::const_iterator it) const { return meshId[it - triangles.begin()]; }

  /// The tree entry a hint names (one of this tree's, on the hint's
  /// triangle), or triangles.cend().
  TriangleList::const_iterator entryOf(const Closest& hint) const {
    const auto e = static_cast<std::size_t>(hint.entry);
    return hint.entry >= 0 && e < triangles.size() && meshId[e] == hint.triangle ? triangles.cbegin() + hint.entry
                                                                                 : triangles.cend();
  }

  /// The closest point, starting from the point of triangle \p hint closest
  /// to p: a tight first bound, and the hint's triangle wins ties (coherent
  /// answers along a chain of hints).
  Closest closest(const Vec3& p, TriangleList::const_iterator hint) const {
    const Vec3 start = closestOnTriangle(p, *hint);
    ClosestTraits traits{p, start, (start - p).squaredNorm(), hint};
    tree.traversal_with_priority(toCgal(p), traits);
    Closest c;
    c.point = traits.point;
    c.triangle = idOf(traits.best);
    c.squaredDistance = traits.squaredDistance;
    c.entry = static_cast<std::int32_t>(traits.best - triangles.cbegin());
    return c;
  }
};

MeshDistance::MeshDistance(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  impl_->mesh = mesh;
  impl_->triangles.reserve(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (mesh.isDegenerate(t))
      continue;
    impl_->triangles.emplace_back(toCgal(mesh.corner(t, 0)), toCgal(mesh.corner(t, 1)), toCgal(mesh.corner(t, 2)));
    impl_->meshId.push_back(static_cast<std::int32_t>(t));
  }
  if (impl_->triangles.empty())
    throw InvalidInput("the mesh has no triangle of non-zero area");
  impl_->tree.insert(impl_->triangles.cbegin(), impl_->triangles.cend());
  impl_->tree.build();
  impl_->tree.accelerate_distance_queries();
}

MeshDistance::~MeshDistance() = default;
MeshDistance::MeshDistance(MeshDistance&&) noexcept = default;
MeshDistance& MeshDistance::operator=(MeshDistance&&) noexcept = default;

MeshDistance::Closest MeshDistance::closest(const Vec3& p) const {
  const auto hint = impl_->tree.best_hint(toCgal(p)); // a nearby triangle, from CGAL's search tree
  return impl_->closest(p, hint.second);
}

MeshDistance::Closest MeshDistance::closest(const Vec3& p, const Closest& hint) const {
  if (hint.triangle < 0)
    return closest(p);
  if (const auto entry = impl_->entryOf(hint); entry != impl_->triangles.cend())
    return impl_->closest(p, entry);
  // The hint's primitive: any tree entry of that mesh triangle will do.
  const auto it = std::lower_bound(impl_->meshId.begin(), impl_->meshId.end(), hint.triangle);
  if (it == impl_->meshId.end() || *it != hint.triangle)
    return closest(p);
  return impl_->closest(p, impl_->triangles.cbegin() + (it - impl_->meshId.begin()));
}

double MeshDistance::distance(const Vec3& p) const {
  return std::sqrt(impl_->tree.squared_distance(toCgal(p)));
}

namespace {
/// The squared bound of anyWithin(): slightly below radius^2, so that a
/// triangle exactly at the radius does not count.
double withinBound2(double radius) {
  return radius * radius * (1.0 - 1e-15);
}
} // namespace

bool MeshDistance::anyWithin(const Vec3& p, double radius) const {
  if (!(radius > 0.0))
    return false;
  // A closest-point search bounded by the radius, stopped at the first triangle
  // inside it (CGAL's Sphere_3 test would miss a part of the mesh wholly inside
  // the ball: it intersects the sphere, not the ball).
  ClosestTraits traits{p, p, withinBound2(radius), impl_->triangles.cend(), true};
  impl_->tree.traversal_with_priority(toCgal(p), traits);
  return traits.found;
}

bool MeshDistance::anyWithin(const Vec3& p, double radius, const Closest& hint) const {
  const auto entry = impl_->entryOf(hint);
  if (radius > 0.0 && entry != impl_->triangles.cend() &&
      (closestOnTriangle(p, *entry) - p).squaredNorm() < withinBound2(radius))
    return true;
  return anyWithin(p, radius);
}

namespace {
/// Traversal traits collecting the primitives whose box comes within a radius of a box.
struct NearTraits {
  const TriangleList* triangles;
  Box3 box;
  double radius2;
  std::vector<std::int32_t>* out;

  double squaredDistanceTo(const CGAL::Bbox_3& b) const {
    double s = 0.0;
    for (int a = 0; a < 3; ++a) {
      const double gap = std::max({b.min(a) - box.max()[a], box.min()[a] - b.max(a), 0.0});
      s += gap * gap;
    }
    return s;
  }
  bool go_further() const { return true; }
  template <class Node> bool do_intersect(const Point&, const Node& node) const {
    return squaredDistanceTo(node.bbox()) <= radius2;
  }
  void intersection(const Point&, const Primitive& primitive) {
    if (squaredDistanceTo(primitive.id()->bbox()) <= radius2)
      out->push_back(static_cast<std::int32_t>(primitive.id() - triangles->cbegin()));
  }
};
} // namespace

void MeshDistance::trianglesNear(const Box3& box, double radius, std::vector<std::int32_t>& entries) const {
  if (box.isEmpty() || !(radius >= 0.0))
    return;
  NearTraits traits{&impl_->triangles, box, radius * radius, &entries};
  impl_->tree.traversal(toCgal(box.center()), traits);
}

std::size_t MeshDistance::entryCount() const {
  return impl_->triangles.size();
}

const TriangleMesh& MeshDistance::mesh() const {
  return impl_->mesh;
}

} // namespace leaven

#include "distance/WindingNumber.h"

#include "support/Errors.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

namespace leaven {

double solidAngle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& q) {
  // van Oosterom & Strackee (1983): tan(omega / 2) = det / denominator.
  const Vec3 x = a - q, y = b - q, z = c - q;
  const double lx = x.norm(), ly = y.norm(), lz = z.norm();
  const double det = x.dot(y.cross(z));
  const double den = lx * ly * lz + x.dot(y) * lz + y.dot(z) * lx + z.dot(x) * ly;
  return 2.0 * std::atan2(det, den);
}

namespace {

constexpr double kFourPi = 4.0 * 3.14159265358979323846;
constexpr int kLeafSize = 8;

/// Index of the symmetric pair (i, j) in {00, 01, 02, 11, 12, 22}.
constexpr int sym(int i, int j) {
  const int a = i < j ? i : j, b = i < j ? j : i;
  return a == 0 ? b : (a == 1 ? 2 + b : 5);
}

struct Node {
  Vec3 centre = Vec3::Zero();  // area-weighted centre x0
  double radiusSquared = 0.0;  // max |v - x0|^2 over the node's vertices
  Vec3 m0 = Vec3::Zero();      // sum of area vectors
  std::array<double, 9> m1{};  // sum (c - x0)_i a_k, [i * 3 + k]
  std::array<double, 18> m2{}; // sum a_k ((c - x0)_i (c - x0)_j + S_ij), [sym(i, j) * 3 + k]
  std::int32_t left = -1, right = -1;
  std::int32_t begin = 0, end = 0;
};

struct TriangleData {
  Vec3 v[3];
  Vec3 centroid;
  Vec3 area;                 // area vector = area * unit normal
  std::array<double, 6> S{}; // (1/12) sum_v (v - c)(v - c)^T, symmetric
};

/// An unbalanced edge: a segment carrying a net current of |count| (the
/// difference of the numbers of triangles that use it in its two directions).
struct Current {
  Vec3 a, b;
  double weight = 0.0; ///< |count| * length / (4 pi)
};

/// A node of the hierarchy over the currents: a sphere holding its segments.
struct CurrentNode {
  Vec3 centre = Vec3::Zero();
  double radius = 0.0;
  double weight = 0.0; ///< sum of its currents' weights
  std::int32_t left = -1, right = -1;
  std::int32_t begin = 0, end = 0;
};

double segmentDistance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

/// The unbalanced edges of \p mesh, O(T log T).
std::vector<Current> unbalancedCurrents(const TriangleMesh& mesh) {
  std::vector<std::pair<std::uint64_t, int>> directed;
  directed.reserve(3 * mesh.triangles.size());
  for (const auto& tri : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const auto u = static_cast<std::uint32_t>(tri[k]), v = static_cast<std::uint32_t>(tri[(k + 1) % 3]);
      if (u != v)
        directed.emplace_back(std::uint64_t(std::min(u, v)) << 32 | std::max(u, v), u < v ? 1 : -1);
    }
  std::sort(directed.begin(), directed.end());
  std::vector<Current> currents;
  for (std::size_t i = 0; i < directed.size();) {
    std::size_t j = i;
    int count = 0;
    for (; j < directed.size() && directed[j].first == directed[i].first; ++j)
      count += directed[j].second;
    if (count != 0) {
      const Vec3& a = mesh.vertices[directed[i].first >> 32];
      const Vec3& b = mesh.vertices[directed[i].first & 0xffffffffu];
      currents.push_back({a, b, std::abs(count) * (b - a).norm() / kFourPi});
    }
    i = j;
  }
  return currents;
}

constexpr int kCurrentLeafSize = 4;

} // namespace

struct WindingNumber::Impl {
  double beta = 2.0;
  std::vector<TriangleData> triangles; // in tree order
  std::vector<Node> nodes;
  std::vector<Current> currents; // in tree order
  std::vector<CurrentNode> currentNodes;

  void buildCurrents(std::int32_t node, std::int32_t begin, std::int32_t end);

  void build(std::vector<std::int32_t>& order, std::int32_t node, std::int32_t begin, std::int32_t end);
  double farField(const Node& n, const Vec3& r) const;
  /// The hierarchical sum with far-field test distance > beta * radius.
  double evaluate(const Vec3& q, double beta) const;
};

void WindingNumber::Impl::build(std::vector<std::int32_t>& order, std::int32_t index, std::int32_t begin,
                                std::int32_t end) {
  // Moments of this node about its area-weighted centre.
  {
    Node& n = nodes[index];
    n.begin = begin;
    n.end = end;
    double area = 0.0;
    Vec3 weighted = Vec3::Zero(), plain = Vec3::Zero();
    for (std::int32_t i = begin; i < end; ++i) {
      const TriangleData& t = triangles[order[i]];
      const double a = t.area.norm();
      area += a;
      weighted += a * t.centroid;
      plain += t.centroid;
    }
    n.centre = area > 0.0 ? Vec3(weighted / area) : Vec3(plain / double(end - begin));
    for (std::int32_t i = begin; i < end; ++i) {
      const TriangleData& t = triangles[order[i]];
      const Vec3 d = t.centroid - n.centre;
      n.m0 += t.area;
      for (int a = 0; a < 3; ++a)
        for (int k = 0; k < 3; ++k)
          n.m1[a * 3 + k] += d[a] * t.area[k];
      for (int a = 0; a < 3; ++a)
        for (int b = a; b < 3; ++b) {
          const double second = d[a] * d[b] + t.S[sym(a, b)];
          for (int k = 0; k < 3; ++k)
            n.m2[sym(a, b) * 3 + k] += second * t.area[k];
        }
      for (const Vec3& v : t.v)
        n.radiusSquared = std::max(n.radiusSquared, (v - n.centre).squaredNorm());
    }
  }
  if (end - begin <= kLeafSize)
    return;
  // Median split of the centroids along the longest axis of their box.
  Box3 box;
  for (std::int32_t i = begin; i < end; ++i)
    box.extend(triangles[order[i]].centroid);
  int axis = 0;
  box.sizes().maxCoeff(&axis);
  const std::int32_t mid = begin + (end - begin) / 2;
  std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                   [&](std::int32_t a, std::int32_t b) {
                     const double ca = triangles[a].centroid[axis], cb = triangles[b].centroid[axis];
                     return ca < cb || (ca == cb && a < b);
                   });
  const auto left = static_cast<std::int32_t>(nodes.size());
  nodes.emplace_back();
  nodes.emplace_back();
  nodes[index].left = left;
  nodes[index].right = left + 1;
  build(order, left, begin, mid);
  build(order, left + 1, mid, end);
}

void WindingNumber::Impl::buildCurrents(std::int32_t index, std::int32_t begin, std::int32_t end) {
  Box3 box;
  double weight = 0.0;
  for (std::int32_t i = begin; i < end; ++i) {
    box.extend(currents[i].a);
    box.extend(currents[i].b);
    weight += currents[i].weight;
  }
  {
    CurrentNode& n = currentNodes[index];
    n.begin = begin;
    n.end = end;
    n.weight = weight;
    n.centre = box.center();
    for (std::int32_t i = begin; i < end; ++i)
      n.radius = std::max({n.radius, (currents[i].a - n.centre).norm(), (currents[i].b - n.centre).norm()});
  }
  if (end - begin <= kCurrentLeafSize)
    return;
  int axis = 0;
  box.sizes().maxCoeff(&axis);
  const std::int32_t mid = begin + (end - begin) / 2;
  std::nth_element(
      currents.begin() + begin, currents.begin() + mid, currents.begin() + end,
      [axis](const Current& x, const Current& y) { return x.a[axis] + x.b[axis] < y.a[axis] + y.b[axis]; });
  const auto left = static_cast<std::int32_t>(currentNodes.size());
  currentNodes.emplace_back();
  currentNodes.emplace_back();
  currentNodes[index].left = left;
  currentNodes[index].right = left + 1;
  buildCurrents(left, begin, mid);
  buildCurrents(left + 1, mid, end);
}

double WindingNumber::Impl::farField(const Node& n, const Vec3& r) const {
  // Taylor expansion of F(x) = (x - q) / |x - q|^3 about x0, integrated against
  // the area-weighted normal: orders 0, 1 and 2. r = x0 - q.
  const double r2 = r.squaredNorm();
  const double inv = 1.0 / std::sqrt(r2);
  const double inv3 = inv * inv * inv, inv5 = inv3 * inv * inv, inv7 = inv5 * inv * inv;
  const double t0 = n.m0.dot(r) * inv3;

  const auto& m1 = n.m1;
  double trace = m1[0] + m1[4] + m1[8], rMr = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k)
      rMr += r[i] * m1[i * 3 + k] * r[k];
  const double t1 = trace * inv3 - 3.0 * rMr * inv5;

  const auto& m2 = n.m2;
  Vec3 u, v;
  double cubic = 0.0;
  for (int k = 0; k < 3; ++k) {
    u[k] = m2[sym(0, 0) * 3 + k] + m2[sym(1, 1) * 3 + k] + m2[sym(2, 2) * 3 + k];
    v[k] = m2[sym(k, 0) * 3 + 0] + m2[sym(k, 1) * 3 + 1] + m2[sym(k, 2) * 3 + 2];
    const double quad = m2[sym(0, 0) * 3 + k] * r[0] * r[0] + m2[sym(1, 1) * 3 + k] * r[1] * r[1] +
                        m2[sym(2, 2) * 3 + k] * r[2] * r[2] + 2.0 * m2[sym(0, 1) * 3 + k] * r[0] * r[1] +
                        2.0 * m2[sym(0, 2) * 3 + k] * r[0] * r[2] + 2.0 * m2[sym(1, 2) * 3 + k] * r[1] * r[2];
    cubic += quad * r[k];
  }
  const double t2 = 0.5 * (-3.0 * (2.0 * v.dot(r) + u.dot(r)) * inv5 + 15.0 * cubic * inv7);
  return t0 + t1 + t2;
}

WindingNumber::WindingNumber(const TriangleMesh& mesh, double beta) : impl_(std::make_unique<Impl>()) {
  if (mesh.triangles.empty())
    throw InvalidInput("the winding number needs at least one triangle");
  if (!(beta > 0.0) || !std::isfinite(beta))
    throw InvalidInput("the winding number accuracy beta must be positive (got " + std::to_string(beta) + ")");
  impl_->beta = beta;
  const std::size_t count = mesh.triangles.size();
  std::vector<TriangleData> data(count);
  for (std::size_t t = 0; t < count; ++t) {
    TriangleData& d = data[t];
    for (int k = 0; k < 3; ++k)
      d.v[k] = mesh.corner(t, k);
    d.centroid = (d.v[0] + d.v[1] + d.v[2]) / 3.0;
    d.area = 0.5 * mesh.areaVector(t);
    for (const Vec3& v : d.v) {
      const Vec3 e = v - d.centroid;
      for (int a = 0; a < 3; ++a)
        for (int b = a; b < 3; ++b)
          d.S[sym(a, b)] += e[a] * e[b] / 12.0;
    }
  }
  impl_->triangles = std::move(data);
  std::vector<std::int32_t> order(count);
  std::iota(order.begin(), order.end(), 0);
  impl_->nodes.reserve(2 * (count / kLeafSize + 1) + 1);
  impl_->nodes.emplace_back();
  impl_->build(order, 0, 0, static_cast<std::int32_t>(count));
  // Store the triangles in leaf order for locality.
  std::vector<TriangleData> sorted(count);
  for (std::size_t i = 0; i < count; ++i)
    sorted[i] = impl_->triangles[order[i]];
  impl_->triangles = std::move(sorted);

  impl_->currents = unbalancedCurrents(mesh);
  if (!impl_->currents.empty()) {
    impl_->currentNodes.reserve(2 * (impl_->currents.size() / kCurrentLeafSize + 1) + 1);
    impl_->currentNodes.emplace_back();
    impl_->buildCurrents(0, 0, static_cast<std::int32_t>(impl_->currents.size()));
  }
}

WindingNumber::~WindingNumber() = default;
WindingNumber::WindingNumber(WindingNumber&&) noexcept = default;
WindingNumber& WindingNumber::operator=(WindingNumber&&) noexcept = default;

double WindingNumber::beta() const {
  return impl_->beta;
}

double WindingNumber::operator()(const Vec3& q) const {
  return impl_->evaluate(q, impl_->beta);
}

bool WindingNumber::atLeastHalf(const Vec3& q, double orientation) const {
  constexpr double kQuickBeta = 1.0, kQuickMargin = 0.25;
  if (impl_->beta > kQuickBeta) {
    const double quick = orientation * impl_->evaluate(q, kQuickBeta);
    if (std::abs(quick - 0.5) > kQuickMargin)
      return quick >= 0.5;
  }
  return orientation * (*this)(q) >= 0.5;
}

double WindingNumber::Impl::evaluate(const Vec3& q, double beta) const {
  const Impl& d = *this;
  const double beta2 = beta * beta;
  std::int32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  double sum = 0.0;
  while (top > 0) {
    const Node& n = d.nodes[stack[--top]];
    const Vec3 r = n.centre - q;
    if (r.squaredNorm() > beta2 * n.radiusSquared) {
      sum += d.farField(n, r);
    } else if (n.left < 0) {
      for (std::int32_t i = n.begin; i < n.end; ++i) {
        const TriangleData& t = d.triangles[i];
        sum += solidAngle(t.v[0], t.v[1], t.v[2], q);
      }
    } else {
      stack[top++] = n.left;
      stack[top++] = n.right;
    }
  }
  return sum / kFourPi;
}

double WindingNumber::gradientBound(const Vec3& q, double radius) const {
  const Impl& d = *impl_;
  if (d.currentNodes.empty())
    return 0.0;
  // A node whose sphere lies three times its and the ball's radii away is
  // bounded as a whole (its distance taken as the nearest possible one).
  constexpr double kFar = 3.0;
  std::int32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  double bound = 0.0;
  while (top > 0) {
    const CurrentNode& n = d.currentNodes[stack[--top]];
    const double toCentre = (n.centre - q).norm();
    if (toCentre >= kFar * (n.radius + radius)) {
      const double gap = toCentre - n.radius - radius;
      bound += n.weight / (gap * gap);
    } else if (n.left < 0) {
      for (std::int32_t i = n.begin; i < n.end; ++i) {
        const Current& c = d.currents[i];
        const double gap = segmentDistance(q, c.a, c.b) - radius;
        if (!(gap > 0.0))
          return std::numeric_limits<double>::infinity();
        bound += c.weight / (gap * gap);
      }
    } else {
      stack[top++] = n.left;
      stack[top++] = n.right;
    }
  }
  return bound;
}

std::size_t WindingNumber::unbalancedEdges() const {
  return impl_->currents.size();
}

double WindingNumber::exact(const Vec3& q) const {
  double sum = 0.0;
  for (const TriangleData& t : impl_->triangles)
    sum += solidAngle(t.v[0], t.v[1], t.v[2], q);
  return sum / kFourPi;
}

} // namespace leaven

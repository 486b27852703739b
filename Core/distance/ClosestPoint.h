#pragma once
/// \file ClosestPoint.h
/// The point of a triangle closest to a point: the one implementation the
/// distance tree (MeshDistance) and the grid sampler's brick search share.

#include "support/Geometry.h"

#include <algorithm>

namespace leaven {

struct ClosestOnTriangle {
  Vec3 point;
  double squaredDistance = 0.0;
  /// The point lies inside the face, every barycentric coordinate above 1e-6:
  /// there the surface's pseudonormal is the face normal.
  bool faceInterior = false;
};

/// By the Voronoi region of p among the triangle's vertices, edges and face
/// (Ericson, Real-Time Collision Detection, 5.1.5). O(1).
inline ClosestOnTriangle closestOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  ClosestOnTriangle r;
  auto at = [&](const Vec3& q) {
    r.point = q;
    r.squaredDistance = (p - q).squaredNorm();
    return r;
  };
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0)
    return at(a);
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3)
    return at(b);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
    return at(a + (d1 / (d1 - d3)) * ab);
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6)
    return at(c);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
    return at(a + (d2 / (d2 - d6)) * ac);
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0)
    return at(b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b));
  const double inv = 1.0 / (va + vb + vc);
  const double v = vb * inv, w = vc * inv;
  r.faceInterior = std::min({v, w, 1.0 - v - w}) > 1e-6;
  return at(a + ab * v + ac * w);
}

} // namespace leaven

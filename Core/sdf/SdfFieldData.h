#pragma once
/// \file SdfFieldData.h
/// What a SignedDistanceField holds (its Impl) and the constants of its
/// octree: shared by the field's queries (SignedDistanceField.cxx), its build
/// (SdfBuilder.cxx) and its file format (SdfFile.cxx). Internal to the core.

#include "distance/MeshDistance.h"
#include "distance/SdfSign.h"
#include "distance/WindingNumber.h"
#include "sdf/SdfBasis.h"
#include "sdf/SdfTree.h"
#include "sdf/SignedDistanceField.h"
#include "support/Geometry.h"
#include "support/Progress.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>

namespace leaven::sdf {

constexpr int kMaxRootsPerAxis = 8;
constexpr int kMaxDepth = 16; // integer coordinates: 8 roots * 2^(16 + 1) < 2^21

/// The mesh bounds grown by padding times their longest side on each side.
inline Box3 paddedBox(const Box3& bounds, double padding) {
  const Vec3 pad = Vec3::Constant(padding * bounds.sizes().maxCoeff());
  return Box3(bounds.min() - pad, bounds.max() + pad);
}

/// Everything a field holds; SignedDistanceField::Impl is this type.
struct FieldData {
  SdfOptions options;
  SdfStats stats;
  std::uint64_t hash = 0;
  Box3 bounds, domain;
  Octree tree;
  double orientation = 1.0; ///< -1 for a mesh wound inward (normals point inside)
  bool exactOnly = false;   ///< tolerance 0: no octree, every query exact
  std::unique_ptr<MeshDistance> distance;
  std::unique_ptr<PseudoNormals> pseudo; ///< pseudonormal signs, and the octree build's shortcuts
  std::unique_ptr<WindingNumber> winding;

  void prepareOracles(const TriangleMesh& mesh) {
    distance = std::make_unique<MeshDistance>(mesh);
    if (stats.sign == SignMethod::PseudoNormal || !exactOnly)
      pseudo = std::make_unique<PseudoNormals>(mesh);
    if (stats.sign == SignMethod::WindingNumber)
      winding = std::make_unique<WindingNumber>(mesh, options.windingNumberBeta);
  }

  bool pseudoInside(const Vec3& p, const MeshDistance::Closest& c) const {
    return orientation * (p - c.point).dot(pseudo->at(distance->mesh(), c.triangle, c.point)) < 0.0;
  }
  bool windingInside(const Vec3& p) const { return winding->atLeastHalf(p, orientation); }
  bool inside(const Vec3& p, const MeshDistance::Closest& c) const {
    return stats.sign == SignMethod::PseudoNormal ? pseudoInside(p, c) : windingInside(p);
  }

  /// Exact signed distance and gradient from a closest-point result.
  double signedFrom(const Vec3& p, const MeshDistance::Closest& c, Vec3* gradient) const {
    const double u = std::sqrt(c.squaredDistance);
    const double s = inside(p, c) ? -1.0 : 1.0;
    if (gradient)
      *gradient = u > 0.0 ? Vec3(s * (p - c.point) / u) : Vec3::Zero();
    return s * u;
  }

  double evaluate(const Vec3& p, Vec3* gradient, double* bound) const {
    if (!p.allFinite()) {
      if (gradient)
        gradient->setConstant(std::numeric_limits<double>::quiet_NaN());
      if (bound)
        *bound = std::numeric_limits<double>::infinity();
      return std::numeric_limits<double>::quiet_NaN();
    }
    if (exactOnly || !containsPoint(domain, p)) {
      if (bound)
        *bound = 0.0;
      return signedFrom(p, distance->closest(p), gradient);
    }
    Vec3 xi;
    double size = 0.0;
    const std::int32_t leaf = tree.locate(p, xi, size);
    const double* c = tree.coefficients.data() + tree.offset[leaf];
    const int degree = tree.degree[leaf];
    if (bound)
      *bound = tree.bound[8 * static_cast<std::size_t>(leaf) + Octree::octant(xi)];
    if (!gradient)
      return sdf::evaluate(c, degree, xi.x(), xi.y(), xi.z());
    double g[3];
    const double v = sdf::evaluate(c, degree, xi.x(), xi.y(), xi.z(), g);
    *gradient = Vec3(g[0], g[1], g[2]) * (2.0 / size);
    return v;
  }
};

/// Builds the octree of \p d (its options, bounds and oracles set): refinement,
/// trimming, continuity, error bounds (SdfBuilder.cxx).
void buildOctree(FieldData& d, const SuspectTriangles& suspect, const Progress& progress);

} // namespace leaven::sdf

namespace leaven {
struct SignedDistanceField::Impl : sdf::FieldData {};
} // namespace leaven

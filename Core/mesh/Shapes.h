#pragma once
/// \file Shapes.h
/// Closed triangle meshes generated in code: for tests, benchmarks and the
/// demo, so none of them depends on a mesh file.

#include "mesh/TriangleMesh.h"

namespace leaven::shapes {

/// Icosphere: an icosahedron subdivided \p subdivisions times, projected on
/// the sphere. 20 * 4^s triangles, outward.
TriangleMesh sphere(double radius = 1.0, int subdivisions = 4, const Vec3& centre = Vec3::Zero());

/// Torus around the y axis: ring radius \p major, tube radius \p minor.
TriangleMesh torus(double major = 1.0, double minor = 0.25, int ringSegments = 64, int tubeSegments = 32);

/// Axis-aligned box with sharp edges; each face split into n x n quads.
TriangleMesh box(const Vec3& min, const Vec3& max, int n = 1);

} // namespace leaven::shapes

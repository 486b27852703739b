#pragma once
/// \file LatticeSlabs.h
/// Splitting a lattice sampling into pieces for distributed runs: contiguous
/// slabs of lattice planes along z, balanced by an estimate of each plane's
/// work. Slabs, because the grid sampler emits in lattice order (k, j, i, m):
/// the pieces' outputs concatenated in piece order are then the one-piece
/// output itself, and a piece needs no data from another (every point is
/// decided exactly on its own). The estimate is the points inside the mesh's
/// cross-section (its area, from the triangles the plane cuts) plus a
/// weighted count of the points near its contour (the band where exact
/// distances are computed), O(T + crossings) for T triangles.

#include "mesh/TriangleMesh.h"

#include <cstdint>
#include <vector>

namespace leaven {

struct PlaneWorkOptions {
  double z0 = 0.0; ///< z of plane 0
  double dz = 1.0; ///< distance between planes
  std::int64_t planes = 0;
  double pointArea = 1.0; ///< area per lattice point in a plane (cell x * cell y / sites per plane)
  double bandWidth = 0.0; ///< width of the band around the contour whose points need exact distances
  bool invert = false;    ///< the sampled region is the box minus the mesh
  double boxArea = 0.0;   ///< invert: the sampling box's cross-section area
};

/// Estimated work of each plane, in units of one emitted point: the points
/// in the cross-section plus kBandCost per point of the contour's band. An
/// open mesh's cross-section is estimated as if it were closed (clamped to
/// [0, box]); the split stays correct, only its balance suffers.
std::vector<double> planeWork(const TriangleMesh& mesh, const PlaneWorkOptions& options);

/// Boundaries b[0] = 0 <= b[1] <= ... <= b[pieces] = work.size(): piece p
/// takes planes [b[p], b[p + 1]), each about 1 / pieces of the total work.
/// Deterministic: the same work gives the same split on every rank.
std::vector<std::int64_t> splitByWork(const std::vector<double>& work, int pieces);

/// Cost of a band point (an exact distance and sign) relative to an emitted point.
constexpr double kBandCost = 8.0;

} // namespace leaven

#pragma once
/// \file VolumeGridSampler.h
/// Grid volume sampling: Algorithm 2 of the paper (particles of radius r on a
/// lattice, kept where the signed distance says they are inside), made exact
/// and fast on the hp-adaptive SDF.
///
/// Exact: a lattice point is kept exactly when VolumeDomain::contains() says
/// so, i.e. when its exact clearance (exact distance, the field's robust
/// sign) passes, whatever the SDF's tolerance or error bounds. An exact field
/// (SdfOptions::tolerance 0, no octree: kGridFieldTolerance) is all it needs.
///
/// How, with rho = 1.01 * max(clearance, 2r):
///  - The lattice is cut into bricks of 16^3 cells, and every triangle is
///    listed in the bricks it may come within rho of (bounding box and plane
///    tests). A brick without triangles is surface-free with margin rho: one
///    side for all of it, from the SDF where |value| exceeds its error bound,
///    else (and always with an exact field) from the field's exact sign.
///  - A brick with triangles is split recursively, each block keeping the
///    triangles that may come within rho of it. A block left without any is
///    surface-free; a small block's points get their exact distance over the
///    block's complete candidate list (a point closer than the clearance
///    stops at the first triangle that shows it) and, when within rho, their
///    side from the angle-weighted pseudonormal of their closest point (the
///    face normal inside a face), as the field's exact sign does; for a mesh
///    the field signs by winding number, from neighbours or the field's
///    exactInside() instead.
///  - A surface-free block or point takes the side of a lattice point in the
///    neighbouring cells whose surface-free ball (radius its exact distance)
///    overlaps the block's (radius rho): the union is connected and
///    surface-free, so on one side of a closed surface. A lattice neighbour
///    (2r < rho away) always qualifies. Groups with no such neighbour use the
///    SDF or the exact sign.
///  Accepted points go into a bitset over the lattice, emitted in lattice order.
///  A field that found sign changes away from its surface (an open mesh: its
///  winding number is 1/2 across a hole) breaks that argument; then every
///  lattice point is decided by VolumeDomain::contains() (slower, still exact).
///
/// Complexity, for spacing s, surface area A, sampled volume V, N particles,
/// T triangles: O(T) to list triangles per brick; O((A / s^2) * k) exact
/// point-triangle distances in a band of a few s around the surface, k the
/// candidates of a small block (a few tens, most skipped by a bounding-box
/// test); O(V / (16 s)^3) bricks, each surface-free one decided by one SDF
/// query (or exact sign); O(V / s^3 / 64) bitset words; O(N) output.
/// Independent of the SDF's tolerance except for
/// the few sides it gives. Memory: the output, one bit per lattice point, the
/// triangle lists of the bricks near the surface, and per thread the scratch
/// of one brick. The triangles are derived from the field's mesh in O(T) per
/// call; the pseudonormals are the field's.
///
/// signedDistance (off by default): points within rho already have their
/// exact distance; the others get it from a search per brick (FarDistances in
/// the .cxx: candidate triangles from the field's distance tree, pruned with
/// convexity bounds), 20 to 45 point-triangle distances per particle on the
/// shared meshes, which costs more than the sampling itself. Emission goes
/// brick by brick, each brick writing its particles at their rows' offsets.
///
#include "domain/VolumeDomain.h"
#include "mesh/MeshPreparation.h"
#include "support/Progress.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace leaven {

class SignedDistanceField;

/// Lattices of spheres of radius r whose nearest-neighbour distance is exactly 2r.
enum class Lattice {
  SimpleCubic,         ///< cube side 2r, one point at each cell centre (the paper's)
  BodyCenteredCubic,   ///< cube side 4r / sqrt(3), 2 points per cell (packing 0.68)
  FaceCenteredCubic,   ///< cube side 2 sqrt(2) r, 4 points per cell (packing 0.74)
  HexagonalClosePacked ///< ABAB layers along z, ideal c / a; 4 points per orthorhombic cell (packing 0.74)
};

/// Where the lattice is anchored.
enum class LatticeOrigin {
  BoundingBox, ///< at the sampling box's minimum corner
  World        ///< at the origin of the prepared frame: objects sampled separately share one lattice
};

/// A lattice as an orthorhombic cell of edge lengths \c cell holding
/// \c sites (fractions of the cell, none on a cell face, sorted by z, y, x).
/// Point (i, j, k, m) lies at anchor + ((i, j, k) + sites[m]) .* cell.
struct LatticeGeometry {
  Vec3 cell = Vec3::Zero();
  std::vector<Vec3> sites;
  double nearestNeighbour = 0.0; ///< = 2r
  /// Volume per lattice point: (2r)^3 for simple cubic, 4 sqrt(2) r^3 for FCC and HCP.
  double volumePerPoint() const { return cell.prod() / static_cast<double>(sites.size()); }
};

/// \throw InvalidInput for a radius that is not finite and positive.
LatticeGeometry latticeGeometry(Lattice lattice, double radius);
const char* latticeName(Lattice lattice);

/// The field tolerance the grid sampler's filter builds with by default: 0,
/// an exact field (no octree). The sampler decides every point exactly
/// whatever the field, so the octree would only settle the sides of a few
/// surface-free blocks, at the cost of its build.
constexpr double kGridFieldTolerance = 0.0;

struct VolumeGridOptions {
  double radius = 0.02; ///< particle radius r, in the prepared frame
  Lattice lattice = Lattice::SimpleCubic;
  double surfaceClearance = 1.0; ///< keep a particle where its clearance >= surfaceClearance * r (0: centre inside)
  bool invert = false;           ///< sample between the mesh and the box instead
  double boxPadding = 1.0;       ///< invert: the bounding box grown by boxPadding * r on each side
  LatticeOrigin origin = LatticeOrigin::BoundingBox;
  /// Closed meshes' fields (same prepared frame) no particle may enter or come closer to than surfaceClearance * r.
  std::vector<std::shared_ptr<const SignedDistanceField>> obstacles;
  /// Also return each particle's exact signed distance to the mesh (negative
  /// inside): the band's distances plus a search for the particles farther
  /// in, which costs more than the sampling itself (FarDistances in the .cxx).
  bool signedDistance = false;
  /// Refuse (InvalidInput) when the count exceeds this: before sampling when the
  /// estimate (volume / volume per point) is 25% above it, else after counting.
  std::uint64_t maximumParticles = 250'000'000;
  int threads = 0; ///< 0 = all; more than available is clamped (validateOptions() warns)
  /// Bytes the sampling may need (the lattice's bitset, the particles); 0 =
  /// the default of Memory.h (half the usable memory). Checked before
  /// allocating, from the estimate and again from the exact count.
  std::uint64_t memoryLimit = 0;
  /// Bytes the caller allocates per output particle (the filters' points,
  /// cells and arrays), counted in the budget too.
  std::size_t extraBytesPerParticle = 0;
  AxisAlignedMap toPrepared; ///< the field's preparation (input -> prepared frame), for outputFrame
  OutputFrame outputFrame = OutputFrame::InputUnits;
  /// Distributed sampling: sample piece \c piece of \c pieces only, a slab
  /// of whole lattice planes along z (LatticeSlabs.h, balanced by estimated
  /// work). Concatenated in piece order, the pieces' outputs are the
  /// one-piece output bit for bit, for any number of pieces and threads.
  int piece = 0;
  int pieces = 1;
};

struct VolumeGridSamples {
  std::vector<Vec3> positions; ///< in the output frame, sorted by lattice index (k, j, i, m)
  std::vector<double>
      signedDistance;  ///< exact signed distance to the mesh at each particle (prepared frame; empty unless requested)
  double radius = 0.0; ///< r in the output frame (uniform map; else the prepared r)
  LatticeGeometry lattice;                ///< in the prepared frame
  Vec3 anchor = Vec3::Zero();             ///< lattice anchor (prepared frame)
  std::int64_t firstIndex[3] = {0, 0, 0}; ///< lowest cell index (i, j, k) of the sampled range (this piece's slab)
  std::int64_t cellCount[3] = {0, 0, 0};  ///< cells per axis of the sampled range (this piece's slab)

  struct Stats {
    std::uint64_t count = 0;          ///< particles
    std::uint64_t estimatedCount = 0; ///< volume / volumePerPoint, checked before sampling
    std::uint64_t latticePoints = 0;  ///< lattice points in the sampled range
    std::uint64_t bricks = 0;         ///< bricks of 16^3 cells
    std::uint64_t bandBricks = 0;     ///< brick passes with triangles within rho (one per surface)
    std::uint64_t exactDistances = 0; ///< points whose exact distance was computed
    std::uint64_t freeGroups = 0;     ///< surface-free blocks and points that took a neighbour's side
    std::uint64_t fieldSigns = 0;     ///< sides read from the SDF (|value| > error bound)
    std::uint64_t exactSigns = 0;     ///< sides from the field's robust exact sign (the slow fallback)
    std::uint64_t farDistances = 0;   ///< signedDistance: particles farther than rho whose exact distance was searched
    std::uint64_t farEvaluations = 0; ///< point-triangle distances that search took
    bool pointByPoint = false;        ///< a field with sign changes off its surface (open mesh): every point on its own
    double volume = 0.0;              ///< sampled region's volume without obstacles (prepared frame)
    double densityRatio = 0.0;        ///< count * volumePerPoint / volume (1 = lattice rest density)
    double secondsBins = 0.0;         ///< triangle lists per brick
    double secondsClassify = 0.0;
    double secondsEmit = 0.0; ///< positions (and, for open meshes, signed distances)
  } stats;
};

/// Checks every option: \throw InvalidInput naming the first one out of range
/// (by the filters' property name), its value and the valid range. Returns
/// warnings for the documented adjustments: a thread count above the
/// threads available is clamped to them. sampleVolumeGrid() calls it too.
std::vector<std::string> validateOptions(const VolumeGridOptions& options);

/// Samples \p field's domain (VolumeDomain) with a lattice. The field is only
/// read, so it can be reused for any radius, lattice or clearance.
/// \pre the field's mesh (and every obstacle's) is closed and does not cross
/// itself; see VolumeDomain and the note below.
/// \throw InvalidInput for bad options; LimitExceeded for a count above
/// maximumParticles or more memory than memoryLimit (before allocating); Aborted.
/// The output is identical whatever the thread count.
VolumeGridSamples sampleVolumeGrid(const SignedDistanceField& field, const VolumeGridOptions& options,
                                   const Progress& progress = {});

/// Self-intersecting meshes: pseudonormal signs are only consistent on an
/// embedded surface. Where a mesh crosses itself the field's pointwise sign can
/// flip inside one surface-free region, which the sampler's side propagation
/// cannot follow. On the shared dragon (28 self-intersecting faces, signed by
/// pseudonormals) at r = 0.02, x12, the output equals brute-force exact
/// classification at all 9.3 million simple cubic points and differs at 1 to 6
/// of the 18.6 to 20.3 million points of the other lattices; with the field
/// signed by winding number (SdfOptions::sign) it is identical (checked on BCC).

/// The domain sampleVolumeGrid() uses for \p options.
VolumeDomainOptions makeDomainOptions(const VolumeGridOptions& options);

} // namespace leaven

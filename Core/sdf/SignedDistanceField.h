#pragma once
/// \file SignedDistanceField.h
/// The hp-adaptive signed distance field of Koschier, Deul, Brand and Bender
/// (2017): an octree over the padded bounding box whose leaves hold
/// polynomials of total degree p in an orthonormal Legendre basis, fitted by
/// L2 projection to exact distances from a CGAL AABB tree and signed by a
/// robust inside/outside test. Negative inside.
///
/// Contract used by the volume samplers (keep it):
///  - value(), value(p, gradient) and errorBound() are const and thread-safe.
///  - errorBound(p) bounds |value(p) - exactSignedDistance(p)| in the octant
///    of the leaf that holds p: measured at build time on check points with a
///    first-order term and a safety factor (see the .cxx); held at every one
///    of millions of random points in the tests and benchmark, not proven.
///    It is +infinity where the robust sign jumps away from the surface.
///  - exactSignedDistance(p) = exact unsigned distance (AABB tree) with the
///    robust sign; it is what the samplers fall back to near a threshold.
///  - buildCount() counts every construction in the process, so callers can
///    check that changing a sampling parameter does not rebuild the field.

#include "distance/MeshDistance.h"
#include "support/Progress.h"

#include <array>
#include <atomic>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

namespace leaven {

namespace sdf {
class PseudoNormals;
}

/// Which inside/outside test the field uses (see SignMethod).
enum class SignChoice {
  Automatic,    ///< pseudonormals for clean closed meshes (validateMesh: no self-intersection either), winding number
                ///< otherwise
  PseudoNormal, ///< force pseudonormals (only right on clean closed meshes)
  WindingNumber ///< force the generalized winding number
};

struct SdfOptions {
  /// Target error near the surface, relative to the bounding-box diagonal:
  /// the refinement drives an RMS-based estimate of the maximum error below
  /// it. Measured: the maximum near-surface error is within it where the
  /// distance is smooth, up to ~4x at medial-axis kinks of thin parts
  /// (errorBound() is what holds everywhere).
  /// 0: no octree at all (an exact field): every value is the exact signed
  /// distance (an AABB-tree query and the robust sign, microseconds each) and
  /// errorBound() is 0; only the exact oracles are built. For callers that
  /// query few points, or decide exactly anyway (the grid sampler).
  double tolerance = 1e-3;
  int maximumDepth = 10;                       ///< octree depth limit (root = 0), at most 16
  int maximumDegree = 6;                       ///< polynomial degree limit per leaf, at most 10
  double padding = 0.1;                        ///< box growth on each side, relative to the longest bounding-box side
  std::size_t maximumCoefficients = 64u << 20; ///< total coefficient budget
  /// Bytes the build may hold (leaves with their exact samples, the batch
  /// being decided); 0 = the default of Memory.h (half the usable memory).
  /// The refinement stops there (SdfStats::budgetReached), as at the
  /// coefficient budget: a coarser field, never an allocation failure.
  std::uint64_t memoryLimit = 0;
  int threads = 0; ///< 0 = all; more than available is clamped

  int initialDegree = 2; ///< degree of the root cells' first fit (1..maximumDegree)
  /// Far-field weighting: at distance s from the surface the allowed error is
  /// tolerance * diagonal + farFieldSlope * s, so accuracy goes where the
  /// samplers' decisions are made (0 = uniform accuracy).
  double farFieldSlope = 0.05;
  SignChoice sign = SignChoice::Automatic;
  double windingNumberBeta = 2.0;        ///< far-field accuracy of the fast winding number (Barill et al.)
  bool continuity = true;                ///< the post-process that removes jumps across leaf faces
  double continuityPenalty = 0.5;        ///< weight of the change of coefficients against the face jumps
  double continuityGradientWeight = 0.0; ///< weight of the normal-derivative jumps against the value jumps
  double boundSafety = 2.0;              ///< factor on the measured error in errorBound()
  /// When > 0, a second refinement phase splits leaves whose measured bound
  /// exceeds boundRefinement times their target: tighter bounds (fewer exact
  /// fallbacks) near medial-axis kinks, at a build cost that depends on how
  /// thin the object is (see the benchmark). 0 = off.
  double boundRefinement = 0.0;
};

/// How inside/outside is decided.
enum class SignMethod {
  PseudoNormal, ///< angle-weighted pseudonormals (clean closed meshes)
  WindingNumber ///< fast generalized winding number (open, non-manifold, self-intersecting meshes)
};

struct SdfStats {
  std::size_t leaves = 0;
  std::size_t coefficients = 0;
  std::size_t bytes = 0;
  std::vector<std::size_t> degreeHistogram; ///< leaves per degree 0..maximumDegree
  int depthReached = 0;
  double rootCellSize = 0.0;      ///< side of the cubic root cells (leaf side = rootCellSize / 2^depth)
  std::array<int, 3> rootCells{}; ///< root cells per axis (the domain is rootCells * rootCellSize)
  double buildSeconds = 0.0;
  SignMethod sign = SignMethod::PseudoNormal;
  /// On boundary / non-manifold / inconsistent edges, degenerate, duplicate or
  /// self-intersecting (counted for octree fields, whose sign shortcuts avoid
  /// them; 0 in an exact field).
  std::size_t suspectTriangles = 0;

  std::size_t distanceQueries = 0;   ///< exact closest-point queries made by the build
  std::size_t windingQueries = 0;    ///< fast winding number evaluations made by the build
  std::size_t pRefinements = 0;      ///< degree raised by one
  std::size_t hRefinements = 0;      ///< cell split into 8
  std::size_t trimmedLeaves = 0;     ///< leaves whose degree was lowered after the refinement
  bool budgetReached = false;        ///< maximumCoefficients or memoryLimit stopped the refinement
  std::size_t leavesAboveTarget = 0; ///< leaves whose estimate still exceeds their target (depth/degree/budget limits)
  int continuityIterations = 0;      ///< conjugate gradient iterations (at most 50)
  double jumpBefore = 0.0;           ///< RMS value jump over shared faces before the post-process
  double jumpAfter = 0.0;            ///< ... and after
  std::size_t unboundedLeaves = 0;   ///< leaves with an infinite errorBound (a sign jump off the surface)
  /// The robust sign may change away from the surface, so it is not constant
  /// in surface-free balls (an open mesh: its winding number passes 1/2
  /// across a hole). Octree fields: some leaf found such a jump
  /// (unboundedLeaves > 0). Exact fields: the sign is the winding number and
  /// the mesh is not a cycle (MeshReport::unbalancedEdges > 0).
  bool signJumpsOffSurface = false;
  double maximumFiniteBound = 0.0; ///< largest finite errorBound over the leaves (far field: large)
  double secondsRefinement = 0.0, secondsContinuity = 0.0, secondsBounds = 0.0;
};

/// Checks every option: \throw InvalidInput naming the first one out of range,
/// its value and the valid range. Options the filters expose are named as
/// their properties, with \p prefix ("Sdf" for the volume samplers'
/// SdfTolerance ...); the others as SdfOptions::member. Tolerance must lie in
/// (0, 1]. Returns warnings for the documented adjustments (a thread count
/// above the threads available is clamped to them). The constructor calls it.
std::vector<std::string> validateOptions(const SdfOptions& options, const std::string& prefix = "");

class SignedDistanceField {
public:
  /// Builds the field for \p mesh (already prepared). \throw InvalidInput, Aborted
  SignedDistanceField(const TriangleMesh& mesh, const SdfOptions& options, const Progress& progress = {});
  ~SignedDistanceField();
  SignedDistanceField(SignedDistanceField&&) noexcept;
  SignedDistanceField& operator=(SignedDistanceField&&) noexcept;

  /// Approximate signed distance; outside the domain, and everywhere in an
  /// exact field (tolerance 0), exactSignedDistance().
  double value(const Vec3& p) const;
  double value(const Vec3& p, Vec3& gradient) const;
  /// Bound on |value(p) - exact signed distance at p|: 0 outside the domain
  /// (value() is exact there), +infinity in a leaf where the measured sign
  /// jumps away from the surface (open meshes), so callers fall back to exact.
  double errorBound(const Vec3& p) const;
  /// value() and errorBound() with one descent of the octree.
  double valueAndBound(const Vec3& p, double& bound) const;
  /// Parallel batch query.
  void values(const std::vector<Vec3>& points, std::vector<double>& out) const;

  double exactSignedDistance(const Vec3& p) const;
  bool exactInside(const Vec3& p) const;
  /// exactInside() when p's closest point \p c (exact().closest(p)) is known.
  bool exactInside(const Vec3& p, const MeshDistance::Closest& c) const;
  /// exactInside(p), and in \p holdsWithin the radius of a ball around p
  /// over which that side holds, for a ball of radius \p surfaceFree around p
  /// that the surface does not enter: surfaceFree itself when the sign cannot
  /// change off the surface (pseudonormals, or a winding number without
  /// unbalanced edges), else as far as the winding number's gradient bound
  /// keeps it from reaching 1/2 (WindingNumber::gradientBound(), with a margin
  /// for its far-field approximation), possibly 0.
  bool exactInside(const Vec3& p, double surfaceFree, double& holdsWithin) const;

  const Box3& domain() const;     ///< padded box the octree covers
  const Box3& meshBounds() const; ///< the mesh's own bounding box
  const SdfStats& stats() const;
  const SdfOptions& options() const;
  const MeshDistance& exact() const;
  std::uint64_t meshHash() const;
  /// Built with tolerance 0: no octree, every query exact.
  bool isExact() const;
  /// The mesh's angle-weighted pseudonormals when the field signs by them
  /// (SignMethod::PseudoNormal), else possibly null.
  const sdf::PseudoNormals* pseudoNormals() const;
  /// +1, or -1 for a mesh wound inward (its normals point inside): the factor
  /// the sign tests apply to normals and winding numbers.
  double orientation() const;

  /// Binary format with a magic, a version and the mesh's hash.
  void save(std::ostream& out) const;
  /// \throw InvalidInput when the file is not an SDF, has another version, or
  /// was built for another mesh.
  static SignedDistanceField load(std::istream& in, const TriangleMesh& mesh);

  /// Constructions (not loads) so far in this process.
  static std::size_t buildCount();

private:
  SignedDistanceField();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The points origin + spacing * (i, j, k) of an image, i from first[0] to
/// first[0] + count[0] - 1 (likewise j, k), listed with i fastest, then j, k.
struct GridPoints {
  Vec3 origin = Vec3::Zero();
  double spacing = 1.0;
  std::array<std::int64_t, 3> first{0, 0, 0};
  std::array<std::int64_t, 3> count{0, 0, 0};
};

/// The field on an image: values[n] = valueFactor * value(p_n) and
/// gradients[3n + a] = valueFactor * gradientFactor[a] * gradient(p_n)[a]
/// (the factors change sign or units), in parallel in the caller's thread
/// arena, with progress and abort. O(points * query).
void sampleOnGrid(const SignedDistanceField& field, const GridPoints& grid, double valueFactor,
                  const Vec3& gradientFactor, double* values, double* gradients, const Progress& progress = {});

} // namespace leaven

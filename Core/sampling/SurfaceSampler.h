#pragma once
/// \file SurfaceSampler.h
/// Poisson-disk sampling of a triangle surface: Algorithm 1 of the paper
/// (after Wei 2008 and Bowers et al. 2010), run in parallel over 27 phase
/// groups of cells, followed by an optional fill pass that makes the sampling
/// maximal (every surface point within d of a sample).

#include "mesh/MeshPreparation.h"
#include "support/Progress.h"

#include <cstdint>
#include <string>
#include <vector>

namespace leaven {

class PieceExchange;

enum class DistanceNorm {
  Euclidean, ///< straight-line distance
  Geodesic   ///< Bowers et al.'s approximation from the two face normals
};

struct SurfaceOptions {
  double minimumDistance =
      0.0;               ///< d, in the prepared frame; 0 = automatic (kAutomaticLengthFraction of the longest side)
  double density = 40.0; ///< rho_S: candidates = rho_S * area / (pi d^2)
  int trials = 10;       ///< n: candidates tried per cell
  DistanceNorm norm = DistanceNorm::Euclidean;
  std::uint64_t seed = 0;
  bool fillGaps = true; ///< after the trials, fill every gap (maximal sampling)
  int threads = 0;      ///< 0 = all; more than available is clamped (validateOptions() warns)
  PreparationOptions preparation;
  OutputFrame outputFrame = OutputFrame::InputUnits;
  /// Bytes the sampling may need (candidates, grid, output); 0 = the default
  /// of Memory.h (half the usable memory). Checked before allocating.
  std::uint64_t memoryLimit = 0;
  /// Bytes the caller allocates per output sample (the filters' points, cells
  /// and arrays), counted in the budget too.
  std::size_t extraBytesPerSample = 0;

  /// Distributed sampling (ParaView under MPI): piece \c piece of \c pieces
  /// returns the samples of its slab of whole brick layers of the Poisson grid
  /// along z, the slabs balanced by the surface area in each layer (the work
  /// of the trials and the fill is about proportional to it). Output order is
  /// z-major, so the pieces' samples concatenated in piece order are the
  /// one-piece output bit for bit, for any number of pieces and threads.
  int piece = 0;
  int pieces = 1;
  /// How this piece talks to the others: each runs the 27 phases on its own
  /// bricks and, after each phase, hands the samples it placed within
  /// kGhostLayers brick layers of another piece's slab to that piece. Every
  /// piece must call sampleSurface() with the same options but \c piece.
  /// nullptr with pieces > 1: this process samples the whole surface and
  /// keeps its slab (the same output, not faster).
  PieceExchange* exchange = nullptr;
};

/// Brick layers (of side sqrt(3) d) next to a piece's slab whose samples it
/// receives from the other pieces: enough for every test of the trials and the
/// fill pass that decides a sample of the slab (SurfaceSampler.cxx says why).
constexpr std::int64_t kGhostLayers = 10;

struct SurfaceSamples {
  std::vector<Vec3> positions;         ///< in the output frame
  std::vector<Vec3> normals;           ///< unit normal of the triangle each sample lies on
  std::vector<std::int32_t> triangles; ///< input triangle id of each sample
  double minimumDistance = 0.0;        ///< d used, in the prepared frame (resolved when automatic)
  double radius = 0.0;                 ///< d expressed in the output frame (uniform scale; else prepared d)
  AxisAlignedMap toPrepared;           ///< input frame -> prepared frame

  struct Stats {
    double area = 0.0; ///< prepared-frame surface area
    std::size_t candidates = 0;
    std::size_t cells = 0;       ///< cells holding at least one candidate
    std::size_t afterTrials = 0; ///< samples placed by the n trials
    std::size_t afterFill = 0;   ///< samples after the fill pass (= afterTrials without it)
    int fillRounds = 0;
    std::size_t fillPieceVisits = 0; ///< triangles (first round) and pieces of them the fill examined, over its rounds
    double secondsTrials = 0.0;
    double secondsFill = 0.0;
    // Distributed sampling: this piece's steps, buffers sent (one per peer
    // and step, empty ones included), bytes sent and samples received.
    std::size_t exchangeSteps = 0;
    std::size_t exchangeBuffers = 0;
    std::size_t exchangeBytes = 0;
    std::size_t ghostSamples = 0;
  } stats;

  /// This piece's slab: brick layers [firstLayer, firstLayer + layers) (the
  /// whole grid for one piece), and the pieces it exchanges with.
  std::int64_t firstLayer = 0;
  std::int64_t layers = 0;
  std::vector<int> peers;
  /// pieces > 1: the samples of the other pieces within kNeighbourLayers
  /// brick layers below (before) and above (after) the slab, in output order
  /// and frame; without an exchange, all of them. Per-particle measures over
  /// a neighbourhood (boundary volumes) need them.
  std::vector<Vec3> neighboursBefore, neighboursAfter;
  static constexpr std::int64_t kNeighbourLayers = 3; ///< 3 sqrt(3) d > 2 d, the volumes' kernel support
};

/// Checks every option: \throw InvalidInput naming the first one out of range
/// (by the filters' property name), its value and the valid range. Returns
/// warnings for the documented adjustments: a thread count above the
/// threads available is clamped to them. sampleSurface() calls it too.
std::vector<std::string> validateOptions(const SurfaceOptions& options);

/// \pre validateOptions(options) does not throw.
/// \throw InvalidInput for bad options or a mesh without area; LimitExceeded
/// when the estimated memory exceeds options.memoryLimit (before allocating);
/// Aborted.
/// Output order is fixed by the seed (sorted by cell), whatever the thread count.
SurfaceSamples sampleSurface(const TriangleMesh& mesh, const SurfaceOptions& options, const Progress& progress = {});

/// The geodesic approximation of Bowers et al. between p (normal np) and q (normal nq).
double geodesicDistance(const Vec3& p, const Vec3& np, const Vec3& q, const Vec3& nq);

} // namespace leaven

#pragma once
/// \file VolumeBlueNoiseSampler.h
/// Blue-noise volume sampling, the paper's novel method (section 3.2): cells
/// of side 2r / sqrt(3) over the sampling box, rho_V candidates per cell
/// uniform in the cell (so rho_V * N in all), kept where the volume domain
/// says inside with the clearance rule, then the trial loop of the surface
/// sampler with the Euclidean distance and minimum distance 2r.
///
/// Candidates are drawn per cell when a trial needs them (draw t of cell c is
/// a pure function of (seed, c, t)), so memory is proportional to the cells
/// the domain may reach, not to rho_V times the box.
///
/// Beyond the paper: a fill pass that makes the packing maximal (every domain
/// point within 2r of a particle), and an optional SPH relaxation toward
/// uniform density (SphRelaxation.h) that keeps every particle inside with its
/// clearance and the 2r spacing, followed by the fill again (maximal again).
/// Relaxation runs in three rounds, each followed by the fill: the first moves
/// every particle and the fill searches every cell; the particles that fill
/// adds sit in the gaps the moves opened and are about 20 % denser than the
/// mean (measured: a relaxed packing's neighbours are farther than 2r apart),
/// so the next rounds relax only the particles within 4r of one the fill just
/// added, and their fill searches only the cells within 2r of where a
/// particle moved from (a gap can only open there: the packing was maximal).

#include "domain/VolumeDomain.h"
#include "mesh/MeshPreparation.h"
#include "sph/SphDensity.h"
#include "support/Progress.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace leaven {

class PieceExchange;

/// The SDF tolerance a blue-noise field needs: the field only culls (exact
/// distances decide near the clearance), so a coarse field gives the same
/// particles and builds about ten times faster than SdfOptions' default.
constexpr double kBlueNoiseFieldTolerance = 1e-2;

struct VolumeBlueNoiseOptions {
  double radius = 0.02;  ///< particle radius r (prepared frame); minimum distance 2r
  double density = 10.0; ///< rho_V: candidates per cell (the paper recommends rho_V = trials)
  int trials = 10;       ///< n
  std::uint64_t seed = 0;
  double surfaceClearance = 1.0; ///< keep SDF < -surfaceClearance * r (0: centre inside)
  bool invert = false;           ///< sample between the mesh and the padded box instead
  double boxPadding = 1.0;       ///< invert: the bounding box grown by boxPadding * r on each side
  /// Closed meshes' fields (same prepared frame) no particle may enter or come closer to than surfaceClearance * r.
  std::vector<std::shared_ptr<const SignedDistanceField>> obstacles;
  bool maximal = true;      ///< after the trials, fill every gap (maximal Poisson-disk packing)
  bool relax = false;       ///< move particles toward uniform SPH density (SphRelaxation.h), then refill
  int relaxIterations = 20; ///< over the three rounds of relaxation and refill: 10, 6 and 4
  /// Measure the SPH density statistics (stats.before, after, restVolume, suggestedMass; O(n k) plus a
  /// depth query per particle). Relax measures them whatever this says; without either they stay 0.
  bool computeDensityStatistics = false;
  /// rho_0 of the SPH statistics (SphDensity.h: h = 2r, mass rho_0 (2r)^3); 0 (none given): they are
  /// relative, rho / rho_0, and suggestedMass is 0. Relaxation does not depend on it.
  double restDensity = 0.0;
  std::uint64_t maximumParticles = 250'000'000; ///< refuse above this (estimated from the volume)
  int threads = 0;                              ///< 0 = all; more than available is clamped (validateOptions() warns)
  /// Bytes the sampling may need (cells, particles, statistics); 0 = the
  /// default of Memory.h (half the usable memory). Checked before allocating.
  std::uint64_t memoryLimit = 0;
  /// Bytes the caller allocates per output particle (the filters' points,
  /// cells and arrays), counted in the budget too.
  std::size_t extraBytesPerParticle = 0;
  AxisAlignedMap toPrepared; ///< the field's preparation (input -> prepared frame), for outputFrame
  OutputFrame outputFrame = OutputFrame::InputUnits;

  /// Distributed sampling (ParaView under MPI), as the surface sampler's
  /// (SurfaceOptions::piece): piece \c piece of \c pieces returns the
  /// particles of its slab of whole brick layers along z (balanced by the
  /// mesh's cross-sections, LatticeSlabs.h), and the pieces in piece order are
  /// the one-piece output bit for bit. The trials and the fill run on the
  /// piece's own bricks; after each phase the particles placed within
  /// kBlueNoiseGhostLayers layers of a peer's slab go to it. Relax: the
  /// relaxation is global (every particle moves, every iteration), so each
  /// process then samples everything and keeps its slab (the same output,
  /// not faster); likewise without an exchange.
  int piece = 0;
  int pieces = 1;
  PieceExchange* exchange = nullptr;
};

/// Brick layers (of side 2 r sqrt(3)) of the other pieces' particles a piece
/// receives: the conflict stencil needs one, the volumes' kernel support
/// (4 r) two, so three.
constexpr std::int64_t kBlueNoiseGhostLayers = 3;

struct VolumeBlueNoiseSamples {
  std::vector<Vec3> positions; ///< in the output frame, in cell order
  double radius = 0.0;         ///< r in the output frame (uniform map; else the prepared r)

  struct Stats {
    std::size_t cells = 0;       ///< cells the domain may reach
    std::size_t insideCells = 0; ///< of which entirely inside (no per-candidate test)
    std::size_t afterTrials = 0;
    std::size_t afterFill = 0; ///< = afterTrials without the fill
    int fillRounds = 0;
    double volume = 0.0;       ///< sampled region's volume without obstacles (prepared frame)
    double latticeRatio = 0.0; ///< count / (volume / (2r)^3): 1 = a simple cubic lattice's count
    /// With density statistics (computeDensityStatistics or relax): the SPH density
    /// (SphDensity.h: cubic spline, h = 2r, mass rho_0 (2r)^3) of the interior particles
    /// (deeper than 4r), before and after relaxation and refill (after = before without
    /// relaxation); relative to rho_0 without a rest density. Else all 0.
    DensityStatistics before, after;
    int relaxIterations = 0;                ///< relaxation iterations run
    int refillRounds = 0;                   ///< fill rounds after relaxation
    std::size_t refilled = 0;               ///< particles the fill added after relaxation
    double minimumDistanceAfterRelax = 0.0; ///< smallest pair distance / 2r after relaxation (0 without it)
    /// With density statistics: the volume per particle that starts the interior at rest density
    /// by that measure, 1 / mean sum_j W (output frame), and rho_0 times it (0 without a rest density).
    double restVolume = 0.0;
    double suggestedMass = 0.0;
    double secondsSetup = 0.0, secondsTrials = 0.0, secondsFill = 0.0, secondsRelax = 0.0;
    double secondsRefill = 0.0, secondsStatistics = 0.0;
    // Distributed sampling: this piece's steps, buffers and bytes sent, particles received.
    std::size_t exchangeSteps = 0, exchangeBuffers = 0, exchangeBytes = 0, ghostParticles = 0;
  } stats;

  /// This piece's slab of brick layers, its peers, and (pieces > 1) the other
  /// pieces' particles within kBlueNoiseGhostLayers layers below and above it,
  /// in output order and frame (all of them when this process sampled
  /// everything). With pieces > 1 the cell counts and statistics are the
  /// piece's (the density statistics over its particles, with their
  /// neighbours from the other pieces).
  std::int64_t firstLayer = 0, layers = 0;
  std::vector<int> peers;
  bool distributed = false;
  std::vector<Vec3> neighboursBefore, neighboursAfter;
};

/// Checks every option: \throw InvalidInput naming the first one out of range
/// (by the filters' property name), its value and the valid range. Returns
/// warnings for the documented adjustments: a thread count above the
/// threads available is clamped to them. sampleVolumeBlueNoise() calls it too.
std::vector<std::string> validateOptions(const VolumeBlueNoiseOptions& options);

/// \pre the field's mesh (and every obstacle's) is closed; see VolumeDomain.
/// \throw InvalidInput for bad options; LimitExceeded for too many particles
/// or more memory than options.memoryLimit (estimated before allocating); Aborted.
/// The output is identical whatever the thread count.
VolumeBlueNoiseSamples sampleVolumeBlueNoise(const SignedDistanceField& field, const VolumeBlueNoiseOptions& options,
                                             const Progress& progress = {});

/// The domain sampleVolumeBlueNoise() uses for \p options.
VolumeDomainOptions makeDomainOptions(const VolumeBlueNoiseOptions& options);

/// SPH density statistics of \p positions (prepared frame) in \p domain, with
/// the measure of SphDensity.h for spacing 2r (r of the domain) over the
/// particles deeper than 4r (interiorParticles() of SphRelaxation.h).
DensityStatistics sphDensity(const std::vector<Vec3>& positions, const VolumeDomain& domain, double restDensity);

} // namespace leaven

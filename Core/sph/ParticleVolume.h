#pragma once
/// \file ParticleVolume.h
/// The volume each particle stands for, the per-particle data a simulator
/// reads (`Volume`, and `Mass` = rho_0 * Volume), for the three samplers:
///
///  - Lattice (grid sampler): the lattice's volume per point, (2r)^3 simple
///    cubic, 4 sqrt(2) r^3 FCC and HCP, 32 r^3 / (3 sqrt(3)) BCC. Exact; the
///    sum is count times it, which is the sampled volume only as far as the
///    lattice fills it (the grid sampler's DensityRatio).
///  - Blue noise: the SPH number-density volume 1 / sum_j W(x_i - x_j), with
///    the measure of SphDensity.h (cubic spline, h = 2r, support 4r), for
///    every particle deeper than one spacing (2r) inside the clearance
///    surface; the particles of that first layer, which stand for the
///    clearance layer between them and the surface (and the obstacles, and
///    with Invert the box's walls), are scaled by one common factor so that
///    the volumes sum exactly to the domain's volume. Chosen over a clipped
///    Voronoi volume because it is what an SPH code sees: with m_i = rho_0
///    V_i its own density estimate (same kernel) starts at rho_0 in the
///    interior, and the interior masses are not biased by the boundary. (A
///    rescale of all particles would be: the raw sum falls 4-5 % short of the
///    domain on the shared meshes, mostly the clearance layer, and that would
///    start the interior 4-5 % compressed, more than the density spread of a
///    relaxed packing.) The first layer: the particles closer than the
///    clearance plus 2r to the surface, to an obstacle or (Invert) to the
///    box's walls, decided by the fields where their error bounds allow and
///    by a bounded exact search otherwise. Its factor is reported (measured
///    1.16 on the bunny x2 to 1.30 on the dragon x12 at r = 0.02, the
///    first layer holding 27 % to 13 % of the particles). Cost O(n k) (k neighbours in 27 bins,
///    SphDensity.h) plus one field value per particle and surface, and an
///    exact search where the field's bound does not decide.
///  - Surface (boundary particles): the volume of Akinci et al. 2012,
///    "Versatile rigid-fluid coupling for incompressible SPH",
///    V_b = 1 / sum_k W(x_b - x_k) over the boundary samples k (b included),
///    with the cubic spline of SphDensity.h, h = d (the surface spacing),
///    support 2d; their psi_b(rho_0) = rho_0 V_b is the `Mass`. Same cost.
///
/// The functions take the particles as a sampler returns them (output frame,
/// with the map to the prepared frame), compute in the prepared frame where
/// the sampler's lengths hold, and return volumes in the output frame's unit:
/// prepared volumes over scale_x scale_y scale_z in Input Units (exact for a
/// volume even under a non-uniform Scale). Parallel, deterministic: the
/// output does not depend on the thread count.

#include "domain/VolumeDomain.h"
#include "mesh/MeshPreparation.h"
#include "sdf/SignedDistanceField.h"

#include <memory>
#include <string>
#include <vector>

namespace leaven {

class PieceExchange;

struct ParticleVolumeOptions {
  /// rho_0 for the Mass array and the SPH statistics; 0 = none given: no mass (and relative densities).
  double restDensity = 0.0;
};

struct ParticleVolumes {
  std::vector<double> volume;        ///< per particle, in the output frame's unit cubed
  std::string method;                ///< "Lattice", "SphNumberDensity" or "AkinciBoundary"
  std::string kernel;                ///< "CubicSplineM4", or "" for the lattice
  double smoothingLength = 0.0;      ///< h (prepared frame); 0 for the lattice
  double support = 0.0;              ///< 2h (prepared frame); 0 for the lattice
  double scale = 1.0;                ///< blue noise: the first layer's factor (all particles' without one); else 1
  std::size_t boundaryParticles = 0; ///< blue noise: particles of the first layer, scaled
  double rawSum = 0.0;               ///< blue noise: sum of 1 / sum_j W before the scaling (output frame)
  double target = 0.0;               ///< blue noise: the volume the sum is made equal to (output frame); else 0
  double sum = 0.0;                  ///< sum of volume (output frame)
  double seconds = 0.0;
};

/// Every one of \p count particles gets \p volumePerPoint (prepared frame).
ParticleVolumes latticeVolumes(std::size_t count, double volumePerPoint, const AxisAlignedMap& toPrepared,
                               OutputFrame frame);

/// The blue-noise estimate for particles in \p field's domain (VolumeDomain,
/// prepared frame, as the sampler's makeDomainOptions() makes it), whose
/// volume is the domain's (VolumeDomain::volume()) less the enclosed volume of
/// each obstacle (exact when they lie in the domain and do not overlap). An
/// empty set gives no volumes. When no particle lies in the first layer or
/// its factor would not be positive, every particle is scaled instead
/// (boundaryParticles = 0). \throw InvalidInput as VolumeDomain does, or for a
/// domain without volume while there are particles.
ParticleVolumes blueNoiseVolumes(const std::vector<Vec3>& positions, const SignedDistanceField& field,
                                 const VolumeDomainOptions& domain, const AxisAlignedMap& toPrepared, OutputFrame frame,
                                 int threads = 0);

/// Akinci et al.'s boundary volumes of surface samples of spacing \p spacing
/// (d, prepared frame). \throw InvalidInput for a spacing that is not finite and positive.
ParticleVolumes boundaryVolumes(const std::vector<Vec3>& positions, double spacing, const AxisAlignedMap& toPrepared,
                                OutputFrame frame, int threads = 0);

/// boundaryVolumes() of positions[first, first + count) only, in a piece of a
/// distributed sampling: the other positions are the other pieces' samples
/// next to it (every neighbour within 2 spacing must be there), all in the
/// whole sampling's order, and the neighbour bins are laid out for the whole
/// sampling (\p layout: preparedLayout() of all its samples; \p total: their
/// number), so that each volume is boundaryVolumes()'s on the whole set bit
/// for bit. \c sum is the piece's. \throw InvalidInput as boundaryVolumes().
ParticleVolumes boundaryVolumesOfPiece(const std::vector<Vec3>& positions, std::size_t first, std::size_t count,
                                       const Box3& layout, std::size_t total, double spacing,
                                       const AxisAlignedMap& toPrepared, OutputFrame frame, int threads = 0);

/// blueNoiseVolumes() of positions[first, first + count) in piece \p piece of
/// \p pieces of a distributed sampling (the other positions: the other
/// pieces' particles next to it, kBlueNoiseGhostLayers layers, all in the
/// whole set's order), equal to blueNoiseVolumes() on the whole set bit for
/// bit: the neighbour bins are laid out for the whole set and the sums that
/// scale the first layer are folded in the whole set's order, piece after
/// piece. Every piece calls it (pieces + 1 steps of \p exchange). Without an
/// exchange \p positions is the whole set and the slab is cut from its
/// volumes. \c sum is the piece's. \throw InvalidInput as blueNoiseVolumes();
/// PieceFailed.
ParticleVolumes blueNoiseVolumesOfPiece(const std::vector<Vec3>& positions, std::size_t first, std::size_t count,
                                        const SignedDistanceField& field, const VolumeDomainOptions& domainOptions,
                                        const AxisAlignedMap& toPrepared, OutputFrame frame, int piece, int pieces,
                                        PieceExchange* exchange, int threads = 0);

/// The bounds boundaryVolumes() lays its neighbour bins out by: those of the
/// positions in the prepared frame (empty for none). The union of the
/// pieces' layouts is the whole set's.
Box3 preparedLayout(const std::vector<Vec3>& positions, const AxisAlignedMap& toPrepared, OutputFrame frame);

/// rho_0 * volume, per particle. \throw InvalidInput for a rest density that is not finite and positive.
std::vector<double> particleMasses(const std::vector<double>& volume, double restDensity);

} // namespace leaven

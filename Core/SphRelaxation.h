#pragma once
/// \file SphRelaxation.h
/// Relaxation of a volume packing toward uniform SPH density (the measure of
/// SphDensity.h), for the blue-noise sampler's Relax.
///
/// What it optimises: the density constraints C_i = rho_i / rho_bar - 1 = 0 of
/// the interior particles (those deeper than the kernel's support below the
/// surface; rho_bar their mean), solved as position-based dynamics solves a
/// fluid's incompressibility: Macklin and Mueller 2013, "Position Based
/// Fluids", one Jacobi Gauss-Newton step per iteration,
///   lambda_i = -C_i / sum_k |grad_k C_i|^2,
///   dx_k = omega sum_i lambda_i grad_k C_i
///        = omega (m / rho_bar) sum_j (lambda_k + lambda_j) grad W(x_k - x_j),
/// with lambda = 0 for the particles that are not interior. Each step is the
/// least-squares (Gauss-Newton) step on sum_i C_i^2, the squared density
/// deviation, with the diagonal of J J^T: per-particle step sizes, so every
/// particle converges at its own rate, not at the rate the largest gradient
/// allows. The particles between the first layer and the interior move too
/// (their own densities are not constrained, they only serve the interior's),
/// so the first interior layer is not held against a fixed random wall.
///
/// What it keeps: no pair closer than 2r (moves that would bring a pair
/// closer than 2r, or closer than it was, are undone until none does), and
/// every particle in the domain with its clearance (VolumeDomain): a particle
/// travels at most half the skin from where it started, and only when no
/// surface (mesh, obstacle, inverted the box's walls) comes within the
/// clearance plus half the skin of that start (decided once per call: the
/// field where its error bound decides, else a bounded exact search), so the
/// domain needs no query while relaxing; a move that would leave that ball is
/// halved twice, then dropped. The particles of the first layer, which have
/// no room, stay: they are the wall the interior settles against. A move is
/// at most maximumStep * r.
///
/// Cost per iteration O(n k), k the neighbours within the support plus the
/// skin, listed once per call (particles in Morton order, so neighbours lie
/// close in memory); the undo rounds after the first only look next to the
/// moves just undone. Jacobi updates in a fixed order: the result does not
/// depend on the thread count. Called in rounds by the blue-noise sampler,
/// with the fill in between (VolumeBlueNoiseSampler.h).

#include "Progress.h"
#include "SphDensity.h"
#include "VolumeDomain.h"

#include <vector>

namespace leaven {

struct SphRelaxationOptions {
  int iterations = 10;
  double relaxationFactor = 1.0; ///< omega, the share of the Jacobi step taken
  double momentum = 0.5;         ///< beta, the share of the last iteration's move added to the step (heavy ball)
  double maximumStep = 0.2;      ///< per iteration and particle, times r
  double skin = 1.0;             ///< the pair list's extra reach, times r; a particle travels at most half of it
};

struct SphRelaxationStats {
  std::size_t interior = 0;      ///< particles with a density constraint
  DensityStatistics before;      ///< over them, at the start
  int iterations = 0;            ///< run (fewer when nothing moves)
  std::size_t undoneMoves = 0;   ///< moves undone for the spacing, over all iterations
  std::size_t moved = 0;         ///< particles that end elsewhere than they started
  double mean = 0.0;             ///< rho_bar, the constrained particles' mean density at the last iteration
};

/// Particles deeper than \p depth inside the sampled region: at least that
/// far from the mesh's surface (on the domain's side), from every obstacle and,
/// inverted, from the padded box's walls. From the field's value where its
/// error bound decides, else the exact distance. Parallel, deterministic.
std::vector<char> interiorParticles(const std::vector<Vec3>& positions, const VolumeDomain& domain, double depth,
                                    const Progress& progress = {});

/// Relaxes \p positions (prepared frame, in \p domain, no pair closer than
/// 2r of the domain) with the constraints of the interior particles
/// (interiorParticles() at measure.interiorDepth()). \throw Aborted
SphRelaxationStats relaxSphDensity(std::vector<Vec3>& positions, const VolumeDomain& domain, const SphMeasure& measure,
                                   const SphRelaxationOptions& options, const Progress& progress = {},
                                   const std::vector<char>& movable = {});

} // namespace leaven

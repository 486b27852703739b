#pragma once
/// \file SphRelaxation.h
/// Relaxation of a volume packing toward uniform SPH density (the measure of
/// SphDensity.h), for the blue-noise sampler's Relax.
///
/// What it optimises: the density constraints C_i = rho_i / rho_bar - 1 = 0 of
/// the constrained particles (those that may end in the interior: deeper than
/// the interior depth, the kernel's support, less half the skin; rho_bar their
/// mean), solved as position-based dynamics solves a fluid's
/// incompressibility: Macklin and Mueller 2013, "Position Based Fluids", one
/// Jacobi Gauss-Newton step per iteration,
///   lambda_i = -C_i / sum_k |grad_k C_i|^2,
///   dx_k = omega sum_i lambda_i grad_k C_i + beta dx_k(last iteration)
///        = omega (m / rho_bar) sum_j (lambda_k + lambda_j) grad W(x_k - x_j) + beta dx_k(last),
/// with lambda = 0 for the particles that are not constrained. Each step is the
/// least-squares (Gauss-Newton) step on sum_i C_i^2, the squared density
/// deviation, with the diagonal of J J^T: per-particle step sizes, so every
/// particle converges at its own rate, not at the rate the largest gradient
/// allows. The heavy-ball term (Polyak momentum, beta = 0.5) carries on the
/// last accepted move: the Jacobi steps damp the error's long waves slowly,
/// and with it 7 iterations do what 10 did (armadillo x6: spread 1.6 %; 10
/// give 1.26 % instead of 1.59 %). The particles between the first layer and
/// the constrained ones move too (their own densities are not constrained,
/// they only serve their neighbours'), so the first constrained layer is not
/// held against a fixed random wall; constraining every particle that may end
/// in the interior means that every particle the statistics count was relaxed.
///
/// What it keeps: no pair closer than 2r, and every particle in the domain with
/// its clearance (VolumeDomain). Of a pair that a step would bring closer than
/// 2r (or than it was), the particle that moves farther yields: its move is
/// undone, and again next to the moves just undone until no pair is in
/// conflict (undoing both, as before, stopped about half the moves of each
/// iteration and slowed the convergence). A particle travels at most half
/// the skin from where it started, and only when no surface (mesh, obstacle,
/// inverted the box's walls) comes within the clearance plus half the skin of
/// that start (decided once per call: the field where its error bound decides,
/// else a bounded exact search; the three depths a particle needs from one
/// value of the field), so the domain needs no query while relaxing; a move
/// that would leave that ball is halved twice, then dropped. The particles of
/// the first layer, which have no room, stay: they are the wall the interior
/// settles against. A move is at most maximumStep * r.
///
/// Local relaxation: with a movable mask, only the masked particles move; the
/// particles within the list's reach of them are constrained, and those within
/// that reach of the constrained are read as fixed neighbours. The others are
/// not touched: the cost is that of the region, not of the packing (the
/// sampler's later rounds relax around the particles its fill added).
///
/// Cost: O(n k) per iteration, k the neighbours within the support plus the
/// skin (about 45), listed once per call (particles in Morton order, so
/// neighbours lie close in memory; bins of half the list's reach); the sums
/// read single-precision copies of the positions, without a branch per pair;
/// the conflict rounds after the first only look at the pairs of the moves
/// just undone. A masked call costs O(n) for the mask, plus O(m k) per
/// iteration for the m particles of the region. Jacobi updates in a fixed
/// order: the result does not depend on the thread count. Called in rounds by
/// the blue-noise sampler, with the fill in between (VolumeBlueNoiseSampler.h).

#include "domain/VolumeDomain.h"
#include "sph/SphDensity.h"
#include "support/Progress.h"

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
  std::size_t interior = 0;    ///< particles with a density constraint
  DensityStatistics before;    ///< over them, at the start
  int iterations = 0;          ///< run (fewer when nothing moves)
  std::size_t undoneMoves = 0; ///< moves undone for the spacing, over all iterations
  std::size_t moved = 0;       ///< particles that end elsewhere than they started
  double mean = 0.0;           ///< rho_bar, the constrained particles' mean density at the last iteration
};

/// Particles deeper than \p depth inside the sampled region: at least that
/// far from the mesh's surface (on the domain's side), from every obstacle and,
/// inverted, from the padded box's walls. From the field's value where its
/// error bound decides, else the exact distance. Parallel, deterministic.
std::vector<char> interiorParticles(const std::vector<Vec3>& positions, const VolumeDomain& domain, double depth,
                                    const Progress& progress = {});

/// Relaxes \p positions (prepared frame, in \p domain, no pair closer than
/// 2r of the domain) with the constraints of the particles deeper than
/// measure.interiorDepth() less half the skin; stats.before is over those
/// deeper than the depth itself (interiorParticles()). With \p movable (one
/// entry per particle; empty: all), only the particles it marks may move.
/// \throw InvalidInput for a mask of the wrong size; Aborted
SphRelaxationStats relaxSphDensity(std::vector<Vec3>& positions, const VolumeDomain& domain, const SphMeasure& measure,
                                   const SphRelaxationOptions& options, const Progress& progress = {},
                                   const std::vector<char>& movable = {});

} // namespace leaven

#pragma once
/// \file SdfContinuity.h
/// Internal to the signed distance field: the continuity post-process of
/// Koschier et al. Leaf polynomials fitted cell by cell jump across shared
/// faces. We minimise, over all coefficients c,
///
///   sum over shared faces F (K small side, L the neighbour, |L| >= |K|) of
///       (h_K/2)^2 * ( ||[f]||^2 + gamma * ||(h_K/2) [d f / d n]||^2 )   (L2 over F, reference scaling)
///   + mu * sum over leaves K of (h_K/2)^2 * s_K * ||c_K - c0_K||^2
///
/// with s_K = (tightest target / target of K)^2: leaves with a tight
/// tolerance (near the surface) resist change, coarse far-field leaves absorb
/// the jumps. gamma = 0 by default: the derivative term worsens the
/// conditioning by p^4 and, measured, raises the maximum error.
/// where [.] is the jump across F: value jumps and normal-derivative jumps (the
/// tangential derivatives are continuous when the values are). Traces on a face
/// are 2-D orthonormal Legendre expansions, so each face integral is a sum of
/// squared coefficient differences, exact, no quadrature: the trace of a larger
/// neighbour is re-expanded on the smaller face with a 1-D change-of-interval
/// matrix per tangential axis. The normal equations are sparse and SPD; they
/// are solved matrix-free with Eigen's ConjugateGradient (exact diagonal as
/// Jacobi preconditioner), starting from c0, to a relative residual of 1e-4 or
/// 50 iterations (in rounds of 25, with progress and abort between rounds):
/// measured, the RMS face jump drops about 10x, and the maximum error does not
/// grow. Cost per iteration: O(faces * p^3), deterministic (each pair's jump
/// and each leaf's gather is computed by one thread in a fixed order).

#include "sdf/SdfTree.h"
#include "support/Progress.h"

namespace leaven::sdf {

struct ContinuityResult {
  int iterations = 0;
  double jumpBefore = 0.0; ///< RMS value jump over the shared faces
  double jumpAfter = 0.0;
};

/// Updates tree.coefficients in place. \p cells gives each leaf's place.
/// \p stiffness: s_K per leaf.
ContinuityResult enforceContinuity(Octree& tree, const std::vector<LeafCell>& cells,
                                   const std::vector<double>& stiffness, double penalty, double gradientWeight,
                                   const Progress& progress);

} // namespace leaven::sdf

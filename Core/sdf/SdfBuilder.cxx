/// \file SdfBuilder.cxx
/// The octree of the hp-adaptive field (Koschier, Deul, Brand, Bender 2017,
/// "An hp-adaptive discretization algorithm for signed distance field
/// generation"; used by the Leaven paper, section 3.2, as its reference [12]). Phases, with progress reported
/// from the calling thread between parallel batches (an abort stops it within
/// one batch):
///  1. Refinement by the error estimate. A grid of cubic root cells (isotropic
///     cells on long objects) is fitted at initialDegree. A leaf of degree p is
///     fitted by L2 projection with the (p + 1)^3 Gauss-Legendre rule: with the
///     orthonormal Legendre basis each coefficient is one quadrature sum (sum
///     factorisation, O(p^4)). Every leaf also holds the exact values on its
///     3 x 3 x 3 lattice (corners, edge midpoints, face centres, centre), shared
///     with its parent and siblings when it is made by a split.
///     Estimate (estimateError()): a weighted L2 error, as a ratio to the
///     allowance a(x) = tolerance * diagonal + farFieldSlope * |d(x)| (this is
///     the weighting that favours the surface): 3 x max(RMS of residual / a
///     over the Gauss points, RMS of the top-degree part / a at the cell's
///     nearest point; for p >= 3 at least 0.3 of the degree p - 1 part, since
///     odd modes vanish on cells centred on a symmetry plane). Refine while > 1.
///     A priority queue (ratio, ties by leaf index) feeds batches of the worst
///     leaves, in Morton order, to parallel workers. For each, the
///     p-candidate (degree + 1) is fitted and, unless its error reduction per
///     added coefficient already beats the best any split could give, so are
///     the 8 children (one degree lower: a split wins where raising the degree
///     stopped paying, i.e. at kinks); the larger reduction of the L2 error per
///     added coefficient wins. Limits: depth, degree, total coefficients.
///     A leaf whose lattice shows a sign jump away from the surface (below) is
///     not refined: no polynomial fits a jump.
///  1b. Optional (boundRefinement > 0): leaves whose measured bound (phase 3's
///     formula, on the fit) exceeds boundRefinement targets are split.
///  2. Trimming: each leaf drops to the lowest degree whose truncation still
///     meets its allowance (estimate + the sup norm of the dropped part, from
///     |P_n| <= sqrt((2n + 1) / 2)). Then continuity: see SdfContinuity.h.
///  3. Error bounds, measured on the final polynomials, per octant of each
///     leaf. Check points: the leaf's Gauss points (exact values kept from its
///     fit) and its lattice. For a check point q, e(q) = value - exact and
///     grad e(q) = gradient - exact gradient are known; with delta the covering
///     radius of the check points (every point of the leaf is within delta of
///     one; computed once per degree, an upper bound),
///         octant bound = boundSafety * max over check points q within delta
///                        of the octant of (|e(q)| + delta * |grad e(q)|).
///     First order: the error at a point differs from the error at its nearest
///     check point by about delta * |grad e| there. It is not a proof (a
///     feature hidden between check points escapes it, as would a large
///     second derivative of e); the tests and the benchmark check it at
///     millions of random points on every shared mesh (no violation; the
///     largest error / bound seen is below 0.5, so boundSafety = 2 leaves
///     margin). A leaf where two neighbouring lattice points have opposite
///     signs although their distances add up to more than their spacing has a
///     sign jump away from the surface (open meshes: the winding number passes
///     1/2 across a hole): its bound is +infinity, callers fall back to exact.
///
/// The sign during the build uses that it is constant away from the surface:
/// a cell whose centre is farther from the surface than its half diagonal gets
/// one sign (its centre's pseudonormal side; with the winding number, only if
/// all 27 lattice points agree with margin 1/4 from 1/2). Near the surface of
/// a non-clean mesh, a point's pseudonormal side is trusted, per cell and side,
/// once a winding number there agrees with margin, and only on triangles with
/// no suspect triangle at a vertex; otherwise each point gets a winding number.
/// The lattice (the bounds' check points) always gets the exact robust sign.
///
/// Determinism: every per-cell computation (including its chain of
/// closest-point hints) is a pure function of the cell; batches come from the
/// queue order; reductions are serial. The field is the same for any thread count.
///
/// Complexity: build O(L * (p^3 + 27) * Q) for L leaves and Q the cost of one
/// exact query (O(log T) nodes for T triangles; it dominates, the winding
/// number where used adds about a tenth), plus the degree ladder (about a
/// quarter more); continuity O(iterations * faces * p^3); bounds O(L * p^6)
/// without queries. A query, value(), is O(depth + p^3).

#include "sdf/SdfContinuity.h"
#include "sdf/SdfFieldData.h"
#include "support/Errors.h"
#include "support/Memory.h"
#include "support/Parallel.h"
#include "support/Stopwatch.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <queue>
#include <vector>

namespace leaven::sdf {

namespace {

constexpr double kParityGuard = 0.3;  // weight of the degree p - 1 norm in the estimate
constexpr double kRmsToMax = 3.0;     // typical maximum / RMS of a fitting error (measured; see the benchmark)
constexpr int kChildDegreeDrop = 1;   // children of a split start this much below the parent's degree
constexpr double kTrustMargin = 0.25; // winding number distance from 1/2 to trust a side
constexpr double kOnSurface = 1e-12;  // a sample this close (relative to the diagonal) is on the surface: no gradient
                                      // (its direction would be the closest point's rounding)

/// An exact sample: signed distance and its gradient (zero on the surface, see kOnSurface).
struct Sample {
  double value = 0.0;
  float gradient[3] = {0.f, 0.f, 0.f};
};

/// w_a * P_i(x_a) for the n-point Gauss rule, i <= kMaxDegree.
struct WeightedBasis {
  std::array<std::array<std::array<double, kMaxDegree + 1>, kMaxPoints>, kMaxPoints + 1> table{};
  WeightedBasis() {
    const GaussRules& g = gauss();
    for (int n = 1; n <= kMaxPoints; ++n)
      for (int a = 0; a < n; ++a) {
        double v[kMaxDegree + 1];
        legendre(g.node[n][a], kMaxDegree, v);
        for (int i = 0; i <= kMaxDegree; ++i)
          table[n][a][i] = g.weight[n][a] * v[i];
      }
  }
};

const WeightedBasis& weightedBasis() {
  static const WeightedBasis w;
  return w;
}

/// Covering radius, in reference units ([-1, 1]^3), of the check points of a
/// leaf fitted at degree p: the (p + 1)^3 Gauss points and the 3^3 lattice.
/// Sampled on a grid of one octant (the set is symmetric), plus the grid's
/// half diagonal, so it is an upper bound.
double coveringRadius(int p) {
  static std::array<std::once_flag, kMaxDegree + 1> once;
  static std::array<double, kMaxDegree + 1> radius{};
  std::call_once(once[p], [p] {
    const GaussRules& g = gauss();
    constexpr int m = 20;
    {
      const int q = p;
      std::vector<Vec3> points;
      const int n = q + 1;
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b)
          for (int c = 0; c < n; ++c)
            points.emplace_back(g.node[n][a], g.node[n][b], g.node[n][c]);
      for (int a = -1; a <= 1; ++a)
        for (int b = -1; b <= 1; ++b)
          for (int c = -1; c <= 1; ++c)
            points.emplace_back(a, b, c);
      double worst = 0.0;
      for (int i = 0; i <= m; ++i)
        for (int j = 0; j <= m; ++j)
          for (int k = 0; k <= m; ++k) {
            const Vec3 x(double(i) / m, double(j) / m, double(k) / m);
            double best = std::numeric_limits<double>::infinity();
            for (const Vec3& y : points)
              best = std::min(best, (x - y).squaredNorm());
            worst = std::max(worst, best);
          }
      radius[q] = std::sqrt(worst) + 0.5 * std::sqrt(3.0) / m;
    }
  });
  return radius[p];
}

std::uint64_t spreadBits(std::uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

/// Morton order of a cell's corner (21 bits per axis suffice: see kMaxDepth).
std::uint64_t mortonKey(const LeafCell& c) {
  return spreadBits(static_cast<std::uint64_t>(c.min[0])) | spreadBits(static_cast<std::uint64_t>(c.min[1])) << 1 |
         spreadBits(static_cast<std::uint64_t>(c.min[2])) << 2;
}

/// True when two axis neighbours of the 3 x 3 x 3 lattice (spacing \p spacing)
/// have opposite signs although their distances add up to more than their
/// spacing: the segment between them cannot cross the surface, so the sign
/// jumps away from it (winding number 1/2 across a hole of an open mesh).
bool signJumps(const std::array<Sample, 27>& lattice, double spacing) {
  for (int i = 0; i < 27; ++i)
    for (int stride : {9, 3, 1}) {
      const int coordinate = stride == 9 ? i / 9 : (stride == 3 ? (i / 3) % 3 : i % 3);
      if (coordinate == 2)
        continue;
      const double v1 = lattice[i].value, v2 = lattice[i + stride].value;
      if (((v1 < 0.0 && v2 > 0.0) || (v1 > 0.0 && v2 < 0.0)) && std::abs(v1) + std::abs(v2) > spacing * (1.0 + 1e-6))
        return true;
    }
  return false;
}

/// The construction: refinement, trimming, packing, continuity, bounds.
class Builder {
public:
  Builder(FieldData& impl, const SuspectTriangles& suspect, const Progress& progress)
      : field_(impl), options_(impl.options), suspect_(suspect), progress_(progress) {}

  void run();

private:
  struct Centre {
    MeshDistance::Closest closest;
    double u = 0.0;
  };
  struct Fit {
    int degree = 0; // of the fit (its samples)
    int kept = 0;   // of the stored coefficients (<= degree after trimming)
    std::vector<double> coefficients;
    std::vector<Sample> samples; // at the (degree + 1)^3 Gauss points
    double estimate = 0.0;       // weighted error / allowance, see estimateError(); refine when > 1
  };
  struct Leaf {
    LeafCell cell; // integer corner at depth kMaxDepth units
    Vec3 min = Vec3::Zero();
    double size = 0.0;
    std::int32_t node = 0;
    Centre centre;
    std::array<Sample, 27> lattice;         // exact at the 3 x 3 x 3 lattice, index 9 a + 3 b + c (a along x)
    std::array<float, 27> latticeWinding{}; // winding number at the lattice (winding mode)
    int latticeSign = 0;                    // +-1 when every lattice point is on that side with margin (winding mode)
    bool signJump = false; // the sign jumps inside (no polynomial fits it): not refined, bound infinite
    Fit fit;
    double target = 0.0;
  };
  struct Counters {
    std::size_t distance = 0, winding = 0;
  };
  struct Decision {
    enum class Kind { Keep, RaiseDegree, Split } kind = Kind::Keep;
    Fit raised;
    std::vector<Leaf> children;
    Counters counters;
  };

  FieldData& field_;
  const SdfOptions& options_;
  const SuspectTriangles& suspect_;
  const Progress& progress_;
  std::vector<Leaf> leaves_;
  std::vector<std::int32_t> nodes_;
  double unit_ = 0.0;     // rootSize / 2^kMaxDepth
  double diagonal_ = 0.0; // of the mesh bounds

  struct LatticePoint {
    MeshDistance::Closest closest;
    Sample sample;
    float winding = 0.f; // winding-number fields only
  };
  LatticePoint exactAt(const Vec3& x, const MeshDistance::Closest* hint, Counters& counters) const;
  /// \p points: lattice points already known (or null entries / a null array).
  Leaf makeLeaf(const LeafCell& cell, const LatticePoint* points[27], Counters& counters) const;
  std::vector<Leaf> makeChildren(const Leaf& parent, Counters& counters) const;
  Fit fit(const Leaf& leaf, int degree, Counters& counters) const;
  double estimateError(const Fit& f, const double* V, const Leaf& leaf) const;
  int cellSign(const Leaf& leaf) const;
  Decision decide(const Leaf& leaf, int phase) const;
  bool refinable(const Leaf& leaf) const {
    return !leaf.signJump && (leaf.fit.degree < options_.maximumDegree || leaf.cell.depth < options_.maximumDepth);
  }
  /// Phase 0: by the error estimate. Phase 1 (options.boundRefinement > 0): by
  /// the measured bound; leaves whose bound exceeds boundRefinement targets are
  /// split (kinks, where the L2 estimate is content but the bound is not).
  void refine(const Progress& progress, int phase);
  /// Build memory of a leaf of degree \p degree, for the memory budget: the
  /// leaf with its exact lattice, its samples and coefficients (allocator
  /// overhead included), twice the leaf itself for the list's spare capacity.
  /// With the continuity post-process on, its share too (it runs while the
  /// leaves are still held): about four shared faces a leaf, each with its
  /// packed value and derivative jumps at the maximum degree, and eight
  /// vectors of coefficients for the conjugate gradient (measured: the
  /// post-process then needs about as much again as the leaves).
  double leafBytes(int degree) const {
    const double n = degree + 1, q = options_.maximumDegree + 1;
    double bytes = 2.0 * sizeof(Leaf) + sizeof(Sample) * n * n * n + sizeof(double) * coefficientCount(degree) + 64.0;
    if (options_.continuity)
      bytes += 4.0 * (2.0 * sizeof(double) * q * (q + 1) / 2 + 64.0) + 8.0 * sizeof(double) * coefficientCount(degree);
    return bytes;
  }
  /// What deciding a leaf of degree \p degree may hold at once: a fit one
  /// degree higher and eight children (at most its degree).
  double decisionBytes(int degree) const { return leafBytes(degree + 1) + 8.0 * leafBytes(degree); }
  /// The measured bound of a leaf's current fit (see measureBounds()).
  double measuredBound(const Leaf& leaf, const double* coefficients, int degree) const;
  std::array<double, 8> octantBounds(const Leaf& leaf, const double* coefficients, int degree) const;
  /// What a decision adds to the coefficient count and the build memory.
  struct Growth {
    std::size_t coefficients = 0, removedCoefficients = 0;
    double bytes = 0.0;
  };
  Growth growthOf(const Leaf& leaf, const Decision& dec) const;
  /// Replaces leaf \p index by its eight \p children (the first takes its
  /// slot, the others are appended); returns their slots.
  std::array<std::int32_t, 8> split(std::int32_t index, std::vector<Leaf>& children);
  void trim();
  void pack(std::vector<LeafCell>& cells);
  void measureBounds(const Progress& progress);
};

Builder::LatticePoint Builder::exactAt(const Vec3& x, const MeshDistance::Closest* hint, Counters& counters) const {
  LatticePoint lp;
  lp.closest = hint ? field_.distance->closest(x, *hint) : field_.distance->closest(x);
  ++counters.distance;
  const double u = std::sqrt(lp.closest.squaredDistance);
  double s;
  if (field_.stats.sign == SignMethod::WindingNumber) {
    lp.winding = static_cast<float>(field_.orientation * (*field_.winding)(x));
    ++counters.winding;
    s = lp.winding >= 0.5f ? -1.0 : 1.0;
  } else {
    s = field_.pseudoInside(x, lp.closest) ? -1.0 : 1.0;
  }
  lp.sample.value = s * u;
  if (u > kOnSurface * diagonal_)
    for (int k = 0; k < 3; ++k)
      lp.sample.gradient[k] = static_cast<float>(s * (x[k] - lp.closest.point[k]) / u);
  return lp;
}

Builder::Leaf Builder::makeLeaf(const LeafCell& cell, const LatticePoint* points[27], Counters& counters) const {
  // The exact lattice, with the exact sign at every point (the winding number
  // per point for a winding-number field): check points of the estimate and
  // of the bounds. Points already known (shared with a parent) are passed in.
  Leaf leaf;
  leaf.cell = cell;
  leaf.size = field_.tree.rootSize * std::ldexp(1.0, -cell.depth);
  for (int a = 0; a < 3; ++a)
    leaf.min[a] = field_.tree.origin[a] + static_cast<double>(cell.min[a]) * unit_;
  const double half = 0.5 * leaf.size;
  LatticePoint own[27];
  const LatticePoint* at[27];
  const MeshDistance::Closest* hint = nullptr;
  for (int i : {13, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26}) {
    if (points && points[i]) {
      at[i] = points[i];
    } else {
      own[i] = exactAt(leaf.min + half * Vec3(i / 9, (i / 3) % 3, i % 3), hint, counters);
      at[i] = &own[i];
    }
    hint = &at[i]->closest;
  }
  leaf.centre.closest = at[13]->closest;
  leaf.centre.u = std::sqrt(leaf.centre.closest.squaredDistance);
  leaf.target =
      options_.tolerance * diagonal_ + options_.farFieldSlope * std::max(0.0, leaf.centre.u - std::sqrt(3.0) * half);
  const bool winding = field_.stats.sign == SignMethod::WindingNumber;
  int common = 0;
  bool agree = true;
  for (int i = 0; i < 27; ++i) {
    leaf.lattice[i] = at[i]->sample;
    leaf.latticeWinding[i] = at[i]->winding;
    if (winding) {
      const int s = at[i]->winding >= 0.5f ? -1 : 1;
      agree = agree && std::abs(at[i]->winding - 0.5f) > kTrustMargin && (common == 0 || common == s);
      common = s;
    }
  }
  leaf.latticeSign = winding && agree ? common : 0;
  leaf.signJump = signJumps(leaf.lattice, half);
  return leaf;
}

std::vector<Builder::Leaf> Builder::makeChildren(const Leaf& parent, Counters& counters) const {
  // The 5 x 5 x 5 lattice of the 8 children; the even points are the parent's
  // own lattice. Exact values are only needed for the 98 others.
  LatticePoint grid[125];
  bool known[125] = {};
  const bool winding = field_.stats.sign == SignMethod::WindingNumber;
  for (int i = 0; i < 27; ++i) {
    const int g = (2 * (i / 9)) * 25 + (2 * ((i / 3) % 3)) * 5 + 2 * (i % 3);
    grid[g].sample = parent.lattice[i];
    grid[g].winding = winding ? parent.latticeWinding[i] : 0.f;
    known[g] = true;
  }
  grid[62].closest = parent.centre.closest; // the parent's centre
  const double quarter = 0.25 * parent.size;
  const MeshDistance::Closest* hint = &parent.centre.closest;
  for (int g = 0; g < 125; ++g)
    if (!known[g]) {
      grid[g] = exactAt(parent.min + quarter * Vec3(g / 25, (g / 5) % 5, g % 5), hint, counters);
      hint = &grid[g].closest;
    }
  std::vector<Leaf> children;
  children.reserve(8);
  const std::int64_t half = std::int64_t(1) << (kMaxDepth - parent.cell.depth - 1);
  for (int octant = 0; octant < 8; ++octant) {
    LeafCell cell;
    cell.depth = parent.cell.depth + 1;
    const int o[3] = {octant & 1, (octant >> 1) & 1, (octant >> 2) & 1};
    for (int a = 0; a < 3; ++a)
      cell.min[a] = parent.cell.min[a] + o[a] * half;
    const LatticePoint* points[27];
    for (int i = 0; i < 27; ++i)
      points[i] = &grid[(2 * o[0] + i / 9) * 25 + (2 * o[1] + (i / 3) % 3) * 5 + (2 * o[2] + i % 3)];
    children.push_back(makeLeaf(cell, points, counters));
  }
  return children;
}

int Builder::cellSign(const Leaf& leaf) const {
  if (field_.stats.sign == SignMethod::PseudoNormal)
    return leaf.lattice[13].value < 0.0 ? -1 : 1;
  return leaf.latticeSign; // winding number at all 27 lattice points on one side, with margin
}

Builder::Fit Builder::fit(const Leaf& leaf, int degree, Counters& counters) const {
  const int n = degree + 1;
  const GaussRules& g = gauss();
  const double half = 0.5 * leaf.size;
  const bool surfaceFree = leaf.centre.u > 0.5 * std::sqrt(3.0) * leaf.size * (1.0 + 1e-9);
  const int constantSign = surfaceFree ? cellSign(leaf) : 0;
  const bool winding = field_.stats.sign == SignMethod::WindingNumber;
  enum Trust : int { Unknown, Yes, No };
  Trust trust[2] = {Unknown, Unknown}; // pseudonormal side inside / outside, winding mode

  Fit f;
  f.degree = degree;
  f.kept = degree;
  f.samples.resize(static_cast<std::size_t>(n) * n * n);
  std::array<double, kMaxPoints * kMaxPoints * kMaxPoints> V;
  MeshDistance::Closest hint = leaf.centre.closest;
  std::size_t q = 0;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      for (int c = 0; c < n; ++c, ++q) {
        const Vec3 x(leaf.min.x() + half * (1.0 + g.node[n][a]), leaf.min.y() + half * (1.0 + g.node[n][b]),
                     leaf.min.z() + half * (1.0 + g.node[n][c]));
        const MeshDistance::Closest cl = field_.distance->closest(x, hint);
        ++counters.distance;
        hint = cl;
        const double u = std::sqrt(cl.squaredDistance);
        int s = constantSign;
        if (s == 0) {
          if (!winding) {
            s = field_.pseudoInside(x, cl) ? -1 : 1;
          } else if (suspect_.localSafe[cl.triangle]) {
            const bool pseudoIn = field_.pseudoInside(x, cl);
            Trust& t = trust[pseudoIn ? 0 : 1];
            if (t == Yes) {
              s = pseudoIn ? -1 : 1;
            } else {
              const double w = field_.orientation * (*field_.winding)(x);
              ++counters.winding;
              s = w >= 0.5 ? -1 : 1;
              if (t == Unknown)
                t = ((w >= 0.5) == pseudoIn && std::abs(w - 0.5) > kTrustMargin) ? Yes : No;
            }
          } else {
            s = field_.windingInside(x) ? -1 : 1;
            ++counters.winding;
          }
        }
        Sample& smp = f.samples[q];
        smp.value = s * u;
        if (u > kOnSurface * diagonal_)
          for (int k = 0; k < 3; ++k)
            smp.gradient[k] = static_cast<float>(s * (x[k] - cl.point[k]) / u);
        V[q] = smp.value;
      }

  // L2 projection by sum factorisation: c_ijk = sum w_a w_b w_c P_i P_j P_k V_abc.
  const auto& W = weightedBasis().table[n];
  std::array<double, (kMaxDegree + 1) * kMaxPoints * kMaxPoints> A{};
  for (int i = 0; i <= degree; ++i)
    for (int b = 0; b < n; ++b)
      for (int c = 0; c < n; ++c) {
        double s = 0.0;
        for (int a = 0; a < n; ++a)
          s += W[a][i] * V[(a * n + b) * n + c];
        A[(i * n + b) * n + c] = s;
      }
  std::array<double, (kMaxDegree + 1) * (kMaxDegree + 1) * kMaxPoints> B{};
  for (int i = 0; i <= degree; ++i)
    for (int j = 0; j <= degree - i; ++j)
      for (int c = 0; c < n; ++c) {
        double s = 0.0;
        for (int b = 0; b < n; ++b)
          s += W[b][j] * A[(i * n + b) * n + c];
        B[(i * (degree + 1) + j) * n + c] = s;
      }
  f.coefficients.resize(coefficientCount(degree));
  std::size_t m = 0;
  for (int i = 0; i <= degree; ++i)
    for (int j = 0; j <= degree - i; ++j)
      for (int k = 0; k <= degree - i - j; ++k) {
        double s = 0.0;
        for (int c = 0; c < n; ++c)
          s += W[c][k] * B[(i * (degree + 1) + j) * n + c];
        f.coefficients[m++] = s;
      }

  f.estimate = estimateError(f, V.data(), leaf);
  return f;
}

double Builder::estimateError(const Fit& f, const double* V, const Leaf& leaf) const {
  // Weighted L2 error, as a ratio to the allowance a(x) = tolerance * diagonal
  // + farFieldSlope * |d(x)| (the weighting that favours the surface):
  // max of (1) the RMS over the cell of residual / a at the Gauss points, and
  // (2) the RMS of the top-degree part over a at the cell's nearest point
  // (for p >= 3 at least 0.3 times the degree p - 1 part: odd modes vanish on
  // cells centred on a symmetry plane). Times kRmsToMax, the typical ratio of
  // a smooth error's maximum to its RMS, so a ratio <= 1 aims at the tolerance
  // as a maximum where the field is smooth; kinks (medial axis) are judged in
  // L2 and their maximum is left to errorBound().
  const int p = f.degree, n = p + 1;
  const GaussRules& g = gauss();
  const double base = options_.tolerance * diagonal_;
  double weighted = 0.0;
  std::size_t q = 0;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      for (int c = 0; c < n; ++c, ++q) {
        const double r = sdf::evaluate(f.coefficients.data(), p, g.node[n][a], g.node[n][b], g.node[n][c]) - V[q];
        const double allowance = base + options_.farFieldSlope * std::abs(V[q]);
        weighted += g.weight[n][a] * g.weight[n][b] * g.weight[n][c] * (r / allowance) * (r / allowance);
      }
  double norms[kMaxDegree + 1] = {};
  degreeNorms(f.coefficients.data(), p, norms);
  double top = norms[p];
  if (p >= 3)
    top = std::max(top, kParityGuard * kParityGuard * norms[p - 1]);
  const double truncation = std::sqrt(top / 8.0) / leaf.target;
  return kRmsToMax * std::max(std::sqrt(weighted / 8.0), truncation);
}

Builder::Decision Builder::decide(const Leaf& leaf, int phase) const {
  Decision dec;
  const int p = leaf.fit.degree;
  const bool canP = p < options_.maximumDegree, canH = leaf.cell.depth < options_.maximumDepth;
  const int childDegree = std::max(std::min(options_.initialDegree, p), p - kChildDegreeDrop);
  if (phase == 1) {
    // A kink the bound cannot pass: split (raise the degree at the depth limit).
    if (canH) {
      dec.children = makeChildren(leaf, dec.counters);
      for (Leaf& child : dec.children)
        child.fit = fit(child, childDegree, dec.counters);
      dec.kind = Decision::Kind::Split;
    } else if (canP) {
      dec.raised = fit(leaf, p + 1, dec.counters);
      dec.kind = Decision::Kind::RaiseDegree;
    }
    return dec;
  }
  // L2 norms over the cell: reference norm * (h / 2)^(3/2).
  const double scale = std::pow(0.5 * leaf.size, 1.5);
  const double error = leaf.fit.estimate * scale;
  double gainP = -std::numeric_limits<double>::infinity(), gainH = gainP;
  if (canP) {
    dec.raised = fit(leaf, p + 1, dec.counters);
    gainP = (error - dec.raised.estimate * scale) / double(coefficientCount(p + 1) - coefficientCount(p));
  }
  // Children start below the parent's degree: h wins where raising the degree
  // stopped paying (kinks, where low degrees on small cells do best); the
  // queue raises their degree again where the field is smooth.
  const double addedH = std::max(1.0, 8.0 * coefficientCount(childDegree) - coefficientCount(p));
  const double bestPossibleH = error / addedH;
  if (canH && (!canP || gainP < bestPossibleH)) {
    const double childScale = std::pow(0.25 * leaf.size, 1.5);
    double sum = 0.0;
    dec.children = makeChildren(leaf, dec.counters);
    for (Leaf& child : dec.children) {
      child.fit = fit(child, childDegree, dec.counters);
      sum += child.fit.estimate * childScale * child.fit.estimate * childScale;
    }
    gainH = (error - std::sqrt(sum)) / addedH;
  }
  if (!canP && !canH)
    dec.kind = Decision::Kind::Keep;
  else if (!dec.children.empty() && (gainH > gainP || !canP))
    dec.kind = Decision::Kind::Split;
  else
    dec.kind = Decision::Kind::RaiseDegree;
  return dec;
}

Builder::Growth Builder::growthOf(const Leaf& leaf, const Decision& dec) const {
  const int p = leaf.fit.degree;
  Growth g;
  g.removedCoefficients = coefficientCount(p);
  g.bytes = -leafBytes(p);
  if (dec.kind == Decision::Kind::RaiseDegree) {
    g.coefficients = coefficientCount(p + 1);
    g.bytes += leafBytes(p + 1);
    return g;
  }
  for (const Leaf& c : dec.children) {
    g.coefficients += coefficientCount(c.fit.degree);
    g.bytes += leafBytes(c.fit.degree);
  }
  return g;
}

std::array<std::int32_t, 8> Builder::split(std::int32_t index, std::vector<Leaf>& children) {
  std::array<std::int32_t, 8> slots{};
  const std::int32_t node = leaves_[index].node;
  const auto first = static_cast<std::int32_t>(nodes_.size());
  nodes_[node] = first;
  nodes_.resize(nodes_.size() + 8);
  for (int octant = 0; octant < 8; ++octant) {
    const std::int32_t slot = octant == 0 ? index : static_cast<std::int32_t>(leaves_.size());
    Leaf child = std::move(children[octant]);
    child.node = first + octant;
    nodes_[child.node] = -1 - slot;
    if (octant == 0)
      leaves_[index] = std::move(child);
    else
      leaves_.push_back(std::move(child));
    slots[octant] = slot;
  }
  return slots;
}

void Builder::refine(const Progress& progress, int phase) {
  SdfStats& st = field_.stats;
  using Entry = std::pair<double, std::int32_t>; // (estimate / target, leaf)
  auto worse = [](const Entry& x, const Entry& y) {
    return x.first < y.first || (x.first == y.first && x.second > y.second);
  };
  std::priority_queue<Entry, std::vector<Entry>, decltype(worse)> queue(worse);
  auto ratio = [&](const Leaf& l) {
    return phase == 0
               ? l.fit.estimate
               : measuredBound(l, l.fit.coefficients.data(), l.fit.degree) / (options_.boundRefinement * l.target);
  };
  auto consider = [&](std::int32_t i) {
    const Leaf& l = leaves_[i];
    if (ratio(l) > 1.0 && refinable(l))
      queue.emplace(ratio(l), i);
  };
  std::size_t total = 0;
  double bytes = 0.0; // leafBytes() over the leaves: the build's memory
  for (const Leaf& l : leaves_) {
    total += coefficientCount(l.fit.degree);
    bytes += leafBytes(l.fit.degree);
  }
  for (std::size_t i = 0; i < leaves_.size(); ++i)
    consider(static_cast<std::int32_t>(i));
  const double budget = static_cast<double>(resolveMemoryLimit(options_.memoryLimit));

  const double firstWorst = queue.empty() ? 1.0 : queue.top().first;
  double done = 0.0;
  bool stop = false;
  while (!queue.empty() && !stop) {
    const std::size_t batch = std::min(queue.size(), std::max<std::size_t>(256, queue.size() / 4));
    std::vector<std::int32_t> work;
    work.reserve(batch);
    // The decisions of a batch are held together: take no more than the memory budget allows.
    double transient = 0.0;
    for (std::size_t b = 0; b < batch; ++b) {
      const double more = decisionBytes(leaves_[queue.top().second].fit.degree);
      if (bytes + transient + more > budget)
        break;
      transient += more;
      work.push_back(queue.top().second);
      queue.pop();
    }
    if (work.empty()) {
      st.budgetReached = true;
      break;
    }
    // Spatial order (deterministic): neighbouring cells share tree paths and
    // triangles in cache (measured: a third less time than queue order).
    std::sort(work.begin(), work.end(),
              [&](std::int32_t x, std::int32_t y) { return mortonKey(leaves_[x].cell) < mortonKey(leaves_[y].cell); });
    std::vector<Decision> decisions(work.size());
    // In chunks, so that an abort is answered within about 0.1 s of a large batch.
    parallelForChunked(
        work.size(),
        [&](std::size_t begin, std::size_t end) {
          for (std::size_t i = begin; i < end; ++i)
            decisions[i] = decide(leaves_[work[i]], phase);
        },
        [&](std::size_t) { progress.report(done); });
    for (std::size_t i = 0; i < work.size(); ++i) {
      Decision& dec = decisions[i];
      st.distanceQueries += dec.counters.distance;
      st.windingQueries += dec.counters.winding;
      if (stop || dec.kind == Decision::Kind::Keep)
        continue;
      const std::int32_t index = work[i];
      const Growth growth = growthOf(leaves_[index], dec);
      const std::size_t added =
          growth.coefficients > growth.removedCoefficients ? growth.coefficients - growth.removedCoefficients : 0;
      if (total + added > options_.maximumCoefficients || bytes + growth.bytes > budget) {
        st.budgetReached = true;
        stop = true;
        continue;
      }
      total = total - growth.removedCoefficients + growth.coefficients;
      bytes += growth.bytes;
      if (dec.kind == Decision::Kind::RaiseDegree) {
        ++st.pRefinements;
        leaves_[index].fit = std::move(dec.raised);
        consider(index);
        continue;
      }
      ++st.hRefinements;
      for (std::int32_t slot : split(index, dec.children))
        consider(slot);
    }
    // Progress: how far the worst ratio has come down (log scale), or how
    // close the budgets are when they will stop it first; never backwards.
    const double worst = queue.empty() ? 1.0 : queue.top().first;
    done = std::max(
        {done,
         firstWorst > 1.0 ? std::clamp(1.0 - std::log(std::max(worst, 1.0)) / std::log(firstWorst), 0.0, 1.0) : 1.0,
         std::min(1.0, bytes / budget),
         std::min(1.0, static_cast<double>(total) / static_cast<double>(options_.maximumCoefficients))});
    progress.report(done);
  }
}

void Builder::trim() {
  std::vector<std::uint8_t> trimmed(leaves_.size(), 0);
  parallelFor(
      0, leaves_.size(),
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
          Leaf& l = leaves_[i];
          const int p = l.fit.degree;
          if (l.fit.estimate > 1.0 || p <= 1)
            continue;
          // |P_n| <= sqrt((2n + 1) / 2) on [-1, 1]: a sup bound of each degree's part.
          double sup[kMaxDegree + 1] = {};
          int m = 0;
          for (int i = 0; i <= p; ++i)
            for (int j = 0; j <= p - i; ++j)
              for (int k = 0; k <= p - i - j; ++k, ++m)
                sup[i + j + k] +=
                    std::abs(l.fit.coefficients[m]) * legendreScale(i) * legendreScale(j) * legendreScale(k);
          double dropped = 0.0;
          int q = p;
          for (int k = p - 1; k >= 1; --k) {
            dropped += sup[k + 1];
            if (l.fit.estimate * l.target + dropped > l.target)
              break;
            q = k;
          }
          if (q < p) {
            l.fit.coefficients = truncate(l.fit.coefficients, p, q);
            l.fit.kept = q;
            trimmed[i] = 1;
          }
        }
      },
      64);
  for (std::uint8_t t : trimmed)
    field_.stats.trimmedLeaves += t;
}

void Builder::pack(std::vector<LeafCell>& cells) {
  Octree& t = field_.tree;
  int depth = 0;
  for (const Leaf& l : leaves_)
    depth = std::max(depth, l.cell.depth);
  t.depthReached = depth;
  t.nodes = nodes_;
  const std::size_t n = leaves_.size();
  t.degree.resize(n);
  t.offset.resize(n + 1);
  t.bound.assign(8 * n, 0.0);
  cells.resize(n);
  std::uint64_t offset = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Leaf& l = leaves_[i];
    t.degree[i] = static_cast<std::uint8_t>(l.fit.kept);
    t.offset[i] = offset;
    offset += l.fit.coefficients.size();
    cells[i].depth = l.cell.depth;
    for (int a = 0; a < 3; ++a)
      cells[i].min[a] = l.cell.min[a] >> (kMaxDepth - depth);
  }
  t.offset[n] = offset;
  t.coefficients.resize(offset);
  for (std::size_t i = 0; i < n; ++i)
    std::copy(leaves_[i].fit.coefficients.begin(), leaves_[i].fit.coefficients.end(),
              t.coefficients.begin() + static_cast<std::ptrdiff_t>(t.offset[i]));
}

std::array<double, 8> Builder::octantBounds(const Leaf& leaf, const double* c, int p) const {
  std::array<double, 8> bound;
  if (leaf.signJump) {
    bound.fill(std::numeric_limits<double>::infinity());
    return bound;
  }
  // First order around each check point q: |e| <= |e(q)| + delta * |grad e(q)|
  // within the covering radius delta of the check points. Every point of an
  // octant has its nearest check point within delta, so each octant's bound
  // takes the check points in the octant grown by delta.
  const double hh = 0.5 * leaf.size, reach = coveringRadius(leaf.fit.degree), delta = reach * hh;
  bound.fill(0.0);
  auto check = [&](double x, double y, double z, const Sample& s) {
    double g[3];
    const double v = sdf::evaluate(c, p, x, y, z, g);
    double slope = 0.0;
    if (s.gradient[0] != 0.f || s.gradient[1] != 0.f || s.gradient[2] != 0.f)
      slope = Vec3(g[0] / hh - s.gradient[0], g[1] / hh - s.gradient[1], g[2] / hh - s.gradient[2]).norm();
    const double local = std::abs(v - s.value) + delta * slope;
    const double xi[3] = {x, y, z};
    for (int octant = 0; octant < 8; ++octant) {
      bool near = true;
      for (int a = 0; a < 3 && near; ++a)
        near = ((octant >> a) & 1) ? xi[a] >= -reach : xi[a] <= reach;
      if (near)
        bound[octant] = std::max(bound[octant], local);
    }
  };
  const int n = leaf.fit.degree + 1;
  const GaussRules& gr = gauss();
  std::size_t q = 0;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      for (int cc = 0; cc < n; ++cc, ++q)
        check(gr.node[n][a], gr.node[n][b], gr.node[n][cc], leaf.fit.samples[q]);
  for (int i = 0; i < 27; ++i)
    check(i / 9 - 1.0, (i / 3) % 3 - 1.0, i % 3 - 1.0, leaf.lattice[i]);
  for (double& b : bound)
    b *= options_.boundSafety;
  return bound;
}

double Builder::measuredBound(const Leaf& leaf, const double* c, int p) const {
  const auto b = octantBounds(leaf, c, p);
  return *std::max_element(b.begin(), b.end());
}

void Builder::measureBounds(const Progress& progress) {
  Octree& t = field_.tree;
  parallelForWithProgress(
      leaves_.size(),
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t l = begin; l < end; ++l) {
          const auto b = octantBounds(leaves_[l], t.coefficients.data() + t.offset[l], t.degree[l]);
          std::copy(b.begin(), b.end(), t.bound.begin() + 8 * l);
        }
      },
      progress, 16);
}

void Builder::run() {
  SdfStats& st = field_.stats;
  Octree& t = field_.tree;
  diagonal_ = field_.bounds.diagonal().norm();

  // Root grid of cubes over the padded box, centred on it.
  const Box3 padded = paddedBox(field_.bounds, options_.padding);
  const Vec3 sizes = padded.sizes();
  const double shortest = std::max(sizes.minCoeff(), sizes.maxCoeff() / kMaxRootsPerAxis);
  const int perLongest = std::clamp(static_cast<int>(std::lround(sizes.maxCoeff() / shortest)), 1, kMaxRootsPerAxis);
  t.rootSize = sizes.maxCoeff() / perLongest;
  for (int a = 0; a < 3; ++a)
    t.rootCount[a] = std::clamp(static_cast<int>(std::ceil(sizes[a] / t.rootSize - 1e-9)), 1, kMaxRootsPerAxis);
  const Vec3 extent(t.rootCount[0] * t.rootSize, t.rootCount[1] * t.rootSize, t.rootCount[2] * t.rootSize);
  t.origin = padded.center() - 0.5 * extent;
  field_.domain = Box3(t.origin, t.origin + extent);
  unit_ = t.rootSize * std::ldexp(1.0, -kMaxDepth);

  const std::size_t roots = static_cast<std::size_t>(t.rootCount[0]) * t.rootCount[1] * t.rootCount[2];
  nodes_.assign(roots, 0);
  leaves_.resize(roots);
  std::vector<Counters> counters(roots);
  parallelFor(0, roots, [&](std::size_t begin, std::size_t end) {
    for (std::size_t r = begin; r < end; ++r) {
      const int i = static_cast<int>(r) / (t.rootCount[1] * t.rootCount[2]);
      const int j = (static_cast<int>(r) / t.rootCount[2]) % t.rootCount[1];
      const int k = static_cast<int>(r) % t.rootCount[2];
      LeafCell cell;
      cell.min = {std::int64_t(i) << kMaxDepth, std::int64_t(j) << kMaxDepth, std::int64_t(k) << kMaxDepth};
      Leaf leaf = makeLeaf(cell, nullptr, counters[r]);
      leaf.fit = fit(leaf, options_.initialDegree, counters[r]);
      leaf.node = static_cast<std::int32_t>(r);
      leaves_[r] = std::move(leaf);
    }
  });
  for (std::size_t r = 0; r < roots; ++r) {
    nodes_[r] = -1 - static_cast<std::int32_t>(r);
    st.distanceQueries += counters[r].distance;
    st.windingQueries += counters[r].winding;
  }
  progress_.report(0.05);

  auto start = Clock::now();
  refine(progress_.sub(0.05, 0.6), 0);
  if (options_.boundRefinement > 0.0)
    refine(progress_.sub(0.6, 0.7), 1);
  trim();
  for (const Leaf& l : leaves_)
    st.leavesAboveTarget += l.fit.estimate > 1.0;
  std::vector<LeafCell> cells;
  pack(cells);
  st.secondsRefinement = secondsSince(start);

  start = Clock::now();
  if (options_.continuity && leaves_.size() > 1) {
    const double tightest = options_.tolerance * diagonal_;
    std::vector<double> stiffness(leaves_.size());
    for (std::size_t l = 0; l < leaves_.size(); ++l)
      stiffness[l] = (tightest / leaves_[l].target) * (tightest / leaves_[l].target);
    const ContinuityResult c = enforceContinuity(t, cells, stiffness, options_.continuityPenalty,
                                                 options_.continuityGradientWeight, progress_.sub(0.7, 0.8));
    st.continuityIterations = c.iterations;
    st.jumpBefore = c.jumpBefore;
    st.jumpAfter = c.jumpAfter;
  }
  st.secondsContinuity = secondsSince(start);

  start = Clock::now();
  measureBounds(progress_.sub(0.8, 1.0));
  st.secondsBounds = secondsSince(start);
  leaves_.clear();
  leaves_.shrink_to_fit();
}

} // namespace

void buildOctree(FieldData& d, const SuspectTriangles& suspect, const Progress& progress) {
  Builder(d, suspect, progress).run();
}

} // namespace leaven::sdf

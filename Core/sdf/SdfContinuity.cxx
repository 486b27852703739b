#include "sdf/SdfContinuity.h"

#include "sdf/SdfBasis.h"
#include "support/Parallel.h"

#include <Eigen/Core>
#include <Eigen/IterativeLinearSolvers>

#include <map>

namespace leaven::sdf {

namespace {

constexpr int kS = kMaxDegree + 1; // largest stride of the dense 2-D scratch arrays

/// Values and derivatives of the orthonormal Legendre polynomials at -1 (side 0) and +1 (side 1).
struct EndValues {
  double value[2][kS];
  double derivative[2][kS];
  EndValues() {
    for (int n = 0; n < kS; ++n) {
      const double s = legendreScale(n), odd = n % 2 ? -1.0 : 1.0;
      value[1][n] = s;
      value[0][n] = odd * s;
      derivative[1][n] = s * n * (n + 1) / 2.0;
      derivative[0][n] = -odd * s * n * (n + 1) / 2.0;
    }
  }
};

const EndValues& ends() {
  static const EndValues e;
  return e;
}

/// One shared face: the whole face of leaf s, inside the face of leaf b (b no smaller).
struct Pair {
  std::int32_t s = 0, b = 0;
  std::int8_t axis = 0;
  std::int8_t sSide = 0;         // 1: the face is s's +axis face (b's -axis face)
  std::int32_t ru = -1, rv = -1; // change-of-interval matrices for the tangential axes (-1: same size)
  double weight = 0.0;           // (h_s / 2)^2
  double rho = 1.0;              // h_s / h_b
};

/// The normal and tangential indices of nested (i, j, k) for a face normal to \p axis.
inline void split(int axis, int i, int j, int k, int& n, int& u, int& v) {
  if (axis == 0) {
    n = i, u = j, v = k;
  } else if (axis == 1) {
    n = j, u = i, v = k;
  } else {
    n = k, u = i, v = j;
  }
}

/// Calls term(m, n, u, v) for every coefficient m = (i, j, k) of total degree
/// <= p, in storage order, with n its index along \p axis and (u, v) the others.
template <class Term> void forEachTerm(int p, int axis, const Term& term) {
  int m = 0;
  for (int i = 0; i <= p; ++i)
    for (int j = 0; j <= p - i; ++j)
      for (int k = 0; k <= p - i - j; ++k, ++m) {
        int n, u, v;
        split(axis, i, j, k, n, u, v);
        term(m, n, u, v);
      }
}

/// T[u][v] = sum_n c(n; u, v) f[n]: the trace (f = end values) or normal derivative trace.
void trace(const double* c, int p, int axis, const double* f, double* T, int S) {
  forEachTerm(p, axis, [&](int m, int n, int u, int v) { T[u * S + v] += c[m] * f[n]; });
}

/// y += w * trace^T J.
void traceTranspose(const double* J, int p, int axis, const double* f, double w, double* y, int S) {
  forEachTerm(p, axis, [&](int m, int n, int u, int v) { y[m] += w * f[n] * J[u * S + v]; });
}

/// Re-expands a degree-p face expansion T of the larger face on the smaller
/// sub-face: out[a][b] = sum_{u >= a, v >= b} Ru[u][a] Rv[v][b] T[u][v].
void restrictFace(const double* T, int p, const double* Ru, const double* Rv, double* out, int S) {
  double tmp[kS * kS];
  std::fill(tmp, tmp + S * S, 0.0);
  for (int u = 0; u <= p; ++u)
    for (int v = 0; v <= p - u; ++v) {
      const double t = T[u * S + v];
      if (t != 0.0)
        for (int a = 0; a <= u; ++a)
          tmp[a * S + v] += Ru[u * kS + a] * t;
    }
  for (int a = 0; a <= p; ++a)
    for (int v = 0; v <= p - a; ++v) {
      const double t = tmp[a * S + v];
      if (t != 0.0)
        for (int b = 0; b <= v; ++b)
          out[a * S + b] += Rv[v * kS + b] * t;
    }
}

/// The transpose of restrictFace.
void restrictFaceTranspose(const double* J, int p, const double* Ru, const double* Rv, double* out, int S) {
  double tmp[kS * kS];
  for (int a = 0; a <= p; ++a)
    for (int v = 0; v <= p - a; ++v) {
      double sum = 0.0;
      for (int b = 0; b <= v; ++b)
        sum += Rv[v * kS + b] * J[a * S + b];
      tmp[a * S + v] = sum;
    }
  for (int u = 0; u <= p; ++u)
    for (int v = 0; v <= p - u; ++v) {
      double sum = 0.0;
      for (int a = 0; a <= u; ++a)
        sum += Ru[u * kS + a] * tmp[a * S + v];
      out[u * S + v] = sum;
    }
}

/// R[u][a] = integral over [-1, 1] of P_u(alpha + rho s) P_a(s) ds: the
/// sub-interval k of 2^level equal parts, re-expanded.
std::vector<double> changeOfInterval(int level, std::int64_t k) {
  const double rho = std::ldexp(1.0, -level);
  const double alpha = -1.0 + (2.0 * static_cast<double>(k) + 1.0) * rho;
  const GaussRules& g = gauss();
  std::vector<double> R(kS * kS, 0.0);
  double big[kS], small[kS];
  for (int q = 0; q < kMaxPoints; ++q) {
    const double s = g.node[kMaxPoints][q], w = g.weight[kMaxPoints][q];
    legendre(alpha + rho * s, kMaxDegree, big);
    legendre(s, kMaxDegree, small);
    for (int u = 0; u <= kMaxDegree; ++u)
      for (int a = 0; a <= u; ++a)
        R[u * kS + a] += w * big[u] * small[a];
  }
  return R;
}

struct System {
  const Octree* tree = nullptr;
  std::vector<Pair> pairs;
  std::vector<std::vector<double>> intervals; // change-of-interval matrices
  std::vector<std::size_t> incidentStart;     // CSR: pairs touching each leaf
  std::vector<std::int32_t> incident;         // pair index * 2 + (1 if the leaf is the b side)
  std::vector<double> leafPenalty;            // mu * (h_K / 2)^2
  double gamma = 0.0;
  Eigen::VectorXd inverseDiagonal;
  int faceStride = 0; // packed 2-D coefficients per jump
  int maxDegree = 0;
  int S = 1;                         // stride of the dense [u][v] scratch arrays: maxDegree + 1
  mutable std::vector<double> jumps; // per pair: value jump then derivative jump, packed

  const double* R(std::int32_t i) const { return intervals[i].data(); }

  /// Packs the dense [u][v] (u + v <= maxDegree) into a row of jumps.
  void pack(const double* T, double* out) const {
    int m = 0;
    for (int u = 0; u <= maxDegree; ++u)
      for (int v = 0; v <= maxDegree - u; ++v)
        out[m++] = T[u * S + v];
  }
  void unpack(const double* in, double* T) const {
    int m = 0;
    for (int u = 0; u <= maxDegree; ++u)
      for (int v = 0; v <= maxDegree - u; ++v)
        T[u * S + v] = in[m++];
  }

  /// Value and normal-derivative jumps of pair \p q for coefficients x (dense [u][v], stride S).
  void jump(const double* x, const Pair& q, double* J, double* Jd) const {
    const EndValues& e = ends();
    const int ps = tree->degree[q.s], pb = tree->degree[q.b];
    const double* xs = x + tree->offset[q.s];
    const double* xb = x + tree->offset[q.b];
    const int bSide = 1 - q.sSide;
    double Tb[kS * kS], Tbd[kS * kS];
    std::fill(J, J + S * S, 0.0);
    std::fill(Jd, Jd + S * S, 0.0);
    std::fill(Tb, Tb + S * S, 0.0);
    std::fill(Tbd, Tbd + S * S, 0.0);
    trace(xs, ps, q.axis, e.value[q.sSide], J, S);
    if (gamma > 0.0)
      trace(xs, ps, q.axis, e.derivative[q.sSide], Jd, S);
    trace(xb, pb, q.axis, e.value[bSide], Tb, S);
    if (gamma > 0.0)
      trace(xb, pb, q.axis, e.derivative[bSide], Tbd, S);
    if (q.ru >= 0) {
      // J -= restricted Tb: restrictFace accumulates into its output, so negate first.
      for (int i = 0; i < S * S; ++i)
        J[i] = -J[i];
      restrictFace(Tb, pb, R(q.ru), R(q.rv), J, S);
      for (int i = 0; i < S * S; ++i)
        J[i] = -J[i];
      if (gamma > 0.0) {
        double rbd[kS * kS];
        std::fill(rbd, rbd + S * S, 0.0);
        restrictFace(Tbd, pb, R(q.ru), R(q.rv), rbd, S);
        for (int i = 0; i < S * S; ++i)
          Jd[i] -= q.rho * rbd[i];
      }
    } else {
      for (int i = 0; i < S * S; ++i) {
        J[i] -= Tb[i];
        Jd[i] -= q.rho * Tbd[i];
      }
    }
  }

  /// Fills `jumps` for coefficients x.
  void computeJumps(const double* x) const {
    jumps.resize(pairs.size() * 2 * static_cast<std::size_t>(faceStride));
    parallelFor(
        0, pairs.size(),
        [&](std::size_t begin, std::size_t end) {
          double J[kS * kS], Jd[kS * kS];
          for (std::size_t i = begin; i < end; ++i) {
            jump(x, pairs[i], J, Jd);
            pack(J, &jumps[2 * i * faceStride]);
            pack(Jd, &jumps[(2 * i + 1) * faceStride]);
          }
        },
        64);
  }

  /// y = A x.
  void apply(const Eigen::VectorXd& x, Eigen::VectorXd& y) const {
    computeJumps(x.data());
    const EndValues& e = ends();
    parallelFor(
        0, tree->leafCount(),
        [&](std::size_t begin, std::size_t end) {
          double J[kS * kS], Jd[kS * kS], Jb[kS * kS], Jbd[kS * kS];
          for (std::size_t leaf = begin; leaf < end; ++leaf) {
            const std::uint64_t o = tree->offset[leaf];
            const int p = tree->degree[leaf];
            double* yl = y.data() + o;
            const double* xl = x.data() + o;
            for (int m = 0; m < coefficientCount(p); ++m)
              yl[m] = leafPenalty[leaf] * xl[m];
            for (std::size_t r = incidentStart[leaf]; r < incidentStart[leaf + 1]; ++r) {
              const std::int32_t entry = incident[r];
              const Pair& q = pairs[entry >> 1];
              unpack(&jumps[2 * static_cast<std::size_t>(entry >> 1) * faceStride], J);
              if (gamma > 0.0)
                unpack(&jumps[(2 * static_cast<std::size_t>(entry >> 1) + 1) * faceStride], Jd);
              if (!(entry & 1)) {
                traceTranspose(J, p, q.axis, e.value[q.sSide], q.weight, yl, S);
                if (gamma > 0.0)
                  traceTranspose(Jd, p, q.axis, e.derivative[q.sSide], q.weight * gamma, yl, S);
              } else {
                const int bSide = 1 - q.sSide;
                const double* jb = J;
                const double* jbd = Jd;
                if (q.ru >= 0) {
                  restrictFaceTranspose(J, p, R(q.ru), R(q.rv), Jb, S);
                  jb = Jb;
                  if (gamma > 0.0) {
                    restrictFaceTranspose(Jd, p, R(q.ru), R(q.rv), Jbd, S);
                    jbd = Jbd;
                  }
                }
                traceTranspose(jb, p, q.axis, e.value[bSide], -q.weight, yl, S);
                if (gamma > 0.0)
                  traceTranspose(jbd, p, q.axis, e.derivative[bSide], -q.weight * gamma * q.rho, yl, S);
              }
            }
          }
        },
        16);
  }

  /// RMS value jump over the faces, from `jumps` (orthonormal face bases: a sum of squares).
  double rmsJump() const {
    double sum = 0.0, area = 0.0;
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const double* J = &jumps[2 * i * faceStride];
      double s = 0.0;
      for (int m = 0; m < faceStride; ++m)
        s += J[m] * J[m];
      sum += pairs[i].weight * s;
      area += 4.0 * pairs[i].weight;
    }
    return area > 0.0 ? std::sqrt(sum / area) : 0.0;
  }
};

} // namespace

namespace detail {
class JumpOperator;
} // namespace detail
} // namespace leaven::sdf

namespace Eigen::internal {
template <>
struct traits<leaven::sdf::detail::JumpOperator> : public Eigen::internal::traits<Eigen::SparseMatrix<double>> {};
} // namespace Eigen::internal

namespace leaven::sdf {
namespace detail {

/// The normal-equation matrix of the continuity energy, as a matrix-free Eigen operator.
class JumpOperator : public Eigen::EigenBase<JumpOperator> {
public:
  using Scalar = double;
  using RealScalar = double;
  using StorageIndex = int;
  enum { ColsAtCompileTime = Eigen::Dynamic, MaxColsAtCompileTime = Eigen::Dynamic, IsRowMajor = false };

  explicit JumpOperator(const System& system, Eigen::Index n) : system_(&system), n_(n) {}
  Eigen::Index rows() const { return n_; }
  Eigen::Index cols() const { return n_; }
  template <typename Rhs>
  Eigen::Product<JumpOperator, Rhs, Eigen::AliasFreeProduct> operator*(const Eigen::MatrixBase<Rhs>& x) const {
    return Eigen::Product<JumpOperator, Rhs, Eigen::AliasFreeProduct>(*this, x.derived());
  }
  const System& system() const { return *system_; }

private:
  const System* system_;
  Eigen::Index n_;
};

/// Jacobi preconditioner from the exactly computed diagonal.
class DiagonalInverse {
public:
  template <typename M> DiagonalInverse& analyzePattern(const M&) { return *this; }
  template <typename M> DiagonalInverse& factorize(const M& m) {
    inverse_ = m.system().inverseDiagonal;
    return *this;
  }
  template <typename M> DiagonalInverse& compute(const M& m) { return factorize(m); }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const { return inverse_.cwiseProduct(b); }
  Eigen::ComputationInfo info() { return Eigen::Success; }

private:
  Eigen::VectorXd inverse_;
};

} // namespace detail
} // namespace leaven::sdf

namespace Eigen::internal {

template <typename Rhs>
struct generic_product_impl<leaven::sdf::detail::JumpOperator, Rhs, SparseShape, DenseShape, GemvProduct>
    : generic_product_impl_base<leaven::sdf::detail::JumpOperator, Rhs,
                                generic_product_impl<leaven::sdf::detail::JumpOperator, Rhs>> {
  using Scalar = typename Product<leaven::sdf::detail::JumpOperator, Rhs>::Scalar;
  template <typename Dest>
  static void scaleAndAddTo(Dest& dst, const leaven::sdf::detail::JumpOperator& lhs, const Rhs& rhs,
                            const Scalar& alpha) {
    const Eigen::VectorXd x = rhs;
    Eigen::VectorXd y(x.size());
    lhs.system().apply(x, y);
    dst += alpha * y;
  }
};
} // namespace Eigen::internal

namespace leaven::sdf {

ContinuityResult enforceContinuity(Octree& tree, const std::vector<LeafCell>& cells,
                                   const std::vector<double>& stiffness, double penalty, double gradientWeight,
                                   const Progress& progress) {
  ContinuityResult result;
  const std::size_t leaves = tree.leafCount();
  System sys;
  sys.tree = &tree;
  sys.gamma = gradientWeight;
  for (std::size_t l = 0; l < leaves; ++l)
    sys.maxDegree = std::max<int>(sys.maxDegree, tree.degree[l]);
  sys.faceStride = (sys.maxDegree + 1) * (sys.maxDegree + 2) / 2;
  sys.S = sys.maxDegree + 1;

  // Shared faces, found from the smaller (or, for equal sizes, the -x/-y/-z) side.
  std::map<std::pair<int, std::int64_t>, std::int32_t> intervalIndex;
  auto interval = [&](int level, std::int64_t k) {
    auto [it, inserted] = intervalIndex.try_emplace({level, k}, static_cast<std::int32_t>(sys.intervals.size()));
    if (inserted)
      sys.intervals.push_back(changeOfInterval(level, k));
    return it->second;
  };
  for (std::size_t l = 0; l < leaves; ++l) {
    const LeafCell& c = cells[l];
    const std::int64_t size = std::int64_t(1) << (tree.depthReached - c.depth);
    for (int axis = 0; axis < 3; ++axis)
      for (int side = 0; side < 2; ++side) {
        std::array<std::int64_t, 3> probe = c.min;
        probe[axis] += side ? size : -1;
        int depth = 0;
        const std::int32_t node = tree.nodeAt(probe[0], probe[1], probe[2], c.depth, depth);
        if (node < 0 || tree.nodes[node] >= 0)
          continue; // domain boundary, or finer neighbours (they own the faces)
        const std::int32_t b = -1 - tree.nodes[node];
        if (depth == c.depth && side == 0)
          continue; // equal sizes: counted once, from the -side leaf's + face
        Pair q;
        q.s = static_cast<std::int32_t>(l);
        q.b = b;
        q.axis = static_cast<std::int8_t>(axis);
        q.sSide = static_cast<std::int8_t>(side);
        const int level = c.depth - depth;
        q.rho = std::ldexp(1.0, -level);
        const double h = tree.rootSize * std::ldexp(1.0, -c.depth);
        q.weight = 0.25 * h * h;
        if (level > 0) {
          const int u = axis == 0 ? 1 : 0, v = axis == 2 ? 1 : 2;
          const LeafCell& cb = cells[b];
          q.ru = interval(level, (c.min[u] - cb.min[u]) / size);
          q.rv = interval(level, (c.min[v] - cb.min[v]) / size);
        }
        sys.pairs.push_back(q);
      }
  }
  if (sys.pairs.empty())
    return result;

  // Incident pairs per leaf (CSR), in pair order: deterministic gathers.
  sys.incidentStart.assign(leaves + 1, 0);
  for (const Pair& q : sys.pairs) {
    ++sys.incidentStart[q.s + 1];
    ++sys.incidentStart[q.b + 1];
  }
  for (std::size_t l = 0; l < leaves; ++l)
    sys.incidentStart[l + 1] += sys.incidentStart[l];
  sys.incident.resize(sys.incidentStart[leaves]);
  {
    std::vector<std::size_t> fill(sys.incidentStart.begin(), sys.incidentStart.end() - 1);
    for (std::size_t i = 0; i < sys.pairs.size(); ++i) {
      sys.incident[fill[sys.pairs[i].s]++] = static_cast<std::int32_t>(2 * i);
      sys.incident[fill[sys.pairs[i].b]++] = static_cast<std::int32_t>(2 * i + 1);
    }
  }
  sys.leafPenalty.resize(leaves);
  for (std::size_t l = 0; l < leaves; ++l) {
    const double h = tree.rootSize * std::ldexp(1.0, -cells[l].depth);
    sys.leafPenalty[l] = penalty * stiffness[l] * 0.25 * h * h;
  }

  // The exact diagonal, for the Jacobi preconditioner.
  const auto n = static_cast<Eigen::Index>(tree.coefficients.size());
  Eigen::VectorXd diagonal(n);
  {
    const EndValues& e = ends();
    parallelFor(
        0, leaves,
        [&](std::size_t begin, std::size_t end) {
          for (std::size_t leaf = begin; leaf < end; ++leaf) {
            const int p = tree.degree[leaf];
            double* d = diagonal.data() + tree.offset[leaf];
            for (int m = 0; m < coefficientCount(p); ++m)
              d[m] = sys.leafPenalty[leaf];
            for (std::size_t r = sys.incidentStart[leaf]; r < sys.incidentStart[leaf + 1]; ++r) {
              const std::int32_t entry = sys.incident[r];
              const Pair& q = sys.pairs[entry >> 1];
              const bool bigSide = entry & 1;
              const int side = bigSide ? 1 - q.sSide : q.sSide;
              forEachTerm(p, q.axis, [&](int m, int nn, int u, int v) {
                double spread = 1.0; // squared norm of the re-expansion of one face mode
                if (bigSide && q.ru >= 0) {
                  double su = 0.0, sv = 0.0;
                  for (int a = 0; a <= u; ++a)
                    su += sys.R(q.ru)[u * kS + a] * sys.R(q.ru)[u * kS + a];
                  for (int b = 0; b <= v; ++b)
                    sv += sys.R(q.rv)[v * kS + b] * sys.R(q.rv)[v * kS + b];
                  spread = su * sv;
                }
                const double rho2 = bigSide ? q.rho * q.rho : 1.0;
                d[m] += q.weight * spread *
                        (e.value[side][nn] * e.value[side][nn] +
                         sys.gamma * rho2 * e.derivative[side][nn] * e.derivative[side][nn]);
              });
            }
          }
        },
        16);
  }
  sys.inverseDiagonal = diagonal.cwiseInverse();

  const Eigen::Map<Eigen::VectorXd> c0(tree.coefficients.data(), n);
  Eigen::VectorXd rhs(n);
  for (std::size_t l = 0; l < leaves; ++l)
    for (std::uint64_t m = tree.offset[l]; m < tree.offset[l + 1]; ++m)
      rhs[static_cast<Eigen::Index>(m)] = sys.leafPenalty[l] * c0[static_cast<Eigen::Index>(m)];

  sys.computeJumps(tree.coefficients.data());
  result.jumpBefore = sys.rmsJump();

  detail::JumpOperator A(sys, n);
  Eigen::ConjugateGradient<detail::JumpOperator, Eigen::Lower | Eigen::Upper, detail::DiagonalInverse> cg;
  cg.compute(A);
  cg.setTolerance(1e-4);
  // In rounds, so progress and abort are checked from this thread.
  constexpr int kRound = 25, kMaxIterations = 50;
  Eigen::VectorXd x = c0;
  for (int done = 0; done < kMaxIterations;) {
    cg.setMaxIterations(kRound);
    Eigen::VectorXd next = cg.solveWithGuess(rhs, x);
    x.swap(next);
    done += static_cast<int>(cg.iterations());
    result.iterations = done;
    progress.report(std::min(1.0, static_cast<double>(done) / kMaxIterations));
    if (cg.info() == Eigen::Success || cg.iterations() < kRound)
      break;
  }
  std::copy(x.data(), x.data() + n, tree.coefficients.begin());
  sys.computeJumps(tree.coefficients.data());
  result.jumpAfter = sys.rmsJump();
  return result;
}

} // namespace leaven::sdf

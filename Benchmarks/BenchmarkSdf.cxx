// Benchmark of the hp-adaptive signed distance field (not a test): accuracy,
// build time, memory and query throughput on the shared closed meshes, beside
// a uniform cubic-Lagrange grid of the same memory and exact AABB queries, and
// the smallest such grids that match the field's near-surface RMS and maximum
// errors (--no-match skips that search); then the robustness of the sign on
// the open and the non-manifold meshes.
//
//   leaven-benchmark-sdf [--meshes DIR] [--points N] [--tolerance T]
//                        [--sign-points M] [--bound-refinement K] [--far-field-slope S]
//                        [--only NAME] [--sign-only] [--no-match]
//
// Meshes are normalised (longest bounding-box side 1). Errors are relative to
// the bounding-box diagonal D. "box" points are uniform in the padded box (the
// mesh bounds grown by 10% of the longest side); "near" points are a uniform
// surface point plus a uniform offset in a ball of radius 0.05 D, so within
// 5% of D of the surface. The reference is exactSignedDistance() (CGAL AABB
// distance, the field's robust sign).
#include "distance/SdfSign.h"
#include "distance/WindingNumber.h"
#include "mesh/MeshIO.h"
#include "mesh/MeshPreparation.h"
#include "sdf/SignedDistanceField.h"
#include "support/Parallel.h"
#include "support/RandomStream.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <sys/stat.h>
#include <vector>

using namespace leaven;

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

bool exists(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0;
}

std::vector<Vec3> boxPoints(const Box3& box, std::size_t n, std::uint64_t seed) {
  std::vector<Vec3> out(n);
  parallelFor(
      0, n,
      [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
          RandomStream rng(seed, i);
          for (int a = 0; a < 3; ++a)
            out[i][a] = rng.uniform(box.min()[a], box.max()[a]);
        }
      },
      4096);
  return out;
}

std::vector<Vec3> nearPoints(const TriangleMesh& m, std::size_t n, double radius, std::uint64_t seed) {
  std::vector<double> cdf(m.triangles.size());
  double total = 0.0;
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    cdf[t] = total += m.triangleArea(t);
  std::vector<Vec3> out(n);
  parallelFor(
      0, n,
      [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
          RandomStream rng(seed, i);
          const auto t = std::min<std::size_t>(
              std::upper_bound(cdf.begin(), cdf.end(), rng.uniform() * total) - cdf.begin(), cdf.size() - 1);
          const double s = std::sqrt(rng.uniform()), u = 1 - s, v = rng.uniform() * s;
          const Vec3 p = u * m.corner(t, 0) + v * m.corner(t, 1) + (1 - u - v) * m.corner(t, 2);
          Vec3 d;
          do
            for (int a = 0; a < 3; ++a)
              d[a] = rng.uniform(-1.0, 1.0);
          while (d.squaredNorm() > 1.0);
          out[i] = p + radius * d;
        }
      },
      4096);
  return out;
}

/// Runs f(i) for every point with the given thread count; returns points per second.
template <class F> double throughput(int threads, std::size_t n, const F& f) {
  const double t0 = now();
  withThreads(threads, [&] {
    parallelFor(
        0, n,
        [&](std::size_t b, std::size_t e) {
          for (std::size_t i = b; i < e; ++i)
            f(i);
        },
        1024);
  });
  return static_cast<double>(n) / (now() - t0);
}

/// A uniform grid of exact signed distances, tricubic Lagrange interpolation
/// (4 x 4 x 4 nodes around the point), over the same domain as the SDF, with
/// at most \p nodeBudget nodes. Given \p only, just the nodes that interpolation
/// at those points reads are computed (the grid is the same there).
class CubicGrid {
public:
  CubicGrid(const SignedDistanceField& f, std::size_t nodeBudget, const std::vector<Vec3>* only = nullptr) {
    const Box3& box = f.domain();
    spacing_ = std::cbrt(box.volume() / static_cast<double>(nodeBudget));
    for (;;) {
      for (int a = 0; a < 3; ++a)
        count_[a] = std::max(4, static_cast<int>(std::ceil(box.sizes()[a] / spacing_)) + 1);
      if (static_cast<std::size_t>(count_[0]) * count_[1] * count_[2] <= nodeBudget)
        break;
      spacing_ *= 1.01;
    }
    origin_ = box.center() - 0.5 * spacing_ * Vec3(count_[0] - 1, count_[1] - 1, count_[2] - 1);
    values_.resize(static_cast<std::size_t>(count_[0]) * count_[1] * count_[2]);
    std::vector<std::uint8_t> needed(only ? values_.size() : 0);
    if (only)
      for (const Vec3& p : *only) {
        int base[3];
        stencil(p, base, nullptr);
        for (int a = 0; a < 4; ++a)
          for (int b = 0; b < 4; ++b)
            for (int c = 0; c < 4; ++c)
              needed[index(base[0] + a, base[1] + b, base[2] + c)] = 1;
      }
    const double t0 = now();
    parallelFor(
        0, values_.size(),
        [&](std::size_t b, std::size_t e) {
          for (std::size_t i = b; i < e; ++i) {
            if (only && !needed[i])
              continue;
            const std::size_t k = i % count_[2], j = (i / count_[2]) % count_[1],
                              l = i / (std::size_t(count_[1]) * count_[2]);
            values_[i] = f.exactSignedDistance(origin_ + spacing_ * Vec3(double(l), double(j), double(k)));
          }
        },
        256);
    buildSeconds = now() - t0;
  }

  double operator()(const Vec3& p) const {
    int base[3];
    double w[3][4];
    stencil(p, base, w);
    double v = 0.0;
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) {
        const double* row = &values_[index(base[0] + a, base[1] + b, base[2])];
        v += w[0][a] * w[1][b] * (w[2][0] * row[0] + w[2][1] * row[1] + w[2][2] * row[2] + w[2][3] * row[3]);
      }
    return v;
  }

  std::size_t nodes() const { return values_.size(); }
  std::size_t bytes() const { return values_.size() * sizeof(double); }
  int count(int a) const { return count_[a]; }
  double buildSeconds = 0.0;

private:
  std::size_t index(int l, int j, int k) const { return (std::size_t(l) * count_[1] + j) * count_[2] + k; }
  /// The first of the 4 x 4 x 4 nodes around \p p and, unless null, their weights per axis.
  void stencil(const Vec3& p, int base[3], double (*w)[4]) const {
    for (int a = 0; a < 3; ++a) {
      const double x = (p[a] - origin_[a]) / spacing_;
      const int i = std::clamp(static_cast<int>(std::floor(x)), 1, count_[a] - 3);
      base[a] = i - 1;
      if (!w)
        continue;
      const double t = x - i;
      w[a][0] = -t * (t - 1) * (t - 2) / 6.0;
      w[a][1] = (t + 1) * (t - 1) * (t - 2) / 2.0;
      w[a][2] = -(t + 1) * t * (t - 2) / 2.0;
      w[a][3] = (t + 1) * t * (t - 1) / 6.0;
    }
  }

  Vec3 origin_;
  double spacing_ = 0.0;
  int count_[3] = {0, 0, 0};
  std::vector<double> values_;
};

struct Errors {
  double max = 0.0, rms = 0.0;
};

Errors errorsOf(const std::vector<double>& approx, const std::vector<double>& exact, double scale) {
  Errors e;
  for (std::size_t i = 0; i < exact.size(); ++i) {
    const double d = std::abs(approx[i] - exact[i]);
    e.max = std::max(e.max, d);
    e.rms += d * d;
  }
  e.max /= scale;
  e.rms = std::sqrt(e.rms / static_cast<double>(exact.size())) / scale;
  return e;
}

/// The smallest uniform grid whose near-surface error (RMS, or separately max)
/// meets the adaptive field's: bracketing by factors of 2 from \p start nodes,
/// then geometric bisection on the node budget to within 5% (assumes the error
/// falls as the grid is refined, as it does but for noise). Grids evaluate only
/// the nodes the points read; each budget is built once for both criteria.
struct Matched {
  std::size_t nodes = 0; // 0: not reached within the cap
  Errors errors;
};
std::array<Matched, 2> matchedGrids(const SignedDistanceField& f, const std::vector<Vec3>& points,
                                    const std::vector<double>& exact, double D, const Errors& target,
                                    std::size_t start) {
  constexpr std::size_t cap = std::size_t(1) << 24;            // 128 MiB of nodes
  std::map<std::size_t, std::pair<std::size_t, Errors>> cache; // budget -> (nodes, errors)
  auto at = [&](std::size_t budget) -> const std::pair<std::size_t, Errors>& {
    auto it = cache.find(budget);
    if (it != cache.end())
      return it->second;
    const CubicGrid grid(f, budget, &points);
    std::vector<double> values(points.size());
    withThreads(0, [&] {
      parallelFor(
          0, points.size(),
          [&](std::size_t b, std::size_t e) {
            for (std::size_t i = b; i < e; ++i)
              values[i] = grid(points[i]);
          },
          1024);
    });
    return cache.emplace(budget, std::make_pair(grid.nodes(), errorsOf(values, exact, D))).first->second;
  };
  std::array<Matched, 2> out;
  for (int criterion = 0; criterion < 2; ++criterion) {
    auto meets = [&](std::size_t budget) {
      const Errors& e = at(budget).second;
      return criterion == 0 ? e.rms <= target.rms : e.max <= target.max;
    };
    std::size_t lo = start, hi = start;
    if (meets(start)) {
      while (lo > 64 && meets(lo))
        hi = lo, lo /= 2;
    } else {
      while (hi < cap && !meets(hi))
        lo = hi, hi = std::min(cap, 2 * hi);
      if (!meets(hi))
        continue;
    }
    while (hi > lo * 1.05 && hi > lo + 1) {
      const auto mid = static_cast<std::size_t>(std::sqrt(double(lo) * double(hi)));
      (meets(mid) ? hi : lo) = mid;
    }
    out[criterion] = {at(hi).first, at(hi).second};
  }
  return out;
}

struct Options {
  std::string meshes = LEAVEN_SHARED_MESHES;
  std::size_t points = 1000000;
  std::size_t signPoints = 2000;
  double tolerance = 1e-3;
  double boundRefinement = 0.0;
  double farFieldSlope = SdfOptions().farFieldSlope;
  std::string only;
  bool signOnly = false;
  bool match = true;
};

void accuracyTable(const Options& opt) {
  const char* names[] = {"bunny", "bunny_hr",          "armadillo", "dragon", "fertility",
                         "plane", "squirrel_demo_low", "torus",     "cube"};
  std::printf("\n== hp-adaptive SDF: tolerance %g, %zu points per set, %d threads ==\n", opt.tolerance, opt.points,
              effectiveThreadCount(0));
  std::printf("(errors relative to the bbox diagonal; throughput in million points/s with 1 / 2 threads)\n\n");
  std::printf("%-18s %7s | %6s %7s %7s %5s %7s | %9s %9s | %9s %9s | %6s %7s %5s | %11s %11s\n", "mesh", "tris",
              "build", "leaves", "coefs", "depth", "MiB", "box max", "box rms", "near max", "near rms", "viol",
              "e/B max", "und%", "hp Mq/s", "exact Mq/s");
  std::printf("%-18s %7s | %6s %7s %7s %5s %7s | %9s %9s | %9s %9s | %6s %7s %5s | %11s %11s\n", "", "",
              "grid:", "nodes", "", "", "MiB", "box max", "box rms", "near max", "near rms", "build", "", "",
              "grid Mq/s", "");
  for (const char* name : names) {
    if (!opt.only.empty() && opt.only != name)
      continue;
    const std::string path = opt.meshes + "/" + name + ".obj";
    if (!exists(path)) {
      std::printf("%-18s (missing: %s)\n", name, path.c_str());
      continue;
    }
    const TriangleMesh mesh = prepareMesh(readMesh(path), normalisedPreparation()).mesh;
    if (!validateMesh(mesh).isCleanClosed())
      std::printf("%-18s (note: not clean and closed by validateMesh)\n", name);
    SdfOptions so;
    so.tolerance = opt.tolerance;
    so.boundRefinement = opt.boundRefinement;
    so.farFieldSlope = opt.farFieldSlope;
    const double t0 = now();
    const SignedDistanceField f(mesh, so);
    const double build = now() - t0;
    const SdfStats& st = f.stats();
    const double D = f.meshBounds().diagonal().norm();
    const double pad = so.padding * f.meshBounds().sizes().maxCoeff();
    const Box3 padded(f.meshBounds().min().array() - pad, f.meshBounds().max().array() + pad);

    const std::vector<Vec3> sets[2] = {boxPoints(padded, opt.points, 1), nearPoints(mesh, opt.points, 0.05 * D, 2)};
    std::vector<double> exact[2], approx[2], bound[2];
    for (int s = 0; s < 2; ++s) {
      exact[s].resize(opt.points);
      approx[s].resize(opt.points);
      bound[s].resize(opt.points);
      withThreads(0, [&] {
        parallelFor(
            0, opt.points,
            [&](std::size_t b, std::size_t e) {
              for (std::size_t i = b; i < e; ++i) {
                exact[s][i] = f.exactSignedDistance(sets[s][i]);
                approx[s][i] = f.valueAndBound(sets[s][i], bound[s][i]);
              }
            },
            256);
      });
    }
    std::size_t violations = 0, undecided = 0;
    double worstRatio = 0.0;
    for (int s = 0; s < 2; ++s)
      for (std::size_t i = 0; i < opt.points; ++i) {
        const double e = std::abs(approx[s][i] - exact[s][i]);
        violations += e > bound[s][i];
        if (std::isfinite(bound[s][i]) && bound[s][i] > 0.0)
          worstRatio = std::max(worstRatio, e / bound[s][i]);
        undecided += s == 1 && std::abs(exact[s][i]) <= bound[s][i];
      }
    const Errors hpBox = errorsOf(approx[0], exact[0], D), hpNear = errorsOf(approx[1], exact[1], D);

    // Throughput on the near set (the harder one for exact queries).
    const std::size_t nq = std::min<std::size_t>(opt.points, 200000);
    std::vector<double> sink(opt.points);
    const double hp1 = throughput(1, opt.points, [&](std::size_t i) { sink[i] = f.value(sets[1][i]); });
    const double hp2 = throughput(2, opt.points, [&](std::size_t i) { sink[i] = f.value(sets[1][i]); });
    const double ex1 = throughput(1, nq, [&](std::size_t i) { sink[i] = f.exactSignedDistance(sets[1][i]); });
    const double ex2 = throughput(2, nq, [&](std::size_t i) { sink[i] = f.exactSignedDistance(sets[1][i]); });

    std::printf("%-18s %7zu | %5.2fs %7zu %7zu %5d %7.2f | %9.2e %9.2e | %9.2e %9.2e | %6zu %7.3f %5.1f | %5.1f/%5.1f "
                "%5.2f/%5.2f\n",
                name, mesh.triangles.size(), build, st.leaves, st.coefficients, st.depthReached, st.bytes / 1048576.0,
                hpBox.max, hpBox.rms, hpNear.max, hpNear.rms, violations, worstRatio,
                100.0 * undecided / static_cast<double>(opt.points), hp1 / 1e6, hp2 / 1e6, ex1 / 1e6, ex2 / 1e6);
    std::printf(
        "%-18s %7s |   (refine %.2fs, continuity %.2fs / %d it., jump %.1e -> %.1e, bounds %.2fs; %zu exact queries)\n",
        "", "", st.secondsRefinement, st.secondsContinuity, st.continuityIterations, st.jumpBefore / D,
        st.jumpAfter / D, st.secondsBounds, st.distanceQueries);

    const CubicGrid grid(f, st.bytes / sizeof(double));
    std::vector<double> gridValues[2];
    for (int s = 0; s < 2; ++s) {
      gridValues[s].resize(opt.points);
      withThreads(0, [&] {
        parallelFor(
            0, opt.points,
            [&](std::size_t b, std::size_t e) {
              for (std::size_t i = b; i < e; ++i)
                gridValues[s][i] = grid(sets[s][i]);
            },
            1024);
      });
    }
    const Errors gBox = errorsOf(gridValues[0], exact[0], D), gNear = errorsOf(gridValues[1], exact[1], D);
    const double g1 = throughput(1, opt.points, [&](std::size_t i) { sink[i] = grid(sets[1][i]); });
    const double g2 = throughput(2, opt.points, [&](std::size_t i) { sink[i] = grid(sets[1][i]); });
    std::printf("%-18s %7s | %6s %3dx%3dx%3d %5s %7.2f | %9.2e %9.2e | %9.2e %9.2e | %5.1fs %7s %5s | %5.1f/%5.1f\n",
                "", "", "grid", grid.count(0), grid.count(1), grid.count(2), "", grid.bytes() / 1048576.0, gBox.max,
                gBox.rms, gNear.max, gNear.rms, grid.buildSeconds, "", "", g1 / 1e6, g2 / 1e6);
    if (opt.match) {
      const double t1 = now();
      const auto matched = matchedGrids(f, sets[1], exact[1], D, hpNear, grid.nodes());
      std::printf("%-18s %7s |   matched near error, grid nodes / hp coefficients:", "", "");
      for (int c = 0; c < 2; ++c) {
        if (matched[c].nodes == 0)
          std::printf(" %s: > %zu nodes (not reached);", c == 0 ? "rms" : "max", std::size_t(1) << 24);
        else
          std::printf(" %s %.2e: %zu nodes, ratio %.1f;", c == 0 ? "rms" : "max",
                      c == 0 ? matched[c].errors.rms : matched[c].errors.max, matched[c].nodes,
                      matched[c].nodes / double(st.coefficients));
      }
      std::printf(" (%.0fs)\n", now() - t1);
    }
    std::fflush(stdout);
  }
}

void signTable(const Options& opt) {
  std::printf("\n== Inside/outside robustness: %zu random points in the padded box (box) and within 2%% of D of the "
              "surface (near) ==\n",
              opt.signPoints);
  std::printf("(reference: the exact generalized winding number, brute force over all triangles, >= 1/2 = inside)\n\n");
  std::printf("%-16s %7s %9s %6s %7s | %-5s %7s %12s %14s | %8s\n", "mesh", "tris", "sign", "susp.", "build", "set",
              "exactIn", "SDF value<0", "pseudonormal", "|w-1/2|<.1");
  for (const char* name : {"stanford-bunny", "Dragon_50k", "dragon"}) {
    const std::string path = opt.meshes + "/" + name + ".obj";
    if (!exists(path)) {
      std::printf("%-16s (missing: %s)\n", name, path.c_str());
      continue;
    }
    const TriangleMesh mesh = prepareMesh(readMesh(path), normalisedPreparation()).mesh;
    SdfOptions so;
    so.tolerance = opt.tolerance;
    const double t0 = now();
    const SignedDistanceField f(mesh, so);
    const double build = now() - t0;
    const WindingNumber reference(mesh);
    const sdf::PseudoNormals normals(mesh);
    const double orientation = validateMesh(mesh).signedVolume < 0.0 ? -1.0 : 1.0;
    const double pad = so.padding * f.meshBounds().sizes().maxCoeff();
    const double D = f.meshBounds().diagonal().norm();
    for (int set = 0; set < 2; ++set) {
      const auto points = set == 0
                              ? boxPoints(Box3(f.meshBounds().min().array() - pad, f.meshBounds().max().array() + pad),
                                          opt.signPoints, 3)
                              : nearPoints(mesh, opt.signPoints, 0.02 * D, 4);
      std::vector<int> wrongInside(points.size()), wrongValue(points.size()), wrongPseudo(points.size()),
          ambiguous(points.size());
      withThreads(0, [&] {
        parallelFor(
            0, points.size(),
            [&](std::size_t b, std::size_t e) {
              for (std::size_t i = b; i < e; ++i) {
                const Vec3& p = points[i];
                const double w = orientation * reference.exact(p);
                const bool truth = w >= 0.5;
                wrongInside[i] = f.exactInside(p) != truth;
                wrongValue[i] = (f.value(p) < 0.0) != truth;
                const auto c = f.exact().closest(p);
                wrongPseudo[i] =
                    (orientation * (p - c.point).dot(normals.at(f.exact().mesh(), c.triangle, c.point)) < 0.0) != truth;
                ambiguous[i] = std::abs(w - 0.5) < 0.1;
              }
            },
            16);
      });
      auto percent = [&](const std::vector<int>& v) {
        std::size_t n = 0;
        for (int x : v)
          n += x;
        return 100.0 * n / static_cast<double>(v.size());
      };
      std::printf("%-16s %7zu %9s %6zu %6.2fs | %-5s %6.3f%% %11.3f%% %13.3f%% | %7.3f%%\n", set == 0 ? name : "",
                  mesh.triangles.size(), f.stats().sign == SignMethod::WindingNumber ? "winding" : "pseudo",
                  f.stats().suspectTriangles, build, set == 0 ? "box" : "near", percent(wrongInside),
                  percent(wrongValue), percent(wrongPseudo), percent(ambiguous));
    }
    std::fflush(stdout);
  }
  std::printf(
      "\nexactInside: the field's robust sign; SDF value<0: the approximation's sign (wrong only within\n"
      "errorBound of the surface or of a winding-number jump); pseudonormal: the closest point's angle-\n"
      "weighted pseudonormal alone, what a closed-mesh method would give. |w-1/2|<.1: reference itself ambiguous.\n");
}

} // namespace

int main(int argc, char** argv) {
  Options opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--meshes")
      opt.meshes = next();
    else if (a == "--points")
      opt.points = std::stoull(next());
    else if (a == "--sign-points")
      opt.signPoints = std::stoull(next());
    else if (a == "--tolerance")
      opt.tolerance = std::stod(next());
    else if (a == "--bound-refinement")
      opt.boundRefinement = std::stod(next());
    else if (a == "--far-field-slope")
      opt.farFieldSlope = std::stod(next());
    else if (a == "--only")
      opt.only = next();
    else if (a == "--sign-only")
      opt.signOnly = true;
    else if (a == "--no-match")
      opt.match = false;
    else {
      std::fprintf(stderr,
                   "usage: %s [--meshes DIR] [--points N] [--tolerance T] [--sign-points M] [--bound-refinement K] "
                   "[--far-field-slope S] "
                   "[--only NAME] [--sign-only] [--no-match]\n",
                   argv[0]);
      return a == "--help" || a == "-h" ? 0 : 2;
    }
  }
  if (opt.points == 0) {
    std::fprintf(stderr, "--points must be positive\n");
    return 2;
  }
  if (!exists(opt.meshes)) {
    std::printf("leaven-benchmark-sdf: mesh folder %s is absent; nothing to measure.\n", opt.meshes.c_str());
    return 0;
  }
  if (!opt.signOnly)
    accuracyTable(opt);
  if (opt.only.empty() || opt.signOnly)
    signTable(opt);
  return 0;
}

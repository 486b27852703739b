// Blue-noise volume sampling benchmark: the paper's Table 1 setting (r = 0.02)
// on the shared meshes. Prints SDF build and sampling times apart, peak memory,
// count, count relative to a simple cubic lattice, minimum-distance ratio,
// coverage (largest gap / 2r over random domain points) and the SPH density
// statistics of the interior particles (SphDensity.h: cubic spline, h = 2r,
// mass (2r)^3, deeper than 4r), before and after relaxation and refill, with
// the relaxation's, refill's and statistics' times, and the spread measured
// again here without the project's SPH code (brute force over cells).
// Usage: leaven-benchmark-bluenoise [--case NAME]... [--relaxed-only] [mesh-folder] [probes] [threads...]
// (--case: only the named meshes, e.g. --case dragon; --relaxed-only: skip the unrelaxed runs).
#include "BenchmarkCommon.h"
#include "mesh/MeshIO.h"
#include "mesh/MeshPreparation.h"
#include "sampling/VolumeBlueNoiseSampler.h"
#include "sdf/SignedDistanceField.h"
#include "support/Parallel.h"
#include "support/PointGrid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

using namespace leaven;

namespace {
std::vector<Vec3> domainProbes(const VolumeDomain& domain, std::size_t n) {
  const Box3& box = domain.samplingBox();
  RandomStream rng(17, 3);
  std::vector<Vec3> out;
  for (std::size_t tries = 0; out.size() < n && tries < 50 * n; ++tries) {
    const Vec3 p = box.min() + box.sizes().cwiseProduct(Vec3(rng.uniform(), rng.uniform(), rng.uniform()));
    if (domain.contains(p))
      out.push_back(p);
  }
  return out;
}

/// The measure, computed here without the project's SPH code: Monaghan's
/// cubic spline with h = 2r (support 4r), mass (2r)^3, over the particles deeper
/// than 2h below the surface (exact distance). Neighbours from a plain map of
/// cells of side 4r. Returns the relative spread (standard deviation / mean).
double independentSpread(const std::vector<Vec3>& x, const SignedDistanceField& field, double r, std::size_t* count) {
  const double h = 2 * r, support = 2 * h, sigma = 1 / (3.14159265358979323846 * h * h * h), mass = h * h * h;
  auto key = [&](const Vec3& p) {
    return std::array<long, 3>{long(std::floor(p.x() / support)), long(std::floor(p.y() / support)),
                               long(std::floor(p.z() / support))};
  };
  std::vector<std::pair<std::array<long, 3>, std::size_t>> cells(x.size()); // (cell, particle), sorted
  for (std::size_t i = 0; i < x.size(); ++i)
    cells[i] = {key(x[i]), i};
  std::sort(cells.begin(), cells.end());
  std::vector<double> rho(x.size(), 0.0);
  std::vector<char> interior(x.size());
  parallelFor(
      0, x.size(),
      [&](std::size_t i0, std::size_t i1) {
        for (std::size_t i = i0; i < i1; ++i) {
          interior[i] = field.exactSignedDistance(x[i]) < -support;
          if (!interior[i])
            continue;
          const auto c = key(x[i]);
          double sum = 0;
          for (long dk = -1; dk <= 1; ++dk)
            for (long dj = -1; dj <= 1; ++dj)
              for (long di = -1; di <= 1; ++di) {
                const std::array<long, 3> cell{c[0] + di, c[1] + dj, c[2] + dk};
                auto it = std::lower_bound(cells.begin(), cells.end(), std::make_pair(cell, std::size_t{0}));
                for (; it != cells.end() && it->first == cell; ++it) {
                  const std::size_t j = it->second;
                  const double q = (x[i] - x[j]).norm() / h;
                  sum += q < 1 ? 1 - 1.5 * q * q + 0.75 * q * q * q : q < 2 ? 0.25 * (2 - q) * (2 - q) * (2 - q) : 0.0;
                }
              }
          rho[i] = mass * sigma * sum;
        }
      },
      1024);
  double n = 0, s1 = 0, s2 = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (interior[i])
      n += 1, s1 += rho[i], s2 += rho[i] * rho[i];
  *count = static_cast<std::size_t>(n);
  const double mean = s1 / n;
  return std::sqrt(std::max(0.0, s2 / n - mean * mean)) / mean;
}
} // namespace

int main(int argc, char** argv) {
  std::vector<std::string> names, positional;
  bool relaxedOnly = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--case" && i + 1 < argc)
      names.push_back(argv[++i]);
    else if (a == "--relaxed-only")
      relaxedOnly = true;
    else
      positional.push_back(a);
  }
  const std::string folder = positional.size() > 0 ? positional[0] : LEAVEN_SHARED_MESHES;
  const std::size_t probes = positional.size() > 1 ? std::stoul(positional[1]) : 200000;
  std::vector<int> threadCounts;
  for (std::size_t i = 2; i < positional.size(); ++i)
    threadCounts.push_back(std::stoi(positional[i]));
  if (threadCounts.empty())
    threadCounts = {1, 2};
  auto cases = bench::paperCases(folder);
  if (!names.empty())
    cases.erase(std::remove_if(
                    cases.begin(), cases.end(),
                    [&](const bench::Case& c) { return std::find(names.begin(), names.end(), c.name) == names.end(); }),
                cases.end());
  if (cases.empty()) {
    std::printf("no meshes found in %s: nothing to measure\n", folder.c_str());
    return 0;
  }
  std::printf("%-10s %3s %7s %8s %8s %8s %8s %9s %9s %7s %8s %7s %7s\n", "mesh", "thr", "sdf[s]", "total[s]", "trials",
              "fill", "relax", "particles", "trials", "latt", "minDist", "cover", "MiB");
  for (const auto& c : cases) {
    const TriangleMesh mesh = readMesh(c.path);
    const PreparedMesh prepared = prepareMesh(mesh, normalisedPreparation(c.scale));
    for (int threads : threadCounts) {
      SdfOptions so;
      so.tolerance = kBlueNoiseFieldTolerance;
      so.threads = threads;
      const double t0 = bench::now();
      const SignedDistanceField field(prepared.mesh, so);
      const double sdfSeconds = bench::now() - t0;
      for (bool relax : {false, true}) {
        if (relaxedOnly && !relax)
          continue;
        VolumeBlueNoiseOptions o;
        o.threads = threads;
        o.relax = relax;
        o.computeDensityStatistics = true;
        o.restDensity = 1000.0;
        const double t1 = bench::now();
        const VolumeBlueNoiseSamples s = sampleVolumeBlueNoise(field, o);
        const double total = bench::now() - t1;
        const double d = 2 * o.radius;
        const double minRatio = PointGrid(s.positions, d).minimumPairDistance(2 * d) / d;
        VolumeDomainOptions dom;
        dom.radius = o.radius;
        const auto probePoints = domainProbes(VolumeDomain(field, dom), probes);
        const double cover = bench::coverage(s.positions, probePoints, d);
        std::printf("%-10s %3d %7.2f %8.3f %8.3f %8.3f %8.3f %9zu %9zu %7.3f %8.4f %7.4f %7.0f%s\n", c.name.c_str(),
                    threads, sdfSeconds, total, s.stats.secondsTrials, s.stats.secondsFill, s.stats.secondsRelax,
                    s.positions.size(), s.stats.afterTrials, s.stats.latticeRatio, minRatio, cover,
                    bench::peakMemoryMiB(), relax ? "  relaxed" : "");
        std::printf("%-10s     SPH density (rest 1000, mass (2r)^3): interior %zu, mean %.1f, spread %.4f", "",
                    s.stats.before.interior, s.stats.before.mean, s.stats.before.relativeSpread);
        if (relax)
          std::printf(" -> mean %.1f, spread %.4f", s.stats.after.mean, s.stats.after.relativeSpread);
        // The mass that puts the interior at rest density by this measure, relative to rho_0 (2r)^3.
        std::printf("; rest mass = %.3f rho_0 (2r)^3\n", s.stats.suggestedMass / (o.restDensity * d * d * d));
        std::printf("%-10s     relax %.3f s + refill %.3f s (%zu particles added), density statistics %.3f s\n", "",
                    s.stats.secondsRelax, s.stats.secondsRefill, s.stats.refilled, s.stats.secondsStatistics);
        if (relax) // what the filter's user waits for in the core, the field included
          std::printf(
              "%-10s     whole relaxed sampling %.3f s (field %.3f s + sampling %.3f s: setup %.3f, trials %.3f, "
              "fill %.3f, relax %.3f, refill %.3f, statistics %.3f), %d iterations\n",
              "", sdfSeconds + total, sdfSeconds, total, s.stats.secondsSetup, s.stats.secondsTrials,
              s.stats.secondsFill, s.stats.secondsRelax, s.stats.secondsRefill, s.stats.secondsStatistics,
              s.stats.relaxIterations);
        std::size_t interior = 0;
        const double spread = independentSpread(s.positions, field, o.radius, &interior);
        std::printf("%-10s     independent check (M4, h = 2r, deeper than 4r): interior %zu, spread %.4f\n", "",
                    interior, spread);
        std::fflush(stdout);
      }
    }
  }
  std::printf("latt: particles / (volume / (2r)^3); minDist: smallest pair distance / 2r (>= 1); cover: largest "
              "distance from %zu random domain points to the nearest particle / 2r (maximal <= 1)\n",
              probes);
  return 0;
}

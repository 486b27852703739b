// Surface sampling benchmark: the paper's Table 1 setting on the shared meshes.
// Prints time, count, minimum-distance ratio and coverage for both norms and
// 1 and 2 threads. Each case runs `runs` times (the same output each time):
// the median time and the best one are printed, the trial and fill times of
// the median run. Usage: leaven-benchmark-surface [mesh-folder] [probes] [runs]
#include "BenchmarkCommon.h"
#include "mesh/MeshIO.h"
#include "sampling/SurfaceSampler.h"
#include "support/PointGrid.h"

#include <algorithm>
#include <cstdio>
#include <utility>
#include <vector>

using namespace leaven;

int main(int argc, char** argv) {
  const std::string folder = argc > 1 ? argv[1] : LEAVEN_SHARED_MESHES;
  const std::size_t probes = argc > 2 ? std::stoul(argv[2]) : 1000000;
  const int runs = argc > 3 ? std::max(1, std::stoi(argv[3])) : 3;
  const auto cases = bench::paperCases(folder);
  if (cases.empty()) {
    std::printf("no meshes found in %s: nothing to measure\n", folder.c_str());
    return 0;
  }
  std::printf("%-10s %-9s %3s %9s %8s %9s %9s %9s %8s %8s %8s %7s %7s\n", "mesh", "norm", "thr", "total[s]", "best[s]",
              "trials[s]", "fill[s]", "samples", "trials", "minDist", "cover", "cover0", "MiB");
  for (const auto& c : cases) {
    const TriangleMesh mesh = readMesh(c.path);
    for (DistanceNorm norm : {DistanceNorm::Geodesic, DistanceNorm::Euclidean})
      for (int threads : {1, 2}) {
        SurfaceOptions o;
        o.norm = norm;
        o.threads = threads;
        o.preparation = normalisedPreparation(c.scale);
        o.minimumDistance = 0.02;
        // The same seed gives the same samples every run: one result is kept.
        SurfaceSamples s;
        std::vector<std::pair<double, SurfaceSamples::Stats>> timed;
        for (int r = 0; r < runs; ++r) {
          s = {};
          const double t0 = bench::now();
          s = sampleSurface(mesh, o);
          timed.emplace_back(bench::now() - t0, s.stats);
        }
        std::sort(timed.begin(), timed.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
        const double total = timed[timed.size() / 2].first, best = timed.front().first;
        const SurfaceSamples::Stats& stats = timed[timed.size() / 2].second;
        const double d = o.minimumDistance;
        const double minRatio = PointGrid(s.positions, d).minimumPairDistance(2 * d) / d;
        const PreparedMesh p = prepareMesh(mesh, o.preparation);
        const auto probePoints = bench::surfaceProbes(p.mesh, probes, 11, 1);
        const double cover = bench::coverage(s.positions, probePoints, d);
        // Coverage of the trials alone, from a run without the fill pass (1 thread rows only).
        double coverTrials = 0;
        if (threads == 1) {
          SurfaceOptions noFill = o;
          noFill.fillGaps = false;
          coverTrials = bench::coverage(sampleSurface(mesh, noFill).positions, probePoints, d);
        }
        std::printf("%-10s %-9s %3d %9.3f %8.3f %9.3f %9.3f %9zu %8zu %8.4f %8.4f %7.3f %7.0f\n", c.name.c_str(),
                    norm == DistanceNorm::Geodesic ? "geodesic" : "euclidean", threads, total, best,
                    stats.secondsTrials, stats.secondsFill, s.positions.size(), stats.afterTrials, minRatio, cover,
                    coverTrials, bench::peakMemoryMiB());
        std::fflush(stdout);
      }
  }
  std::printf("total: median of %d runs; best: the fastest\n", runs);
  std::printf("minDist: smallest pairwise Euclidean distance / d (>= 1 for the Euclidean norm; the geodesic norm "
              "bounds the geodesic approximation instead)\ncover: largest distance from %zu random surface points to "
              "the nearest sample / d (maximal <= 1); cover0: the same without the fill pass\n",
              probes);
  return 0;
}

// Blue-noise volume sampling benchmark: the paper's Table 1 setting (r = 0.02)
// on the shared meshes. Prints SDF build and sampling times apart, peak memory,
// count, count relative to a simple cubic lattice, minimum-distance ratio,
// coverage (largest gap / 2r over random domain points) and the SPH density
// statistics of the interior particles, before and after relaxation.
// Usage: leaven-benchmark-bluenoise [mesh-folder] [probes] [threads...]
#include "BenchmarkCommon.h"
#include "MeshIO.h"
#include "MeshPreparation.h"
#include "PointGrid.h"
#include "SignedDistanceField.h"
#include "VolumeBlueNoiseSampler.h"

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
} // namespace

int main(int argc, char** argv) {
  const std::string folder = argc > 1 ? argv[1] : LEAVEN_SHARED_MESHES;
  const std::size_t probes = argc > 2 ? std::stoul(argv[2]) : 200000;
  std::vector<int> threadCounts;
  for (int i = 3; i < argc; ++i)
    threadCounts.push_back(std::stoi(argv[i]));
  if (threadCounts.empty())
    threadCounts = {1, 2};
  const auto cases = bench::paperCases(folder);
  if (cases.empty()) {
    std::printf("no meshes found in %s: nothing to measure\n", folder.c_str());
    return 0;
  }
  std::printf("%-10s %3s %7s %8s %8s %8s %8s %9s %9s %7s %8s %7s %7s\n", "mesh", "thr", "sdf[s]", "total[s]",
              "trials", "fill", "relax", "particles", "trials", "latt", "minDist", "cover", "MiB");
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
        VolumeBlueNoiseOptions o;
        o.threads = threads;
        o.relax = relax;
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
        // The mass that puts this packing at rest density, relative to rho_0 (2r)^3.
        std::printf("; rest-density mass / (rho_0 (2r)^3) = %.3f\n",
                    s.stats.suggestedMass / (o.restDensity * d * d * d));
        std::fflush(stdout);
      }
    }
  }
  std::printf("latt: particles / (volume / (2r)^3); minDist: smallest pair distance / 2r (>= 1); cover: largest "
              "distance from %zu random domain points to the nearest particle / 2r (maximal <= 1)\n",
              probes);
  return 0;
}

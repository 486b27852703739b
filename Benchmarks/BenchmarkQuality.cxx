// Per-particle volumes and the sampling quality measure in the paper's Table 1
// setting (normalise, then bunny x2, squirrel x3, armadillo x6, dragon x12;
// d = 0.02 for surfaces, r = 0.02 for volumes). For each sampler: the cost of
// its Volume array, the raw sum (before any rescale) over the domain's volume,
// and the mean volume over the lattice's (2r)^3 or d^3; then the cost of
// measureSamplingQuality() on the surface and blue-noise sets with their mesh,
// and what it reports.
// Usage: leaven-benchmark-quality [mesh-folder] [probes] [threads]
#include "BenchmarkCommon.h"
#include "mesh/MeshIO.h"
#include "mesh/MeshPreparation.h"
#include "sampling/SurfaceSampler.h"
#include "sampling/VolumeBlueNoiseSampler.h"
#include "sampling/VolumeGridSampler.h"
#include "sdf/SignedDistanceField.h"
#include "sph/ParticleVolume.h"

#include <cstdio>
#include <sys/resource.h>

using namespace leaven;

namespace {

/// CPU seconds of this process so far (all threads): steadier than wall time on a shared machine.
double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v)
    s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

void printQuality(const char* mesh, const char* set, std::size_t n, double seconds, double cpu,
                  const SamplingQualityReport& q) {
  std::printf("Quality: %-10s %-9s %9zu %8.1f %8.1f %8.4f %8.4f %8.4f %8zu %8.4f %8.4f %s\n", mesh, set, n,
              1e3 * seconds, 1e3 * cpu, q.minimumSpacingRatio, q.largestGapRatio, q.fractionInDomain,
              q.densityStats.interior, q.densityStats.mean, q.densityStats.relativeSpread, particleSetKindName(q.kind));
}

} // namespace

int main(int argc, char** argv) {
  const std::string folder = argc > 1 ? argv[1] : LEAVEN_SHARED_MESHES;
  const std::size_t probes = argc > 2 ? std::stoul(argv[2]) : 100000;
  const int threads = argc > 3 ? std::stoi(argv[3]) : 0;
  const auto cases = bench::paperCases(folder);
  if (cases.empty()) {
    std::printf("no meshes found in %s: nothing to measure\n", folder.c_str());
    return 0;
  }
  std::printf("Volumes: %-10s %-9s %9s %9s %9s %10s %10s\n", "mesh", "sampler", "particles", "ms", "cpu ms",
              "raw/domain", "mean/cell");
  struct Sets {
    std::string name;
    std::shared_ptr<SignedDistanceField> field;
    std::vector<Vec3> surface, blueNoise;
  };
  std::vector<Sets> sets;
  for (const auto& c : cases) {
    const TriangleMesh mesh = readMesh(c.path);
    const PreparedMesh prepared = prepareMesh(mesh, normalisedPreparation(c.scale));
    SdfOptions so;
    so.tolerance = kBlueNoiseFieldTolerance;
    so.threads = threads;
    Sets s{c.name, std::make_shared<SignedDistanceField>(prepared.mesh, so), {}, {}};

    SurfaceOptions surface;
    surface.minimumDistance = 0.02; // Table 1 (the mesh is prepared already)
    surface.threads = threads;
    surface.preparation.normalize = false; // already prepared
    const SurfaceSamples ss = sampleSurface(prepared.mesh, surface);
    double t0 = bench::now(), c0 = cpuSeconds();
    const ParticleVolumes vs =
        boundaryVolumes(ss.positions, surface.minimumDistance, ss.toPrepared, surface.outputFrame, threads);
    double ms = 1e3 * (bench::now() - t0), cpu = 1e3 * (cpuSeconds() - c0);
    const double d = surface.minimumDistance;
    std::printf("Volumes: %-10s %-9s %9zu %9.1f %9.1f %10s %10.4f\n", c.name.c_str(), "surface", ss.positions.size(),
                ms, cpu, "-", mean(vs.volume) / (d * d * d));

    VolumeGridOptions grid;
    grid.radius = 0.02;
    grid.threads = threads;
    const VolumeGridSamples gs = sampleVolumeGrid(*s.field, grid);
    t0 = bench::now(), c0 = cpuSeconds();
    const ParticleVolumes vg =
        latticeVolumes(gs.positions.size(), gs.lattice.volumePerPoint(), grid.toPrepared, grid.outputFrame);
    ms = 1e3 * (bench::now() - t0), cpu = 1e3 * (cpuSeconds() - c0);
    const double cell = 8 * grid.radius * grid.radius * grid.radius;
    std::printf("Volumes: %-10s %-9s %9zu %9.1f %9.1f %10.4f %10.4f\n", c.name.c_str(), "grid", gs.positions.size(), ms,
                cpu, vg.sum / gs.stats.volume, mean(vg.volume) / cell);

    VolumeBlueNoiseOptions bn;
    bn.radius = 0.02;
    bn.threads = threads;
    const VolumeBlueNoiseSamples bs = sampleVolumeBlueNoise(*s.field, bn);
    t0 = bench::now(), c0 = cpuSeconds();
    const ParticleVolumes vb =
        blueNoiseVolumes(bs.positions, *s.field, makeDomainOptions(bn), bn.toPrepared, bn.outputFrame, threads);
    ms = 1e3 * (bench::now() - t0), cpu = 1e3 * (cpuSeconds() - c0);
    std::printf("Volumes: %-10s %-9s %9zu %9.1f %9.1f %10.4f %10.4f  first layer %zu, factor %.4f; sampling %.0f ms\n",
                c.name.c_str(), "bluenoise", bs.positions.size(), ms, cpu, vb.rawSum / vb.target,
                mean(vb.volume) / cell, vb.boundaryParticles, vb.scale,
                1e3 * (bs.stats.secondsSetup + bs.stats.secondsTrials + bs.stats.secondsFill + bs.stats.secondsRelax));
    std::fflush(stdout);
    s.surface = ss.positions;
    s.blueNoise = bs.positions;
    sets.push_back(std::move(s));
  }
  std::printf("\nQuality: %-10s %-9s %9s %8s %8s %8s %8s %8s %8s %8s %8s kind\n", "mesh", "set", "particles", "ms",
              "cpu ms", "minSpace", "gap", "inDomain", "interior", "rhoMean", "spread");
  for (const Sets& s : sets) {
    SamplingQualityOptions o;
    o.probes = probes;
    o.threads = threads;
    o.spacing = 0.02;
    double t0 = bench::now(), c0 = cpuSeconds();
    SamplingQualityReport q = measureSamplingQuality(s.surface, o, s.field.get());
    printQuality(s.name.c_str(), "surface", s.surface.size(), bench::now() - t0, cpuSeconds() - c0, q);
    o.spacing = 0.04;
    t0 = bench::now(), c0 = cpuSeconds();
    q = measureSamplingQuality(s.blueNoise, o, s.field.get());
    printQuality(s.name.c_str(), "bluenoise", s.blueNoise.size(), bench::now() - t0, cpuSeconds() - c0, q);
    std::printf("Quality: %-10s %-9s neighbours %.1f ms, distances %.1f ms, probes %.1f ms\n", "", "",
                1e3 * q.secondsNeighbours, 1e3 * q.secondsDistance, 1e3 * q.secondsProbes);
    std::fflush(stdout);
  }
  std::printf("ms: wall time, cpu ms: CPU time of all threads; raw/domain: sum of 1 / sum_j W_ij over the domain's "
              "volume (grid: count (2r)^3 over it); mean/cell: mean "
              "Volume over d^3 (surface) or (2r)^3; minSpace: smallest nearest-neighbour distance / spacing; gap: "
              "largest probe-to-particle distance / spacing (%zu probes); interior density relative to rho_0\n",
              probes);
  return 0;
}

// Grid volume sampling on the paper's Table 1 setting (normalise, then scale
// bunny x2, squirrel x3, armadillo x6, dragon x12; r = 0.02), all four
// lattices on the dragon, the count's independence of the SDF tolerance
// (1e-2 and 3e-3 against the default 1e-3), and 10 and 100 million particles
// on the dragon with a finer radius. Each row: SDF build, sampling split into
// triangle lists / classification / emission, particles, exact distances and
// exact-sign fallbacks, density ratio, positions-only time, peak memory.
//
// usage: leaven-benchmark-grid [mesh folder] [--quick] [--threads N]
//   --quick skips the tolerance sweep and the 10 / 100 million runs.

#include "BenchmarkCommon.h"

#include "mesh/MeshIO.h"
#include "mesh/MeshPreparation.h"
#include "sampling/VolumeGridSampler.h"
#include "sdf/SignedDistanceField.h"
#include "support/Errors.h"
#include "support/Parallel.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

namespace {

using namespace leaven;

struct Built {
  PreparedMesh prepared;
  std::shared_ptr<const SignedDistanceField> field;
  double seconds = 0.0;
};

Built build(const bench::Case& c, const SdfOptions& sdf) {
  Built b;
  b.prepared = prepareMesh(readMesh(c.path), normalisedPreparation(c.scale));
  const double t0 = bench::now();
  b.field = std::make_shared<const SignedDistanceField>(b.prepared.mesh, sdf);
  b.seconds = bench::now() - t0;
  return b;
}

void header() {
  std::printf("%-10s %-21s %8s %7s %7s %7s %7s %7s %11s %9s %7s %8s %7s %8s\n", "mesh", "lattice", "radius", "sdf s",
              "bins s", "class s", "emit s", "total s", "particles", "exact d", "exact s", "density", "bare s",
              "peak MiB");
}

std::uint64_t run(const std::string& name, const Built& b, Lattice lattice, double r, int threads) {
  VolumeGridOptions o;
  o.radius = r;
  o.lattice = lattice;
  o.threads = threads;
  o.toPrepared = b.prepared.toPrepared;
  // Positions only (no per-particle SDF value), the figure to compare with Algorithm 2.
  o.signedDistance = false;
  double t0 = bench::now();
  const std::uint64_t bareCount = sampleVolumeGrid(*b.field, o).stats.count;
  const double bareSeconds = bench::now() - t0;
  o.signedDistance = true;
  t0 = bench::now();
  const VolumeGridSamples res = sampleVolumeGrid(*b.field, o);
  const double seconds = bench::now() - t0;
  if (bareCount != res.stats.count)
    std::printf("ERROR: the count differs with and without signed distances\n");
  std::printf("%-10s %-21s %8.5f %7.2f %7.3f %7.3f %7.3f %7.3f %11llu %9llu %7llu %8.4f %7.3f %8.0f\n", name.c_str(),
              latticeName(lattice), r, b.seconds, res.stats.secondsBins, res.stats.secondsClassify,
              res.stats.secondsEmit, seconds, static_cast<unsigned long long>(res.stats.count),
              static_cast<unsigned long long>(res.stats.exactDistances),
              static_cast<unsigned long long>(res.stats.exactSigns), res.stats.densityRatio, bareSeconds,
              bench::peakMemoryMiB());
  std::fflush(stdout);
  return res.stats.count;
}

} // namespace

int main(int argc, char** argv) {
  std::string folder = LEAVEN_SHARED_MESHES;
  bool quick = false;
  int threads = 0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick"))
      quick = true;
    else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc)
      threads = std::atoi(argv[++i]);
    else
      folder = argv[i];
  }
  const auto cases = bench::paperCases(folder);
  if (cases.empty()) {
    std::printf("leaven-benchmark-grid: no meshes in %s; nothing to measure (pass the folder as argument)\n",
                folder.c_str());
    return 0;
  }
  std::printf("Grid volume sampling, r = 0.02, clearance 1 r, threads %d (0 = all: %d)\n", threads,
              effectiveThreadCount(threads));
  std::printf("total s = sampling with per-particle SDF values (bins + classify + emit); bare s = positions only\n");
  std::printf("(bare runs first: on a mesh's first row it includes deriving the mesh's triangle data once)\n");
  std::printf("exact d = exact point-triangle distances near the surface; exact s = robust-sign fallbacks "
              "(field.exactInside)\n");
  std::printf("density = count * volume per lattice point / mesh volume\n\n");
  try {
    header();
    const SdfOptions sdf;
    std::unique_ptr<Built> dragon;
    std::uint64_t dragonCount = 0;
    for (const auto& c : cases) {
      auto b = std::make_unique<Built>(build(c, sdf));
      if (c.name == "dragon") {
        for (Lattice l : {Lattice::SimpleCubic, Lattice::BodyCenteredCubic, Lattice::FaceCenteredCubic,
                          Lattice::HexagonalClosePacked}) {
          const std::uint64_t n = run(c.name, *b, l, 0.02, threads);
          if (l == Lattice::SimpleCubic)
            dragonCount = n;
        }
        dragon = std::move(b);
      } else {
        run(c.name, *b, Lattice::SimpleCubic, 0.02, threads);
      }
    }
    if (quick || !dragon)
      return 0;

    // The count does not depend on the SDF tolerance: the exact distance decides.
    std::printf("\nDragon x12, simple cubic, r = 0.02, other SDF tolerances (default 1e-3: %llu particles)\n",
                static_cast<unsigned long long>(dragonCount));
    header();
    for (double tolerance : {1e-2, 3e-3}) {
      SdfOptions o;
      o.tolerance = tolerance;
      const Built b = build(cases.back(), o);
      const std::uint64_t n = run("dragon", b, Lattice::SimpleCubic, 0.02, threads);
      std::printf("  tolerance %g: %zu leaves, %zu coefficients; count %s the default's\n", tolerance,
                  b.field->stats().leaves, b.field->stats().coefficients, n == dragonCount ? "equals" : "DIFFERS FROM");
    }

    std::printf("\nDragon x12, simple cubic, 10 and 100 million particles (default SDF, built once above)\n");
    header();
    // The count scales as r^-3 from 1.4195 million at r = 0.02.
    for (double millions : {10.0, 100.0})
      run("dragon", *dragon, Lattice::SimpleCubic, 0.02 * std::cbrt(1.4195 / millions), threads);
  } catch (const leaven::Error& e) {
    std::fprintf(stderr, "leaven-benchmark-grid: %s\n", e.what());
    return 1;
  }
  return 0;
}

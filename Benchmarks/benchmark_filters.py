"""The Leaven filters end to end, as a user waits for them, against the reference.

Each filter runs through ParaView's server manager with its defaults in the
paper's Table 1 setting: NormalizeMesh on, Scale bunny x2, squirrel x3,
armadillo x6, dragon x12, d = r = 0.02 (set explicitly, whatever the filters'
defaults are), the surface sampler with the geodesic norm. A run times
UpdatePipeline() on a new filter proxy, so it includes everything the filter
does: the VTK -> core conversion, the preparation, the signed distance field
build (no cache is warm), the sampling and the VTK output. The reader has run
before (not timed). Each case runs --runs times per thread count; the median
is printed, with the ratio of the reference's time (below) to ours.

REFERENCE holds the reference side of the comparison: the core of a1ex90/Leaven
built headless, one thread (its 2-thread runs were slower), measured on a
2-core machine in the same session as the first figures of this benchmark.
A ratio above 1 means that we are faster.

Usage:
  pvpython Benchmarks/benchmark_filters.py [--plugin Leaven.so] [--meshes DIR]
           [--runs 5] [--threads 1 2] [--filters surface grid bluenoise]
           [--cases bunny squirrel armadillo dragon] [--hash]
By default the plugin is the build tree's (build/lib/paraview-5.11/plugins/Leaven/Leaven.so
beside this folder) unless PV_PLUGIN_PATH already loaded it, and the meshes are
../shared/meshes beside the source tree. --hash also prints a hash of each
output's points (and SignedDistance for the grid): equal hashes at 1 and 2
threads show that the output does not depend on the thread count.
"""

import argparse
import hashlib
import os
import statistics
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(HERE)

CASES = [  # name, file, scale (the paper's Table 1)
    ("bunny", "bunny.obj", 2.0),
    ("squirrel", "squirrel_demo_low.obj", 3.0),
    ("armadillo", "armadillo.obj", 6.0),
    ("dragon", "dragon.obj", 12.0),
]

# Seconds, reference core, 1 thread (issue 15's table).
REFERENCE = {
    ("surface", "bunny"): 0.49, ("surface", "squirrel"): 1.16,
    ("surface", "armadillo"): 5.12, ("surface", "dragon"): 25.8,
    ("grid", "bunny"): 0.64, ("grid", "squirrel"): 0.61,
    ("grid", "armadillo"): 2.48, ("grid", "dragon"): 2.60,
    ("bluenoise", "bunny"): 3.02, ("bluenoise", "squirrel"): 5.85,
    ("bluenoise", "armadillo"): 38.3, ("bluenoise", "dragon"): 220.0,
}
FILTERS = ("surface", "grid", "bluenoise")
LABELS = {"surface": "surface (geodesic)", "grid": "grid", "bluenoise": "blue noise"}
LENGTH = 0.02  # d = r, a fraction of the normalised box's longest side


def parse_arguments():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--plugin", default=os.path.join(
        SOURCE, "build", "lib", "paraview-5.11", "plugins", "Leaven", "Leaven.so"))
    parser.add_argument("--meshes", default=os.path.join(os.path.dirname(SOURCE), "shared", "meshes"))
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--filters", nargs="+", choices=FILTERS, default=list(FILTERS))
    parser.add_argument("--cases", nargs="+", choices=[c[0] for c in CASES], default=[c[0] for c in CASES])
    parser.add_argument("--hash", action="store_true", help="print a hash of each output")
    arguments = parser.parse_args()
    if arguments.runs < 1 or any(t < 1 for t in arguments.threads):
        parser.error("--runs and --threads take positive numbers")
    return arguments


def load_plugin(simple, path):
    if hasattr(simple, "SurfaceSampler"):
        return  # PV_PLUGIN_PATH loaded it
    if not os.path.isfile(path):
        sys.exit("benchmark_filters: no plugin at %s (build Leaven, or pass --plugin)" % path)
    simple.LoadPlugin(path, remote=False, ns=vars(simple))


def make_filter(simple, kind, reader, scale, threads):
    common = dict(Input=reader, NormalizeMesh=1, Scale=[scale] * 3, OutputFrame="Prepared",
                  NumberOfThreads=threads)
    if kind == "surface":
        return simple.SurfaceSampler(MinimumDistance=LENGTH, DistanceNorm="Geodesic", **common)
    if kind == "grid":
        return simple.VolumeGridSampler(Radius=LENGTH, **common)
    return simple.VolumeBlueNoiseSampler(Radius=LENGTH, **common)


def output_hash(data):
    from vtkmodules.util.numpy_support import vtk_to_numpy
    digest = hashlib.sha1()
    if data.GetPoints() is not None:
        digest.update(vtk_to_numpy(data.GetPoints().GetData()).tobytes())
    sd = data.GetPointData().GetArray("SignedDistance")
    if sd is not None:
        digest.update(vtk_to_numpy(sd).tobytes())
    return digest.hexdigest()[:12]


def run_case(simple, servermanager, kind, reader, scale, threads, runs, want_hash):
    """Median and all times of `runs` end-to-end runs, the particle count, the hash."""
    times, count, digest = [], 0, ""
    for _ in range(runs):
        sampler = make_filter(simple, kind, reader, scale, threads)
        start = time.perf_counter()
        sampler.UpdatePipeline()
        times.append(time.perf_counter() - start)
        data = servermanager.Fetch(sampler)
        count = data.GetNumberOfPoints()
        if want_hash:
            digest = output_hash(data)
        simple.Delete(sampler)
        del sampler
    return statistics.median(times), times, count, digest


def main():
    arguments = parse_arguments()
    from paraview import servermanager, simple
    load_plugin(simple, arguments.plugin)
    cases = [c for c in CASES if c[0] in arguments.cases]
    present = [c for c in cases if os.path.isfile(os.path.join(arguments.meshes, c[1]))]
    if not present:
        print("benchmark_filters: no meshes in %s; nothing to measure (pass --meshes)" % arguments.meshes)
        return 0
    print("Leaven filters end to end (UpdatePipeline of a new proxy), median of %d runs; "
          "NormalizeMesh on, d = r = %g" % (arguments.runs, LENGTH))
    print("ratio = reference (1 thread) / ours: above 1 is faster than the reference\n")
    header = "| case | reference, 1 thread |"
    for t in arguments.threads:
        header += " ours, %d thread%s | ratio |" % (t, "" if t == 1 else "s")
    header += " particles |" + (" hash |" if arguments.hash else "")
    print(header)
    print("|" + "---|" * (header.count("|") - 1))
    sys.stdout.flush()
    for kind in arguments.filters:
        for name, filename, scale in present:
            reader = simple.OpenDataFile(os.path.join(arguments.meshes, filename))
            reader.UpdatePipeline()
            reference = REFERENCE[(kind, name)]
            row = "| %s x%g %s | %.3g s |" % (name, scale, LABELS[kind], reference)
            hashes = set()
            count = 0
            for threads in arguments.threads:
                median, _, count, digest = run_case(simple, servermanager, kind, reader, scale, threads,
                                                    arguments.runs, arguments.hash)
                hashes.add(digest)
                row += " %.3g s | %.1fx |" % (median, reference / median)
            row += " %d |" % count
            if arguments.hash:
                row += " %s |" % ("/".join(sorted(hashes)) if len(hashes) > 1 else hashes.pop())
            print(row)
            sys.stdout.flush()
            simple.Delete(reader)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""What the Python API adds to the core's time, on the paper's Table 1 dragon.

    PYTHONPATH=build/lib/python3.11/site-packages /usr/bin/python3 Benchmarks/benchmark_python.py \
        [mesh folder] [runs] [threads]

Setting of leaven-benchmark-surface / -grid: dragon.obj normalised and scaled
x12, d = r = 0.02 (the default 0.02 of the normalised frame). Each run, in
turn, times
- the VTK filter class alone (SetInputData, Update), from Python;
- leaven.sample_surface / sample_volume_grid on the same vtkPolyData;
- the same function given (vertices, triangles) numpy arrays;
and, for each call, the core's own phases as the filter records them in the
output's field data (surface: SecondsTrials + SecondsFill; grid: SecondsSdf
+ SecondsBins + SecondsClassify + SecondsEmit: what the C++ benchmarks time;
both plus SecondsVolume, the per-particle Volume array).
The wall time minus the core's time of the same call is what the layers
around the core add (conversion to the core mesh, preparation, the output
polydata, and for the API options, observers and the result object); it
is printed with medians over the runs. The file is read once, through
vtkLeavenMeshReader (timed apart), as the C++ benchmarks read theirs once.
The machine's load changes every figure; the per-call difference much less.
"""

import os
import statistics
import sys
import time

from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkFiltersCore import vtkTriangleFilter
from vtkmodules.vtkIOGeometry import vtkOBJReader

import leaven
from leaven._inputs import polydata_from_arrays

TABLE1 = dict(normalize_mesh=True, scale=12, output_frame="prepared")


def timed(function):
    start = time.perf_counter()
    result = function()
    return time.perf_counter() - start, result


def raw_filter(cls, polydata, **properties):
    algorithm = cls()
    for name, value in properties.items():
        setter = getattr(algorithm, "Set" + name)
        setter(*value) if isinstance(value, tuple) else setter(value)
    algorithm.SetInputData(polydata)
    algorithm.Update()
    return algorithm.GetOutput()


def report(name, rows):
    """rows: (label, [(wall seconds, core seconds of the same call), ...])."""
    print("%-27s %9s %9s %9s" % (name, "wall s", "core s", "wall-core"))
    for label, runs in rows:
        walls, cores = [w for w, _ in runs], [c for _, c in runs]
        extra = statistics.median(w - c for w, c in runs)
        print("%-27s %9.3f %9.3f %+9.3f  (%+.1f %%)" % (label, statistics.median(walls), statistics.median(cores),
                                                       extra, 100 * extra / statistics.median(cores)))
    print()


def main(folder, runs, threads):
    path = os.path.join(folder, "dragon.obj")
    if not os.path.isfile(path):
        print("no %s: nothing to measure" % path)
        return 0
    read_seconds, polydata = timed(lambda: leaven._inputs.read_mesh(path))
    triangles_only = vtkTriangleFilter()  # what a numpy user has: the triangles
    triangles_only.SetInputData(polydata)
    triangles_only.Update()
    mesh = triangles_only.GetOutput()
    vertices = vtk_to_numpy(mesh.GetPoints().GetData()).astype("float64")
    triangles = vtk_to_numpy(mesh.GetPolys().GetConnectivityArray()).reshape(-1, 3).copy()
    conversions = [timed(lambda: polydata_from_arrays(vertices, triangles))[0] for _ in range(5)]
    print("dragon: %d vertices, %d triangles; %d runs, %d threads (0 = all)" % (
        len(vertices), len(triangles), runs, threads))
    print("read %s through vtkLeavenMeshReader: %.3f s" % (os.path.basename(path), read_seconds))
    print("numpy (vertices, triangles) -> vtkPolyData (copies, checks): median %.4f s, min %.4f s\n"
          % (statistics.median(conversions), min(conversions)))

    surface_phases = ("SecondsTrials", "SecondsFill", "SecondsVolume")
    grid_phases = ("SecondsSdf", "SecondsBins", "SecondsClassify", "SecondsEmit", "SecondsVolume")
    cases = [  # name, function, its options, filter class, its properties, the core's phases
        ("surface euclidean", leaven.sample_surface, dict(min_distance=0.02, norm="euclidean"),
         leaven.vtkSurfaceSampler, dict(MinimumDistance=0.02, DistanceNorm=0), surface_phases),
        ("surface geodesic", leaven.sample_surface, dict(min_distance=0.02, norm="geodesic"),
         leaven.vtkSurfaceSampler, dict(MinimumDistance=0.02, DistanceNorm=1), surface_phases),
        ("grid simple cubic", leaven.sample_volume_grid, dict(radius=0.02),
         leaven.vtkVolumeGridSampler, dict(Radius=0.02), grid_phases),
    ]
    for name, function, options, cls, properties, phases in cases:
        options = dict(options, threads=threads, **TABLE1)
        properties = dict(properties, NormalizeMesh=1, Scale=(12.0, 12.0, 12.0), OutputFrame=0,
                          NumberOfThreads=threads)
        def core_of(fd):
            return sum(fd.GetArray(phase).GetValue(0) for phase in phases if fd.GetArray(phase))
        raw, api, numpy_api = [], [], []
        for _ in range(runs):
            seconds, output = timed(lambda: raw_filter(cls, mesh, **properties))
            raw.append((seconds, core_of(output.GetFieldData())))
            seconds, result = timed(lambda: function(mesh, **options))
            api.append((seconds, core_of(result.polydata.GetFieldData())))
            seconds, result = timed(lambda: function((vertices, triangles), **options))
            numpy_api.append((seconds, core_of(result.polydata.GetFieldData())))
        print("%s: %d particles (medians over the runs; core: the phases the filter records)" % (name, len(result)))
        report(name, [("VTK filter from Python", raw), ("leaven API on vtkPolyData", api),
                      ("leaven API on numpy", numpy_api)])
    return 0


if __name__ == "__main__":
    here = os.path.dirname(os.path.abspath(__file__))
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "..", "shared", "meshes"),
                  int(sys.argv[2]) if len(sys.argv) > 2 else 3, int(sys.argv[3]) if len(sys.argv) > 3 else 2))

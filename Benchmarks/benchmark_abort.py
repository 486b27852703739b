"""How long a user waits for an abort: the gaps between abort checks, per filter.

Every Leaven filter reports progress through UpdateProgress() and checks
AbortExecute at the same calls (leaven::Progress::report), so an abort asked
for at any moment is answered at the next report. The worst wait is the
longest gap between two reports (or between the start and the first one, or
the last one and the end). This program runs each filter on each mesh with a
progress observer, prints that longest gap and where it lies (the progress
values around it), then aborts a second run at the report nearest the middle
of the run and prints how long the filter took to return after it (the
unwinding: freeing what it built), checking that the output is empty.

Setting: the paper's Table 1 (NormalizeMesh, Scale bunny x2, squirrel x3,
armadillo x6, dragon x12, d = r = 0.02; the open and the non-manifold scans
at x1), each filter's other defaults; the
Signed Distance Field at its defaults on the normalised mesh.

Usage:
  PYTHONPATH=build/lib/python3.11/site-packages /usr/bin/python3 Benchmarks/benchmark_abort.py \
      [--meshes DIR] [--cases bunny ...] [--filters surface ...] [--threads N]
"""

import argparse
import os
import sys
import time

import leaven

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(HERE)

CASES = [  # name, file, scale (the paper's Table 1); the open scan at x1
    ("bunny", "bunny.obj", 2.0),
    ("squirrel", "squirrel_demo_low.obj", 3.0),
    ("armadillo", "armadillo.obj", 6.0),
    ("dragon", "dragon.obj", 12.0),
    ("open-bunny", "stanford-bunny.obj", 1.0),
    ("non-manifold-dragon", "Dragon_50k.obj", 1.0),
]


def make_filter(kind, scale, threads):
    """A configured filter of `kind` and the name of its length property."""
    if kind == "sdf":
        f = leaven.vtkSignedDistanceField()
        f.SetNormalizeMesh(True)
        f.SetNumberOfThreads(threads)
        return f
    classes = {
        "surface": leaven.vtkSurfaceSampler,
        "surface-geodesic": leaven.vtkSurfaceSampler,
        "grid": leaven.vtkVolumeGridSampler,
        "bluenoise": leaven.vtkVolumeBlueNoiseSampler,
        "bluenoise-relax": leaven.vtkVolumeBlueNoiseSampler,
    }
    f = classes[kind]()
    f.SetNormalizeMesh(True)
    f.SetScale(scale, scale, scale)
    f.SetNumberOfThreads(threads)
    if kind.startswith("surface"):
        f.SetMinimumDistance(0.02)
        if kind == "surface-geodesic":
            f.SetDistanceNormToGeodesic()
    else:
        f.SetRadius(0.02)
    if kind == "bluenoise-relax":
        f.SetRelax(True)
    return f


class Recorder:
    """Times of the progress reports; optionally aborts at the first report after `abort_at` s."""

    def __init__(self, algorithm, abort_at=None):
        self.algorithm = algorithm
        self.abort_at = abort_at
        self.aborted_at = None
        self.start = time.perf_counter()
        self.reports = []  # (seconds since start, progress)

    def __call__(self, caller, event):
        now = time.perf_counter() - self.start
        self.reports.append((now, caller.GetProgress()))
        if self.abort_at is not None and self.aborted_at is None and now >= self.abort_at:
            self.aborted_at = now
            caller.SetAbortExecute(1)


def run(kind, mesh, scale, threads, abort_at=None):
    f = make_filter(kind, scale, threads)
    f.SetInputData(mesh)
    recorder = Recorder(f, abort_at)
    f.AddObserver("ProgressEvent", recorder)
    f.GetExecutive().SetReportErrors(0) if hasattr(f.GetExecutive(), "SetReportErrors") else None
    recorder.start = time.perf_counter()
    f.Update()
    total = time.perf_counter() - recorder.start
    output = f.GetOutputDataObject(0)
    count = output.GetNumberOfPoints()
    return total, recorder, count


def longest_gap(reports, total):
    """(gap seconds, progress before, progress after) over start, the reports and the end."""
    marks = [(0.0, 0.0)] + reports + [(total, 1.0)]
    best = (0.0, 0.0, 0.0)
    for (t0, p0), (t1, p1) in zip(marks, marks[1:]):
        if t1 - t0 > best[0]:
            best = (t1 - t0, p0, p1)
    return best


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--meshes", default=os.path.join(os.path.dirname(SOURCE), "shared", "meshes"))
    parser.add_argument("--cases", nargs="+", default=[c[0] for c in CASES], choices=[c[0] for c in CASES])
    kinds = ["surface", "surface-geodesic", "grid", "bluenoise", "bluenoise-relax", "sdf"]
    parser.add_argument("--filters", nargs="+", default=kinds, choices=kinds)
    parser.add_argument("--threads", type=int, default=2)
    arguments = parser.parse_args()

    cases = [c for c in CASES if c[0] in arguments.cases and os.path.isfile(os.path.join(arguments.meshes, c[1]))]
    if not cases:
        print("benchmark_abort: no meshes in %s; nothing to measure (pass --meshes)" % arguments.meshes)
        return 0
    print("Abort latency, %d threads: the longest gap between progress reports (abort checks), "
          "and the return after an abort at mid-run\n" % arguments.threads)
    print("| filter | mesh | run s | reports | longest gap s | between progress | abort at s | returned after s | output |")
    print("|---|---|---|---|---|---|---|---|---|")
    worst = (0.0, "")
    for kind in arguments.filters:
        for name, filename, scale in cases:
            reader = leaven.vtkLeavenMeshReader()
            reader.SetFileName(os.path.join(arguments.meshes, filename))
            reader.Update()
            mesh = reader.GetOutput()
            total, recorder, _ = run(kind, mesh, scale, arguments.threads)
            gap, before, after = longest_gap(recorder.reports, total)
            aborted_total, aborted, count = run(kind, mesh, scale, arguments.threads, abort_at=total / 2)
            returned = aborted_total - aborted.aborted_at if aborted.aborted_at is not None else float("nan")
            print("| %s | %s x%g | %.3f | %d | %.3f | %.2f - %.2f | %.3f | %.3f | %s |" % (
                kind, name, scale, total, len(recorder.reports), gap, before, after,
                aborted.aborted_at if aborted.aborted_at is not None else float("nan"), returned,
                "empty" if count == 0 else "%d points (not aborted?)" % count))
            sys.stdout.flush()
            latency = gap + (returned if returned == returned else 0.0)
            if latency > worst[0]:
                worst = (latency, "%s on %s" % (kind, name))
    print("\nworst wait for an abort (longest gap + return): %.3f s (%s)" % worst)
    return 0


if __name__ == "__main__":
    sys.exit(main())

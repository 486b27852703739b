"""pvpython: sample real meshes read by ParaView's own reader through the plugin.

For each mesh (the closed bunny, and a squirrel far from the origin): every
sample lies on the input triangle its TriangleId names (within 1e-9 of the
bounding-box size, in input units), and no two samples are closer than Radius.

Usage: pvpython TestSampleSharedMeshes.py <Leaven.so> <meshes folder>
Exits with 125 (skipped) when the meshes folder is absent.
"""

import math
import os
import sys

import numpy as np
from paraview import servermanager
from paraview.simple import LoadPlugin, OpenDataFile
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import reference

SKIP = 125
plugin, folder = sys.argv[1], sys.argv[2]
meshes = [os.path.join(folder, name) for name in ("bunny.obj", "squirrel_demo_low.obj")]
meshes = [m for m in meshes if os.path.isfile(m)]
if not meshes:
    print("skipped: no shared meshes in %s" % folder)
    sys.exit(SKIP)

LoadPlugin(plugin, remote=False, ns=globals())
from LeavenTestChecks import check, exit_on_failures  # noqa: E402


def min_pairwise_distance(points):
    best = math.inf
    for i in range(len(points) - 1):
        best = min(best, float(np.sum((points[i + 1:] - points[i]) ** 2, axis=1).min()))
    return math.sqrt(best)


for path in meshes:
    name = os.path.basename(path)
    reader = OpenDataFile(path)
    mesh = servermanager.Fetch(reader)
    sampler = SurfaceSampler(Input=reader, NormalizeMesh=1, MinimumDistance=0.03, OutputFrame="Input Units")  # noqa: F821
    out = servermanager.Fetch(sampler)
    n = out.GetNumberOfPoints()
    check(n > 200, "%s: expected more than 200 samples, got %d" % (name, n))

    b = mesh.GetBounds()
    diagonal = math.sqrt((b[1] - b[0]) ** 2 + (b[3] - b[2]) ** 2 + (b[5] - b[4]) ** 2)
    ids = vtk_to_numpy(out.GetPointData().GetArray("TriangleId"))
    points = vtk_to_numpy(out.GetPoints().GetData())
    worst = 0.0
    closest, pcoords, weights = [0.0] * 3, [0.0] * 3, [0.0] * 8
    sub_id, dist2 = reference(0), reference(0.0)
    for i in range(n):
        cell = mesh.GetCell(int(ids[i]))
        if cell.GetNumberOfPoints() != 3:
            check(False, "%s: cell %d is not a triangle" % (name, ids[i]))
            continue
        cell.EvaluatePosition(points[i].tolist(), closest, sub_id, pcoords, dist2, weights)
        worst = max(worst, math.sqrt(float(dist2)) / diagonal)
    check(worst <= 1e-9, "%s: a sample lies %g (relative) off its triangle" % (name, worst))

    radius = out.GetPointData().GetArray("Radius").GetValue(0)
    dmin = min_pairwise_distance(points)
    check(dmin >= radius * (1 - 1e-6), "%s: min distance %g < Radius %g" % (name, dmin, radius))
    print("%s: %d samples, min distance %g, Radius %g, worst offset %g" % (name, n, dmin, radius, worst))

exit_on_failures()

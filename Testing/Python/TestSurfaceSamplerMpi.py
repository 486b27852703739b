"""pvbatch on 2 MPI processes: the Surface Sampler samples the whole mesh once.

Sphere() is a parallel source (each process makes a piece of it). The sampler
must still give the same samples as a serial run, with the spacing holding
across the pieces, instead of sampling each piece on its own.

Usage: mpiexec -np 2 pvbatch TestSurfaceSamplerMpi.py <Leaven.so>
"""

import math
import sys

import numpy as np
from paraview import servermanager
from paraview.simple import LoadPlugin, Sphere
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkFiltersSources import vtkSphereSource

import leaven

from LeavenTestChecks import check, exit_on_failures  # noqa: E402


LoadPlugin(sys.argv[1], remote=False, ns=globals())
ranks = servermanager.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
check(ranks == 2, "expected 2 MPI processes, got %d" % ranks)

d = 0.05
sampler = SurfaceSampler(Input=Sphere(ThetaResolution=48, PhiResolution=24), MinimumDistance=d)  # noqa: F821
parallel = vtk_to_numpy(servermanager.Fetch(sampler).GetPoints().GetData())

sphere = vtkSphereSource()
sphere.SetThetaResolution(48)
sphere.SetPhiResolution(24)
serial_filter = leaven.vtkSurfaceSampler()
serial_filter.SetInputConnection(sphere.GetOutputPort())
serial_filter.SetMinimumDistance(d)
serial_filter.Update()
serial = vtk_to_numpy(serial_filter.GetOutput().GetPoints().GetData())

check(len(parallel) == len(serial), "%d samples on 2 processes, %d serially" % (len(parallel), len(serial)))
if len(parallel) == len(serial):
    check(np.array_equal(parallel, serial), "the samples must equal the serial ones")
best = min(float(np.sum((parallel[i + 1:] - parallel[i]) ** 2, axis=1).min()) for i in range(len(parallel) - 1))
check(math.sqrt(best) >= d * (1 - 1e-12), "min distance %g < %g across pieces" % (math.sqrt(best), d))

exit_on_failures()
print("MPI test passed: %d samples on %d processes" % (len(parallel), ranks))

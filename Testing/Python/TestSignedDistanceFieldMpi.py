"""pvbatch on 2 MPI processes: Signed Distance Field samples one block of the image per process.

Sphere() is a parallel source (each process makes a piece of it). The filter
asks for the whole mesh, every process builds the field and samples its own
block of the image, and the blocks together equal a serial run's image.

Usage: mpiexec -np N pvbatch TestSignedDistanceFieldMpi.py <Leaven.so>  (N >= 2)
"""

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
check(ranks >= 2, "expected 2 or more MPI processes, got %d" % ranks)

field = SignedDistanceField(Input=Sphere(ThetaResolution=48, PhiResolution=24), Resolution=24)  # noqa: F821
field.UpdatePipeline()
info = field.GetDataInformation()
check(tuple(info.GetExtent()) == (0, 24, 0, 24, 0, 24), "extent %s" % (info.GetExtent(),))

sphere = vtkSphereSource()
sphere.SetThetaResolution(48)
sphere.SetPhiResolution(24)
serial_filter = leaven.vtkSignedDistanceField()
serial_filter.SetInputConnection(sphere.GetOutputPort())
serial_filter.SetResolution(24)
serial_filter.Update()
serial = serial_filter.GetOutput()
serial_values = vtk_to_numpy(serial.GetPointData().GetArray("SignedDistance")).reshape(25, 25, 25)

# Each process samples its own block of the image; together they cover it,
# and every value equals the serial one at the same index.
covered = np.zeros((25, 25, 25), dtype=bool)
for rank in range(ranks):
    piece = servermanager.Fetch(field, rank)
    e = piece.GetExtent()
    check(e[1] - e[0] < 24 or e[3] - e[2] < 24 or e[5] - e[4] < 24,
          "process %d sampled the whole image %s instead of its block" % (rank, e))
    check(np.allclose(piece.GetOrigin(), serial.GetOrigin(), rtol=0, atol=1e-12), "same origin on %d" % rank)
    values = vtk_to_numpy(piece.GetPointData().GetArray("SignedDistance"))
    values = values.reshape(e[5] - e[4] + 1, e[3] - e[2] + 1, e[1] - e[0] + 1)
    expected = serial_values[e[4]:e[5] + 1, e[2]:e[3] + 1, e[0]:e[1] + 1]
    check(values.shape == expected.shape and np.array_equal(values, expected),
          "process %d: the values of block %s must equal the serial ones" % (rank, e))
    covered[e[4]:e[5] + 1, e[2]:e[3] + 1, e[0]:e[1] + 1] = True
check(covered.all(), "the blocks must cover the whole image")
a = serial_values
exit_on_failures()
print("MPI test passed: %d points on %d processes" % (a.size, ranks))

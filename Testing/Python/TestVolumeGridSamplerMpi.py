"""pvbatch on N MPI processes: the Volume Grid Sampler samples one slab per process.

Sphere() is a parallel source (each process makes a piece of it); the filter
asks for the whole mesh, and each process samples its slab of lattice planes
along z. Fetched rank by rank and concatenated in rank order, the slabs must
equal a serial run bit for bit: positions and every point array, in the same
order. The union is then measured with the Sampling Quality filter (minimum
spacing 2r, every particle inside with its clearance, no gap).

Usage: mpiexec -np N pvbatch TestVolumeGridSamplerMpi.py <Leaven.so>  (N >= 2)
"""

import sys

import numpy as np
from paraview import servermanager
from paraview.simple import LoadPlugin, Sphere
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkPolyData
from vtkmodules.vtkFiltersSources import vtkSphereSource

import leaven

from LeavenTestChecks import check, exit_on_failures  # noqa: E402


RADIUS = 0.012
ARRAYS = ("Radius", "Spacing", "Volume", "SignedDistance")

LoadPlugin(sys.argv[1], remote=False, ns=globals())
ranks = servermanager.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
check(ranks >= 2, "expected 2 or more MPI processes, got %d" % ranks)

for lattice in ("Simple Cubic", "Face Centered Cubic"):
    sampler = VolumeGridSampler(Input=Sphere(ThetaResolution=48, PhiResolution=24),  # noqa: F821
                                Radius=RADIUS, Lattice=lattice, ComputeSignedDistance=1)
    sampler.UpdatePipeline()

    sphere = vtkSphereSource()
    sphere.SetThetaResolution(48)
    sphere.SetPhiResolution(24)
    serial_filter = leaven.vtkVolumeGridSampler()
    serial_filter.SetInputConnection(sphere.GetOutputPort())
    serial_filter.SetRadius(RADIUS)
    serial_filter.SetLattice(0 if lattice == "Simple Cubic" else 2)
    serial_filter.SetComputeSignedDistance(True)
    serial_filter.Update()
    serial = serial_filter.GetOutput()
    total = serial.GetNumberOfPoints()
    check(total > 10000, "%s: the serial run has %d particles" % (lattice, total))

    points, arrays, planes = [], {name: [] for name in ARRAYS}, 0
    for rank in range(ranks):
        piece = servermanager.Fetch(sampler, rank)
        n = piece.GetNumberOfPoints()
        fd = piece.GetFieldData()
        check(fd.GetArray("NumberOfPieces").GetValue(0) == ranks and fd.GetArray("Piece").GetValue(0) == rank,
              "%s: process %d says it is piece %d of %d" % (lattice, rank, fd.GetArray("Piece").GetValue(0),
                                                             fd.GetArray("NumberOfPieces").GetValue(0)))
        check(0 < n < total, "%s: process %d sampled %d of %d particles (its slab only)" % (lattice, rank, n, total))
        check(fd.GetArray("SlabFirstPlane").GetValue(0) == serial.GetFieldData().GetArray("SlabFirstPlane").GetValue(0)
              + planes, "%s: the slab of process %d follows the one before" % (lattice, rank))
        planes += fd.GetArray("SlabPlanes").GetValue(0)
        points.append(vtk_to_numpy(piece.GetPoints().GetData()))
        for name in ARRAYS:
            arrays[name].append(vtk_to_numpy(piece.GetPointData().GetArray(name)))
    check(planes == serial.GetFieldData().GetArray("SlabPlanes").GetValue(0),
          "%s: the slabs cover the lattice's planes" % lattice)
    union = np.concatenate(points)
    check(np.array_equal(union, vtk_to_numpy(serial.GetPoints().GetData())),
          "%s: the slabs in rank order must equal the serial positions" % lattice)
    for name in ARRAYS:
        check(np.array_equal(np.concatenate(arrays[name]), vtk_to_numpy(serial.GetPointData().GetArray(name))),
              "%s: the slabs' %s must equal the serial one" % (lattice, name))

    # The union as one particle set, measured against the mesh.
    merged = vtkPolyData()
    merged_points = vtkPoints()
    merged_points.SetData(numpy_to_vtk(union, deep=True))
    merged.SetPoints(merged_points)
    quality = leaven.vtkSamplingQuality()
    quality.SetInputData(merged)
    quality.SetMeshConnection(sphere.GetOutputPort())
    quality.SetSpacing(2 * RADIUS)
    quality.Update()
    q = quality.GetOutput().GetFieldData()
    value = lambda name: q.GetArray(name).GetValue(0)  # noqa: E731
    check(value("MinimumSpacingRatio") >= 1.0 - 1e-9, "%s: union spacing ratio %g" % (lattice, value("MinimumSpacingRatio")))
    check(value("FractionInDomain") == 1.0, "%s: union fraction in the domain %g" % (lattice, value("FractionInDomain")))
    print("%s: %d particles in %d slabs; spacing ratio %.6f, in domain %g, largest gap ratio %.3f" % (
        lattice, total, ranks, value("MinimumSpacingRatio"), value("FractionInDomain"), value("LargestGapRatio")))

exit_on_failures()
print("MPI test passed on %d processes" % ranks)

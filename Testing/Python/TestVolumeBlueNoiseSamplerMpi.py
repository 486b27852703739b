"""pvbatch on N MPI processes: the Volume Blue Noise Sampler samples one slab per process.

Sphere() is a parallel source (each process makes a piece of it); the filter
asks for the whole mesh, and each process samples its slab of Poisson-grid
brick layers along z, exchanging the particles near the other slabs after
each phase of the trials and of the fill. Fetched rank by rank and
concatenated in rank order, the slabs must equal a serial run bit for bit:
positions and every point array (Volume and Mass included), in the same
order; inverted too, and with Relax (where each process samples everything
and keeps its slab). The union is then measured with the Sampling Quality
filter (minimum spacing 2r, every particle in the domain, no gap, no
duplicate).

Usage: mpiexec -np N pvbatch TestVolumeBlueNoiseSamplerMpi.py <Leaven.so>  (N >= 2)
"""

import hashlib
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


RADIUS = 0.015

LoadPlugin(sys.argv[1], remote=False, ns=globals())
ranks = servermanager.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
check(ranks >= 2, "expected 2 or more MPI processes, got %d" % ranks)

for name, invert, relax in (("inside", 0, 0), ("inverted", 1, 0), ("relaxed", 0, 1)):
    sampler = VolumeBlueNoiseSampler(Input=Sphere(ThetaResolution=48, PhiResolution=24),  # noqa: F821
                                     Radius=RADIUS, Invert=invert, Relax=relax, RelaxIterations=3,
                                     RestDensity=1000.0, Seed=2)
    sampler.UpdatePipeline()

    sphere = vtkSphereSource()
    sphere.SetThetaResolution(48)
    sphere.SetPhiResolution(24)
    serial_filter = leaven.vtkVolumeBlueNoiseSampler()
    serial_filter.SetInputConnection(sphere.GetOutputPort())
    serial_filter.SetRadius(RADIUS)
    serial_filter.SetInvert(invert)
    serial_filter.SetRelax(relax)
    serial_filter.SetRelaxIterations(3)
    serial_filter.SetRestDensity(1000.0)
    serial_filter.SetSeed(2)
    serial_filter.Update()
    serial = serial_filter.GetOutput()
    total = serial.GetNumberOfPoints()
    check(total > 2000, "%s: the serial run has %d particles" % (name, total))
    names = [serial.GetPointData().GetArrayName(i) for i in range(serial.GetPointData().GetNumberOfArrays())]
    check("Volume" in names and "Mass" in names, "%s: arrays %s" % (name, names))

    points, arrays, layers, bytes_sent = [], {n: [] for n in names}, 0, 0
    for rank in range(ranks):
        piece = servermanager.Fetch(sampler, rank)
        n = piece.GetNumberOfPoints()
        fd = piece.GetFieldData()
        field = lambda key: fd.GetArray(key).GetValue(0)  # noqa: E731
        check(field("NumberOfPieces") == ranks and field("Piece") == rank and field("Distributed") == (0 if relax else 1),
              "%s: process %d says it is piece %d of %d (distributed %d)" % (
                  name, rank, field("Piece"), field("NumberOfPieces"), field("Distributed")))
        check(0 < n < total, "%s: process %d sampled %d of %d particles (its slab only)" % (name, rank, n, total))
        check(field("SlabFirstLayer") == layers, "%s: the slab of process %d follows the one before" % (name, rank))
        layers += field("SlabLayers")
        bytes_sent += field("ExchangeBytes")
        points.append(vtk_to_numpy(piece.GetPoints().GetData()))
        for n_ in names:
            array = piece.GetPointData().GetArray(n_)
            check(array is not None, "%s: process %d has no %s array" % (name, rank, n_))
            if array is not None:
                arrays[n_].append(vtk_to_numpy(array))
    union = np.concatenate(points)
    reference = vtk_to_numpy(serial.GetPoints().GetData())
    check(union.shape == reference.shape and np.array_equal(union, reference),
          "%s: the slabs in rank order must equal the serial positions" % name)
    for n_ in names:
        if len(arrays[n_]) == ranks:
            mine, theirs = np.concatenate(arrays[n_]), vtk_to_numpy(serial.GetPointData().GetArray(n_))
            check(mine.shape == theirs.shape and np.array_equal(mine, theirs),
                  "%s: the slabs' %s must equal the serial one" % (name, n_))
    check(len(np.unique(union, axis=0)) == len(union), "%s: duplicate particles in the union" % name)
    digest = hashlib.sha256(union.tobytes()).hexdigest()[:16]

    merged = vtkPolyData()
    merged_points = vtkPoints()
    merged_points.SetData(numpy_to_vtk(union, deep=True))
    merged.SetPoints(merged_points)
    quality = leaven.vtkSamplingQuality()
    quality.SetInputData(merged)
    quality.SetMeshConnection(sphere.GetOutputPort())
    quality.SetSpacing(2 * RADIUS)
    if invert:
        quality.SetParticleSet(3)  # InvertedVolume
    quality.Update()
    q = quality.GetOutput().GetFieldData()
    value = lambda key: q.GetArray(key).GetValue(0)  # noqa: E731
    check(value("MinimumSpacingRatio") >= 1.0 - 1e-9, "%s: union spacing ratio %g" % (name, value("MinimumSpacingRatio")))
    check(value("FractionInDomain") == 1.0, "%s: union fraction in the domain %g" % (name, value("FractionInDomain")))
    check(value("LargestGapRatio") <= 1.0 + 1.0 / 16, "%s: union largest gap ratio %g" % (name, value("LargestGapRatio")))
    print("%s: %d particles in %d slabs (sha256 %s); spacing ratio %.6f, in domain %g, largest gap ratio %.3f; "
          "%d bytes sent in all" % (name, total, ranks, digest, value("MinimumSpacingRatio"),
                                    value("FractionInDomain"), value("LargestGapRatio"), bytes_sent))

exit_on_failures()
print("MPI test passed on %d processes" % ranks)

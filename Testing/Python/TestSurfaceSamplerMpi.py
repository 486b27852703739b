"""pvbatch on N MPI processes: the Surface Sampler samples one slab per process.

Sphere() is a parallel source (each process makes a piece of it); the filter
asks for the whole mesh, and each process samples its slab of Poisson-grid
brick layers along z, exchanging the samples near the other slabs after each
phase. Fetched rank by rank and concatenated in rank order, the slabs must
equal a serial run bit for bit: positions and every point array, in the same
order, for the Euclidean and the geodesic norm, on a fine sphere and on a cube
of 12 triangles (each spans every slab). The union is then measured with the
Sampling Quality filter: no pair closer than d (in the norm sampled with:
the geodesic one is computed here from the Normals), no gap wider than d, no
duplicate.

Usage: mpiexec -np N pvbatch TestSurfaceSamplerMpi.py <Leaven.so>  (N >= 2)
"""

import hashlib
import sys

import numpy as np
from paraview import servermanager
from paraview.simple import Box, LoadPlugin, Sphere
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkPolyData
from vtkmodules.vtkFiltersSources import vtkCubeSource, vtkSphereSource

import leaven

from LeavenTestChecks import check, exit_on_failures  # noqa: E402


LoadPlugin(sys.argv[1], remote=False, ns=globals())
ranks = servermanager.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
check(ranks >= 2, "expected 2 or more MPI processes, got %d" % ranks)


def close_pairs(p, d):
    """The pairs (i, j) of points closer than d: a sweep along x."""
    order = np.argsort(p[:, 0], kind="stable")
    q = p[order]
    pairs = [np.zeros((0, 2), dtype=np.int64)]
    for k in range(1, len(q)):
        if (q[k:, 0] - q[:-k, 0]).min() >= d:
            break
        close = np.nonzero(np.sum((q[k:] - q[:-k]) ** 2, axis=1) < d * d)[0]
        pairs.append(np.stack([order[close], order[close + k]], axis=1))
    return np.concatenate(pairs)


def geodesic(p, n_p, q, n_q):
    """Bowers et al.'s approximation, as the core computes it (SurfaceSampler.cxx)."""
    v = q - p
    length = np.linalg.norm(v, axis=1)
    c1 = np.clip(np.sum(n_p * v, axis=1) / length, -1, 1)
    c2 = np.clip(np.sum(n_q * v, axis=1) / length, -1, 1)
    same = np.abs(c1 - c2) < 1e-6
    s = np.sqrt(np.maximum(0.0, 1.0 - c1 * c1))
    with np.errstate(divide="ignore", invalid="ignore"):
        result = np.where(same, np.where(s > 0, length / s, np.inf),
                          length * (np.arcsin(c1) - np.arcsin(c2)) / (c1 - c2))
    return result


def sphere_pair():
    source = vtkSphereSource()
    source.SetThetaResolution(48)
    source.SetPhiResolution(24)
    return Sphere(ThetaResolution=48, PhiResolution=24), source, 0.012


def cube_pair():
    return Box(), vtkCubeSource(), 0.02


for name, make in (("sphere", sphere_pair), ("cube", cube_pair)):
    for norm in ("Euclidean", "Geodesic"):
        what = "%s, %s" % (name, norm)
        proxy_source, source, d = make()
        sampler = SurfaceSampler(Input=proxy_source, MinimumDistance=d, DistanceNorm=norm, Seed=3)  # noqa: F821
        sampler.UpdatePipeline()

        serial_filter = leaven.vtkSurfaceSampler()
        serial_filter.SetInputConnection(source.GetOutputPort())
        serial_filter.SetMinimumDistance(d)
        serial_filter.SetDistanceNorm(0 if norm == "Euclidean" else 1)
        serial_filter.SetSeed(3)
        serial_filter.Update()
        serial = serial_filter.GetOutput()
        total = serial.GetNumberOfPoints()
        check(total > 5000, "%s: the serial run has %d samples" % (what, total))
        names = [serial.GetPointData().GetArrayName(i) for i in range(serial.GetPointData().GetNumberOfArrays())]
        check("Volume" in names and "Normals" in names and "TriangleId" in names, "%s: arrays %s" % (what, names))

        points, arrays, layers = [], {n: [] for n in names}, 0
        steps = bytes_sent = 0
        for rank in range(ranks):
            piece = servermanager.Fetch(sampler, rank)
            n = piece.GetNumberOfPoints()
            fd = piece.GetFieldData()
            field = lambda key: fd.GetArray(key).GetValue(0)  # noqa: E731
            check(field("NumberOfPieces") == ranks and field("Piece") == rank and field("Distributed") == 1,
                  "%s: process %d says it is piece %d of %d (distributed %d)" % (
                      what, rank, field("Piece"), field("NumberOfPieces"), field("Distributed")))
            check(0 < n < total, "%s: process %d sampled %d of %d samples (its slab only)" % (what, rank, n, total))
            check(field("SlabFirstLayer") == layers, "%s: the slab of process %d follows the one before" % (what, rank))
            check(field("Samples") == n, "%s: process %d records %d samples" % (what, rank, field("Samples")))
            layers += field("SlabLayers")
            steps = max(steps, field("ExchangeSteps"))
            bytes_sent += field("ExchangeBytes")
            points.append(vtk_to_numpy(piece.GetPoints().GetData()))
            for n_ in names:
                array = piece.GetPointData().GetArray(n_)
                check(array is not None, "%s: process %d has no %s array" % (what, rank, n_))
                if array is not None:
                    arrays[n_].append(vtk_to_numpy(array))
        check(layers == serial.GetFieldData().GetArray("SlabLayers").GetValue(0),
              "%s: the slabs cover the grid's %d brick layers (%d)" % (
                  what, serial.GetFieldData().GetArray("SlabLayers").GetValue(0), layers))
        union = np.concatenate(points)
        check(union.shape == vtk_to_numpy(serial.GetPoints().GetData()).shape and
              np.array_equal(union, vtk_to_numpy(serial.GetPoints().GetData())),
              "%s: the slabs in rank order must equal the serial positions" % what)
        for n_ in names:
            if len(arrays[n_]) == ranks:
                mine, theirs = np.concatenate(arrays[n_]), vtk_to_numpy(serial.GetPointData().GetArray(n_))
                check(mine.shape == theirs.shape and np.array_equal(mine, theirs),
                      "%s: the slabs' %s must equal the serial one" % (what, n_))
        check(len(np.unique(union, axis=0)) == len(union), "%s: duplicate samples in the union" % what)
        digest = hashlib.sha256(union.tobytes()).hexdigest()[:16]
        if name == "sphere" and norm == "Euclidean":
            # N processes x 1 thread: the same samples as N x all threads.
            sampler.NumberOfThreads = 1
            sampler.UpdatePipeline()
            one_thread = np.concatenate([vtk_to_numpy(servermanager.Fetch(sampler, r).GetPoints().GetData())
                                         for r in range(ranks)])
            check(hashlib.sha256(one_thread.tobytes()).hexdigest()[:16] == digest,
                  "%s: one thread per process gives other samples" % what)

        # The union as one particle set, measured against the mesh.
        merged = vtkPolyData()
        merged_points = vtkPoints()
        merged_points.SetData(numpy_to_vtk(union, deep=True))
        merged.SetPoints(merged_points)
        quality = leaven.vtkSamplingQuality()
        quality.SetInputData(merged)
        quality.SetMeshConnection(source.GetOutputPort())
        quality.SetSpacing(d)
        quality.Update()
        q = quality.GetOutput().GetFieldData()
        value = lambda key: q.GetArray(key).GetValue(0)  # noqa: E731
        if norm == "Euclidean":
            spacing = value("MinimumSpacingRatio")
        else:
            # The geodesic spacing holds; pairs may be closer than d in space.
            # (The normals are written as floats: a relative 1e-6 of slack.)
            pairs = close_pairs(union.astype(np.float64), d)
            normals = np.concatenate(arrays["Normals"]).astype(np.float64)
            spacing = (geodesic(union[pairs[:, 0]], normals[pairs[:, 0]], union[pairs[:, 1]], normals[pairs[:, 1]])
                       .min() / d if len(pairs) else np.inf)
        check(spacing >= 1.0 - (1e-12 if norm == "Euclidean" else 1e-6), "%s: union spacing ratio %g" % (what, spacing))
        check(value("LargestGapRatio") <= 1.0 + 1.0 / 64, "%s: union largest gap ratio %g" % (
            what, value("LargestGapRatio")))
        print("%s: %d samples in %d slabs (sha256 %s); %s spacing ratio %.6f, largest gap ratio %.3f; "
              "%d exchange steps, %d bytes sent in all" % (what, total, ranks, digest, norm.lower(), spacing,
                                                           value("LargestGapRatio"), steps, bytes_sent))

exit_on_failures()
print("MPI test passed on %d processes" % ranks)

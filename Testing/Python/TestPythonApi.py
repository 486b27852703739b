"""The leaven functions (sample_surface, sample_volume_grid, sample_volume_blue_noise,
signed_distance): inputs as numpy arrays, VTK objects and files; every function's
output, arrays and field data; options, errors and warnings; determinism; save().

Runs under Debian's /usr/bin/python3 and under pvpython (PYTHONPATH: the build's
site-packages). Shapes are generated, so it needs no mesh files.
"""

import contextlib
import inspect
import math
import os
import pathlib
import sys
import tempfile
import unittest
import warnings

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonDataModel import vtkMultiBlockDataSet
from vtkmodules.vtkFiltersCore import vtkAppendFilter
from vtkmodules.vtkFiltersSources import vtkSphereSource
from vtkmodules.vtkIOGeometry import vtkOBJWriter, vtkSTLWriter
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader, vtkXMLPolyDataWriter

import leaven

R = 0.5  # vtkSphereSource's radius


def sphere(radius=R, theta=32, phi=16):
    source = vtkSphereSource()
    source.SetRadius(radius)
    source.SetThetaResolution(theta)
    source.SetPhiResolution(phi)
    source.Update()
    return source


def arrays_of(polydata):
    vertices = vtk_to_numpy(polydata.GetPoints().GetData()).copy()
    triangles = vtk_to_numpy(polydata.GetPolys().GetConnectivityArray()).reshape(-1, 3).copy()
    return vertices, triangles


def min_pair_distance(points, block=512):
    """Smallest distance between two distinct points, O(n^2) in blocks of rows."""
    best = math.inf
    for start in range(0, len(points), block):
        rows = points[start:start + block]
        d2 = ((rows[:, None, :] - points[None, :, :]) ** 2).sum(axis=2)
        d2[np.arange(len(rows)), np.arange(start, start + len(rows))] = np.inf
        best = min(best, float(d2.min()))
    return math.sqrt(best)


@contextlib.contextmanager
def terminal_output():
    """Collects what is written to file descriptors 1 and 2 (VTK writes there, not to sys.stderr)."""
    collected = []
    sys.stdout.flush()
    sys.stderr.flush()
    saved = os.dup(1), os.dup(2)
    with tempfile.TemporaryFile() as sink:
        os.dup2(sink.fileno(), 1)
        os.dup2(sink.fileno(), 2)
        try:
            yield collected
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            os.close(saved[0])
            os.close(saved[1])
            sink.seek(0)
            collected.append(sink.read().decode(errors="replace"))


def snake(name):
    return "".join("_" + c.lower() if c.isupper() else c for c in name).lstrip("_")


# Explicit frame and units, so that the checks hold whatever the filters' defaults are.
INPUT_UNITS = dict(normalize_mesh=False, output_frame="input_units")


class Inputs(unittest.TestCase):
    """The same mesh given as numpy arrays, a vtkPolyData, an algorithm or a file gives the same samples."""

    @classmethod
    def setUpClass(cls):
        cls.source = sphere()
        cls.polydata = cls.source.GetOutput()
        cls.vertices, cls.triangles = arrays_of(cls.polydata)
        cls.reference = leaven.sample_surface(cls.polydata, min_distance=0.05, **INPUT_UNITS)

    def assertSameSamples(self, result):
        np.testing.assert_array_equal(result.positions, self.reference.positions)
        np.testing.assert_array_equal(result["TriangleId"], self.reference["TriangleId"])

    def test_numpy_pair(self):
        self.assertGreater(len(self.reference), 100)
        self.assertSameSamples(leaven.sample_surface((self.vertices, self.triangles), min_distance=0.05,
                                                     **INPUT_UNITS))
        self.assertSameSamples(leaven.sample_surface([self.vertices.tolist(), self.triangles.tolist()],
                                                     min_distance=0.05, **INPUT_UNITS))

    def test_numpy_dtypes_and_layouts(self):
        # The sphere's points are float32: the same numbers in float64, Fortran order or int32 indices.
        for vertices, triangles in ((self.vertices.astype(np.float64), self.triangles.astype(np.int32)),
                                    (np.asfortranarray(self.vertices), self.triangles.astype(np.uint16)),
                                    (self.vertices[::-1][::-1], self.triangles[:, :])):
            self.assertSameSamples(leaven.sample_surface((vertices, triangles), min_distance=0.05, **INPUT_UNITS))

    def test_numpy_input_is_copied(self):
        vertices, triangles = self.vertices.copy(), self.triangles.copy()
        result = leaven.sample_surface((vertices, triangles), min_distance=0.05, **INPUT_UNITS)
        vertices[:] = np.nan  # the result does not share the caller's memory
        self.assertTrue(np.isfinite(result.positions).all())
        np.testing.assert_array_equal(triangles, self.triangles)

    def test_numpy_errors(self):
        v, t = self.vertices, self.triangles
        cases = [((v[:, :2], t), "shape (n, 3)"), ((v.astype(complex), t), "real numbers"),
                 ((v, t[:, :2]), "shape (m, 3)"), ((v, t.astype(float)), "integer"),
                 ((v, np.vstack([t, [[0, 1, len(v)]]])), "vertex index %d, outside [0, %d)" % (len(v), len(v))),
                 ((v, np.vstack([t, [[0, -1, 2]]])), "triangle %d uses vertex index -1" % len(t))]
        for mesh, message in cases:
            with self.assertRaises(ValueError) as raised:
                leaven.sample_surface(mesh)
            self.assertIn(message, str(raised.exception))
        with self.assertRaises(TypeError) as raised:
            leaven.sample_surface(v)
        self.assertIn("a pair (vertices, triangles)", str(raised.exception))
        with self.assertRaises(TypeError):
            leaven.sample_surface(vtkMultiBlockDataSet())

    def test_algorithm_and_port(self):
        self.assertSameSamples(leaven.sample_surface(self.source, min_distance=0.05, **INPUT_UNITS))
        self.assertSameSamples(leaven.sample_surface(self.source.GetOutputPort(), min_distance=0.05, **INPUT_UNITS))

    def test_other_dataset(self):
        append = vtkAppendFilter()  # an unstructured grid: the filter uses its surface
        append.AddInputData(self.polydata)
        append.Update()
        result = leaven.sample_surface(append.GetOutput(), min_distance=0.05, **INPUT_UNITS)
        self.assertEqual(result.statistics["InputSurfaceExtracted"], 1)
        self.assertAlmostEqual(len(result), len(self.reference), delta=0.05 * len(self.reference))

    def test_files(self):
        with tempfile.TemporaryDirectory() as folder:
            for writer, name in ((vtkXMLPolyDataWriter(), "sphere.vtp"), (vtkOBJWriter(), "sphere.obj"),
                                 (vtkSTLWriter(), "sphere.stl")):
                path = os.path.join(folder, name)
                writer.SetFileName(path)
                writer.SetInputData(self.polydata)
                self.assertEqual(writer.Write(), 1)
                for given in (path, pathlib.Path(path)):
                    result = leaven.sample_surface(given, min_distance=0.05, **INPUT_UNITS)
                    if name.endswith(".vtp"):  # exact: the same points and cells
                        self.assertSameSamples(result)
                    else:  # text or float32 coordinates: nearly the same mesh
                        self.assertAlmostEqual(len(result), len(self.reference), delta=0.05 * len(self.reference))
                        self.assertGreaterEqual(min_pair_distance(result.positions), 0.05 * (1 - 1e-9))

    def test_off_file(self):
        with tempfile.TemporaryDirectory() as folder:
            path = os.path.join(folder, "sphere.off")
            with open(path, "w") as off:
                off.write("OFF\n%d %d 0\n" % (len(self.vertices), len(self.triangles)))
                np.savetxt(off, self.vertices, fmt="%.17g")
                np.savetxt(off, np.column_stack([np.full(len(self.triangles), 3), self.triangles]), fmt="%d")
            self.assertSameSamples(leaven.sample_surface(path, min_distance=0.05, **INPUT_UNITS))

    def test_file_errors(self):
        with tempfile.TemporaryDirectory() as folder:
            with self.assertRaises(FileNotFoundError):
                leaven.sample_surface(os.path.join(folder, "missing.obj"))
            odd = os.path.join(folder, "mesh.xyz")
            pathlib.Path(odd).write_text("0 0 0\n")
            with self.assertRaises(ValueError) as raised:
                leaven.sample_surface(odd)
            self.assertIn(".obj", str(raised.exception))
            broken = os.path.join(folder, "broken.vtp")
            pathlib.Path(broken).write_text("<VTKFile type='PolyData'> not really\n")
            with terminal_output() as printed, self.assertRaises(leaven.LeavenError) as raised:
                leaven.sample_surface(broken)
            self.assertIn("broken.vtp", str(raised.exception))
            self.assertEqual(printed[0], "", "nothing printed on a reader error")


class Functions(unittest.TestCase):
    """Each function's output on a sphere of radius 0.5: geometry, point arrays, field data."""

    @classmethod
    def setUpClass(cls):
        cls.source = sphere()

    def test_surface(self):
        d = 0.04
        result = leaven.sample_surface(self.source, min_distance=d, **INPUT_UNITS)
        n = len(result)
        self.assertGreater(n, 300)
        self.assertEqual(result.positions.shape, (n, 3))
        self.assertEqual(result.positions.dtype, np.float64)
        self.assertGreaterEqual(min_pair_distance(result.positions), d * (1 - 1e-12))
        radius = np.linalg.norm(result.positions, axis=1)
        self.assertTrue((radius <= R * (1 + 1e-9)).all() and (radius >= R * math.cos(math.pi / 16) - 1e-9).all())
        self.assertEqual(set(result.arrays), set(result.polydata.GetPointData().GetArrayName(i)
                                                 for i in range(result.polydata.GetPointData().GetNumberOfArrays())))
        for name in ("Radius", "Normals", "TriangleId"):
            self.assertIn(name, result)
            self.assertEqual(len(result[name]), n)
        self.assertEqual(result.point_data.Normals.shape, (n, 3))
        np.testing.assert_allclose(np.linalg.norm(result.point_data["Normals"], axis=1), 1, rtol=1e-5)
        self.assertTrue(((result["TriangleId"] >= 0) & (result["TriangleId"] < 896)).all())
        self.assertEqual(result.statistics["Samples"], n)
        self.assertEqual(result.parameters["MinimumDistance"], d)
        self.assertEqual(result.parameters["DistanceNorm"], "Euclidean")
        self.assertNotIn("Samples", result.parameters)
        self.assertEqual(result.polydata.GetPoints().GetNumberOfPoints(), n)
        self.assertIn("%d particles from vtkSurfaceSampler" % n, repr(result))
        with self.assertRaises(AttributeError):
            result.point_data.NoSuchArray
        with self.assertRaises(KeyError):
            result["NoSuchArray"]

    def test_volume_grid(self):
        r = 0.05
        cubic = leaven.sample_volume_grid(self.source, radius=r, compute_signed_distance=True, **INPUT_UNITS)
        fcc = leaven.sample_volume_grid(self.source, radius=r, lattice="fcc", compute_signed_distance=True,
                                        **INPUT_UNITS)
        for result in (cubic, fcc):
            self.assertGreater(len(result), 100)
            # inside the tessellated sphere with a clearance of r
            self.assertLessEqual(np.linalg.norm(result.positions, axis=1).max(), R - r + 1e-9)
            self.assertAlmostEqual(min_pair_distance(result.positions), 2 * r, delta=1e-9)
            # the exact signed distance (on request): every centre at least r inside
            self.assertLessEqual(result["SignedDistance"].max(), -r + 1e-6)
            np.testing.assert_allclose(result["Radius"], r, rtol=1e-6)
            np.testing.assert_allclose(result["Spacing"], 2 * r, rtol=1e-6)
        # each lattice point stands for its cell: (2r)^3 on the simple cubic, (2r)^3 / sqrt(2) on FCC
        np.testing.assert_allclose(cubic["Volume"], (2 * r) ** 3, rtol=1e-6)
        np.testing.assert_allclose(fcc["Volume"], (2 * r) ** 3 / math.sqrt(2), rtol=1e-6)
        self.assertEqual(fcc.parameters["Lattice"].replace(" ", ""), "FaceCenteredCubic")
        self.assertGreater(len(fcc), len(cubic))  # the denser packing
        self.assertIn("Particles", cubic.statistics)
        self.assertEqual(cubic.statistics["Particles"], len(cubic))

    def test_volume_blue_noise_with_obstacles(self):
        r = 0.04
        plain = leaven.sample_volume_blue_noise(self.source, radius=r, **INPUT_UNITS)
        inner = sphere(radius=0.2)
        listed = leaven.sample_volume_blue_noise(self.source, radius=r, obstacles=[inner.GetOutput()], **INPUT_UNITS)
        single = leaven.sample_volume_blue_noise(self.source, radius=r, obstacles=arrays_of(inner.GetOutput()),
                                                 **INPUT_UNITS)
        np.testing.assert_array_equal(listed.positions, single.positions)
        self.assertEqual(listed.statistics["Obstacles"], 1)
        for result in (plain, listed):
            self.assertGreater(len(result), 100)
            self.assertGreaterEqual(min_pair_distance(result.positions), 2 * r * (1 - 1e-12))
            self.assertLessEqual(np.linalg.norm(result.positions, axis=1).max(), R - r + 1e-9)
        inradius = 0.2 * math.cos(math.pi / 16) * math.cos(math.pi / 32)  # below the polyhedron's inradius
        self.assertGreaterEqual(np.linalg.norm(listed.positions, axis=1).min(), inradius + r - 1e-9)
        self.assertLess(len(listed), len(plain))
        self.assertIn("Volume", plain.statistics)

    def test_volume_and_mass(self):
        # Every property of the filter is an option, RestDensity too: a Mass array follows from it.
        for function in (leaven.sample_surface, leaven.sample_volume_grid, leaven.sample_volume_blue_noise):
            plain = function(self.source, **INPUT_UNITS)
            self.assertIn("Volume", plain)
            self.assertNotIn("Mass", plain)
            heavy = function(self.source, rest_density=1000.0, **INPUT_UNITS)
            np.testing.assert_allclose(heavy["Mass"], 1000.0 * heavy["Volume"], rtol=1e-6)
            self.assertEqual(heavy.parameters["RestDensity"], 1000.0)

    def test_automatic_lengths(self):
        big = sphere(radius=2.0)
        bounds = big.GetOutput().GetBounds()
        longest = max(bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4])
        for function, name in ((leaven.sample_surface, "MinimumDistance"), (leaven.sample_volume_grid, "Radius")):
            self.assertEqual(inspect.signature(function).parameters[snake(name)].default, 0)
            result = function(big, **INPUT_UNITS)
            self.assertAlmostEqual(result.parameters[name], 0.02 * longest, delta=1e-12)
            self.assertEqual(result.statistics[name + "Automatic"], 1)
            self.assertEqual(result.statistics["LengthUnit"], "InputUnits")
            np.testing.assert_allclose(result["Radius"], 0.02 * longest, rtol=1e-6)

    def test_signed_distance(self):
        result = leaven.signed_distance(self.source, resolution=20, **INPUT_UNITS)
        nx, ny, nz = result.dimensions
        self.assertEqual(len(result), nx * ny * nz)
        values = result.grid()
        self.assertEqual(values.shape, (nx, ny, nz))
        self.assertEqual(result.grid("Gradient").shape, (nx, ny, nz, 3))
        positions = result.positions
        self.assertEqual(positions.shape, (nx * ny * nz, 3))
        np.testing.assert_allclose(positions[0], result.origin)
        # every value against the distance to the sphere, at points away from its facets' error
        i, j, k = nx // 2, ny // 3, nz // 4
        point = np.array(result.origin) + np.array(result.spacing) * (i, j, k)
        np.testing.assert_allclose(positions[i + nx * (j + ny * k)], point)
        self.assertAlmostEqual(values[i, j, k], np.linalg.norm(point) - R, delta=0.02)
        self.assertAlmostEqual(result["SignedDistance"][i + nx * (j + ny * k)], values[i, j, k])
        self.assertLess(values.min(), -0.4)
        self.assertGreater(values[0, 0, 0], 0)
        self.assertGreater(result.statistics["SdfLeaves"], 0)
        self.assertEqual(result.parameters["Resolution"], 20)


class SamplingQuality(unittest.TestCase):
    """leaven.sampling_quality on a sampler's result, numpy points and a particle file."""

    @classmethod
    def setUpClass(cls):
        cls.source = sphere()
        cls.d = 0.05
        cls.samples = leaven.sample_surface(cls.source, min_distance=cls.d, **INPUT_UNITS)

    def test_surface_samples(self):
        quality = leaven.sampling_quality(self.samples, self.source, number_of_probes=20000, seed=1)
        n = len(self.samples)
        self.assertEqual(len(quality), n)
        np.testing.assert_array_equal(quality.positions, self.samples.positions)
        for name in ("SpacingRatio", "Density", "SignedDistance", "Clearance", "Radius", "TriangleId"):
            self.assertEqual(len(quality[name]), n, name)
        ratio = quality["SpacingRatio"]
        self.assertGreaterEqual(ratio.min(), 1 - 1e-9)
        self.assertAlmostEqual(quality.statistics["MinimumSpacingRatio"], ratio.min())
        self.assertLessEqual(np.abs(quality["SignedDistance"]).max(), 1e-9)  # on the mesh
        self.assertEqual(quality.statistics["ParticleSet"], "Surface")
        self.assertLessEqual(quality.statistics["LargestGapRatio"], 1 + 1e-9)  # maximal: no gap wider than d
        self.assertEqual(quality.statistics["Probes"], 20000)
        self.assertAlmostEqual(quality.parameters["QualitySpacing"], self.d, delta=1e-8)  # the float Spacing array
        self.assertEqual(quality.parameters["QualitySeed"], 1)
        self.assertEqual(quality.input_field_data["Samples"], n)  # the sampler's records, apart
        self.assertNotIn("Samples", quality.statistics)
        self.assertIn("MinimumSpacingRatio", repr(quality))
        self.assertNotIn("SpacingRatio", self.samples)  # the sampler's result is not changed

    def test_numpy_points_and_files(self):
        with_spacing = leaven.sampling_quality(self.samples.positions, spacing=self.d)
        # the same up to the float Spacing array the sampler wrote (the filter reads it as a lower bound)
        np.testing.assert_allclose(with_spacing["SpacingRatio"], leaven.sampling_quality(self.samples)["SpacingRatio"],
                                   rtol=1e-7)
        self.assertNotIn("Clearance", with_spacing)  # no mesh
        with self.assertRaises(leaven.LeavenError) as raised:
            leaven.sampling_quality(self.samples.positions)
        self.assertIn("Spacing", str(raised.exception))
        with self.assertRaises(ValueError):
            leaven.sampling_quality(self.samples.positions[:, :2], spacing=self.d)
        with tempfile.TemporaryDirectory() as folder:
            path = os.path.join(folder, "samples.vtp")
            self.samples.save(path)
            from_file = leaven.sampling_quality(path, self.polydata_file(folder))
            np.testing.assert_array_equal(from_file["SpacingRatio"], leaven.sampling_quality(self.samples)["SpacingRatio"])
            self.assertIn("Clearance", from_file)

    def polydata_file(self, folder):
        path = os.path.join(folder, "sphere.vtp")
        writer = vtkXMLPolyDataWriter()
        writer.SetFileName(path)
        writer.SetInputData(self.source.GetOutput())
        writer.Write()
        return path

    def test_volume_particles(self):
        r = 0.05
        fluid = leaven.sample_volume_grid(self.source, radius=r, lattice="fcc", **INPUT_UNITS)
        quality = leaven.sampling_quality(fluid, arrays_of(self.source.GetOutput()), particle_set="volume")
        self.assertEqual(quality.statistics["ParticleSet"], "Volume")
        self.assertEqual(quality.statistics["FractionInside"], 1)
        self.assertGreaterEqual(quality["Clearance"].min(), 1 - 1e-9)
        np.testing.assert_allclose(quality["SpacingRatio"], 1, atol=1e-9)  # every FCC point has 12 neighbours at 2r


class Options(unittest.TestCase):
    """Keyword options: names, aliases, defaults from the filters, conversion and validation."""

    @classmethod
    def setUpClass(cls):
        cls.source = sphere(theta=16, phi=8)

    def test_defaults_are_the_filters(self):
        for function, cls in ((leaven.sampling_quality, leaven.vtkSamplingQuality),
                              (leaven.sample_surface, leaven.vtkSurfaceSampler),
                              (leaven.sample_volume_grid, leaven.vtkVolumeGridSampler),
                              (leaven.sample_volume_blue_noise, leaven.vtkVolumeBlueNoiseSampler),
                              (leaven.signed_distance, leaven.vtkSignedDistanceField)):
            fresh = cls()
            parameters = inspect.signature(function).parameters
            self.assertIn("number_of_threads", parameters)
            self.assertEqual("normalize_mesh" in parameters, function is not leaven.sampling_quality)
            for name, parameter in parameters.items():
                if parameter.kind != inspect.Parameter.KEYWORD_ONLY or name == "obstacles":
                    continue
                camel = "".join(word.capitalize() for word in name.split("_"))
                self.assertTrue(hasattr(fresh, "Set" + camel), "%s: %s is a property" % (cls.__name__, camel))
                value = getattr(fresh, "Get" + camel)()
                if hasattr(fresh, "Get%sAsString" % camel):
                    value = getattr(fresh, "Get%sAsString" % camel)().replace(" ", "")
                    self.assertEqual(parameter.default.replace("_", ""), value.lower())
                else:
                    self.assertEqual(parameter.default, value, "%s default" % name)
                self.assertIn(name, function.__doc__)

    def test_defaults_passed_explicitly_change_nothing(self):
        for function in (leaven.sample_surface, leaven.sample_volume_grid, leaven.sample_volume_blue_noise):
            parameters = inspect.signature(function).parameters
            explicit = {name: p.default for name, p in parameters.items()
                        if p.kind == inspect.Parameter.KEYWORD_ONLY and p.default is not None}
            np.testing.assert_array_equal(function(self.source).positions, function(self.source, **explicit).positions)

    def test_command_line_spellings(self):
        grid = dict(clearance=0.5, max_particles=10 ** 6, sdf_max_depth=8, sdf_max_degree=5, normalize=True,
                    threads=1, radius=0.1)
        full = dict(surface_clearance=0.5, maximum_particles=10 ** 6, sdf_maximum_depth=8, sdf_maximum_degree=5,
                    normalize_mesh=True, number_of_threads=1, radius=0.1)
        np.testing.assert_array_equal(leaven.sample_volume_grid(self.source, **grid).positions,
                                      leaven.sample_volume_grid(self.source, **full).positions)
        result = leaven.signed_distance(self.source, max_depth=6, max_degree=4, resolution=8)
        self.assertEqual((result.parameters["MaximumDepth"], result.parameters["MaximumDegree"]), (6, 4))
        result = leaven.sample_surface(self.source, min_distance=0.1, fill=False)
        self.assertEqual(result.parameters["FillGaps"], 0)
        quality = leaven.sampling_quality(result, self.source, probes=500, set="surface", clearance=0.5)
        self.assertEqual((quality.statistics["Probes"], quality.statistics["ParticleSet"]), (500, "Surface"))

    def test_aliases(self):
        a = leaven.sample_surface(self.source, min_distance=0.1, norm="geodesic", threads=1)
        b = leaven.sample_surface(self.source, minimum_distance=0.1, distance_norm="Geodesic", number_of_threads=1)
        np.testing.assert_array_equal(a.positions, b.positions)
        self.assertEqual(a.parameters["DistanceNorm"], "Geodesic")
        with self.assertRaises(TypeError) as raised:
            leaven.sample_surface(self.source, min_distance=0.1, minimum_distance=0.1)
        self.assertIn("twice", str(raised.exception))

    def test_unknown_option(self):
        with self.assertRaises(TypeError) as raised:
            leaven.sample_volume_grid(self.source, min_distanse=0.1)
        message = str(raised.exception)
        self.assertIn("'min_distanse'", message)
        for valid in ("radius", "lattice", "sdf_tolerance", "threads"):
            self.assertIn(valid, message)
        with self.assertRaises(TypeError):
            leaven.signed_distance(self.source, obstacles=[self.source])

    def test_enumerations(self):
        r = 0.1
        reference = leaven.sample_volume_grid(self.source, radius=r, lattice="fcc").positions
        for spelling in ("face_centered_cubic", "Face Centered Cubic", "FCC", 2,
                         leaven.vtkVolumeGridSampler.FACE_CENTERED_CUBIC):
            np.testing.assert_array_equal(leaven.sample_volume_grid(self.source, radius=r, lattice=spelling).positions,
                                          reference)
        for frame in ("input_units", "Input Units", "input", 1):  # "input": the command line's name
            result = leaven.sample_surface(self.source, min_distance=0.1, output_frame=frame)
            self.assertEqual(result.parameters["OutputFrame"].replace(" ", ""), "InputUnits")
        np.testing.assert_array_equal(
            leaven.sample_volume_grid(self.source, radius=r, lattice="fcc", lattice_origin="box").positions, reference)
        with self.assertRaises(ValueError) as raised:
            leaven.sample_volume_grid(self.source, lattice="cubic")  # simple, body or face centred?
        with self.assertRaises(ValueError) as raised:
            leaven.sample_volume_grid(self.source, lattice="pentagonal")
        self.assertIn("'hexagonal_close_packed'", str(raised.exception))
        with self.assertRaises(ValueError):
            leaven.sample_volume_grid(self.source, lattice=7)

    def test_conversions_and_ranges(self):
        result = leaven.sample_surface(self.source, min_distance=np.float32(0.1), seed=np.int64(3), scale=2,
                                       fill_gaps=np.bool_(True))
        self.assertEqual(result.parameters["Scale"], (2.0, 2.0, 2.0))
        self.assertEqual(result.parameters["Seed"], 3)
        result = leaven.sample_surface(self.source, min_distance=0.1, scale=np.array([1, 2, 3]))
        self.assertEqual(result.parameters["Scale"], (1.0, 2.0, 3.0))
        # Ranges are the filter's: checked by Python where the property has a clamp, by the filter
        # (a LeavenError, also a ValueError) otherwise; both name the property.
        for options, kind, text in ((dict(seed=-1), ValueError, "Seed must be >= 0, got -1"),
                                    (dict(trials=0), ValueError, "Trials must be >= 1, got 0"),
                                    (dict(seed=2 ** 40), ValueError, "seed = 1099511627776 is out of range"),
                                    (dict(seed=1.5), TypeError, "seed must be an integer"),
                                    (dict(trials="10"), TypeError, "trials must be a number"),
                                    (dict(fill_gaps="yes"), TypeError, "fill_gaps must be True or False"),
                                    (dict(min_distance=float("nan")), ValueError, "minimum_distance"),
                                    (dict(scale=(1, 2)), TypeError, "scale must be 3 numbers")):
            with self.assertRaises(kind) as raised:
                leaven.sample_surface(self.source, **options)
            self.assertIn(text, str(raised.exception))


class Errors(unittest.TestCase):
    """Filter errors raise leaven.LeavenError with the filter's message, and nothing is printed."""

    @classmethod
    def setUpClass(cls):
        cls.source = sphere(theta=16, phi=8)

    def test_filter_errors(self):
        cases = ((leaven.sample_surface, dict(scale=(0, 1, 1)), "scale"),
                 (leaven.sample_surface, dict(min_distance=-1), "minimumdistance must be positive"),
                 (leaven.sample_volume_grid, dict(radius=-0.1), "radius must be positive"),
                 (leaven.sample_volume_grid, dict(radius=1e-4, maximum_particles=10), "above maximumparticles 10"),
                 (leaven.sample_volume_blue_noise, dict(radius=1e-4, maximum_particles=10), "10"),
                 (leaven.signed_distance, dict(scale=(1, -1, 1)), "scale"))
        for function, options, text in cases:
            with terminal_output() as printed, self.assertRaises(leaven.LeavenError) as raised:
                function(self.source, **options)
            message = str(raised.exception)
            self.assertIsInstance(raised.exception, ValueError)
            self.assertIn(text, message.lower())
            self.assertNotIn("0x", message, "no object address in %r" % message)
            self.assertNotIn("returned failure", message)
            self.assertEqual(printed[0], "", "nothing printed for %s" % function.__name__)

    def test_warnings(self):
        empty = (np.zeros((0, 3)), np.zeros((0, 3), dtype=int))
        with terminal_output() as printed, warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            result = leaven.sample_surface(empty)
        self.assertEqual(len(result), 0)
        self.assertEqual(result.positions.shape, (0, 3))
        self.assertEqual([w.category for w in caught], [leaven.LeavenWarning])
        self.assertIn("no triangle", str(caught[0].message))
        self.assertEqual(caught[0].filename, __file__)  # points at the caller's line
        self.assertEqual(printed[0], "")


class Determinism(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.source = sphere()

    def test_seed(self):
        for function, options in ((leaven.sample_surface, dict(min_distance=0.05)),
                                  (leaven.sample_volume_blue_noise, dict(radius=0.05))):
            a = function(self.source, seed=7, threads=1, **options)
            b = function(self.source, seed=7, threads=2, **options)
            c = function(self.source, seed=8, **options)
            np.testing.assert_array_equal(a.positions, b.positions)
            self.assertFalse(len(a) == len(c) and np.array_equal(a.positions, c.positions),
                             "%s: another seed, other positions" % function.__name__)


class Save(unittest.TestCase):

    def test_save_round_trip(self):
        result = leaven.sample_surface(sphere(), min_distance=0.08, **INPUT_UNITS)
        with tempfile.TemporaryDirectory() as folder:
            path = os.path.join(folder, "samples.vtp")
            result.save(path)
            self.assertEqual(os.listdir(folder), ["samples.vtp"])  # no temporary file left
            reader = vtkXMLPolyDataReader()
            reader.SetFileName(path)
            reader.Update()
            back = reader.GetOutput()
            np.testing.assert_array_equal(vtk_to_numpy(back.GetPoints().GetData()), result.positions)
            np.testing.assert_array_equal(vtk_to_numpy(back.GetPointData().GetArray("TriangleId")),
                                          result["TriangleId"])
            self.assertEqual(back.GetFieldData().GetArray("Samples").GetValue(0), len(result))
            with self.assertRaises(ValueError) as raised:
                result.save(os.path.join(folder, "samples.unknown"))
            self.assertIn(".xyz", str(raised.exception))
            with self.assertRaises(leaven.LeavenError):
                result.save(os.path.join(folder, "no-such-folder", "samples.vtp"))
            self.assertEqual(os.listdir(folder), ["samples.vtp"])
            for extension, check in ((".ply", b"ply\nformat binary_little_endian"), (".csv", b"x,y,z,"),
                                     (".xyz", b"")):
                result.save(os.path.join(folder, "samples" + extension))
                with open(os.path.join(folder, "samples" + extension), "rb") as saved:
                    self.assertTrue(saved.read().startswith(check), extension)
            with open(os.path.join(folder, "samples.xyz")) as saved:
                np.testing.assert_array_equal(np.loadtxt(saved), result.positions)  # full precision
            grid = leaven.signed_distance(sphere(theta=8, phi=6), resolution=8)
            grid.save(os.path.join(folder, "field.vti"))
            self.assertTrue(os.path.getsize(os.path.join(folder, "field.vti")) > 0)


if __name__ == "__main__":
    unittest.main(verbosity=2)

"""pvpython: load the built Leaven plugin and check the Surface Sampler proxy.

- SurfaceSampler(Input=Sphere(...)) runs with every property set, and the
  fetched output has the expected count, spacing, arrays and field data;
- every property of the XML has a <Documentation>, its default equals the C++
  default (read from a fresh leaven.vtkSurfaceSampler, not from the proxy) and
  the filter sits in the Leaven menu category (LeavenProxyChecks, shared by
  the tests of every Leaven filter);
- the property set is the expected one, enumeration entries match the C++
  constants and the advanced properties are advanced.

Usage: pvpython TestSurfaceSamplerPlugin.py <path to Leaven.so>
"""

import math
import sys

import numpy as np
from paraview import servermanager
from paraview.simple import LoadPlugin, Sphere
from vtkmodules.util.numpy_support import vtk_to_numpy

import leaven
from LeavenProxyChecks import advanced_properties, check_proxy

from LeavenTestChecks import check, exit_on_failures  # noqa: E402


def min_pairwise_distance(points):
    best = math.inf
    for i in range(len(points) - 1):
        d2 = np.sum((points[i + 1:] - points[i]) ** 2, axis=1)
        best = min(best, float(d2.min()))
    return math.sqrt(best)


plugin = sys.argv[1]
LoadPlugin(plugin, remote=False, ns=globals())
check("SurfaceSampler" in globals(), "LoadPlugin must define SurfaceSampler()")

# --- run with every property set ---------------------------------------------
sphere = Sphere(Radius=2.0, Center=[1.0, 0.0, -3.0], ThetaResolution=40, PhiResolution=20)
sampler = SurfaceSampler(Input=sphere)  # noqa: F821 (defined by LoadPlugin)
sampler.MinimumDistance = 0.06
sampler.Density = 30.0
sampler.Trials = 8
sampler.DistanceNorm = "Euclidean"
sampler.Seed = 3
sampler.FillGaps = 1
sampler.NormalizeMesh = 1
sampler.Scale = [1.0, 1.0, 1.0]
sampler.OutputFrame = "Input Units"
sampler.NumberOfThreads = 2
sampler.UpdatePipeline()

out = servermanager.Fetch(sampler)
n = out.GetNumberOfPoints()
check(n > 100, "expected more than 100 samples, got %d" % n)
points = vtk_to_numpy(out.GetPoints().GetData())
radius_array = out.GetPointData().GetArray("Radius")
check(radius_array is not None and radius_array.GetNumberOfTuples() == n, "Radius array")
radius = radius_array.GetValue(0) if radius_array else 0.0
# The longest bounding-box side is the sphere's z extent, 4 (its poles are vertices).
check(abs(radius - 0.06 * 4.0) < 1e-5, "Radius in input units should be d * longest side, got %g" % radius)
dmin = min_pairwise_distance(points)
check(dmin >= radius * (1 - 1e-6), "min distance %g below Radius %g" % (dmin, radius))
centre = np.array([1.0, 0.0, -3.0])
r = np.linalg.norm(points - centre, axis=1)
# The sphere source's points are float32: its vertices lie within a float's
# rounding (about 1e-7 relative) of radius 2, and a sample may sit on one.
check(r.max() <= 2.0 * (1 + 1e-6), "samples must lie on the input sphere (max r %.9g)" % r.max())
check(r.min() >= 2.0 * math.cos(math.pi / 20) * (1 - 1e-6), "samples must lie on the input sphere (min r %.9g)" % r.min())
check(out.GetPointData().GetNormals() is not None, "normals set")
check(out.GetPointData().GetArray("TriangleId") is not None, "TriangleId array")
fd = out.GetFieldData()
check(fd.GetArray("Samples") is not None and fd.GetArray("Samples").GetValue(0) == n, "Samples field")
check(fd.GetArray("Seed").GetValue(0) == 3, "Seed field")
check(fd.GetArray("Trials").GetValue(0) == 8, "Trials field")
check(fd.GetArray("Density").GetValue(0) == 30.0, "Density field")
check(fd.GetArray("NumberOfThreads").GetValue(0) == 2, "NumberOfThreads field")
check(fd.GetAbstractArray("OutputFrame").GetValue(0) == "InputUnits", "OutputFrame field")

# Same seed, another thread count: identical samples.
sampler.NumberOfThreads = 1
sampler.UpdatePipeline()
again = vtk_to_numpy(servermanager.Fetch(sampler).GetPoints().GetData())
check(again.shape == points.shape and np.array_equal(again, points), "thread count must not change the output")

# --- XML defaults == C++ defaults; documentation; domains ------------------
fresh_proxy = SurfaceSampler(Input=sphere)  # noqa: F821
bounds = sphere.GetDataInformation().GetBounds()
longest = max(bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4])
check(abs(fresh_proxy.MinimumDistance - 0.02 * longest) < 1e-9 * longest,
      "MinimumDistance default follows the input's bounds: %s vs %s" % (fresh_proxy.MinimumDistance, 0.02 * longest))
check(fresh_proxy.NormalizeMesh == 0 and fresh_proxy.OutputFrame == "Input Units",
      "defaults: input units (%s, %s)" % (fresh_proxy.NormalizeMesh, fresh_proxy.OutputFrame))
names = check_proxy(fresh_proxy.SMProxy, leaven.vtkSurfaceSampler(), check, "SurfaceSampler")
expected = {"RestDensity", "MinimumDistance", "Density", "Trials", "DistanceNorm", "Seed", "FillGaps",
            "NormalizeMesh", "Scale", "OutputFrame", "NumberOfThreads"}
check(names == expected, "property set differs: %s" % sorted(names ^ expected))
advanced = advanced_properties(fresh_proxy.SMProxy)
check(advanced == {"Seed", "NumberOfThreads", "Density", "Trials"}, "advanced properties: %s" % sorted(advanced))
check(fresh_proxy.GetProperty("Input").SMProperty.GetDocumentation() is not None, "Input needs a <Documentation>")


def enumeration(name):
    domain = fresh_proxy.GetProperty(name).SMProperty.FindDomain("vtkSMEnumerationDomain")
    return {domain.GetEntryText(i): domain.GetEntryValue(i) for i in range(domain.GetNumberOfEntries())}


check(enumeration("DistanceNorm") == {"Euclidean": leaven.vtkSurfaceSampler.EUCLIDEAN,
                                      "Geodesic": leaven.vtkSurfaceSampler.GEODESIC},
      "DistanceNorm entries: %s" % enumeration("DistanceNorm"))
check(enumeration("OutputFrame") == {"Prepared": leaven.vtkSurfaceSampler.PREPARED,
                                     "Input Units": leaven.vtkSurfaceSampler.INPUT_UNITS},
      "OutputFrame entries: %s" % enumeration("OutputFrame"))


exit_on_failures()
print("plugin test passed: %d samples" % n)

"""pvpython: load the built Leaven plugin and check the Sampling Quality proxy.

- SamplingQuality on a Volume Grid Sampler's simple cubic block in its cube,
  with the cube as Mesh: every SpacingRatio is 1, the signed distance is the
  box's, the interior density is the lattice's analytic value, the largest
  gap is a cell's centre (sqrt(3)/2 of the spacing), all particles inside;
- on a Surface Sampler's output of a sphere: a surface set, maximal;
- a hole cut into the block (a Clip) is found by the probes;
- without a mesh: no SignedDistance, no gap;
- the XML defaults equal the C++ defaults, every property is documented,
  the enumeration matches the C++ constants, advanced ones are advanced,
  and the filter is in the Leaven menu.

Usage: pvpython TestSamplingQualityPlugin.py <path to Leaven.so>
"""

import math
import sys

import numpy as np
from paraview import servermanager
from paraview.simple import Box, Clip, LoadPlugin, Sphere
from vtkmodules.util.numpy_support import vtk_to_numpy

import leaven
from LeavenProxyChecks import advanced_properties, check_proxy, field

from LeavenTestChecks import check, exit_on_failures  # noqa: E402


LoadPlugin(sys.argv[1], remote=False, ns=globals())
check("SamplingQuality" in globals(), "LoadPlugin must define SamplingQuality()")


def box_signed_distance(p):
    q = np.abs(p - 0.5) - 0.5
    return np.linalg.norm(np.maximum(q, 0.0), axis=1) + np.minimum(q.max(axis=1), 0.0)


# --- a simple cubic block in its cube ----------------------------------------------
cube = Box(XLength=1.0, YLength=1.0, ZLength=1.0, Center=[0.5, 0.5, 0.5])
grid = VolumeGridSampler(Input=cube)  # noqa: F821 (defined by LoadPlugin)
grid.Radius = 0.05
grid.NormalizeMesh = 1
grid.OutputFrame = "Input Units"
grid.ComputeSignedDistance = 1
quality = SamplingQuality(Input=grid, Mesh=cube)  # noqa: F821
quality.Spacing = 0.1
quality.RestDensity = 1000.0
quality.UpdatePipeline()
out = servermanager.Fetch(quality)
check(out.GetNumberOfPoints() == 1000, "1000 particles pass through, got %d" % out.GetNumberOfPoints())
points = vtk_to_numpy(out.GetPoints().GetData())
arrays = {name: vtk_to_numpy(out.GetPointData().GetArray(name))
          for name in ("SpacingRatio", "Density", "SignedDistance", "Clearance")
          if out.GetPointData().GetArray(name) is not None}
check(len(arrays) == 4, "the four quality arrays, got %s" % sorted(arrays))
if len(arrays) == 4:
    check(np.allclose(arrays["SpacingRatio"], 1.0, atol=1e-9), "every spacing ratio is 1")
    check(np.allclose(arrays["SignedDistance"], box_signed_distance(points), atol=1e-9), "the box's signed distance")
    check(out.GetPointData().GetArray("SignedDistance").GetDataTypeAsString() == "double",
          "the exact SignedDistance replaces the grid sampler's")
    lattice = 1000.0 * (2.5 + 3 * (2 - math.sqrt(2)) ** 3 + 2 * (2 - math.sqrt(3)) ** 3) / math.pi
    deep = -arrays["SignedDistance"] >= 0.2 - 1e-9
    check(deep.sum() == 216, "6^3 particles 2s deep, got %d" % deep.sum())
    check(np.allclose(arrays["Density"][deep], lattice, rtol=1e-9), "the lattice's density in the interior")
    check(abs(field(out, "DensityMean") - lattice) < 1e-6 * lattice, "DensityMean %s" % field(out, "DensityMean"))
check(field(out, "DensityParticles") == 216, "the statistics cover the interior")
check(field(out, "ParticleSet") == "Volume", "a volume set, got %s" % field(out, "ParticleSet"))
check(field(out, "FractionInside") == 1.0, "all inside")
gap = field(out, "LargestGapRatio")
check(0.8 <= gap <= math.sqrt(3) / 2 + 1e-9, "the largest gap is a cell's centre: %s" % gap)
check(abs(field(out, "MinimumSpacingRatio") - 1.0) < 1e-9, "minimum spacing ratio 1")

# A hole: clip away the particles within 0.2 of the centre (Clip by a sphere keeps the outside).
clip = Clip(Input=grid, ClipType="Sphere")
clip.ClipType.Center = [0.5, 0.5, 0.5]
clip.ClipType.Radius = 0.2
clip.Invert = 0
holed = SamplingQuality(Input=clip, Mesh=cube)  # noqa: F821
holed.Spacing = 0.1
holed.UpdatePipeline()
data = servermanager.Fetch(holed)
check(data.GetNumberOfPoints() < 1000, "the clip removed particles (%d left)" % data.GetNumberOfPoints())
# The hole's centre is 0.218 from the nearest particle left; without the hole the gap is 0.087.
check(field(data, "LargestGap") > 0.18, "the hole is found: largest gap %s" % field(data, "LargestGap"))

# --- surface samples of a sphere ----------------------------------------------------
ball = Sphere(Radius=0.5, ThetaResolution=48, PhiResolution=24)
surface = SurfaceSampler(Input=ball)  # noqa: F821
surface.MinimumDistance = 0.05
surface.NormalizeMesh = 1
surface.OutputFrame = "Input Units"
onsurface = SamplingQuality(Input=surface, Mesh=ball, Spacing=0.05)  # noqa: F821
onsurface.UpdatePipeline()
data = servermanager.Fetch(onsurface)
check(field(data, "ParticleSet") == "Surface", "a surface set, got %s" % field(data, "ParticleSet"))
check(field(data, "LargestGapRatio") <= 1 + 1 / 64, "maximal: %s" % field(data, "LargestGapRatio"))
check(field(data, "MinimumSpacingRatio") >= 1 - 1e-9, "the spacing holds")

# --- no mesh; no spacing ------------------------------------------------------------
alone = SamplingQuality(Input=grid, Spacing=0.05)  # noqa: F821
alone.UpdatePipeline()
data = servermanager.Fetch(alone)
check(data.GetPointData().GetArray("Clearance") is None, "no mesh, no clearance")
check((data.GetPointData().GetArray("SignedDistance") is None) ==
      (servermanager.Fetch(grid).GetPointData().GetArray("SignedDistance") is None),
      "no mesh: no SignedDistance but the input's own")
check(field(data, "LargestGap") is None, "no mesh, no gap")
check(abs(field(data, "MinimumSpacingRatio") - 2.0) < 1e-9, "0.1 apart over 0.05")

# --- XML defaults == C++ defaults; documentation; enumeration -------------------------
fresh = SamplingQuality(Input=grid)  # noqa: F821
fresh_vtk = leaven.vtkSamplingQuality()
names = check_proxy(fresh.SMProxy, fresh_vtk, check, "SamplingQuality")
expected = {"Spacing", "RestDensity", "ParticleSet", "SurfaceClearance", "NumberOfProbes", "Seed", "NumberOfThreads"}
check(names == expected, "property set differs: %s" % sorted(names ^ expected))
check(advanced_properties(fresh.SMProxy) == {"NumberOfProbes", "Seed", "NumberOfThreads"},
      "advanced properties: %s" % sorted(advanced_properties(fresh.SMProxy)))
for name in ("Input", "Mesh"):
    check(fresh.GetProperty(name).SMProperty.GetDocumentation() is not None, "%s needs a <Documentation>" % name)
domain = fresh.GetProperty("ParticleSet").SMProperty.FindDomain("vtkSMEnumerationDomain")
entries = {domain.GetEntryText(i): domain.GetEntryValue(i) for i in range(domain.GetNumberOfEntries())}
check(entries == {"Automatic": fresh_vtk.AUTOMATIC, "Surface": fresh_vtk.SURFACE, "Volume": fresh_vtk.VOLUME,
                  "Inverted Volume": fresh_vtk.INVERTED_VOLUME}, "ParticleSet entries %s" % entries)

exit_on_failures()
print("Sampling Quality plugin test passed")

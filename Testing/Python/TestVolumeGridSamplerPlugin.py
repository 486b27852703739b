"""pvpython: load the built Leaven plugin and check the Volume Grid Sampler proxy.

- VolumeGridSampler(Input=Box(...)) gives the exact simple cubic count of a
  cube, and each lattice has nearest-neighbour distance 2r;
- an obstacle connected through the proxy's Obstacles input is avoided;
- changing only sampling parameters does not rebuild the signed distance
  field (the SdfBuilds field record stays at 1);
- every property of the XML has a <Documentation>, and its default equals the
  C++ default (read from a fresh leaven.vtkVolumeGridSampler); enumeration
  entries match the C++ constants; advanced properties are advanced; the
  filter sits in the Leaven menu;
- progress events rise to 1 and an abort leaves an empty output without error.

Usage: pvpython TestVolumeGridSamplerPlugin.py <path to Leaven.so>
"""

import sys

import numpy as np
from paraview import servermanager
from paraview.simple import Box, LoadPlugin, Sphere
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkCommand
from vtkmodules.vtkCommonExecutionModel import vtkAlgorithm
from vtkmodules.vtkFiltersSources import vtkSphereSource

import leaven
from LeavenProxyChecks import field, nearest_neighbour

from LeavenTestChecks import check, exit_on_failures  # noqa: E402


plugin = sys.argv[1]
LoadPlugin(plugin, remote=False, ns=globals())
check("VolumeGridSampler" in globals(), "LoadPlugin must define VolumeGridSampler()")

# --- a cube: exact count, every lattice at distance 2r ---------------------------
cube = Box(XLength=2.0, YLength=2.0, ZLength=2.0, Center=[3.0, 0.0, 0.0])
sampler = VolumeGridSampler(Input=cube)  # noqa: F821 (defined by LoadPlugin)
sampler.Radius = 0.05  # normalised side 1: 10 cells of 2r
sampler.SurfaceClearance = 1.0
sampler.Lattice = "Simple Cubic"
sampler.LatticeOrigin = "Bounding Box"
sampler.Invert = 0
sampler.NormalizeMesh = 1
sampler.Scale = [1.0, 1.0, 1.0]
sampler.OutputFrame = "Prepared"
sampler.NumberOfThreads = 2
sampler.UpdatePipeline()
out = servermanager.Fetch(sampler)
check(out.GetNumberOfPoints() == 1000, "10^3 particles expected in the cube, got %d" % out.GetNumberOfPoints())
check(field(out, "Particles") == out.GetNumberOfPoints(), "Particles field")
check(abs(field(out, "DensityRatio") - 1.0) < 1e-9, "density ratio 1 on the cube, got %s" % field(out, "DensityRatio"))
check(out.GetPointData().GetArray("Radius") is not None, "Radius array")
check(out.GetPointData().GetArray("SignedDistance") is None, "no SignedDistance array unless asked")
check(field(out, "SdfBuilds") == 1, "one field built")
check(field(out, "SdfLeaves") == 0, "by default an exact field, no octree")
sampler.ComputeSignedDistance = 1
sampler.UpdatePipeline()
out = servermanager.Fetch(sampler)
sd = out.GetPointData().GetArray("SignedDistance")
check(sd is not None and sd.GetNumberOfTuples() == 1000, "SignedDistance array on request")
if sd is not None:
    # The cube's exact signed distance: minus the distance to the nearest face.
    points = vtk_to_numpy(out.GetPoints().GetData())
    exact = -(0.5 - np.abs(points).max(axis=1))
    check(np.max(np.abs(vtk_to_numpy(sd) - exact)) < 1e-7, "SignedDistance is the exact distance")
check(field(out, "SdfBuilds") == 1, "asking for signed distances does not rebuild the field")
sampler.ComputeSignedDistance = 0

for lattice in ("Simple Cubic", "Body Centered Cubic", "Face Centered Cubic", "Hexagonal Close Packed"):
    sampler.Lattice = lattice
    sampler.UpdatePipeline()
    data = servermanager.Fetch(sampler)
    points = vtk_to_numpy(data.GetPoints().GetData())
    check(len(points) > 500, "%s: %d particles" % (lattice, len(points)))
    nn = nearest_neighbour(points)
    check(abs(nn - 0.1) < 1e-9, "%s: nearest neighbour %g, expected 2r = 0.1" % (lattice, nn))
    check(np.all(np.abs(points) <= 0.5 - 0.05 + 1e-9), "%s: spheres inside the cube" % lattice)
    check(field(data, "SdfBuilds") == 1, "%s: the field is reused (SdfBuilds %s)" % (lattice, field(data, "SdfBuilds")))

# --- an obstacle through the proxy ------------------------------------------------
sampler.Lattice = "Simple Cubic"
ball = Sphere(Radius=0.5, Center=[3.0, 0.0, 0.0], ThetaResolution=32, PhiResolution=16)
sampler.Obstacles = [ball]
sampler.UpdatePipeline()
data = servermanager.Fetch(sampler)
points = vtk_to_numpy(data.GetPoints().GetData())
check(field(data, "Obstacles") == 1, "one obstacle recorded")
# Normalised, the ball has radius 0.25 at the origin (inscribed polygon: >= 0.24).
check(np.all(np.linalg.norm(points, axis=1) >= 0.24 + 0.05 - 1e-9), "no particle within r of the obstacle")
check(len(points) < 1000 - 30, "the obstacle removed particles (%d left)" % len(points))
sampler.Obstacles = []
sampler.UpdatePipeline()
check(servermanager.Fetch(sampler).GetNumberOfPoints() == 1000, "removing the obstacle restores the count")

# --- XML defaults == C++ defaults; documentation; domains --------------------------
fresh_proxy = VolumeGridSampler(Input=cube)  # noqa: F821
fresh_vtk = leaven.vtkVolumeGridSampler()
names = [p for p in fresh_proxy.ListProperties() if p not in ("Input", "Obstacles")]
expected = {"RestDensity", "Radius", "Lattice", "SurfaceClearance", "Invert", "BoxPadding", "LatticeOrigin",
            "ComputeSignedDistance",
            "NormalizeMesh", "Scale", "OutputFrame", "SdfTolerance", "SdfMaximumDepth",
            "SdfMaximumDegree", "MaximumParticles", "NumberOfThreads"}
check(set(names) == expected, "property set differs: %s" % sorted(set(names) ^ expected))
advanced_names = {"SdfTolerance", "SdfMaximumDepth", "SdfMaximumDegree", "MaximumParticles", "NumberOfThreads"}
for name in names:
    smprop = fresh_proxy.GetProperty(name).SMProperty
    smprop.ResetToXMLDefaults()
    xml_defaults = [smprop.GetElement(i) for i in range(smprop.GetNumberOfElements())]
    cxx = getattr(fresh_vtk, "Get" + name)()
    cxx_defaults = list(cxx) if isinstance(cxx, (tuple, list)) else [cxx]
    check(len(xml_defaults) == len(cxx_defaults) and
          all(float(a) == float(b) for a, b in zip(xml_defaults, cxx_defaults)),
          "%s: XML default %s != C++ default %s" % (name, xml_defaults, cxx_defaults))
    doc = smprop.GetDocumentation()
    check(doc is not None and len(doc.GetDescription().strip()) > 20, "%s needs a <Documentation>" % name)
    check((smprop.GetPanelVisibility() == "advanced") == (name in advanced_names),
          "%s: panel_visibility %s" % (name, smprop.GetPanelVisibility()))
    check(hasattr(fresh_vtk, smprop.GetCommand()), "%s: no method %s" % (name, smprop.GetCommand()))
for name in ("Input", "Obstacles"):
    check(fresh_proxy.GetProperty(name).SMProperty.GetDocumentation() is not None, "%s needs a <Documentation>" % name)
check(hasattr(fresh_vtk, "RemoveAllObstacles"), "the Obstacles clean command exists")


def enumeration(name):
    domain = fresh_proxy.GetProperty(name).SMProperty.FindDomain("vtkSMEnumerationDomain")
    return {domain.GetEntryText(i): domain.GetEntryValue(i) for i in range(domain.GetNumberOfEntries())}


V = leaven.vtkVolumeGridSampler
check(enumeration("Lattice") == {"Simple Cubic": V.SIMPLE_CUBIC, "Body Centered Cubic": V.BODY_CENTERED_CUBIC,
                                 "Face Centered Cubic": V.FACE_CENTERED_CUBIC,
                                 "Hexagonal Close Packed": V.HEXAGONAL_CLOSE_PACKED},
      "Lattice entries: %s" % enumeration("Lattice"))
check(enumeration("LatticeOrigin") == {"Bounding Box": V.BOUNDING_BOX, "World": V.WORLD},
      "LatticeOrigin entries: %s" % enumeration("LatticeOrigin"))
check(enumeration("OutputFrame") == {"Prepared": V.PREPARED, "Input Units": V.INPUT_UNITS},
      "OutputFrame entries: %s" % enumeration("OutputFrame"))
hints = fresh_proxy.SMProxy.GetHints()
menu = hints.FindNestedElementByName("ShowInMenu") if hints else None
check(menu is not None and menu.GetAttribute("category") == "Leaven", "the filter belongs in the Leaven menu")

# --- progress and abort on the VTK class --------------------------------------------
source = vtkSphereSource()
source.SetThetaResolution(64)
source.SetPhiResolution(32)
grid = leaven.vtkVolumeGridSampler()
grid.SetInputConnection(source.GetOutputPort())
grid.SetRadius(0.004)
errors = []
grid.AddObserver(vtkCommand.ErrorEvent, lambda obj, event: errors.append(event))
progress = []
tag = grid.AddObserver(vtkCommand.ProgressEvent, lambda obj, event: progress.append(obj.GetProgress()))
grid.Update()
grid.RemoveObserver(tag)
full = grid.GetOutput().GetNumberOfPoints()
check(full > 500000, "a fine sampling expected, got %d" % full)
check(len(set(p for p in progress if 0.0 < p < 1.0)) >= 3, "intermediate progress values: %s" % progress[:10])
check(all(a <= b for a, b in zip(progress, progress[1:])), "progress must not decrease")
check(progress and progress[-1] == 1.0, "progress must end at 1")
seen = []


def abort_midway(obj, event):
    seen.append(obj.GetProgress())
    if obj.GetProgress() >= 0.2:
        obj.SetAbortExecute(1)


grid.SetRadius(0.0041)  # a new run, the field is cached: the abort comes during sampling
tag = grid.AddObserver(vtkCommand.ProgressEvent, abort_midway)
grid.Update()
grid.RemoveObserver(tag)
check(grid.GetOutput().GetNumberOfPoints() == 0, "an aborted run leaves an empty output")
check(not errors, "an abort is not an error")
check(grid.GetOutputInformation(0).Get(vtkAlgorithm.ABORTED()) == 1, "the output information says aborted")
check(len([p for p in seen if 0.2 <= p < 1.0]) <= 1, "the run stops at the first report after the abort: %s" % seen)
grid.SetAbortExecute(0)  # VTK 9.2 leaves the flag set; clearing it modifies the filter
grid.SetRadius(0.004)
grid.Update()
check(grid.GetOutput().GetNumberOfPoints() == full, "a run after the abort gives the full sampling again")
check(grid.GetSdfBuilds() == 1, "one field for all three runs")

exit_on_failures()
print("volume grid sampler plugin test passed")

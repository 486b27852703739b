"""pvpython: load the built Leaven plugin and check the Volume Blue Noise Sampler proxy.

- Radius defaults to 0 (automatic) on a source that has not run yet and to
  0.02 of the prepared box's longest side once its bounds are known
  (vtkSMLeavenLengthDomain, also after Scale and NormalizeMesh);
- VolumeBlueNoiseSampler(Input=Sphere(...)) gives a plausible count of
  particles, no two closer than 2r, every one inside the ball with clearance r,
  and the output does not depend on the thread count;
- changing only sampling parameters does not rebuild the signed distance
  field (the SdfBuilds field record stays at 1);
- an obstacle connected through the proxy's Obstacles input is avoided;
- every property of the XML has a <Documentation>, and its default equals the
  C++ default (read from a fresh leaven.vtkVolumeBlueNoiseSampler, whose
  defaults are the core's); enumeration entries match the C++ constants;
  advanced properties are advanced; the filter sits in the Leaven menu;
- progress events rise to 1 and an abort leaves an empty output without error.

Usage: pvpython TestVolumeBlueNoiseSamplerPlugin.py <path to Leaven.so>
"""

import sys

import numpy as np
from paraview import servermanager
from paraview.simple import Delete, LoadPlugin, Sphere
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkCommand
from vtkmodules.vtkCommonExecutionModel import vtkAlgorithm
from vtkmodules.vtkFiltersSources import vtkSphereSource

import leaven
from LeavenProxyChecks import field, nearest_neighbour

from LeavenTestChecks import check, exit_on_failures  # noqa: E402


plugin = sys.argv[1]
LoadPlugin(plugin, remote=False, ns=globals())
check("VolumeBlueNoiseSampler" in globals(), "LoadPlugin must define VolumeBlueNoiseSampler()")

# --- a sphere: count, spacing, clearance -------------------------------------------
R, centre = 2.0, np.array([1.0, -2.0, 3.0])
sphere = Sphere(Radius=R, Center=list(centre), ThetaResolution=48, PhiResolution=24)
automatic = VolumeBlueNoiseSampler(Input=sphere)  # noqa: F821 (defined by LoadPlugin)
# The sphere has not run, so its bounds are not known yet: the length domain
# (vtkSMLeavenLengthDomain) leaves Radius at 0 = automatic, which the filter
# resolves to 0.02 of the prepared mesh's longest side when it runs.
check(automatic.Radius == 0.0, "Radius default on a source that has not run: %s (0 = automatic)" % automatic.Radius)
automatic.Density = 2.0
automatic.UpdatePipeline()
resolved = field(servermanager.Fetch(automatic), "Radius")
check(abs(resolved - 0.02 * 2.0 * R) < 1e-6 * R, "automatic Radius resolved to 0.02 of the longest side: %s" % resolved)
Delete(automatic)
del automatic
# Once the input's bounds are known, a new proxy shows the real length (what the
# GUI does: its sources run before a filter can be applied to them), and the
# domain follows the preparation: Scale stretches the prepared box, NormalizeMesh
# makes the longest side 1.
sampler = VolumeBlueNoiseSampler(Input=sphere)  # noqa: F821
check(abs(sampler.Radius - 0.02 * 2.0 * R) < 1e-9 * R, "Radius default from the bounds: %s" % sampler.Radius)
radius_property = sampler.GetProperty("Radius").SMProperty
sampler.Scale = [1.0, 1.0, 3.0]
radius_property.ResetToDomainDefaults()
check(abs(sampler.Radius - 0.02 * 3 * 2.0 * R) < 1e-9 * R, "Radius default with Scale 1 1 3: %s" % sampler.Radius)
sampler.NormalizeMesh = 1
radius_property.ResetToDomainDefaults()
check(abs(sampler.Radius - 0.02 * 3) < 1e-9, "Radius default normalised with Scale 1 1 3: %s" % sampler.Radius)
sampler.Scale = [1.0, 1.0, 1.0]
radius_property.ResetToDomainDefaults()
check(abs(sampler.Radius - 0.02) < 1e-9, "Radius default normalised: %s (the paper's 0.02)" % sampler.Radius)
domain = radius_property.FindDomain("vtkSMLeavenLengthDomain")
check(domain is not None and domain.GetMinimumExists(0) and domain.GetMinimum(0) == 0.0 and
      abs(domain.GetMaximum(0) - 0.02) < 1e-9, "Radius range [0, 0.02 * longest prepared side]")
r = 0.04
sampler.NormalizeMesh = 1  # the paper's workflow: r relative to the longest side
sampler.Radius = r
sampler.SurfaceClearance = 1.0
sampler.Density = 10.0
sampler.Trials = 10
sampler.Seed = 2
sampler.Maximal = 1
sampler.OutputFrame = "Input Units"
sampler.NumberOfThreads = 2
sampler.UpdatePipeline()
out = servermanager.Fetch(sampler)
n = out.GetNumberOfPoints()
# Normalised: a ball of radius 0.5 less r, 0.38 / (2r)^3 = 740 simple cubic cells;
# a maximal random packing at 2r holds roughly 0.7 to 1.1 times that.
check(500 < n < 850, "particle count %d" % n)
points = vtk_to_numpy(out.GetPoints().GetData())
radius_array = out.GetPointData().GetArray("Radius")
check(radius_array is not None and radius_array.GetNumberOfTuples() == n, "Radius array")
# Input units: the longest bounding-box side is the diameter 4 (the poles are vertices).
scale = 2.0 * R
check(radius_array is not None and abs(radius_array.GetValue(0) - r * scale) < 1e-5,
      "Radius in input units should be r * 4, got %s" % (radius_array.GetValue(0) if radius_array else None))
nn = nearest_neighbour(points)
check(nn >= 2 * r * scale * (1 - 1e-9), "nearest neighbour %g below 2r = %g" % (nn, 2 * r * scale))
distance_from_centre = np.linalg.norm(points - centre, axis=1)
check(distance_from_centre.max() <= R - r * scale + 1e-9,
      "particles poke out of the ball: |p - c| up to %g > R - r = %g" % (distance_from_centre.max(), R - r * scale))
check(field(out, "Particles") == n, "Particles field")
check(field(out, "Seed") == 2 and field(out, "Trials") == 10 and field(out, "Maximal") == 1, "parameters recorded")
check(field(out, "OutputFrame") == "InputUnits", "OutputFrame field")
check(field(out, "AfterFill") == n and 0 < field(out, "AfterTrials") <= n, "trial and fill counts")
check(field(out, "LatticeRatio") > 0.5, "lattice ratio %s" % field(out, "LatticeRatio"))
check(field(out, "SdfBuilds") == 1 and field(out, "SdfRebuilt") == 1, "one field built")

sampler.NumberOfThreads = 1
sampler.UpdatePipeline()
again = vtk_to_numpy(servermanager.Fetch(sampler).GetPoints().GetData())
check(again.shape == points.shape and np.array_equal(again, points), "thread count must not change the output")

# --- sampling parameters only: the field is reused -----------------------------------
for name, value in (("Radius", 0.05), ("Seed", 5), ("Density", 4.0), ("Trials", 3), ("SurfaceClearance", 0.5),
                    ("Maximal", 0), ("Relax", 1), ("RelaxIterations", 2), ("ComputeDensityStatistics", 1),
                    ("RestDensity", 998.0),
                    ("Invert", 1), ("BoxPadding", 2.0), ("OutputFrame", "Prepared")):
    setattr(sampler, name, value)
    sampler.UpdatePipeline()
    data = servermanager.Fetch(sampler)
    check(data.GetNumberOfPoints() > 100, "%s = %s: %d particles" % (name, value, data.GetNumberOfPoints()))
    check(field(data, "SdfBuilds") == 1 and field(data, "SdfRebuilt") == 0,
          "%s = %s must not rebuild the field (SdfBuilds %s)" % (name, value, field(data, "SdfBuilds")))
sampler.SdfTolerance = 0.002
sampler.UpdatePipeline()
check(field(servermanager.Fetch(sampler), "SdfBuilds") == 2, "a field option rebuilds the field")

# --- an obstacle through the proxy ------------------------------------------------
for name, value in (("Radius", 0.04), ("Invert", 0), ("Relax", 0), ("Maximal", 1), ("SurfaceClearance", 1.0)):
    setattr(sampler, name, value)
ball = Sphere(Radius=0.8, Center=list(centre), ThetaResolution=32, PhiResolution=16)
sampler.Obstacles = [ball]
sampler.UpdatePipeline()
data = servermanager.Fetch(sampler)
prepared = vtk_to_numpy(data.GetPoints().GetData())
check(field(data, "Obstacles") == 1, "one obstacle recorded")
# Normalised, the ball has radius 0.2 at the origin (inscribed polygon: >= 0.195).
check(np.all(np.linalg.norm(prepared, axis=1) >= 0.195 + r - 1e-9), "no particle within r of the obstacle")
check(len(prepared) < n - 30, "the obstacle removed particles (%d left of %d)" % (len(prepared), n))
check(nearest_neighbour(prepared) >= 2 * r * (1 - 1e-9), "spacing 2r with the obstacle")
sampler.Obstacles = []
sampler.UpdatePipeline()
check(servermanager.Fetch(sampler).GetNumberOfPoints() > len(prepared), "removing the obstacle restores particles")

# --- XML defaults == C++ defaults; documentation; domains --------------------------
fresh_proxy = VolumeBlueNoiseSampler(Input=sphere)  # noqa: F821
fresh_vtk = leaven.vtkVolumeBlueNoiseSampler()
names = [p for p in fresh_proxy.ListProperties() if p not in ("Input", "Obstacles")]
expected = {"Radius", "Density", "Trials", "Seed", "SurfaceClearance", "Invert", "BoxPadding", "Maximal",
            "Relax", "RelaxIterations", "ComputeDensityStatistics", "RestDensity", "NormalizeMesh", "Scale",
            "OutputFrame",
            "SdfTolerance", "SdfMaximumDepth", "SdfMaximumDegree", "MaximumParticles", "NumberOfThreads"}
check(set(names) == expected, "property set differs: %s" % sorted(set(names) ^ expected))
advanced_names = {"Density", "Trials", "Seed", "SdfTolerance", "SdfMaximumDepth",
                  "SdfMaximumDegree", "MaximumParticles", "NumberOfThreads"}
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
    domains = smprop.NewDomainIterator()
    domains.Begin()
    check(not domains.IsAtEnd(), "%s needs a domain" % name)
for name in ("Input", "Obstacles"):
    check(fresh_proxy.GetProperty(name).SMProperty.GetDocumentation() is not None, "%s needs a <Documentation>" % name)
check(hasattr(fresh_vtk, "RemoveAllObstacles"), "the Obstacles clean command exists")
# Core defaults reach the class (VolumeBlueNoiseOptions{}, SdfOptions{} and kBlueNoiseFieldTolerance;
# Radius 0 = automatic, OutputFrame 1 = input units).
core_defaults = {"Radius": 0.0, "Density": 10.0, "Trials": 10, "Seed": 0, "SurfaceClearance": 1.0, "Invert": 0,
                 "BoxPadding": 1.0, "Maximal": 1, "Relax": 0, "RelaxIterations": 20,
                 "ComputeDensityStatistics": 0, "RestDensity": 0.0,
                 "SdfTolerance": 1e-2, "SdfMaximumDepth": 10, "SdfMaximumDegree": 6,
                 "MaximumParticles": 250000000, "NumberOfThreads": 0, "OutputFrame": 1}
for name, value in core_defaults.items():
    check(getattr(fresh_vtk, "Get" + name)() == value,
          "%s: C++ default %s, core default %s" % (name, getattr(fresh_vtk, "Get" + name)(), value))


def enumeration(name):
    domain = fresh_proxy.GetProperty(name).SMProperty.FindDomain("vtkSMEnumerationDomain")
    return {domain.GetEntryText(i): domain.GetEntryValue(i) for i in range(domain.GetNumberOfEntries())}


V = leaven.vtkVolumeBlueNoiseSampler
check(enumeration("OutputFrame") == {"Prepared": V.PREPARED, "Input Units": V.INPUT_UNITS},
      "OutputFrame entries: %s" % enumeration("OutputFrame"))
hints = fresh_proxy.SMProxy.GetHints()
menu = hints.FindNestedElementByName("ShowInMenu") if hints else None
check(menu is not None and menu.GetAttribute("category") == "Leaven", "the filter belongs in the Leaven menu")
check(fresh_proxy.SMProxy.GetDocumentation().GetDescription().strip() != "", "proxy documentation")

# --- progress and abort on the VTK class --------------------------------------------
source = vtkSphereSource()
source.SetThetaResolution(48)
source.SetPhiResolution(24)
noise = V()
noise.SetInputConnection(source.GetOutputPort())
noise.SetRadius(0.012)
errors = []
noise.AddObserver(vtkCommand.ErrorEvent, lambda obj, event: errors.append(event))
progress = []
tag = noise.AddObserver(vtkCommand.ProgressEvent, lambda obj, event: progress.append(obj.GetProgress()))
noise.Update()
noise.RemoveObserver(tag)
full = noise.GetOutput().GetNumberOfPoints()
check(full > 20000, "a fine sampling expected, got %d" % full)
check(len(set(p for p in progress if 0.0 < p < 1.0)) >= 3, "intermediate progress values: %s" % progress[:10])
check(all(a <= b for a, b in zip(progress, progress[1:])), "progress must not decrease")
check(progress and progress[-1] == 1.0, "progress must end at 1")
seen = []


def abort_midway(obj, event):
    seen.append(obj.GetProgress())
    if obj.GetProgress() >= 0.2:
        obj.SetAbortExecute(1)


noise.SetSeed(1)  # a new run, the field is cached: the abort comes during sampling
tag = noise.AddObserver(vtkCommand.ProgressEvent, abort_midway)
noise.Update()
noise.RemoveObserver(tag)
check(noise.GetOutput().GetNumberOfPoints() == 0, "an aborted run leaves an empty output")
check(not errors, "an abort is not an error")
check(noise.GetOutputInformation(0).Get(vtkAlgorithm.ABORTED()) == 1, "the output information says aborted")
check(len([p for p in seen if 0.2 <= p < 1.0]) <= 1, "the run stops at the first report after the abort: %s" % seen)
noise.SetAbortExecute(0)
noise.SetSeed(0)
noise.Update()
check(noise.GetOutput().GetNumberOfPoints() == full, "a run after the abort gives the full sampling again")
check(noise.GetSdfBuilds() == 1, "one field for all three runs")

exit_on_failures()
print("volume blue noise sampler plugin test passed: %d particles" % n)

"""pvpython: load the built Leaven plugin and use Signed Distance Field through paraview.simple.

- SignedDistanceField(Input=Sphere(...)) in input units gives an image of cubic
  cells over the padded box whose SignedDistance is the sphere's analytic
  signed distance (negative inside) and whose Gradient has unit length;
- the field data records the field's size and cost;
- changing Resolution or Invert resamples without rebuilding the field
  (SdfBuilds stays 1), changing Tolerance rebuilds it;
- a Contour of the output at 0 lies on the sphere;
- the proxy has exactly the expected properties, NumberOfThreads alone is
  advanced, the enumeration matches the C++ constants, and the hints show a
  slice and keep the mesh visible (defaults and documentation are checked by
  LeavenProxyChecks, as for every Leaven filter).

Usage: pvpython TestSignedDistanceFieldPlugin.py <path to Leaven.so>
"""

import math
import sys

import numpy as np
from paraview import servermanager
from paraview.simple import Contour, LoadPlugin, Sphere
from vtkmodules.util.numpy_support import vtk_to_numpy

import leaven
from LeavenProxyChecks import advanced_properties, check_proxy, field

from LeavenTestChecks import check, exit_on_failures  # noqa: E402


def image_points(image):
    nx, ny, nz = image.GetDimensions()
    k, j, i = np.meshgrid(np.arange(nz), np.arange(ny), np.arange(nx), indexing="ij")
    ijk = np.stack([i.ravel(), j.ravel(), k.ravel()], axis=1)
    return np.array(image.GetOrigin()) + ijk * np.array(image.GetSpacing())


LoadPlugin(sys.argv[1], remote=False, ns=globals())
check("SignedDistanceField" in globals(), "LoadPlugin must define SignedDistanceField()")

centre = np.array([1.0, 0.0, -3.0])
radius = 2.0  # longest side 4: a prepared length is a quarter of an input one
sphere = Sphere(Radius=radius, Center=list(centre), ThetaResolution=64, PhiResolution=32)
sdf = SignedDistanceField(Input=sphere, Resolution=24, OutputFrame="Input Units",  # noqa: F821
                          NumberOfThreads=2)
sdf.UpdatePipeline()
image = servermanager.Fetch(sdf)
check(image.IsA("vtkImageData"), "the output is a vtkImageData, not %s" % image.GetClassName())
check(image.GetDimensions() == (25, 25, 25), "dimensions %s" % (image.GetDimensions(),))
spacing = np.array(image.GetSpacing())
# Padded box side 1.2 in the prepared frame: 24 cells of 0.05, i.e. 0.2 input units.
check(np.allclose(spacing, 0.2, rtol=0, atol=1e-9), "isotropic spacing 0.2, got %s" % spacing)
check(np.allclose(image.GetOrigin(), centre - 2.4, rtol=0, atol=1e-6), "origin %s" % (image.GetOrigin(),))
check(tuple(sdf.GetDataInformation().GetExtent()) == (0, 24, 0, 24, 0, 24),
      "data information extent %s" % (sdf.GetDataInformation().GetExtent(),))

points = image_points(image)
values = vtk_to_numpy(image.GetPointData().GetArray("SignedDistance"))
gradients = vtk_to_numpy(image.GetPointData().GetArray("Gradient"))
check(values.shape == (25 ** 3,) and gradients.shape == (25 ** 3, 3), "array shapes %s %s" % (values.shape, gradients.shape))
offsets = points - centre
rho = np.linalg.norm(offsets, axis=1)
analytic = rho - radius
# Facets within 8e-3 of the sphere; the field within twice its target error
# (1e-3 of the diagonal plus 0.05 of the distance), in input units (x 4).
allowance = 8e-3 + 2.0 * (1e-3 * math.sqrt(3.0) * 4.0 + 0.05 * np.abs(analytic))
error = np.abs(values - analytic)
check(np.all(error <= allowance), "values off the analytic distance by up to %g" % error.max())
inner = np.argmin(rho)
check(values[inner] < -1.5, "the centre is inside at about -2, got %g" % values[inner])
check(values[np.argmax(rho)] > 1.5, "the corners are outside")
# Unit gradients near the surface (within 0.4, a tenth of the longest side),
# where the field is accurate; looser further out, away from the centre.
norms = np.linalg.norm(gradients, axis=1)
cosines = np.sum(gradients * offsets, axis=1) / np.maximum(norms * rho, 1e-300)
for where, band, (low, high), cosine in ((np.abs(analytic) < 0.4, "near the surface", (0.9, 1.1), 0.95),
                                          (np.abs(analytic) >= 0.4, "further out", (0.75, 1.25), 0.9)):
    where &= rho > 0.6
    check(norms[where].min() > low and norms[where].max() < high,
          "gradient length %s in [%g, %g]" % (band, norms[where].min(), norms[where].max()))
    check(cosines[where].min() > cosine, "gradient direction %s off the radial one (cosine %g)"
          % (band, cosines[where].min()))
check(sdf.PointData["SignedDistance"].GetRange()[0] < 0 < sdf.PointData["SignedDistance"].GetRange()[1],
      "paraview.simple sees the SignedDistance range")

for name in ("SdfLeaves", "SdfCoefficients", "SdfBytes", "SdfBuildSeconds", "SdfSuspectTriangles", "SdfBuilds"):
    check(field(image, name) is not None, "field data %s" % name)
check(field(image, "SdfLeaves") >= 1, "SdfLeaves")
histogram = image.GetFieldData().GetArray("SdfDegreeHistogram")
check(histogram is not None and sum(histogram.GetValue(i) for i in range(histogram.GetNumberOfTuples()))
      == field(image, "SdfLeaves"), "the degree histogram sums to the leaf count")
check(field(image, "SdfSignMethod") == "PseudoNormal", "sign method %s" % field(image, "SdfSignMethod"))
check(field(image, "DistanceUnit") == "InputUnits", "distances in input units")
check(field(image, "SdfBuilds") == 1, "one build")

# Resolution and Invert resample the cached field.
sdf.Resolution = 16
sdf.UpdatePipeline()
coarse = servermanager.Fetch(sdf)
check(coarse.GetDimensions() == (17, 17, 17), "Resolution 16: dimensions %s" % (coarse.GetDimensions(),))
check(field(coarse, "SdfBuilds") == 1 and field(coarse, "SdfRebuilt") == 0, "a resolution change must not rebuild")
sdf.Invert = 1
sdf.UpdatePipeline()
inverted = servermanager.Fetch(sdf)
check(np.array_equal(vtk_to_numpy(inverted.GetPointData().GetArray("SignedDistance")),
                     -vtk_to_numpy(coarse.GetPointData().GetArray("SignedDistance"))),
      "Invert negates the values")
check(field(inverted, "SdfBuilds") == 1, "Invert must not rebuild")
sdf.Invert = 0
sdf.Tolerance = 5e-3
sdf.UpdatePipeline()
check(field(servermanager.Fetch(sdf), "SdfBuilds") == 2, "a tolerance change rebuilds")

# Downstream: the zero contour lies on the sphere.
sdf.Resolution = 32
contour = Contour(Input=sdf, ContourBy=["POINTS", "SignedDistance"], Isosurfaces=[0.0])
contour.UpdatePipeline()
surface = servermanager.Fetch(contour)
check(surface.GetNumberOfPoints() > 500, "contour points: %d" % surface.GetNumberOfPoints())
if surface.GetNumberOfPoints() > 0:
    on = np.linalg.norm(vtk_to_numpy(surface.GetPoints().GetData()) - centre, axis=1)
    check(np.abs(on - radius).max() < 0.04, "the zero contour strays %g from the sphere" % np.abs(on - radius).max())

# The proxy: properties, advanced ones, enumeration, hints (defaults via LeavenProxyChecks).
fresh = SignedDistanceField(Input=sphere)  # noqa: F821
names = check_proxy(fresh.SMProxy, leaven.vtkSignedDistanceField(), check, "SignedDistanceField")
expected = {"Resolution", "Invert", "Tolerance", "MaximumDepth", "MaximumDegree", "Padding",
            "NormalizeMesh", "Scale", "OutputFrame", "NumberOfThreads"}
check(names == expected, "property set differs: %s" % sorted(names ^ expected))
check(advanced_properties(fresh.SMProxy) == {"NumberOfThreads"},
      "advanced properties: %s" % sorted(advanced_properties(fresh.SMProxy)))
domain = fresh.GetProperty("OutputFrame").SMProperty.FindDomain("vtkSMEnumerationDomain")
entries = {domain.GetEntryText(i): domain.GetEntryValue(i) for i in range(domain.GetNumberOfEntries())}
check(entries == {"Prepared": leaven.vtkSignedDistanceField.PREPARED,
                  "Input Units": leaven.vtkSignedDistanceField.INPUT_UNITS}, "OutputFrame entries %s" % entries)
check(fresh.GetProperty("Input").SMProperty.GetDocumentation() is not None, "Input needs a <Documentation>")
hints = fresh.SMProxy.GetHints()
representation = hints.FindNestedElementByName("RepresentationType") if hints else None
check(representation is not None and representation.GetAttribute("type") == "Slice", "shown as a slice")
visibility = hints.FindNestedElementByName("Visibility") if hints else None
check(visibility is not None and visibility.GetAttribute("replace_input") == "0", "the mesh stays visible")

exit_on_failures()
print("signed distance field plugin test passed: %d leaves, max error %.3g" % (field(image, "SdfLeaves"), error.max()))

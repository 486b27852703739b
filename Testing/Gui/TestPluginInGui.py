"""The ParaView GUI (paraview --script, under xvfb-run) with PV_PLUGIN_PATH set
to the built plugin. Checks, as a user of the GUI meets them:

- the plugin auto-loads and its filters are declared for the Leaven menu;
- a length's default is a real number once the input has run (0.02 of the
  longest side, in the input's units);
- each sampler, applied with its defaults to a mesh (a sphere off the origin,
  of diameter 4), shows as spheres (Point Gaussian, shader Sphere, scaled by the
  point array Spacing, GaussianRadius 0.5, no scale function), coloured as the
  plugin's display defaults say (surface: Normals Z; grid: SignedDistance; blue
  noise: Volume), with the camera moved so that the whole output is in view;
- Sampling Quality on the blue-noise particles shows them as the same spheres,
  coloured by SpacingRatio;
- the Signed Distance Field is coloured by SignedDistance with Cool to Warm on
  a range symmetric about 0 ([-m, m], m the largest |value|), kept (automatic
  rescale Never), also when particles coloured by SignedDistance are shown
  later (the map is shared by array name);
- one screenshot per output, written to LEAVEN_GUI_OUTPUT (the build's
  Testing/Temporary) as LeavenGui<Filter>.png.

Prints LEAVEN-GUI-OK on success (the GUI's exit code does not reflect script
errors; ctest matches the text).
"""

import os

from paraview import servermanager
from vtkmodules.vtkRenderingCore import vtkCoordinate

import paraview.simple as simple

problems = []


def check(condition, message):
    if not condition:
        problems.append(message)


def in_menu(xml_name):
    definition = servermanager.ProxyManager().GetProxyDefinitionManager().GetProxyDefinition("filters", xml_name)
    hints = definition.FindNestedElementByName("Hints") if definition else None
    menu = hints.FindNestedElementByName("ShowInMenu") if hints else None
    return menu is not None and menu.GetAttribute("category") == "Leaven"


def corners(bounds):
    return [(bounds[i], bounds[2 + j], bounds[4 + k]) for i in (0, 1) for j in (0, 1) for k in (0, 1)]


def in_view(view, bounds):
    """Whether every corner of the bounds projects inside the viewport."""
    renderer = view.GetRenderer()
    width, height = view.ViewSize
    coordinate = vtkCoordinate()
    coordinate.SetCoordinateSystemToWorld()
    for corner in corners(bounds):
        coordinate.SetValue(*corner)
        x, y = coordinate.GetComputedDoubleDisplayValue(renderer)
        if not (0 <= x <= width and 0 <= y <= height):
            return False
    return True


def look_away(view):
    """A camera that shows none of the output: close to one far-off point."""
    view.CameraFocalPoint = [40.0, 40.0, 40.0]
    view.CameraPosition = [40.0, 40.0, 41.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    simple.Render(view)


def check_spheres(name, display, colour):
    check(display.Representation == "Point Gaussian", "%s shows as %s" % (name, display.Representation))
    check(display.ShaderPreset == "Sphere", "%s shader %s" % (name, display.ShaderPreset))
    check(display.ScaleByArray == 1, "%s: ScaleByArray off" % name)
    check(list(display.SetScaleArray) == ["POINTS", "Spacing"], "%s scale array %s" % (name, list(display.SetScaleArray)))
    check(display.UseScaleFunction == 0, "%s: scale function on" % name)
    check(display.GaussianRadius == 0.5, "%s GaussianRadius %s" % (name, display.GaussianRadius))
    colour_array = list(display.ColorArrayName)
    if colour is None:
        check(colour_array[1] in ("", None), "%s should be a solid colour, is coloured by %s" % (name, colour_array))
    else:
        check(colour_array == ["POINTS", colour[0]], "%s coloured by %s, not %s" % (name, colour_array, colour[0]))
        lut = display.LookupTable
        if colour[1] is not None and lut is not None:
            check(lut.VectorMode == "Component" and lut.VectorComponent == colour[1],
                  "%s colour component %s %s" % (name, lut.VectorMode, lut.VectorComponent))


def screenshot(view, name):
    directory = os.environ.get("LEAVEN_GUI_OUTPUT", "")
    if directory:
        path = os.path.join(directory, "LeavenGui%s.png" % name)
        simple.SaveScreenshot(path, view, ImageResolution=[800, 600])
        check(os.path.getsize(path) > 10000, "%s: screenshot %s is almost empty" % (name, path))


view = simple.GetActiveViewOrCreate("RenderView")
n = 0
if not hasattr(simple, "SurfaceSampler"):
    problems.append("the plugin was not auto-loaded")
else:
    for xml_name in ("LeavenSurfaceSampler", "LeavenVolumeGridSampler", "LeavenVolumeBlueNoiseSampler",
                     "LeavenSignedDistanceField"):
        check(in_menu(xml_name), "%s is not in the Leaven menu" % xml_name)

    # The mesh, shown (and so run) first, as in the GUI: a filter is applied to a source that ran.
    mesh = simple.Sphere(Radius=2.0, Center=[1.0, -2.0, 3.0], ThetaResolution=48, PhiResolution=24)
    simple.Show(mesh, view)
    simple.Render(view)
    longest = 4.0  # the diameter: the poles are vertices

    samplers = (
        ("SurfaceSampler", "MinimumDistance", ("Normals", 2)),
        ("VolumeGridSampler", "Radius", ("SignedDistance", None)),
        ("VolumeBlueNoiseSampler", "Radius", ("Volume", None)),
    )
    shown = []
    for name, length, colour in samplers:
        sampler = getattr(simple, name)(Input=mesh)
        if name == "VolumeGridSampler":
            sampler.ComputeSignedDistance = 1  # the array it is coloured by, computed on request
        value = getattr(sampler, length)
        check(abs(value - 0.02 * longest) < 1e-9, "%s %s default %s, expected 0.02 * %s" % (name, length, value, longest))
        look_away(view)
        display = simple.Show(sampler, view)
        simple.Render(view)
        count = sampler.GetDataInformation().GetNumberOfPoints()
        check(count > 500, "%s: %d particles" % (name, count))
        n += count
        check_spheres(name, display, colour)
        bounds = sampler.GetDataInformation().GetBounds()
        check(in_view(view, bounds), "%s: the camera does not show all the particles" % name)
        simple.Hide(mesh, view)
        for other in shown:
            simple.Hide(other, view)
        simple.Render(view)
        screenshot(view, name)
        shown.append(sampler)

    # Sampling Quality on the blue noise: the same spheres, coloured by its measurement.
    quality = simple.SamplingQuality(Input=shown[-1])
    quality_display = simple.Show(quality, view)
    simple.Hide(shown[-1], view)
    simple.Render(view)
    check_spheres("SamplingQuality", quality_display, ("SpacingRatio", None))
    ratio = quality.PointData["SpacingRatio"].GetRange()
    check(ratio[0] >= 1.0 - 1e-6, "SpacingRatio below 1: %s" % (ratio,))
    screenshot(view, "SamplingQuality")
    simple.Hide(quality, view)

    # The signed distance field: a slice coloured by SignedDistance, diverging and centred on 0.
    field = simple.SignedDistanceField(Input=mesh, Resolution=24)
    for other in shown:
        simple.Hide(other, view)
    display = simple.Show(field, view)
    simple.Show(mesh, view)
    simple.Render(view)
    check(display.Representation == "Slice", "Signed Distance Field shows as %s, not as a slice" % display.Representation)
    check(list(display.ColorArrayName) == ["POINTS", "SignedDistance"],
          "Signed Distance Field coloured by %s" % list(display.ColorArrayName))
    check(field.GetDataInformation().GetNumberOfPoints() == 25 ** 3,
          "Signed Distance Field has %d points" % field.GetDataInformation().GetNumberOfPoints())
    distance = field.PointData["SignedDistance"].GetRange()
    m = max(abs(distance[0]), abs(distance[1]))
    lut = simple.GetColorTransferFunction("SignedDistance")
    points = list(lut.RGBPoints)
    check(abs(points[0] + m) < 1e-6 * m and abs(points[-4] - m) < 1e-6 * m,
          "SignedDistance colour range [%s, %s], expected [-%s, %s]" % (points[0], points[-4], m, m))
    check(lut.AutomaticRescaleRangeMode == "Never", "SignedDistance range rescales: %s" % lut.AutomaticRescaleRangeMode)
    # Cool to Warm: blue at the low end, red at the high end, white-ish in the middle.
    check(points[1] < points[3] and points[-3] > points[-1], "SignedDistance map is not Cool to Warm: %s" % points)
    view.ResetCamera()
    simple.Render(view)
    screenshot(view, "SignedDistanceField")

    # The map is shared by name: particles coloured by SignedDistance shown
    # afterwards use it as it is, centred.
    later = simple.VolumeGridSampler(Input=mesh, Lattice="Face Centered Cubic", ComputeSignedDistance=1)
    later_display = simple.Show(later, view)
    simple.Render(view)
    check(list(later_display.ColorArrayName) == ["POINTS", "SignedDistance"], "a later grid sampling's colour")
    points = list(lut.RGBPoints)
    check(abs(points[0] + m) < 1e-6 * m and abs(points[-4] - m) < 1e-6 * m,
          "a later grid sampling changed the centred range to [%s, %s]" % (points[0], points[-4]))

if problems:
    print("LEAVEN-GUI-FAILED: " + "; ".join(problems))
else:
    print("LEAVEN-GUI-OK %d particles" % n)

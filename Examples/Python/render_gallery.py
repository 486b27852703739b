"""Render the README's pictures: each Leaven filter, with its defaults, on a real mesh.

Run with pvbatch under an X server (xvfb-run without one):

    pvbatch render_gallery.py --plugin <Leaven.so> --output docs/images [--meshes data.tar.gz]

The meshes are CGAL's sample meshes from Debian's libcgal-demo package
(/usr/share/doc/libcgal-dev/data.tar.gz): the armadillo and the bunny, both
closed. Writes surface.png (surface samples), grid-cut.png and
bluenoise-cut.png (volume samplings cut in half to show the inside) and
sdf-slice.png (a slice through the signed distance field), and prints the
particle counts and times.
"""

import argparse
import os
import sys
import tarfile
import tempfile

from paraview import servermanager
from paraview.simple import (Clip, ColorBy, CreateView, Delete, GetColorTransferFunction, Hide, LoadPlugin,
                             OpenDataFile, PVTrivialProducer, SaveScreenshot, Show, Text)

MESHES = "/usr/share/doc/libcgal-dev/data.tar.gz"


def extract(archive, names, folder):
    """Extracts data/meshes/<name> for each name into folder; returns the paths."""
    paths = {}
    with tarfile.open(archive) as tar:
        for name in names:
            member = tar.getmember("data/meshes/" + name)
            member.name = name
            tar.extract(member, folder)
            paths[name] = os.path.join(folder, name)
    return paths


def read_off(path):
    """An OFF file (which ParaView has no reader for) as a polydata source."""
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData

    with open(path) as f:
        words = f.read().split()
    if words[0] != "OFF":
        sys.exit("%s is not an OFF file" % path)
    nv, nf = int(words[1]), int(words[2])
    at = 4
    points = vtkPoints()
    points.SetDataTypeToDouble()
    for _ in range(nv):
        points.InsertNextPoint(float(words[at]), float(words[at + 1]), float(words[at + 2]))
        at += 3
    polys = vtkCellArray()
    for _ in range(nf):
        k = int(words[at])
        polys.InsertNextCell(k, [int(w) for w in words[at + 1:at + 1 + k]])
        at += 1 + k
    mesh = vtkPolyData()
    mesh.SetPoints(points)
    mesh.SetPolys(polys)
    source = PVTrivialProducer()
    source.GetClientSideObject().SetOutput(mesh)
    return source


def new_view():
    view = CreateView("RenderView")
    view.ViewSize = [800, 600]
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.BackgroundColorMode = "Gradient"
    view.Background2 = [0.05, 0.06, 0.10]
    view.Background = [0.28, 0.30, 0.36]
    return view


def show_mesh(mesh, view, opacity):
    surface = Show(mesh, view)
    surface.Representation = "Surface"
    surface.ColorArrayName = ["POINTS", ""]
    surface.AmbientColor = surface.DiffuseColor = [0.85, 0.85, 0.88]
    surface.Opacity = opacity
    return surface


def show_particles(source, view, array, component=None, preset="Viridis (matplotlib)"):
    """Spheres of diameter Spacing, so that particles at the minimum distance touch."""
    particles = Show(source, view)
    particles.SetRepresentationType("Point Gaussian")
    particles.ShaderPreset = "Sphere"
    particles.ScaleByArray = 1
    particles.SetScaleArray = ["POINTS", "Spacing"]
    particles.UseScaleFunction = 0
    particles.GaussianRadius = 0.5
    if component is None:
        ColorBy(particles, ("POINTS", array))
    else:
        ColorBy(particles, ("POINTS", array, component))
    GetColorTransferFunction(array).ApplyPreset(preset, True)
    particles.RescaleTransferFunctionToDataRange(False, True)
    return particles


def caption(view, text):
    label = Show(Text(Text=text), view)
    label.WindowLocation = "Upper Left Corner"
    label.FontSize = 15
    label.Justification = "Left"
    label.Color = [0.95, 0.95, 0.95]


def save(view, folder, name, elevation, azimuth, zoom=1.2):
    view.ResetCamera()
    camera = view.GetActiveCamera()
    camera.Elevation(elevation)
    camera.Azimuth(azimuth)
    view.ResetCamera()
    camera.Zoom(zoom)
    path = os.path.join(folder, name)
    SaveScreenshot(path, view, ImageResolution=[800, 600])
    print("wrote", path)


def field(source, name):
    fd = servermanager.Fetch(source).GetFieldData()
    array = fd.GetAbstractArray(name)
    return array.GetValue(0) if array is not None else None


def summary(source, what):
    data = servermanager.Fetch(source)
    n = data.GetNumberOfPoints()
    spacing = data.GetPointData().GetArray("Spacing").GetValue(0) if n else 0.0
    print("%-34s %9d particles, spacing %.4g" % (what, n, spacing))
    return n, spacing


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--plugin", required=True, help="path to the built Leaven.so")
    parser.add_argument("--output", default="docs/images", help="folder for the PNG files")
    parser.add_argument("--meshes", default=MESHES, help="libcgal-demo's data.tar.gz")
    args = parser.parse_args()
    if not os.path.isfile(args.meshes):
        sys.exit("no mesh archive at %s: install libcgal-demo (scripts/install-deps.sh)" % args.meshes)
    os.makedirs(args.output, exist_ok=True)
    LoadPlugin(args.plugin, remote=False, ns=globals())

    folder = tempfile.mkdtemp(prefix="leaven-gallery-")
    paths = extract(args.meshes, ["armadillo.off", "bunny00.off"], folder)
    armadillo = read_off(paths["armadillo.off"])
    bunny = read_off(paths["bunny00.off"])

    # Surface Sampler, defaults: d = 0.02 of the longest side, in the mesh's units.
    view = new_view()
    surface = SurfaceSampler(Input=armadillo)  # noqa: F821 (defined by LoadPlugin)
    n, d = summary(surface, "surface, armadillo (defaults)")
    show_mesh(armadillo, view, 0.25)
    show_particles(surface, view, "Normals", "Y")
    caption(view, "Surface Sampler (boundary particles)\narmadillo, %d samples, d = %.3g" % (n, d))
    save(view, args.output, "surface.png", 10, 200)

    # Volume Grid Sampler, defaults, cut in half.
    view = new_view()
    grid = VolumeGridSampler(Input=bunny, Lattice="Face Centered Cubic", ComputeSignedDistance=1)  # noqa: F821
    n, s = summary(grid, "grid FCC, bunny (defaults)")
    bounds = servermanager.Fetch(grid).GetBounds()
    cut = Clip(Input=grid, ClipType="Plane")
    cut.ClipType.Origin = [0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
                           0.5 * (bounds[4] + bounds[5])]
    cut.ClipType.Normal = [0.0, 0.0, 1.0]
    show_mesh(bunny, view, 0.2)
    show_particles(cut, view, "SignedDistance", None, "Inferno (matplotlib)")
    caption(view, "Volume Grid Sampler (rigid bodies), cut\nbunny, FCC lattice, %d particles, 2r = %.3g"
            % (n, s))
    save(view, args.output, "grid-cut.png", 20, 0)

    # Volume Blue Noise Sampler, r half the automatic one (the armadillo's limbs are thin), cut in half.
    view = new_view()
    mesh_bounds = servermanager.Fetch(armadillo).GetBounds()
    longest = max(mesh_bounds[1] - mesh_bounds[0], mesh_bounds[3] - mesh_bounds[2], mesh_bounds[5] - mesh_bounds[4])
    blue = VolumeBlueNoiseSampler(Input=armadillo, Radius=0.01 * longest)  # noqa: F821
    n, s = summary(blue, "blue noise, armadillo (r = 0.01 longest)")
    bounds = servermanager.Fetch(blue).GetBounds()
    cut = Clip(Input=blue, ClipType="Plane")
    cut.ClipType.Origin = [0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
                           0.5 * (bounds[4] + bounds[5])]
    cut.ClipType.Normal = [0.0, 0.0, 1.0]
    show_mesh(armadillo, view, 0.2)
    particles = Show(cut, view)
    particles.SetRepresentationType("Point Gaussian")
    particles.ShaderPreset = "Sphere"
    particles.ScaleByArray = 1
    particles.SetScaleArray = ["POINTS", "Spacing"]
    particles.UseScaleFunction = 0
    particles.GaussianRadius = 0.5
    particles.ColorArrayName = ["POINTS", ""]
    particles.AmbientColor = particles.DiffuseColor = [0.25, 0.55, 0.95]
    caption(view, "Volume Blue Noise Sampler (fluids, granular media), cut\narmadillo, %d particles, 2r = %.3g"
            % (n, s))
    save(view, args.output, "bluenoise-cut.png", 10, 200)

    # Signed Distance Field, defaults: a slice through the field, the mesh beside it.
    view = new_view()
    sdf = SignedDistanceField(Input=bunny)  # noqa: F821
    show_mesh(bunny, view, 0.12)
    slice_ = Show(sdf, view)
    slice_.SetRepresentationType("Slice")
    ColorBy(slice_, ("POINTS", "SignedDistance"))
    lut = GetColorTransferFunction("SignedDistance")
    lut.ApplyPreset("Cool to Warm", True)
    data = servermanager.Fetch(sdf)
    low, high = data.GetPointData().GetArray("SignedDistance").GetRange()
    m = max(abs(low), abs(high))
    lut.RescaleTransferFunction(-m, m)
    caption(view, "Signed Distance Field (hp-adaptive), slice\nbunny, %d leaves, blue inside, red outside"
            % field(sdf, "SdfLeaves"))
    save(view, args.output, "sdf-slice.png", 0, 0, 1.0)


if __name__ == "__main__":
    main()

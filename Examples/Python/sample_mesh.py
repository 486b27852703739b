"""Sample a triangle mesh with Leaven's Surface Sampler and render the particles.

Run with pvbatch (rendering needs an X server; under xvfb-run without one):

    pvbatch sample_mesh.py --plugin <Leaven.so> --output out [--mesh bunny.obj] [--distance 0.01]

Writes <output>/samples.vtp (the particles, with their Radius, Normals and
TriangleId arrays and field data saying how they were made) and
<output>/samples.png (the particles as shaded spheres over the mesh, drawn
semi-transparent). Meshes: anything ParaView reads (.obj, .ply, .stl, .vtp,
.vtk, ...) and .off. Without --mesh, a generated shape is sampled.
"""

import argparse
import os
import sys

from paraview import servermanager
from paraview.simple import (ColorBy, CreateView, GetColorTransferFunction, LoadPlugin, OpenDataFile,
                             PVTrivialProducer, SaveData, SaveScreenshot, Show, Text)
from vtkmodules.vtkCommonComputationalGeometry import vtkParametricSuperToroid
from vtkmodules.vtkCommonCore import vtkIdList, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData, vtkStaticPointLocator
from vtkmodules.vtkFiltersSources import vtkParametricFunctionSource


def read_off(path):
    """A minimal OFF reader (ParaView has none): one vertex, then one face per line."""
    with open(path) as f:
        lines = [line.split("#", 1)[0].split() for line in f]
    lines = [words for words in lines if words]
    if not lines or lines[0][0] != "OFF":
        sys.exit("%s: not a plain OFF file" % path)
    counts = lines[0][1:] if len(lines[0]) > 1 else lines[1]
    first = 1 if len(lines[0]) > 1 else 2
    nv, nf = int(counts[0]), int(counts[1])
    points = vtkPoints()
    points.SetDataTypeToDouble()
    for words in lines[first:first + nv]:
        points.InsertNextPoint(float(words[0]), float(words[1]), float(words[2]))
    polys = vtkCellArray()
    for words in lines[first + nv:first + nv + nf]:
        k = int(words[0])
        polys.InsertNextCell(k, [int(w) for w in words[1:1 + k]])  # colours may follow
    mesh = vtkPolyData()
    mesh.SetPoints(points)
    mesh.SetPolys(polys)
    return mesh


def produce(polydata):
    """A pipeline source holding \p polydata (pvbatch runs the pipeline in-process)."""
    producer = PVTrivialProducer()
    producer.GetClientSideObject().SetOutput(polydata)
    return producer


def open_mesh(path):
    if path.lower().endswith(".off"):
        return produce(read_off(path))
    reader = OpenDataFile(path)
    if reader is None:
        sys.exit("ParaView cannot read %s" % path)
    return reader


def default_shape():
    """A closed super-toroid (a rounded-square torus), generated in code."""
    function = vtkParametricSuperToroid()
    function.SetRingRadius(1.0)
    function.SetCrossSectionRadius(0.45)
    function.SetN1(0.45)
    function.SetN2(1.6)
    source = vtkParametricFunctionSource()
    source.SetParametricFunction(function)
    source.SetUResolution(160)
    source.SetVResolution(80)
    source.Update()
    return produce(source.GetOutput())


def minimum_spacing(points):
    """Smallest distance between two samples (nearest neighbours through a point locator)."""
    data = vtkPolyData()
    data.SetPoints(points)
    locator = vtkStaticPointLocator()
    locator.SetDataSet(data)
    locator.BuildLocator()
    ids = vtkIdList()
    best = float("inf")
    for i in range(points.GetNumberOfPoints()):
        p = points.GetPoint(i)
        locator.FindClosestNPoints(2, p, ids)
        q = points.GetPoint(ids.GetId(1) if ids.GetId(0) == i else ids.GetId(0))
        best = min(best, sum((a - b) ** 2 for a, b in zip(p, q)) ** 0.5)
    return best


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--plugin", required=True, help="path to the built Leaven.so")
    parser.add_argument("--output", default="out", help="folder for samples.vtp and samples.png")
    parser.add_argument("--mesh", help="mesh to sample (default: a generated super-toroid)")
    parser.add_argument("--distance", type=float, default=0.0,
                        help="minimum distance d in the mesh's units; 0 (default) = automatic, "
                             "0.02 of the longest bounding-box side")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    os.makedirs(args.output, exist_ok=True)
    LoadPlugin(args.plugin, remote=False, ns=globals())

    mesh = open_mesh(args.mesh) if args.mesh else default_shape()
    name = os.path.basename(args.mesh) if args.mesh else "super-toroid (generated)"
    # Leaven's defaults: lengths and output in the mesh's own units.
    sampler = SurfaceSampler(Input=mesh, MinimumDistance=args.distance, Seed=args.seed)  # noqa: F821
    sampler.UpdatePipeline()
    vtp = os.path.join(args.output, "samples.vtp")
    SaveData(vtp, proxy=sampler, DataMode="Binary", CompressorType="ZLib")

    samples = servermanager.Fetch(sampler)
    n = samples.GetNumberOfPoints()
    if n == 0:
        sys.exit("no samples: is %s a surface?" % name)
    fd = samples.GetFieldData()
    d = samples.GetPointData().GetArray("Spacing").GetValue(0)
    spacing = minimum_spacing(samples.GetPoints())
    print("mesh:            %s (%d input triangles)" % (name, fd.GetArray("InputTriangles").GetValue(0)))
    print("samples:         %d (%d after the trials, %d fill rounds)"
          % (n, fd.GetArray("AfterTrials").GetValue(0), fd.GetArray("FillRounds").GetValue(0)))
    print("min distance d:  %g (%s); closest pair %g"
          % (d, fd.GetAbstractArray("LengthUnit").GetValue(0), spacing))
    print("time:            %.3f s trials + %.3f s fill"
          % (fd.GetArray("SecondsTrials").GetValue(0), fd.GetArray("SecondsFill").GetValue(0)))
    print("wrote           ", vtp)

    # --- picture: particles as shaded spheres of diameter d over the mesh -----
    view = CreateView("RenderView")
    view.ViewSize = [1024, 768]
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.BackgroundColorMode = "Gradient"
    view.Background2 = [0.05, 0.06, 0.10]
    view.Background = [0.28, 0.30, 0.36]

    surface = Show(mesh, view)
    surface.Representation = "Surface"
    surface.ColorArrayName = ["POINTS", ""]
    surface.AmbientColor = surface.DiffuseColor = [0.85, 0.85, 0.88]
    surface.Opacity = 0.3

    particles = Show(sampler, view)
    particles.SetRepresentationType("Point Gaussian")
    particles.ShaderPreset = "Sphere"
    particles.GaussianRadius = 0.5 * d
    ColorBy(particles, ("POINTS", "Normals", "Y"))
    lut = GetColorTransferFunction("Normals")
    lut.ApplyPreset("Viridis (matplotlib)", True)
    lut.RescaleTransferFunction(-1.0, 1.0)

    caption = Text(Text="%s\n%d particles, d = %.3g" % (name, n, d))
    label = Show(caption, view)
    label.WindowLocation = "Upper Left Corner"
    label.FontSize = 16
    label.Justification = "Left"
    label.Color = [0.95, 0.95, 0.95]

    view.ResetCamera()
    camera = view.GetActiveCamera()
    # A three-quarter view: meshes are usually y-up; the generated toroid lies in the xy plane.
    elevation, azimuth = (-50, 20) if not args.mesh else (15, 30)
    camera.Elevation(elevation)
    camera.Azimuth(azimuth)
    view.ResetCamera()
    camera.Zoom(1.25)
    png = os.path.join(args.output, "samples.png")
    SaveScreenshot(png, view, ImageResolution=[1024, 768])
    print("wrote           ", png)


if __name__ == "__main__":
    main()

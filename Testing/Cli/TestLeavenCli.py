"""The `leaven` command-line tool, run as a user runs it, one case per ctest test.

usage: TestLeavenCli.py LEAVEN WORKING_FOLDER CASE

Runs with Debian's /usr/bin/python3: ParaView's vtkmodules make the meshes and
read the outputs back, and the built `leaven` package (PYTHONPATH) gives the
reference: the same filter run directly with the same properties, whose
defaults the CLI's --help must show. Every mesh is made here (no shared meshes).
"""

import os
import re
import shutil
import struct
import subprocess
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonExecutionModel import vtkAlgorithm
from vtkmodules.vtkFiltersCore import vtkAppendFilter, vtkTriangleFilter
from vtkmodules.vtkFiltersSources import vtkSphereSource
from vtkmodules.vtkIOGeometry import vtkOBJWriter, vtkSTLWriter
from vtkmodules.vtkIOLegacy import (vtkPolyDataWriter, vtkStructuredPointsReader,
                                    vtkUnstructuredGridReader, vtkUnstructuredGridWriter)
from vtkmodules.vtkIOPLY import vtkPLYWriter
from vtkmodules.vtkIOXML import vtkXMLImageDataReader, vtkXMLPolyDataReader, vtkXMLPolyDataWriter

import leaven

LEAVEN, FOLDER, CASE = sys.argv[1], sys.argv[2], sys.argv[3]
failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print("FAILED:", message)


def path(name):
    return os.path.join(FOLDER, name)


def run(*args):
    """Runs leaven with args; returns (exit code, stdout, stderr)."""
    done = subprocess.run([LEAVEN] + [str(a) for a in args], capture_output=True, text=True,
                          stdin=subprocess.DEVNULL, timeout=240)
    return done.returncode, done.stdout, done.stderr


def run_ok(*args):
    code, out, err = run(*args)
    check(code == 0, "leaven %s: exit %d, stderr: %s" % (" ".join(map(str, args)), code, err))
    return out, err


# --- meshes ----------------------------------------------------------------

def sphere(radius=0.5, center=(0.0, 0.0, 0.0), theta=24, phi=12):
    source = vtkSphereSource()
    source.SetRadius(radius)
    source.SetCenter(*center)
    source.SetThetaResolution(theta)
    source.SetPhiResolution(phi)
    triangles = vtkTriangleFilter()
    triangles.SetInputConnection(source.GetOutputPort())
    triangles.Update()
    mesh = triangles.GetOutput()
    mesh.GetPointData().Initialize()
    return mesh


def write_mesh(mesh, name):
    """Writes mesh to name with VTK's writer for its extension (OFF by hand)."""
    ext = name.rsplit(".", 1)[1]
    if ext == "off":
        points = vtk_to_numpy(mesh.GetPoints().GetData())
        cells = vtk_to_numpy(mesh.GetPolys().GetConnectivityArray()).reshape(-1, 3)
        with open(path(name), "w") as f:
            f.write("OFF\n%d %d 0\n" % (len(points), len(cells)))
            for p in points:
                f.write("%r %r %r\n" % tuple(float(v) for v in p))
            for c in cells:
                f.write("3 %d %d %d\n" % tuple(c))
        return path(name)
    if ext == "vtk" and name.startswith("grid"):
        append = vtkAppendFilter()
        append.SetInputData(mesh)
        append.Update()
        writer = vtkUnstructuredGridWriter()
        writer.SetInputData(append.GetOutput())
    else:
        writer = {"obj": vtkOBJWriter, "stl": vtkSTLWriter, "ply": vtkPLYWriter,
                  "vtp": vtkXMLPolyDataWriter, "vtk": vtkPolyDataWriter}[ext]()
        writer.SetInputData(mesh)
    writer.SetFileName(path(name))
    writer.Write()
    return path(name)


def make_meshes():
    mesh = sphere()
    for ext in ("obj", "stl", "ply", "vtp", "vtk", "off"):
        write_mesh(mesh, "sphere." + ext)
    write_mesh(mesh, "grid-sphere.vtk")
    write_mesh(sphere(0.15, (0.2, 0.0, 0.0), 16, 8), "obstacle1.obj")
    write_mesh(sphere(0.12, (-0.2, 0.1, 0.0), 16, 8), "obstacle2.obj")


# --- reading outputs -------------------------------------------------------

def read_vtk_data(name):
    """A .vtp / .vti / .vtk file as a VTK dataset."""
    ext = name.rsplit(".", 1)[1]
    if ext == "vtk":
        with open(path(name), "rb") as f:
            head = f.read(200)
        reader = (vtkStructuredPointsReader() if b"STRUCTURED_POINTS" in head
                  else vtkUnstructuredGridReader())
    else:
        reader = {"vtp": vtkXMLPolyDataReader, "vti": vtkXMLImageDataReader}[ext]()
    reader.SetFileName(path(name))
    reader.Update()
    return reader.GetOutput()


def point_arrays(data):
    """{name: numpy array} of a dataset's point data."""
    pd = data.GetPointData()
    return {pd.GetArrayName(i): vtk_to_numpy(pd.GetArray(i)) for i in range(pd.GetNumberOfArrays())
            if pd.GetArray(i) is not None}


PLY_TYPES = {"char": "b", "uchar": "B", "short": "h", "ushort": "H", "int": "i", "uint": "I",
             "float": "f", "double": "d"}


def read_ply(name):
    """A binary little-endian PLY vertex element: (header lines, {property: numpy column})."""
    with open(path(name), "rb") as f:
        data = f.read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode("ascii").splitlines()
    count = next(int(line.split()[2]) for line in header if line.startswith("element vertex"))
    props = [(line.split()[1], line.split()[2]) for line in header if line.startswith("property")]
    layout = "<" + "".join(PLY_TYPES[t] for t, _ in props)
    rows = list(struct.iter_unpack(layout, data[end:end + count * struct.calcsize(layout)]))
    check(end + count * struct.calcsize(layout) == len(data), "%s: size does not match its header" % name)
    columns = {n: np.array([r[i] for r in rows]) for i, (_, n) in enumerate(props)}
    return header, props, columns


def read_text(name, separator):
    """A .csv (header, rows of floats) or .xyz file (no header)."""
    with open(path(name)) as f:
        lines = f.read().splitlines()
    header = lines.pop(0).split(",") if separator == "," else None
    rows = [[float(v) for v in line.split(separator)] for line in lines]
    return header, np.array(rows).reshape(len(rows), -1)


# --- the reference: the filter itself ---------------------------------------

def reference(filter_class, mesh, properties, obstacles=()):
    """Runs filter_class on mesh (a file read with vtkLeavenMeshReader) with properties."""
    reader = leaven.vtkLeavenMeshReader()
    reader.SetFileName(mesh)
    f = filter_class()
    f.SetInputConnection(reader.GetOutputPort())
    readers = [reader]
    for o in obstacles:
        r = leaven.vtkLeavenMeshReader()
        r.SetFileName(o)
        f.AddObstacleConnection(r.GetOutputPort())
        readers.append(r)
    for name, value in properties.items():
        getattr(f, "Set" + name)(*value) if isinstance(value, tuple) else getattr(f, "Set" + name)(value)
    f.Update()
    return f.GetOutput()


def positions(data):
    return vtk_to_numpy(data.GetPoints().GetData()).astype(np.float64)


def same_points(a, b, what):
    check(a.shape == b.shape, "%s: %s points, expected %s" % (what, a.shape, b.shape))
    if a.shape == b.shape:
        check(np.array_equal(a, b), "%s: positions differ (max %g)" % (what, np.abs(a - b).max()))


def min_distance(p):
    d = np.sqrt(((p[:, None, :] - p[None, :, :]) ** 2).sum(-1))
    np.fill_diagonal(d, np.inf)
    return d.min()


SUMMARY = re.compile(r"^leaven (\w+): ([\d,]+) (samples|particles), spacing ([^ ]+) \(([^)]+)\), "
                     r"[\d.e+-]+ s \(read .*\) -> (.+)$")


# --- cases -------------------------------------------------------------------

# Every property of each filter and its option: name, kind, and for choices the names.
PREPARATION = {"NormalizeMesh": ("--normalize", "flag"), "Scale": ("--scale", "vector"),
               "OutputFrame": ("--output-frame", {"prepared": 0, "input": 1}),
               "MemoryLimit": ("--memory-limit", "number")}
VOLUME = {"Radius": ("--radius", "number"), "SurfaceClearance": ("--clearance", "number"),
          "Invert": ("--invert", "flag"), "BoxPadding": ("--box-padding", "number"),
          "SdfTolerance": ("--sdf-tolerance", "number"), "SdfMaximumDepth": ("--sdf-max-depth", "number"),
          "SdfMaximumDegree": ("--sdf-max-degree", "number"),
          "MaximumParticles": ("--max-particles", "number"), "NumberOfThreads": ("--threads", "number")}
OPTIONS = {
    "surface": (leaven.vtkSurfaceSampler, dict(PREPARATION, **{
        "MinimumDistance": ("--min-distance", "number"), "Density": ("--density", "number"),
        "Trials": ("--trials", "number"), "DistanceNorm": ("--norm", {"euclidean": 0, "geodesic": 1}),
        "Seed": ("--seed", "number"), "FillGaps": ("--fill", "flag"),
        "NumberOfThreads": ("--threads", "number"), "RestDensity": ("--rest-density", "number")})),
    "grid": (leaven.vtkVolumeGridSampler, dict(PREPARATION, **VOLUME, **{
        "Lattice": ("--lattice", {"sc": 0, "bcc": 1, "fcc": 2, "hcp": 3}),
        "LatticeOrigin": ("--lattice-origin", {"box": 0, "world": 1}),
        "ComputeSignedDistance": ("--signed-distance", "flag"),
        "RestDensity": ("--rest-density", "number")})),
    "bluenoise": (leaven.vtkVolumeBlueNoiseSampler, dict(PREPARATION, **VOLUME, **{
        "Density": ("--density", "number"), "Trials": ("--trials", "number"),
        "Seed": ("--seed", "number"), "Maximal": ("--maximal", "flag"), "Relax": ("--relax", "flag"),
        "RelaxIterations": ("--relax-iterations", "number"),
        "ComputeDensityStatistics": ("--density-statistics", "flag"),
        "RestDensity": ("--rest-density", "number")})),
    "sdf": (leaven.vtkSignedDistanceField, dict(PREPARATION, **{
        "Resolution": ("--resolution", "number"), "Tolerance": ("--tolerance", "number"),
        "MaximumDepth": ("--max-depth", "number"), "MaximumDegree": ("--max-degree", "number"),
        "Padding": ("--padding", "number"), "Invert": ("--invert", "flag"),
        "NumberOfThreads": ("--threads", "number")})),
}


def filter_properties(cls):
    """The properties a Leaven filter adds to vtkAlgorithm: its Set* methods, without
    SetXToY shortcuts and the input/output plumbing."""
    base = set(dir(vtkAlgorithm))
    setters = {n[3:] for n in dir(cls) if n.startswith("Set") and n not in base}
    plumbing = {"InputData", "Output"}
    return {s for s in setters - plumbing
            if not any(s.startswith(p + "To") for p in setters if p != s)}


def help_column(text, option):
    """What --help shows beside option: 'TYPE=default', '(on)' / '(off)', 'a|b=default'."""
    for line in text.splitlines():
        names = line.strip().split(" ")[0]
        if option in names.split(","):
            return line.strip()[len(names):].strip().split("  ")[0]
    return None


def case_help():
    code, out, _ = run("--help")
    check(code == 0, "--help exits %d" % code)
    for sub in OPTIONS:
        check(re.search(r"^\s+%s\s" % sub, out, re.M), "--help does not list %s" % sub)
    code, out, _ = run("--version")
    check(code == 0 and out.strip() == "leaven " + leaven.__version__, "--version: %r" % out)

    for sub, (cls, options) in OPTIONS.items():
        code, text, _ = run(sub, "--help")
        check(code == 0, "%s --help exits %d" % (sub, code))
        missing = filter_properties(cls) - set(options)
        check(not missing, "%s: properties without an option: %s" % (sub, sorted(missing)))
        fresh = cls()
        for prop, (option, kind) in options.items():
            shown = help_column(text, option)
            check(shown is not None, "%s --help does not show %s" % (sub, option))
            if shown is None:
                continue
            value = getattr(fresh, "Get" + prop)()
            said = "%s %s: --help shows %r, the filter's default is %r" % (sub, option, shown, value)
            if kind == "flag":
                check(shown == ("(on)" if value else "(off)"), said)
                continue
            check("=" in shown, said)
            shown = shown.rsplit("=", 1)[1] if kind != "vector" or "=" in shown else shown
            if kind == "number":
                check(float(shown) == float(value), said)
            elif kind == "vector":
                check([float(v) for v in shown.split()] in ([float(value[0])], [float(v) for v in value])
                      and (len(set(value)) == 1 or len(shown.split()) == 3), said)
            else:
                names = help_column(text, option).rsplit("=", 1)[0]
                check(set(names.split("|")) == set(kind), "%s %s: choices %s" % (sub, option, names))
                check(kind.get(shown) == value, said)


def case_surface():
    make_meshes()
    props = {"MinimumDistance": 0.05, "Seed": 3, "DistanceNorm": 1, "NormalizeMesh": 1, "OutputFrame": 0}
    out, err = run_ok("surface", path("sphere.obj"), "-o", path("s.vtp"), "-d", 0.05, "--seed", 3,
                      "--norm", "geodesic", "--normalize", "--output-frame", "prepared")
    check(err == "", "stderr is not a terminal: no progress bar, got %r" % err)
    lines = out.splitlines()
    check(len(lines) == 1, "one summary line: %r" % out)
    match = SUMMARY.match(lines[0]) if lines else None
    check(match is not None, "summary line: %r" % out)
    data = read_vtk_data("s.vtp")
    ref = reference(leaven.vtkSurfaceSampler, path("sphere.obj"), props)
    same_points(positions(data), positions(ref), "surface")
    arrays = point_arrays(data)
    for name in ("Radius", "Normals", "TriangleId"):
        check(name in arrays, "surface output lacks %s" % name)
    if match:
        check(int(match.group(2).replace(",", "")) == data.GetNumberOfPoints(), "summary count")
        check(float(match.group(4)) == 0.05, "summary spacing %s" % match.group(4))
        check(match.group(6) == path("s.vtp"), "summary output %s" % match.group(6))
    out, err = run_ok("surface", path("sphere.obj"), "-o", path("quiet.vtp"), "-q", "-d", 0.05,
                      "--normalize", "--output-frame", "prepared", "--norm", "euclidean")
    check(out == "" and err == "", "--quiet prints nothing: %r %r" % (out, err))
    check(os.path.exists(path("quiet.vtp")), "--quiet still writes")
    if os.path.exists(path("quiet.vtp")):
        # Euclidean: no two samples closer than d (a geodesic distance exceeds the chord).
        check(min_distance(positions(read_vtk_data("quiet.vtp"))) >= 0.05 * (1 - 1e-9), "samples closer than d")


def case_grid():
    make_meshes()
    props = {"Radius": 0.04, "Lattice": 2, "NormalizeMesh": 1, "OutputFrame": 0}
    run_ok("grid", path("sphere.stl"), "-o", path("g.csv"), "-r", 0.04, "--lattice", "FCC",
           "--normalize", "--output-frame", "prepared", "-q")
    header, rows = read_text("g.csv", ",")
    ref = reference(leaven.vtkVolumeGridSampler, path("sphere.stl"), props)
    check(rows.shape[0] > 100, "grid: %d particles" % rows.shape[0])
    same_points(rows[:, :3], positions(ref), "grid (csv)")
    check(header[:3] == ["x", "y", "z"] and "Radius" in header, "grid csv header %s" % header)
    radius = np.sqrt((rows[:, :3] ** 2).sum(1))
    check(radius.max() <= 0.5 - 0.04 + 1e-12, "grid particle outside: %g" % radius.max())
    check(min_distance(rows[:, :3]) >= 0.08 * (1 - 1e-9), "grid particles closer than 2r")


def case_bluenoise():
    make_meshes()
    props = {"Radius": 0.05, "Seed": 5, "Maximal": 0, "NormalizeMesh": 1, "OutputFrame": 0}
    run_ok("bluenoise", path("sphere.ply"), "-o", path("b.ply"), "-r", 0.05, "--seed", 5,
           "--no-maximal", "--normalize", "--output-frame", "prepared", "-q")
    _, _, columns = read_ply("b.ply")
    ref = reference(leaven.vtkVolumeBlueNoiseSampler, path("sphere.ply"), props)
    p = np.stack([columns["x"], columns["y"], columns["z"]], axis=1)
    check(p.shape[0] > 50, "bluenoise: %d particles" % p.shape[0])
    same_points(p, positions(ref), "bluenoise (ply)")
    check(min_distance(p) >= 0.1 * (1 - 1e-9), "blue-noise particles closer than 2r")
    # --maximal (the default) fills gaps: more particles.
    run_ok("bluenoise", path("sphere.ply"), "-o", path("m.vtp"), "-r", 0.05, "--seed", 5,
           "--normalize", "-q")
    check(read_vtk_data("m.vtp").GetNumberOfPoints() > p.shape[0], "--maximal adds no particle")


def case_sdf():
    make_meshes()
    run_ok("sdf", path("sphere.vtp"), "-o", path("f.vti"), "--resolution", 16, "--normalize", "-q")
    run_ok("sdf", path("sphere.vtp"), "-o", path("f.vtk"), "--resolution", 16, "--normalize", "-q")
    ref = reference(leaven.vtkSignedDistanceField, path("sphere.vtp"),
                    {"Resolution": 16, "NormalizeMesh": 1})
    expected = vtk_to_numpy(ref.GetPointData().GetArray("SignedDistance"))
    for name in ("f.vti", "f.vtk"):
        image = read_vtk_data(name)
        check(image.GetDimensions() == ref.GetDimensions(), "%s dimensions %s" % (name, image.GetDimensions()))
        arrays = point_arrays(image)
        check("SignedDistance" in arrays and "Gradient" in arrays, "%s arrays %s" % (name, list(arrays)))
        if "SignedDistance" in arrays:
            check(np.array_equal(arrays["SignedDistance"], expected), "%s values differ" % name)
            check(arrays["SignedDistance"].min() < -0.4, "%s: no inside" % name)
    code, _, err = run("sdf", path("sphere.vtp"), "-o", path("f.vtp"))
    check(code == 2 and "unknown format '.vtp'" in err, "sdf to .vtp: %d %s" % (code, err))
    out, _ = run_ok("sdf", path("sphere.vtp"), "-o", path("g.vti"), "--resolution", 8)
    check(re.match(r"^leaven sdf: \d+ x \d+ x \d+ image, spacing [^ ]+ \(.+\), .* -> ", out), "sdf summary %r" % out)


def case_readers():
    make_meshes()
    counts = {}
    for name in ("sphere.obj", "sphere.stl", "sphere.ply", "sphere.vtp", "sphere.vtk", "sphere.off",
                 "grid-sphere.vtk"):
        out = name.replace(".", "-") + ".vtp"
        run_ok("surface", path(name), "-o", path(out), "-d", 0.05, "--normalize", "-q")
        if os.path.exists(path(out)):
            counts[name] = read_vtk_data(out).GetNumberOfPoints()
    check(len(set(counts.values())) == 1 and min(counts.values()) > 100,
          "the same sphere from every format gives the same samples: %s" % counts)


def case_formats():
    make_meshes()
    for ext in ("vtp", "vtk", "ply", "csv", "xyz"):
        run_ok("surface", path("sphere.obj"), "-o", path("p." + ext), "-d", 0.05, "--seed", 1, "-q")
    reference_data = read_vtk_data("p.vtp")
    p = positions(reference_data)
    arrays = point_arrays(reference_data)
    check(p.shape[0] > 100, "%d samples" % p.shape[0])

    legacy = read_vtk_data("p.vtk")
    same_points(positions(legacy), p, ".vtk")
    check(set(point_arrays(legacy)) == set(arrays), ".vtk arrays %s" % list(point_arrays(legacy)))
    with open(path("p.vtk"), "rb") as f:
        head = f.read(120)
    check(head.startswith(b"# vtk DataFile Version 4.2\n") and b"BINARY" in head, ".vtk header %r" % head)

    header, props, columns = read_ply("p.ply")
    check("format binary_little_endian 1.0" in header, ".ply not binary little endian")
    check([t for t, n in props[:3]] == ["double"] * 3, ".ply positions not double: %s" % props[:3])
    same_points(np.stack([columns["x"], columns["y"], columns["z"]], axis=1), p, ".ply")
    for name, values in arrays.items():
        names = (["nx", "ny", "nz"] if name == "Normals" else
                 [name] if values.ndim == 1 else [name + "_" + c for c in "xyz"[:values.shape[1]]])
        check(all(n in columns for n in names), ".ply lacks %s" % names)
        if all(n in columns for n in names):
            got = np.stack([columns[n] for n in names], axis=1).reshape(values.shape)
            check(np.array_equal(got, values), ".ply values of %s differ" % name)

    header, rows = read_text("p.csv", ",")
    same_points(rows[:, :3], p, ".csv")
    column = 3
    for i in range(reference_data.GetPointData().GetNumberOfArrays()):
        name = reference_data.GetPointData().GetArrayName(i)
        values = arrays[name].reshape(p.shape[0], -1)
        names = [name] if values.shape[1] == 1 else [name + "_" + c for c in "xyz"[:values.shape[1]]]
        check(header[column:column + len(names)] == names, ".csv header %s for %s" % (header, name))
        check(np.array_equal(rows[:, column:column + len(names)].astype(values.dtype), values),
              ".csv values of %s differ" % name)
        column += len(names)
    check(len(header) == column, ".csv has other columns: %s" % header)

    _, xyz = read_text("p.xyz", " ")
    check(xyz.shape[1] == 3, ".xyz columns: %d" % xyz.shape[1])
    same_points(xyz, p, ".xyz")


def case_obstacles():
    make_meshes()
    common = ("-r", 0.03, "--normalize", "--output-frame", "prepared", "-q")
    run_ok("grid", path("sphere.obj"), "-o", path("free.vtp"), *common)
    run_ok("grid", path("sphere.obj"), "-o", path("one.vtp"), "--obstacle", path("obstacle1.obj"), *common)
    run_ok("grid", path("sphere.obj"), "-o", path("two.vtp"), "--obstacle", path("obstacle1.obj"),
           "--obstacle", path("obstacle2.obj"), *common)
    counts = [read_vtk_data(n).GetNumberOfPoints() for n in ("free.vtp", "one.vtp", "two.vtp")]
    check(counts[0] > counts[1] > counts[2] > 0, "obstacles remove particles: %s" % counts)
    p = positions(read_vtk_data("two.vtp"))
    for center, radius in (((0.2, 0.0, 0.0), 0.15), ((-0.2, 0.1, 0.0), 0.12)):
        # The obstacle's polygon is inside its sphere: points beyond the sphere's radius are clear.
        d = np.sqrt(((p - np.array(center)) ** 2).sum(1))
        check(d.min() >= radius * np.cos(np.pi / 8) + 0.03 - 1e-9, "particle inside an obstacle: %g" % d.min())
    ref = reference(leaven.vtkVolumeGridSampler, path("sphere.obj"),
                    {"Radius": 0.03, "NormalizeMesh": 1, "OutputFrame": 0},
                    [path("obstacle1.obj"), path("obstacle2.obj")])
    same_points(p, positions(ref), "grid with obstacles")
    run_ok("bluenoise", path("sphere.obj"), "-o", path("bn.vtp"), "--obstacle", path("obstacle1.obj"), *common)
    code, _, err = run("grid", path("sphere.obj"), "-o", path("x.vtp"), "--obstacle", path("none.obj"))
    check(code == 1 and "none.obj" in err, "missing obstacle: %d %s" % (code, err))
    check(not os.path.exists(path("x.vtp")), "missing obstacle: output written")


def expect_failure(args, codes, words, output):
    """leaven args must exit with one of codes, print one line naming words, write nothing."""
    before = os.path.exists(output) and open(output, "rb").read()
    code, out, err = run(*args)
    what = "leaven " + " ".join(map(str, args))
    check(code in codes, "%s: exit %d, expected %s" % (what, code, codes))
    lines = err.strip().splitlines()
    check(len(lines) == 1 and lines[0].startswith("leaven"), "%s: not one message: %r" % (what, err))
    for word in words:
        check(word.lower() in err.lower(), "%s: message %r does not say %r" % (what, err, word))
    if before is False:
        check(not os.path.exists(output), "%s: wrote %s" % (what, output))
    else:
        check(open(output, "rb").read() == before, "%s: changed the existing %s" % (what, output))
    leftovers = [n for n in os.listdir(FOLDER) if ".part-" in n]
    check(not leftovers, "%s: temporary files left: %s" % (what, leftovers))


def case_errors():
    make_meshes()
    mesh, out = path("sphere.obj"), path("out.vtp")
    with open(path("garbage.ply"), "w") as f:
        f.write("not a mesh\n")
    shutil.copy(mesh, path("sphere.abc"))
    expect_failure(("surface", path("missing.obj"), "-o", out), (1,), ["missing.obj", "no such file"], out)
    expect_failure(("surface", path("sphere.abc"), "-o", out), (1,), ["unknown format"], out)
    expect_failure(("surface", path("garbage.ply"), "-o", out), (1,), ["garbage.ply", "PLY"], out)
    expect_failure(("surface", mesh, "-o", path("out.bgeo")), (2,), ["unknown format '.bgeo'"], path("out.bgeo"))
    expect_failure(("surface", mesh, "-o", path("out.vti")), (2,), ["unknown format '.vti'"], path("out.vti"))
    expect_failure(("surface", mesh, "-o", path("out")), (2,), ["no extension"], path("out"))
    expect_failure(("grid", mesh, "-o", out, "--radius", -1), (1, 2), ["radius"], out)
    expect_failure(("grid", mesh, "-o", out, "--radius", "nan"), (1, 2), ["radius"], out)
    expect_failure(("surface", mesh, "-o", out, "--min-distance", -0.5), (1, 2), ["distance"], out)
    expect_failure(("bluenoise", mesh, "-o", out, "--trials", 0), (1, 2), ["trials", ">= 1"], out)
    expect_failure(("grid", mesh, "-o", out, "--lattice", "cubic"), (2,), ["--lattice", "sc|bcc|fcc|hcp"], out)
    expect_failure(("grid", mesh, "-o", out, "--scale", 1, 2), (2,), ["--scale"], out)
    expect_failure(("grid", mesh, "-o", out, "--scale", -1), (1, 2), ["scale"], out)
    expect_failure(("grid", mesh, "-o", out, "--threads", "many"), (2,), ["--threads"], out)
    expect_failure(("grid", mesh, "-o", out, "--no-such-option"), (2,), ["--no-such-option"], out)
    expect_failure(("grid", mesh), (2,), ["--output"], out)
    expect_failure(("shuffle", mesh, "-o", out), (2,), ["unknown subcommand 'shuffle'"], out)
    expect_failure(("surface", mesh, "-o", path("no/folder/out.vtp")), (1,), ["no/folder"], path("no/folder/out.vtp"))
    # A failed run leaves an existing output as it was.
    with open(out, "w") as f:
        f.write("previous run\n")
    expect_failure(("grid", mesh, "-o", out, "--radius", -1), (1, 2), ["radius"], out)
    expect_failure(("grid", path("missing.obj"), "-o", out), (1,), ["missing.obj"], out)
    # No subcommand at all.
    code, _, err = run()
    check(code == 2 and err.strip().startswith("leaven"), "no subcommand: %d %r" % (code, err))
    # A legal but empty result is a warning, not an error: a radius larger than the object.
    code, _, err = run("grid", mesh, "-o", path("empty.vtp"), "--radius", 2, "--normalize", "-q")
    check(code == 0 and "leaven: warning:" in err, "too large a radius: %d %r" % (code, err))
    check(os.path.exists(path("empty.vtp")) and read_vtk_data("empty.vtp").GetNumberOfPoints() == 0,
          "too large a radius: no empty output")


def case_quality():
    make_meshes()
    run_ok("bluenoise", path("sphere.obj"), "-o", path("fluid.vtp"), "-r", 0.03, "--normalize", "-q")
    out, _ = run_ok("quality", path("fluid.vtp"), "--mesh", path("sphere.obj"), "-o", path("q.vtp"))
    check("MinimumSpacingRatio 1" in out and "FractionInside 1" in out, "quality summary: %r" % out)
    data = read_vtk_data("q.vtp")
    for name in ("SpacingRatio", "Density", "SignedDistance", "Clearance"):
        check(data.GetPointData().GetArray(name) is not None, "quality: no %s array" % name)
    ratio = data.GetPointData().GetArray("SpacingRatio").GetRange()
    check(ratio[0] >= 1 - 1e-6, "quality: a pair closer than the spacing: %s" % (ratio,))
    ref = leaven.vtkSamplingQuality()
    reader = leaven.vtkLeavenMeshReader()
    reader.SetFileName(path("fluid.vtp"))
    reader.RequireSurfaceOff()
    mesh = leaven.vtkLeavenMeshReader()
    mesh.SetFileName(path("sphere.obj"))
    ref.SetInputConnection(reader.GetOutputPort())
    ref.SetMeshConnection(mesh.GetOutputPort())
    ref.Update()
    same_points(positions(data), positions(ref.GetOutput()), "quality output")
    expected = vtk_to_numpy(ref.GetOutput().GetPointData().GetArray("SpacingRatio"))
    check(np.array_equal(vtk_to_numpy(data.GetPointData().GetArray("SpacingRatio")), expected),
          "quality: SpacingRatio differs from the filter run directly")
    expect_failure(("quality", path("missing.vtp"), "-o", path("q2.vtp")), (1,), ["missing.vtp"], path("q2.vtp"))


CASES = {"Quality": case_quality, "Help": case_help, "Surface": case_surface, "Grid": case_grid, "BlueNoise": case_bluenoise,
         "Sdf": case_sdf, "Readers": case_readers, "Formats": case_formats, "Obstacles": case_obstacles,
         "Errors": case_errors}

if __name__ == "__main__":
    shutil.rmtree(FOLDER, ignore_errors=True)
    os.makedirs(FOLDER)
    CASES[CASE]()
    if failures:
        print("%d checks failed" % len(failures))
        sys.exit(1)
    print("%s: all checks passed" % CASE)

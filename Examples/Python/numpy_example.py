"""Particles for a simulation from plain numpy arrays, in plain Python.

A torus is built as numpy vertices and triangles (as any mesh library or a
simulator hands them over), then Leaven puts

- boundary particles on its surface (leaven.sample_surface: no two closer than
  d, and no surface point farther than d from one), and
- fluid particles inside it on a face-centred cubic lattice
  (leaven.sample_volume_grid: nearest neighbours exactly 2r apart, every
  particle at least r inside the surface),

all in the mesh's own units (the default), and measures both sets with
leaven.sampling_quality. The script checks what it got, saves both sets (.ply:
binary, double positions, every point array) and prints a summary. Run with Debian's Python and the built or installed package:

    PYTHONPATH=<build or prefix>/lib/python3.11/site-packages /usr/bin/python3 numpy_example.py [output folder]

(pvpython works the same way.) Exits non-zero if a check fails.
"""

import math
import os
import sys
import tempfile

import numpy as np
from vtkmodules.vtkCommonCore import vtkIdList
from vtkmodules.vtkCommonDataModel import vtkStaticPointLocator

import leaven

MAJOR, MINOR = 1.0, 0.35  # torus radii, in metres say


def torus(major, minor, around=96, across=48):
    """Vertices (n, 3) and triangles (m, 3) of a closed torus around the z axis."""
    u = np.linspace(0, 2 * np.pi, around, endpoint=False)
    v = np.linspace(0, 2 * np.pi, across, endpoint=False)
    uu, vv = np.meshgrid(u, v, indexing="ij")
    ring = major + minor * np.cos(vv)
    vertices = np.stack([ring * np.cos(uu), ring * np.sin(uu), minor * np.sin(vv)], axis=-1).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(around), np.arange(across), indexing="ij")
    a = i * across + j
    b = ((i + 1) % around) * across + j
    c = ((i + 1) % around) * across + (j + 1) % across
    d = i * across + (j + 1) % across
    triangles = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])
    return vertices, triangles


def nearest_distances(particles):
    """Distance from each particle to its nearest other one (a VTK point locator on the result's polydata)."""
    locator = vtkStaticPointLocator()
    locator.SetDataSet(particles.polydata)
    locator.BuildLocator()
    ids = vtkIdList()
    points = particles.positions
    nearest = np.empty(len(points))
    for i, p in enumerate(points):
        locator.FindClosestNPoints(2, p, ids)  # the particle itself and its nearest neighbour
        nearest[i] = np.linalg.norm(points[ids.GetId(1)] - p) if ids.GetId(0) == i else 0.0
    return nearest


def tube_distance(points):
    """Distance of points from the torus's core circle (MINOR on its surface)."""
    return np.hypot(np.hypot(points[:, 0], points[:, 1]) - MAJOR, points[:, 2])


def main(folder):
    vertices, triangles = torus(MAJOR, MINOR)
    # The facets lie inside the smooth torus by at most this much (chords of the two circles).
    sagitta = MINOR * (1 - math.cos(math.pi / 48)) + (MAJOR + MINOR) * (1 - math.cos(math.pi / 96))
    failures = []

    def check(condition, message):
        if not condition:
            failures.append(message)
            print("FAILED:", message)

    d = 0.05
    wall = leaven.sample_surface((vertices, triangles), min_distance=d, seed=1)
    check(len(wall) > 1000, "surface samples: %d" % len(wall))
    check(nearest_distances(wall).min() >= d * (1 - 1e-12), "no two wall particles closer than d")
    check(np.abs(tube_distance(wall.positions) - MINOR).max() <= sagitta + 1e-9, "wall particles on the surface")
    check(wall["Normals"].shape == (len(wall), 3), "one normal per wall particle")
    check((wall["Spacing"] == np.float32(d)).all() and (wall["Radius"] == np.float32(d)).all(),
          "wall particles: radius and spacing d")
    wall_quality = leaven.sampling_quality(wall, (vertices, triangles))
    check(wall_quality.statistics["MinimumSpacingRatio"] >= 1 - 1e-9, "measured: spacing holds on the wall")
    check(wall_quality.statistics["LargestGapRatio"] <= 1 + 1e-9, "measured: no gap wider than d on the surface")

    r = 0.03
    fluid = leaven.sample_volume_grid((vertices, triangles), radius=r, lattice="fcc")
    spacing = nearest_distances(fluid)
    check(len(fluid) > 10000, "fluid particles: %d" % len(fluid))
    check(abs(spacing.min() - 2 * r) < 1e-9 and abs(np.median(spacing) - 2 * r) < 1e-9,
          "fluid nearest neighbours 2r apart: %g .. %g" % (spacing.min(), np.median(spacing)))
    check(tube_distance(fluid.positions).max() <= MINOR - r + 1e-9, "fluid at least r inside the surface")
    volume = 2 * math.pi ** 2 * MAJOR * MINOR ** 2
    packed = len(fluid) * (2 * r) ** 3 / math.sqrt(2)  # an FCC lattice point stands for (2r)^3 / sqrt(2)
    check(0.7 * volume < packed < volume, "the lattice fills most of the torus: %.3f of %.3f m^3" % (packed, volume))
    fluid_quality = leaven.sampling_quality(fluid, (vertices, triangles))
    check(fluid_quality.statistics["FractionInside"] == 1, "measured: every fluid particle inside")
    check(fluid_quality["Clearance"].min() >= 1 - 1e-9, "measured: every fluid particle at least r from the wall")

    os.makedirs(folder, exist_ok=True)
    wall.save(os.path.join(folder, "torus-wall.ply"))
    fluid.save(os.path.join(folder, "torus-fluid.ply"))
    print(wall)
    print(fluid)
    print(wall_quality)
    print(fluid_quality)
    print("wall: %d particles, d = %g m; fluid: %d particles, r = %g m, %.1f %% of the torus's %.4f m^3 "
          "(sampled in %.3f s); written to %s" % (
              len(wall), d, len(fluid), r, 100 * packed / volume, volume,
              sum(v for k, v in fluid.statistics.items() if k.startswith("Seconds")), folder))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp(prefix="leaven-numpy-example-")))

"""Leaven in pvpython: the plugin's filters in a paraview.simple pipeline, and
the leaven functions on the same data.

A sphere with a spherical obstacle inside it (a shell of fluid around a solid
ball) is filled with blue-noise particles by the plugin's Volume Blue Noise
Sampler, the samples are fetched and checked, then the same run is repeated
with leaven.sample_volume_blue_noise on the fetched meshes: both are the same
VTK filter, so the particles must be identical. The pipeline's output is saved
with SaveData. Run with:

    PYTHONPATH=<build or prefix>/lib/python3.11/site-packages \\
        pvpython pvpython_example.py <Leaven.so> [output folder]

(with PV_PLUGIN_PATH set to the plugin's folder the first argument may be
"auto"). Exits non-zero if a check fails.
"""

import math
import os
import sys
import tempfile

import numpy as np
import paraview.simple as pvs
from paraview import servermanager

import leaven

OUTER, INNER, RADIUS = 0.5, 0.2, 0.025  # sphere radii and particle radius, input units


def main(plugin, folder):
    if plugin != "auto":
        pvs.LoadPlugin(plugin, remote=False)  # adds the plugin's filters to paraview.simple
    failures = []

    def check(condition, message):
        if not condition:
            failures.append(message)
            print("FAILED:", message)

    outer = pvs.Sphere(Radius=OUTER, ThetaResolution=48, PhiResolution=24)
    inner = pvs.Sphere(Radius=INNER, ThetaResolution=24, PhiResolution=12)
    sampler = pvs.VolumeBlueNoiseSampler(Input=outer, Obstacles=[inner], Radius=RADIUS, Seed=5)
    particles = servermanager.Fetch(sampler)
    n = particles.GetNumberOfPoints()
    points = np.array([particles.GetPoint(i) for i in range(n)])
    distance = np.linalg.norm(points, axis=1)
    check(n > 1000, "particles: %d" % n)
    check(distance.max() <= OUTER - RADIUS + 1e-9, "every particle at least r inside the outer sphere")
    # the obstacle's facets lie within the sphere of radius INNER, outside its inscribed one
    inscribed = INNER * math.cos(math.pi / 24) * math.cos(math.pi / 12)
    check(distance.min() >= inscribed + RADIUS - 1e-9, "no particle within r of the obstacle")

    # The same filter through the Python API, on the meshes the pipeline made.
    api = leaven.sample_volume_blue_noise(servermanager.Fetch(outer), obstacles=[servermanager.Fetch(inner)],
                                          radius=RADIUS, seed=5)
    check(len(api) == n and np.array_equal(api.positions, points), "the API gives the plugin's particles")
    check(api.statistics["Obstacles"] == 1, "one obstacle recorded")
    volume = 4 / 3 * math.pi * (OUTER ** 3 - INNER ** 3)
    print(api)
    print("%d particles of radius %g in a shell of %.4f (volume ratio %.2f of a lattice at spacing 2r)"
          % (n, RADIUS, volume, api.statistics["LatticeRatio"]))

    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, "shell-particles.vtp")
    pvs.SaveData(path, proxy=sampler)
    check(os.path.getsize(path) > 0, "saved %s" % path)
    print("written to", path)
    return 1 if failures else 0


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else tempfile.mkdtemp(prefix="leaven-pv-")))

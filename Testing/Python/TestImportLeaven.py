"""Plain Python (Debian's /usr/bin/python3, not pvpython): `import leaven` and sample a sphere.

PYTHONPATH points at the build tree's or an install's site-packages; the test
checks that `leaven` really came from there when LEAVEN_EXPECTED_PREFIX is set.
"""

import math
import os
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkFiltersSources import vtkSphereSource

import leaven

from LeavenTestChecks import check, exit_on_failures  # noqa: E402


expected_prefix = os.environ.get("LEAVEN_EXPECTED_PREFIX")
if expected_prefix:
    where = os.path.realpath(leaven.__file__)
    check(where.startswith(os.path.realpath(expected_prefix)),
          "leaven imported from %s, not from %s" % (where, expected_prefix))

check("vtkSurfaceSampler" in leaven.__all__, "leaven exports vtkSurfaceSampler: %s" % leaven.__all__)
check(leaven.__version__.count(".") == 2, "leaven.__version__ is set: %r" % leaven.__version__)

sphere = vtkSphereSource()
sphere.SetRadius(0.5)
sphere.SetThetaResolution(32)
sphere.SetPhiResolution(16)

sampler = leaven.vtkSurfaceSampler()
sampler.SetInputConnection(sphere.GetOutputPort())
d = 0.08
sampler.SetMinimumDistance(d)
sampler.Update()
out = sampler.GetOutput()
n = out.GetNumberOfPoints()
check(n > 50, "expected more than 50 samples, got %d" % n)

points = vtk_to_numpy(out.GetPoints().GetData())
diff = points[:, None, :] - points[None, :, :]
dist = np.sqrt((diff ** 2).sum(axis=2)) + np.eye(n) * 1e9
check(dist.min() >= d * (1 - 1e-12), "min pairwise distance %g < %g" % (dist.min(), d))
r = np.linalg.norm(points, axis=1)  # diameter 1 already: normalisation only recentres (at 0)
check(r.max() <= 0.5 * (1 + 1e-9) and r.min() >= 0.5 * math.cos(math.pi / 16) - 1e-9,
      "samples on the sphere: r in [%g, %g]" % (r.min(), r.max()))
check(out.GetFieldData().GetArray("Samples").GetValue(0) == n, "field data Samples")

exit_on_failures()
print("import test passed: leaven %s from %s, %d samples" % (leaven.__version__, leaven.__file__, n))

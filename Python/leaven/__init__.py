"""Leaven: triangle meshes into particles.

The functions take a mesh (a file path, a VTK dataset or algorithm, or a pair
of numpy arrays) and return a result holding numpy arrays::

    import leaven
    samples = leaven.sample_surface("bunny.obj", min_distance=0.002)
    samples.positions            # (n, 3) float64
    samples["Radius"]            # every point array by name
    samples.statistics["Samples"]
    samples.save("bunny-samples.ply")
    leaven.sampling_quality(samples, "bunny.obj").statistics["LargestGapRatio"]

    fluid = leaven.sample_volume_grid((vertices, triangles), lattice="fcc")

The VTK filters themselves (vtkSurfaceSampler, vtkVolumeGridSampler, ...) are
here too, from the compiled module ``LeavenFilters``. Both need the VTK that
ParaView ships (``vtkmodules``): use pvpython, pvbatch, or Debian's
/usr/bin/python3 with python3-paraview installed.
"""

import importlib.util as _importlib_util
import os as _os
import sys as _sys

_HERE = _os.path.dirname(_os.path.abspath(__file__))
_NEEDS_PARAVIEW = ("Leaven needs the VTK that ParaView 5.11 ships: run it with pvpython or pvbatch, or with "
                   "Debian's /usr/bin/python3 and the package python3-paraview (a pyenv or venv Python does "
                   "not see it)")


def _import_vtk():
    """Loads the VTK modules the wrapped classes derive from, so that their
    Python types exist when LeavenFilters registers its own."""
    try:
        import vtkmodules.vtkCommonCore  # noqa: F401
        import vtkmodules.vtkCommonDataModel  # noqa: F401
        import vtkmodules.vtkCommonExecutionModel  # noqa: F401
        import vtkmodules.vtkIOCore  # noqa: F401  (vtkWriter, base of the Leaven writers)
    except ImportError as error:
        raise ImportError("%s. This Python (%s) cannot import vtkmodules: %s"
                          % (_NEEDS_PARAVIEW, _sys.executable, error)) from error


def _import_compiled():
    """The compiled module LeavenFilters, with a plain message when it is missing or does not load."""
    name = __name__ + ".LeavenFilters"
    if _importlib_util.find_spec(name) is None:
        raise ModuleNotFoundError(
            "the compiled module LeavenFilters was not found in %s (a file LeavenFilters*.so beside this "
            "__init__.py): build Leaven with -DLEAVEN_BUILD_PARAVIEW=ON and put the build's or the install's "
            "site-packages folder on PYTHONPATH. %s." % (_HERE, _NEEDS_PARAVIEW), name=name, path=_HERE)
    try:
        from . import LeavenFilters
    except ImportError as error:
        raise ImportError("the compiled module LeavenFilters in %s could not be loaded: %s. %s."
                          % (_HERE, error, _NEEDS_PARAVIEW), name=name, path=_HERE) from error
    return LeavenFilters


_import_vtk()
_filters = _import_compiled()
from .LeavenFilters import *  # noqa: E402,F401,F403

from ._errors import LeavenError, LeavenWarning  # noqa: E402
from .api import (sample_surface, sample_volume_blue_noise, sample_volume_grid, sampling_quality,  # noqa: E402
                  signed_distance)
from ._results import Particles, Quality, SignedDistance  # noqa: E402

__version__ = "@PROJECT_VERSION@"
__all__ = sorted([name for name in dir(_filters) if name.startswith("vtk")] + [
    "LeavenError", "LeavenWarning", "Particles", "Quality", "SignedDistance",
    "sample_surface", "sample_volume_blue_noise", "sample_volume_grid", "sampling_quality", "signed_distance"])

"""Leaven: triangle meshes into particles, as VTK filters.

    import leaven
    sampler = leaven.vtkSurfaceSampler()

The classes come from the wrapped ``LeavenFilters`` module, which needs the
VTK that ParaView ships (``vtkmodules``): use pvpython, pvbatch or a Python
that sees ParaView's packages.
"""

# Load the VTK modules the wrapped classes derive from first, so that their
# Python types exist when LeavenFilters registers its own.
import vtkmodules.vtkCommonCore  # noqa: F401
import vtkmodules.vtkCommonDataModel  # noqa: F401
import vtkmodules.vtkCommonExecutionModel  # noqa: F401
import vtkmodules.vtkIOCore  # noqa: F401  (vtkWriter, base of the Leaven writers)

from . import LeavenFilters as _filters
from .LeavenFilters import *  # noqa: F401,F403

__version__ = "@PROJECT_VERSION@"
__all__ = sorted(name for name in dir(_filters) if name.startswith("vtk"))

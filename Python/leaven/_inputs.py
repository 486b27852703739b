"""Mesh inputs of the leaven functions: file paths, VTK objects, numpy arrays."""

import errno
import os

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkIdTypeArray, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkDataObject, vtkDataSet, vtkPointSet, vtkPolyData
from vtkmodules.vtkCommonExecutionModel import vtkAlgorithm, vtkAlgorithmOutput

from ._errors import MessageCapture
from .LeavenFilters import vtkLeavenMeshReader

MESH_KINDS = ("a file path, a vtkDataSet (vtkPolyData, ...), a vtkAlgorithm or vtkAlgorithmOutput, "
              "or a pair (vertices, triangles) of arrays of shapes (n, 3) and (m, 3)")


def read_mesh(path, require_surface=True):
    """Reads the mesh file \\p path through vtkLeavenMeshReader (the command line's reader).

    FileNotFoundError for a missing file, ValueError for an unknown extension,
    LeavenError with the reader's message for anything else it refuses (with \\p require_surface, a file
    without polygons too; without it point sets are read as they are).
    """
    path = os.fspath(path)
    if not os.path.isfile(path):
        raise FileNotFoundError(errno.ENOENT, "mesh file not found", path)
    if not vtkLeavenMeshReader.CanReadExtension(path):
        raise ValueError("cannot read %r: the mesh formats are %s"
                         % (path, vtkLeavenMeshReader.GetSupportedExtensions()))
    reader = vtkLeavenMeshReader()
    reader.SetFileName(path)
    reader.SetRequireSurface(require_surface)
    with MessageCapture(reader) as capture:
        reader.Update()
    capture.raise_errors("vtkLeavenMeshReader")
    return reader.GetOutput()


def _vtk_array(values, array_type, components):
    """A VTK array owning a copy of \\p values (converted to its type): it does not share numpy memory."""
    array = array_type()
    array.SetNumberOfComponents(components)
    array.SetNumberOfTuples(values.shape[0])
    if values.shape[0]:
        vtk_to_numpy(array).reshape(values.shape)[...] = values
    return array


def polydata_from_arrays(vertices, triangles):
    """A vtkPolyData of the triangles (m, 3) (indices into vertices) over the vertices (n, 3).

    Both are copied (into double coordinates and 64-bit ids), so the arrays may
    change or go afterwards. ValueError names what is wrong with them.
    """
    v = np.asarray(vertices)
    t = np.asarray(triangles)
    if v.ndim != 2 or v.shape[1] != 3:
        raise ValueError("vertices must be an array of shape (n, 3), got shape %s" % (v.shape,))
    if v.dtype.kind not in "fiu":
        raise ValueError("vertices must hold real numbers, got dtype %s" % v.dtype)
    if t.ndim != 2 or t.shape[1] != 3:
        raise ValueError("triangles must be an array of shape (m, 3) of vertex indices, got shape %s" % (t.shape,))
    if t.dtype.kind not in "iu":
        raise ValueError("triangles must hold integer vertex indices, got dtype %s" % t.dtype)
    if t.size:
        low, high = t.min(), t.max()
        if low < 0 or high >= v.shape[0]:
            bad = int(low) if low < 0 else int(high)
            row = int(np.argmax((t == bad).any(axis=1)))
            raise ValueError("triangle %d uses vertex index %d, outside [0, %d) (there are %d vertices)"
                             % (row, bad, v.shape[0], v.shape[0]))
    points = vtkPoints()
    points.SetData(_vtk_array(v, vtkDoubleArray, 3))
    offsets = _vtk_array(np.arange(0, 3 * t.shape[0] + 1, 3, dtype=np.int64)[:, None], vtkIdTypeArray, 1)
    connectivity = _vtk_array(t.reshape(-1, 1), vtkIdTypeArray, 1)
    cells = vtkCellArray()
    cells.SetData(offsets, connectivity)
    polydata = vtkPolyData()
    polydata.SetPoints(points)
    polydata.SetPolys(cells)
    return polydata


def polydata_from_points(points):
    """A vtkPolyData of the points (n, 3), one vertex cell each; copied, as polydata_from_arrays() does."""
    p = np.asarray(points)
    if p.ndim != 2 or p.shape[1] != 3 or p.dtype.kind not in "fiu":
        raise ValueError("points must be an array of shape (n, 3) of real numbers, got shape %s and dtype %s"
                         % (p.shape, p.dtype))
    vtk_points = vtkPoints()
    vtk_points.SetData(_vtk_array(p, vtkDoubleArray, 3))
    ids = np.arange(p.shape[0], dtype=np.int64)
    cells = vtkCellArray()
    cells.SetData(_vtk_array(np.append(ids, p.shape[0])[:, None], vtkIdTypeArray, 1),
                  _vtk_array(ids[:, None], vtkIdTypeArray, 1))
    polydata = vtkPolyData()
    polydata.SetPoints(vtk_points)
    polydata.SetVerts(cells)
    return polydata


POINT_KINDS = ("a leaven.Particles result, a vtkPointSet (vtkPolyData, ...), a vtkAlgorithm or "
               "vtkAlgorithmOutput, an array of shape (n, 3), or a particle file (.vtp .vtk .ply ...)")


def as_points_input(points):
    """(kind, object) as as_input() gives, for a particle set."""
    if isinstance(points, (str, bytes, os.PathLike)):
        return "data", read_mesh(points, require_surface=False)
    if hasattr(points, "polydata") and isinstance(points.polydata, vtkPointSet):
        return "data", points.polydata
    if isinstance(points, (vtkAlgorithm, vtkAlgorithmOutput)):
        return as_input(points, "points")
    if isinstance(points, vtkPointSet):
        return "data", points
    if isinstance(points, vtkDataObject):
        raise TypeError("points must be a vtkPointSet, got a %s" % points.GetClassName())
    if isinstance(points, (np.ndarray, list, tuple)):
        return "data", polydata_from_points(points)
    raise TypeError("points must be %s; got %s" % (POINT_KINDS, type(points).__name__))


def _is_array_pair(mesh):
    return isinstance(mesh, (tuple, list)) and len(mesh) == 2 and not any(isinstance(m, (str, bytes)) for m in mesh)


def as_input(mesh, what="mesh"):
    """(kind, object): ("connection", vtkAlgorithmOutput) or ("data", vtkDataSet) for any accepted mesh."""
    if isinstance(mesh, (str, bytes, os.PathLike)):
        return "data", read_mesh(mesh)
    if isinstance(mesh, vtkAlgorithm):
        return "connection", mesh.GetOutputPort()
    if isinstance(mesh, vtkAlgorithmOutput):
        return "connection", mesh
    if isinstance(mesh, vtkDataSet):
        return "data", mesh
    if isinstance(mesh, vtkDataObject):
        raise TypeError("%s must be a vtkDataSet, got a %s" % (what, mesh.GetClassName()))
    if _is_array_pair(mesh):
        return "data", polydata_from_arrays(*mesh)
    raise TypeError("%s must be %s; got %s" % (what, MESH_KINDS, type(mesh).__name__))


def as_input_list(meshes, what="obstacles"):
    """as_input() of each mesh of a list; one mesh (not in a list) is accepted too."""
    if meshes is None:
        return []
    single = isinstance(meshes, (str, bytes, os.PathLike, vtkDataObject, vtkAlgorithm, vtkAlgorithmOutput)) or (
        _is_array_pair(meshes) and all(isinstance(m, np.ndarray) for m in meshes))
    if not single and not isinstance(meshes, (list, tuple)):
        raise TypeError("%s must be a list of meshes, each %s; got %s" % (what, MESH_KINDS, type(meshes).__name__))
    items = [meshes] if single else list(meshes)
    return [as_input(m, "%s[%d]" % (what, i)) for i, m in enumerate(items)]

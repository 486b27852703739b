"""What the leaven functions return: the VTK output seen through numpy."""

import os

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkDataArray, vtkStringArray

from ._errors import LeavenError, MessageCapture
from .LeavenFilters import vtkLeavenImageWriter, vtkLeavenParticleWriter


def _field_value(array):
    """One field-data array as Python: a number, a string or a tuple for one tuple; else a numpy array."""
    if isinstance(array, vtkStringArray):
        values = [array.GetValue(i) for i in range(array.GetNumberOfValues())]
        return values[0] if len(values) == 1 else values
    if not isinstance(array, vtkDataArray):
        return None
    values = vtk_to_numpy(array).copy()
    if array.GetNumberOfTuples() != 1:
        return values
    flat = values.reshape(-1).tolist()
    return flat[0] if len(flat) == 1 else tuple(flat)


def _field_data(dataset):
    fd = dataset.GetFieldData()
    result = {}
    for i in range(fd.GetNumberOfArrays()):
        array = fd.GetAbstractArray(i)
        value = _field_value(array)
        if value is not None:
            result[array.GetName()] = value
    return result


def _point_arrays(dataset):
    """Every numeric point array, as numpy views of the VTK memory (name -> (n,) or (n, k))."""
    pd = dataset.GetPointData()
    arrays = {}
    for i in range(pd.GetNumberOfArrays()):
        array = pd.GetAbstractArray(i)
        if isinstance(array, vtkDataArray) and array.GetName():
            arrays[array.GetName()] = vtk_to_numpy(array)
    return arrays


class PointData(dict):
    """The point arrays by name, also as attributes: ``point_data.Radius``."""

    def __getattr__(self, name):
        try:
            return self[name]
        except KeyError:
            raise AttributeError("no point array %r; the arrays are %s" % (name, ", ".join(self) or "none")) from None

    def __dir__(self):
        return list(super().__dir__()) + list(self)


class Result:
    """Common to every result: the dataset, its point arrays and its field data."""

    def __init__(self, dataset, filter_name, parameter_names):
        self._dataset = dataset
        self.filter_name = filter_name
        #: every field-data record (name -> number, string, tuple or array)
        self.field_data = _field_data(dataset)
        #: the filter's parameters as recorded (field entries named like a filter property, plus the preparation map)
        self.parameters = {k: v for k, v in self.field_data.items()
                           if k in parameter_names or k.startswith("ToPrepared")}
        #: everything else the filter recorded: counts, volumes, timings ...
        self.statistics = {k: v for k, v in self.field_data.items() if k not in self.parameters}
        self._split_field_data()
        #: every point array, name -> numpy array sharing memory with the dataset
        self.point_data = PointData(_point_arrays(dataset))

    def _split_field_data(self):
        """Subclasses that tell their records apart otherwise redefine parameters and statistics here."""

    @property
    def arrays(self):
        """The point arrays (name -> numpy array), as a plain dict."""
        return dict(self.point_data)

    def __getitem__(self, name):
        try:
            return self.point_data[name]
        except KeyError:
            raise KeyError("no point array %r; the arrays are %s" % (name, ", ".join(self.point_data) or "none")) \
                from None

    def __contains__(self, name):
        return name in self.point_data

    def __len__(self):
        return self._dataset.GetNumberOfPoints()

    def _save(self, path, writer_class):
        """Writes through \\p writer_class (the format by extension, through a temporary file renamed into place)."""
        path = os.fspath(path)
        if writer_class.GetFormatFromFileName(path) == writer_class.UNKNOWN:
            raise ValueError("cannot save %r: the formats are %s" % (path, writer_class.GetSupportedExtensions()))
        writer = writer_class()
        writer.SetFileName(path)
        writer.SetInputData(self._dataset)
        with MessageCapture(writer) as capture:
            written = writer.Write()
        capture.raise_errors(writer_class.__name__)
        if not written:
            raise LeavenError("%s: writing %s failed" % (writer_class.__name__, path))


class Particles(Result):
    """Particles made by a Leaven sampler.

    - ``positions``: (n, 3) float64 centres, in the output frame (the input's
      units unless output_frame='prepared');
    - ``point_data`` / ``arrays`` / ``result["Radius"]``: every point array by name;
    - ``parameters`` and ``statistics``: the field data the filter wrote
      (``statistics`` holds counts, volumes and timings);
    - ``polydata``: the vtkPolyData itself (the numpy arrays are views of it);
    - ``save(path)``: writes the particles (.vtp .vtk .ply .csv .xyz).
    """

    @property
    def polydata(self):
        """The vtkPolyData (the filter's output, detached from the filter)."""
        return self._dataset

    @property
    def positions(self):
        """(n, 3) float64 particle centres (a view of the polydata's points)."""
        points = self._dataset.GetPoints()
        if points is None or points.GetNumberOfPoints() == 0:
            return np.empty((0, 3))
        return vtk_to_numpy(points.GetData())

    def save(self, path):
        """Writes the particles through vtkLeavenParticleWriter, the format by extension: .vtp (everything),
        .vtk (legacy, as SPlisHSPlasH reads it), .ply (binary, double positions, every point array),
        .csv (a header, full precision), .xyz (positions). No partial file is left on an error."""
        self._save(path, vtkLeavenParticleWriter)

    def __repr__(self):
        details = ["%d particles from %s" % (len(self), self.filter_name)]
        for name in ("MinimumDistance", "Radius"):
            if isinstance(self.parameters.get(name), float):
                details.append("%s %g" % (name, self.parameters[name]))
                break
        unit = self.field_data.get("LengthUnit")
        if unit:
            details.append("lengths in %s" % unit)
        details.append("point arrays %s" % (", ".join(self.point_data) or "none"))
        return "<leaven.Particles: %s>" % "; ".join(details)


class SignedDistance(Result):
    """A signed distance field sampled on an image (vtkSignedDistanceField).

    - ``grid("SignedDistance")``: the values as an (nx, ny, nz) array indexed
      [i, j, k] (``grid("Gradient")``: (nx, ny, nz, 3));
    - ``origin``, ``spacing``, ``dimensions``: the image's geometry, in the
      output frame; ``positions``: every image point, (nx*ny*nz, 3) float64;
    - ``point_data`` / ``arrays`` / ``result["SignedDistance"]``: flat point
      arrays (x fastest, as VTK stores them);
    - ``parameters``, ``statistics``: the field data (leaves, degrees, bytes, build time ...);
    - ``image``: the vtkImageData; ``save(path)``: writes it (.vti, .vtk).
    """

    @property
    def image(self):
        """The vtkImageData (the filter's output, detached from the filter)."""
        return self._dataset

    @property
    def origin(self):
        return tuple(self._dataset.GetOrigin())

    @property
    def spacing(self):
        return tuple(self._dataset.GetSpacing())

    @property
    def dimensions(self):
        """Points along x, y and z."""
        return tuple(self._dataset.GetDimensions())

    @property
    def positions(self):
        """(nx*ny*nz, 3) float64 coordinates of the image points, in VTK's order (x fastest)."""
        nx, ny, nz = self.dimensions
        axes = [self.origin[a] + self.spacing[a] * np.arange(n) for a, n in enumerate((nx, ny, nz))]
        z, y, x = np.meshgrid(axes[2], axes[1], axes[0], indexing="ij")
        return np.column_stack([x.ravel(), y.ravel(), z.ravel()])

    def grid(self, name="SignedDistance"):
        """The point array \\p name as an (nx, ny, nz[, k]) array indexed [i, j, k] (a view)."""
        values = self[name]
        nx, ny, nz = self.dimensions
        shaped = values.reshape((nz, ny, nx) + values.shape[1:])
        return shaped.transpose((2, 1, 0) + tuple(range(3, shaped.ndim)))

    def save(self, path):
        """Writes the image with its arrays and field data through vtkLeavenImageWriter (.vti, legacy .vtk)."""
        self._save(path, vtkLeavenImageWriter)

    def __repr__(self):
        return "<leaven.SignedDistance: %d x %d x %d points, spacing %g, %s leaves; point arrays %s>" % (
            self.dimensions + (self.spacing[0], self.field_data.get("SdfLeaves", "?"),
                               ", ".join(self.point_data) or "none"))


def field_array_addresses(dataset):
    """Name -> address of each field-data array: what a filter's output still shares with its input."""
    fd = dataset.GetFieldData()
    arrays = (fd.GetAbstractArray(i) for i in range(fd.GetNumberOfArrays()))
    return {a.GetName(): a.GetAddressAsString("vtkAbstractArray") for a in arrays if a is not None}


class Quality(Particles):
    """The particles measured by vtkSamplingQuality (leaven.sampling_quality).

    As leaven.Particles, with the point arrays ``SpacingRatio`` (distance to
    the nearest other particle over the spacing s), ``Density`` (SPH density)
    and, with a mesh, ``SignedDistance`` and ``Clearance`` added to the
    input's. ``statistics`` holds the summaries this measurement wrote
    (MinimumSpacingRatio, LargestGapRatio, FractionInside, DensityMean,
    DensitySpread ...), ``parameters`` its Quality* records, and
    ``input_field_data`` what the particles carried already (a sampler's
    records, for instance).
    """

    def __init__(self, dataset, filter_name, parameter_names, input_fields):
        self._input_fields = input_fields
        super().__init__(dataset, filter_name, parameter_names)

    def _split_field_data(self):
        before = self._input_fields
        now = field_array_addresses(self._dataset)
        written = {name for name, address in now.items() if before.get(name) != address}
        #: the field data the particles had before they were measured
        self.input_field_data = {k: v for k, v in self.field_data.items() if k not in written}
        self.parameters = {k: v for k, v in self.field_data.items() if k in written and k.startswith("Quality")}
        self.statistics = {k: v for k, v in self.field_data.items() if k in written and k not in self.parameters}

    def __repr__(self):
        summary = ", ".join("%s %.4g" % (k, self.statistics[k]) for k in
                            ("MinimumSpacingRatio", "LargestGapRatio", "FractionInside", "DensitySpread")
                            if isinstance(self.statistics.get(k), float))
        return "<leaven.Quality: %d particles; %s; point arrays %s>" % (
            len(self), summary or "no summary", ", ".join(self.point_data) or "none")

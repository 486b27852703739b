"""The leaven functions: a mesh in, particles (or a distance field) out, as numpy arrays.

Each function runs one Leaven VTK filter: its keyword options are the
filter's properties in snake_case, with the filter's own defaults, ranges and
documentation (see _options.py), so they cannot drift apart.
"""

import inspect
import textwrap

from . import LeavenFilters as _filters
from ._errors import MessageCapture
from ._inputs import MESH_KINDS, POINT_KINDS, as_input, as_input_list, as_points_input
from ._options import Options
from ._results import Particles, Quality, SignedDistance, field_array_addresses

_UNITS = ("Units: lengths (minimum_distance, radius) are in the input's own units while normalize_mesh is off, and "
          "fractions of the longest bounding-box side when it is on (the paper's workflow); scale multiplies the "
          "prepared mesh per axis. A length of 0 is automatic: 0.02 of the prepared mesh's longest bounding-box "
          "side. Results are in the frame output_frame names (input_units: they overlay the input); the field "
          "data's LengthUnit says which, and the parameters record the lengths used.")


def _connect(algorithm, port, source):
    kind, obj = source
    if port == 0:
        (algorithm.SetInputConnection if kind == "connection" else algorithm.SetInputData)(port, obj)
    else:
        (algorithm.AddObstacleConnection if kind == "connection" else algorithm.AddObstacleData)(obj)


class _Function:
    """One public function: a filter class, its options and the result type."""

    def __init__(self, filter_class, result_type, takes_obstacles):
        self.filter_class = filter_class
        self.result_type = result_type
        self.takes_obstacles = takes_obstacles
        self.options = Options(filter_class)

    def __call__(self, mesh, obstacles, options):
        algorithm = self.filter_class()
        self.options.apply(algorithm, options)  # bad keywords fail before any file is read
        _connect(algorithm, 0, as_input(mesh))
        for obstacle in as_input_list(obstacles):
            _connect(algorithm, 1, obstacle)
        return self.result_type(self.run(algorithm), self.filter_class.__name__, self.options.parameter_names())

    def run(self, algorithm):
        """Updates \\p algorithm, raising its errors and warning its warnings; its output, detached."""
        with MessageCapture(algorithm) as capture:
            algorithm.Update()
        name = self.filter_class.__name__
        capture.raise_errors(name)
        capture.issue_warnings(name, stacklevel=4)
        output = algorithm.GetOutputDataObject(0)
        detached = output.NewInstance()
        detached.ShallowCopy(output)  # the filter (and its cached fields) can go
        return detached

    def signature(self):
        mesh = inspect.Parameter("mesh", inspect.Parameter.POSITIONAL_OR_KEYWORD)
        leading = [mesh]
        if self.takes_obstacles:
            leading.append(inspect.Parameter("obstacles", inspect.Parameter.KEYWORD_ONLY, default=None))
        return self.options.signature(*leading)

    def document(self, summary, returns):
        obstacles = ""
        if self.takes_obstacles:
            obstacles = ("\nobstacles: a list of closed meshes (each as mesh can be) in the input's coordinates; "
                         "no particle enters one or comes closer to it than surface_clearance * r.\n")
        text = "%s\n\nmesh: %s.\n%s\n%s\n" % (summary, MESH_KINDS, obstacles, _UNITS)
        options = ("Options (keyword only; defaults are those of a new %s, which documents them the same way):\n%s\n"
                   % (self.filter_class.__name__, self.options.document()))
        raises = ("Raises leaven.LeavenError (a ValueError) with the filter's message when it fails; TypeError for "
                  "an unknown option (naming the valid ones) or a wrong type; ValueError for a value out of range "
                  "or malformed arrays; FileNotFoundError for a missing file. Filter warnings go to Python's "
                  "warnings module as leaven.LeavenWarning.")
        wrap = "\n\n".join(textwrap.fill(p, 100) for p in text.strip().split("\n\n"))
        return "%s\n\n%s\n%s\n\n%s" % (wrap, options, textwrap.fill("Returns " + returns, 100),
                                         textwrap.fill(raises, 100))


class _QualityFunction(_Function):
    """sampling_quality: particles on port 0, the optional mesh on port 1."""

    def __call__(self, points, mesh, options):
        algorithm = self.filter_class()
        self.options.apply(algorithm, options)
        kind, particles = as_points_input(points)
        (algorithm.SetInputConnection if kind == "connection" else algorithm.SetInputData)(0, particles)
        if mesh is not None:
            kind, surface = as_input(mesh)
            (algorithm.SetMeshConnection if kind == "connection" else algorithm.SetMeshData)(surface)
        output = self.run(algorithm)
        measured = algorithm.GetInputDataObject(0, 0)
        return Quality(output, self.filter_class.__name__, self.options.parameter_names(),
                       field_array_addresses(measured))

    def signature(self):
        points = inspect.Parameter("points", inspect.Parameter.POSITIONAL_OR_KEYWORD)
        mesh = inspect.Parameter("mesh", inspect.Parameter.POSITIONAL_OR_KEYWORD, default=None)
        return self.options.signature(points, mesh)

    def document(self, summary, returns):
        text = ("%s\n\npoints: %s. Their Spacing point array (the samplers write it) gives the spacing s unless "
                "spacing is set; their Radius array the particle radius.\n\nmesh (optional): the surface they sample "
                "or fill, in the same coordinates; %s." % (summary, POINT_KINDS, MESH_KINDS))
        options = "Options (keyword only; defaults are those of a new %s):\n%s\n" % (
            self.filter_class.__name__, self.options.document())
        raises = ("Raises leaven.LeavenError with the filter's message (for instance: no spacing given and no "
                  "Spacing array); TypeError and ValueError for bad options or arrays.")
        wrap = "\n\n".join(textwrap.fill(p, 100) for p in text.split("\n\n"))
        return "%s\n\n%s\n%s\n\n%s" % (wrap, options, textwrap.fill("Returns " + returns, 100),
                                         textwrap.fill(raises, 100))


def _public(function, summary, returns):
    """Gives \\p function its documentation and signature from the filter."""
    impl = _IMPLEMENTATIONS[function.__name__]
    function.__doc__ = impl.document(summary, returns)
    function.__signature__ = impl.signature()
    return function


_IMPLEMENTATIONS = {
    "sample_surface": _Function(_filters.vtkSurfaceSampler, Particles, takes_obstacles=False),
    "sample_volume_grid": _Function(_filters.vtkVolumeGridSampler, Particles, takes_obstacles=True),
    "sample_volume_blue_noise": _Function(_filters.vtkVolumeBlueNoiseSampler, Particles, takes_obstacles=True),
    "signed_distance": _Function(_filters.vtkSignedDistanceField, SignedDistance, takes_obstacles=False),
    "sampling_quality": _QualityFunction(_filters.vtkSamplingQuality, Quality, takes_obstacles=False),
}


def sample_surface(mesh, **options):
    return _IMPLEMENTATIONS["sample_surface"](mesh, None, options)


def sample_volume_grid(mesh, *, obstacles=None, **options):
    return _IMPLEMENTATIONS["sample_volume_grid"](mesh, obstacles, options)


def sample_volume_blue_noise(mesh, *, obstacles=None, **options):
    return _IMPLEMENTATIONS["sample_volume_blue_noise"](mesh, obstacles, options)


def signed_distance(mesh, **options):
    return _IMPLEMENTATIONS["signed_distance"](mesh, None, options)


def sampling_quality(points, mesh=None, **options):
    return _IMPLEMENTATIONS["sampling_quality"](points, mesh, options)


_PARTICLES = ("a leaven.Particles: positions ((n, 3) float64), point_data / arrays (every point array by name, "
              "also result['Radius']), parameters and statistics (the field data), polydata, len(), save(path).")
_public(sample_surface, "Poisson-disk samples on the surface of a triangle mesh (vtkSurfaceSampler): no two "
        "closer than minimum_distance d and, with fill_gaps, every surface point within d of a sample.",
        _PARTICLES)
_public(sample_volume_grid, "Particles on a lattice inside a closed mesh (vtkVolumeGridSampler): nearest-neighbour "
        "distance exactly 2 radius, a lattice point kept exactly when it lies inside with its clearance.",
        _PARTICLES)
_public(sample_volume_blue_noise, "Blue-noise particles inside a closed mesh (vtkVolumeBlueNoiseSampler): dart "
        "throwing with minimum distance 2 radius, optionally maximal and SPH-relaxed.", _PARTICLES)
_public(signed_distance, "The hp-adaptive signed distance field of a mesh (vtkSignedDistanceField), negative "
        "inside, sampled on an image over the padded bounding box.",
        "a leaven.SignedDistance: grid('SignedDistance') as an (nx, ny, nz) array, origin, spacing, dimensions, "
        "positions, point_data / arrays, parameters and statistics, image (the vtkImageData), save(path).")
_public(sampling_quality, "Measures a particle set (vtkSamplingQuality): each particle's nearest-neighbour "
        "distance over the intended spacing s and its SPH density (the blue-noise sampler's kernel) and, with the "
        "mesh, its exact signed distance and clearance; summaries such as the minimum spacing ratio, the largest "
        "gap found by random probes, the fraction inside and the density's mean and spread.",
        "a leaven.Quality: as leaven.Particles, with the point arrays SpacingRatio, Density (and with a mesh "
        "SignedDistance, Clearance), statistics (the summaries this measurement wrote), parameters (its Quality* "
        "records) and input_field_data (what the particles carried before).")

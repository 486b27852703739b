"""The keyword options of the leaven functions, read off the VTK filter classes.

Every settable property a Leaven filter class declares (a SetX / GetX pair
in the class or its Leaven base classes) is a keyword: X in snake_case. Its
kind (boolean, enumeration, integer, float, 3-vector), its allowed range,
its default and its documentation all come from the wrapped class and a
freshly constructed instance, so the filters stay the one source of truth.
"""

import inspect
import math
import numbers
import re
import textwrap

import numpy as np

# The command-line tool's spellings (--min-distance, --threads, ...), beside the full names.
ALIASES = {
    "min_distance": "minimum_distance",
    "norm": "distance_norm",
    "fill": "fill_gaps",
    "clearance": "surface_clearance",
    "normalize": "normalize_mesh",
    "max_particles": "maximum_particles",
    "sdf_max_depth": "sdf_maximum_depth",
    "sdf_max_degree": "sdf_maximum_degree",
    "max_depth": "maximum_depth",
    "max_degree": "maximum_degree",
    "threads": "number_of_threads",
    "probes": "number_of_probes",
    "set": "particle_set",
}


def snake_case(name):
    """MinimumDistance -> minimum_distance, SdfMaximumDepth -> sdf_maximum_depth."""
    return re.sub(r"(?<=[a-z0-9])(?=[A-Z])", "_", name).lower()


def _key(text):
    """What enumeration names are matched on: 'Face Centered Cubic' == 'face_centered_cubic' == 'FaceCenteredCubic'."""
    return re.sub(r"[^a-z0-9]", "", str(text).lower())


def _initials(text):
    """'Face Centered Cubic' -> 'fcc'; '' for single words."""
    words = re.findall(r"[A-Za-z][a-z0-9]*", str(text))
    return "".join(w[0] for w in words).lower() if len(words) > 1 else ""


def _documentation(method):
    """The header comment of a wrapped method: its docstring without the signature lines."""
    lines = (method.__doc__ or "").splitlines()
    last_signature = max([i for i, line in enumerate(lines) if line.startswith("C++:")], default=-1)
    text = " ".join(line.strip() for line in lines[last_signature + 1:] if line.strip())
    # The default the comment names is shown from the filter itself instead.
    return re.sub(r"\s*Default\b[^\n]*?\.(?=\s|$)", "", text).strip()


def _no_bound(high):
    """Whether a clamp's upper end is only the type's limit (VTK_DOUBLE_MAX, VTK_INT_MAX, VTK_ID_MAX)."""
    return high is None or high >= 1e299 or high in (2 ** 31 - 1, 2 ** 63 - 1)


class Property:
    """One filter property seen as a keyword option."""

    def __init__(self, cls, fresh, name):
        self.name = name
        self.keyword = snake_case(name)
        self.doc = _documentation(getattr(cls, "Set" + name))
        raw = getattr(fresh, "Get" + name)()
        self.minimum, self.maximum = self._range(fresh)
        values = self._enumeration_values(cls) if hasattr(cls, "Get%sAsString" % name) else []
        if hasattr(cls, name + "On"):
            self.kind, self.default = "bool", bool(raw)
        elif values:
            self.kind = "enum"
            self.choices = self._choices(cls, values)
            self.default = self.choices_by_value[raw]
        elif isinstance(raw, tuple):
            self.kind, self.default = "vector", raw
        elif isinstance(raw, int):
            self.kind, self.default = "int", raw
        else:
            self.kind, self.default = "float", raw

    def _range(self, fresh):
        low = getattr(fresh, "Get%sMinValue" % self.name, None)
        high = getattr(fresh, "Get%sMaxValue" % self.name, None)
        return (low() if low else None, high() if high else None)

    def _enumeration_values(self, cls):
        """The values of property X's enumeration: the clamp's range, or (a plain setter: invalid values
        are the core's error) the values its SetXToY() methods set."""
        if self.minimum is not None and self.maximum is not None:
            return list(range(int(self.minimum), int(self.maximum) + 1))
        scratch = cls()
        values = set()
        for method in sorted(m for m in dir(cls) if m.startswith("Set%sTo" % self.name)):
            getattr(scratch, method)()
            values.add(getattr(scratch, "Get" + self.name)())
        return sorted(values)

    def _choices(self, cls, values):
        """Accepted spellings -> value, from GetXAsString() of each value."""
        scratch = cls()
        labels = {}
        for value in values:
            getattr(scratch, "Set" + self.name)(value)
            labels[value] = getattr(scratch, "Get%sAsString" % self.name)()
        self.choices_by_value = {v: snake_case(label.replace(" ", "")) for v, label in labels.items()}
        words = {v: [w.lower() for w in re.findall(r"[A-Z][a-z0-9]*|[a-z0-9]+", label)] for v, label in labels.items()}
        choices = {}
        for value, label in labels.items():
            # one word no other label has, as the command line's "input", "box", "world"
            own = [w for w in words[value] if all(w not in words[o] for o in labels if o != value)]
            for spelling in [_key(label), _initials(label)] + (own if len(words[value]) > 1 else []):
                if spelling:
                    choices[spelling] = value
        return choices

    def describe_type(self):
        if self.kind == "enum":
            return " | ".join(repr(v) for v in self.choices_by_value.values())
        return {"bool": "bool", "int": "int", "float": "float", "vector": "3 floats, or 1 for all axes"}[self.kind]

    def convert(self, value):
        """The value to pass to SetX(); ValueError / TypeError naming the keyword otherwise."""
        converter = getattr(self, "_convert_" + self.kind)
        return converter(value)

    def _fail(self, kind, message, value):
        raise kind("%s %s, got %r" % (self.keyword, message, value))

    def _convert_bool(self, value):
        if isinstance(value, (bool, np.bool_)) or (isinstance(value, numbers.Integral) and value in (0, 1)):
            return 1 if value else 0
        self._fail(TypeError, "must be True or False", value)

    def _convert_enum(self, value):
        if isinstance(value, numbers.Integral) and not isinstance(value, (bool, np.bool_)):
            if int(value) in self.choices_by_value:
                return int(value)
        elif isinstance(value, str) and _key(value) in self.choices:
            return self.choices[_key(value)]
        self._fail(ValueError, "must be one of %s" % self.describe_type(), value)

    def _convert_number(self, value, integral):
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
            self._fail(TypeError, "must be a number", value)
        if integral and not isinstance(value, numbers.Integral):
            self._fail(TypeError, "must be an integer", value)
        converted = int(value) if integral else float(value)
        low, high = self.minimum, self.maximum
        if math.isnan(converted):
            self._fail(ValueError, "must be a number, not NaN", value)
        if low is not None and converted < low:
            self._fail(ValueError, "must be at least %r" % low if _no_bound(high) else "must be in [%r, %r]"
                       % (low, high), value)
        if high is not None and converted > high:
            self._fail(ValueError, "must be at most %r" % high, value)
        return converted

    def _convert_int(self, value):
        return self._convert_number(value, integral=True)

    def _convert_float(self, value):
        return self._convert_number(value, integral=False)

    def _convert_vector(self, value):
        if isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_)):
            return (float(value),) * 3
        array = np.asarray(value) if not isinstance(value, str) else None
        if array is None or array.shape != (3,) or array.dtype.kind not in "fiu":
            self._fail(TypeError, "must be 3 numbers (or one for all axes)", value)
        return tuple(float(v) for v in array)


class Options:
    """The keyword options of one filter class."""

    def __init__(self, cls, exclude=()):
        fresh = cls()
        self.filter_name = cls.__name__
        names = []
        for klass in cls.__mro__:
            if not klass.__module__.endswith("LeavenFilters"):
                continue
            for attr in klass.__dict__:
                name = attr[3:]
                if attr.startswith("Set") and name not in names and name not in exclude and hasattr(cls, "Get" + name):
                    names.append(name)
        self.properties = {}
        for name in names:
            default = getattr(fresh, "Get" + name)()
            if isinstance(default, (int, float)) or (isinstance(default, tuple) and len(default) == 3):
                prop = Property(cls, fresh, name)
                self.properties[prop.keyword] = prop
        self.aliases = {a: k for a, k in ALIASES.items() if k in self.properties}

    def names(self):
        return sorted(self.properties)

    def apply(self, algorithm, options):
        """Sets every keyword of \\p options on \\p algorithm; TypeError for an unknown one."""
        seen = {}
        for keyword, value in options.items():
            full = self.aliases.get(keyword, keyword)
            if full not in self.properties:
                raise TypeError("unknown option %r for %s; valid options: %s" % (
                    keyword, self.filter_name, ", ".join(self.names() + sorted(self.aliases))))
            if full in seen:
                raise TypeError("option %s given twice (as %s and %s)" % (full, seen[full], keyword))
            seen[full] = keyword
            prop = self.properties[full]
            converted = prop.convert(value)
            setter = getattr(algorithm, "Set" + prop.name)
            try:
                setter(*converted) if prop.kind == "vector" else setter(converted)
            except OverflowError:
                raise ValueError("%s = %r is out of range for the filter's integer type" % (keyword, value)) from None

    def parameter_names(self):
        """The filter's property names (CamelCase), to tell parameters from statistics in field data."""
        return {p.name for p in self.properties.values()}

    def signature(self, *leading):
        """An inspect.Signature: the \\p leading parameters, then every option as keyword-only with its default."""
        params = list(leading)
        for keyword in self.names():
            params.append(inspect.Parameter(keyword, inspect.Parameter.KEYWORD_ONLY,
                                            default=self.properties[keyword].default))
        return inspect.Signature(params)

    def document(self):
        """One paragraph per option: name, type, default, aliases and the filter's own documentation."""
        by_target = {}
        for alias, target in self.aliases.items():
            by_target.setdefault(target, []).append(alias)
        lines = []
        for keyword in self.names():
            prop = self.properties[keyword]
            also = "; also %s" % ", ".join(by_target[keyword]) if keyword in by_target else ""
            doc = prop.doc or prop.name
            if prop.kind == "enum":
                doc += " Also accepted: the value's number, its initials or a word only it has (%s)." % ", ".join(
                    repr(c) for c in prop.choices if all(c != _key(v) for v in prop.choices_by_value.values()))
            lines.append("    %s (%s; default %r%s)\n%s" % (
                keyword, prop.describe_type(), prop.default, also,
                textwrap.fill(doc, 100, initial_indent=" " * 8, subsequent_indent=" " * 8)))
        return "\n".join(lines)

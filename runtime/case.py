"""Case files: read and validate a TOML case (DESIGN.md section 5) into frozen records.

    load_case(source)            a path to a TOML file, or the name of a bundled case
    parse_case(data, source)     validate an already parsed dict
    bundled_cases()              [(name, one-line description), ...] of the bundled cases

Every mistake raises :class:`CaseError` (a ``ValueError``) with one message that names the
table and key, the offending value and what is allowed, e.g.
``[material] nu = 0.7: must satisfy -1 < nu < 0.5``. Unknown tables and keys are errors;
nothing is silently ignored or clipped. Units are SI. Vectors are tuples of floats.
"""

from __future__ import annotations

import difflib
import math
import numbers
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar, Mapping, Optional, Union

import numpy as np
import tomllib

# The allowed values of each concept, from the module that implements it.
from ancf.damping import DAMPING_MODELS, DAMPING_PARAMS
from ancf.element import MAX_GAUSS
from ancf.mesh import EDGES
from ancf.model import BOUNDARY_TYPES
from ancf.multibody import JOINTS, ORIENTATIONS

__all__ = [
    "CaseError", "Case", "Plate", "Material", "Mesh", "Boundary", "EdgeLoad", "PointLoad",
    "PressureLoad", "Body", "Damping", "Solver", "Modes", "Output", "Sweep",
    "EDGES", "BOUNDARY_TYPES", "JOINTS", "ORIENTATIONS", "DAMPING_MODELS", "METHODS", "NEWTON",  # noqa: F822 (__getattr__)
    "MODES_ABOUT",
    "DEFAULT_GRAVITY", "SAMPLES", "load_case", "parse_case", "parse_sweep", "read_case_data", "bundled_cases",
]


def __getattr__(name):
    """METHODS and NEWTON, ancf.dynamic's (imported when asked for: see _solver)."""
    if name in ("METHODS", "NEWTON"):
        from ancf import dynamic
        return getattr(dynamic, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


Vec2 = tuple[float, float]
Vec3 = tuple[float, float, float]

MODES_ABOUT = ("undeformed", "static")
SAMPLES = ("grid", "random", "lhs")   # [sweep] sample, ancf sweep --sample
DEFAULT_GRAVITY: Vec3 = (0.0, 0.0, -9.81)


class CaseError(ValueError):
    """A mistake in a case; the message names the table, the key and what is allowed."""


# ----------------------------------------------------------------------------- records

@dataclass(frozen=True)
class Plate:
    length: float      # a, along p1 (m)
    width: float       # b, along p2 (m)
    thickness: float   # h (m)


@dataclass(frozen=True)
class Material:
    """Orthotropic constants; an isotropic material has E11 = E22 = E, G12 = E/(2(1+nu))."""
    density: float
    E11: float
    E22: float
    G12: float
    nu12: float
    isotropic: bool

    @property
    def nu21(self) -> float:
        return self.nu12 * self.E22 / self.E11


@dataclass(frozen=True)
class Mesh:
    n1: int = 6
    n2: int = 2


@dataclass(frozen=True)
class Boundary:
    edge: str   # one of EDGES
    type: str   # one of BOUNDARY_TYPES


@dataclass(frozen=True)
class EdgeLoad:
    """Dead line load along an edge (N/m)."""
    edge: str
    force_per_length: Vec3
    kind: ClassVar[str] = "edge"


@dataclass(frozen=True)
class PointLoad:
    """Dead point force (N) at material point (p1, p2)."""
    point: Vec2
    force: Vec3
    kind: ClassVar[str] = "point"


@dataclass(frozen=True)
class PressureLoad:
    """Dead surface pressure (N/m²) acting along −z."""
    pressure: float
    kind: ClassVar[str] = "pressure"


@dataclass(frozen=True)
class Body:
    mass: float
    com_offset: Vec3      # from the attachment point, in the plate's local frame
    inertia: Vec3         # principal moments about the centre of mass
    attach: Vec2          # (p1, p2)
    joint: str = "fixed"  # one of JOINTS
    axis: Optional[Vec3] = None  # unit vector, revolute joints only (default (0, 1, 0))
    orientation: str = "euler-parameters"  # or "cardan" (the paper's angles; singular at α2 = ±90°)
    size: Optional[Vec3] = None  # (lx, ly, lz) of a box about the centre of mass, body axes: output only


@dataclass(frozen=True)
class Damping:
    model: str = "none"   # one of DAMPING_MODELS; parameters of other models stay 0
    alpha: float = 0.0
    alpha1: float = 0.0
    alpha2: float = 0.0
    beta1: float = 0.0
    beta2: float = 0.0


DEFAULT_TOL = 1e-8         # [solver] tol of static solves, and the least a dynamic step's may be
NEWTON_SHARE = 0.1         # of tol_time: the Newton tolerance under error control
# With tol at its default, fixed steps stop Newton at this share of each step's estimated
# truncation error, and no looser than TRUNCATION_CAP (bench/README.md, "Seventh session").
TRUNCATION_SHARE, TRUNCATION_CAP = 0.003, 1e-7


@dataclass(frozen=True)
class Solver:
    method: str = "generalized-alpha"
    dt: float = 1e-3
    t_end: float = 1.0
    rho_inf: float = 0.8
    load_steps: int = 10
    newton: str = "modified"  # reuse the Newton matrix while it contracts ('full': fresh every iteration)
    tol: Optional[float] = None     # Newton's relative tolerance; None: not given (static_tol, step_tol)
    max_iter: int = 30
    gauss: int = 5
    tol_time: float = 0.0  # local error per step / plate size under error control; 0: fixed dt
    dt_max: float = 0.0    # the largest step error control may take; 0: t_end / 20

    @property
    def static_tol(self):
        return DEFAULT_TOL if self.tol is None else self.tol

    @property
    def step_tol(self):
        """The dynamic steps' Newton tolerance (the least, with truncation_share). Under error
        control a tol not given is NEWTON_SHARE·tol_time: Newton's error then stays a tenth of the
        local error each step may make, as SUNDIALS does, instead of a thousandth (a third of the
        iterations)."""
        if self.tol is not None:
            return self.tol
        return max(TOL_RANGE[0], NEWTON_SHARE * self.tol_time) if self.tol_time else DEFAULT_TOL

    @property
    def truncation_share(self):
        """(share, cap) for ancf.dynamic.Integrator's newton_share and newton_cap. With fixed steps
        and no tol given, Newton stops at TRUNCATION_SHARE of each step's estimated truncation
        error, between step_tol and TRUNCATION_CAP (relative to the plate's size): solving a step
        far closer than its time discretisation is right costs iterations and changes little
        (the loaded plate: 13 % fewer iterations; its tip history moves by 1.4 % of its dt = 2 ms
        error; bench/newton_share.py). (0, 0): Newton to step_tol."""
        if self.tol_time or self.tol is not None:
            return 0.0, 0.0
        return TRUNCATION_SHARE, TRUNCATION_CAP


@dataclass(frozen=True)
class Modes:
    count: int = 6
    about: str = "undeformed"


@dataclass(frozen=True)
class Output:
    points: tuple[Vec2, ...]
    vtk_every: int = 10    # 0 = no VTK
    plot: bool = True
    every: int = 1         # record points.csv every `every` steps
    fields: tuple[str, ...] = ()   # ancf.fields names recorded at the points in fields.csv


@dataclass(frozen=True)
class Case:
    plate: Plate
    material: Material
    mesh: Mesh
    boundaries: tuple[Boundary, ...]
    gravity: Vec3
    loads: tuple[Union[EdgeLoad, PointLoad, PressureLoad], ...]
    bodies: tuple[Body, ...]
    damping: Damping
    solver: Solver
    modes: Modes
    output: Output
    source: str = "<dict>"
    title: Optional[str] = None   # the `title` key, else the file's first comment line


@dataclass(frozen=True)
class Sweep:
    """The [sweep] table: what `ancf sweep CASE` runs. It is not part of a Case (a run of the
    case runs the base case, and a run's content hash never sees the table)."""
    sets: tuple           # ((key, [values]), ...); a random / lhs sample: values [lo, hi]
    sample: str = "grid"  # one of SAMPLES
    n: Optional[int] = None   # points of a random / lhs sample
    seed: int = 0


# ----------------------------------------------------------------------------- helpers

_TABLES = ("plate", "material", "mesh", "boundary", "gravity", "load", "body", "damping",
           "solver", "modes", "output", "sweep")
_ARRAYS = ("boundary", "load", "body")   # arrays of tables: [[name]]


def _label(name: str) -> str:
    return f"[[{name}]]" if name in _ARRAYS else f"[{name}]"


def _show(value: Any) -> str:
    if isinstance(value, Mapping):
        return "a table"
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) > 10**60:
        return f"an integer of {len(str(abs(value))) if value.bit_length() < 14000 else 'over 4000'} digits"
    try:
        text = repr(value) if not isinstance(value, tuple) else repr(list(value))
    except ValueError:   # e.g. a list holding an integer too long to print
        text = f"a {type(value).__name__}"
    except RecursionError:
        text = f"a {type(value).__name__} nested thousands of levels deep"
    return text if len(text) <= 60 else text[:57] + "..."


def _suggest(word: str, options) -> str:
    close = difflib.get_close_matches(str(word), list(options), n=1, cutoff=0.6)
    return f" (did you mean {close[0]!r}?)" if close else ""


def _fail(where: str, key: str, value: Any, message: str):
    prefix = f"{where} {key}" if where else key
    raise CaseError(f"{prefix} = {_show(value)}: {message}")


# Inputs are in SI units: a magnitude beyond 1e100 is a typo, and bounding every input keeps
# the products the model forms (E·h³, ρ·h·a·b, 1/dt²) inside double precision.
MAX_MAGNITUDE = 1e100
MIN_POSITIVE = 1e-100
MAX_INTEGER = 2**31 - 1   # counts are C ints in the kernels and NumPy
MAX_MESH = 100_000          # elements along one side (ancf.budget checks the total)
TOL_RANGE = (1e-15, 1e-2)  # [solver] tol: relative residual
MAX_FILE_BYTES = 16 * 2**20   # a case file is a page of text


def _is_number(v: Any) -> bool:
    return isinstance(v, numbers.Real) and not isinstance(v, (bool, np.bool_))


def _as_float(v: Any) -> Optional[float]:
    """float(v) for a finite number of magnitude ≤ MAX_MAGNITUDE, else None (ints of
    any size included: float(10**400) overflows)."""
    if not _is_number(v):
        return None
    try:
        x = float(v)
    except (OverflowError, ValueError, TypeError):
        return None
    return x if math.isfinite(x) and abs(x) <= MAX_MAGNITUDE else None


def _is_real(v: Any) -> bool:
    """A finite int or float (numpy scalars too) of a representable magnitude; bools are not."""
    return _as_float(v) is not None


def _not_real(v: Any, what: str) -> str:
    """The message for a value that is not a usable number."""
    if _is_number(v):
        return (f"expected {what}; numbers must be finite with magnitude at most "
                f"{MAX_MAGNITUDE:g} (SI units)")
    return f"expected {what}"


def _is_int(v: Any) -> bool:
    return isinstance(v, numbers.Integral) and not isinstance(v, (bool, np.bool_))


def _is_list(v: Any) -> bool:
    return isinstance(v, (list, tuple)) or (isinstance(v, np.ndarray) and v.ndim == 1)


class _Table:
    """One table of the case: checks its keys and hands out validated values."""

    def __init__(self, where: str, data: Any, allowed):
        if not isinstance(data, Mapping):
            raise CaseError(f"{where} must be a table of keys, got {_show(data)}")
        self.where, self.data, self.allowed = where, data, tuple(allowed)
        for key in data:
            if key not in self.allowed:
                raise CaseError(
                    f"{where} unknown key {key!r}{_suggest(key, self.allowed)}; "
                    f"allowed keys: {', '.join(self.allowed) or '(none)'}")

    def has(self, key: str) -> bool:
        return key in self.data

    def require(self, key: str, what: str):
        if key not in self.data:
            raise CaseError(f"{self.where} missing required key {key!r} ({what})")
        return self.data[key]

    def fail(self, key: str, message: str):
        _fail(self.where, key, self.data[key], message)

    # --- typed getters; `default` is used only when the key is absent
    def number(self, key: str, *, default=None, lo=None, lo_open=False, hi=None,
               hi_open=False, what=None) -> float:
        what = what or _range_text(lo, lo_open, hi, hi_open)
        if key not in self.data:
            return float(default) if default is not None else self.require(key, what)
        v = self.data[key]
        x = _as_float(v)
        if x is None:
            self.fail(key, _not_real(v, what))
        if lo is not None and (x < lo or (lo_open and x == lo)) or \
           hi is not None and (x > hi or (hi_open and x == hi)):
            self.fail(key, f"expected {what}")
        return x

    def positive(self, key: str, *, default=None) -> float:
        x = self.number(key, default=default, lo=0.0, lo_open=True)
        if x < MIN_POSITIVE:
            self.fail(key, f"expected a positive number of at least {MIN_POSITIVE:g} (SI units)")
        return x

    def nonneg(self, key: str, *, default=None) -> float:
        return self.number(key, default=default, lo=0.0)

    def integer(self, key: str, *, default=None, lo=1, hi=MAX_INTEGER) -> int:
        what = (f"an integer ≥ {lo} (at most {hi})" if hi - lo > 1000   # a bound, not a range
                else f"an integer from {lo} to {hi}")
        if key not in self.data:
            return int(default) if default is not None else self.require(key, what)
        v = self.data[key]
        if not _is_int(v) or v < lo or (hi is not None and v > hi):
            self.fail(key, f"expected {what}")
        return int(v)

    def choice(self, key: str, options, *, default=None) -> str:
        allowed = ", ".join(repr(o) for o in options)
        if key not in self.data:
            return default if default is not None else self.require(key, f"one of {allowed}")
        v = self.data[key]
        if not isinstance(v, str) or v not in options:
            hint = _suggest(v, options) if isinstance(v, str) else ""
            self.fail(key, f"expected one of {allowed}{hint}")
        return v

    def boolean(self, key: str, *, default: bool) -> bool:
        if key not in self.data:
            return default
        v = self.data[key]
        if not isinstance(v, bool):
            self.fail(key, "expected true or false")
        return v

    def vector(self, key: str, n: int = 3, *, default=None, names="[x, y, z]") -> tuple:
        what = f"a list of {n} numbers {names}"
        if key not in self.data:
            return tuple(default) if default is not None else self.require(key, what)
        return _vector(self.where, key, self.data[key], n, what)

    def point(self, key: str, plate: Plate) -> Vec2:
        value = self.require(key, "[p1, p2] inside the plate")
        return _plate_point(self.where, key, value, plate)


def _range_text(lo, lo_open, hi, hi_open) -> str:
    if lo == 0.0 and lo_open and hi is None:
        return "a positive number"
    if lo is not None and hi is None:
        return f"a number {'>' if lo_open else '≥'} {lo:g}"
    if lo is not None and hi is not None:
        return f"a number in {'(' if lo_open else '['}{lo:g}, {hi:g}{')' if hi_open else ']'}"
    return "a number"


def _vector(where, key, value, n, what) -> tuple:
    if not _is_list(value) or len(value) != n:
        _fail(where, key, value, f"expected {what}")
    for x in value:
        if not _is_real(x):
            _fail(where, key, value, _not_real(x, what))
    return tuple(float(x) for x in value)


def _plate_point(where, key, value, plate: Plate) -> Vec2:
    p = _vector(where, key, value, 2, "[p1, p2], a list of 2 numbers")
    if not (0.0 <= p[0] <= plate.length and 0.0 <= p[1] <= plate.width):
        _fail(where, key, value,
              f"point ({p[0]:g}, {p[1]:g}) is outside the plate; need "
              f"0 ≤ p1 ≤ {plate.length:g} and 0 ≤ p2 ≤ {plate.width:g} "
              f"(plate length × width = {plate.length:g} × {plate.width:g} m)")
    return p


def _array(data: Mapping, name: str) -> list:
    """Entries of an array of tables [[name]] (empty when absent)."""
    if name not in data:
        return []
    value = data[name]
    if isinstance(value, Mapping):
        raise CaseError(f"[{name}] must be an array of tables: write [[{name}]] "
                        f"(one per entry), not [{name}]")
    if not isinstance(value, (list, tuple)):
        raise CaseError(f"{name} = {_show(value)}: expected an array of tables [[{name}]]")
    return list(value)


def _single(data: Mapping, name: str):
    value = data.get(name)
    if isinstance(value, (list, tuple)):
        raise CaseError(f"[[{name}]] must be a single table: write [{name}], not [[{name}]]")
    return value


# ----------------------------------------------------------------------------- tables

def _plate(data) -> Plate:
    if data is None:
        raise CaseError("missing table [plate] (keys: length, width, thickness)")
    t = _Table("[plate]", data, ("length", "width", "thickness"))
    return Plate(t.positive("length"), t.positive("width"), t.positive("thickness"))


_ISO = ("E", "nu")
_ORTHO = ("E11", "E22", "G12", "nu12")


def _material(data) -> Material:
    if data is None:
        raise CaseError("missing table [material] (density with E, nu or E11, E22, G12, nu12)")
    t = _Table("[material]", data, ("density",) + _ISO + _ORTHO)
    density = t.positive("density")
    iso = [k for k in _ISO if t.has(k)]
    ortho = [k for k in _ORTHO if t.has(k)]
    if iso and ortho:
        raise CaseError(
            f"[material] mixes isotropic keys ({', '.join(iso)}) with orthotropic keys "
            f"({', '.join(ortho)}): give either E, nu (isotropic) or E11, E22, G12, nu12 "
            f"(orthotropic), not both")
    if not ortho:
        for k in _ISO:
            t.require(k, "an isotropic material needs E and nu; an orthotropic one "
                         "E11, E22, G12, nu12")
        E = t.positive("E")
        nu = _as_float(t.data["nu"])
        if nu is None:
            t.fail("nu", _not_real(t.data["nu"], "a number with -1 < nu < 0.5"))
        if not -1.0 < nu < 0.5:
            t.fail("nu", "must satisfy -1 < nu < 0.5")
        return Material(density, E, E, E / (2.0 * (1.0 + nu)), nu, True)
    for k in _ORTHO:
        t.require(k, "an orthotropic material needs E11, E22, G12, nu12")
    E11, E22, G12 = t.positive("E11"), t.positive("E22"), t.positive("G12")
    nu12 = t.number("nu12", what="a number")
    if not 1.0 - nu12 * nu12 * E22 / E11 > 0.0:
        t.fail("nu12", f"must satisfy 1 - nu12² E22/E11 > 0, i.e. |nu12| < "
                       f"sqrt(E11/E22) = {math.sqrt(E11 / E22):.6g} "
                       f"(nu12·nu21 = {nu12 * nu12 * E22 / E11:.6g})")
    return Material(density, E11, E22, G12, nu12, False)


def _mesh(data) -> Mesh:
    if data is None:
        return Mesh()
    t = _Table("[mesh]", data, ("n1", "n2"))
    return Mesh(t.integer("n1", hi=MAX_MESH), t.integer("n2", hi=MAX_MESH))


def _boundaries(entries) -> tuple[Boundary, ...]:
    out, seen = [], {}
    for i, entry in enumerate(entries, 1):
        t = _Table(f"[[boundary]] #{i}", entry, ("edge", "type"))
        edge = t.choice("edge", EDGES)
        kind = t.choice("type", BOUNDARY_TYPES)
        if edge in seen:
            t.fail("edge", f"edge {edge!r} already has a boundary condition in "
                           f"[[boundary]] #{seen[edge]}; give each edge at most once")
        seen[edge] = i
        out.append(Boundary(edge, kind))
    return tuple(out)


def _gravity(data) -> Vec3:
    if data is None:
        return DEFAULT_GRAVITY
    t = _Table("[gravity]", data, ("g",))
    return t.vector("g", names="[gx, gy, gz] (m/s²)")


_LOAD_KINDS = (("an edge line load", ("edge", "force_per_length")),
               ("a point force", ("point", "force")),
               ("a surface pressure", ("pressure",)))
_LOAD_ALLOWED = "edge + force_per_length, point + force, or pressure"


def _loads(entries, plate: Plate) -> tuple:
    out = []
    for i, entry in enumerate(entries, 1):
        where = f"[[load]] #{i}"
        t = _Table(where, entry, ("edge", "force_per_length", "point", "force", "pressure"))
        kinds = [(name, keys) for name, keys in _LOAD_KINDS if any(t.has(k) for k in keys)]
        if not kinds:
            raise CaseError(f"{where} is empty; each [[load]] is exactly one of: {_LOAD_ALLOWED}")
        if len(kinds) > 1:
            parts = " and ".join(f"{n} ({', '.join(k for k in keys if t.has(k))})"
                                 for n, keys in kinds)
            raise CaseError(f"{where} mixes {parts}; each [[load]] is exactly one of: "
                            f"{_LOAD_ALLOWED}")
        name, keys = kinds[0]
        for k in keys:
            t.require(k, f"{name} needs {' and '.join(keys)}")
        if "edge" in keys:
            out.append(EdgeLoad(t.choice("edge", EDGES),
                                t.vector("force_per_length", names="[fx, fy, fz] (N/m)")))
        elif "point" in keys:
            out.append(PointLoad(t.point("point", plate),
                                 t.vector("force", names="[fx, fy, fz] (N)")))
        else:
            out.append(PressureLoad(t.number("pressure", what="a number (N/m², along −z)")))
    return tuple(out)


def _bodies(entries, plate: Plate) -> tuple[Body, ...]:
    out = []
    for i, entry in enumerate(entries, 1):
        t = _Table(f"[[body]] #{i}", entry,
                   ("mass", "com_offset", "inertia", "attach", "joint", "axis", "orientation", "size"))
        mass = t.positive("mass")
        com = t.vector("com_offset", default=(0.0, 0.0, 0.0), names="[x, y, z] (m)")
        inertia = t.vector("inertia", names="[I1, I2, I3] of positive numbers (kg·m²)")
        if min(inertia) <= 0.0:
            t.fail("inertia", "expected 3 positive principal moments [I1, I2, I3] (kg·m²)")
        scaled = [I / max(inertia) for I in inertia]   # scale-free: no overflow in the sum
        if any(2.0 * I > sum(scaled) * (1.0 + 1e-12) for I in scaled):
            t.fail("inertia", "principal moments must satisfy the triangle inequality "
                              "(each at most the sum of the other two)")
        attach = t.point("attach", plate)
        joint = t.choice("joint", JOINTS, default="fixed")
        axis = None
        if joint == "revolute":
            axis = t.vector("axis", default=(0.0, 1.0, 0.0), names="[x, y, z], non-zero")
            norm = math.hypot(*axis)   # no overflow or underflow on the way
            if not norm > 0.0:
                t.fail("axis", "expected a non-zero vector [x, y, z]")
            axis = tuple(x / norm for x in axis)
            if not math.isclose(math.hypot(*axis), 1.0, rel_tol=1e-9):
                t.fail("axis", "cannot be normalised in double precision; give a vector of "
                               "moderate size, e.g. [0, 1, 0]")
        elif t.has("axis"):
            t.fail("axis", f"axis is only used with joint = 'revolute' (joint is {joint!r})")
        orientation = t.choice("orientation", ORIENTATIONS, default="euler-parameters")
        size = t.vector("size", names="[lx, ly, lz] of positive numbers (m)") if t.has("size") else None
        if size is not None and min(size) <= 0.0:
            t.fail("size", "expected 3 positive box edges [lx, ly, lz] (m)")
        out.append(Body(mass, com, inertia, attach, joint, axis, orientation, size))
    return tuple(out)


def _damping(data) -> Damping:
    if data is None:
        return Damping()
    allowed = ("model",) + tuple(k for m in DAMPING_MODELS for k in DAMPING_PARAMS[m])
    t = _Table("[damping]", data, allowed)
    model = t.choice("model", DAMPING_MODELS, default="none")
    mine = DAMPING_PARAMS[model]
    for key in data:
        if key != "model" and key not in mine:
            owner = next(m for m in DAMPING_MODELS if key in DAMPING_PARAMS[m])
            takes = (f"takes {', '.join(mine)}" if mine else "takes no parameters")
            t.fail(key, f"{key} belongs to model {owner!r}, but model = {model!r} "
                        f"(which {takes})")
    values = {}
    for key in mine:
        t.require(key, f"model {model!r} needs {', '.join(mine)}")
        values[key] = t.nonneg(key)
    return Damping(model, **values)


TIME_TOL_RANGE = (1e-12, 1e-2)


def _solver(data) -> Solver:
    # (the integrator's vocabulary, imported here: ancf.dynamic brings SciPy's linear algebra,
    # which reading a case does not need; the VTK writer process builds its model from one)
    from ancf.dynamic import METHODS, NEWTON
    if data is None:
        return Solver()
    d = Solver()
    t = _Table("[solver]", data, ("method", "dt", "t_end", "rho_inf", "load_steps", "newton",
                                  "tol", "max_iter", "gauss", "tol_time", "dt_max"))
    method = t.choice("method", METHODS, default=d.method)
    dt = t.positive("dt", default=d.dt)
    t_end = t.positive("t_end", default=d.t_end)
    if t_end < dt:
        if t.has("t_end"):
            t.fail("t_end", f"must be ≥ dt = {dt:g}")
        _fail("[solver]", "dt", dt, f"must be ≤ t_end = {t_end:g} (the default)")
    rho_inf = t.number("rho_inf", default=d.rho_inf, lo=0.0, hi=1.0)
    if method == "hht-alpha" and rho_inf < 0.5:
        t.fail("rho_inf", "hht-alpha needs 0.5 ≤ rho_inf ≤ 1 (alpha in [-1/3, 0]); "
                          "use method = 'generalized-alpha' for rho_inf < 0.5")
    return Solver(method, dt, t_end, rho_inf,
                  t.integer("load_steps", default=d.load_steps),
                  t.choice("newton", NEWTON, default=d.newton),
                  t.number("tol", lo=TOL_RANGE[0], hi=TOL_RANGE[1],
                           what=f"a relative tolerance in [{TOL_RANGE[0]:g}, {TOL_RANGE[1]:g}] "
                                "(below that round-off cannot meet it; a tol near 1 accepts "
                                "a step that has not moved)") if t.has("tol") else None,
                  t.integer("max_iter", default=d.max_iter),
                  t.integer("gauss", default=d.gauss, lo=2, hi=MAX_GAUSS),
                  *_error_control(t, dt, t_end))


def _error_control(t, dt, t_end):
    """(tol_time, dt_max): error-controlled steps, with dt the first one."""
    if not t.has("tol_time"):
        if t.has("dt_max"):
            t.fail("dt_max", "applies only with error control: set tol_time too")
        return 0.0, 0.0
    tol = t.number("tol_time", lo=TIME_TOL_RANGE[0], hi=TIME_TOL_RANGE[1],
                   what=f"a local error per step relative to the plate's size, in "
                        f"[{TIME_TOL_RANGE[0]:g}, {TIME_TOL_RANGE[1]:g}]")
    dt_max = t.positive("dt_max", default=t_end / 20) if t.has("dt_max") else t_end / 20
    if dt_max < dt:
        if t.has("dt_max"):
            t.fail("dt_max", f"must be ≥ dt = {dt:g} (the first step)")
        dt_max = dt
    return tol, dt_max


def _modes(data) -> Modes:
    if data is None:
        return Modes()
    t = _Table("[modes]", data, ("count", "about"))
    d = Modes()
    return Modes(t.integer("count", default=d.count),
                 t.choice("about", MODES_ABOUT, default=d.about))


def _output(data, plate: Plate) -> Output:
    default_points = ((plate.length, plate.width / 2.0),)
    if data is None:
        return Output(default_points)
    t = _Table("[output]", data, ("points", "vtk_every", "plot", "every", "fields"))
    points = default_points
    if t.has("points"):
        raw = t.data["points"]
        if not _is_list(raw):
            t.fail("points", "expected a list of points [[p1, p2], ...]")
        points = tuple(_plate_point("[output]", f"points #{j}", p, plate)
                       for j, p in enumerate(raw, 1))
    return Output(points,
                  t.integer("vtk_every", default=10, lo=0),
                  t.boolean("plot", default=True),
                  t.integer("every", default=1),
                  _field_names(t))


def _field_names(t: _Table) -> tuple[str, ...]:
    from ancf.fields import FIELDS
    if not t.has("fields"):
        return ()
    raw = t.data["fields"]
    allowed = ", ".join(FIELDS)
    if not _is_list(raw) or not all(isinstance(f, str) for f in raw):
        t.fail("fields", f"expected a list of field names from {allowed}")
    for f in raw:
        if f not in FIELDS:
            t.fail("fields", f"unknown field {f!r}{_suggest(f, FIELDS)}; fields are {allowed}")
    if len(set(raw)) != len(raw):
        t.fail("fields", "a field is listed twice")
    return tuple(raw)


def _sweep(data) -> Optional[Sweep]:
    """[sweep]: sample, n and seed as `ancf sweep` takes them, and [sweep.set] "KEY" = a list
    of values (grid) or a range [lo, hi] / {min = lo, max = hi} (random, lhs). The points
    themselves are validated by `ancf sweep`, which applies them to the case."""
    if data is None:
        return None
    t = _Table("[sweep]", data, ("sample", "n", "seed", "set"))
    sample = t.choice("sample", SAMPLES, default="grid")
    n, seed = None, 0
    if sample == "grid":
        for key in ("n", "seed"):
            if t.has(key):
                t.fail(key, f"{key} is for sample = 'random' or 'lhs'; a grid runs every "
                            "combination of the values")
    else:
        t.require("n", f"sample = {sample!r} draws n points")
        n = t.integer("n")
        seed = t.integer("seed", default=0, lo=0, hi=2**32 - 1)
    table = t.require("set", 'the swept keys, e.g. [sweep.set] "material.E" = [1.5e11, 1.9e11]')
    if not isinstance(table, Mapping) or not table:
        t.fail("set", 'expected a table of keys and values, e.g. [sweep.set] "material.E" = [1.5e11, 1.9e11]')
    return Sweep(tuple((key, _sweep_values(key, v, sample)) for key, v in table.items()), sample, n, seed)


def _sweep_values(key: str, value, sample: str) -> list:
    from ancf.study import _parts  # the key-path syntax that ancf sweep applies
    where = "[sweep.set]"
    try:
        _parts(key)
    except CaseError as err:
        raise CaseError(f"{where} {err}") from None
    if key.split(".")[0].split("[")[0] in ("sweep", "title"):
        _fail(where, f'"{key}"', value, "name a key of the case's other tables, e.g. material.E")
    if sample == "grid":
        if not _is_list(value) or not len(value):
            _fail(where, f'"{key}"', value, "a grid takes a list of values [V1, V2, ...]")
        return list(value)
    if isinstance(value, Mapping):
        r = _Table(f'{where} "{key}"', value, ("min", "max"))
        value = [r.require("min", "the range's low end"), r.require("max", "the range's high end")]
    if not (_is_list(value) and len(value) == 2 and all(_is_real(v) for v in value)
            and value[0] < value[1]):
        _fail(where, f'"{key}"', value, f"sample = {sample!r} takes a range [lo, hi] or "
                                        "{min = lo, max = hi} of two numbers with lo < hi")
    return list(value)


def parse_sweep(data: Mapping, source: str = "<dict>") -> Optional[Sweep]:
    """The [sweep] table of a parsed case dict, validated (None when it has none)."""
    try:
        return _sweep(_single(data, "sweep") if isinstance(data, Mapping) else None)
    except CaseError as err:
        if str(source) != "<dict>":
            raise CaseError(f"{source}: {err}") from None
        raise


# ----------------------------------------------------------------------------- API

def parse_case(data: Mapping, source: str = "<dict>", *, title: Optional[str] = None) -> Case:
    """Validate a parsed case dict (as from ``tomllib``) and return a :class:`Case`.

    ``title`` is the fallback title when the dict has no ``title`` key (``load_case``
    passes the file's first comment line). Raises :class:`CaseError` on any mistake;
    when ``source`` is a file its name prefixes the message.
    """
    try:
        case = _parse(data, str(source), title)
        _check_scales(case)
        from ancf import budget  # imports CaseError from here
        budget.check(case)
        return case
    except RecursionError:
        err = CaseError(_TOO_DEEP)
        if str(source) != "<dict>":
            raise CaseError(f"{source}: {err}") from None
        raise err from None
    except CaseError as err:
        if str(source) != "<dict>":
            raise CaseError(f"{source}: {err}") from None
        raise


_TOO_DEEP = "lists or tables are nested too deeply (thousands of levels); a case needs at most three"


def _check_scales(case: Case) -> None:
    """Each input is bounded, but their products must be representable too."""
    p, m = case.plate, case.material
    terms = (("the bending stiffness E·h³/12", "[material] E and [plate] thickness",
              max(m.E11, m.E22), 3), ("the plate's mass ρ·h·a·b", "[material] density and [plate] thickness",
                                      m.density, 1))
    for name, keys, factor, power in terms:
        exponent = math.log10(factor) + power * math.log10(p.thickness)
        if name.startswith("the plate's"):
            exponent += math.log10(p.length) + math.log10(p.width)
        if not -250.0 < exponent < 250.0:
            raise CaseError(f"{keys}: {name} ≈ 1e{exponent:+.0f} cannot be represented in double "
                            f"precision (SI units: is a value off by many orders of magnitude?)")


def _parse(data, source: str, fallback_title) -> Case:
    if not isinstance(data, Mapping):
        raise CaseError(f"a case must be a table of tables, got {_show(data)}")
    allowed = ("title",) + _TABLES
    for key, value in data.items():
        if not isinstance(key, str):
            raise CaseError(f"key {_show(key)}: keys must be strings")
        if key not in allowed:
            if isinstance(value, Mapping):
                what = f"table [{key}]"
            elif isinstance(value, list) and value and isinstance(value[0], Mapping):
                what = f"table [[{key}]]"
            else:
                what = f"top-level key {key!r}"
            close = difflib.get_close_matches(key, allowed, n=1, cutoff=0.6)
            hint = "" if not close else (
                " (did you mean title?)" if close[0] == "title"
                else f" (did you mean {_label(close[0])}?)")
            raise CaseError(
                f"unknown {what}{hint}; allowed tables: "
                f"{', '.join(_label(n) for n in _TABLES)}, and the top-level key title")
    title = data.get("title", fallback_title)
    if "title" in data and not isinstance(data["title"], str):
        _fail("", "title", data["title"], "expected a string")
    plate = _plate(_single(data, "plate"))
    _sweep(_single(data, "sweep"))   # validated here; `ancf sweep` runs it, a run ignores it
    return Case(
        plate=plate,
        material=_material(_single(data, "material")),
        mesh=_mesh(_single(data, "mesh")),
        boundaries=_boundaries(_array(data, "boundary")),
        gravity=_gravity(_single(data, "gravity")),
        loads=_loads(_array(data, "load"), plate),
        bodies=_bodies(_array(data, "body"), plate),
        damping=_damping(_single(data, "damping")),
        solver=_solver(_single(data, "solver")),
        modes=_modes(_single(data, "modes")),
        output=_output(_single(data, "output"), plate),
        source=source,
        title=title,
    )


def _cases_dir():
    """The bundled cases folder: package data `ancf.cases`, else the repo's cases/."""
    try:
        from importlib.resources import files
        folder = files("ancf.cases")
        if folder.is_dir():
            return folder
    except (ImportError, TypeError, ValueError, OSError):
        pass
    return Path(__file__).resolve().parent.parent / "cases"


def _bundled_files() -> dict:
    folder = _cases_dir()
    try:
        entries = list(folder.iterdir())
    except OSError:
        return {}
    return {e.name[:-5]: e for e in sorted(entries, key=lambda e: e.name)
            if e.name.endswith(".toml") and e.is_file()}


def _first_comment(text: str) -> Optional[str]:
    for line in text.splitlines():
        line = line.strip()
        if line.startswith("#"):
            desc = line.lstrip("#").strip()
            if desc:
                return desc
        elif line:
            return None
    return None


def _read(text: str, source: str) -> tuple[dict, str, Optional[str]]:
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise CaseError(f"{source}: not valid TOML: {err}") from None
    except RecursionError:
        raise CaseError(f"{source}: not valid TOML here: {_TOO_DEEP}") from None
    return data, source, _first_comment(text)


def load_case(source: Union[str, os.PathLike]) -> Case:
    """Read and validate a case: a path to a TOML file or the name of a bundled case."""
    data, where, title = read_case_data(source)
    return parse_case(data, where, title=title)


def read_case_data(source: Union[str, os.PathLike]) -> tuple[dict, str, Optional[str]]:
    """(data, source, title) of a case file or bundled case before validation: the TOML
    dict that `parse_case(data, source, title=title)` takes (ancf sweep edits keys in it)."""
    path = Path(source)
    if path.is_file():
        try:
            if path.stat().st_size > MAX_FILE_BYTES:
                raise CaseError(f"{source}: {path.stat().st_size / 2**20:.0f} MiB is too large for "
                                f"a case file (at most {MAX_FILE_BYTES // 2**20} MiB); is it a case?")
            text = path.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as err:
            raise CaseError(f"{source}: cannot read the case file: {err}") from None
        return _read(text, str(source))
    if path.is_dir():
        raise CaseError(f"{source}: is a directory, expected a TOML case file "
                        f"or a bundled case name")
    name = str(source)
    bundled = _bundled_files()
    key = name[:-5] if name.endswith(".toml") else name
    if os.sep not in name and "/" not in name and key in bundled:
        return _read(bundled[key].read_text(encoding="utf-8"), str(bundled[key]))
    names = ", ".join(bundled) or "(none)"
    raise CaseError(f"case {name!r} is neither a file nor a bundled case"
                    f"{_suggest(key, bundled)}; bundled cases: {names}")


def bundled_cases() -> list[tuple[str, str]]:
    """[(name, description)] of the bundled cases, sorted by name; the description is the
    file's first comment line, else its `title` key, else ''."""
    out = []
    for name, entry in _bundled_files().items():
        text = entry.read_text(encoding="utf-8")
        desc = _first_comment(text)
        if desc is None:
            try:
                t = tomllib.loads(text).get("title")
            except tomllib.TOMLDecodeError:
                t = None
            desc = t if isinstance(t, str) else ""
        out.append((name, desc))
    return out

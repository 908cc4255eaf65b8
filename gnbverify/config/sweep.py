"""Sweeps of a scenario: a grid (cartesian product of listed values) and/or a seeded Monte Carlo.

A dispersion addresses a scenario field by its dotted path (``initial.rate``,
``spacecraft.residual_dipole``, ``targets.0.start``). The path is resolved against the
:class:`~gnbverify.config.scenario.Scenario` schema when the file is loaded, and the
distribution's quantities must have the field's dimension (``sigma: "2 mA m^2"`` for a
dipole): a path that does not resolve is a load-time error, never a silent no-op (the
counter-example in ``STYLE.md``). The execution layer then writes the drawn values into the
scenario and validates it again, so every draw passes the same checks as hand-written YAML.

Distributions (each component of a vector field drawn independently unless stated):

* ``normal``: ``mean`` (default: the scenario's value) + ``sigma`` N(0, 1);
* ``uniform``: on [``low``, ``high``], or on value +- ``half_width``;
* ``uniform_on_sphere`` (3-vectors, e.g. rate axes): direction uniform on the unit sphere
  (normalised Gaussian vector, Marsaglia 1972), magnitude uniform on ``magnitude`` = [lo, hi]
  (or fixed, one quantity);
* ``uniform_rotation`` (quaternions): uniform on SO(3), a normalised 4-D Gaussian
  (Shoemake 1992);
* ``inertia`` (``spacecraft.inertia_kg_m2`` only): the nominal tensor ``J = V diag(lambda) V^T``
  with each principal moment scaled by ``1 + moment_sigma N(0, 1)`` and the principal axes turned
  by a small random rotation ``exp([phi x])``, ``phi ~ N(0, axis_sigma^2 I)``:
  ``J' = R V diag(lambda (1 + moment_sigma n)) V^T R^T`` (the similarity transform of an inertia
  tensor, M&C eq. 3.140); the draw passes the schema's physical check (positive definite, triangle
  inequality) like any other value. A Monte Carlo of the inertia disperses the *truth*: the flight
  software keeps the nominal tensor (``flight_software.inertia_kg_m2`` is pinned to the scenario's
  nominal when it is not given), as it would in flight, where only the design value is known.
  A grid of whole tensors is a design change instead, which the flight software follows.

The ``epoch`` (a UTC date) takes ``uniform`` only: ``low``/``high`` as dates
(``2024-03-20T00:00:00``) or ``half_width`` as a duration around the scenario's epoch; drawn
to the whole second and carried as SI seconds since J2000 (2000-01-01T12:00:00 UTC, civil
seconds), e.g. a year of seasons at a fixed ``orbit.ltan``.

``clip: [lo, hi]`` (either may be null) bounds ``normal`` and ``uniform`` draws per component
where physics demands (a reflectivity in [0, 1], a positive mass).

A grid may vary a dispersion's own parameters: ``sweep.monte_carlo.dispersions.1.magnitude:
[["0 deg/s", "0.2 deg/s"], ["0 deg/s", "1 deg/s"]]`` gives two grid points whose draws of
dispersion 1 use the two magnitudes (the same random numbers: each draw is scaled, not redrawn).
"""

from __future__ import annotations

import types
import typing
import datetime as dt
from dataclasses import dataclass
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationInfo, field_validator, model_validator
from pydantic_core import PydanticUseDefault

from .errors import suggest
from .units import QuantityKind, UnitError, to_si

INERTIA_PATH = "spacecraft.inertia_kg_m2"
"""The one matrix-valued path a Monte Carlo disperses, by its own distribution ``inertia``."""

PROFILES = ("quick", "full")
"""Case-count profiles: ``quick`` (small, for CI) and ``full`` (sized for the claims)."""

SENSITIVITY = "sensitivity"
"""The run profile that re-verifies the requirements over the assumption register's ranges, at the
``quick`` case counts (:mod:`gnbverify.execution.sensitivity`); not a case-count profile."""

RUN_PROFILES = PROFILES + (SENSITIVITY,)
"""Every ``--profile`` of ``gnbverify run``."""

MAX_CASES = 100_000
"""Most cases one scenario may expand to in a profile (grid points x Monte Carlo cases). The
strictest zero-failure claim a requirement might make, 99.99 % at 99.9 % confidence, needs
ln(0.001) / ln(0.9999) = 69,075 cases; 100,000 leaves room for a grid, while a count beyond it
is almost certainly a typo (an extra zero) and would run for days (the full profile's 1,763
cases take 12 minutes on two cores)."""


J2000_UTC = dt.datetime(2000, 1, 1, 12, 0, 0)
"""Origin of the epoch's SI representation in sweeps (civil UTC seconds, no leap seconds)."""

EPOCH_KIND = "epoch"
"""The :attr:`FieldSpec.kind` of the scenario's ``epoch`` (a date, not a quantity)."""

MAX_EPOCH_HALF_WIDTH = 100 * 31_557_600.0
"""Largest ``half_width`` of an epoch dispersion [s]: 100 Julian years."""


def epoch_seconds(epoch: dt.datetime) -> float:
    """A naive UTC datetime as seconds since :data:`J2000_UTC`."""
    return (epoch - J2000_UTC).total_seconds()


def epoch_from_seconds(seconds: float) -> dt.datetime:
    """The inverse of :func:`epoch_seconds` (to the microsecond)."""
    return J2000_UTC + dt.timedelta(seconds=float(seconds))


def _epoch_si(value: object, what: str) -> float:
    """A date (YAML timestamp or ISO text; UTC) as seconds since J2000."""
    if isinstance(value, str):
        try:
            value = dt.datetime.fromisoformat(value)
        except ValueError:
            raise ValueError(f"{what}: {value!r} is not a date (expected e.g. 2024-03-20T00:00:00)") from None
    if isinstance(value, dt.date) and not isinstance(value, dt.datetime):
        value = dt.datetime(value.year, value.month, value.day)
    if not isinstance(value, dt.datetime):
        raise ValueError(f"{what}: expected a date (e.g. 2024-03-20T00:00:00), got {value!r}")
    if value.tzinfo is not None:
        value = value.astimezone(dt.timezone.utc).replace(tzinfo=None)
    return epoch_seconds(value)


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=True)


@dataclass(frozen=True)
class FieldSpec:
    """What a scenario path addresses: its unit kind, its shape and whether it is a real number."""

    path: str
    kind: str
    """A key of :data:`gnbverify.config.units.SI_UNITS` ("dimensionless" for plain numbers)."""
    shape: tuple[int, ...]
    """() for a scalar, (3,) for a 3-vector, (3, 3) for a matrix, (-1,) for a list of any length."""
    real: bool
    """True for float-valued fields (the ones a Monte Carlo can disperse)."""


def _scalar_info(tp: object) -> tuple[str, bool] | None:
    """(kind, is_float) of a scalar annotation, or None if it is not a number."""
    if typing.get_origin(tp) is typing.Annotated:
        base, *meta = typing.get_args(tp)
        kinds = [m.kind for m in meta if isinstance(m, QuantityKind)]
        if kinds:
            return kinds[0], True
        return _scalar_info(_unwrap_optional(base))  # a constrained optional: Field(None, gt=0) on float | None
    if tp is float:
        return "dimensionless", True
    if tp is int:
        return "dimensionless", False
    return None


def _tuple_shape(tp: object) -> tuple[tuple[int, ...], object] | None:
    """(shape, element annotation) of a (nested) tuple of scalars; -1 for a variable length."""
    if typing.get_origin(tp) is not tuple:
        return None
    args = typing.get_args(tp)
    if not args:
        return None
    length = -1 if Ellipsis in args else len(args)
    inner = _tuple_shape(args[0])
    if inner is None:
        return (length,), args[0]
    return (length,) + inner[0], inner[1]


def _unwrap_optional(tp: object) -> object:
    args = typing.get_args(tp)
    if typing.get_origin(tp) in (typing.Union, types.UnionType) and type(None) in args:
        rest = [a for a in args if a is not type(None)]
        if len(rest) == 1:
            return rest[0]
    return tp


def resolve_path(path: str, root: type[BaseModel] | None = None) -> FieldSpec:
    """Resolve a dotted scenario path to its :class:`FieldSpec`; ``ValueError`` names the bad part.

    Integer parts index tuples of sub-models (``targets.0.ra``) or vector components
    (``initial.rate.2``); a part after a mapping field is its key (``steps.truth_by_mode.track``).
    """
    if root is None:
        from .scenario import Scenario

        root = Scenario
    current: object = root
    parts = path.split(".")
    done: list[str] = []
    for part in parts:
        current = _unwrap_optional(current)
        if isinstance(current, type) and issubclass(current, BaseModel):
            fields = current.model_fields
            if part not in fields:
                where = ".".join(done) or "the scenario"
                raise ValueError(f"'{path}': {where} has no field '{part}'{suggest(part, fields)}")
            current = fields[part].annotation
            # pydantic keeps a top-level Annotated's metadata on the FieldInfo, not the annotation
            meta = fields[part].metadata
            if meta and typing.get_origin(current) is not typing.Annotated:
                current = typing.Annotated[(current, *meta)]
        elif typing.get_origin(current) is dict:
            key_type, current = typing.get_args(current)
            keys = typing.get_args(key_type) if typing.get_origin(key_type) is Literal else ()
            if keys and part not in keys:
                raise ValueError(f"'{path}': '{'.'.join(done)}' has no key '{part}'{suggest(part, keys)} "
                                 f"(its keys: {', '.join(keys)})")
        elif typing.get_origin(current) is tuple:
            args = typing.get_args(current)
            if not part.isdigit():
                raise ValueError(f"'{path}': '{'.'.join(done)}' is a list; index it with a number, not '{part}'")
            k = int(part)
            if Ellipsis in args:
                current = args[0]
            elif k < len(args):
                current = args[k]
            else:
                raise ValueError(f"'{path}': '{'.'.join(done)}' has only {len(args)} components")
        else:
            raise ValueError(f"'{path}': '{'.'.join(done)}' is a single value and has no part '{part}'")
        done.append(part)
    current = _unwrap_optional(current)
    if current is dt.datetime:
        return FieldSpec(path, EPOCH_KIND, (), False)
    info = _scalar_info(current)
    if info is not None:
        return FieldSpec(path, info[0], (), info[1])
    shaped = _tuple_shape(current)
    if shaped is not None:
        info = _scalar_info(shaped[1])
        if info is not None:
            return FieldSpec(path, info[0], shaped[0], info[1])
    return FieldSpec(path, "dimensionless", (), False)


def numeric_paths(root: type[BaseModel] | None = None, prefix: str = "") -> list[FieldSpec]:
    """Every real-valued (scalar or vector) field path of the scenario schema, in schema order."""
    if root is None:
        from .scenario import Scenario

        root = Scenario
    out: list[FieldSpec] = []
    for name, field in root.model_fields.items():
        path = prefix + name
        tp = _unwrap_optional(field.annotation)
        if isinstance(tp, type) and issubclass(tp, BaseModel):
            out.extend(numeric_paths(tp, path + "."))
            continue
        spec = resolve_path(path)
        if spec.real:
            out.append(spec)
    return out


def _si(value: object, kind: str, what: str) -> float:
    try:
        return to_si(value, kind)
    except UnitError as exc:
        raise ValueError(f"{what}: {exc}") from None


DISPERSION_PARAMETERS = ("sigma", "mean", "low", "high", "half_width", "magnitude", "clip")
"""The parameters of a dispersion that a grid may vary (not its path or distribution)."""


def dispersion_grid_path(path: str) -> tuple[int, str] | None:
    """(dispersion index, parameter) of a grid path ``sweep.monte_carlo.dispersions.J.PARAM``, else None."""
    parts = path.split(".")
    if (len(parts) == 5 and parts[:3] == ["sweep", "monte_carlo", "dispersions"] and parts[3].isdigit()
            and parts[4] in DISPERSION_PARAMETERS):
        return int(parts[3]), parts[4]
    return None


class Dispersion(_Model):
    """One dispersed scenario parameter (see the module docstring)."""

    path: str
    distribution: Literal["normal", "uniform", "uniform_on_sphere", "uniform_rotation", "inertia"]
    sigma: float | None = None
    mean: float | None = None
    low: float | None = None
    high: float | None = None
    half_width: float | None = None
    magnitude: tuple[float, float] | None = None
    clip: tuple[float | None, float | None] | None = None
    moment_sigma: float | None = None
    """``inertia``: relative standard deviation of each principal moment (0.05 = 5 %)."""
    axis_sigma: float | None = None
    """``inertia``: standard deviation of the principal-axis rotation about each axis [rad]."""

    @field_validator("path")
    @classmethod
    def _resolves(cls, v: str) -> str:
        spec = resolve_path(v)
        if spec.kind == EPOCH_KIND:
            return v
        if v == INERTIA_PATH:
            return v
        if not spec.real:
            raise ValueError(f"'{v}' is not a real-valued parameter, so it cannot be dispersed (use a grid)")
        if len(spec.shape) > 1:
            raise ValueError(f"'{v}' is a matrix; disperse it through a grid of whole values")
        return v

    @field_validator("sigma", "mean", "low", "high", "half_width", mode="before")
    @classmethod
    def _scalar_units(cls, v, info: ValidationInfo):
        if v is None:
            return v
        kind = cls._spec(info).kind
        if kind == EPOCH_KIND:
            if info.field_name in ("low", "high"):
                return _epoch_si(v, info.field_name)
            kind = "time"  # a spread of dates is a duration
        return _si(v, kind, info.field_name)

    @field_validator("moment_sigma", "axis_sigma", mode="before")
    @classmethod
    def _inertia_sigmas(cls, v, info: ValidationInfo):
        """The ``inertia`` distribution's spreads: relative (``moment_sigma``) and an angle (``axis_sigma``)."""
        kind = {"moment_sigma": "dimensionless", "axis_sigma": "angle"}[info.field_name]
        return v if v is None else _si(v, kind, info.field_name)

    @field_validator("magnitude", mode="before")
    @classmethod
    def _magnitude_units(cls, v, info: ValidationInfo):
        if v is None:
            return v
        spec = cls._spec(info)
        pair = v if isinstance(v, (list, tuple)) else [v, v]
        if len(pair) != 2:
            raise ValueError("magnitude is one quantity or a [low, high] pair")
        return tuple(_si(x, spec.kind, "magnitude") for x in pair)

    @field_validator("clip", mode="before")
    @classmethod
    def _clip_units(cls, v, info: ValidationInfo):
        if v is None:
            return v
        spec = cls._spec(info)
        if not isinstance(v, (list, tuple)) or len(v) != 2:
            raise ValueError("clip is a [low, high] pair (either may be null)")
        return tuple(None if x is None else _si(x, spec.kind, "clip") for x in v)

    @staticmethod
    def _spec(info: ValidationInfo) -> FieldSpec:
        """The dispersed field's spec; when ``path`` itself is invalid (reported on its own) the
        quantity is left at its default rather than reported again as a consequence."""
        path = info.data.get("path")
        if path is None:
            raise PydanticUseDefault()
        return resolve_path(path)

    @model_validator(mode="after")
    def _parameters(self):
        spec = resolve_path(self.path)
        d = self.distribution
        given = {k for k in ("sigma", "mean", "low", "high", "half_width", "magnitude", "clip", "moment_sigma",
                             "axis_sigma") if getattr(self, k) is not None}
        allowed = {
            "normal": {"sigma", "mean", "clip"},
            "uniform": {"low", "high", "half_width", "clip"},
            "uniform_on_sphere": {"magnitude"},
            "uniform_rotation": set(),
            "inertia": {"moment_sigma", "axis_sigma"},
        }[d]
        if given - allowed:
            raise ValueError(f"{d} takes no {', '.join(sorted(given - allowed))}")
        if (self.path == INERTIA_PATH) != (d == "inertia"):
            raise ValueError(f"'{INERTIA_PATH}' is dispersed by distribution 'inertia' (principal moments and axes), "
                             "and 'inertia' disperses only that path")
        if d == "inertia":
            for name in ("moment_sigma", "axis_sigma"):
                if getattr(self, name) is None or getattr(self, name) < 0:
                    raise ValueError(f"inertia needs a non-negative {name}")
            if self.moment_sigma >= 0.2:
                raise ValueError(f"moment_sigma {self.moment_sigma:g} is not a small relative error (give < 0.2, "
                                 "e.g. 0.05 for 5 %)")
        if spec.kind == EPOCH_KIND and (d != "uniform" or self.clip is not None):
            raise ValueError("the epoch takes distribution 'uniform' (low/high dates, or half_width a duration), no clip")
        if d == "normal" and (self.sigma is None or self.sigma < 0):
            raise ValueError("normal needs a non-negative sigma")
        if d == "uniform":
            absolute = self.low is not None and self.high is not None
            if absolute == (self.half_width is not None) or (self.low is None) != (self.high is None):
                raise ValueError("uniform needs either low and high, or half_width")
            if absolute and self.low > self.high:
                raise ValueError("uniform needs low <= high")
            if self.half_width is not None and self.half_width < 0:
                raise ValueError("uniform needs a non-negative half_width")
            if spec.kind == EPOCH_KIND and self.half_width is not None and self.half_width > MAX_EPOCH_HALF_WIDTH:
                raise ValueError(f"the epoch's half_width is at most {MAX_EPOCH_HALF_WIDTH / 31_557_600:.0f} years "
                                 f"(a season is half a year; the ephemerides and the field model span decades)")
        if d == "uniform_on_sphere":
            if spec.shape != (3,):
                raise ValueError(f"uniform_on_sphere needs a 3-vector field; '{self.path}' is not one")
            if self.magnitude is None or not 0 <= self.magnitude[0] <= self.magnitude[1]:
                raise ValueError("uniform_on_sphere needs magnitude (one quantity or [low, high], 0 <= low <= high)")
        if d == "uniform_rotation" and (spec.shape != (4,) or spec.kind != "dimensionless"):
            raise ValueError(f"uniform_rotation needs a quaternion field; '{self.path}' is not one")
        if self.clip is not None and None not in self.clip and self.clip[0] > self.clip[1]:
            raise ValueError("clip needs low <= high")
        return self


class MonteCarloCfg(_Model):
    """Seeded Monte Carlo: case counts per profile and the dispersed parameters."""

    cases: dict[Literal["quick", "full"], int]
    dispersions: tuple[Dispersion, ...] = ()

    @field_validator("cases")
    @classmethod
    def _counts(cls, v: dict[str, int]) -> dict[str, int]:
        missing = [p for p in PROFILES if p not in v]
        if missing:
            raise ValueError(f"give a case count for every profile (missing: {', '.join(missing)})")
        for p, n in v.items():
            if n < 1:
                raise ValueError(f"case count for profile '{p}' must be at least 1, got {n}")
            if n > MAX_CASES:
                raise ValueError(f"case count for profile '{p}' is {n:,}, above the maximum of {MAX_CASES:,} "
                                 "cases per scenario (gnbverify.config.sweep.MAX_CASES)")
        return v

    @model_validator(mode="after")
    def _unique(self):
        paths = [d.path for d in self.dispersions]
        dup = sorted({p for p in paths if paths.count(p) > 1})
        if dup:
            raise ValueError(f"parameter dispersed twice: {', '.join(dup)}")
        return self


class SweepCfg(_Model):
    """A grid (cartesian product of listed values per path) and/or a seeded Monte Carlo.

    ``seed`` is the scenario seed: every case's random numbers (its draws and the simulation's
    noise streams) derive from it and the case's Monte Carlo index alone.
    """

    seed: int = Field(0, ge=0)
    grid: dict[str, tuple[object, ...]] = {}
    monte_carlo: MonteCarloCfg | None = None

    @field_validator("grid")
    @classmethod
    def _grid_paths(cls, v: dict[str, tuple[object, ...]]):
        for path, values in v.items():
            resolve_path(path)
            if not values:
                raise ValueError(f"grid '{path}' lists no values")
        return v

    @model_validator(mode="after")
    def _disjoint(self):
        if self.monte_carlo is not None:
            # a path and one inside it overlap too: the grid's value is written after the draw, so a
            # grid of a whole vector or mapping would silently replace a draw of its component or key
            both = sorted({g if g == d.path else f"{g} (grid) and {d.path} (dispersion)"
                           for g in self.grid for d in self.monte_carlo.dispersions
                           if g == d.path or d.path.startswith(g + ".") or g.startswith(d.path + ".")})
            if both:
                raise ValueError(f"parameter both gridded and dispersed: {', '.join(both)}")
        points = 1
        for values in self.grid.values():
            points *= len(values)
        for p in PROFILES:
            n = points * (self.monte_carlo.cases[p] if self.monte_carlo is not None else 1)
            if n > MAX_CASES:
                raise ValueError(f"the sweep expands to {n:,} cases in profile '{p}' ({points:,} grid points), above "
                                 f"the maximum of {MAX_CASES:,} per scenario (gnbverify.config.sweep.MAX_CASES)")
        return self

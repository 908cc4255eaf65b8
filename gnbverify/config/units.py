"""Quantities with units at the YAML edge, converted once to SI floats (pint).

A YAML value such as ``"60 deg/s"``, ``"15 min"``, ``"10 arcsec"`` or ``"2 yr"`` is parsed by
pint and converted to the SI unit of the expected dimension; a value whose dimension does not
fit (``"10 arcsec"`` for a duration) is rejected with a message naming both.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import pint

UREG = pint.UnitRegistry()
UREG.define("mNms = millinewton * meter * second")
UREG.define("mNm = millinewton * meter")

# The SI unit each kind of quantity is stored in inside gnbverify.
SI_UNITS = {
    "angle": "rad",
    "angular_rate": "rad/s",
    "time": "s",
    "length": "m",
    "mass": "kg",
    "angular_momentum": "N*m*s",
    "torque": "N*m",
    "dipole": "A*m**2",
    "magnetic_field": "T",
    "inertia": "kg*m**2",
    "rotational_damping": "N*m*s",
    "dimensionless": "dimensionless",
}


def _a(kind: str) -> str:
    """``kind`` as a noun phrase with its article: ``an angle``, ``a time``."""
    words = kind.replace("_", " ")
    return ("an " if words[0] in "aeiou" else "a ") + words


class UnitError(ValueError):
    """A quantity string that cannot be parsed or has the wrong dimension."""


@lru_cache(maxsize=1024)
def _parse(text: str) -> pint.Quantity:
    try:
        q = UREG.Quantity(text)
    except Exception as exc:  # pint raises several exception types for bad strings
        raise UnitError(f"cannot parse {text!r} as a quantity with units ({exc})") from None
    return q


def to_si(value: str | float | int, kind: str) -> float:
    """Convert ``value`` (a quantity string, or a bare number already in SI) to the SI unit of ``kind``."""
    unit = SI_UNITS[kind]
    if isinstance(value, bool):
        raise UnitError(f"expected {_a(kind)} quantity, got {value!r}")
    if isinstance(value, (int, float)):
        if kind in ("dimensionless",):
            return _finite(float(value), value)
        raise UnitError(f"expected {_a(kind)} with units (e.g. '1 {unit}'), got the bare number {value!r}")
    if not isinstance(value, str):
        raise UnitError(f"expected {_a(kind)} quantity string (e.g. '1 {unit}'), got {value!r}")
    return _string_to_si(value, kind)


@lru_cache(maxsize=4096)
def _string_to_si(value: str, kind: str) -> float:
    """:func:`to_si` of a quantity string, cached: every case of a sweep validates its scenario
    again, and all but its drawn values are the same strings each time (errors are not cached)."""
    unit = SI_UNITS[kind]
    q = _parse(value)
    unitless = q.unitless
    if unitless != (kind == "dimensionless"):
        # pint treats angles as dimensionless: "2" would convert to 2 rad, "2 deg" to a count
        if unitless:
            raise UnitError(f"{value!r} has no units; expected {_a(kind)} (units convertible to {unit})")
        raise UnitError(f"{value!r} has units; expected a plain number")
    try:
        magnitude = q.to(unit).magnitude
    except pint.DimensionalityError:
        raise UnitError(f"{value!r} is not {_a(kind)} (expected units convertible to {unit})") from None
    try:
        x = float(magnitude)
    except (TypeError, ValueError):
        raise UnitError(f"{value!r} is not a single quantity") from None
    return _finite(x, value)


def _finite(x: float, value: object) -> float:
    if not math.isfinite(x):
        raise UnitError(f"{value!r} is not a finite quantity")
    return x


def si_text(value: float, kind: str) -> str:
    """The SI float ``value`` of ``kind`` as a quantity string that :func:`to_si` reads back exactly."""
    if kind == "dimensionless":
        return repr(float(value))
    return f"{float(value)!r} {SI_UNITS[kind]}"


@dataclass(frozen=True)
class QuantityKind:
    """Marker in the ``Annotated`` metadata of a quantity field: which kind (a key of SI_UNITS)."""

    kind: str


def quantity(kind: str):
    """A pydantic field type: a quantity string in YAML, an SI float in the model.

    The field's kind is recorded as a :class:`QuantityKind` in its metadata, so tools that
    address fields by path (sweeps) know the dimension a value must have.
    """
    from typing import Annotated

    from pydantic import BeforeValidator

    def _convert(v):
        try:
            return to_si(v, kind)
        except UnitError as exc:
            raise ValueError(str(exc)) from None

    return Annotated[float, BeforeValidator(_convert), QuantityKind(kind)]


Angle = quantity("angle")
AngularRate = quantity("angular_rate")
Duration = quantity("time")
Length = quantity("length")
Mass = quantity("mass")
AngularMomentum = quantity("angular_momentum")
Torque = quantity("torque")
Dipole = quantity("dipole")
Inertia = quantity("inertia")
RotationalDamping = quantity("rotational_damping")
"""Torque per angular rate [N m s/rad = N m s] (viscous friction)."""

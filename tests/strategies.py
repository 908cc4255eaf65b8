import numpy as np
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

finite = st.floats(-1.0, 1.0, allow_nan=False, allow_infinity=False)


def call_into(kernel, *args, size: int = 3) -> np.ndarray:
    """What a compiled ``*_into_nb`` kernel writes: a new buffer of ``size`` passed as its last
    argument. NaN-filled, so an element the kernel leaves unwritten fails the caller's assertion."""
    out = np.full(size, np.nan)
    kernel(*args, out)
    return out


@st.composite
def unit_quaternions(draw):
    """Random unit quaternions (rejecting near-zero draws before normalising)."""
    v = draw(arrays(float, 4, elements=finite).filter(lambda x: np.linalg.norm(x) > 1e-3))
    return v / np.linalg.norm(v)


@st.composite
def unit_vectors(draw):
    v = draw(arrays(float, 3, elements=finite).filter(lambda x: np.linalg.norm(x) > 1e-3))
    return v / np.linalg.norm(v)


@st.composite
def log_uniform_weights(draw, n: int, max_ratio: float = 1e10):
    """``n`` weights ``10**u`` with ``u`` drawn from ``[0, log10(max_ratio)]``: any ratio up to ``max_ratio``."""
    u = draw(arrays(float, n, elements=st.floats(0.0, float(np.log10(max_ratio)))))
    return 10.0**u


@st.composite
def rotations(draw):
    """Unit quaternions with the hard cases drawn often: exactly 180 deg (``q4 = 0``), within
    1e-3 of 180 deg, the identity, and arbitrary rotations."""
    kind = draw(st.sampled_from(["any", "180", "near 180", "identity"]))
    if kind == "any":
        return draw(unit_quaternions())
    if kind == "identity":
        return np.array([0.0, 0.0, 0.0, 1.0])
    axis = draw(unit_vectors())
    q4 = 0.0 if kind == "180" else draw(st.floats(-1e-3, 1e-3))
    return np.append(axis * np.sqrt(1.0 - q4 * q4), q4)


def _turn(v: np.ndarray, axis: np.ndarray, angle: float) -> np.ndarray:
    """``v`` rotated by ``angle`` about the unit ``axis`` (Rodrigues)."""
    return v * np.cos(angle) + np.cross(axis, v) * np.sin(angle) + axis * (axis @ v) * (1.0 - np.cos(angle))


@st.composite
def reference_directions(draw, min_separation_rad: float):
    """(n, 3) unit reference vectors for Wahba problems, of four kinds:

    * ``spread``: 2-10 directions anywhere;
    * ``two``: two directions ``sep`` apart, ``log10(sep)`` uniform from just above
      ``min_separation_rad`` to pi/2, or its supplement ``pi - sep`` (nearly opposite);
    * ``near threshold``: two directions within a factor 2 above ``min_separation_rad``;
    * ``cone``: 3-10 directions within a cone of half-angle 1e-2..0.3 rad (a star tracker's field).
    """
    kind = draw(st.sampled_from(["spread", "two", "near threshold", "cone"]))
    if kind == "spread":
        n = draw(st.integers(2, 10))
        return np.stack([draw(unit_vectors()) for _ in range(n)])
    r0 = draw(unit_vectors())
    perp = np.cross(r0, np.eye(3)[np.argmin(np.abs(r0))])  # any direction normal to r0
    perp /= np.linalg.norm(perp)
    if kind in ("two", "near threshold"):
        lo = np.log10(min_separation_rad) + 1e-6
        hi = np.log10(np.pi / 2) if kind == "two" else np.log10(2.0 * min_separation_rad)
        sep = 10.0 ** draw(st.floats(lo, hi))
        if draw(st.booleans()):
            sep = np.pi - sep
        return np.stack([r0, _turn(r0, perp, sep)])
    n = draw(st.integers(3, 10))
    half = 10.0 ** draw(st.floats(-2.0, np.log10(0.3)))
    out = [r0]
    for _ in range(n - 1):
        rho = half * draw(st.floats(0.0, 1.0))
        phi = draw(st.floats(0.0, 2.0 * np.pi))
        out.append(_turn(_turn(r0, perp, rho), r0, phi))
    return np.stack(out)

"""Low-pass filters for the finite-difference rate estimate (paper sec. "Filtering").

The paper's transfer functions are

    F1(s) = w1 / (s + w1),     F2(s) = w2^2 / (s^2 + 2 xi w2 s + w2^2).

The paper prints the denominator of F2 as ``1 + 2 xi w2 s + w2^2``, which is dimensionally
inconsistent (``1`` is dimensionless, ``w2^2`` is s^-2) and is not a low-pass filter; the
standard second-order section above is implemented instead. Both have unit DC gain; F1 is
-3 dB at ``w1``, F2 at ``w2`` when ``xi = 1/sqrt(2)`` (Butterworth); for other ``xi``, ``w2`` is the
natural frequency, not the -3 dB point.

Discretisation (setup time, scipy): Tustin's bilinear transform with pre-warping at the
cut-off (``scipy.signal.cont2discrete(method="bilinear")`` applied to the prototype with
``w_a = (2/dt) tan(w dt / 2)``). Tustin maps the whole imaginary axis onto the unit circle, so
the discrete filter is stable, has exactly unit DC gain and no aliasing of the magnitude
response; pre-warping puts the discrete -3 dB point exactly at the requested cut-off. Zero-order
hold would keep the step response but shift the magnitude at the cut-off when the cut-off is not
far below the flight-software Nyquist frequency (0.5 Hz at 1 Hz), which is the relevant regime.

Runtime (numba): :func:`lowpass_step_into_nb` is a direct-form-II-transposed biquad run per axis
with a state array ``(n_axes, 2)``; first-order sections are padded with zeros.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from scipy import signal


def _tustin_prewarped(num: list[float], den: list[float], dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Discretise ``num/den`` (already pre-warped) by Tustin; coefficients padded to length 3, ``a[0] = 1``."""
    bd, ad, _ = signal.cont2discrete((num, den), dt, method="bilinear")
    bd, ad = np.ravel(bd), np.ravel(ad)  # scipy returns numerator and denominator of equal length
    b, a = np.zeros(3), np.zeros(3)
    b[: bd.size] = bd / ad[0]
    a[: ad.size] = ad / ad[0]
    return b, a


def _prewarp(cutoff_hz: float, dt: float) -> float:
    if not (dt > 0.0 and cutoff_hz > 0.0):
        raise ValueError("cut-off frequency and sample time must be positive")
    if not cutoff_hz < 0.5 / dt:
        raise ValueError(f"cut-off {cutoff_hz} Hz must be below the Nyquist frequency {0.5 / dt} Hz")
    return 2.0 / dt * np.tan(np.pi * cutoff_hz * dt)


def first_order_coefficients(cutoff_hz: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Discrete ``(b, a)`` (length 3, ``a[0] = 1``) of the paper's F1 with cut-off ``cutoff_hz`` at step ``dt`` [s]."""
    wa = _prewarp(cutoff_hz, dt)
    return _tustin_prewarped([wa], [1.0, wa], dt)


def second_order_coefficients(cutoff_hz: float, damping: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Discrete ``(b, a)`` of F2 = w^2/(s^2 + 2 xi w s + w^2) (corrected paper form; module doc).

    ``cutoff_hz`` is the natural frequency ``w/2pi`` (the -3 dB point for ``damping = 1/sqrt(2)``);
    pre-warping is done at it.
    """
    if not damping > 0.0:
        raise ValueError("damping ratio must be positive")
    wa = _prewarp(cutoff_hz, dt)
    return _tustin_prewarped([wa * wa], [1.0, 2.0 * damping * wa, wa * wa], dt)


@njit(cache=True)
def lowpass_step_into_nb(b: np.ndarray, a: np.ndarray, state: np.ndarray, x: np.ndarray, y: np.ndarray) -> None:
    """One sample of the biquad ``(b, a)`` on each axis of ``x`` (direct form II transposed), into ``y``.

    ``y = b0 x + z0;  z0 <- b1 x - a1 y + z1;  z1 <- b2 x - a2 y`` (``a[0] = 1``). ``state`` is
    ``(n_axes, 2)`` and is updated in place; ``x`` and ``y`` must have ``n_axes`` entries (not
    checked); ``y`` may be ``x``.
    """
    for i in range(x.shape[0]):
        xi = x[i]
        yi = b[0] * xi + state[i, 0]
        state[i, 0] = b[1] * xi - a[1] * yi + state[i, 1]
        state[i, 1] = b[2] * xi - a[2] * yi
        y[i] = yi


@njit(cache=True)
def lowpass_step_nb(b: np.ndarray, a: np.ndarray, state: np.ndarray, x: np.ndarray) -> np.ndarray:
    """:func:`lowpass_step_into_nb` returning ``y`` ``(n_axes,)``, a new array."""
    y = np.empty(x.shape[0])
    lowpass_step_into_nb(b, a, state, x, y)
    return y


@njit(cache=True)
def lowpass_reset_nb(b: np.ndarray, a: np.ndarray, state: np.ndarray, y: np.ndarray) -> None:
    """Set ``state`` to the steady state in which the filter outputs ``y`` for the constant input ``y / dc_gain``.

    Used at start-up (no transient from zero) and on a change of coefficients (bumpless
    transfer: the output is continuous, the old filter's transient is dropped).
    """
    gain = (b[0] + b[1] + b[2]) / (a[0] + a[1] + a[2])
    for i in range(y.shape[0]):
        u = y[i] / gain
        state[i, 1] = b[2] * u - a[2] * y[i]
        state[i, 0] = b[1] * u - a[1] * y[i] + state[i, 1]


class LowPassFilter:
    """Coefficients and per-axis state of one discrete low-pass filter (F1 or F2).

    ``b``, ``a`` and ``state`` are plain float64 arrays that a compiled loop can use directly
    with :func:`lowpass_step_nb`. :meth:`retune` changes the coefficients (mission-phase change)
    without a jump in the output: the new filter starts in steady state at the last output.
    """

    def __init__(self, b: np.ndarray, a: np.ndarray, dt: float, n_axes: int = 3) -> None:
        self.dt = float(dt)
        self.b, self.a = self._checked(b, a)
        self.state = np.zeros((n_axes, 2))
        self.output = np.zeros(n_axes)

    @staticmethod
    def _checked(b: np.ndarray, a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        b = np.ascontiguousarray(b, dtype=float)
        a = np.ascontiguousarray(a, dtype=float)
        if b.shape != (3,) or a.shape != (3,) or a[0] != 1.0:
            raise ValueError("need biquad coefficients b, a of length 3 with a[0] == 1")
        if not np.all(np.abs(np.roots(a)) < 1.0):
            raise ValueError("filter poles must lie inside the unit circle")
        return b, a

    @classmethod
    def from_first_order(cls, cutoff_hz: float, dt: float, n_axes: int = 3) -> "LowPassFilter":
        """Paper F1 with cut-off ``cutoff_hz`` [Hz] at sample time ``dt`` [s]."""
        return cls(*first_order_coefficients(cutoff_hz, dt), dt, n_axes)

    @classmethod
    def from_second_order(cls, cutoff_hz: float, damping: float, dt: float, n_axes: int = 3) -> "LowPassFilter":
        """Corrected paper F2 with natural frequency ``cutoff_hz`` [Hz] and damping ratio ``damping``."""
        return cls(*second_order_coefficients(cutoff_hz, damping, dt), dt, n_axes)

    def step(self, x: np.ndarray) -> np.ndarray:
        """Filter one sample ``x`` (n_axes,); returns the filtered value."""
        x = np.ascontiguousarray(x, dtype=float)
        if x.shape != (self.state.shape[0],):  # the kernel does not bounds-check
            raise ValueError(f"expected {self.state.shape[0]} axes, got shape {x.shape}")
        self.output = lowpass_step_nb(self.b, self.a, self.state, x)
        return self.output.copy()

    def reset(self, y0: np.ndarray) -> None:
        """Start in steady state at output ``y0`` (e.g. the first raw sample)."""
        y0 = np.array(y0, dtype=float)
        if y0.shape != (self.state.shape[0],):
            raise ValueError(f"expected {self.state.shape[0]} axes, got shape {y0.shape}")
        self.output = y0
        lowpass_reset_nb(self.b, self.a, self.state, self.output)

    def retune(self, b: np.ndarray, a: np.ndarray) -> None:
        """Switch to new coefficients (e.g. from :func:`second_order_coefficients`) bumplessly."""
        self.b, self.a = self._checked(b, a)
        lowpass_reset_nb(self.b, self.a, self.state, self.output)

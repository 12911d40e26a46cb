"""Integration of measured accelerations and rates to velocities and displacements.

Two routes:

- :func:`integrate_fd` divides the spectrum by ``(iω)^n`` (time dependence
  ``exp(+iωt)``: ``d/dt ↔ iω``) and multiplies it by a smooth high-pass that is exactly
  zero at and near ω = 0, so there is no division blow-up and no drift. Zero phase error.
- :func:`integrate_td` uses the thesis' time-domain schemes (§4.3.3), starting from zero,
  each integration followed by a zero-phase Butterworth high-pass that removes the
  unknown initial value and the drift from sensor bias (the thesis' procedure).

Discrete-time errors of the time-domain schemes for a component ``exp(iωt)`` with
``h = ωΔt`` (derived from the recurrences, checked in the tests):

- ``'euler'`` (thesis "Euler forward", ``y[k+1] = y[k] + x[k+1]Δt``): gain
  ``(h/2)/sin(h/2)`` times the exact ``1/(iω)``, and a **lead of half a sample** (phase
  ``+h/2``).
- ``'central'`` (thesis, ``y[k+1] = y[k] + (x[k+2] + x[k])Δt/2``): the Euler result times
  ``cos h``; also half a sample early.
- ``'trapezoid'``: gain ``(h/2)/tan(h/2)``, no phase error (second order).

At wave frequencies and 10–25 Hz sampling all three agree to well under 1 % (the thesis
found "virtually the same results").
"""

from __future__ import annotations

import logging
from typing import Literal

import numpy as np
import numpy.typing as npt

from liftcast.core.signals.filters import (
    SignalError,
    apply_spectral_gain,
    as_signal,
    band_weight,
    bandpass_iir,
    check_rate,
    edge_rad_s,
)

LOG = logging.getLogger(__name__)

FloatArray = npt.NDArray[np.float64]
TWO_PI = 2.0 * np.pi


def _order(n: int) -> int:
    if n not in (1, 2):
        raise SignalError(f"n (number of integrations) must be 1 or 2, got {n!r}")
    return n


def _integration_args(
    x: npt.ArrayLike,
    fs: float,
    n: int,
    f_highpass_hz: float | None,
    omega_highpass: float | None,
    *,
    caller: str,
    why: str,
) -> tuple[FloatArray, float, int, float]:
    """The checked arguments of an integration: ``(samples, fs [Hz], n, high-pass [rad/s])``.

    The high-pass is required; without one the error names ``caller`` and says ``why``.
    """
    arr = as_signal(x)
    fs = check_rate(fs)
    n = _order(n)
    w_hp = edge_rad_s(f_highpass_hz, omega_highpass, "highpass")
    if w_hp is None:
        raise SignalError(
            f"{caller} needs a high-pass (omega_highpass [rad/s] or f_highpass_hz [Hz]) {why}"
        )
    return arr, fs, n, w_hp


def integrate_fd(
    x: npt.ArrayLike,
    fs: float,
    *,
    n: int = 1,
    omega_highpass: float | None = None,
    f_highpass_hz: float | None = None,
    omega_lowpass: float | None = None,
    f_lowpass_hz: float | None = None,
    taper: float = 0.5,
    end_taper: float | None = None,
    axis: int = -1,
) -> FloatArray:
    """Integrate ``n`` times in the frequency domain: ``Y(ω) = W(ω) X(ω) / (iω)^n``.

    Parameters
    ----------
    x : samples (e.g. acceleration [m/s²] or angular rate [rad/s]) at uniform rate ``fs``.
    fs : [Hz] sampling rate.
    n : 1 (velocity from acceleration) or 2 (displacement from acceleration).
    omega_highpass : [rad/s] or ``f_highpass_hz`` [Hz], required: components at and
        above it pass fully; below, the gain ``W`` falls as a half cosine to zero at
        ``(1 − taper)`` times it and is zero from there down to ω = 0. Put it below the
        wave band (e.g. 0.2 rad/s for swell at 30 s).
    omega_lowpass, f_lowpass_hz : optional upper band edge (same shoulder shape above).
    taper : [-] relative shoulder width, ``0 <= taper < 1``.
    end_taper : fraction of the record tapered before the zero-padded FFT (see
        :func:`~liftcast.core.signals.filters.apply_spectral_gain`); the first and last
        ``end_taper/2`` of the result are attenuated and should be discarded. ``0``
        treats the record as periodic (exact for whole periods only). Default: one
        period of the high-pass frequency at each end (at least 1 %, at most 25 % of
        the record per end) — a shorter taper smears components near the high-pass
        into it and leaves errors of a few percent all along the record.
    axis : time axis.

    Returns
    -------
    The integrated signal (e.g. m/s or m), same shape as ``x``, zero mean.
    """
    arr, fs, n, w_hp = _integration_args(
        x, fs, n, f_highpass_hz, omega_highpass, caller="integrate_fd",
        why="below the wave band; dividing by (iω)^n is unbounded at ω = 0",
    )
    w_lp = edge_rad_s(f_lowpass_hz, omega_lowpass, "lowpass")
    if w_lp is not None and w_lp <= w_hp:
        raise SignalError(f"lowpass {w_lp:.6g} rad/s must be above highpass {w_hp:.6g} rad/s")

    def gain(omega: FloatArray) -> npt.NDArray[np.complex128]:
        weight = band_weight(omega, omega_low=w_hp, omega_high=w_lp, taper=taper)
        out = np.zeros(omega.shape, dtype=complex)
        nz = weight > 0  # weight is exactly zero near ω = 0, so no division by zero
        out[nz] = weight[nz] / (1j * omega[nz]) ** n
        return out

    if end_taper is None:
        duration = arr.shape[axis] / fs
        end_taper = float(np.clip(2.0 * (TWO_PI / w_hp) / duration, 0.02, 0.5))
    return apply_spectral_gain(arr, fs, gain, axis=axis, end_taper=end_taper)


def cumulative_integral(
    x: FloatArray, dt: float, *, method: Literal["euler", "central", "trapezoid"], axis: int
) -> FloatArray:
    """One time-domain integration from ``y[0] = 0`` by the named recurrence."""
    xm = np.moveaxis(x, axis, -1)
    if xm.shape[-1] < 3:
        raise SignalError("need at least 3 samples to integrate")
    if method == "euler":
        inc = xm[..., 1:] * dt
    elif method == "central":
        # y[k+1] - y[k] = (x[k] + x[k+2]) dt / 2; the last step has no x[k+2] and falls
        # back to the trapezoid increment.
        inc = np.empty_like(xm[..., 1:])
        inc[..., :-1] = 0.5 * (xm[..., :-2] + xm[..., 2:]) * dt
        inc[..., -1] = 0.5 * (xm[..., -2] + xm[..., -1]) * dt
    elif method == "trapezoid":
        inc = 0.5 * (xm[..., :-1] + xm[..., 1:]) * dt
    else:
        raise SignalError(f"method must be 'euler', 'central' or 'trapezoid', got {method!r}")
    y = np.zeros_like(xm)
    np.cumsum(inc, axis=-1, out=y[..., 1:])
    return np.moveaxis(y, -1, axis)


def integrate_td(
    x: npt.ArrayLike,
    fs: float,
    *,
    n: int = 1,
    method: Literal["euler", "central", "trapezoid"] = "euler",
    omega_highpass: float | None = None,
    f_highpass_hz: float | None = None,
    order: int = 4,
    axis: int = -1,
) -> FloatArray:
    """Integrate ``n`` times in the time domain, high-passing after each integration.

    Parameters
    ----------
    x : samples at uniform rate ``fs`` along ``axis``.
    fs : [Hz] sampling rate.
    n : 1 or 2 integrations.
    method : ``'euler'`` or ``'central'`` (thesis §4.3.3) or ``'trapezoid'``; see the
        module docstring for their phase and gain errors.
    omega_highpass : [rad/s] or ``f_highpass_hz`` [Hz], required: cut-off of the
        zero-phase Butterworth high-pass (:func:`~liftcast.core.signals.filters.bandpass_iir`)
        applied after each integration; its gain is −6 dB at the cut-off, so put it well
        below the wave band (a factor 2 below costs < 0.5 % at order 4).
    order : Butterworth order of the high-pass.
    axis : time axis.
    """
    y, fs, n, w_hp = _integration_args(
        x, fs, n, f_highpass_hz, omega_highpass, caller="integrate_td",
        why="to remove the unknown initial value and drift",
    )
    for _ in range(n):
        y = cumulative_integral(y, 1.0 / fs, method=method, axis=axis)
        y = bandpass_iir(y, fs, omega_low=w_hp, order=order, axis=axis)
    return y

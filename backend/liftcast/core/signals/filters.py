"""Detrending and band-pass filtering of measured time series.

Two band-pass filters are offered:

- :func:`bandpass_fft` is the thesis' method (§2.3.2): take the FFT of the record, set
  every component outside the band to zero (optionally with a raised-cosine taper just
  outside the band edges to limit ringing) and transform back. Zero phase by
  construction.
- :func:`bandpass_iir` is a Butterworth filter run forwards and backwards
  (``scipy.signal.sosfiltfilt``): zero phase, magnitude response squared.

Band edges are always given with the unit in the keyword: ``f_low_hz``/``f_high_hz``
[Hz] or ``omega_low``/``omega_high`` [rad/s]; giving both forms of one edge is an error.
Either edge may be omitted (high-pass or low-pass only).

All functions work along ``axis`` (default: the last axis), so a ``(n_channels,
n_samples)`` block of channels is filtered in one call; pass ``axis=0`` for ``(T, 3)``
vector series.
"""

from __future__ import annotations

import logging
from typing import Literal

import numpy as np
import numpy.typing as npt
import scipy.fft as sfft
import scipy.signal as ss

LOG = logging.getLogger(__name__)

FloatArray = npt.NDArray[np.float64]
TWO_PI = 2.0 * np.pi


class SignalError(ValueError):
    """Bad input to a signal-processing function (the message names the field)."""


# -- shared validation helpers -----------------------------------------------------------


def as_signal(x: npt.ArrayLike, name: str = "x", *, allow_nan: bool = False) -> FloatArray:
    """``x`` as a float array, refusing empty, non-numeric or (by default) NaN input."""
    try:
        arr = np.asarray(x, dtype=float)
    except (TypeError, ValueError) as exc:
        raise SignalError(f"{name} must be numeric: {exc}") from exc
    if arr.size == 0:
        raise SignalError(f"{name} is empty")
    if not allow_nan and not np.all(np.isfinite(arr)):
        raise SignalError(f"{name} contains NaN or infinite samples; resample/mask gaps first")
    return arr


def check_rate(fs: float, name: str = "fs") -> float:
    """A sampling rate [Hz] as a positive finite float."""
    fs_f = float(fs)
    if not np.isfinite(fs_f) or fs_f <= 0:
        raise SignalError(f"{name} must be a positive sampling rate in Hz, got {fs!r}")
    return fs_f


def edge_rad_s(f_hz: float | None, omega: float | None, name: str) -> float | None:
    """One band edge [rad/s] from either its Hz or its rad/s keyword (not both)."""
    if f_hz is not None and omega is not None:
        raise SignalError(
            f"give the {name} edge either in Hz (f_{name}_hz) or rad/s (omega_{name}), not both"
        )
    if f_hz is not None:
        w = TWO_PI * float(f_hz)
    elif omega is not None:
        w = float(omega)
    else:
        return None
    if not np.isfinite(w) or w <= 0:
        given = f"f_{name}_hz={f_hz!r}" if f_hz is not None else f"omega_{name}={omega!r}"
        raise SignalError(f"{name} band edge must be a positive frequency, got {given}")
    return w


def band_rad_s(
    fs: float,
    *,
    f_low_hz: float | None,
    f_high_hz: float | None,
    omega_low: float | None,
    omega_high: float | None,
) -> tuple[float | None, float | None]:
    """Resolve and check a band ``(omega_low, omega_high)`` [rad/s] against Nyquist."""
    lo = edge_rad_s(f_low_hz, omega_low, "low")
    hi = edge_rad_s(f_high_hz, omega_high, "high")
    nyq = np.pi * fs
    if lo is not None and hi is not None and not lo < hi:
        raise SignalError(f"low band edge {lo:.6g} rad/s must be below high edge {hi:.6g} rad/s")
    if lo is not None and lo >= nyq:
        raise SignalError(f"low band edge {lo:.6g} rad/s is at or above Nyquist {nyq:.6g} rad/s")
    if hi is not None and hi >= nyq:
        LOG.debug("high band edge %.6g rad/s >= Nyquist %.6g rad/s: no low-pass", hi, nyq)
        hi = None
    return lo, hi


def _signal_and_band(
    x: npt.ArrayLike,
    fs: float,
    *,
    f_low_hz: float | None,
    f_high_hz: float | None,
    omega_low: float | None,
    omega_high: float | None,
) -> tuple[FloatArray, float, float | None, float | None]:
    """The checked arguments of a band-pass: ``(samples, fs [Hz], omega_low, omega_high)``,
    edges in rad/s as :func:`band_rad_s` resolves them."""
    arr = as_signal(x)
    fs = check_rate(fs)
    lo, hi = band_rad_s(
        fs, f_low_hz=f_low_hz, f_high_hz=f_high_hz, omega_low=omega_low, omega_high=omega_high
    )
    return arr, fs, lo, hi


# -- detrending --------------------------------------------------------------------------


def detrend(
    x: npt.ArrayLike, *, kind: Literal["constant", "linear"] = "linear", axis: int = -1
) -> FloatArray:
    """Remove the mean (``kind='constant'``) or a least-squares line (``'linear'``).

    Parameters
    ----------
    x : samples, any unit; time along ``axis``.
    kind : what to remove.
    axis : time axis.
    """
    arr = as_signal(x)
    if kind not in ("constant", "linear"):
        raise SignalError(f"detrend kind must be 'constant' or 'linear', got {kind!r}")
    return np.asarray(ss.detrend(arr, axis=axis, type=kind))


# -- spectral weights --------------------------------------------------------------------


def band_weight(
    omega: npt.ArrayLike,
    *,
    omega_low: float | None,
    omega_high: float | None,
    taper: float = 0.0,
) -> FloatArray:
    """Gain ``W(ω)`` of an ideal band-pass with raised-cosine shoulders outside the band.

    ``W = 1`` for ``omega_low <= |ω| <= omega_high``; below ``omega_low`` it falls as a
    half cosine to 0 at ``omega_low·(1 − taper)``; above ``omega_high`` it falls to 0 at
    ``omega_high·(1 + taper)``. ``taper = 0`` is the thesis' brick-wall filter.

    Parameters
    ----------
    omega : [rad/s] frequencies (sign ignored).
    omega_low, omega_high : [rad/s] band edges; ``None`` for no limit.
    taper : [-] relative width of the shoulders, ``0 <= taper < 1``.
    """
    if not 0.0 <= taper < 1.0:
        raise SignalError(f"taper must be a fraction in [0, 1), got {taper!r}")
    w = np.abs(np.asarray(omega, dtype=float))
    gain = np.ones_like(w)
    if omega_low is not None:
        w0 = omega_low * (1.0 - taper)
        gain = np.where(w < w0, 0.0, gain)
        if taper > 0:
            ramp = (w >= w0) & (w < omega_low)
            s = (w[ramp] - w0) / (omega_low - w0)
            gain[ramp] = 0.5 * (1.0 - np.cos(np.pi * s))
    if omega_high is not None:
        w1 = omega_high * (1.0 + taper)
        gain = np.where(w > w1, 0.0, gain)
        if taper > 0:
            ramp = (w > omega_high) & (w <= w1)
            s = (w[ramp] - omega_high) / (w1 - omega_high)
            gain[ramp] *= 0.5 * (1.0 + np.cos(np.pi * s))
    return gain


def apply_spectral_gain(
    x: FloatArray, fs: float, gain_of_omega, *, axis: int, end_taper: float
) -> FloatArray:
    """Multiply the real FFT of ``x`` by ``gain_of_omega(ω)`` (complex allowed) and invert.

    With ``end_taper = 0`` the record is transformed as it is, i.e. as one period of a
    periodic signal: exact when it holds whole periods of every component, otherwise
    the jump between its last and first samples leaks over all frequencies (errors of
    a few percent that reach far into the record after integration). With
    ``end_taper > 0`` the least-squares line is removed, the record is multiplied by a
    Tukey window whose cosine ends each cover ``end_taper/2`` of it, zero-padded to twice
    its length and transformed; the line is added back times the gain at ω = 0 (i.e.
    dropped by high-passes and integrations). The result is then accurate to ~1e-4 of
    the signal outside the tapered ends; inside them it is attenuated and should be
    discarded.
    """
    if not 0.0 <= end_taper <= 1.0:
        raise SignalError(f"end_taper must be a fraction in [0, 1], got {end_taper!r}")
    xm = np.moveaxis(x, axis, -1)
    n = xm.shape[-1]
    trend = None
    if end_taper > 0 and n >= 3:
        trend = xm - ss.detrend(xm, axis=-1, type="linear")
        xm = (xm - trend) * ss.windows.tukey(n, end_taper)
        nfft = sfft.next_fast_len(2 * n, real=True)
    else:
        nfft = n
    spec = sfft.rfft(xm, n=nfft, axis=-1)
    omega = TWO_PI * sfft.rfftfreq(nfft, d=1.0 / fs)
    gain = np.asarray(gain_of_omega(omega))
    out = sfft.irfft(spec * gain, n=nfft, axis=-1)[..., :n]
    if trend is not None:
        g0 = complex(gain[0]).real
        if g0 != 0:
            out = out + g0 * trend
    return np.moveaxis(out, -1, axis)


# -- band-pass filters -------------------------------------------------------------------


def bandpass_fft(
    x: npt.ArrayLike,
    fs: float,
    *,
    f_low_hz: float | None = None,
    f_high_hz: float | None = None,
    omega_low: float | None = None,
    omega_high: float | None = None,
    taper: float = 0.0,
    end_taper: float = 0.0,
    axis: int = -1,
) -> FloatArray:
    """Band-pass by zeroing FFT components outside the band (thesis §2.3.2).

    Parameters
    ----------
    x : samples (any unit), uniform rate ``fs`` along ``axis``.
    fs : [Hz] sampling rate.
    f_low_hz, f_high_hz : [Hz] band edges, or
    omega_low, omega_high : [rad/s] band edges. Omit an edge for no limit on that side.
    taper : [-] relative width of raised-cosine shoulders just outside the band
        (see :func:`band_weight`); 0 is the brick-wall filter of the thesis.
    end_taper : fraction of the record tapered (Tukey window, half at each end) before a
        zero-padded FFT, see :func:`apply_spectral_gain`; ``0`` (default) is the thesis'
        plain FFT of the record taken as periodic. Use e.g. 0.05 for records that do not
        hold whole periods, and discard the tapered ends.
    axis : time axis.

    Returns
    -------
    The filtered samples, same shape and unit as ``x`` (zero phase).
    """
    arr, fs, lo, hi = _signal_and_band(
        x, fs, f_low_hz=f_low_hz, f_high_hz=f_high_hz, omega_low=omega_low, omega_high=omega_high
    )
    return apply_spectral_gain(
        arr,
        fs,
        lambda w: band_weight(w, omega_low=lo, omega_high=hi, taper=taper),
        axis=axis,
        end_taper=end_taper,
    )


def butterworth_sos(
    fs: float, *, omega_low: float | None, omega_high: float | None, order: int
) -> FloatArray:
    """Second-order sections of a digital Butterworth band-, high- or low-pass."""
    if not isinstance(order, int | np.integer) or order < 1:
        raise SignalError(f"order must be a positive integer, got {order!r}")
    if omega_low is None and omega_high is None:
        raise SignalError("give at least one band edge (low and/or high)")
    if omega_low is not None and omega_high is not None:
        wn: float | list[float] = [omega_low / TWO_PI, omega_high / TWO_PI]
        btype = "bandpass"
    elif omega_low is not None:
        wn, btype = omega_low / TWO_PI, "highpass"
    else:
        assert omega_high is not None
        wn, btype = omega_high / TWO_PI, "lowpass"
    return np.asarray(ss.butter(order, wn, btype=btype, fs=fs, output="sos"))


def bandpass_iir(
    x: npt.ArrayLike,
    fs: float,
    *,
    f_low_hz: float | None = None,
    f_high_hz: float | None = None,
    omega_low: float | None = None,
    omega_high: float | None = None,
    order: int = 4,
    axis: int = -1,
) -> FloatArray:
    """Zero-phase Butterworth band-pass (``sosfiltfilt``: forwards then backwards).

    The effective magnitude response is the square of the Butterworth design's, i.e.
    ``1 / (1 + (ω/ω_c)^(2·order))²`` for a low-pass; −6 dB at the band edges.

    Parameters
    ----------
    x : samples, uniform rate ``fs`` along ``axis``.
    fs : [Hz] sampling rate.
    f_low_hz, f_high_hz : [Hz] band edges, or
    omega_low, omega_high : [rad/s] band edges. Only a low edge gives a high-pass, only
        a high edge a low-pass.
    order : Butterworth order of the single pass.
    axis : time axis.
    """
    arr, fs, lo, hi = _signal_and_band(
        x, fs, f_low_hz=f_low_hz, f_high_hz=f_high_hz, omega_low=omega_low, omega_high=omega_high
    )
    if lo is None and hi is None:
        return arr.copy()
    sos = butterworth_sos(fs, omega_low=lo, omega_high=hi, order=order)
    n = arr.shape[axis]
    # Odd-reflection padding of two periods of the lowest edge lets the filter's start-up
    # transient (time constant ~ order/ω_c) die out before the record starts.
    w_min = lo if lo is not None else hi
    assert w_min is not None
    padlen = min(n - 1, max(3 * (2 * len(sos) + 1), int(np.ceil(2 * TWO_PI / w_min * fs))))
    return np.asarray(ss.sosfiltfilt(sos, arr, axis=axis, padlen=padlen))

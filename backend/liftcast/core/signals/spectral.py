"""Spectral estimates of measured records: Welch PSD, cross-spectra, coherence, H1.

Conventions (``docs/conventions.md``):

- Densities are one-sided and, by default, **per rad/s** on an angular-frequency axis
  ω [rad/s]: ``S(ω) = S(f) / 2π``; with ``unit='Hz'`` they are per Hz on f [Hz]. Either
  way ``∫ S = variance`` (Parseval, tested).
- Cross-spectra are ``G_xy = E[conj(X) Y]`` (``scipy.signal.csd``), so the H1 transfer
  function ``H = G_xy / G_xx`` has the phase of ``y`` relative to ``x`` under
  ``exp(+iωt)``: **positive phase = y leads x**; a pure delay ``y(t) = x(t − τ)`` gives
  ``H = exp(−iωτ)``, phase ``−ωτ``.

Statistics:

- Welch averages ``K`` segments of ``nperseg`` samples overlapping by ``overlap``. The
  equivalent degrees of freedom of the averaged estimate are (Percival & Walden 1993,
  eq. 292b; Welch 1967)::

      ν = 2K / (1 + 2 Σ_{m=1}^{K−1} (1 − m/K) |ρ(m)|²),  ρ(m) = Σ_t h_t h_{t+mS} / Σ_t h_t²

  with ``h`` the data window and ``S`` the segment shift (ν ≈ 1.89 K for a Hann window
  at 50 % overlap). ``ν Ŝ/S`` is then approximately χ²_ν, giving the interval
  ``[ν Ŝ / χ²_ν(1 − a/2), ν Ŝ / χ²_ν(a/2)]`` with ``a = 1 − confidence``.
- The H1 estimate uses ``n_d = ν/2`` effective independent averages. Its normalised
  random errors are (Bendat & Piersol, *Random Data*, ch. 9)
  ``ε = √(1 − γ²) / (|γ| √(2 n_d))`` for the gain (relative) and ``ε`` [rad] for the
  phase. The joint confidence region is a circle of radius ``r`` about ``Ĥ`` with
  ``r² = 2/(2n_d − 2) · F_{2, 2n_d−2}(confidence) · (1 − γ²) Ĝ_yy / Ĝ_xx``; the gain and
  phase bounds reported are that circle's (conservative for gain or phase alone).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
import numpy.typing as npt
import scipy.signal as ss
import scipy.stats as st

from liftcast.core.signals.filters import SignalError, as_signal, check_rate

LOG = logging.getLogger(__name__)

FloatArray = npt.NDArray[np.float64]
ComplexArray = npt.NDArray[np.complex128]
TWO_PI = 2.0 * np.pi

Unit = Literal["rad/s", "Hz"]
Detrend = Literal["constant", "linear"] | None


@dataclass(frozen=True)
class WelchSetup:
    """Segmenting of a Welch estimate.

    Attributes
    ----------
    nperseg, noverlap : samples per segment and shared between neighbours.
    n_segments : number of averaged segments ``K``.
    dof : equivalent degrees of freedom ``ν`` of an auto-spectral estimate.
    """

    nperseg: int
    noverlap: int
    n_segments: int
    dof: float


def welch_dof(window: str | tuple | npt.ArrayLike, nperseg: int, noverlap: int, n: int) -> float:
    """Equivalent degrees of freedom of a Welch estimate (Percival & Walden eq. 292b).

    Parameters
    ----------
    window : scipy window spec or the window samples.
    nperseg, noverlap : segment length and overlap [samples].
    n : record length [samples].
    """
    h = _window(window, nperseg)
    step = nperseg - noverlap
    k = (n - noverlap) // step
    if k < 1:
        raise SignalError(f"record of {n} samples is shorter than one segment ({nperseg})")
    h2 = np.sum(h**2)
    total = 0.0
    for m in range(1, k):
        lag = m * step
        if lag >= nperseg:
            break
        rho = np.sum(h[: nperseg - lag] * h[lag:]) / h2
        total += (1.0 - m / k) * rho**2
    return float(2.0 * k / (1.0 + 2.0 * total))


def _window(window: str | tuple | npt.ArrayLike, nperseg: int) -> FloatArray:
    if isinstance(window, str | tuple):
        return np.asarray(ss.get_window(window, nperseg), dtype=float)
    h = np.asarray(window, dtype=float)
    if h.shape != (nperseg,):
        raise SignalError(f"window array must have nperseg={nperseg} samples, got {h.shape}")
    return h


def _setup(
    n: int, *, nperseg: int, overlap: float, window: str | tuple | npt.ArrayLike
) -> WelchSetup:
    if not isinstance(nperseg, int | np.integer) or nperseg < 4:
        raise SignalError(f"nperseg must be an integer >= 4, got {nperseg!r}")
    if nperseg > n:
        raise SignalError(f"nperseg={nperseg} exceeds the record length of {n} samples")
    if not 0.0 <= overlap < 1.0:
        raise SignalError(f"overlap must be a fraction in [0, 1), got {overlap!r}")
    noverlap = round(overlap * nperseg)
    noverlap = min(noverlap, nperseg - 1)
    step = nperseg - noverlap
    k = (n - noverlap) // step
    dof = welch_dof(window, int(nperseg), noverlap, n)
    return WelchSetup(nperseg=int(nperseg), noverlap=noverlap, n_segments=int(k), dof=dof)


def _check_unit(unit: str) -> None:
    if unit not in ("rad/s", "Hz"):
        raise SignalError(f"unit must be 'rad/s' or 'Hz', got {unit!r}")


def _check_confidence(confidence: float) -> None:
    if not 0.0 < confidence < 1.0:
        raise SignalError(f"confidence must be in (0, 1), got {confidence!r}")


def _welch_setup(
    n: int,
    fs: float,
    *,
    nperseg: int,
    overlap: float,
    window: str | tuple | npt.ArrayLike,
    unit: Unit,
    detrend: Detrend,
    axis: int,
) -> tuple[WelchSetup, dict[str, Any]]:
    """Check the arguments every Welch estimate shares (unit, segmenting) for a record of
    ``n`` samples at ``fs`` [Hz]; the segmenting and the keyword arguments of
    ``scipy.signal.welch``/``csd`` (density scaling) that go with it."""
    _check_unit(unit)
    setup = _setup(n, nperseg=nperseg, overlap=overlap, window=window)
    kwargs: dict[str, Any] = dict(
        fs=fs,
        window=window if isinstance(window, str | tuple) else np.asarray(window),
        nperseg=setup.nperseg,
        noverlap=setup.noverlap,
        detrend=detrend if detrend is not None else False,
        scaling="density",
        axis=axis,
    )
    return setup, kwargs


def _to_unit(freq_hz: FloatArray, density_hz: npt.NDArray, unit: Unit):
    if unit == "Hz":
        return freq_hz, density_hz
    return TWO_PI * freq_hz, density_hz / TWO_PI


def chi2_interval(dof: float, confidence: float) -> tuple[float, float]:
    """Multipliers ``(lo, hi)`` so that ``[lo·Ŝ, hi·Ŝ]`` is the χ² confidence interval."""
    _check_confidence(confidence)
    a = 1.0 - confidence
    return float(dof / st.chi2.ppf(1.0 - a / 2.0, dof)), float(dof / st.chi2.ppf(a / 2.0, dof))


@dataclass(frozen=True)
class PowerSpectrum:
    """One-sided Welch power spectral density with its confidence interval.

    Attributes
    ----------
    frequency : (nf,) ω [rad/s] (``unit='rad/s'``) or f [Hz] (``unit='Hz'``).
    density : (..., nf) [x² per rad/s or per Hz].
    lower, upper : (..., nf) confidence bounds of the density.
    unit : frequency unit of the axis and of the density.
    confidence : confidence level of ``lower``/``upper``.
    setup : segmenting and equivalent degrees of freedom.
    """

    frequency: FloatArray
    density: FloatArray
    lower: FloatArray
    upper: FloatArray
    unit: Unit
    confidence: float
    setup: WelchSetup

    @property
    def dof(self) -> float:
        return self.setup.dof

    @property
    def resolution(self) -> float:
        """Bin width of ``frequency`` [rad/s or Hz]."""
        return float(self.frequency[1] - self.frequency[0])

    def variance(self) -> FloatArray:
        """``Σ S Δ`` over all bins — the record's (segment-averaged, windowed) variance."""
        return np.asarray(self.density.sum(axis=-1) * self.resolution)


def _prep_pair(x, y, fs, axis):
    xa = as_signal(x, "x")
    ya = as_signal(y, "y")
    if xa.shape[axis] != ya.shape[axis]:
        raise SignalError(
            f"x and y must have the same number of samples, got {xa.shape[axis]} and "
            f"{ya.shape[axis]}"
        )
    return xa, ya, check_rate(fs)


def welch_psd(
    x: npt.ArrayLike,
    fs: float,
    *,
    nperseg: int,
    window: str | tuple | npt.ArrayLike = "hann",
    overlap: float = 0.5,
    unit: Unit = "rad/s",
    confidence: float = 0.95,
    detrend: Detrend = "constant",
    axis: int = -1,
) -> PowerSpectrum:
    """Welch estimate of the one-sided PSD with χ² confidence bounds.

    Parameters
    ----------
    x : samples [unit u] at rate ``fs`` along ``axis`` (several channels at once allowed).
    fs : [Hz] sampling rate.
    nperseg : samples per segment (resolution ``fs/nperseg`` Hz).
    window : scipy window spec or array of ``nperseg`` samples.
    overlap : fraction of a segment shared with the next, in [0, 1).
    unit : ``'rad/s'`` (density per rad/s on ω) or ``'Hz'``.
    confidence : level of the χ² interval (equivalent-dof, see module docstring).
    detrend : per-segment detrending (``'constant'``, ``'linear'`` or ``None``).
    axis : time axis.
    """
    xa = as_signal(x)
    fs = check_rate(fs)
    setup, kw = _welch_setup(xa.shape[axis], fs, nperseg=nperseg, overlap=overlap,
                             window=window, unit=unit, detrend=detrend, axis=axis)
    f, p = ss.welch(xa, **kw)
    if axis not in (-1, xa.ndim - 1):
        p = np.moveaxis(p, axis, -1)
    freq, dens = _to_unit(f, p, unit)
    lo, hi = chi2_interval(setup.dof, confidence)
    return PowerSpectrum(freq, dens, lo * dens, hi * dens, unit, confidence, setup)


@dataclass(frozen=True)
class CrossSpectrum:
    """One-sided cross-spectral density ``G_xy = E[conj(X) Y]`` and the two auto-spectra.

    Attributes
    ----------
    frequency : (nf,) [rad/s] or [Hz].
    gxy : (..., nf) complex [x·y per rad/s or per Hz].
    gxx, gyy : (..., nf) auto-spectral densities from the same segments.
    unit : frequency unit.
    setup : segmenting and equivalent degrees of freedom.
    """

    frequency: FloatArray
    gxy: ComplexArray
    gxx: FloatArray
    gyy: FloatArray
    unit: Unit
    setup: WelchSetup

    @property
    def coherence(self) -> FloatArray:
        """Magnitude-squared coherence ``γ² = |G_xy|² / (G_xx G_yy)`` in [0, 1]."""
        with np.errstate(invalid="ignore", divide="ignore"):
            c = np.abs(self.gxy) ** 2 / (self.gxx * self.gyy)
        return np.clip(np.nan_to_num(c, nan=0.0), 0.0, 1.0)


def cross_spectrum(
    x: npt.ArrayLike,
    y: npt.ArrayLike,
    fs: float,
    *,
    nperseg: int,
    window: str | tuple | npt.ArrayLike = "hann",
    overlap: float = 0.5,
    unit: Unit = "rad/s",
    detrend: Detrend = "constant",
    axis: int = -1,
) -> CrossSpectrum:
    """Welch cross-spectral density of ``y`` against ``x`` (and both auto-spectra).

    Parameters as :func:`welch_psd`; ``x`` and ``y`` share ``fs`` and the time axis
    length (extra axes broadcast).
    """
    xa, ya, fs = _prep_pair(x, y, fs, axis)
    setup, kw = _welch_setup(xa.shape[axis], fs, nperseg=nperseg, overlap=overlap,
                             window=window, unit=unit, detrend=detrend, axis=axis)
    f, pxy = ss.csd(xa, ya, **kw)
    _, pxx = ss.welch(xa, **kw)
    _, pyy = ss.welch(ya, **kw)
    if axis not in (-1, max(xa.ndim, ya.ndim) - 1):
        pxy, pxx, pyy = (np.moveaxis(a, axis, -1) for a in (pxy, pxx, pyy))
    freq, gxy = _to_unit(f, pxy, unit)
    _, gxx = _to_unit(f, pxx, unit)
    _, gyy = _to_unit(f, pyy, unit)
    return CrossSpectrum(freq, gxy, gxx, gyy, unit, setup)


def coherence(
    x: npt.ArrayLike,
    y: npt.ArrayLike,
    fs: float,
    *,
    nperseg: int,
    window: str | tuple | npt.ArrayLike = "hann",
    overlap: float = 0.5,
    unit: Unit = "rad/s",
    detrend: Detrend = "constant",
    axis: int = -1,
) -> tuple[FloatArray, FloatArray]:
    """Magnitude-squared coherence ``(frequency, γ²)`` of ``x`` and ``y`` (Welch)."""
    cs = cross_spectrum(
        x,
        y,
        fs,
        nperseg=nperseg,
        window=window,
        overlap=overlap,
        unit=unit,
        detrend=detrend,
        axis=axis,
    )
    return cs.frequency, cs.coherence


@dataclass(frozen=True)
class TransferFunction:
    """H1 estimate ``Ĥ = G_xy / G_xx`` of the response ``y`` to the input ``x``.

    Attributes
    ----------
    frequency : (nf,) [rad/s] or [Hz].
    response : (..., nf) complex ``Ĥ`` [y/x]; phase positive when y leads x.
    coherence : (..., nf) γ².
    n_averages : effective number of independent averages ``n_d = ν/2``.
    gain_std : (..., nf) [y/x] standard error of ``|Ĥ|`` (``ε |Ĥ|``).
    phase_std : (..., nf) [rad] standard error of the phase (``ε``).
    radius : (..., nf) [y/x] radius of the joint confidence circle about ``Ĥ``.
    confidence : level of ``radius`` and the bounds.
    unit : frequency unit.
    """

    frequency: FloatArray
    response: ComplexArray
    coherence: FloatArray
    n_averages: float
    gain_std: FloatArray
    phase_std: FloatArray
    radius: FloatArray
    confidence: float
    unit: Unit

    @property
    def gain(self) -> FloatArray:
        return np.abs(self.response)

    @property
    def phase(self) -> FloatArray:
        """[rad] in (−π, π]; positive = output leads input."""
        return np.angle(self.response)

    @property
    def gain_lower(self) -> FloatArray:
        return np.maximum(self.gain - self.radius, 0.0)

    @property
    def gain_upper(self) -> FloatArray:
        return self.gain + self.radius

    @property
    def phase_halfwidth(self) -> FloatArray:
        """[rad] half-width of the phase interval from the confidence circle (π if r ≥ |Ĥ|)."""
        with np.errstate(invalid="ignore", divide="ignore"):
            ratio = self.radius / self.gain
        return np.where(ratio < 1.0, np.arcsin(np.clip(ratio, 0.0, 1.0)), np.pi)


def h1_transfer(
    x_in: npt.ArrayLike,
    y_out: npt.ArrayLike,
    fs: float,
    *,
    nperseg: int,
    window: str | tuple | npt.ArrayLike = "hann",
    overlap: float = 0.5,
    unit: Unit = "rad/s",
    confidence: float = 0.95,
    detrend: Detrend = "constant",
    axis: int = -1,
) -> TransferFunction:
    """H1 transfer function from ``x_in`` to ``y_out`` with coherence-based uncertainty.

    Parameters as :func:`welch_psd`. H1 is unbiased by noise on the output; noise on
    the input biases the gain low by ``1/(1 + N_xx/G_xx)``.
    """
    cs = cross_spectrum(
        x_in,
        y_out,
        fs,
        nperseg=nperseg,
        window=window,
        overlap=overlap,
        unit=unit,
        detrend=detrend,
        axis=axis,
    )
    _check_confidence(confidence)
    with np.errstate(invalid="ignore", divide="ignore"):
        h = np.where(cs.gxx > 0, cs.gxy / cs.gxx, 0.0)
    g2 = cs.coherence
    n_d = cs.setup.dof / 2.0
    with np.errstate(invalid="ignore", divide="ignore"):
        eps = np.sqrt((1.0 - g2) / (2.0 * n_d * g2))
    eps = np.where(g2 > 0, eps, np.inf)
    dfd = max(2.0 * n_d - 2.0, 1.0)
    fq = st.f.ppf(confidence, 2.0, dfd)
    with np.errstate(invalid="ignore", divide="ignore"):
        r2 = (2.0 / dfd) * fq * (1.0 - g2) * np.where(cs.gxx > 0, cs.gyy / cs.gxx, np.inf)
    return TransferFunction(
        frequency=cs.frequency,
        response=h,
        coherence=g2,
        n_averages=n_d,
        gain_std=eps * np.abs(h),
        phase_std=eps,
        radius=np.sqrt(np.maximum(r2, 0.0)),
        confidence=confidence,
        unit=cs.unit,
    )

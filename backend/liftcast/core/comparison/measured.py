"""Measured cross-spectra: all channels of a record on one time base, one Welch matrix.

Spectra are one-sided, per rad/s, on ω [rad/s]; ``G[k, i, j] = E[X_i conj(X_j)]``
(scaled), i.e. ``G_ij`` is ``scipy.signal.csd(x_j, x_i)``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import scipy.fft as sfft

from liftcast.core.comparison.inputs import ComparisonError, _check_band, _select_channels
from liftcast.core.comparison.kernel import WelchKernel
from liftcast.core.records import LiftRecord
from liftcast.core.signals.filters import SignalError
from liftcast.core.signals.resample import resample_to_common
from liftcast.core.signals.spectral import welch_dof

FloatArray = npt.NDArray[np.float64]
ComplexArray = npt.NDArray[np.complex128]
TWO_PI = 2.0 * np.pi


@dataclass(frozen=True, eq=False)
class MeasuredSpectra:
    """Welch cross-spectral matrix of a record's channels, in a declared band.

    Attributes
    ----------
    omega : (nω,) [rad/s] bin frequencies inside ``band_rad_s``.
    names : (nc,) channel names; units : (nc,) SI units.
    G : (nω, nc, nc) complex one-sided cross-spectral density per rad/s,
        ``G[k, i, j] = E[X_i conj(X_j)]`` (Hermitian in i, j).
    dof : equivalent degrees of freedom ν of an auto-spectral estimate.
    coherence : (nω, nc, nc) magnitude-squared coherence ``|G_ij|² / (G_ii G_jj)``.
    band_rad_s : [rad/s] declared analysis band (inclusive).
    kernel : the segmenting (:class:`WelchKernel`).
    n_segments : valid segments averaged.
    time_span_s : [s] start and end of the common time base.
    used_duration_s : [s] time covered by the averaged segments.
    sample_rates_hz : (nc,) channels' own median rates.
    noise_std : (nc,) declared sensor noise standard deviations (SI; NaN if undeclared).
    total_variance : (nc,) variance of each detrended channel over all frequencies.
    notes : what was dropped or assumed.
    """

    omega: FloatArray
    names: tuple[str, ...]
    units: tuple[str, ...]
    G: ComplexArray
    dof: float
    coherence: FloatArray
    band_rad_s: tuple[float, float]
    kernel: WelchKernel
    n_segments: int
    time_span_s: tuple[float, float]
    used_duration_s: float
    sample_rates_hz: FloatArray
    noise_std: FloatArray
    total_variance: FloatArray
    notes: tuple[str, ...] = ()

    @property
    def auto(self) -> FloatArray:
        """(nω, nc) auto-spectral densities (real diagonal of ``G``)."""
        return np.real(np.einsum("kii->ki", self.G))

    @property
    def resolution(self) -> float:
        """[rad/s] bin width."""
        return self.kernel.resolution

    def index(self, name: str) -> int:
        try:
            return self.names.index(name)
        except ValueError:
            raise KeyError(f"no channel {name!r} (have {list(self.names)})") from None

    def variance_in_band(self) -> FloatArray:
        """(nc,) variance in the band: ``Σ_k G_ii(ω_k) Δω``."""
        return self.auto.sum(axis=0) * self.resolution


def default_nperseg(n_samples: int, *, min_segments: int = 8) -> int:
    """Largest power of two giving at least ``min_segments`` non-overlapping segments."""
    n = 2 ** math.floor(math.log2(max(n_samples / min_segments, 16)))
    return int(max(min(n, n_samples), 16))


def _welch_matrix(x: FloatArray, valid: npt.NDArray[np.bool_], kernel: WelchKernel
                  ) -> tuple[FloatArray, ComplexArray, int]:
    """One-sided Welch CSD matrix per rad/s from (nc, nt) samples, skipping bad segments."""
    nperseg, step = kernel.nperseg, kernel.nperseg - kernel.noverlap
    nt = x.shape[1]
    starts = np.arange(0, nt - nperseg + 1, step)
    if starts.size == 0:
        raise ComparisonError(f"nperseg: {nperseg} samples exceed the common record of {nt}")
    idx = starts[:, None] + np.arange(nperseg)[None, :]
    good = np.all(valid[idx], axis=1)
    if not np.any(good):
        raise ComparisonError("channels: no segment of the common time base is free of gaps")
    segs = x[:, idx[good]]  # (nc, K, nperseg)
    segs = segs - segs.mean(axis=-1, keepdims=True)
    h = kernel.taper()
    spec = sfft.rfft(segs * h, axis=-1)  # (nc, K, nf)
    k = int(good.sum())
    scale = 1.0 / (kernel.rate_hz * np.sum(h**2))
    g = np.einsum("ikf,jkf->fij", spec, np.conj(spec)) * (scale / k)
    g[1:] *= 2.0  # one-sided
    if nperseg % 2 == 0:
        g[-1] /= 2.0  # the Nyquist bin is not doubled
    f = sfft.rfftfreq(nperseg, 1.0 / kernel.rate_hz)
    return TWO_PI * f, g / TWO_PI, k


def measured_cross_spectra(
    record: LiftRecord,
    *,
    channels: Sequence[str] | None = None,
    band_rad_s: tuple[float, float],
    nperseg: int | None = None,
    rate_hz: float | None = None,
    overlap: float = 0.5,
    window: str = "hann",
    t_start: float | None = None,
    t_end: float | None = None,
) -> MeasuredSpectra:
    """Welch cross-spectral matrix of a record's channels on one uniform time base.

    Every channel is resampled band-limited (``resample_to_common(method='fft')``, an
    ideal low-pass at the lower Nyquist, so slower or jittery channels do not alias),
    linearly detrended over the common span, cut into Hann-windowed segments with
    ``overlap`` and averaged; segments touching a gap or NaN run of any channel are
    skipped. Only bins inside ``band_rad_s`` are kept.

    Parameters
    ----------
    record : the lift record (SI channels, own time bases).
    channels : names to use (default all, in record order).
    band_rad_s : [rad/s] (low, high) analysis band, declared in the result.
    nperseg : samples per segment at ``rate_hz`` (default :func:`default_nperseg`, at
        least 8 independent segments: ν ≳ 15).
    rate_hz : [Hz] common rate (default: the slowest channel's rate).
    overlap : segment overlap fraction in [0, 1).
    window : scipy window name.
    t_start, t_end : [s] optional common span (default: the span all channels share).

    Raises
    ------
    ComparisonError
        Unknown channels, a band above a channel's Nyquist frequency, too short a record.
    """
    chans = _select_channels(record, channels)
    if not chans:
        raise ComparisonError("channels: the record has no channel")
    lo, hi = _check_band(band_rad_s)
    rates = np.array([c.sample_rate for c in chans])
    rate = float(rates.min()) if rate_hz is None else float(rate_hz)
    if not (math.isfinite(rate) and rate > 0):
        raise ComparisonError(f"rate_hz: must be a positive rate in Hz, got {rate_hz!r}")
    for c, r in zip(chans, rates, strict=True):
        nyq = np.pi * min(r, rate)
        if hi > 0.95 * nyq:
            raise ComparisonError(
                f"band_rad_s: the high edge {hi:.4g} rad/s is above 95 % of channel "
                f"{c.name!r}'s Nyquist frequency {nyq:.4g} rad/s (rate {min(r, rate):.4g} Hz)")
    if not 0.0 <= overlap < 1.0:
        raise ComparisonError(f"overlap: must be in [0, 1), got {overlap!r}")
    try:
        res = resample_to_common([c.time for c in chans], [c.values for c in chans],
                                 rate_hz=rate, method="fft", names=[c.name for c in chans],
                                 t_start=t_start, t_end=t_end)
    except SignalError as exc:
        raise ComparisonError(f"channels: {exc}") from exc
    valid = res.all_valid
    x = res.values.copy()
    notes: list[str] = []
    if not valid.all():
        notes.append(f"{int((~valid).sum())} of {valid.size} common samples fall in gaps or "
                     "NaN runs; segments touching them are skipped")
    # Linear detrend over the valid samples (sensor drift, static loads).
    t = res.time_s - res.time_s[0]
    tv = t[valid]
    a = np.column_stack([np.ones_like(tv), tv])
    coef, *_ = np.linalg.lstsq(a, x[:, valid].T, rcond=None)
    x = x - (coef[0][:, None] + coef[1][:, None] * t[None, :])
    x[:, ~valid] = 0.0
    nt = x.shape[1]
    n_per = default_nperseg(int(valid.sum())) if nperseg is None else int(nperseg)
    if n_per < 16 or n_per > nt:
        raise ComparisonError(f"nperseg: must be between 16 and the {nt} common samples, "
                              f"got {n_per}")
    noverlap = min(round(overlap * n_per), n_per - 1)
    kernel = WelchKernel(rate, n_per, noverlap, window)
    if kernel.resolution > (hi - lo) / 3:
        raise ComparisonError(
            f"nperseg: resolution {kernel.resolution:.4g} rad/s leaves fewer than 3 bins in "
            f"the band {lo:.4g}–{hi:.4g} rad/s; use a longer segment")
    omega, g, k = _welch_matrix(x, valid, kernel)
    step = n_per - noverlap
    dof = welch_dof(window, n_per, noverlap, (k - 1) * step + n_per)
    inband = (omega >= lo - 1e-12) & (omega <= hi + 1e-12)
    g_band = g[inband]
    diag = np.real(np.einsum("kii->ki", g_band))
    with np.errstate(invalid="ignore", divide="ignore"):
        coh = np.abs(g_band) ** 2 / (diag[:, :, None] * diag[:, None, :])
    coh = np.clip(np.nan_to_num(coh, nan=0.0), 0.0, 1.0)
    total_var = np.var(x[:, valid], axis=1)
    noise = np.array([np.nan if c.noise_std is None else float(c.noise_std) for c in chans])
    if k < 8:
        notes.append(f"only {k} Welch segments (ν = {dof:.1f}): wide confidence intervals")
    return MeasuredSpectra(
        omega=omega[inband], names=tuple(c.name for c in chans),
        units=tuple(c.unit for c in chans), G=g_band, dof=float(dof), coherence=coh,
        band_rad_s=(lo, hi), kernel=kernel, n_segments=k,
        time_span_s=(float(res.time_s[0]), float(res.time_s[-1])),
        used_duration_s=float(((k - 1) * step + n_per) / rate), sample_rates_hz=rates,
        noise_std=noise, total_variance=total_var, notes=tuple(notes))

"""Resampling of channels with different, jittery rates onto one uniform time base.

Measured lift records hold channels from different devices: motion sensors at about
25 Hz each with a slightly different rate (thesis §4.3.1), a crane's load pins at
another rate, with timestamp jitter, dropped samples and NaNs. :func:`resample_to_common`
puts them on one uniform grid ``t_start + k / rate_hz`` and says, per channel and per
output sample, whether the value is trustworthy:

- NaN/inf samples are dropped before interpolating and counted;
- a **gap** is an interval between consecutive valid samples longer than
  ``gap_factor`` times the channel's nominal step (the median step). Output samples
  inside a gap, and outside the channel's time span (no extrapolation), are marked
  invalid and set to NaN — never silently interpolated. ``on_gap='raise'`` raises a
  :class:`GapError` naming the channel instead.

Methods: ``'linear'`` (``np.interp``), ``'cubic'`` (a cubic spline per gap-free segment)
and ``'fft'`` (band-limited: each gap-free segment is first put on a uniform grid at the
channel's own rate by a cubic spline, then resampled with ``scipy.signal.resample``,
an ideal low-pass at the lower of the two Nyquist frequencies, so downsampling does
not alias). Linear and cubic interpolation do not low-pass: when downsampling noisy
channels, low-pass them first or use ``'fft'``.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
import numpy.typing as npt
import scipy.interpolate as si
import scipy.signal as ss

from liftcast.core.signals.filters import SignalError, check_rate

LOG = logging.getLogger(__name__)

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]

Method = Literal["linear", "cubic", "fft"]


class GapError(SignalError):
    """A channel has a gap (or NaNs) inside the requested time span."""

    def __init__(self, channel: str, message: str) -> None:
        super().__init__(f"channel {channel!r}: {message}")
        self.channel = channel


@dataclass(frozen=True)
class ChannelReport:
    """What resampling found in one channel.

    Attributes
    ----------
    name : channel name.
    nominal_dt : [s] median sample step of the valid samples.
    n_samples : input samples; n_nan : of which NaN/inf (dropped).
    n_duplicate : repeated timestamps dropped (first kept).
    gaps : (k, 2) [s] start and end times of gaps (between valid samples).
    n_invalid : output samples marked invalid (gaps, NaN runs, outside the span).
    """

    name: str
    nominal_dt: float
    n_samples: int
    n_nan: int
    n_duplicate: int
    gaps: FloatArray
    n_invalid: int


@dataclass(frozen=True)
class ResampledChannels:
    """Channels on a common uniform time base.

    Attributes
    ----------
    time_s : (nt,) [s] uniform grid ``t_start + k / rate_hz``.
    values : (nch, nt) resampled values in the channels' units; NaN where invalid.
    valid : (nch, nt) True where the value is interpolated from nearby samples.
    names : channel names, in input order.
    rate_hz : [Hz].
    reports : per-channel :class:`ChannelReport`.
    """

    time_s: FloatArray
    values: FloatArray
    valid: BoolArray
    names: tuple[str, ...]
    rate_hz: float
    reports: tuple[ChannelReport, ...] = field(default_factory=tuple)

    def channel(self, name: str) -> FloatArray:
        """Values of channel ``name`` (NaN where invalid)."""
        try:
            return self.values[self.names.index(name)]
        except ValueError as exc:
            raise KeyError(f"no channel {name!r}; have {list(self.names)}") from exc

    @property
    def all_valid(self) -> BoolArray:
        """(nt,) True where every channel is valid."""
        return np.asarray(np.all(self.valid, axis=0))


def _clean_channel(t: npt.ArrayLike, v: npt.ArrayLike, name: str):
    ta = np.asarray(t, dtype=float)
    va = np.asarray(v, dtype=float)
    if ta.ndim != 1 or va.ndim != 1:
        raise SignalError(
            f"channel {name!r}: time and values must be 1-D, got {ta.shape}, {va.shape}"
        )
    if ta.shape != va.shape:
        raise SignalError(f"channel {name!r}: {ta.size} timestamps but {va.size} values")
    if not np.all(np.isfinite(ta)):
        raise SignalError(f"channel {name!r}: timestamps contain NaN/inf")
    order = np.argsort(ta, kind="stable")
    ta, va = ta[order], va[order]
    dup = np.zeros(ta.size, dtype=bool)
    dup[1:] = np.diff(ta) <= 0
    n_dup = int(dup.sum())
    if n_dup:
        LOG.warning("channel %r: dropped %d repeated timestamps", name, n_dup)
    ta, va = ta[~dup], va[~dup]
    finite = np.isfinite(va)
    n_nan = int((~finite).sum())
    return ta[finite], va[finite], n_nan, n_dup, ta


def _segments(t: FloatArray, max_step: float) -> list[tuple[int, int]]:
    """Index ranges [i0, i1) of runs of samples with no step above ``max_step``."""
    breaks = np.flatnonzero(np.diff(t) > max_step) + 1
    starts = np.concatenate([[0], breaks])
    ends = np.concatenate([breaks, [t.size]])
    return list(zip(starts.tolist(), ends.tolist(), strict=True))


def _fft_segment(ts: FloatArray, vs: FloatArray, grid: FloatArray, dt_in: float) -> FloatArray:
    """Band-limited resampling of one gap-free segment onto ``grid`` (inside its span).

    The segment is put on a uniform grid spanning exactly ``[grid[0], grid[-1]]`` at about
    the channel's own step by a cubic spline; the line through its end values is removed
    and the residual (zero at both ends) is extended by odd reflection, which makes it
    periodic over twice the span with continuous value and slope; ``scipy.signal.resample``
    (an ideal low-pass at the lower Nyquist frequency) then lands on the output grid.
    """
    n_out = grid.size
    if ts.size < 4 or n_out < 3:
        return np.interp(grid, ts, vs)
    span = grid[-1] - grid[0]
    n_int = max(round(span / dt_in), 2)
    mid_t = grid[0] + span * np.arange(n_int + 1) / n_int
    mid = si.CubicSpline(ts, vs)(mid_t)
    slope = (mid[-1] - mid[0]) / span
    resid = mid - (mid[0] + slope * (mid_t - grid[0]))
    periodic = np.concatenate([resid, -resid[-2:0:-1]])  # 2 n_int samples over 2 span
    out = ss.resample(periodic, 2 * (n_out - 1))[:n_out]
    return np.asarray(out + mid[0] + slope * (grid - grid[0]))


def resample_to_common(
    times: Sequence[npt.ArrayLike],
    values: Sequence[npt.ArrayLike],
    *,
    rate_hz: float,
    t_start: float | None = None,
    t_end: float | None = None,
    method: Method = "linear",
    names: Sequence[str] | None = None,
    gap_factor: float = 3.0,
    on_gap: Literal["mask", "raise"] = "mask",
) -> ResampledChannels:
    """Put channels sampled at their own (jittery) instants on one uniform time base.

    Parameters
    ----------
    times : per channel, (n_i,) [s] sample timestamps (any order; repeats dropped).
    values : per channel, (n_i,) samples in the channel's unit (NaN = missing).
    rate_hz : [Hz] output rate.
    t_start, t_end : [s] output span; default: the span common to all channels (latest
        first valid sample to earliest last valid sample).
    method : ``'linear'``, ``'cubic'`` or ``'fft'`` (see module docstring).
    names : channel names for reports and errors (default ``ch0, ch1, …``).
    gap_factor : a step between valid samples longer than this times the channel's
        nominal (median) step is a gap.
    on_gap : ``'mask'`` marks gap samples invalid (NaN); ``'raise'`` raises
        :class:`GapError` if any output sample of a channel falls in a gap or outside
        its span.

    Returns
    -------
    :class:`ResampledChannels`.
    """
    rate = check_rate(rate_hz, "rate_hz")
    if len(times) != len(values):
        raise SignalError(f"{len(times)} time arrays but {len(values)} value arrays")
    if len(times) == 0:
        raise SignalError("no channels given")
    nch = len(times)
    chan_names = tuple(names) if names is not None else tuple(f"ch{i}" for i in range(nch))
    if len(chan_names) != nch:
        raise SignalError(f"{len(chan_names)} names for {nch} channels")
    if method not in ("linear", "cubic", "fft"):
        raise SignalError(f"method must be 'linear', 'cubic' or 'fft', got {method!r}")
    if not gap_factor > 1.0:
        raise SignalError(f"gap_factor must be > 1, got {gap_factor!r}")
    if on_gap not in ("mask", "raise"):
        raise SignalError(f"on_gap must be 'mask' or 'raise', got {on_gap!r}")

    cleaned = []
    for t, v, name in zip(times, values, chan_names, strict=True):
        tv, vv, n_nan, n_dup, t_all = _clean_channel(t, v, name)
        if tv.size < 2:
            raise GapError(name, f"fewer than 2 valid samples ({tv.size})")
        cleaned.append((tv, vv, n_nan, n_dup, t_all))

    t0 = max(c[0][0] for c in cleaned) if t_start is None else float(t_start)
    t1 = min(c[0][-1] for c in cleaned) if t_end is None else float(t_end)
    if not t1 > t0:
        raise SignalError(
            f"empty output span: t_start={t0!r} s is not before t_end={t1!r} s "
            "(channels may not overlap in time)"
        )
    nt = int(np.floor((t1 - t0) * rate + 1e-9)) + 1
    grid = t0 + np.arange(nt) / rate

    out = np.full((nch, nt), np.nan)
    valid = np.zeros((nch, nt), dtype=bool)
    reports = []
    for i, (tv, vv, n_nan, n_dup, t_all) in enumerate(cleaned):
        name = chan_names[i]
        nominal = float(np.median(np.diff(t_all)))
        segs = _segments(tv, gap_factor * nominal)
        gaps = np.array([[tv[a - 1], tv[a]] for a, _ in segs[1:]], dtype=float).reshape(-1, 2)
        for a, b in segs:
            ts, vs = tv[a:b], vv[a:b]
            # The grid's end points are sums of floats: allow them a rounding error
            # past the segment's ends and evaluate them at the ends.
            tol = 1e-6 / rate
            inside = (grid >= ts[0] - tol) & (grid <= ts[-1] + tol)
            if not np.any(inside):
                continue
            g = np.clip(grid[inside], ts[0], ts[-1])
            if b - a == 1:
                vals = np.full(g.size, vs[0])
            elif method == "linear" or b - a < 4:
                vals = np.interp(g, ts, vs)
            elif method == "cubic":
                vals = si.CubicSpline(ts, vs, extrapolate=False)(g)
            else:
                vals = _fft_segment(ts, vs, g, nominal)
            out[i, inside] = vals
            valid[i, inside] = True
        n_invalid = int((~valid[i]).sum())
        rep = ChannelReport(name, nominal, int(np.size(times[i])), n_nan, n_dup, gaps, n_invalid)
        reports.append(rep)
        if n_invalid:
            msg = (
                f"{n_invalid} of {nt} output samples invalid ({gaps.shape[0]} gaps longer "
                f"than {gap_factor:g} × {nominal:.4g} s, {n_nan} NaN samples)"
            )
            if on_gap == "raise":
                where = grid[~valid[i]]
                raise GapError(name, f"{msg}; first invalid at t = {where[0]:.6g} s")
            LOG.info("channel %r: %s", name, msg)
    return ResampledChannels(grid, out, valid, chan_names, rate, tuple(reports))

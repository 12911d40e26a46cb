"""Time series of sea states: forecasts and buoy records.

A :class:`SeaStateSeries` holds, for each UTC time step, either

- a **parametric** sea state: a tuple of :class:`liftcast.core.spectra.Partition`
  (Hs [m], Tp [s], coming-from direction [rad, nautical], spreading, spectrum shape, γ,
  label), as forecast providers and our JSON/CSV formats give them; or
- a **spectral** sea state: one :class:`~liftcast.core.spectrum2d.DirectionalSpectrum`
  (per rad/s per rad, nautical coming-from), as WAVEWATCH III and buoys give them.

Both kinds may be mixed in one series. :meth:`SeaStateSeries.to_spectra` puts every
step on one (ω, θ) grid as a batched DirectionalSpectrum of shape (nt, nω, nθ), which
is what the response calculations consume.

Times are ``numpy.datetime64[ns]`` and mean UTC (numpy has no time zones); aware
``datetime`` objects are converted to UTC on the way in and naive ones are refused.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from datetime import UTC, datetime, timedelta

import numpy as np
import numpy.typing as npt

from liftcast.core import spectra, spectral_params
from liftcast.core.spectra import Partition
from liftcast.core.spectrum2d import DirectionalSpectrum, circular_bin_widths

LOG = logging.getLogger(__name__)

FloatArray = npt.NDArray[np.float64]
TimeArray = npt.NDArray[np.datetime64]
#: Spectrum names of the forecast files (:mod:`liftcast.io.forecast_json`), in the order
#: parametric steps are summed; :func:`liftcast.core.spectra.canonical_spectrum` maps them.
SPECTRUM_TYPES: tuple[str, ...] = ("jonswap", "pierson_moskowitz", "torsethaugen")
TWO_PI = 2.0 * np.pi
_EPOCH = datetime(1970, 1, 1, tzinfo=UTC)


class SeaStateError(ValueError):
    """Inconsistent sea-state data; the message names the field and the problem."""


@dataclass(frozen=True)
class Location:
    """Where a series applies. Geographic coordinates in degrees (WGS 84)."""

    name: str = ""
    latitude_deg: float | None = None
    longitude_deg: float | None = None
    water_depth_m: float | None = None

    def __post_init__(self) -> None:
        lat, lon, depth = self.latitude_deg, self.longitude_deg, self.water_depth_m
        if lat is not None and not (np.isfinite(lat) and -90.0 <= lat <= 90.0):
            raise SeaStateError(f"location.latitude_deg: must be in [-90, 90], got {lat!r}")
        if lon is not None and not (np.isfinite(lon) and -180.0 <= lon <= 360.0):
            raise SeaStateError(f"location.longitude_deg: must be in [-180, 360], got {lon!r}")
        if depth is not None and not (np.isfinite(depth) and depth > 0):
            raise SeaStateError(f"location.water_depth_m: must be > 0, got {depth!r}")


Step = tuple[Partition, ...] | DirectionalSpectrum


def as_utc_datetime64(times: Iterable[object] | npt.ArrayLike) -> TimeArray:
    """Times to ``datetime64[ns]`` UTC.

    ``numpy.datetime64`` values are taken as UTC; ``datetime`` objects must carry a
    time zone (converted to UTC). Naive datetimes are refused: a forecast hour in an
    unknown zone is a silent error of hours.
    """
    arr = np.asarray(times)
    if arr.dtype.kind == "M":
        return arr.astype("datetime64[ns]").reshape(-1)
    out = []
    for i, t in enumerate(np.ravel(arr)):
        if isinstance(t, np.datetime64):
            out.append(t.astype("datetime64[ns]"))
        elif isinstance(t, datetime):
            if t.tzinfo is None or t.utcoffset() is None:
                raise SeaStateError(f"times[{i}]: naive datetime {t!r}; give a UTC time zone")
            utc = t.astimezone(UTC).replace(tzinfo=None)
            out.append(np.datetime64(utc, "ns"))
        else:
            raise SeaStateError(f"times[{i}]: not a datetime, got {t!r}")
    return np.asarray(out, dtype="datetime64[ns]")


def to_datetime_utc(t: np.datetime64) -> datetime:
    """One ``datetime64`` (UTC) to an aware ``datetime`` (microsecond precision)."""
    us = int(np.asarray(t).astype("datetime64[us]").astype(np.int64))
    return _EPOCH + timedelta(microseconds=us)


@dataclass(frozen=True, eq=False)
class SeaStateSeries:
    """A forecast or measurement: one sea state per UTC time step.

    Attributes
    ----------
    times : (nt,) ``datetime64[ns]`` UTC, strictly increasing.
    steps : nt entries, each a tuple of :class:`~liftcast.core.spectra.Partition`
        (parametric; an empty tuple is a flat calm) or a single (un-batched)
        DirectionalSpectrum.
    name, source : free text (source: provider, model or file).
    location : :class:`Location`.
    issued : ``datetime64[ns]`` UTC issue time of a forecast, or ``None``.
    """

    times: TimeArray
    steps: tuple[Step, ...]
    name: str = ""
    source: str = ""
    location: Location = field(default_factory=Location)
    issued: np.datetime64 | None = None

    def __post_init__(self) -> None:
        times = as_utc_datetime64(self.times)
        steps = tuple(tuple(s) if isinstance(s, list | tuple) else s for s in self.steps)
        if times.size != len(steps):
            raise SeaStateError(f"steps: {len(steps)} steps for {times.size} times")
        if times.size and np.any(np.isnat(times)):
            raise SeaStateError("times: contains NaT")
        bad = np.flatnonzero(np.diff(times) <= np.timedelta64(0, "ns"))
        if bad.size:
            i = int(bad[0]) + 1
            raise SeaStateError(
                f"times[{i}]: {times[i]} is not after times[{i - 1}] {times[i - 1]}; "
                "times must be strictly increasing"
            )
        for i, s in enumerate(steps):
            if isinstance(s, DirectionalSpectrum):
                if s.batch_shape != ():
                    raise SeaStateError(
                        f"steps[{i}]: a spectral step must be one spectrum, batch shape "
                        f"{s.batch_shape}; use SeaStateSeries.from_spectra for a batch"
                    )
            elif not all(isinstance(p, Partition) for p in s):
                raise SeaStateError(f"steps[{i}]: must be Partitions or a spectrum")
        issued = None if self.issued is None else as_utc_datetime64([self.issued])[0]
        object.__setattr__(self, "times", times)
        object.__setattr__(self, "steps", steps)
        object.__setattr__(self, "issued", issued)

    # -- construction -------------------------------------------------------------------
    @classmethod
    def from_spectra(
        cls,
        times: Iterable[object] | npt.ArrayLike,
        spectra: DirectionalSpectrum,
        **meta: object,
    ) -> SeaStateSeries:
        """Series of spectral steps from a batch of shape (nt, nω, nθ)."""
        if len(spectra.batch_shape) != 1:
            raise SeaStateError(f"spectra: batch shape must be (nt,), got {spectra.batch_shape}")
        steps = tuple(
            DirectionalSpectrum(spectra.omega, spectra.direction, spectra.density[i])
            for i in range(spectra.batch_shape[0])
        )
        return cls(times=times, steps=steps, **meta)  # type: ignore[arg-type]

    def __len__(self) -> int:
        return len(self.steps)

    def subset(self, index: slice | Sequence[int] | npt.NDArray[np.integer]) -> SeaStateSeries:
        """The series restricted to some steps (slice or increasing indices)."""
        idx = np.arange(len(self))[index]
        return SeaStateSeries(
            times=self.times[idx],
            steps=tuple(self.steps[int(i)] for i in np.atleast_1d(idx)),
            name=self.name,
            source=self.source,
            location=self.location,
            issued=self.issued,
        )

    @property
    def is_parametric(self) -> np.ndarray:
        """(nt,) bool: True where the step is given by partitions."""
        return np.array([not isinstance(s, DirectionalSpectrum) for s in self.steps], bool)

    def times_utc(self) -> list[datetime]:
        """The times as aware ``datetime`` objects in UTC."""
        return [to_datetime_utc(t) for t in self.times]

    # -- integrated parameters ----------------------------------------------------------
    def _spectral_groups(self) -> list[tuple[npt.NDArray[np.intp], DirectionalSpectrum]]:
        """Spectral steps batched by grid: ``(step indices, batch spectrum)`` pairs."""
        groups: list[tuple[list[int], DirectionalSpectrum]] = []
        for i, s in enumerate(self.steps):
            if not isinstance(s, DirectionalSpectrum):
                continue
            for idx, ref in groups:
                if _same_grid(s, ref):
                    idx.append(i)
                    break
            else:
                groups.append(([i], s))
        return [
            (
                np.asarray(idx, dtype=np.intp),
                DirectionalSpectrum(
                    ref.omega,
                    ref.direction,
                    np.stack([self.steps[k].density for k in idx]),  # type: ignore[union-attr]
                ),
            )
            for idx, ref in groups
        ]

    def _parametric_steps(self) -> tuple[npt.NDArray[np.intp], list[tuple[Partition, ...]]]:
        idx = np.flatnonzero(self.is_parametric)
        return idx, [self.steps[i] for i in idx]  # type: ignore[misc]

    def hs(self) -> FloatArray:
        """(nt,) [m] significant wave height ``4 √m0`` (partitions: ``√Σ Hs_i²``)."""
        out = np.empty(len(self))
        idx, parts = self._parametric_steps()
        out[idx] = [np.sqrt(sum(p.hs**2 for p in ps)) for ps in parts]
        for k, batch in self._spectral_groups():
            out[k] = batch.hs()
        return out

    def mean_direction(self) -> FloatArray:
        """(nt,) [rad] energy-weighted circular mean coming-from direction.

        For partitions this is exact without building a spectrum: the first moment of
        partition i is ``m0_i r1_i e^{iθ_i}`` with ``r1`` of its spreading. NaN for a
        flat calm.
        """
        out = np.full(len(self), np.nan)
        idx, parts = self._parametric_steps()
        m = np.array(
            [sum(p.hs**2 * p.r1 * np.exp(1j * p.direction_from) for p in ps) for ps in parts],
            dtype=complex,
        )
        out[idx] = np.where(np.abs(m) > 0, np.mod(np.angle(m), TWO_PI), np.nan)
        for k, batch in self._spectral_groups():
            out[k] = batch.mean_direction()
        return out

    def tp(self, *, omega: npt.ArrayLike | None = None) -> FloatArray:
        """(nt,) [s] peak period of the step's frequency spectrum ``S(ω)``.

        Spectral steps use their own grid; parametric steps with one partition return
        its Tp; with several, the peak of their summed 1-D spectrum on ``omega``
        (default 0.05–4 rad/s, 4000 points). Peaks are refined by a parabola through
        the top three points (:func:`liftcast.core.spectral_params.tp`). NaN for calm.
        """
        out = np.full(len(self), np.nan)
        idx, parts = self._parametric_steps()
        single = [i for i, ps in zip(idx, parts, strict=True) if len(ps) == 1]
        out[single] = [ps[0].tp for ps in parts if len(ps) == 1]
        multi = [(i, ps) for i, ps in zip(idx, parts, strict=True) if len(ps) > 1]
        if multi:
            w = np.linspace(0.05, 4.0, 4000) if omega is None else np.asarray(omega, float)
            dens = _parametric_density(w, np.zeros(1), [ps for _, ps in multi])
            out[[i for i, _ in multi]] = spectral_params.tp(w, dens[..., 0])
        for k, batch in self._spectral_groups():
            out[k] = spectral_params.tp(batch.omega, batch.frequency_spectrum())
        return out

    # -- spectra ------------------------------------------------------------------------
    def to_spectra(self, omega: npt.ArrayLike | None = None,
                   direction: npt.ArrayLike | None = None) -> DirectionalSpectrum:
        """All steps on one grid: DirectionalSpectrum of shape (nt, nω, nθ).

        Parameters
        ----------
        omega : (nω,) [rad/s] strictly increasing; default the first spectral step's.
        direction : (nθ,) [rad] nautical coming-from, in [0, 2π), increasing; default the
            first spectral step's (a series of partitions only needs both).

        Parametric steps are built by :func:`partitions_to_spectrum` (all at once);
        spectral steps are interpolated by :func:`regrid_spectrum` (exact when the grid
        is the same), all steps sharing a grid in one call.
        """
        if omega is None or direction is None:
            first = next((s for s in self.steps if isinstance(s, DirectionalSpectrum)), None)
            if first is None:
                raise ValueError("series has no spectral step: give omega and direction")
            omega = first.omega if omega is None else omega
            direction = first.direction if direction is None else direction
        w = np.asarray(omega, dtype=float)
        th = np.asarray(direction, dtype=float)
        dens = np.zeros((len(self), w.size, th.size))
        idx, parts = self._parametric_steps()
        if idx.size:
            dens[idx] = _parametric_density(w, th, parts)
        for k, batch in self._spectral_groups():
            dens[k] = regrid_spectrum(batch, w, th).density
        return DirectionalSpectrum(w, th, dens)


def _same_grid(step: Step, ref: DirectionalSpectrum) -> bool:
    return (
        isinstance(step, DirectionalSpectrum)
        and step.omega.shape == ref.omega.shape
        and step.direction.shape == ref.direction.shape
        and bool(np.all(step.omega == ref.omega))
        and bool(np.all(step.direction == ref.direction))
    )


def _parametric_density(
    omega: FloatArray, direction: FloatArray, steps: Sequence[Sequence[Partition]]
) -> FloatArray:
    """(n, nω, nθ) [m² s/rad²] densities of n parametric steps, in a few vectorised calls.

    This is the single place where parametric sea states meet the spectrum formulas of
    :mod:`liftcast.core.spectra` (JONSWAP, Pierson-Moskowitz, Torsethaugen, cos-2s or
    cos-n spreading integrated over the direction bins). Partitions are grouped by
    spectrum type and spreading function ("spread" ones are cos-2s,
    :attr:`~liftcast.core.spectra.Partition.spreading_function`) and padded with Hs = 0
    (which contributes nothing) so that each group is one call of
    :func:`liftcast.core.spectra.directional_spectrum_series` over all steps.
    """
    out = np.zeros((len(steps), omega.size, direction.size))
    keyed = [
        [(spectra.canonical_spectrum(p.spectrum), *p.spreading_function, p) for p in s]
        for s in steps
    ]
    for kind in map(spectra.canonical_spectrum, SPECTRUM_TYPES):
        for function in ("cos2s", "cosn"):
            per_step = [
                [(p, param) for k, f, param, p in s if k == kind and f == function]
                for s in keyed
            ]
            width = max((len(ps) for ps in per_step), default=0)
            if width == 0:
                continue
            shape = (len(steps), width)
            hs, tp, d = np.zeros(shape), np.ones(shape), np.zeros(shape)
            s_par, gam = np.ones(shape), np.full(shape, np.nan)
            for i, ps in enumerate(per_step):
                for j, (p, param) in enumerate(ps):
                    hs[i, j], tp[i, j], d[i, j] = p.hs, p.tp, p.direction_from
                    s_par[i, j] = param
                    gam[i, j] = np.nan if p.gamma is None else p.gamma
            spec = spectra.directional_spectrum_series(
                omega,
                direction,
                hs=hs,
                tp=tp,
                direction_from=d,
                spreading=s_par,
                spreading_kind=function,
                spectrum=kind,
                gamma=gam if kind == "jonswap" else None,
            )
            out += spec.density
    return out


def partitions_to_spectrum(
    omega: npt.ArrayLike, direction: npt.ArrayLike, partitions: Sequence[Partition]
) -> DirectionalSpectrum:
    """Sum of the partitions' directional spectra on the grid (one sea state).

    A "spread" partition is the cos-2s distribution of the same circular spread; with
    a single direction the result is the long-crested frequency spectrum (the spreading
    is then irrelevant). See :func:`_parametric_density`.
    """
    w = np.asarray(omega, dtype=float)
    th = np.asarray(direction, dtype=float)
    return DirectionalSpectrum(w, th, _parametric_density(w, th, [tuple(partitions)])[0])


# -- regridding -------------------------------------------------------------------------
def _linear_weights(x_src: FloatArray, x_tgt: FloatArray) -> FloatArray:
    """(n_tgt, n_src) linear-interpolation matrix, zero outside the source range."""
    n = x_src.size
    k = np.clip(np.searchsorted(x_src, x_tgt, side="right") - 1, 0, n - 2)
    t = (x_tgt - x_src[k]) / (x_src[k + 1] - x_src[k])
    inside = (x_tgt >= x_src[0]) & (x_tgt <= x_src[-1])
    m = np.zeros((x_tgt.size, n))
    rows = np.arange(x_tgt.size)
    m[rows, k] = np.where(inside, 1.0 - t, 0.0)
    m[rows, k + 1] += np.where(inside, t, 0.0)
    return m


def _circular_weights(th_src: FloatArray, th_tgt: FloatArray) -> FloatArray:
    """(n_tgt, n_src) periodic linear-interpolation matrix on [0, 2π)."""
    n = th_src.size
    ext = np.concatenate([[th_src[-1] - TWO_PI], th_src, [th_src[0] + TWO_PI]])
    idx = np.concatenate([[n - 1], np.arange(n), [0]])
    m_ext = _linear_weights(ext, th_tgt)
    m = np.zeros((th_tgt.size, n))
    np.add.at(m.T, idx, m_ext.T)
    return m


def regrid_spectrum(
    spectrum: DirectionalSpectrum, omega: npt.ArrayLike, direction: npt.ArrayLike
) -> DirectionalSpectrum:
    """Interpolate a (batched) spectrum onto a new (ω, θ) grid.

    Density is interpolated linearly in ω (zero outside the source range) and
    periodically in θ. A long-crested source (one direction) is put into the target
    bin that holds its direction; a one-direction target receives the integral over
    direction. Energy is conserved to the accuracy of the interpolation (exactly when
    the grid is unchanged).
    """
    w = np.asarray(omega, dtype=float)
    th = np.asarray(direction, dtype=float)
    if (
        w.shape == spectrum.omega.shape
        and th.shape == spectrum.direction.shape
        and np.array_equal(w, spectrum.omega)
        and np.array_equal(th, spectrum.direction)
    ):
        return spectrum
    dens = spectrum.density
    m_w = _linear_weights(spectrum.omega, w)
    if th.size == 1:
        d_th = (dens @ spectrum.direction_weights)[..., None]
    elif spectrum.direction.size == 1:
        widths = circular_bin_widths(th)
        # Nearest target direction on the circle.
        gap = np.abs(np.angle(np.exp(1j * (th - spectrum.direction[0]))))
        j = int(np.argmin(gap))
        d_th = np.zeros((*dens.shape[:-1], th.size))
        d_th[..., j] = dens[..., 0] / widths[j]
    else:
        d_th = dens @ _circular_weights(spectrum.direction, th).T
    out = np.einsum("ij,...jk->...ik", m_w, d_th)
    return DirectionalSpectrum(w, th, np.maximum(out, 0.0))

"""Frequency bands of the gap summary: the wave band, equal-energy sub-bands, a high band.

All edges in rad/s.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from liftcast.core.comparison.inputs import ComparisonError, _wave_input
from liftcast.core.records import LiftRecord

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Band:
    """A named frequency band [rad/s], ``low < ω ≤ high`` (the first band includes low)."""

    name: str
    low: float
    high: float


def wave_band(record: LiftRecord, *, quantiles: tuple[float, float] = (0.005, 0.995)
              ) -> tuple[float, float]:
    """[rad/s] band holding the central ``quantiles`` of the record's wave energy."""
    spec, _ = _wave_input(record)
    s1 = spec.frequency_spectrum()
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (s1[1:] + s1[:-1]) * np.diff(spec.omega))])
    if not cum[-1] > 0:
        raise ComparisonError("wave_spectrum: the spectrum holds no energy")
    cum /= cum[-1]
    lo = float(np.interp(quantiles[0], cum, spec.omega))
    hi = float(np.interp(quantiles[1], cum, spec.omega))
    return max(lo, 1e-3), hi


def default_bands(record: LiftRecord, band_rad_s: tuple[float, float], *, n_wave: int = 4,
                  resolution: float | None = None, min_bins: int = 4) -> tuple[Band, ...]:
    """Sub-bands of the analysis band: ``n_wave`` bands of equal wave energy across the
    wave band (``wave-1`` … from low to high) and, above it, a ``high`` band (structural
    modes: block/load bounce, boom, load-cell dynamics). Bands narrower than
    ``min_bins`` bins are merged into their neighbour."""
    lo, hi = band_rad_s
    spec, _ = _wave_input(record)
    _, w_hi = wave_band(record)
    top = min(max(w_hi, lo), hi)
    s1 = spec.frequency_spectrum()
    grid = np.linspace(lo, top, 400)
    dens = np.interp(grid, spec.omega, s1, left=0.0, right=0.0)
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (dens[1:] + dens[:-1]) * np.diff(grid))])
    edges = [lo]
    if cum[-1] > 0:
        for q in np.arange(1, n_wave) / n_wave:
            edges.append(float(np.interp(q * cum[-1], cum, grid)))
    edges.append(top)
    edges_arr = np.unique(np.asarray(edges))
    if resolution:  # merge bands with too few bins
        keep = [edges_arr[0]]
        for e in edges_arr[1:]:
            if e - keep[-1] >= min_bins * resolution or e == edges_arr[-1]:
                keep.append(e)
        if len(keep) > 2 and keep[-1] - keep[-2] < min_bins * resolution:
            keep.pop(-2)
        edges_arr = np.asarray(keep)
    bands = [Band(f"wave-{i + 1}", float(a), float(b))
             for i, (a, b) in enumerate(itertools.pairwise(edges_arr))]
    if hi > top * 1.02 and (resolution is None or hi - top >= min_bins * resolution):
        bands.append(Band("high", float(top), float(hi)))
    return tuple(bands)


def _band_masks(omega: FloatArray, bands: Sequence[Band]) -> list[npt.NDArray[np.bool_]]:
    out = []
    for i, b in enumerate(bands):
        m = (omega > b.low) & (omega <= b.high + 1e-12)
        if i == 0:
            m |= np.isclose(omega, b.low)
        out.append(m)
    return out


def _band_arg(bands: Sequence[Band | tuple[str, float, float]] | None) -> list[Band] | None:
    if bands is None:
        return None
    out = []
    for b in bands:
        if isinstance(b, Band):
            out.append(b)
            continue
        try:
            name, lo, hi = b
            out.append(Band(str(name), float(lo), float(hi)))
        except (TypeError, ValueError):
            raise ComparisonError(f"bands: each band is (name, low, high) rad/s, got {b!r}"
                                  ) from None
    return out

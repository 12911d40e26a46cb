"""Measured lift records in memory: channels with their time bases, and import findings.

A record holds what sensors saw during one lift stage (motion sensors, load pins, a wave
buoy), already converted to SI by the reader (:mod:`liftcast.io.lift_record`):

- ``acceleration`` [m/s²], ``velocity`` [m/s] and ``displacement`` [m] along an axis at a
  point on a body (e.g. an MRU's heave, heave velocity and heave acceleration);
- ``angular_rate`` [rad/s] and ``angle`` [rad] about an axis of a body;
- ``tension`` [N] of one or several named connectors (a hook load is the sum of the
  main-hoist connectors), with or without the static part.

Axes are unit vectors in the body's local axes (``frame='local'``) or in global axes
(``frame='global'``); points are in the body's local coordinates relative to its CoG or
global, as declared. Each channel keeps its own time base (sensors log at different rates).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from datetime import datetime

import numpy as np
import numpy.typing as npt

from liftcast.core.spectrum2d import DirectionalSpectrum

FloatArray = npt.NDArray[np.float64]

CHANNEL_KINDS: dict[str, str] = {
    "acceleration": "m/s^2",
    "velocity": "m/s",
    "displacement": "m",
    "angular_rate": "rad/s",
    "angle": "rad",
    "tension": "N",
}


@dataclass(frozen=True)
class Finding:
    """One import finding: ``severity`` 'error' refuses the record, 'warning' reports."""

    severity: str
    channel: str
    field: str
    message: str


@dataclass(frozen=True, eq=False)
class Channel:
    """One measured signal in SI units on its own time base."""

    name: str
    kind: str
    time: FloatArray  # [s] since the record's start, increasing
    values: FloatArray  # SI unit of ``kind``
    body: str | None = None
    point: FloatArray | None = None  # [m]
    point_frame: str = "local"
    axis: FloatArray | None = None  # unit vector
    axis_frame: str = "global"
    connectors: tuple[str, ...] = ()
    includes_static: bool = False
    noise_std: float | None = None  # SI unit of ``kind``
    orientation: FloatArray | None = None  # [rad] sensor mounting roll, pitch, yaw

    @property
    def unit(self) -> str:
        return CHANNEL_KINDS[self.kind]

    @property
    def sample_rate(self) -> float:
        """[Hz] median sample rate."""
        return float(1.0 / np.median(np.diff(self.time)))


@dataclass(frozen=True, eq=False)
class LiftRecord:
    """A lift stage as measured."""

    name: str
    stage: str
    start_time: datetime
    channels: tuple[Channel, ...]
    wave_spectrum: DirectionalSpectrum | None = None
    vessel_heading_deg: float | None = None
    stage_model: Mapping[str, object] = field(default_factory=dict)
    findings: tuple[Finding, ...] = ()
    metadata: Mapping[str, object] = field(default_factory=dict)

    def channel(self, name: str) -> Channel:
        for c in self.channels:
            if c.name == name:
                return c
        raise KeyError(f"record {self.name!r} has no channel {name!r} "
                       f"(has {[c.name for c in self.channels]})")

    @property
    def duration(self) -> float:
        """[s] longest channel span."""
        return max(float(c.time[-1] - c.time[0]) for c in self.channels)


def check_time_base(name: str, time: FloatArray, *, nominal_rate_hz: float | None = None,
                    jitter_tolerance: float = 0.05, gap_factor: float = 3.0) -> list[Finding]:
    """Findings on a channel's time base: monotonic, gaps, sample-rate jitter."""
    out: list[Finding] = []
    if time.size < 2:
        return [Finding("error", name, "time_s", "fewer than 2 samples")]
    if not np.all(np.isfinite(time)):
        return [Finding("error", name, "time_s", "non-finite time stamps")]
    dt = np.diff(time)
    if np.any(dt <= 0):
        i = int(np.argmax(dt <= 0))
        return [Finding("error", name, "time_s",
                        f"time is not strictly increasing at sample {i + 1} (t={time[i + 1]} s)")]
    med = float(np.median(dt))
    if nominal_rate_hz:
        rel = abs(1.0 / med - nominal_rate_hz) / nominal_rate_hz
        if rel > jitter_tolerance:
            out.append(Finding("warning", name, "sample_rate_hz",
                               f"median rate {1 / med:.4g} Hz differs from declared "
                               f"{nominal_rate_hz:.4g} Hz"))
    gaps = np.nonzero(dt > gap_factor * med)[0]
    if gaps.size:
        out.append(Finding("warning", name, "time_s",
                           f"{gaps.size} gap(s) longer than {gap_factor:g} samples, first at "
                           f"t={time[gaps[0]]:.3f} s ({dt[gaps[0]]:.3f} s)"))
    regular = dt[dt <= gap_factor * med]  # gaps are reported above, not as jitter
    jitter = float(np.std(regular) / med)
    if jitter > jitter_tolerance:
        out.append(Finding("warning", name, "time_s",
                           f"sample-interval jitter {100 * jitter:.1f} % of the median interval"))
    return out


def check_values(name: str, values: FloatArray) -> list[Finding]:
    """Findings on a channel's values: NaNs, flat lines."""
    out: list[Finding] = []
    bad = ~np.isfinite(values)
    if bad.all():
        return [Finding("error", name, "values", "no finite values")]
    if bad.any():
        out.append(Finding("warning", name, "values",
                           f"{int(bad.sum())} missing/non-finite samples "
                           f"({100 * bad.mean():.2f} %), first at sample {int(np.argmax(bad))}"))
    finite = values[~bad]
    if finite.size > 1 and np.ptp(finite) == 0:
        out.append(Finding("warning", name, "values", "constant signal (sensor stuck?)"))
    return out

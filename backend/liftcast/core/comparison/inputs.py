"""The comparison's error and the checks of its inputs shared by every stage.

Everything here raises :class:`ComparisonError` with the offending field first.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from liftcast.core.records import Channel, LiftRecord


class ComparisonError(ValueError):
    """Bad input to a comparison (the message names the field and the problem)."""


def _select_channels(record: LiftRecord, channels: Sequence[str] | None) -> tuple[Channel, ...]:
    if channels is None:
        return tuple(record.channels)
    by_name = {c.name: c for c in record.channels}
    missing = [n for n in channels if n not in by_name]
    if missing:
        raise ComparisonError(f"channels: unknown channel(s) {missing}; the record has "
                              f"{list(by_name)}")
    if len(set(channels)) != len(channels):
        raise ComparisonError("channels: names must be unique")
    return tuple(by_name[n] for n in channels)


def _check_band(band_rad_s: object) -> tuple[float, float]:
    try:
        lo, hi = (float(x) for x in band_rad_s)  # type: ignore[attr-defined]
    except (TypeError, ValueError):
        raise ComparisonError(f"band_rad_s: must be (low, high) in rad/s, got {band_rad_s!r}"
                              ) from None
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise ComparisonError(f"band_rad_s: need 0 < low < high, finite, got ({lo}, {hi})")
    return lo, hi


def _wave_input(record: LiftRecord) -> tuple[Any, float]:
    spec = record.wave_spectrum
    if spec is None:
        raise ComparisonError("wave_spectrum: the record has no measured wave spectrum")
    if spec.batch_shape:
        raise ComparisonError("wave_spectrum: expected one sea state, got a batch "
                              f"{spec.batch_shape}")
    if record.vessel_heading_deg is None:
        raise ComparisonError("vessel_heading_deg: the record needs the vessel heading to turn "
                              "the wave directions into the vessel frame")
    return spec, float(record.vessel_heading_deg)

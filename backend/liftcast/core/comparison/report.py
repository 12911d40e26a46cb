"""The comparison report: per-channel and per-pair findings and their JSON form.

``docs/formats.md`` ("Comparison report") is the reference of every field.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from liftcast.core.comparison.bands import Band
from liftcast.core.comparison.gaps import Metric, Tolerances, chi2_multipliers
from liftcast.core.comparison.hookload import HookLoadCheck
from liftcast.core.comparison.jsonable import _clean, _num
from liftcast.core.comparison.measured import MeasuredSpectra
from liftcast.core.comparison.modelled import ModelSpectra

FloatArray = npt.NDArray[np.float64]
ComplexArray = npt.NDArray[np.complex128]


@dataclass(frozen=True)
class BandGap:
    """Gap metrics of one channel in one band."""

    band: Band
    n_bins: int
    sigma_meas: float
    sigma_model: float
    log_spectral_distance: Metric
    log_sigma_ratio: Metric
    centroid_shift_rad_s: Metric

    @property
    def significant(self) -> bool:
        return (self.log_spectral_distance.significant or self.log_sigma_ratio.significant
                or self.centroid_shift_rad_s.significant)

    def to_dict(self) -> dict[str, Any]:
        return {"band": self.band.name, "low_rad_s": self.band.low, "high_rad_s": self.band.high,
                "n_bins": self.n_bins, "sigma_meas": _num(self.sigma_meas),
                "sigma_model": _num(self.sigma_model),
                "sigma_ratio": _num(self.sigma_model / self.sigma_meas)
                if self.sigma_meas > 0 else None,
                "log_spectral_distance": self.log_spectral_distance.to_dict(),
                "log_sigma_ratio": self.log_sigma_ratio.to_dict(),
                "centroid_shift_rad_s": self.centroid_shift_rad_s.to_dict(),
                "significant": self.significant}


@dataclass(frozen=True)
class ChannelComparison:
    """One channel: σ in the analysis band, its scalar gap and the per-band metrics.

    ``gap`` is the energy-weighted mean ``|ln(S_model/S_meas)|`` over the whole band;
    ``gap_expected`` its value for an exact model (the estimate's noise floor).
    """

    name: str
    kind: str
    unit: str
    sigma_meas: float
    sigma_model: float
    gap: float
    gap_expected: float
    peak_omega_meas: float
    peak_omega_model: float
    bands: tuple[BandGap, ...]

    @property
    def significant(self) -> bool:
        return any(b.significant for b in self.bands)

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "kind": self.kind, "unit": self.unit,
                "sigma_meas": _num(self.sigma_meas), "sigma_model": _num(self.sigma_model),
                "sigma_ratio": _num(self.sigma_model / self.sigma_meas)
                if self.sigma_meas > 0 else None,
                "gap": _num(self.gap), "gap_expected": _num(self.gap_expected),
                "peak_omega_meas_rad_s": _num(self.peak_omega_meas),
                "peak_omega_model_rad_s": _num(self.peak_omega_model),
                "significant": self.significant, "bands": [b.to_dict() for b in self.bands]}


@dataclass(frozen=True)
class PairBand:
    """Transfer-function errors of one pair in one band (``omega`` [rad/s]: the weighted
    mean frequency of the bins assessed; a pure delay τ gives ``−omega · τ``)."""

    band: Band
    phase_error_rad: Metric
    log_gain_ratio: Metric
    coherence: float
    omega: float = float("nan")

    def to_dict(self) -> dict[str, Any]:
        return {"band": self.band.name, "phase_error_rad": self.phase_error_rad.to_dict(),
                "log_gain_ratio": self.log_gain_ratio.to_dict(),
                "mean_coherence": _num(self.coherence), "omega_rad_s": _num(self.omega)}


@dataclass(frozen=True, eq=False)
class PairComparison:
    """Transfer function from ``input`` to ``output``: measured H1 vs modelled.

    Arrays on the measured grid: ``h_meas``/``h_model`` complex [output/input unit],
    ``coherence``, ``gain_std`` and ``phase_std`` (Bendat & Piersol), ``radius`` of the
    joint confidence circle at the report's confidence.
    """

    input: str
    output: str
    h_meas: ComplexArray
    h_model: ComplexArray
    coherence: FloatArray
    coherence_model: FloatArray
    gain_std: FloatArray
    phase_std: FloatArray
    radius: FloatArray
    bands: tuple[PairBand, ...]

    @property
    def significant(self) -> bool:
        return any(b.phase_error_rad.significant for b in self.bands)


@dataclass(frozen=True, eq=False)
class ComparisonReport:
    """Measured vs modelled record: see :func:`~liftcast.core.comparison.compare` and
    ``docs/formats.md``."""

    record: str
    stage: str
    model: str
    measured: MeasuredSpectra
    modelled: ModelSpectra
    bands: tuple[Band, ...]
    channels: tuple[ChannelComparison, ...]
    pairs: tuple[PairComparison, ...]
    hook_loads: tuple[HookLoadCheck, ...]
    confidence: float
    n_tests: int
    z_critical: float
    tolerances: Tolerances
    notes: tuple[str, ...] = ()
    kinds: Mapping[str, str] = field(default_factory=dict)

    @property
    def gap(self) -> float:
        """Overall gap: the mean of the channels' gaps."""
        return float(np.mean([c.gap for c in self.channels]))

    @property
    def significant(self) -> bool:
        return any(c.significant for c in self.channels) or any(p.significant
                                                                for p in self.pairs)

    def channel(self, name: str) -> ChannelComparison:
        for c in self.channels:
            if c.name == name:
                return c
        raise KeyError(f"no channel {name!r}")

    def pair(self, input: str, output: str) -> PairComparison:
        for p in self.pairs:
            if (p.input, p.output) == (input, output):
                return p
        raise KeyError(f"no pair {input!r} → {output!r}")

    def significant_gaps(self) -> list[tuple[str, str, str]]:
        """``(channel or 'input→output', band, metric)`` of every significant gap."""
        out = []
        for c in self.channels:
            for b in c.bands:
                for mname in ("log_spectral_distance", "log_sigma_ratio",
                              "centroid_shift_rad_s"):
                    if getattr(b, mname).significant:
                        out.append((c.name, b.band.name, mname))
        for p in self.pairs:
            for pb in p.bands:
                if pb.phase_error_rad.significant:
                    out.append((f"{p.input}→{p.output}", pb.band.name, "phase_error_rad"))
        return out

    def to_dict(self, *, arrays: bool = True) -> dict[str, Any]:
        """JSON-able report (``docs/formats.md``, "Comparison report")."""
        ms, mo = self.measured, self.modelled
        lo_f, hi_f = chi2_multipliers(ms.dof, self.confidence)
        out: dict[str, Any] = {
            "format": "liftcast-comparison", "version": 1,
            "record": self.record, "stage": self.stage, "model": self.model,
            "gap": _num(self.gap), "significant": self.significant,
            "settings": {
                "band_rad_s": list(ms.band_rad_s),
                "bands": [{"name": b.name, "low_rad_s": b.low, "high_rad_s": b.high}
                          for b in self.bands],
                "rate_hz": ms.kernel.rate_hz, "nperseg": ms.kernel.nperseg,
                "noverlap": ms.kernel.noverlap, "window": ms.kernel.window,
                "resolution_rad_s": ms.resolution, "n_segments": ms.n_segments,
                "dof": ms.dof, "used_duration_s": ms.used_duration_s,
                "time_span_s": list(ms.time_span_s), "confidence": self.confidence,
                "n_tests": self.n_tests, "z_critical": self.z_critical,
                "model_smoothed": mo.smoothed,
                "tolerances": {k: getattr(self.tolerances, k) for k in
                               ("log_spectrum", "log_sigma", "phase_rad", "timing_s",
                                "centroid_bins")},
            },
            "channels": [c.to_dict() for c in self.channels],
            "sigma_table": [
                {"channel": c.name, "unit": c.unit, "sigma_meas": _num(c.sigma_meas),
                 "sigma_model": _num(c.sigma_model),
                 "sigma_calc": next((_num(h.sigma_calc) for h in self.hook_loads
                                     if h.channel == c.name and h.sigma_calc is not None),
                                    None)}
                for c in self.channels],
            "pairs": [{"input": p.input, "output": p.output, "significant": p.significant,
                       "bands": [b.to_dict() for b in p.bands]} for p in self.pairs],
            "hook_loads": [h.to_dict() for h in self.hook_loads],
            "significant_gaps": [{"what": a, "band": b, "metric": m}
                                 for a, b, m in self.significant_gaps()],
            "notes": list(self.notes) + list(ms.notes),
        }
        if arrays:
            auto_m, auto_o = ms.auto, mo.auto
            out["spectra"] = {
                "omega_rad_s": ms.omega.tolist(),
                "confidence": self.confidence,
                "channels": {n: {"unit": f"({ms.units[i]})^2 s/rad",
                                 "measured": auto_m[:, i].tolist(),
                                 "lower": (lo_f * auto_m[:, i]).tolist(),
                                 "upper": (hi_f * auto_m[:, i]).tolist(),
                                 "model": auto_o[:, i].tolist(),
                                 "noise": float(mo.noise[i])}
                             for i, n in enumerate(ms.names)},
            }
            out["transfer_functions"] = {
                "omega_rad_s": ms.omega.tolist(),
                "pairs": [{
                    "input": p.input, "output": p.output,
                    "gain_meas": np.abs(p.h_meas).tolist(),
                    "gain_lower": np.maximum(np.abs(p.h_meas) - p.radius, 0).tolist(),
                    "gain_upper": (np.abs(p.h_meas) + p.radius).tolist(),
                    "phase_meas_rad": np.angle(p.h_meas).tolist(),
                    "phase_halfwidth_rad": np.where(
                        p.radius < np.abs(p.h_meas),
                        np.arcsin(np.clip(p.radius / np.maximum(np.abs(p.h_meas), 1e-300),
                                          0, 1)), np.pi).tolist(),
                    "coherence": p.coherence.tolist(),
                    "coherence_model": p.coherence_model.tolist(),
                    "gain_model": np.abs(p.h_model).tolist(),
                    "phase_model_rad": np.angle(p.h_model).tolist(),
                } for p in self.pairs],
            }
        return _clean(out)

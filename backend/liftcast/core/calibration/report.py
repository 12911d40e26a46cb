"""Calibration report: what was found, with the evidence (``docs/formats.md``,
"Calibration report").

Plain dataclasses with ``to_dict()`` giving JSON-able dictionaries (floats; NaN and
infinities become ``None``). Units are in the keys.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

DECISIONS = ("named", "none", "undecidable")


def jsonable(x: Any) -> Any:
    """Recursively convert numpy scalars/arrays to Python, non-finite floats to None."""
    if isinstance(x, Mapping):
        return {str(k): jsonable(v) for k, v in x.items()}
    if isinstance(x, np.ndarray):
        return jsonable(x.tolist())
    if isinstance(x, list | tuple):
        return [jsonable(v) for v in x]
    if isinstance(x, bool | np.bool_):
        return bool(x)
    if isinstance(x, int | np.integer):
        return int(x)
    if isinstance(x, float | np.floating):
        v = float(x)
        return v if math.isfinite(v) else None
    if isinstance(x, complex | np.complexfloating):
        return {"re": jsonable(float(x.real)), "im": jsonable(float(x.imag))}
    return x


@dataclass(frozen=True)
class LocatedGap:
    """A band where model and measurement disagree beyond the measurement's uncertainty.

    Attributes
    ----------
    channels : one channel (an auto-spectrum) or two (a cross-spectrum).
    kind : ``"gain"`` (auto-spectral level) or ``"phase"`` (cross-spectral phase).
    band_rad_s : [rad/s] contiguous bins flagged.
    value : median log ratio ``ln(Ĝ_ii/G_ii)`` (gain) or phase difference [rad] of
        ``Ĝ_ij`` against ``G_ij`` (phase).
    z : largest |z| in the band.
    n_bins : flagged bins.
    """

    channels: tuple[str, ...]
    kind: str
    band_rad_s: tuple[float, float]
    value: float
    z: float
    n_bins: int

    def to_dict(self) -> dict[str, Any]:
        out = {"channels": list(self.channels), "kind": self.kind,
               "band_rad_s": list(self.band_rad_s), "z": self.z, "n_bins": self.n_bins}
        if self.kind == "gain":
            out["log_ratio"] = self.value
            out["ratio_measured_to_model"] = math.exp(self.value)
        else:
            out["phase_rad"] = self.value
        return jsonable(out)


@dataclass(frozen=True)
class CandidateReport:
    """One candidate effect (its best variant) after fitting.

    Attributes
    ----------
    effect : library name (or ``a+b`` for a pair).
    variant : which targets were best (connector group, sensor, ``body.dof``, …).
    parameters : fitted values and derived quantities (units in the keys).
    score : profiled −2 log-likelihood relative to the saturated model (deviance plus
        the sea-state prior penalty); lower is better.
    bic : ``score + p ln(n_eff)``.
    delta_bic : ``bic − min(bic)`` over all candidates (0 for the best).
    improvement_bic : ``bic(none) − bic``: positive when it beats the nominal model.
    confidence : BIC weight ``exp(−Δ/2)/Σ exp(−Δ/2)`` over all candidates.
    gap_after : overall gap with this candidate applied.
    n_parameters : fitted parameters.
    rejected_because : why it is not the answer (absent for the winner / competitors).
    variants : every variant tried, ``{variant: bic}``.
    signature : what the effect changes (channels, bands, gain or phase).
    """

    effect: str
    variant: str
    parameters: Mapping[str, Any]
    score: float
    bic: float
    delta_bic: float
    improvement_bic: float
    confidence: float
    gap_after: float | None
    n_parameters: int
    rejected_because: str | None = None
    variants: Mapping[str, float] = field(default_factory=dict)
    signature: str = ""

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "effect": self.effect, "variant": self.variant,
            "parameters": dict(self.parameters), "score": self.score, "bic": self.bic,
            "delta_bic": self.delta_bic, "improvement_bic": self.improvement_bic,
            "confidence": self.confidence, "gap_after": self.gap_after,
            "n_parameters": self.n_parameters, "variants": dict(self.variants),
            "signature": self.signature,
        }
        if self.rejected_because is not None:
            out["rejected_because"] = self.rejected_because
        return jsonable(out)


@dataclass(frozen=True)
class CalibrationReport:
    """The answer of a discrepancy diagnosis.

    Attributes
    ----------
    named_effect : the effect found (``decision == "named"``), ``"none"``, or
        ``"undecidable"``.
    decision : ``"named"``, ``"none"`` or ``"undecidable"``.
    reason : one sentence saying why.
    candidates : every effect tried, best first.
    competing : effects that explain the data equally well (undecidable) — or the
        winner alone.
    fitted_parameters : the named effect's parameters (empty otherwise).
    gap_before, gap_after : overall gap of the nominal and the calibrated model (the
        comparison report's metric: mean over channels of the energy-weighted mean
        ``|ln(S_model/S_meas)|``).
    phase_gap_before, phase_gap_after : [rad] mean over channels of the coherence-
        weighted cross-spectral phase error (what auto-spectra cannot show).
    per_channel : ``{channel: {"gap_before", "gap_after", "gap_expected",
        "phase_gap_before_rad", "phase_gap_after_rad", "sigma_*", "unit"}}``.
    located_gaps : bands where the nominal model disagrees with the measurement.
    model_version : set by the service (stored calibrated model version).
    measurement_chain : corrections of the calibrated measurement chain
        (``{channel: {"gain", "time_constants_s", "time_offset_s",
        "highpass_corner_rad_s"}}``).
    spectra : before/after spectra per channel for plotting.
    analysis : band, bins, degrees of freedom, thresholds, timings.
    """

    named_effect: str
    decision: str
    reason: str
    candidates: Sequence[CandidateReport]
    competing: Sequence[str]
    fitted_parameters: Mapping[str, Any]
    gap_before: float | None
    gap_after: float | None
    per_channel: Mapping[str, Mapping[str, Any]]
    located_gaps: Sequence[LocatedGap]
    phase_gap_before: float | None = None
    phase_gap_after: float | None = None
    measurement_chain: Mapping[str, Any] = field(default_factory=dict)
    spectra: Mapping[str, Any] = field(default_factory=dict)
    analysis: Mapping[str, Any] = field(default_factory=dict)
    model_version: Mapping[str, Any] | None = None

    def __post_init__(self) -> None:
        if self.decision not in DECISIONS:
            raise ValueError(f"decision: must be one of {DECISIONS}, got {self.decision!r}")

    def candidate(self, effect: str) -> CandidateReport:
        for c in self.candidates:
            if c.effect == effect:
                return c
        raise KeyError(f"no candidate {effect!r} (have {[c.effect for c in self.candidates]})")

    def to_dict(self) -> dict[str, Any]:
        return jsonable({
            "named_effect": self.named_effect,
            "decision": self.decision,
            "reason": self.reason,
            "candidates": [c.to_dict() for c in self.candidates],
            "competing": list(self.competing),
            "fitted_parameters": dict(self.fitted_parameters),
            "gap_before": self.gap_before,
            "gap_after": self.gap_after,
            "phase_gap_before_rad": self.phase_gap_before,
            "phase_gap_after_rad": self.phase_gap_after,
            "per_channel": {k: dict(v) for k, v in self.per_channel.items()},
            "located_gaps": [g.to_dict() for g in self.located_gaps],
            "measurement_chain": dict(self.measurement_chain),
            "model_version": self.model_version,
            "spectra": dict(self.spectra),
            "analysis": dict(self.analysis),
        })


__all__ = ["DECISIONS", "CalibrationReport", "CandidateReport", "LocatedGap", "jsonable"]

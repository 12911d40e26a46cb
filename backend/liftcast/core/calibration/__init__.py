"""Discrepancy diagnosis and calibration of stage models against measured lift records.

What the thesis did by hand over a year (T. Hartmans, TU Delft 2016, chapters 5–8:
measured hook-load fluctuations 9–70× smaller than calculated; wire damping, wire
stiffness, sensor problems and load-pin location could not be told apart), done
systematically and honestly:

- :mod:`.effects` — the candidate-effect library (``connector_damping``,
  ``connector_stiffness``, ``body_viscous_damping``, ``body_restoring``,
  ``sensor_time_offset``, ``sensor_highpass``,
  ``load_cell_transfer``, ``lift_object_restraint``, ``none``), each a parametrised change
  to the model or to the measurement chain with plausible bounds and a signature;
- :mod:`.likelihood` — the fit criterion: the Whittle (complex-Wishart) deviance of all
  measured spectra *and* cross-spectra, with sensor noise, model error and the sea-state
  level as profiled nuisances;
- :mod:`.fit` — locating the gaps, fitting every candidate, BIC model selection with
  ``none`` and ``undecidable`` answers, and the calibrated model;
- :mod:`.report` — the report (``docs/formats.md``, "Calibration report").

Pure numpy/scipy (core).
"""

from liftcast.core.calibration.effects import (
    EFFECT_NAMES,
    Candidate,
    ChannelCorrection,
    EffectError,
    ForwardState,
    ParameterSpec,
    Resonance,
    apply_chain,
    candidate_effects,
    chain_factors,
    chain_from_dict,
    chain_to_dict,
    estimate_resonance,
)
from liftcast.core.calibration.fit import (
    CalibrationError,
    CalibrationResult,
    CalibrationSettings,
    FitResult,
    SpectralFit,
    apply_calibration,
    calibrate,
    channel_gaps,
    default_band,
    locate_gaps,
)
from liftcast.core.calibration.likelihood import (
    NuisanceFit,
    deviance,
    expected_deviance,
    profile_nuisance,
)
from liftcast.core.calibration.report import CalibrationReport, CandidateReport, LocatedGap

__all__ = [
    "EFFECT_NAMES",
    "CalibrationError",
    "CalibrationReport",
    "CalibrationResult",
    "CalibrationSettings",
    "Candidate",
    "CandidateReport",
    "ChannelCorrection",
    "EffectError",
    "FitResult",
    "ForwardState",
    "LocatedGap",
    "NuisanceFit",
    "ParameterSpec",
    "Resonance",
    "SpectralFit",
    "apply_calibration",
    "apply_chain",
    "calibrate",
    "candidate_effects",
    "chain_factors",
    "chain_from_dict",
    "chain_to_dict",
    "channel_gaps",
    "default_band",
    "deviance",
    "estimate_resonance",
    "expected_deviance",
    "locate_gaps",
    "profile_nuisance",
]

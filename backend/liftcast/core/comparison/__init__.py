"""Measured versus modelled lift records: cross-spectra, transfer functions, gap summary.

Pure numpy/scipy. Modules, in the order a comparison uses them:

- :mod:`.inputs` — :class:`ComparisonError` and the checks of channels, band and wave input;
- :mod:`.kernel` — :class:`WelchKernel`, the segmenting and its window's statistics;
- :mod:`.measured` — :func:`measured_cross_spectra`: all channels of a record on one
  uniform time base (band-limited resampling), detrended, and one Welch cross-spectral
  matrix ``G_meas(ω)`` (nω, nc, nc), restricted to a declared band;
- :mod:`.modelled` — :func:`model_cross_spectra`: ``G_model(ω) = Σ_θ H_i(ω, β(θ))
  conj(H_j(ω, β(θ))) S(ω, θ) Δθ`` from the record's 2-D wave spectrum and vessel heading,
  plus the declared white sensor noise on the diagonal, on the measured frequency grid
  (optionally convolved with the Welch spectral window, so it is the *expected* Welch
  estimate); the channels' ``H`` come from :mod:`liftcast.core.channel_model`;
- :mod:`.bands` — the wave band and the sub-bands of the gap summary;
- :mod:`.gaps` — gap metrics with their null distributions, tolerances, H1 uncertainty;
- :mod:`.hookload` — σ of hook loads calculated from measured relative motion with the
  quasi-static block equilibrium of thesis eqs. 5.2–5.4;
- :mod:`.report` — :class:`ComparisonReport` and its JSON;
- :mod:`.run` — :func:`compare`: σ per channel (measured, modelled and, for hook loads,
  calculated), transfer functions between channel pairs (measured H1 with its Bendat &
  Piersol uncertainty vs modelled ``G_ij / G_jj``) and the gap summary per channel and
  frequency band (``docs/formats.md``, "Comparison report", defines every metric).

Conventions. Spectra are one-sided, per rad/s, on ω [rad/s] (``docs/conventions.md``).
The matrix element ``G[k, i, j] = E[X_i conj(X_j)]`` (scaled), i.e. ``G_ij`` is
``scipy.signal.csd(x_j, x_i)``: the transfer function from channel ``j`` (input) to
channel ``i`` (output) is ``G_ij / G_jj``, the H1 estimator, with a positive phase
when the output leads. The model uses the same order: ``H_i conj(H_j)``.
"""

from liftcast.core.comparison.bands import Band, default_bands, wave_band
from liftcast.core.comparison.gaps import Metric, Tolerances, chi2_multipliers
from liftcast.core.comparison.gaps import _auto_band_metrics as _auto_band_metrics
from liftcast.core.comparison.gaps import _log_chi2_moments as _log_chi2_moments
from liftcast.core.comparison.hookload import HookLoadCheck, hook_load_from_motion
from liftcast.core.comparison.inputs import ComparisonError
from liftcast.core.comparison.kernel import WelchKernel
from liftcast.core.comparison.measured import (
    MeasuredSpectra,
    default_nperseg,
    measured_cross_spectra,
)
from liftcast.core.comparison.modelled import ModelSpectra, model_cross_spectra
from liftcast.core.comparison.report import (
    BandGap,
    ChannelComparison,
    ComparisonReport,
    PairBand,
    PairComparison,
)
from liftcast.core.comparison.run import compare

__all__ = [
    "Band", "BandGap", "ChannelComparison", "ComparisonError", "ComparisonReport",
    "HookLoadCheck", "MeasuredSpectra", "Metric", "ModelSpectra", "PairBand",
    "PairComparison", "Tolerances", "WelchKernel", "chi2_multipliers", "compare",
    "default_bands", "default_nperseg", "hook_load_from_motion", "measured_cross_spectra",
    "model_cross_spectra", "wave_band",
]

"""Fitting candidate effects to a record's spectra and cross-spectra, and choosing one.

Workflow (:func:`calibrate`):

1. **Locate** — the measured Welch cross-spectral matrices ``Ĝ(ω)`` of every channel
   (:func:`liftcast.core.comparison.measured_cross_spectra`) against the nominal
   model's (:func:`~liftcast.core.comparison.model_cross_spectra`, window-smoothed):
   per channel and band where an auto-spectrum (gain) or a cross-spectrum (phase)
   differs beyond the estimate's own uncertainty (:func:`locate_gaps`).
2. **Hypothesise** — every candidate of :mod:`.effects` that applies.
3. **Fit** — each candidate's parameters minimise the Whittle deviance of *all*
   matrix entries (:mod:`.likelihood`; sensor noise and the sea-state level are
   profiled nuisances), by a grid in transformed parameters (log for positive scales)
   followed by a bounded local search. Model effects re-solve the stage model (a few
   milliseconds); measurement-chain effects only rescale the channel transfer
   functions (``f_i conj(f_j) G_ij``).
4. **Decide** — ``BIC = score + p ln(n_eff)``, ``n_eff`` = bins × complex samples per
   bin. ``none`` unless a candidate beats the nominal model by ``bic_threshold``;
   ``undecidable`` when candidates of different effects are within the threshold of the
   best and each beats ``none`` by it; otherwise ``named``. A candidate whose fit runs
   into a physical bound (e.g. rope E below 20 GPa) is rejected: the data want an
   impossible value. Pairs of effects are tried when the best single effect leaves a
   significant misfit.
5. **Apply** — the calibrated :class:`~.effects.ForwardState`: model effects change
   the stage model (or a prescribed body's RAO), measurement-chain effects are stored as
   corrections of the named channels.
"""

from __future__ import annotations

import functools
import logging
import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt
import scipy.optimize as so
import scipy.special as sp
import scipy.stats as st

from liftcast.core.calibration.effects import (
    Candidate,
    EffectError,
    ForwardState,
    ParameterSpec,
    candidate_effects,
    chain_factors,
    chain_to_dict,
    combine,
    none_candidate,
)
from liftcast.core.calibration.likelihood import (
    HANN_ENBW_BINS,
    NuisanceFit,
    apply_channel_factors,
    equivalent_samples,
    expected_deviance,
    profile_nuisance,
)
from liftcast.core.calibration.report import CalibrationReport, CandidateReport, LocatedGap
from liftcast.core.channel_model import model_frequency_range
from liftcast.core.comparison import (
    ComparisonError,
    MeasuredSpectra,
    WelchKernel,
    measured_cross_spectra,
    model_cross_spectra,
    wave_band,
)
from liftcast.core.hydro import HydroDatabase
from liftcast.core.identification import max_connector_lag
from liftcast.core.model import ModelError, StageModel
from liftcast.core.rao import DisplacementRAO
from liftcast.core.records import LiftRecord

LOG = logging.getLogger(__name__)

FloatArray = npt.NDArray[np.float64]
ComplexArray = npt.NDArray[np.complex128]


class CalibrationError(ValueError):
    """A calibration cannot run (names the input and the problem)."""


@dataclass(frozen=True)
class CalibrationSettings:
    """How a record is analysed and how candidates are judged.

    Attributes
    ----------
    band_rad_s : [rad/s] analysis band (default: the record's wave band, 0.5–99.5 %
        of the wave energy, capped below the slowest channel's Nyquist frequency).
    nperseg, rate_hz : Welch segment length and common rate (defaults of
        :func:`~liftcast.core.comparison.measured_cross_spectra`).
    channels : channel names to use (default all).
    effects : candidate effects to try (default all).
    options : per-effect settings (:func:`~.effects.candidate_effects`).
    bic_threshold : ΔBIC that counts as evidence (10: "very strong" on Kass & Raftery's
        scale).
    wave_scale_sigma : prior σ of the per-bin sea-state level (log-normal), see
        :mod:`.likelihood`.
    bin_factor : Welch bins per independent bin (Hann: 1.5).
    smooth_model : compare the model's expected Welch estimate (window-convolved).
    fit_declared_noise : fit every channel's noise, even where the record declares it.
    try_pairs : try two effects together when no single one explains the misfit.
    pair_excess_fraction : pairs are tried when the best single effect leaves more than
        this fraction of the nominal model's excess deviance.
    gap_z : |z| beyond which a bin counts as a located gap.
    specific_force : see :func:`~liftcast.core.channel_model.channel_transfer_functions`.
    """

    band_rad_s: tuple[float, float] | None = None
    nperseg: int | None = None
    rate_hz: float | None = None
    channels: tuple[str, ...] | None = None
    effects: tuple[str, ...] | None = None
    options: Mapping[str, Any] = field(default_factory=dict)
    bic_threshold: float = 10.0
    wave_scale_sigma: float = 0.15
    bin_factor: float = HANN_ENBW_BINS
    smooth_model: bool = True
    fit_declared_noise: bool = False
    try_pairs: bool = True
    pair_excess_fraction: float = 0.25
    gap_z: float = 4.0
    specific_force: bool | Mapping[str, bool] = True


@dataclass(frozen=True, eq=False)
class FitResult:
    """One candidate's best fit.

    Attributes
    ----------
    candidate : the hypothesis.
    values : fitted parameters (natural units).
    score : profiled objective (deviance + sea-state penalty).
    bic : ``score + p ln(n_eff)``.
    nuisance : the profiled noise and sea-state level.
    g_wave : (nω, nc, nc) modelled wave part of the cross-spectra at the optimum
        (measurement chain applied).
    state : the calibrated forward state.
    at_bounds : parameters whose fit sits on a physical bound.
    evaluations : objective evaluations used.
    seconds : wall time of the fit.
    """

    candidate: Candidate
    values: Mapping[str, float]
    score: float
    bic: float
    nuisance: NuisanceFit
    g_wave: ComplexArray
    state: ForwardState
    at_bounds: tuple[str, ...] = ()
    evaluations: int = 0
    seconds: float = 0.0

    @property
    def g_model(self) -> ComplexArray:
        """Fitted model cross-spectra: level-scaled waves, model error and noise."""
        return self.nuisance.model_matrix(self.g_wave)

    def g_raw(self, noise: FloatArray) -> ComplexArray:
        """The model's own prediction: wave part plus the declared noise (no nuisance
        fitted), as the comparison report computes it."""
        nc = self.g_wave.shape[1]
        return self.g_wave + np.nan_to_num(noise, nan=0.0)[None, :, None] * np.eye(nc)[None]


# =========================================================================================
# The objective for one record
# =========================================================================================


@dataclass(frozen=True)
class _CachedKernel(WelchKernel):
    """The measured estimate's Welch kernel with its spectral window computed once (the
    model spectra are re-evaluated hundreds of times with the same kernel)."""

    def spectral_window(self, oversample: int = 3, half_width_bins: int = 3
                        ) -> tuple[FloatArray, FloatArray]:
        return _spectral_window(self.rate_hz, self.nperseg, self.noverlap, self.window,
                                oversample, half_width_bins)


@functools.lru_cache(maxsize=16)
def _spectral_window(rate_hz: float, nperseg: int, noverlap: int, window: str,
                     oversample: int, half_width_bins: int) -> tuple[FloatArray, FloatArray]:
    return WelchKernel(rate_hz, nperseg, noverlap, window).spectral_window(oversample,
                                                                           half_width_bins)


class SpectralFit:
    """Evaluates trial forward states against one record's measured cross-spectra.

    Parameters
    ----------
    state : the nominal :class:`~.effects.ForwardState` (model, motions, chain).
    hydro : hydrodynamic databases of the model.
    record : the lift record.
    measured : its :class:`~liftcast.core.comparison.MeasuredSpectra`.
    settings : :class:`CalibrationSettings`.
    """

    def __init__(self, state: ForwardState, hydro: Mapping[str, HydroDatabase] | None,
                 record: LiftRecord, measured: MeasuredSpectra,
                 settings: CalibrationSettings) -> None:
        self.base = state
        self.hydro = dict(hydro or {})
        self.record = record
        self.measured = measured
        self.settings = settings
        self.names = measured.names
        self.omega = measured.omega
        self.k = equivalent_samples(measured.dof, bin_factor=settings.bin_factor)
        self.n_eff = float(self.omega.size * self.k)
        self.evaluations = 0
        kern = measured.kernel
        self.kernel = (_CachedKernel(kern.rate_hz, kern.nperseg, kern.noverlap, kern.window)
                       if settings.smooth_model else None)
        base = self._model_spectra(state)
        self.base_waves = base.G_waves
        declared = np.where(np.isfinite(measured.noise_std) & (measured.noise_std > 0),
                            base.noise, np.nan)
        self.declared_noise = (np.full(len(self.names), np.nan) if settings.fit_declared_noise
                               else declared)
        self._none_fit: NuisanceFit | None = None
        g0 = self.wave_part(state, model_changed=False)
        self.none = (self.nuisance(g0, restart=True), g0)
        nf = self._none_fit = self.none[0]
        # Screening holds the nominal fit's noise, and its model error capped at the
        # channels' median: a channel whose misfit the nominal fit blamed on model error
        # must not hide the effect that explains it.
        capped = np.minimum(nf.model_error, np.median(nf.model_error))
        self.screening = NuisanceFit(nf.noise, capped, nf.wave_scale, nf.deviance,
                                     nf.penalty, nf.x)

    # -- model spectra -------------------------------------------------------------------
    def _model_spectra(self, state: ForwardState) -> Any:
        self.evaluations += 1
        try:
            return model_cross_spectra(
                state.model, self.hydro, self.record, self.omega, channels=self.names,
                motions=state.motions, kernel=self.kernel,
                specific_force=self.settings.specific_force, include_noise=False)
        except (ComparisonError, ModelError) as exc:
            raise CalibrationError(f"model: {exc}") from exc

    def wave_part(self, state: ForwardState, *, model_changed: bool = True) -> ComplexArray:
        """Wave part of the model cross-spectra of ``state`` (chain applied)."""
        g = self._model_spectra(state).G_waves if model_changed else self.base_waves
        if state.chain:
            g = apply_channel_factors(g, chain_factors(state.chain, self.names, self.omega))
        return g

    def nuisance(self, g_wave: ComplexArray, *, fixed: NuisanceFit | None = None,
                 warm: NuisanceFit | None = None, restart: bool = False) -> NuisanceFit:
        """Profiled nuisances for a wave part: with ``fixed``, noise and model error are
        held at its values (quick: only the sea-state level is profiled); otherwise
        all are fitted, starting from ``warm`` (default the nominal fit) and, with
        ``restart``, also from the default start (the nuisance fit is not convex)."""
        if fixed is not None:
            return profile_nuisance(self.measured.G, g_wave, self.measured.dof,
                                    noise=fixed.noise, model_error=fixed.model_error,
                                    wave_scale_sigma=self.settings.wave_scale_sigma,
                                    bin_factor=self.settings.bin_factor,
                                    x0=fixed.x[-self.omega.size:], scale_iterations=6)
        start = warm if warm is not None else self._none_fit
        best = None
        starts: list[FloatArray | None] = [start.x] if start is not None else []
        if restart or not starts:
            starts.append(None)
        for x0 in starts:
            fit = profile_nuisance(self.measured.G, g_wave, self.measured.dof,
                                   noise=self.declared_noise,
                                   wave_scale_sigma=self.settings.wave_scale_sigma,
                                   bin_factor=self.settings.bin_factor, x0=x0)
            if best is None or fit.objective < best.objective:
                best = fit
        assert best is not None
        return best

    def evaluate(self, state: ForwardState, *, model_changed: bool = True,
                 restart: bool = False) -> tuple[NuisanceFit, ComplexArray]:
        g = self.wave_part(state, model_changed=model_changed)
        return self.nuisance(g, restart=restart), g

    # -- fitting one candidate -------------------------------------------------------------
    def fit(self, cand: Candidate, *, start: Mapping[str, float] | None = None) -> FitResult:
        """Best parameters of ``cand``.

        A grid in internal coordinates, then a bounded local search, both on the quick
        objective (sensor noise and model error held at the nominal fit's, the sea-state
        level profiled); the nuisances are then refitted at the optimum and the local
        search repeated with them held, and the full objective decides.
        """
        t0 = time.perf_counter()
        n0 = self.evaluations
        specs = cand.parameters
        if not specs:
            nuis, g = self.none
            return FitResult(cand, {}, nuis.objective, nuis.objective, nuis, g, self.base,
                             evaluations=0, seconds=time.perf_counter() - t0)
        model_changed = cand.kind == "model"
        lo = np.array([s.internal_bounds[0] for s in specs])
        hi = np.array([s.internal_bounds[1] for s in specs])
        waves: dict[tuple[float, ...], ComplexArray | None] = {}
        held = {"fit": self.screening}
        cache: dict[tuple[Any, ...], float] = {}

        def values_of(x: FloatArray) -> dict[str, float]:
            return {s.name: s.from_internal(float(xi)) for s, xi in zip(specs, x, strict=True)}

        def wave_at(x: FloatArray) -> ComplexArray | None:
            key = tuple(np.round(x, 10).tolist())
            if key not in waves:
                try:
                    state = cand.apply(self.base, values_of(x))
                    waves[key] = self.wave_part(state, model_changed=model_changed)
                except (CalibrationError, EffectError, ModelError,
                        np.linalg.LinAlgError) as exc:
                    LOG.debug("%s at %s: %s", cand.label, values_of(x), exc)
                    waves[key] = None
            return waves[key]

        def objective(x: FloatArray, quick: bool = True) -> float:
            x = np.clip(np.asarray(x, dtype=float), lo, hi)
            key = (id(held["fit"]), *np.round(x, 10).tolist())
            if key in cache:
                return cache[key]
            g = wave_at(x)
            val = math.inf
            if g is not None:
                try:
                    val = self.nuisance(g, fixed=held["fit"]).objective
                except (np.linalg.LinAlgError, ValueError) as exc:
                    LOG.debug("%s: %s", cand.label, exc)
            cache[key] = val
            return val

        def full(x: FloatArray, warm: NuisanceFit | None, restart: bool = False
                 ) -> tuple[float, NuisanceFit | None]:
            g = wave_at(np.clip(x, lo, hi))
            if g is None:
                return math.inf, None
            nuis = self.nuisance(g, warm=warm, restart=restart)
            return nuis.objective, nuis

        x1 = self._grid_search(specs, lo, hi, objective, cand, start)
        x1 = self._refine(specs, lo, hi, x1, objective, model_changed, wide=True)
        f1, n1 = full(x1, None)
        x_best, f_best, n_best = x1, f1, n1
        if n1 is not None:
            held["fit"] = n1
            x2 = self._refine(specs, lo, hi, x1, objective, model_changed, wide=False)
            f2, n2 = full(x2, n1, restart=True)
            if f2 < f_best:
                x_best, f_best, n_best = x2, f2, n2
        if cand.null is not None:
            # Never worse than the candidate's own nominal point.
            x0 = np.array([sp_.to_internal(float(cand.null[sp_.name])) for sp_ in specs])
            f0, n0_ = full(x0, None)
            if f0 < f_best:
                x_best, f_best, n_best = x0, f0, n0_
        if n_best is None:
            raise CalibrationError(f"{cand.label}: the model cannot be evaluated at the fit")
        values = values_of(x_best)
        state = cand.apply(self.base, values)
        g_opt = wave_at(x_best)
        assert g_opt is not None
        bounds_hit = []
        for sp_, xi, a, b in zip(specs, x_best, lo, hi, strict=True):
            tol = 1e-3 * (b - a)
            if xi <= a + tol and not sp_.lower_is_absence:
                bounds_hit.append(f"{sp_.name}<={sp_.lower:.6g}")
            if xi >= b - tol:
                bounds_hit.append(f"{sp_.name}>={sp_.upper:.6g}")
        score = n_best.objective
        return FitResult(cand, values, score, score + len(specs) * math.log(self.n_eff),
                         n_best, g_opt, state, tuple(bounds_hit), self.evaluations - n0,
                         time.perf_counter() - t0)

    def _grid_search(self, specs: Sequence[ParameterSpec], lo: FloatArray, hi: FloatArray,
                     objective: Callable[[FloatArray], float], cand: Candidate,
                     start: Mapping[str, float] | None) -> FloatArray:
        model = cand.kind == "model"
        axes = []
        for s, a, b in zip(specs, lo, hi, strict=True):
            if s.name.endswith("time_offset_s"):
                # The objective oscillates in τ with period 2π/ω: sample a quarter of the
                # shortest period in the band.
                step = 0.5 * math.pi / float(self.omega.max())
                n = math.ceil((b - a) / step) + 1
            elif len(specs) == 1:
                n = 8 if model else 17
            else:
                n = 4 if model else 6
            axes.append(np.linspace(a, b, n))
        pts = np.stack([g.ravel() for g in np.meshgrid(*axes, indexing="ij")], axis=1)
        extra = []
        for init in (cand.initial, start):
            if init and all(s.name in init for s in specs):
                extra.append([s.to_internal(float(np.clip(init[s.name], s.lower, s.upper)))
                              for s in specs])
        if extra:
            pts = np.vstack([pts, np.asarray(extra)])
        vals = np.array([objective(p) for p in pts])
        if not np.any(np.isfinite(vals)):
            raise CalibrationError(f"{cand.label}: the model cannot be evaluated anywhere "
                                   "inside the parameter bounds")
        return pts[int(np.nanargmin(np.where(np.isfinite(vals), vals, np.nan)))]

    def _refine(self, specs: Sequence[ParameterSpec], lo: FloatArray, hi: FloatArray,
                x0: FloatArray, objective: Callable[[FloatArray], float], model: bool, *,
                wide: bool) -> FloatArray:
        """Bounded local search from a grid point (``wide``: within the neighbouring grid
        cells; otherwise a small step around ``x0``)."""
        span = hi - lo
        shrink = 1.0 if wide else 0.25
        if len(specs) == 1:
            if specs[0].name.endswith("time_offset_s"):
                half = 0.5 * math.pi / float(self.omega.max())
            else:
                half = span[0] / ((8 if model else 17) - 1)
            half *= 1.2 * shrink
            a = max(lo[0], x0[0] - half)
            b = min(hi[0], x0[0] + half)
            res = so.minimize_scalar(lambda x: objective(np.array([x])), bounds=(a, b),
                                     method="bounded",
                                     options={"xatol": (1e-3 if wide else 3e-4)
                                              * max(span[0], 1e-9), "maxiter": 30})
            best = np.array([res.x])
            # The bounded search never evaluates the end points: check them.
            for edge in (a, b):
                if objective(np.array([edge])) < objective(best):
                    best = np.array([edge])
            return best
        step = shrink * span / (4 if model else 6) / 2
        simplex = [x0]
        for j in range(len(specs)):
            v = x0.copy()
            v[j] = v[j] + step[j] if v[j] + step[j] <= hi[j] else v[j] - step[j]
            simplex.append(v)
        res = so.minimize(objective, x0, method="Nelder-Mead",
                          bounds=list(zip(lo, hi, strict=True)),
                          options={"initial_simplex": np.array(simplex), "xatol": 1e-3,
                                   "fatol": 0.05, "maxfev": 40 if model else 100})
        best = np.clip(res.x, lo, hi)
        return best if objective(best) <= objective(x0) else x0


# =========================================================================================
# Locating the discrepancy
# =========================================================================================


def _runs(mask: npt.NDArray[np.bool_]) -> list[tuple[int, int]]:
    """Index ranges ``[i, j]`` of consecutive True values."""
    out = []
    i = 0
    n = mask.size
    while i < n:
        if mask[i]:
            j = i
            while j + 1 < n and mask[j + 1]:
                j += 1
            out.append((i, j))
            i = j + 1
        else:
            i += 1
    return out


def locate_gaps(measured: MeasuredSpectra, g_model: ComplexArray, k: float, *,
                z_threshold: float = 4.0) -> list[LocatedGap]:
    """Channels, pairs and bands where the model differs beyond the estimate's spread.

    Gains: ``z = ln(Ĝ_ii/G_ii) √K`` (``var ln Ĝ_ii ≈ 1/K`` for K complex averages).
    Phases: ``z = Δφ / σ_φ`` with ``Δφ = arg(Ĝ_ij conj(G_ij))`` and Bendat & Piersol's
    ``σ_φ = √((1 − γ²)/(2Kγ²))`` from the measured coherence. Runs of at least two
    consecutive bins beyond ``z_threshold`` (one bin if it alone is twice beyond).
    """
    w = measured.omega
    names = measured.names
    gh = measured.G
    out: list[LocatedGap] = []
    diag_h = np.real(np.einsum("wii->wi", gh))
    diag_m = np.real(np.einsum("wii->wi", g_model))
    with np.errstate(divide="ignore", invalid="ignore"):
        lr = np.log(np.maximum(diag_h, 1e-300) / np.maximum(diag_m, 1e-300))
    zg = lr * math.sqrt(k)

    def flagged(z: FloatArray) -> list[tuple[int, int]]:
        runs = _runs(np.abs(z) > z_threshold)
        return [(i, j) for i, j in runs if j > i or abs(z[i]) > 2 * z_threshold]

    for c, name in enumerate(names):
        for i, j in flagged(zg[:, c]):
            out.append(LocatedGap((name,), "gain", (float(w[i]), float(w[j])),
                                  float(np.median(lr[i:j + 1, c])),
                                  float(np.max(np.abs(zg[i:j + 1, c]))), j - i + 1))
    coh = np.clip(measured.coherence, 1e-6, 1 - 1e-9)
    for a in range(len(names)):
        for b in range(a + 1, len(names)):
            g2 = coh[:, a, b]
            sd = np.sqrt((1 - g2) / (2 * k * g2))
            dphi = np.angle(gh[:, a, b] * np.conj(g_model[:, a, b]))
            z = np.where(g2 > 0.5, dphi / sd, 0.0)
            for i, j in flagged(z):
                out.append(LocatedGap((names[a], names[b]), "phase",
                                      (float(w[i]), float(w[j])),
                                      float(np.median(dphi[i:j + 1])),
                                      float(np.max(np.abs(z[i:j + 1]))), j - i + 1))
    out.sort(key=lambda g: -g.z)
    return out


# =========================================================================================
# Gap metric
# =========================================================================================


def channel_gaps(measured: MeasuredSpectra, g_model: ComplexArray) -> dict[str, dict[str, float]]:
    """Per-channel gaps of a model's cross-spectra against the measured ones.

    - ``gap``: the comparison report's metric (``docs/formats.md``, "Comparison
      report"): the energy-weighted mean ``|ln(S_model/S_meas)|`` over the band, weights
      ``S_meas + S_model`` (0 = agreement; an exact model scores the estimate's noise
      floor ``gap_expected``);
    - ``phase_gap_rad``: the coherence-weighted mean ``|arg(Ĝ_ij conj(G_ij))|`` of the
      channel's cross-spectra with every other channel — the part an auto-spectral gap
      cannot see (a clock offset changes only phases).
    """
    gh = measured.G
    nc = len(measured.names)
    sh = np.real(np.einsum("wii->wi", gh))
    sm = np.real(np.einsum("wii->wi", g_model))
    coh = measured.coherence
    half = measured.dof / 2.0
    mu, sd = float(sp.digamma(half) - math.log(half)), math.sqrt(float(sp.polygamma(1, half)))
    z = mu / sd
    expected = sd * math.sqrt(2 / math.pi) * math.exp(-0.5 * z * z) + mu * (
        1 - 2 * float(st.norm.cdf(-z)))
    out: dict[str, dict[str, float]] = {}
    for i, name in enumerate(measured.names):
        floor = 1e-9 * max(float(sh[:, i].max()), float(sm[:, i].max()), 1e-300)
        a, b = np.maximum(sh[:, i], floor), np.maximum(sm[:, i], floor)
        w = a + b
        gap = float(np.sum(w * np.abs(np.log(b / a))) / np.sum(w))
        num = den = 0.0
        for j in range(nc):
            if j == i:
                continue
            wt = coh[:, i, j] * np.abs(gh[:, i, j])
            d = np.abs(np.angle(gh[:, i, j] * np.conj(g_model[:, i, j])))
            num += float(np.sum(wt * d))
            den += float(np.sum(wt))
        out[name] = {"gap": gap, "gap_expected": abs(expected),
                     "phase_gap_rad": num / den if den > 0 else 0.0}
    return out


def overall_gap(gaps: Mapping[str, Mapping[str, float]], key: str = "gap") -> float:
    """Mean of the channels' gaps (as ``ComparisonReport.gap``)."""
    v = np.array([g[key] for g in gaps.values()], dtype=float)
    return float(np.mean(v)) if v.size else 0.0


# =========================================================================================
# Deciding
# =========================================================================================


def _bic_weights(bics: Sequence[float]) -> FloatArray:
    b = np.asarray(bics, dtype=float)
    d = b - np.nanmin(b)
    w = np.exp(-0.5 * np.minimum(d, 1400.0))
    return w / w.sum()


def _bounce_frequency(model: StageModel, hydro: Mapping[str, HydroDatabase],
                      obj: str | None) -> tuple[float, float] | None:
    """(ω_n [rad/s], carried mass [kg]) of the lifted object's vertical bounce mode."""
    from liftcast.core.modes import natural_modes

    if obj is None:
        return None
    try:
        modes = natural_modes(model, hydro)
    except (ModelError, ValueError, np.linalg.LinAlgError):
        return None
    label = f"{obj}.heave"
    if label not in modes.dof_labels:
        return None
    j = modes.dof_labels.index(label)
    ok = np.isfinite(modes.omega) & (modes.omega > 0)
    if not np.any(ok):
        return None
    share = np.where(ok, np.abs(modes.shapes[:, j]), 0.0)
    i = int(np.argmax(share))
    return float(modes.omega[i]), float(model.body(obj).mass)


def _damping_lag_reason(winner: FitResult, spf: SpectralFit, model: StageModel,
                        hydro: Mapping[str, HydroDatabase]) -> str | None:
    """Why connector damping cannot produce a lag the winning clock offset explains."""
    tau = None
    for k, v in winner.values.items():
        if k.endswith("time_offset_s"):
            tau = float(v)
    if tau is None or tau == 0:
        return None
    from liftcast.core.calibration.effects import _lifted_object

    hooks = [n for c in spf.record.channels if c.kind == "tension" for n in c.connectors]
    bounce = _bounce_frequency(model, hydro, _lifted_object(model, hooks))
    if bounce is None:
        return None
    wn, mass = bounce
    auto = np.real(np.einsum("wii->wi", spf.measured.G))
    wref = float(np.sum(spf.omega[:, None] * auto) / np.sum(auto))
    k_eq = mass * wn**2
    lag_max, _ = max_connector_lag(wref, k=k_eq, m=mass)
    lag = abs(wref * tau)
    if lag <= lag_max:
        return None
    return (f"the measured phase lag of {lag:.3g} rad ({abs(tau):.3g} s) at ω = {wref:.3g} "
            f"rad/s cannot come from connector damping: the largest lag any connector "
            f"damping gives there is {lag_max:.3g} rad (≈ (ω/ωn)²/2 with the bounce mode at "
            f"ωn = {wn:.3g} rad/s; identification.max_connector_lag)")


def _reject_reason(fit: FitResult, none_bic: float, threshold: float) -> str | None:
    if fit.at_bounds:
        spec = {s.name: s for s in fit.candidate.parameters}
        parts = []
        for hit in fit.at_bounds:
            name = hit.split("<=")[0].split(">=")[0]
            s = spec.get(name)
            side = "below" if "<=" in hit else "above"
            limit = s.lower if (s and side == "below") else (s.upper if s else float("nan"))
            parts.append(f"{name} {side} its plausible limit {limit:.4g}")
        msg = "the fit runs into a physical bound: the data would need " + "; ".join(parts)
        if fit.candidate.effect.startswith("connector_stiffness"):
            msg += (" (rope moduli outside 20–210 GPa are not steel wire rope; the thesis "
                    "rejects 0.1 GPa, §6.3.2)")
        return msg
    gain = none_bic - fit.bic
    if gain < threshold:
        return (f"does not explain the discrepancy: it improves BIC by only {gain:.1f} over "
                f"the nominal model (threshold {threshold:g})")
    return None


@dataclass(frozen=True, eq=False)
class Verdict:
    """The decision over fitted candidates.

    Attributes
    ----------
    decision : ``"named"``, ``"none"`` or ``"undecidable"``.
    winner : the named fit (``None`` otherwise).
    competing : effects within the threshold of the best that each beat ``none`` by it.
    reasons : ``id(fit) → why it is not the answer`` (``None``: a valid candidate).
    """

    decision: str
    winner: FitResult | None
    competing: tuple[str, ...]
    reasons: Mapping[int, str | None]


def decide(fits: Sequence[FitResult], none_fit: FitResult, *, threshold: float) -> Verdict:
    """Model selection by BIC with honest ``none`` and ``undecidable`` answers.

    A candidate is valid when it is not on a physical bound and beats ``none`` by
    ``threshold``; a pair of effects must also beat its better member by ``threshold``.
    No valid candidate: ``none``. Valid candidates of different effects within
    ``threshold`` of the best: ``undecidable`` naming them. Otherwise the best is named.
    """
    none_bic = none_fit.bic
    reasons: dict[int, str | None] = {id(f): _reject_reason(f, none_bic, threshold)
                                      for f in fits if f is not none_fit}
    singles = {f.candidate.effect: f for f in fits
               if f is not none_fit and "+" not in f.candidate.effect}
    for pf in fits:
        if "+" in pf.candidate.effect and reasons.get(id(pf)) is None:
            members = [singles[e] for e in pf.candidate.effect.split("+") if e in singles]
            best_member = min((m.bic for m in members), default=math.inf)
            if best_member - pf.bic < threshold:
                reasons[id(pf)] = (f"two effects together improve BIC by only "
                                   f"{best_member - pf.bic:.1f} over the better one alone")
    valid = [f for f in fits if f is not none_fit and reasons[id(f)] is None]
    if not valid:
        return Verdict("none", None, (), reasons)
    top = min(valid, key=lambda f: f.bic)
    close = [f for f in valid if f.bic - top.bic < threshold
             and f.candidate.effect != top.candidate.effect]
    if close:
        return Verdict("undecidable", None,
                       (top.candidate.effect, *(f.candidate.effect for f in close)), reasons)
    return Verdict("named", top, (top.candidate.effect,), reasons)


@dataclass(frozen=True, eq=False)
class CalibrationResult:
    """Everything a calibration produced.

    Attributes
    ----------
    report : the :class:`~.report.CalibrationReport`.
    state : the calibrated forward state (the nominal one for ``none``/``undecidable``).
    winner : the chosen fit (``None`` unless ``named``).
    fits : best fit per effect (and pairs), best first.
    measured : the measured spectra used.
    """

    report: CalibrationReport
    state: ForwardState
    winner: FitResult | None
    fits: tuple[FitResult, ...]
    measured: MeasuredSpectra


def default_band(record: LiftRecord, channels: Sequence[str] | None = None, *,
                 coverage: tuple[float, float] = (0.0, math.inf)) -> tuple[float, float]:
    """[rad/s] the record's wave band capped at 90 % of the slowest channel's Nyquist and
    at the frequencies the model's data cover (``coverage``, see
    :func:`~liftcast.core.channel_model.model_frequency_range`)."""
    w_lo, w_hi = wave_band(record)
    chans = [c for c in record.channels if channels is None or c.name in channels]
    nyq = min(math.pi * c.sample_rate for c in chans)
    lo, hi = max(w_lo, coverage[0] * 1.0001), min(w_hi, 0.9 * nyq, coverage[1])
    if not hi > lo:
        raise CalibrationError(
            f"band_rad_s: the record's wave band {w_lo:.4g}–{w_hi:.4g} rad/s is not covered "
            f"by the model data ({coverage[0]:.4g}–{coverage[1]:.4g} rad/s) and the "
            "channels' rates")
    return lo, hi


def calibrate(
    record: LiftRecord,
    model: StageModel,
    *,
    hydro: Mapping[str, HydroDatabase] | None = None,
    motions: Mapping[str, DisplacementRAO] | None = None,
    chain: Mapping[str, Any] | None = None,
    settings: CalibrationSettings | None = None,
) -> CalibrationResult:
    """Diagnose a record's discrepancy from ``model`` and calibrate the model.

    Parameters
    ----------
    record : the measured lift record (with its wave spectrum and vessel heading).
    model : the nominal stage model (never containing the hidden effect).
    hydro, motions : the model's hydrodynamic databases and prescribed-motion RAOs.
    chain : an existing measurement-chain correction (``{channel:
        ChannelCorrection}``), e.g. from an earlier calibration.
    settings : :class:`CalibrationSettings`.

    Returns
    -------
    :class:`CalibrationResult` (its ``report.to_dict()`` is the JSON of
    ``docs/formats.md``, "Calibration report").
    """
    t_start = time.perf_counter()
    cfg = settings or CalibrationSettings()
    hydro = dict(hydro or {})
    try:
        band = cfg.band_rad_s or default_band(
            record, cfg.channels, coverage=model_frequency_range(model, hydro, motions))
        measured = measured_cross_spectra(record, channels=cfg.channels, band_rad_s=band,
                                          nperseg=cfg.nperseg, rate_hz=cfg.rate_hz)
        nc = len(measured.names)
        # The Wishart needs more averages than channels: with many channels, shorter
        # segments (coarser bins, more averages) unless a segment length was given.
        while (cfg.nperseg is None and measured.kernel.nperseg > 64
               and equivalent_samples(measured.dof, bin_factor=cfg.bin_factor) < nc + 4):
            measured = measured_cross_spectra(record, channels=cfg.channels, band_rad_s=band,
                                              nperseg=measured.kernel.nperseg // 2,
                                              rate_hz=cfg.rate_hz)
    except ComparisonError as exc:
        raise CalibrationError(str(exc)) from exc
    k = equivalent_samples(measured.dof, bin_factor=cfg.bin_factor)
    if k <= nc:
        raise CalibrationError(
            f"nperseg: {measured.n_segments} Welch segments (ν = {measured.dof:.1f}) are too "
            f"few for {nc} channels; use a longer record or shorter segments")
    base = ForwardState(model, dict(motions or {}), dict(chain or {}))
    spf = SpectralFit(base, hydro, record, measured, cfg)
    chans = [c for c in record.channels if c.name in measured.names]
    cands = candidate_effects(model, chans, hydro=hydro, motions=motions,
                              effects=cfg.effects, options=cfg.options)
    none_fit = spf.fit(none_candidate())
    by_effect: dict[str, list[FitResult]] = {}
    threshold = cfg.bic_threshold
    for cand in cands:
        fitted = {f.candidate.variant: f for f in by_effect.get(cand.effect, [])}
        if cand.screen_by and not all(
                v in fitted and none_fit.bic - fitted[v].bic >= 0.5 * threshold
                for v in cand.screen_by):
            LOG.info("%s not tried: %s show no effect", cand.label, list(cand.screen_by))
            continue
        try:
            fit = spf.fit(cand)
        except (CalibrationError, EffectError) as exc:
            LOG.info("candidate %s skipped: %s", cand.label, exc)
            continue
        LOG.info("%s: score %.1f bic %.1f (%d evaluations, %.2f s) %s", cand.label, fit.score,
                 fit.bic, fit.evaluations, fit.seconds, fit.values)
        by_effect.setdefault(cand.effect, []).append(fit)
    best: list[FitResult] = [min(v, key=lambda f: f.bic) for v in by_effect.values()]
    fits = sorted([none_fit, *best], key=lambda f: f.bic)
    # Pairs: when the best single effect still leaves located gaps.
    e_dev, _ = expected_deviance(nc, measured.omega.size, k * cfg.bin_factor)
    e_dev /= cfg.bin_factor
    singles = [f for f in fits if f.candidate.effect != "none" and not f.at_bounds
               and none_fit.bic - f.bic >= threshold]
    pair_fits: list[FitResult] = []
    if cfg.try_pairs and singles and locate_gaps(measured, singles[0].g_model, k,
                                                 z_threshold=cfg.gap_z):
        top = singles[:3]
        for i in range(len(top)):
            for j in range(i + 1, len(top)):
                a, b = top[i], top[j]
                pair = combine(a.candidate, b.candidate)
                start = {f"{a.candidate.effect}.{n}": v for n, v in a.values.items()}
                start |= {f"{b.candidate.effect}.{n}": v for n, v in b.values.items()}
                try:
                    pf = spf.fit(pair, start=start)
                except (CalibrationError, EffectError) as exc:
                    LOG.info("pair %s skipped: %s", pair.label, exc)
                    continue
                LOG.info("%s: score %.1f bic %.1f (%.2f s)", pair.label, pf.score, pf.bic,
                         pf.seconds)
                pair_fits.append(pf)
    fits = sorted([*fits, *pair_fits], key=lambda f: f.bic)
    none_bic = none_fit.bic
    verdict = decide(fits, none_fit, threshold=threshold)
    decision, winner, competing = verdict.decision, verdict.winner, list(verdict.competing)
    reasons = verdict.reasons
    valid = [f for f in fits if f is not none_fit and reasons[id(f)] is None]
    ref_bic = min(f.bic for f in fits)
    weights = _bic_weights([f.bic for f in fits])
    lag_reason = None
    if winner is not None and "sensor_time_offset" in winner.candidate.effect:
        lag_reason = _damping_lag_reason(winner, spf, model, hydro)
    raw_noise = spf.declared_noise
    gaps_before = channel_gaps(measured, none_fit.g_raw(raw_noise))
    gap_before = overall_gap(gaps_before)
    cand_reports = []
    for f, wgt in zip(fits, weights, strict=True):
        eff = f.candidate.effect
        reason = None if f is none_fit else reasons[id(f)]
        if f is none_fit and decision != "none":
            reason = "the data show a discrepancy the nominal model does not explain"
        if decision == "named" and f is not winner and reason is None and f is not none_fit:
            reason = (f"explains the data less well than {winner.candidate.effect} "  # type: ignore[union-attr]
                      f"(BIC {f.bic - winner.bic:.1f} higher)")  # type: ignore[union-attr]
        if eff == "connector_damping" and lag_reason is not None:
            reason = lag_reason + ("; " + reason if reason else "")
        variants = {g.candidate.variant: g.bic for g in by_effect.get(eff, [f])}
        cand_reports.append(CandidateReport(
            effect=eff, variant=f.candidate.variant,
            parameters=f.candidate.describe(f.values) if f.values else {},
            score=f.score, bic=f.bic, delta_bic=f.bic - ref_bic,
            improvement_bic=none_bic - f.bic, confidence=float(wgt),
            gap_after=overall_gap(channel_gaps(measured, f.g_raw(raw_noise))),
            n_parameters=len(f.candidate.parameters), rejected_because=reason,
            variants=variants, signature=f.candidate.signature))
    chosen = winner or none_fit
    gaps_after = channel_gaps(measured, chosen.g_raw(raw_noise))
    res = measured.resolution
    per_channel = {}
    for i, n in enumerate(measured.names):
        per_channel[n] = {
            "gap_before": gaps_before[n]["gap"], "gap_after": gaps_after[n]["gap"],
            "gap_expected": gaps_before[n]["gap_expected"],
            "phase_gap_before_rad": gaps_before[n]["phase_gap_rad"],
            "phase_gap_after_rad": gaps_after[n]["phase_gap_rad"],
            "sigma_measured": _sigma(measured.G, i, res),
            "sigma_model_before": _sigma(none_fit.g_raw(raw_noise), i, res),
            "sigma_model_after": _sigma(chosen.g_raw(raw_noise), i, res),
            "unit": measured.units[i]}
    located = locate_gaps(measured, none_fit.g_model, k, z_threshold=cfg.gap_z)
    if decision == "named":
        assert winner is not None
        named = winner.candidate.effect
        margin = _runner_up_margin(valid, winner)
        rest = (f"{margin:.1f} better than any other effect that explains it"
                if math.isfinite(margin) else "no other effect explains it")
        reason_text = (f"{named} ({winner.candidate.variant}) explains the discrepancy: BIC "
                       f"{none_bic - winner.bic:.1f} better than the nominal model; {rest}")
    elif decision == "undecidable":
        named = "undecidable"
        reason_text = (f"{' and '.join(competing)} explain the data equally well (BIC within "
                       f"{threshold:g}); the record cannot tell them apart")
    else:
        named = "none"
        if valid or none_bic - min(f.bic for f in fits) < threshold:
            reason_text = ("no candidate improves the fit beyond the BIC threshold: the model "
                           "agrees with the measurement within its uncertainty")
        else:
            reason_text = ("the candidates that improve the fit need physically impossible "
                           "parameters: the discrepancy is not explained by the library")
    state = chosen.state
    report = CalibrationReport(
        named_effect=named, decision=decision, reason=reason_text,
        candidates=cand_reports, competing=competing,
        fitted_parameters=(winner.candidate.describe(winner.values) if winner else {}),
        gap_before=gap_before, gap_after=overall_gap(gaps_after),
        phase_gap_before=overall_gap(gaps_before, "phase_gap_rad"),
        phase_gap_after=overall_gap(gaps_after, "phase_gap_rad"), per_channel=per_channel,
        located_gaps=located, measurement_chain=chain_to_dict(state.chain),
        spectra=_spectra(measured, none_fit, chosen),
        analysis={"band_rad_s": list(measured.band_rad_s), "n_bins": int(measured.omega.size),
                  "resolution_rad_s": measured.resolution, "dof": measured.dof,
                  "samples_per_bin": k, "n_eff": spf.n_eff, "bic_threshold": threshold,
                  "wave_scale_sigma": cfg.wave_scale_sigma, "channels": list(measured.names),
                  "model_evaluations": spf.evaluations,
                  "seconds": time.perf_counter() - t_start,
                  "expected_deviance": e_dev, "notes": list(measured.notes)})
    return CalibrationResult(report, state, winner, tuple(fits), measured)


def _sigma(g: ComplexArray, i: int, resolution: float) -> float:
    """[channel unit] standard deviation in the band from an auto-spectrum."""
    return math.sqrt(max(float(np.real(g[:, i, i]).sum()) * resolution, 0.0))


def _runner_up_margin(valid: Sequence[FitResult], winner: FitResult) -> float:
    others = [f.bic for f in valid if f.candidate.effect != winner.candidate.effect]
    return (min(others) - winner.bic) if others else math.inf


def _spectra(measured: MeasuredSpectra, before: FitResult, after: FitResult) -> dict[str, Any]:
    """Auto-spectra and phases against the first channel, for plotting."""
    ref = 0
    out: dict[str, Any] = {"omega_rad_s": measured.omega, "unit": "per rad/s",
                           "phase_reference": measured.names[ref], "channels": {}}
    for i, name in enumerate(measured.names):
        entry = {
            "unit": measured.units[i],
            "measured": np.real(measured.G[:, i, i]),
            "model_before": np.real(before.g_model[:, i, i]),
            "model_after": np.real(after.g_model[:, i, i]),
        }
        if i != ref:
            entry["phase_measured_rad"] = np.angle(measured.G[:, i, ref])
            entry["phase_model_before_rad"] = np.angle(before.g_model[:, i, ref])
            entry["phase_model_after_rad"] = np.angle(after.g_model[:, i, ref])
            entry["coherence"] = measured.coherence[:, i, ref]
        out["channels"][name] = entry
    return out


def apply_calibration(state: ForwardState, result: CalibrationResult) -> ForwardState:
    """The calibrated forward state of a result (the input state if nothing was named)."""
    if result.winner is None:
        return state
    return result.winner.candidate.apply(state, result.winner.values)


__all__ = [
    "CalibrationError", "CalibrationResult", "CalibrationSettings", "FitResult", "SpectralFit",
    "Verdict", "apply_calibration", "calibrate", "channel_gaps", "decide", "default_band",
    "locate_gaps", "overall_gap",
]

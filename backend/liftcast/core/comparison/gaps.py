"""Gap statistics: the metrics of a measured-vs-modelled spectrum and their uncertainty.

Each metric's null distribution (an exact model) follows from the Welch estimate's
equivalent degrees of freedom ν and the correlation ``ρ_m`` of bins ``m`` apart
(:meth:`~liftcast.core.comparison.kernel.WelchKernel.bin_correlation`); transfer-function
uncertainties are Bendat & Piersol's. ``docs/formats.md`` ("Comparison report") defines
every metric.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt
import scipy.special as sp
import scipy.stats as st

from liftcast.core.comparison.jsonable import _num

FloatArray = npt.NDArray[np.float64]
ComplexArray = npt.NDArray[np.complex128]


@dataclass(frozen=True)
class Tolerances:
    """Systematic allowances added (in quadrature) to the statistical uncertainty.

    Attributes
    ----------
    log_spectrum : allowance on the mean absolute log spectral ratio (0.05 ≈ 5 %).
    log_sigma : allowance on ``ln(σ_model/σ_meas)``.
    phase_rad : [rad] allowance on a phase error (and on a transfer-function phase).
    timing_s : [s] allowance on relative channel timing (adds ``ω̄ · timing_s`` to the
        phase allowance).
    centroid_bins : allowance on a band centroid shift in bins.
    """

    log_spectrum: float = 0.05
    log_sigma: float = 0.03
    phase_rad: float = 0.03
    timing_s: float = 0.02
    centroid_bins: float = 0.25


def _toeplitz(rho: FloatArray, n: int) -> FloatArray:
    """(n, n) correlation of ``n`` adjacent bins, ``ρ_|k−l|`` (0 beyond the last lag)."""
    lag = np.abs(np.arange(n)[:, None] - np.arange(n)[None, :])
    r = np.zeros((n, n))
    inside = lag < rho.size
    r[inside] = rho[lag[inside]]
    return r


def _log_chi2_moments(dof: float) -> tuple[float, float]:
    """Mean and standard deviation of ``ln(Ŝ/S)`` for ``Ŝ/S ~ χ²_ν/ν``."""
    half = dof / 2.0
    mean = float(sp.digamma(half) - np.log(half))
    std = float(np.sqrt(sp.polygamma(1, half)))
    return mean, std


def _abs_normal_moments(mu: float, sd: float) -> float:
    """``E|X|`` for ``X ~ N(mu, sd²)``."""
    z = mu / sd
    return float(sd * np.sqrt(2 / np.pi) * np.exp(-0.5 * z * z) + mu * (1 - 2 * st.norm.cdf(-z)))


@dataclass(frozen=True)
class Metric:
    """One gap metric with its uncertainty.

    Attributes
    ----------
    value : the metric (definition per name in ``docs/formats.md``).
    uncertainty : standard uncertainty of the measured estimate (statistical and the
        systematic allowance combined) in the metric's unit.
    expected : the metric's expected value if the model were exact (0 except for the
        log-spectral distance, whose noise floor is positive).
    z : ``(value − expected) / uncertainty``.
    significant : ``|z|`` (one-sided ``z`` for the log-spectral distance) above the
        family-wise critical value of the report.
    """

    value: float
    uncertainty: float
    expected: float = 0.0
    z: float = 0.0
    significant: bool = False

    def to_dict(self) -> dict[str, Any]:
        return {"value": _num(self.value), "uncertainty": _num(self.uncertainty),
                "expected": _num(self.expected), "z": _num(self.z),
                "significant": bool(self.significant)}


def _metric(value: float, std: float, expected: float = 0.0) -> Metric:
    z = (value - expected) / std if std > 0 else (0.0 if value == expected else np.inf)
    return Metric(float(value), float(std), float(expected), float(z))


def _auto_band_metrics(s_meas: FloatArray, s_model: FloatArray, omega: FloatArray,
                       rho: FloatArray, dof: float, resolution: float, tol: Tolerances
                       ) -> dict[str, Metric | float]:
    """Log-spectral distance, σ ratio and centroid shift of one channel in one band."""
    n = s_meas.size
    r = _toeplitz(rho, n)
    floor = 1e-9 * max(float(s_meas.max()), float(s_model.max()), 1e-300)
    sm, so = np.maximum(s_meas, floor), np.maximum(s_model, floor)
    x = np.log(so / sm)
    w = sm + so
    lsd = float(np.sum(w * np.abs(x)) / np.sum(w))
    # Null (model exact): ln(Ŝ/S) has the log-χ² mean and spread, correlated by ρ.
    mu, sd = _log_chi2_moments(dof)
    w0 = 2 * so
    e_abs = _abs_normal_moments(-mu, sd)
    rr = np.clip(r, -1.0, 1.0)
    cov_abs = (2 / np.pi) * sd**2 * (np.sqrt(1 - rr**2) + rr * np.arcsin(rr) - 1.0)
    np.fill_diagonal(cov_abs, sd**2 + mu**2 - e_abs**2)
    var_lsd = float(w0 @ cov_abs @ w0) / float(w0.sum()) ** 2
    lsd_m = _metric(lsd, math.sqrt(var_lsd + tol.log_spectrum**2), e_abs)
    # σ ratio: ln(σ_model/σ_meas) = ½ ln(Σ S / Σ Ŝ); var of ln Σ Ŝ = (2/ν) SᵀRS/(ΣS)².
    var_meas = float(np.sum(s_meas) * resolution)
    var_model = float(np.sum(s_model) * resolution)
    var_ln = (2.0 / dof) * float(so @ r @ so) / float(so.sum()) ** 2
    ln_ratio = 0.5 * math.log(max(var_model, 1e-300) / max(var_meas, 1e-300))
    sig_m = _metric(ln_ratio, math.sqrt(0.25 * var_ln + tol.log_sigma**2))
    # Centroid ω̄ = Σ ω S / Σ S; var(ω̄_meas) = (2/ν) Σ R S_k S_l (ω_k−ω̄)(ω_l−ω̄) / (ΣS)².
    c_meas = float(np.sum(omega * s_meas) / np.sum(s_meas)) if s_meas.sum() > 0 else np.nan
    c_model = float(np.sum(omega * so) / np.sum(so))
    d = (omega - c_model) * so
    var_c = (2.0 / dof) * float(d @ r @ d) / float(so.sum()) ** 2
    cen_m = _metric(c_model - c_meas, math.sqrt(var_c + (tol.centroid_bins * resolution) ** 2))
    return {"log_spectral_distance": lsd_m, "log_sigma_ratio": sig_m,
            "centroid_shift_rad_s": cen_m, "sigma_meas": math.sqrt(max(var_meas, 0.0)),
            "sigma_model": math.sqrt(max(var_model, 0.0)), "centroid_meas_rad_s": c_meas,
            "centroid_model_rad_s": c_model}


#: Bins enter a phase comparison only where both the measured and the modelled coherence
#: reach this: below it the Bendat & Piersol small-error formulas do not hold and the
#: phase of a noise-dominated estimate is uniformly random.
MIN_COHERENCE = 0.5


def _phase_band_metric(g_meas: ComplexArray, g_model: ComplexArray, coh: FloatArray,
                       coh_model: FloatArray, omega: FloatArray, corr: FloatArray, dof: float,
                       tol: Tolerances) -> tuple[Metric, Metric, float, float]:
    """Inverse-variance weighted phase error ``φ_meas − φ_model`` [rad] in a band, the
    weighted log gain ratio ``ln|H_meas/H_model|``, the mean measured coherence and the
    weighted mean frequency [rad/s] of the assessed bins.

    ``corr`` is the band's bin correlation (:func:`_toeplitz`), the same for every pair.
    Only bins with measured and modelled coherence ≥ :data:`MIN_COHERENCE` count; with
    fewer than two such bins the metrics are NaN (not assessed)."""
    n_d = dof / 2.0
    g2 = np.clip(coh, 1e-6, 0.9999)
    eps = np.sqrt((1 - g2) / (2 * n_d * g2))  # Bendat & Piersol: phase std [rad]
    wt = 1.0 / eps**2
    valid = ((np.abs(g_model) > 0) & (np.abs(g_meas) > 0) & (coh >= MIN_COHERENCE)
             & (coh_model >= MIN_COHERENCE))
    wt = np.where(valid, wt, 0.0)
    if valid.sum() < 2:
        nan = Metric(np.nan, np.inf)
        return nan, nan, float(np.mean(coh)), float("nan")
    d = np.angle(g_meas * np.conj(np.where(valid, g_model, 1.0)))
    mean_phase = float(np.angle(np.sum(wt * np.exp(1j * d))))
    var = float((wt * eps) @ corr @ (wt * eps)) / float(wt.sum()) ** 2
    wbar = float(np.sum(wt * omega) / wt.sum())
    sys = tol.phase_rad**2 + (wbar * tol.timing_s) ** 2
    phase = _metric(mean_phase, math.sqrt(var + sys))
    lg = np.log(np.abs(np.where(valid, g_meas, 1.0)) / np.abs(np.where(valid, g_model, 1.0)))
    gain = _metric(float(np.sum(wt * lg) / wt.sum()), math.sqrt(var + tol.log_sigma**2))
    return phase, gain, float(np.mean(coh)), wbar


def chi2_multipliers(dof: float, confidence: float) -> tuple[float, float]:
    """``(lo, hi)`` with ``[lo Ŝ, hi Ŝ]`` the pointwise χ² interval of a Welch estimate."""
    a = 1.0 - confidence
    return float(dof / st.chi2.ppf(1 - a / 2, dof)), float(dof / st.chi2.ppf(a / 2, dof))


def _h1_uncertainty(g_io: ComplexArray, g_ii: FloatArray, g_oo: FloatArray, dof: float,
                    confidence: float) -> tuple[ComplexArray, FloatArray, FloatArray,
                                                FloatArray, FloatArray]:
    """H1, coherence, gain std, phase std and confidence radius (Bendat & Piersol).

    Elementwise in the spectra, so (nω, npairs) columns give every pair in one call.
    """
    with np.errstate(invalid="ignore", divide="ignore"):
        h = np.where(g_ii > 0, g_io / g_ii, 0.0)
        g2 = np.clip(np.nan_to_num(np.abs(g_io) ** 2 / (g_ii * g_oo)), 0.0, 1.0)
        eps = np.where(g2 > 0, np.sqrt((1 - g2) / (dof * np.maximum(g2, 1e-300))), np.inf)
    dfd = max(dof - 2.0, 1.0)
    fq = st.f.ppf(confidence, 2.0, dfd)
    with np.errstate(invalid="ignore", divide="ignore"):
        r2 = (2.0 / dfd) * fq * (1 - g2) * np.where(g_ii > 0, g_oo / g_ii, np.inf)
    return h, g2, eps * np.abs(h), eps, np.sqrt(np.maximum(r2, 0.0))

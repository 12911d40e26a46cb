""":func:`compare`: a measured lift record against a stage model, from spectra to report."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
import scipy.stats as st

from liftcast.core.channel_model import model_frequency_range
from liftcast.core.comparison.bands import (
    Band,
    _band_arg,
    _band_masks,
    default_bands,
    wave_band,
)
from liftcast.core.comparison.gaps import (
    Metric,
    Tolerances,
    _auto_band_metrics,
    _h1_uncertainty,
    _phase_band_metric,
    _toeplitz,
)
from liftcast.core.comparison.hookload import (
    HookLoadCheck,
    _grommet_names,
    hook_load_from_motion,
)
from liftcast.core.comparison.inputs import ComparisonError, _check_band, _select_channels
from liftcast.core.comparison.measured import measured_cross_spectra
from liftcast.core.comparison.modelled import model_cross_spectra
from liftcast.core.comparison.report import (
    BandGap,
    ChannelComparison,
    ComparisonReport,
    PairBand,
    PairComparison,
)
from liftcast.core.hydro import HydroDatabase
from liftcast.core.model import StageModel
from liftcast.core.rao import DisplacementRAO
from liftcast.core.records import LiftRecord


def compare(
    record: LiftRecord,
    model: StageModel,
    hydro: Mapping[str, HydroDatabase] | None = None,
    *,
    band: tuple[float, float] | None = None,
    nperseg: int | None = None,
    rate_hz: float | None = None,
    channels: Sequence[str] | None = None,
    motions: Mapping[str, DisplacementRAO] | None = None,
    pairs: Sequence[tuple[str, str]] | None = None,
    bands: Sequence[Band | tuple[str, float, float]] | None = None,
    confidence: float = 0.95,
    specific_force: bool | Mapping[str, bool] = True,
    tolerances: Tolerances | None = None,
    smooth_model: bool = True,
    hook_load_check: bool = True,
) -> ComparisonReport:
    """Compare a measured lift record with a stage model.

    Parameters
    ----------
    record : the lift record (channels, 2-D wave spectrum, vessel heading).
    model, hydro, motions : the stage model and its hydrodynamic / motion data.
    band : [rad/s] analysis band. Default: from the low edge of the wave band (0.5 %
        energy quantile of the record's wave spectrum) to three times its high edge
        (99.5 % quantile), capped at 90 % of the slowest channel's Nyquist frequency and
        the model data's frequency range.
    nperseg, rate_hz : Welch segment length and common rate (see
        :func:`measured_cross_spectra`).
    channels : channels to compare (default all).
    pairs : ``(input, output)`` channel pairs for transfer functions (default every
        pair, input before output in record order).
    bands : sub-bands ``(name, low, high)`` for the gap summary (default
        :func:`default_bands`: four equal-energy wave bands and a high band).
    confidence : family-wise confidence of the significance flags: each of the
        ``n_tests`` tests uses ``α / n_tests`` (Bonferroni), so an exact model is flagged
        anywhere with probability ≲ 1 − confidence.
    specific_force : local-axis accelerations include gravity (see
        :mod:`liftcast.core.channel_model`).
    tolerances : systematic allowances (:class:`Tolerances`).
    smooth_model : convolve the model with the Welch spectral window (recommended).
    hook_load_check : compute σ of tension channels from measured relative motion.
    """
    if not 0 < confidence < 1:
        raise ComparisonError(f"confidence: must be in (0, 1), got {confidence!r}")
    tol = tolerances or Tolerances()
    notes: list[str] = []
    chans = _select_channels(record, channels)
    names = [c.name for c in chans]
    cov_lo, cov_hi = model_frequency_range(model, hydro, motions)
    rates = np.array([c.sample_rate for c in chans])
    common = float(rates.min()) if rate_hz is None else float(rate_hz)
    if band is None:
        w_lo, w_hi = wave_band(record)
        lo = max(w_lo, cov_lo * 1.0001)
        hi = min(3.0 * w_hi, 0.9 * np.pi * min(common, float(rates.min())), cov_hi)
        if not hi > lo:
            raise ComparisonError(f"band_rad_s: the wave band {w_lo:.4g}–{w_hi:.4g} rad/s is not "
                                  f"covered by the model data ({cov_lo:.4g}–{cov_hi:.4g} rad/s) "
                                  "and the channels' rates")
        band = (lo, hi)
    else:
        band = _check_band(band)
        if band[0] < cov_lo or band[1] > cov_hi:
            raise ComparisonError(f"band_rad_s: {band[0]:.4g}–{band[1]:.4g} rad/s is outside the "
                                  f"model data's range {cov_lo:.4g}–{cov_hi:.4g} rad/s")
    ms = measured_cross_spectra(record, channels=names, band_rad_s=band, nperseg=nperseg,
                                rate_hz=common)
    mo = model_cross_spectra(model, hydro, record, ms.omega, channels=names, motions=motions,
                             kernel=ms.kernel if smooth_model else None,
                             specific_force=specific_force)
    band_list = _band_arg(bands) or list(default_bands(record, band, resolution=ms.resolution))
    masks = _band_masks(ms.omega, band_list)
    keep = [i for i, m in enumerate(masks) if m.sum() >= 3]
    if len(keep) < len(band_list):
        dropped = [band_list[i].name for i in range(len(band_list)) if i not in keep]
        notes.append(f"bands {dropped} hold fewer than 3 bins and are not assessed")
    band_list = [band_list[i] for i in keep]
    masks = [masks[i] for i in keep]
    if not band_list:
        raise ComparisonError("bands: no band holds 3 or more frequency bins")
    pair_list = (list(pairs) if pairs is not None else
                 [(names[j], names[i]) for i in range(len(names)) for j in range(i)])
    for a, b in pair_list:
        if a not in names or b not in names or a == b:
            raise ComparisonError(f"pairs: ({a!r}, {b!r}) must name two different compared "
                                  "channels")
    n_tests = len(names) * len(band_list) * 3 + len(pair_list) * len(band_list)
    alpha = 1.0 - confidence
    z2 = float(st.norm.ppf(1 - alpha / (2 * n_tests)))
    z1 = float(st.norm.ppf(1 - alpha / n_tests))
    rho = ms.kernel.bin_correlation()

    def flag(m: Metric, one_sided: bool = False) -> Metric:
        crit = z1 if one_sided else z2
        sig = bool(m.z > crit) if one_sided else bool(abs(m.z) > crit)
        return Metric(m.value, m.uncertainty, m.expected, m.z, sig and math.isfinite(m.value))

    s_meas, s_model = ms.auto, mo.auto
    ch_out = []
    for i, ch in enumerate(chans):
        whole = _auto_band_metrics(s_meas[:, i], s_model[:, i], ms.omega, rho, ms.dof,
                                   ms.resolution, tol)
        per = []
        for bnd, m in zip(band_list, masks, strict=True):
            met = _auto_band_metrics(s_meas[m, i], s_model[m, i], ms.omega[m], rho, ms.dof,
                                     ms.resolution, tol)
            per.append(BandGap(bnd, int(m.sum()), float(met["sigma_meas"]),  # type: ignore[arg-type]
                               float(met["sigma_model"]),  # type: ignore[arg-type]
                               flag(met["log_spectral_distance"], True),  # type: ignore[arg-type]
                               flag(met["log_sigma_ratio"]),  # type: ignore[arg-type]
                               flag(met["centroid_shift_rad_s"])))  # type: ignore[arg-type]
        lsd = whole["log_spectral_distance"]
        assert isinstance(lsd, Metric)
        ch_out.append(ChannelComparison(
            ch.name, ch.kind, ch.unit, float(whole["sigma_meas"]),  # type: ignore[arg-type]
            float(whole["sigma_model"]), lsd.value, lsd.expected,  # type: ignore[arg-type]
            float(ms.omega[np.argmax(s_meas[:, i])]), float(ms.omega[np.argmax(s_model[:, i])]),
            tuple(per)))
    # All pairs in one pass, (npairs, nω): only the spectra differ between pairs, so the
    # H1 confidence quantile and the bands' bin correlations are computed once.
    i_in = np.array([names.index(a) for a, _ in pair_list], dtype=int)
    i_out = np.array([names.index(b) for _, b in pair_list], dtype=int)
    h, g2, gstd, pstd, radius = _h1_uncertainty(ms.G[:, i_out, i_in].T, s_meas[:, i_in].T,
                                                s_meas[:, i_out].T, ms.dof, confidence)
    g_mod, s_in, s_out = mo.G[:, i_out, i_in].T, s_model[:, i_in].T, s_model[:, i_out].T
    with np.errstate(invalid="ignore", divide="ignore"):
        h_mod = np.where(s_in > 0, g_mod / s_in, 0.0)
        coh_mod = np.clip(np.nan_to_num(np.abs(g_mod) ** 2 / (s_in * s_out)), 0, 1)
    corr = [_toeplitz(rho, int(m.sum())) for m in masks]
    pair_out = []
    for p, (a, b) in enumerate(pair_list):
        pbands = []
        for bnd, m, r in zip(band_list, masks, corr, strict=True):
            ph, gn, coh, wbar = _phase_band_metric(h[p, m], h_mod[p, m], g2[p, m],
                                                   coh_mod[p, m], ms.omega[m], r, ms.dof, tol)
            pbands.append(PairBand(bnd, flag(ph), gn, coh, wbar))
        pair_out.append(PairComparison(a, b, h[p], h_mod[p], g2[p], coh_mod[p], gstd[p],
                                       pstd[p], radius[p], tuple(pbands)))
    hooks = []
    if hook_load_check:
        for i, ch in enumerate(chans):
            if ch.kind != "tension":
                continue
            sig_meas, sig_model = ch_out[i].sigma_meas, ch_out[i].sigma_model
            try:
                _, fl, note, used = hook_load_from_motion(
                    record, model, ch.name, band_rad_s=band, rate_hz=ms.kernel.rate_hz,
                    specific_force=specific_force)
            except (ValueError, KeyError) as exc:  # a check that cannot run is reported
                fl, note, used = None, f"not calculated: {exc}", ()
            calc = None if fl is None else float(np.std(fl))
            hooks.append(HookLoadCheck(ch.name, ch.connectors[0] if ch.connectors else None,
                                       _grommet_names(model, ch.connectors), sig_meas,
                                       sig_model, calc, used, note))
    return ComparisonReport(record=record.name, stage=record.stage, model=model.name,
                            measured=ms, modelled=mo, bands=tuple(band_list),
                            channels=tuple(ch_out), pairs=tuple(pair_out),
                            hook_loads=tuple(hooks), confidence=confidence, n_tests=n_tests,
                            z_critical=z2, tolerances=tol, notes=tuple(notes),
                            kinds={c.name: c.kind for c in chans})

"""Parametric wave spectra against DNV-RP-C205 (tests/reference/dnv_rp_c205.json).

The DNV expressions are re-implemented here, scalar and with ``math`` only, from the
transcription in the reference file, and compared with the vectorised library.
"""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from hypothesis import given, settings
from hypothesis import strategies as st
from wavespectra.construct.frequency import jonswap as ws_jonswap

from liftcast.core import spectral_params as sp
from liftcast.core.conventions import density_per_hz_to_per_rad
from liftcast.core.spectra import (
    DEFAULT_SPREADING,
    Partition,
    SpectrumParameterError,
    directional_spectrum,
    directional_spectrum_series,
    dnv_default_gamma,
    jonswap,
    pierson_moskowitz,
    spectrum_1d,
    torsethaugen,
    torsethaugen_parameters,
)
from liftcast.core.spectrum2d import circular_bin_widths, trapezoid_weights

REF = json.loads(
    (Path(__file__).resolve().parents[1] / "reference" / "dnv_rp_c205.json").read_text()
)
G = REF["g"]
TWO_PI = 2 * math.pi


# -- independent scalar transcriptions of DNV-RP-C205 -----------------------------------
def dnv_pm(w: float, hs: float, tp: float) -> float:
    wp = TWO_PI / tp
    return 5 / 16 * hs**2 * wp**4 * w**-5 * math.exp(-5 / 4 * (w / wp) ** -4)


def dnv_gamma(hs: float, tp: float) -> float:
    r = tp / math.sqrt(hs)
    if r <= 3.6:
        return 5.0
    if r >= 5.0:
        return 1.0
    return math.exp(5.75 - 1.15 * r)


def dnv_jonswap(w: float, hs: float, tp: float, gamma: float | None) -> float:
    g = dnv_gamma(hs, tp) if gamma is None else gamma
    wp = TWO_PI / tp
    sigma = REF["jonswap"]["sigma_a"] if w <= wp else REF["jonswap"]["sigma_b"]
    a_g = 1 - 0.287 * math.log(g)
    return a_g * dnv_pm(w, hs, tp) * g ** math.exp(-0.5 * ((w - wp) / (sigma * wp)) ** 2)


def dnv_torsethaugen(w: float, hs: float, tp: float) -> float:
    c = REF["torsethaugen"]["constants"]
    tf = c["af"] * hs ** (1 / 3)
    if tp <= tf:
        tl = c["ae"] * hs**0.5
        eps = (tf - tp) / (tf - tl)
        r = (1 - c["a10"]) * math.exp(-((eps / c["a1"]) ** 2)) + c["a10"]
        h1, tp1 = r * hs, tp
        g1 = c["kg"] * (TWO_PI * h1 / (G * tp**2)) ** c["gamma_exponent"]
        h2 = math.sqrt(1 - r**2) * hs
        tp2 = tf + c["b1"]
    else:
        eps = (tp - tf) / (c["au"] - tf)
        r = (1 - c["a20"]) * math.exp(-((eps / c["a2"]) ** 2)) + c["a20"]
        h1, tp1 = r * hs, tp
        g1 = c["kg"] * (TWO_PI * hs / (G * tf**2)) ** c["gamma_exponent"] * (1 + c["a3"] * eps)
        h2 = math.sqrt(1 - r**2) * hs
        tp2 = c["af"] * h2 ** (1 / 3)
    assert g1 >= 1.0, "check points must stay where the DNV power law gives gamma >= 1"

    def system(h: float, tpj: float, g: float) -> float:
        x = w * tpj / TWO_PI
        e = h**2 * tpj / (16 * TWO_PI)
        a_g = (1 + 1.1 * math.log(g) ** 1.19) / g
        sigma = 0.07 if x <= 1 else 0.09
        return e * c["G0"] * a_g * x**-4 * math.exp(-(x**-4)) * g ** math.exp(
            -((x - 1) ** 2) / (2 * sigma**2)
        )

    return system(h1, tp1, g1) + system(h2, tp2, 1.0)


DNV = {"pm": dnv_pm, "jonswap": dnv_jonswap, "torsethaugen": dnv_torsethaugen}


@pytest.mark.parametrize("case", REF["check_points"], ids=lambda c: f"{c['kind']}-{c['tp']}")
def test_values_match_dnv_expressions(case: dict) -> None:
    w = np.array(case["omega"])
    if case["kind"] == "pm":
        expected = [dnv_pm(x, case["hs"], case["tp"]) for x in w]
        got = pierson_moskowitz(w, hs=case["hs"], tp=case["tp"])
    elif case["kind"] == "jonswap":
        expected = [dnv_jonswap(x, case["hs"], case["tp"], case["gamma"]) for x in w]
        got = jonswap(w, hs=case["hs"], tp=case["tp"], gamma=case["gamma"])
    else:
        expected = [dnv_torsethaugen(x, case["hs"], case["tp"]) for x in w]
        got = torsethaugen(w, hs=case["hs"], tp=case["tp"])
    np.testing.assert_allclose(got, expected, rtol=1e-12)
    via_dispatch = spectrum_1d(case["kind"], w, hs=case["hs"], tp=case["tp"],
                               gamma=case.get("gamma"))
    np.testing.assert_allclose(via_dispatch, expected, rtol=1e-12)


@pytest.mark.parametrize(
    ("hs", "tp", "gamma"),
    [(4.0, 7.0, 5.0), (4.0, 7.2, 5.0), (4.0, 8.8, math.exp(5.75 - 1.15 * 4.4)), (4.0, 10.0, 1.0),
     (1.0, 3.6, 5.0), (1.0, 5.0, 1.0), (0.0, 8.0, 1.0)],
)
def test_default_gamma_is_the_dnv_rule(hs: float, tp: float, gamma: float) -> None:
    assert float(dnv_default_gamma(hs, tp)) == pytest.approx(gamma, rel=1e-12)


def test_default_gamma_is_continuous_at_the_rule_breaks() -> None:
    for ratio in (3.6, 5.0):
        lo, hi = dnv_default_gamma(1.0, [ratio - 1e-9, ratio + 1e-9])
        assert lo == pytest.approx(hi, rel=2e-3)  # exp(5.75 - 1.15*3.6) = 5.003


def _wide_grid(tp: float, n: int = 3000) -> np.ndarray:
    wp = TWO_PI / tp
    return np.geomspace(0.05 * wp, 60 * wp, n)


def test_pm_energy_converges_to_hs2_over_16_under_grid_refinement() -> None:
    hs, tp = 3.0, 11.0
    errors = []
    for n in (50, 200, 800, 3200):
        w = _wide_grid(tp, n)
        errors.append(abs(sp.m0(w, pierson_moskowitz(w, hs=hs, tp=tp)) / (hs**2 / 16) - 1))
    assert errors[-1] < 1e-5
    assert all(b < a for a, b in itertools.pairwise(errors))


@settings(max_examples=60, deadline=None)
@given(
    hs=st.floats(0.2, 16.0),
    tp=st.floats(3.0, 22.0),
    gamma=st.floats(1.0, 7.0),
)
def test_jonswap_recovers_hs_and_tp(hs: float, tp: float, gamma: float) -> None:
    w = _wide_grid(tp)
    s = jonswap(w, hs=hs, tp=tp, gamma=gamma)
    # DNV's A_gamma is approximate: Hs within 1 % for 1 <= gamma <= 7
    assert float(sp.hs(w, s)) == pytest.approx(hs, rel=1e-2)
    assert float(sp.tp(w, s)) == pytest.approx(tp, rel=2e-3)
    exact = jonswap(w, hs=hs, tp=tp, gamma=gamma, normalisation="exact")
    assert float(sp.hs(w, exact)) == pytest.approx(hs, rel=2e-5)


@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 5.0, 6.9])
def test_jonswap_mean_periods_follow_dnv_relations(gamma: float) -> None:
    """DNV-RP-C205 §3.5.5.6 fits of Tz/Tp and T1/Tp against γ (independent published data)."""
    tp = 9.0
    w = np.geomspace(0.05, 200.0, 20000) * TWO_PI / tp
    s = jonswap(w, hs=2.0, tp=tp, gamma=gamma)
    tz_fit = np.polyval(REF["jonswap"]["tz_over_tp_coefficients"][::-1], gamma)
    t1_fit = np.polyval(REF["jonswap"]["tm01_over_tp_coefficients"][::-1], gamma)
    assert float(sp.tm02(w, s)) / tp == pytest.approx(tz_fit, rel=4e-3)
    assert float(sp.tm01(w, s)) / tp == pytest.approx(t1_fit, rel=4e-3)


def test_jonswap_gamma_one_is_pierson_moskowitz() -> None:
    w = np.linspace(0.0, 3.0, 301)
    np.testing.assert_allclose(jonswap(w, hs=2.0, tp=8.0, gamma=1.0),
                               pierson_moskowitz(w, hs=2.0, tp=8.0), rtol=1e-14)
    assert pierson_moskowitz(0.0, hs=2.0, tp=8.0) == 0.0


def test_jonswap_shape_matches_wavespectra() -> None:
    """wavespectra builds the same shape per Hz with an arbitrary alpha: the ratio is flat."""
    hs, tp, gamma = 2.5, 9.5, 3.3
    f = np.linspace(0.03, 0.6, 300)
    ws = ws_jonswap(xr.DataArray(f, dims="freq", coords={"freq": f}), fp=1 / tp, gamma=gamma,
                    sigma_a=0.07, sigma_b=0.09).values
    ours = jonswap(TWO_PI * f, hs=hs, tp=tp, gamma=gamma)
    ratio = ours / density_per_hz_to_per_rad(ws)
    np.testing.assert_allclose(ratio, ratio[0], rtol=1e-10)


def test_spectra_broadcast_over_sea_states() -> None:
    w = np.linspace(0.1, 2.5, 120)
    hs = np.array([[1.0], [2.5], [4.0]])
    tp = np.array([[6.0], [9.0], [13.0]])
    gamma = np.array([[1.5], [3.3], [np.nan]])  # NaN: DNV default for that state
    batch = jonswap(w, hs=hs, tp=tp, gamma=gamma)
    assert batch.shape == (3, 120)
    for i in range(3):
        g = None if np.isnan(gamma[i, 0]) else gamma[i, 0]
        np.testing.assert_allclose(batch[i], jonswap(w, hs=hs[i, 0], tp=tp[i, 0], gamma=g),
                                   rtol=1e-14)
    tb = torsethaugen(w, hs=hs, tp=tp)
    np.testing.assert_allclose(tb[2], torsethaugen(w, hs=4.0, tp=13.0), rtol=1e-14)


@settings(max_examples=60, deadline=None)
@given(hs=st.floats(0.5, 15.0), tp=st.floats(3.0, 24.0))
def test_torsethaugen_recovers_hs_and_primary_peak(hs: float, tp: float) -> None:
    w = np.geomspace(0.02, 60.0, 8000)
    s = torsethaugen(w, hs=hs, tp=tp)
    # G0 = 3.26 and the A_gamma fit normalise each system to within ~3.5 % in energy
    assert float(sp.hs(w, s)) == pytest.approx(hs, rel=2e-2)
    p = torsethaugen_parameters(hs, tp)
    # energy split: H1² + H2² = Hs²
    assert float(p["h1"] ** 2 + p["h2"] ** 2) == pytest.approx(hs**2, rel=1e-12)
    # the spectral peak is the primary peak unless the secondary system is the taller one
    found = float(sp.tp(w, s))
    if found != pytest.approx(tp, rel=3e-2):
        assert found == pytest.approx(float(p["tp2"]), rel=3e-2), (found, tp)


def test_torsethaugen_has_two_peaks_and_is_continuous_at_tf() -> None:
    w = np.geomspace(0.05, 6.0, 4000)
    s = torsethaugen(w, hs=3.0, tp=16.0)  # swell-dominated with a local wind sea
    interior = (s[1:-1] > s[:-2]) & (s[1:-1] > s[2:])
    peaks = w[1:-1][interior]
    p = torsethaugen_parameters(3.0, 16.0)
    assert len(peaks) == 2
    # the swell's ω⁻⁴ tail lifts the wind-sea side and moves its local maximum by a few %
    t_wind, t_swell = np.sort(TWO_PI / peaks)
    assert t_swell == pytest.approx(16.0, rel=2e-3)
    assert t_wind == pytest.approx(float(p["tp2"]), rel=6e-2)
    tf = 6.6 * 4.0 ** (1 / 3)
    lo = torsethaugen(w, hs=4.0, tp=tf * (1 - 1e-9))
    hi = torsethaugen(w, hs=4.0, tp=tf * (1 + 1e-9))
    np.testing.assert_allclose(lo, hi, rtol=1e-6, atol=1e-12)


def test_directional_spectrum_conserves_energy_on_coarse_and_fine_grids() -> None:
    w = _wide_grid(10.0, 2000)
    hs_1d = float(sp.hs(w, jonswap(w, hs=3.0, tp=10.0, gamma=2.0)))
    part = Partition(hs=3.0, tp=10.0, direction_from=np.radians(352.0), spreading=40.0, gamma=2.0)
    for step_deg in (1.0, 15.0, 30.0, 90.0):
        th = np.deg2rad(np.arange(0.0, 360.0, step_deg))
        spec = directional_spectrum(w, th, part)
        assert float(spec.hs()) == pytest.approx(hs_1d, rel=1e-12)
    fine = directional_spectrum(w, np.deg2rad(np.arange(0.0, 360.0, 0.5)), part)
    assert float(np.rad2deg(fine.mean_direction())) == pytest.approx(352.0, abs=1e-6)


def test_partitions_add_energy_and_keep_their_directions() -> None:
    w = _wide_grid(9.0, 1500)
    th = np.deg2rad(np.arange(0.0, 360.0, 5.0))
    wind = Partition(hs=2.0, tp=7.0, direction_from=np.radians(30.0), spreading_kind="cosn",
                     spreading=4.0)
    swell = {"hs_m": 1.5, "tp_s": 14.0, "direction_from_deg": 200.0, "spreading": 30.0}
    spec = directional_spectrum(w, th, [wind, swell])
    hs_w = sp.hs(w, jonswap(w, hs=2.0, tp=7.0))
    hs_s = sp.hs(w, jonswap(w, hs=1.5, tp=14.0))
    assert float(spec.hs()) == pytest.approx(math.hypot(hs_w, hs_s), rel=1e-12)
    wind_only = directional_spectrum(w, th, wind)
    off = np.abs(((np.rad2deg(th) - 30.0 + 180.0) % 360.0) - 180.0)
    # cos-n is zero beyond ±90°: bins wholly outside (centre beyond 92.5°) hold nothing
    assert np.all(wind_only.density[:, off > 92.5] == 0.0)
    assert np.all(wind_only.density[w > 0.5][:, off < 85.0] > 0.0)
    np.testing.assert_allclose(
        np.rad2deg((spec.with_density(spec.density - wind_only.density)).mean_direction()),
        200.0, atol=1e-9)


def test_long_crested_partition_puts_everything_in_the_nearest_bin() -> None:
    w = np.linspace(0.2, 2.0, 50)
    th = np.deg2rad([0.0, 45.0, 90.0, 180.0, 270.0])
    spec = directional_spectrum(w, th, Partition(hs=2.0, tp=8.0, direction_from=np.radians(80.0),
                                                 spreading=math.inf))
    e = spec.energy_per_bin().sum(axis=0)
    assert np.count_nonzero(e) == 1 and e[2] > 0
    single = directional_spectrum(w, [np.radians(80.0)],
                                  Partition(hs=2.0, tp=8.0, direction_from=np.radians(80.0)))
    np.testing.assert_allclose(single.frequency_spectrum(), jonswap(w, hs=2.0, tp=8.0))


def test_series_matches_single_sea_states() -> None:
    w = np.linspace(0.2, 2.5, 80)
    th = np.deg2rad(np.arange(0.0, 360.0, 10.0))
    hs = np.array([[1.0, 0.5], [2.0, 0.0], [3.0, 1.2]])
    tp = np.array([[6.0, 12.0], [7.0, 13.0], [8.0, 15.0]])
    d = np.deg2rad([[10.0, 250.0], [20.0, 260.0], [355.0, 270.0]])
    s = np.array([[10.0, 25.0], [np.nan, 25.0], [10.0, np.inf]])
    batch = directional_spectrum_series(w, th, hs=hs, tp=tp, direction_from=d, spreading=s,
                                        spectrum=["jonswap", "pm"])
    assert batch.density.shape == (3, w.size, th.size)
    for i in range(3):
        parts = [
            Partition(hs=hs[i, 0], tp=tp[i, 0], direction_from=d[i, 0],
                      spreading=None if np.isnan(s[i, 0]) else s[i, 0]),
            Partition(hs=hs[i, 1], tp=tp[i, 1], direction_from=d[i, 1], spreading=s[i, 1],
                      spectrum="pm"),
        ]
        one = directional_spectrum(w, th, parts)
        np.testing.assert_allclose(batch.density[i], one.density, rtol=1e-13, atol=0)
    assert Partition(hs=1, tp=8, direction_from=0).spreading_value == DEFAULT_SPREADING["cos2s"]


# -- partition spreading kinds and label -------------------------------------------------
@pytest.mark.parametrize("sigma_deg", [10.0, 30.0, 60.0])
def test_circular_spread_and_cos2s_give_the_same_directional_integral(sigma_deg: float) -> None:
    """A "spread" partition is the cos-2s function of the same circular spread: for the same
    Hs both integrate over direction to the same 1-D spectrum (same energy), bin by bin."""
    w = _wide_grid(9.0, 1500)
    sigma = math.radians(sigma_deg)
    common = {"hs": 2.0, "tp": 9.0, "direction_from": math.radians(300.0), "gamma": 2.5}
    spread = Partition(spreading_kind="spread", spreading=sigma, **common)
    cos2s = Partition(spreading_kind="cos2s", spreading=2.0 / sigma**2 - 1.0, **common)
    one_d = jonswap(w, hs=2.0, tp=9.0, gamma=2.5)
    for step_deg in (5.0, 30.0):
        th = np.deg2rad(np.arange(0.0, 360.0, step_deg))
        a = directional_spectrum(w, th, spread)
        b = directional_spectrum(w, th, cos2s)
        np.testing.assert_allclose(a.frequency_spectrum(), one_d, rtol=1e-12, atol=1e-300)
        np.testing.assert_allclose(b.frequency_spectrum(), one_d, rtol=1e-12, atol=1e-300)
        assert float(a.hs()) == pytest.approx(float(b.hs()), rel=1e-12)
        np.testing.assert_allclose(a.density, b.density, rtol=1e-9, atol=1e-15)
    fine = directional_spectrum(w, np.deg2rad(np.arange(0.0, 360.0, 0.25)), spread)
    assert float(fine.directional_spread()) == pytest.approx(sigma, rel=1e-3)
    assert spread.r1 == pytest.approx(cos2s.r1, rel=1e-12)


def test_partition_spread_kind_defaults_limits_and_label() -> None:
    sigma = math.radians(30.0)
    p = Partition(hs=1, tp=8, direction_from=0, spreading_kind="Spread", spreading=sigma,
                  label="wind sea")
    assert (p.spreading_kind, p.label) == ("spread", "wind sea")
    kind, s = p.spreading_function
    assert kind == "cos2s" and s == pytest.approx(2.0 / sigma**2 - 1.0, rel=1e-12)
    assert p.r1 == pytest.approx(1.0 - sigma**2 / 2.0, rel=1e-15)
    # σ = 0 is long-crested, σ >= √2 rad (81°) the isotropic cos-2s s = 0
    narrow = Partition(hs=1, tp=8, direction_from=0, spreading_kind="spread", spreading=0.0)
    assert narrow.spreading_function == ("cos2s", math.inf) and narrow.r1 == 1.0
    wide = Partition(hs=1, tp=8, direction_from=0, spreading_kind="spread", spreading=1.5)
    assert wide.spreading_function == ("cos2s", 0.0) and wide.r1 == 0.0
    # the defaults of all kinds are the one DNV circular spread (cos² wind sea)
    default = {k: Partition(hs=1, tp=8, direction_from=0, spreading_kind=k)
               for k in ("cos2s", "cosn", "spread")}
    assert default["spread"].spreading_value == DEFAULT_SPREADING["spread"]
    assert default["spread"].spreading_function[1] == pytest.approx(DEFAULT_SPREADING["cos2s"],
                                                                     rel=1e-12)
    for k in ("cos2s", "cosn", "spread"):
        assert default[k].r1 == pytest.approx(8.0 / (3.0 * math.pi), rel=1e-12)
    assert default["cosn"].spreading_function == ("cosn", 2.0)
    assert default["cos2s"].label == ""
    # the label travels through mappings and takes part in equality
    m = Partition.from_mapping({"hs_m": 1, "tp_s": 8, "direction_from_deg": 90.0,
                                "spreading_kind": "spread", "spreading": sigma, "label": "swell"})
    assert m == Partition(1, 8, math.radians(90.0), "spread", sigma, label="swell")
    assert m != Partition(1, 8, math.radians(90.0), "spread", sigma)
    with pytest.raises(SpectrumParameterError, match="circular spread"):
        Partition(hs=1, tp=8, direction_from=0, spreading_kind="spread", spreading=math.inf)
    with pytest.raises(ValueError, match="'spread'"):  # the message lists every kind
        Partition(hs=1, tp=8, direction_from=0, spreading_kind="wrapped_normal")


def test_energy_conserved_through_per_hz_per_degree_units() -> None:
    """m0 from S(ω, θ) per rad/s per rad equals m0 from the file units per Hz per degree."""
    w = np.geomspace(0.2, 4.0, 300)
    th = np.deg2rad(np.sort(np.r_[0.0, 7.0, 20.0, 65.0, 100.0, 181.0, 240.0, 300.0, 333.0]))
    spec = directional_spectrum(w, th, Partition(hs=2.2, tp=9.0, direction_from=np.radians(90.0),
                                                 spreading=8.0))
    f, d_deg, e = spec.per_hz_per_degree()
    m0_file = trapezoid_weights(f) @ e @ (circular_bin_widths(np.deg2rad(d_deg)) * 180 / np.pi)
    assert m0_file == pytest.approx(float(spec.moment(0)), rel=1e-12)
    one_d_hz = e @ (circular_bin_widths(np.deg2rad(d_deg)) * 180 / np.pi)
    assert trapezoid_weights(f) @ one_d_hz == pytest.approx(
        float(sp.m0(w, density_per_hz_to_per_rad(one_d_hz))), rel=1e-12)


def test_bad_inputs_are_refused_with_the_field_named() -> None:
    w = np.linspace(0.1, 2.0, 10)
    with pytest.raises(SpectrumParameterError, match="hs"):
        jonswap(w, hs=-1.0, tp=8.0)
    with pytest.raises(SpectrumParameterError, match="tp"):
        pierson_moskowitz(w, hs=1.0, tp=0.0)
    with pytest.raises(SpectrumParameterError, match="gamma"):
        jonswap(w, hs=1.0, tp=8.0, gamma=0.0)
    with pytest.raises(SpectrumParameterError, match="gamma"):
        spectrum_1d("pm", w, hs=1.0, tp=8.0, gamma=3.3)
    with pytest.raises(SpectrumParameterError, match="kind"):
        spectrum_1d("bretschneider", w, hs=1.0, tp=8.0)
    with pytest.raises(SpectrumParameterError, match="omega"):
        jonswap([-1.0, 1.0], hs=1.0, tp=8.0)
    with pytest.raises(SpectrumParameterError, match="hs"):
        torsethaugen(w, hs=60.0, tp=15.0)
    with pytest.raises(SpectrumParameterError, match="unknown partition field"):
        Partition.from_mapping({"hs": 1, "tp": 8, "direction_from": 0, "dir": 3})
    with pytest.raises(SpectrumParameterError, match="missing"):
        Partition.from_mapping({"hs": 1, "tp": 8})
    with pytest.raises(ValueError, match="spreading kind"):
        Partition(hs=1, tp=8, direction_from=0, spreading_kind="wrapped_normal")
    assert Partition(hs=1, tp=8, direction_from=0, spreading_kind="COS-N").spreading_kind == "cosn"

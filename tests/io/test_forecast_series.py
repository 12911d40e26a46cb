"""SeaStateSeries (liftcast.core.seastate): the container every sea-state reader fills."""

from __future__ import annotations

from datetime import UTC, datetime, timedelta, timezone

import numpy as np
import pytest

from liftcast.core.seastate import (
    SeaStateError,
    SeaStateSeries,
    as_utc_datetime64,
    partitions_to_spectrum,
    regrid_spectrum,
)
from liftcast.core.spectra import Partition, SpectrumParameterError, directional_spectrum
from liftcast.core.spectrum2d import DirectionalSpectrum, circular_bin_widths

OMEGA = np.linspace(0.05, 4.0, 600)
THETA = np.deg2rad(np.arange(0.0, 360.0, 5.0))
T0 = datetime(2024, 3, 1, tzinfo=UTC)


def swell(**kw: object) -> Partition:
    base = dict(hs=1.2, tp=14.0, direction_from=np.deg2rad(200.0), spreading=12.0, gamma=3.0)
    base.update(kw)
    return Partition(**base)  # type: ignore[arg-type]


def wind_sea(**kw: object) -> Partition:
    base = dict(
        hs=0.8,
        tp=6.0,
        direction_from=np.deg2rad(250.0),
        spreading_kind="spread",
        spreading=np.deg2rad(30.0),
    )
    base.update(kw)
    return Partition(**base)  # type: ignore[arg-type]


def circ_deg(a: float, b: float) -> float:
    d = (np.rad2deg(a) - np.rad2deg(b)) % 360.0
    return float(min(d, 360.0 - d))


# -- times ------------------------------------------------------------------------------
def test_aware_times_are_converted_to_utc() -> None:
    west_africa = timezone(timedelta(hours=1))  # WAT, UTC+1
    t = as_utc_datetime64([datetime(2024, 3, 1, 13, 0, tzinfo=west_africa)])
    assert t[0] == np.datetime64("2024-03-01T12:00", "ns")


def test_naive_times_are_refused() -> None:
    with pytest.raises(SeaStateError, match="naive"):
        SeaStateSeries([datetime(2024, 3, 1)], [()])


def test_times_must_increase() -> None:
    with pytest.raises(SeaStateError, match=r"times\[1\]"):
        SeaStateSeries([T0, T0], [(), ()])


def test_times_utc_round_trip() -> None:
    s = SeaStateSeries([T0, T0 + timedelta(hours=3, microseconds=5)], [(), ()])
    assert s.times_utc() == [T0, T0 + timedelta(hours=3, microseconds=5)]


# -- parametric steps -------------------------------------------------------------------
def test_partition_energies_add() -> None:
    """Partitions are independent wave systems: m0 adds, so Hs² adds."""
    s = SeaStateSeries([T0], [(swell(), wind_sea())])
    assert s.hs()[0] == pytest.approx(np.hypot(1.2, 0.8))
    spec = s.to_spectra(OMEGA, THETA)
    # DNV's A_γ normalisation is within 1 % for γ <= 7 (DNV-RP-C205 §3.5.5.3).
    assert spec.hs()[0] == pytest.approx(s.hs()[0], rel=0.01)


def test_closed_form_mean_direction_matches_the_spectrum() -> None:
    s = SeaStateSeries([T0, T0 + timedelta(hours=3)], [(swell(), wind_sea()), (wind_sea(),)])
    spec = s.to_spectra(OMEGA, np.deg2rad(np.arange(0.0, 360.0, 1.0)))
    for exact, numeric in zip(s.mean_direction(), spec.mean_direction(), strict=True):
        assert circ_deg(exact, numeric) < 0.3


def test_spread_partition_is_the_cos2s_of_the_same_spread() -> None:
    sigma = np.deg2rad(25.0)
    s_equiv = 2.0 / sigma**2 - 1.0  # Kuik: σ² = 2/(s+1)
    a = partitions_to_spectrum(OMEGA, THETA, [wind_sea(spreading=sigma)])
    b = partitions_to_spectrum(OMEGA, THETA, [wind_sea(spreading_kind="cos2s", spreading=s_equiv)])
    np.testing.assert_allclose(a.density, b.density, rtol=1e-10, atol=1e-14)
    assert float(a.directional_spread()) == pytest.approx(sigma, rel=0.02)


def test_long_crested_spread_zero() -> None:
    spec = partitions_to_spectrum(OMEGA, THETA, [wind_sea(spreading=0.0)])
    energy = spec.energy_per_bin().sum(axis=0)
    assert np.count_nonzero(energy) == 1
    assert np.rad2deg(THETA[np.argmax(energy)]) == pytest.approx(250.0)


def test_peak_period() -> None:
    s = SeaStateSeries(
        [T0, T0 + timedelta(hours=3), T0 + timedelta(hours=6)],
        [(swell(),), (swell(hs=1.0), wind_sea(hs=0.5)), (swell(hs=0.3), wind_sea(hs=1.5))],
    )
    tp = s.tp()
    assert tp[0] == 14.0
    assert tp[1] == pytest.approx(14.0, rel=0.01)  # swell peak dominates
    assert tp[2] == pytest.approx(6.0, rel=0.01)  # wind-sea peak dominates


def test_calm_step() -> None:
    s = SeaStateSeries([T0], [()])
    assert s.hs()[0] == 0.0
    assert np.isnan(s.mean_direction()[0]) and np.isnan(s.tp()[0])
    assert not np.any(s.to_spectra(OMEGA, THETA).density)


def test_gamma_only_with_jonswap() -> None:
    with pytest.raises(SpectrumParameterError, match="gamma"):
        swell(spectrum="pierson_moskowitz")
    pm = partitions_to_spectrum(OMEGA, THETA, [swell(spectrum="pierson_moskowitz", gamma=None)])
    assert float(pm.hs()) == pytest.approx(1.2, rel=2e-3)  # PM: m0 = Hs²/16 exactly


@pytest.mark.parametrize(
    ("kw", "field"),
    [
        ({"hs": -0.1}, "hs"),
        ({"tp": 0.0}, "tp"),
        ({"direction_from": float("nan")}, "direction_from"),
        ({"spreading": float("nan")}, "spreading"),
        ({"spreading_kind": "wrapped_normal"}, "spreading kind"),
        ({"spectrum": "bretschneider"}, "spectrum"),
        ({"spreading_kind": "spread", "spreading": float("inf")}, "circular spread"),
    ],
)
def test_partition_validation(kw: dict, field: str) -> None:
    with pytest.raises(ValueError, match=field):
        swell(**kw)


def test_series_takes_cosn_partitions_and_their_closed_form_direction() -> None:
    """A cos-n partition (no forecast-file form) works in a series like in spectra."""
    wind = Partition(hs=1.5, tp=7.0, direction_from=np.deg2rad(160.0), spreading_kind="cosn",
                     spreading=4.0, label="wind sea")
    parts = (swell(), wind, wind_sea(spectrum="pierson_moskowitz"))
    s = SeaStateSeries([T0], [parts])
    spec = s.to_spectra(OMEGA, THETA)
    np.testing.assert_allclose(
        spec.density[0], directional_spectrum(OMEGA, THETA, parts).density, rtol=1e-12, atol=0
    )
    fine = s.to_spectra(OMEGA, np.deg2rad(np.arange(0.0, 360.0, 1.0)))
    assert circ_deg(s.mean_direction()[0], fine.mean_direction()[0]) < 0.3


def test_a_step_of_other_objects_is_refused() -> None:
    with pytest.raises(SeaStateError, match="Partitions"):
        SeaStateSeries([T0], [({"hs": 1.0, "tp": 8.0, "direction_from": 0.0},)])


# -- spectral steps ---------------------------------------------------------------------
def test_spectral_steps_on_their_own_grid_are_returned_exactly() -> None:
    base = partitions_to_spectrum(OMEGA, THETA, [swell()])
    batch = DirectionalSpectrum(OMEGA, THETA, np.stack([base.density, 2 * base.density]))
    s = SeaStateSeries.from_spectra([T0, T0 + timedelta(hours=1)], batch)
    out = s.to_spectra(OMEGA, THETA)
    np.testing.assert_array_equal(out.density, batch.density)
    np.testing.assert_allclose(s.hs(), base.hs() * np.array([1.0, np.sqrt(2.0)]))


def test_default_grid_is_the_first_spectral_steps() -> None:
    base = partitions_to_spectrum(OMEGA, THETA, [swell()])
    mixed = SeaStateSeries([T0, T0 + timedelta(hours=1)], [(wind_sea(),), base])
    out = mixed.to_spectra()
    np.testing.assert_array_equal(out.omega, OMEGA)
    np.testing.assert_array_equal(out.direction, THETA)
    np.testing.assert_array_equal(out.density[1], base.density)
    coarse = mixed.to_spectra(direction=THETA[::2])  # ω from the step, θ given
    np.testing.assert_array_equal(coarse.omega, OMEGA)
    with pytest.raises(ValueError, match="no spectral step: give omega and direction"):
        SeaStateSeries([T0], [(swell(),)]).to_spectra(omega=OMEGA)


def test_regrid_keeps_energy_and_direction_across_north() -> None:
    coarse_w = np.linspace(0.1, 3.0, 60)
    coarse_th = np.deg2rad(np.arange(7.5, 360.0, 15.0))
    src = partitions_to_spectrum(coarse_w, coarse_th, [swell(direction_from=np.deg2rad(355.0))])
    out = regrid_spectrum(src, np.linspace(0.1, 3.0, 400), np.deg2rad(np.arange(0.0, 360.0, 2.0)))
    assert float(out.hs()) == pytest.approx(float(src.hs()), rel=0.01)
    assert circ_deg(float(out.mean_direction()), float(src.mean_direction())) < 0.5


def test_regrid_long_crested_source_and_target() -> None:
    one = np.array([np.deg2rad(200.0)])
    src = partitions_to_spectrum(OMEGA, one, [swell()])  # density per rad/s, one direction
    out = regrid_spectrum(src, OMEGA, THETA)
    assert float(out.hs()) == pytest.approx(float(src.hs()), rel=1e-12)
    assert np.rad2deg(THETA[np.argmax(out.energy_per_bin().sum(axis=0))]) == pytest.approx(200.0)
    back = regrid_spectrum(out, OMEGA, np.zeros(1))
    np.testing.assert_allclose(back.density[:, 0], src.density[:, 0], rtol=1e-12)


def test_mixed_series_keeps_step_order() -> None:
    spectral = partitions_to_spectrum(OMEGA, THETA, [wind_sea(hs=2.0)])
    s = SeaStateSeries(
        [T0, T0 + timedelta(hours=3), T0 + timedelta(hours=6)],
        [(swell(hs=1.0),), spectral, ()],
    )
    assert list(s.is_parametric) == [True, False, True]
    hs = s.to_spectra(OMEGA, THETA).hs()
    assert hs[0] == pytest.approx(1.0, rel=0.01)
    assert hs[1] == pytest.approx(float(spectral.hs()), rel=1e-12)
    assert hs[2] == 0.0
    np.testing.assert_allclose(s.hs()[1], float(spectral.hs()))
    sub = s.subset([1, 2])
    assert len(sub) == 2 and sub.times[0] == s.times[1]


def test_spectrum_directions_are_coming_from() -> None:
    """A swell 'from 200°' has its energy in the 200° bin of the 2-D spectrum."""
    spec = partitions_to_spectrum(OMEGA, THETA, [swell(spreading=200.0)])
    e = spec.energy_per_bin().sum(axis=0)
    assert np.rad2deg(THETA[np.argmax(e)]) == pytest.approx(200.0)
    assert e @ np.ones_like(THETA) == pytest.approx(float(spec.moment(0)))
    assert circular_bin_widths(THETA).sum() == pytest.approx(2 * np.pi)

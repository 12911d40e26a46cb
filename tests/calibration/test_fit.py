"""Model selection and gap location on synthetic inputs (the decisions the hidden-effect set
exercises end to end, here case by case, including the honest 'undecidable')."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from liftcast.core.calibration.effects import (
    ForwardState,
    combine,
    connector_stiffness,
    load_cell_transfer,
    none_candidate,
    sensor_time_offset,
)
from liftcast.core.calibration.fit import FitResult, channel_gaps, decide, locate_gaps
from liftcast.core.calibration.likelihood import NuisanceFit
from liftcast.core.model import Attachment, Connector, RigidBody, StageModel

NUIS = NuisanceFit(np.zeros(1), np.zeros(1), np.ones(1), 0.0, 0.0, np.zeros(1))


def fit(cand, bic: float, at_bounds: tuple[str, ...] = ()) -> FitResult:
    return FitResult(cand, {}, bic, bic, NUIS, np.zeros((1, 1, 1), complex),
                     ForwardState(None), at_bounds)  # type: ignore[arg-type]


OFFSET = sensor_time_offset("load", ("load_z",))
PIN = load_cell_transfer("hook")


def test_none_when_nothing_beats_the_nominal_model_by_the_threshold() -> None:
    none = fit(none_candidate(), 1000.0)
    small = fit(OFFSET, 995.0)
    v = decide([small, none, fit(PIN, 1003.0)], none, threshold=10)
    assert v.decision == "none" and v.winner is None and v.competing == ()
    assert "improves BIC by only 5.0" in (v.reasons[id(small)] or "")


def test_named_when_one_effect_is_clearly_best() -> None:
    none = fit(none_candidate(), 1000.0)
    a, b = fit(OFFSET, 500.0), fit(PIN, 700.0)
    v = decide([a, b, none], none, threshold=10)
    assert v.decision == "named" and v.winner is a and v.competing == ("sensor_time_offset",)
    assert v.reasons[id(a)] is None


def test_undecidable_names_the_competitors() -> None:
    none = fit(none_candidate(), 1000.0)
    a, b = fit(OFFSET, 500.0), fit(PIN, 505.0)
    v = decide([a, b, none], none, threshold=10)
    assert v.decision == "undecidable" and v.winner is None
    assert set(v.competing) == {"sensor_time_offset", "load_cell_transfer"}
    # ... but only effects that explain the gap themselves compete.
    c = fit(PIN, 995.0)
    assert decide([a, c, none], none, threshold=10).decision == "named"


def test_a_physically_impossible_fit_is_rejected_however_good() -> None:
    none = fit(none_candidate(), 1000.0)
    model = StageModel("m", (RigidBody("b", 1.0, [0, 0, 0], radii_of_gyration=[1, 1, 1]),),
                       (Connector("hoist", Attachment(None, np.array([0, 0, 10.0])),
                                  Attachment("b"), ea=1e9),))
    stiff = connector_stiffness(model, "hoist", ("hoist",))
    rubber = fit(stiff, 100.0, at_bounds=("modulus_scale<=0.2",))
    pin = fit(PIN, 400.0)
    v = decide([rubber, pin, none], none, threshold=10)
    assert v.decision == "named" and v.winner is pin
    why = v.reasons[id(rubber)]
    assert why is not None and "physical bound" in why and "20–210 GPa" in why


def test_a_pair_must_beat_its_better_member() -> None:
    none = fit(none_candidate(), 1000.0)
    a, b = fit(OFFSET, 500.0), fit(PIN, 800.0)
    pair = fit(combine(OFFSET, PIN), 495.0)
    v = decide([pair, a, b, none], none, threshold=10)
    assert v.winner is a
    assert "over the better one alone" in (v.reasons[id(pair)] or "")
    better = fit(combine(OFFSET, PIN), 400.0)
    assert decide([better, a, b, none], none, threshold=10).winner is better


def spectra(g: np.ndarray, k: float = 20.0) -> SimpleNamespace:
    diag = np.real(np.einsum("wii->wi", g))
    coh = np.abs(g) ** 2 / (diag[:, :, None] * diag[:, None, :])
    return SimpleNamespace(omega=np.linspace(0.4, 1.6, g.shape[0]), names=("a", "b", "c"),
                           G=g, coherence=coh, dof=2 * k, units=("m", "m", "N"))


def model_g(nw: int = 20) -> np.ndarray:
    rng = np.random.default_rng(0)
    h = rng.normal(size=(nw, 3)) + 1j * rng.normal(size=(nw, 3))
    s = np.exp(-((np.linspace(0.4, 1.6, nw) - 0.8) / 0.3) ** 2)
    return np.einsum("wi,w,wj->wij", h, s, h.conj()) + 1e-3 * np.eye(3)


def test_located_gaps_find_the_channel_and_the_band() -> None:
    g = model_g()
    f = np.ones((20, 3), complex)
    f[8:14, 2] = 0.5  # channel c reads half in the middle of the band: a gain gap
    f[:, 1] = np.exp(-1j * 0.4 * np.linspace(0.4, 1.6, 20))  # channel b lags: phase gap
    meas = g * (f[:, :, None] * f.conj()[:, None, :])
    gaps = locate_gaps(spectra(meas), g, 20.0, z_threshold=4.0)
    gain = [x for x in gaps if x.kind == "gain"]
    assert [x.channels for x in gain] == [("c",)]
    assert gain[0].band_rad_s[0] >= 0.4 + 8 * 1.2 / 19 - 1e-9
    assert gain[0].to_dict()["ratio_measured_to_model"] == pytest.approx(0.25)
    phase = [x for x in gaps if x.kind == "phase"]
    assert phase and all("b" in x.channels for x in phase)
    assert not locate_gaps(spectra(g), g, 20.0)


def test_channel_gaps_follow_the_comparison_metric() -> None:
    g = model_g()
    same = channel_gaps(spectra(g), g)
    assert all(v["gap"] == pytest.approx(0.0, abs=1e-12) for v in same.values())
    assert all(v["phase_gap_rad"] == pytest.approx(0.0, abs=1e-12) for v in same.values())
    f = np.ones((20, 3))
    f[:, 2] = 0.5
    half = channel_gaps(spectra(g * (f[:, :, None] * f[:, None, :])), g)
    assert half["c"]["gap"] == pytest.approx(abs(np.log(4.0)), rel=1e-9)
    assert half["a"]["gap"] == pytest.approx(0.0, abs=1e-12)
    assert half["c"]["gap_expected"] > 0


def test_default_band_stays_inside_the_model_data() -> None:
    """A vessel RAO table ending at 0.9 rad/s, below the record's wave band (to 1.39 rad/s):
    the default band stops where the data stop and the calibration still names the hidden
    clock offset; a table that misses the wave band altogether is a field-named error."""
    import dataclasses

    from tests.calibration.scenarios import BY_NAME, build

    from liftcast.core.calibration import CalibrationError, calibrate
    from liftcast.core.calibration.fit import default_band
    from liftcast.core.model import PrescribedMotion
    from liftcast.core.rao import DisplacementRAO

    record, model = build(BY_NAME["thesis_topsides_lag"])

    def truncated(w_max: float, w_min: float = 0.0) -> StageModel:
        bodies = []
        for b in model.bodies:
            if b.motion is not None and isinstance(b.motion.rao, DisplacementRAO):
                r = b.motion.rao
                keep = (r.omega <= w_max) & (r.omega >= w_min)
                r = dataclasses.replace(r, omega=r.omega[keep], values=r.values[keep])
                b = dataclasses.replace(b, motion=PrescribedMotion(r, b.motion.placement))
            bodies.append(b)
        return dataclasses.replace(model, bodies=tuple(bodies))

    assert default_band(record)[1] > 1.3
    result = calibrate(record, truncated(0.9))
    assert result.report.analysis["band_rad_s"][1] == pytest.approx(0.89, abs=0.011)
    assert result.report.named_effect == "sensor_time_offset"
    with pytest.raises(CalibrationError, match="band_rad_s: the record's wave band"):
        calibrate(record, truncated(3.0, w_min=2.0))

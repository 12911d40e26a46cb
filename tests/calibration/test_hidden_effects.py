"""The hidden-effect record set: the calibration must name what the simulator hid.

Twenty simulated records (``tests/calibration/scenarios.py``): every effect of the
library hidden at least twice with different sea states and parameter values, in the
free-hanging and lift-off stages (and a deep-water lowering whose bounce mode lies in the
wave band), three ``none`` controls, the thesis' own situation (the topsides sensor
lagging the crane tip by ~1 s at 16 s), a confounded case (a topsides clock offset where
connector damping *can* make lags) and a lift-off case with changed rope stiffness, where
hook load ≈ stiffness × relative motion so a load-pin gain predicts nearly the same hook
load. A seventeenth record hides two effects at once (a pair must be named). The
calibration starts from the *nominal* model, which never contains the effect.

Pass criteria (asserted per record): the named effect is right (``undecidable`` is only
accepted where listed, naming the truth among the competitors — never a wrong name);
``none`` for the controls; fitted parameters within 25 % of the truth (clock offsets
within 10 % or 20 ms); the gap falls by at least half on the affected channels.
"""

from __future__ import annotations

import json
import math
import time

import numpy as np
import pytest
from tests.calibration.scenarios import (
    BETA_TABLE,
    BY_NAME,
    OMEGA_TABLE,
    SCENARIOS,
    barge_rao_fn,
    build,
    hidden_effects,
    system_of,
    vessel_rao_fn,
)
from tests.sim.model_from_sim import model_from_sim, rao_table

from liftcast.core.calibration import calibrate
from liftcast.core.model import StageModel

_RESULTS: dict[str, dict] = {}


def run(name: str) -> dict:
    """Simulate (cached on disk) and calibrate one record, once per session."""
    if name not in _RESULTS:
        sc = BY_NAME[name]
        record, model = build(sc)
        t0 = time.perf_counter()
        result = calibrate(record, model)
        _RESULTS[name] = {"scenario": sc, "record": record, "model": model, "result": result,
                          "seconds": time.perf_counter() - t0}
    return _RESULTS[name]


NAMES = [sc.name for sc in SCENARIOS]
EFFECTS = [sc.name for sc in SCENARIOS if sc.effect != "none"]


def test_the_set_covers_every_effect_twice() -> None:
    counts: dict[str, int] = {}
    for sc in SCENARIOS:
        counts[sc.effect] = counts.get(sc.effect, 0) + 1
    assert set(counts) == {"none", "connector_damping", "connector_stiffness",
                           "body_viscous_damping", "body_restoring", "sensor_time_offset",
                           "sensor_highpass",
                           "load_cell_transfer", "lift_object_restraint"}
    assert all(n >= 2 for n in counts.values())
    assert len(SCENARIOS) >= 14
    assert {sc.stage for sc in SCENARIOS} == {"free-hanging", "lift-off"}
    # At most one record may honestly end "undecidable".
    assert sum(bool(sc.may_be_undecidable) for sc in SCENARIOS) <= 1


@pytest.mark.parametrize("name", EFFECTS)
def test_nominal_model_lacks_the_hidden_effect(name: str) -> None:
    sc = BY_NAME[name]
    system = system_of(sc)
    nominal = model_from_sim(system, rao_table(vessel_rao_fn(sc), OMEGA_TABLE, BETA_TABLE),
                             barge_rao=rao_table(barge_rao_fn(), OMEGA_TABLE, BETA_TABLE)
                             if system.support else None)
    _, model = build(sc)
    assert [c.name for c in model.connectors] == [c.name for c in nominal.connectors]
    for a, b in zip(model.connectors, nominal.connectors, strict=True):
        assert (a.stiffness, a.damping) == (b.stiffness, b.damping)


@pytest.mark.parametrize("name", NAMES)
def test_the_hidden_effect_is_named(name: str) -> None:
    out = run(name)
    sc, report = out["scenario"], out["result"].report
    if sc.effect == "none":
        assert report.decision == "none", report.reason
        assert report.named_effect == "none"
        assert out["result"].winner is None
        return
    if report.decision == "undecidable":
        assert sc.may_be_undecidable, f"{name}: undecidable {report.competing}"
        assert sc.effect in report.competing
        assert set(report.competing) <= {sc.effect, *sc.may_be_undecidable}
        return
    assert report.decision == "named", report.reason
    assert report.named_effect == sc.effect, (report.named_effect, report.reason)
    assert report.competing == [sc.effect]
    best = report.candidates[0]
    assert best.effect == sc.effect and best.confidence > 0.9
    if sc.effect not in ("connector_damping", "connector_stiffness"):
        assert best.variant == sc.variant
    # Every other candidate says why it is not the answer.
    assert all(c.rejected_because for c in report.candidates[1:])


def _fall_stiffness(model: StageModel) -> float:
    """Vertical stiffness of hoist in series with the grommets (thesis eqs. 6.14–6.15)."""
    from liftcast.core.assembly import solve_statics

    st = solve_statics(model)
    k_h = st.axial_stiffness["hoist"]
    k_g = 0.0
    for c in model.connectors:
        if c.name.startswith("grommet"):
            pa, pb = model.attachment_point(c.a), model.attachment_point(c.b)
            ez = (pb - pa)[2] / np.linalg.norm(pb - pa)
            k_g += st.axial_stiffness[c.name] * ez**2
    return 1.0 / (1.0 / k_h + 1.0 / k_g)


@pytest.mark.parametrize("name", EFFECTS)
def test_fitted_parameters_are_near_the_truth(name: str) -> None:
    out = run(name)
    sc, result = out["scenario"], out["result"]
    report = result.report
    if report.decision != "named":
        # Only the record declared ambiguous may end undecidable (checked, not skipped):
        # then there is no single effect whose parameters could be compared.
        assert report.decision == "undecidable" and sc.may_be_undecidable, name
        return
    p = report.fitted_parameters
    truth = sc.truth
    if sc.effect == "sensor_time_offset":
        tau = truth["time_offset_s"]
        assert abs(p["time_offset_s"] - tau) <= max(0.1 * abs(tau), 0.02)
    elif sc.effect == "connector_damping":
        # Compare the hoist's extra damping [N s/m], whichever group carried it.
        zeta = truth["damping_fraction_critical"]
        want = zeta * p["critical_damping_N_s_per_m"]["hoist"]
        assert p["extra_damping_N_s_per_m"]["hoist"] == pytest.approx(want, rel=0.25)
    elif sc.effect == "connector_stiffness":
        # Hoist and grommets in series cannot be told apart: compare the fall stiffness.
        system = system_of(sc)
        v_rao = rao_table(vessel_rao_fn(sc), OMEGA_TABLE, BETA_TABLE)
        b_rao = rao_table(barge_rao_fn(), OMEGA_TABLE, BETA_TABLE) if system.support else None
        truth_model = model_from_sim(system, v_rao, barge_rao=b_rao,
                                     effects=hidden_effects(sc))
        k0 = _fall_stiffness(out["model"])
        assert _fall_stiffness(result.state.model) / k0 == pytest.approx(
            _fall_stiffness(truth_model) / k0, rel=0.25)
        for e in p["youngs_modulus_Pa"].values():
            assert 20e9 <= e <= 210e9
    else:
        for key, value in truth.items():
            assert p[key] == pytest.approx(value, rel=0.25), key


@pytest.mark.parametrize("name", EFFECTS)
def test_the_gap_falls_by_half_on_the_affected_channels(name: str) -> None:
    out = run(name)
    sc, report = out["scenario"], out["result"].report
    if report.decision != "named":
        # An honest "undecidable" applies nothing; only the declared ambiguous record may.
        assert report.decision == "undecidable" and sc.may_be_undecidable, name
        return
    key = sc.gap_metric
    before = "gap_before" if key == "gap" else "phase_gap_before_rad"
    after = "gap_after" if key == "gap" else "phase_gap_after_rad"
    for ch in sc.affected:
        row = report.per_channel[ch]
        assert row[after] <= 0.5 * row[before], (ch, row)
    if key == "gap":
        assert report.gap_after < report.gap_before
    else:
        assert report.phase_gap_after < report.phase_gap_before


def test_thesis_lag_is_a_clock_offset_not_damping() -> None:
    """Thesis §6.3.3 read ~1 s of lag at 16 s as damping (eq. 6.19: ≈ 4 c_cr); no
    connector damping can lag more than ≈ (ω/ωn)²/2 there, and the report says so."""
    report = run("thesis_topsides_lag")["result"].report
    assert report.named_effect == "sensor_time_offset"
    damping = report.candidate("connector_damping")
    why = damping.rejected_because or ""
    assert "cannot come from connector damping" in why
    assert "max_connector_lag" in why
    numbers = [float(t) for t in why.replace("(", " ").replace(")", " ").split()
               if _is_number(t)]
    lag, tau, omega, max_lag = numbers[:4]
    assert tau == pytest.approx(1.0, abs=0.1)
    assert lag == pytest.approx(omega * tau, rel=1e-2)
    assert max_lag < 0.01 < lag  # thesis caution: ~1.4e-3 rad against ~π/8 rad
    phase_gaps = [g for g in report.located_gaps if g.kind == "phase"]
    assert any("load_z" in g.channels for g in phase_gaps)


def _is_number(t: str) -> bool:
    try:
        float(t)
    except ValueError:
        return False
    return True


def test_lift_off_stiffness_is_separated_from_a_load_pin_gain() -> None:
    """Hook load ≈ k × relative motion: a load-pin gain explains the hook load alone, but
    not the load's motion on the deck; the answer is either the stiffness, by evidence,
    or 'undecidable' naming both — never the load pin alone."""
    report = run("stiff_rope_lift_off")["result"].report
    if report.decision == "undecidable":
        assert set(report.competing) == {"connector_stiffness", "load_cell_transfer"}
    else:
        assert report.named_effect == "connector_stiffness"
        pin = report.candidate("load_cell_transfer")
        assert pin.improvement_bic > report.analysis["bic_threshold"]  # it does explain a lot
        assert pin.delta_bic > report.analysis["bic_threshold"]  # but clearly less


def test_load_pin_gap_is_located_on_the_hook_load() -> None:
    report = run("load_pin_free_hanging")["result"].report
    assert any("hook" in g.channels for g in report.located_gaps)
    assert report.per_channel["hook"]["sigma_measured"] == pytest.approx(
        0.6 * report.per_channel["hook"]["sigma_model_before"], rel=0.15)


def test_report_is_strict_json_with_the_documented_fields() -> None:
    report = run("load_pin_free_hanging")["result"].report
    doc = json.loads(json.dumps(report.to_dict(), allow_nan=False))
    for key in ("named_effect", "decision", "candidates", "competing", "gap_before",
                "gap_after", "per_channel", "located_gaps", "model_version", "spectra"):
        assert key in doc
    for c in doc["candidates"]:
        for key in ("effect", "parameters", "score", "delta_bic", "confidence", "gap_after"):
            assert key in c
    assert math.isclose(sum(c["confidence"] for c in doc["candidates"]), 1.0, rel_tol=1e-9)
    assert min(c["delta_bic"] for c in doc["candidates"]) == 0.0
    spectra = doc["spectra"]
    n = len(spectra["omega_rad_s"])
    assert set(spectra["channels"]) == set(doc["per_channel"])
    assert all(len(v["measured"]) == n for v in spectra["channels"].values())


def test_undeclared_sensor_noise_is_fitted() -> None:
    """A record that declares no sensor noise: the noise floors become nuisances."""
    from tests.calibration import scenarios as sc_mod
    from tests.sim.crane_sim import SimRecord
    from tests.sim.model_from_sim import record_from_sim, sim_wave_spectrum

    sc = BY_NAME["load_pin_free_hanging"]
    out = sc_mod.simulated(sc)
    system = system_of(sc)
    spec = sim_wave_spectrum(out["omega"], out["density"], heading_deg=sc_mod.HEADING_DEG,
                             mean_beta=math.radians(sc.beta_deg))
    record = record_from_sim(SimRecord(out["channels"], out["truth"]),
                             sc_mod.sensors_of(sc, system), system, wave_spectrum=spec,
                             heading_deg=sc_mod.HEADING_DEG, declare_noise=False)
    assert all(c.noise_std is None for c in record.channels)
    report = calibrate(record, build(sc)[1]).report
    assert report.named_effect == "load_cell_transfer"
    assert report.fitted_parameters["gain"] == pytest.approx(0.6, rel=0.25)
    assert report.fitted_parameters["time_constant_s"] == pytest.approx(0.5, rel=0.25)


def test_two_hidden_effects_are_found_together() -> None:
    """A late tip clock and a load-pin gain/lag: neither alone explains the record (it
    still leaves located gaps), so pairs are tried and the pair is named."""
    from tests.calibration.scenarios import TWO_EFFECTS

    out = run(TWO_EFFECTS.name)
    report = out["result"].report
    assert report.decision == "named"
    assert report.named_effect == "sensor_time_offset+load_cell_transfer"
    p = report.fitted_parameters
    assert p["sensor_time_offset"]["sensor"] == "tip"
    assert p["sensor_time_offset.time_offset_s"] == pytest.approx(-0.4, abs=0.04)
    assert p["load_cell_transfer.gain"] == pytest.approx(0.6, rel=0.25)
    assert p["load_cell_transfer.time_constant_s"] == pytest.approx(0.5, rel=0.25)
    singles = {c.effect: c for c in report.candidates}
    assert singles["sensor_time_offset"].improvement_bic > report.analysis["bic_threshold"]
    assert singles["load_cell_transfer"].improvement_bic > report.analysis["bic_threshold"]
    hook = report.per_channel["hook"]
    assert hook["gap_after"] <= 0.5 * hook["gap_before"]

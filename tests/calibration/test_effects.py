"""The candidate-effect library against independent references.

Each model effect applied to the *nominal* frequency-domain twin of a simulator system
must reproduce the *truth* twin built by ``tests/sim/model_from_sim.py`` with the
simulator's own hidden effect (connector damping ratio, rope EA scale, tugger line,
extra vessel damping via ``with_extra_damping``): same connector values, same channel
transfer functions. Measurement-chain factors follow the simulator's conventions (a
clock offset delays, a load cell is ``g/(1 + iωT)``), checked on a measured record.
"""

from __future__ import annotations

import math
from datetime import UTC, datetime
from functools import partial

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as hst
from tests.calibration.scenarios import BETA_TABLE, OMEGA_TABLE, thesis_system, vessel_rao_fn
from tests.calibration.scenarios import Scenario as _Sc
from tests.sim.crane_sim import HiddenEffects, Tugger, with_extra_damping
from tests.sim.model_from_sim import model_from_sim, rao_table

from liftcast.core.calibration.effects import (
    ASSUMED_ROPE_MODULUS,
    ChannelCorrection,
    EffectError,
    ForwardState,
    apply_chain,
    body_viscous_damping,
    candidate_effects,
    chain_factors,
    chain_from_dict,
    chain_to_dict,
    combine,
    connector_damping,
    connector_groups,
    connector_stiffness,
    estimate_resonance,
    lift_object_restraint,
    load_cell_transfer,
    sensor_groups,
    sensor_time_offset,
)
from liftcast.core.channel_model import channel_transfer_functions
from liftcast.core.comparison import measured_cross_spectra
from liftcast.core.model import Attachment, Connector, RigidBody, RopeSpec, StageModel
from liftcast.core.records import Channel, LiftRecord
from liftcast.core.spectrum2d import DirectionalSpectrum

W = np.linspace(0.3, 1.6, 14)
BETA = np.array([math.radians(165.0)])


@pytest.fixture(scope="module")
def twin() -> dict:
    system = thesis_system("free-hanging")
    rao = rao_table(vessel_rao_fn(_Sc("x", "none")), OMEGA_TABLE, BETA_TABLE)
    nominal = model_from_sim(system, rao)
    return {"system": system, "rao": rao, "nominal": nominal}


def channels(model) -> list[Channel]:
    t = np.arange(0.0, 10.0, 0.2)
    z = np.zeros_like(t)
    tip = model.body("tip").cog
    load = model.body("load").cog
    out = []
    for body, point in (("tip", tip), ("load", load)):
        for j, a in enumerate("xyz"):
            out.append(Channel(f"{body}_{a}", "displacement", t, z, body=body, point=point,
                               point_frame="global", axis=np.eye(3)[j], axis_frame="global"))
    out.append(Channel("hook", "tension", t, z, connectors=("hoist",)))
    return out


def tf(model, chans, motions=None) -> np.ndarray:
    return channel_transfer_functions(model, None, chans, W, BETA, motions=motions).values


def test_connector_damping_matches_the_simulators_ratio(twin: dict) -> None:
    truth = model_from_sim(twin["system"], twin["rao"],
                           effects=HiddenEffects(hoist_damping_ratio=0.3))
    cand = connector_damping(twin["nominal"], "hoist", ("hoist",))
    state = cand.apply(ForwardState(twin["nominal"]), {"damping_fraction_critical": 0.3})
    c_fit = state.model.connector("hoist").damping
    assert c_fit == pytest.approx(truth.connector("hoist").damping, rel=1e-9)
    chans = channels(twin["nominal"])
    assert np.allclose(tf(state.model, chans), tf(truth, chans), rtol=1e-8, atol=1e-6)
    d = cand.describe({"damping_fraction_critical": 0.3})
    # 2√(k m) with m = static tension / g (thesis eq. 6.17's 'mass carried').
    k, t0 = truth.connector("hoist").stiffness, truth.connector("hoist").pretension
    assert d["critical_damping_N_s_per_m"]["hoist"] == pytest.approx(
        2 * math.sqrt(k * t0 / truth.gravity), rel=1e-12)


def test_connector_stiffness_matches_the_simulators_ea_scale(twin: dict) -> None:
    eff = HiddenEffects(hoist_ea_scale=0.7, grommet_ea_scale=0.7)
    truth = model_from_sim(twin["system"], twin["rao"], effects=eff)
    groups = connector_groups(twin["nominal"])
    assert set(groups["load_path"]) == {"hoist", "grommet0", "grommet1"}
    cand = connector_stiffness(twin["nominal"], "load_path", groups["load_path"])
    state = cand.apply(ForwardState(twin["nominal"]), {"modulus_scale": 0.7})
    for n in groups["load_path"]:
        assert state.model.connector(n).stiffness == pytest.approx(
            truth.connector(n).stiffness, rel=1e-9)
    chans = channels(twin["nominal"])
    # The truth twin sits at a (mm) different static position: transfer functions agree
    # to the geometry change.
    assert np.allclose(tf(state.model, chans), tf(truth, chans), rtol=1e-2, atol=1e-4)


def test_rope_modulus_bounds_refuse_rubber(twin: dict) -> None:
    """20–210 GPa: the thesis' 0.1 GPa (§6.3.2) lies outside every candidate's bounds."""
    cand = connector_stiffness(twin["nominal"], "hoist", ("hoist",))
    spec = cand.parameters[0]
    assert spec.lower * ASSUMED_ROPE_MODULUS == pytest.approx(20e9)
    assert spec.upper * ASSUMED_ROPE_MODULUS == pytest.approx(210e9)
    assert 0.1e9 / ASSUMED_ROPE_MODULUS < spec.lower
    d = cand.describe({"modulus_scale": 0.7})
    assert d["youngs_modulus_Pa"]["hoist"] == pytest.approx(70e9)
    assert d["assumed_nominal_modulus"] == ["hoist"]
    # A rope given by its own modulus scales from it, within 20–210 GPa.
    rope = Connector("hoist", Attachment("tip"), Attachment("block"),
                     rope=RopeSpec(0.0617, 80, youngs_modulus=70e9), pretension=1.0)
    model = twin["nominal"].__class__(
        twin["nominal"].name, twin["nominal"].bodies,
        tuple(rope if c.name == "hoist" else c for c in twin["nominal"].connectors))
    c2 = connector_stiffness(model, "hoist", ("hoist",))
    assert c2.parameters[0].lower * 70e9 == pytest.approx(20e9)
    assert c2.parameters[0].upper * 70e9 == pytest.approx(210e9)
    s2 = c2.apply(ForwardState(model), {"modulus_scale": 1.5})
    assert s2.model.connector("hoist").rope.youngs_modulus == pytest.approx(105e9)


def test_restraint_matches_the_simulators_tugger(twin: dict) -> None:
    cog = tuple(float(x) for x in twin["system"].load_cog)
    tug = Tugger("tug_x", cog, (1.0, 0.0, 0.0), 3e5, 1e5)
    truth = model_from_sim(twin["system"], twin["rao"], effects=HiddenEffects(tuggers=(tug,)))
    nominal = twin["nominal"]
    load = nominal.body("load")
    cand = lift_object_restraint(nominal, "load", "vessel", "x",
                                 point=load.cog + (np.asarray(cog) - np.asarray(
                                     twin["system"].load_cog)))
    state = cand.apply(ForwardState(nominal), {"stiffness_N_per_m": 3e5,
                                               "damping_N_s_per_m": 1e5})
    chans = channels(nominal)
    # Equal but for the hook load: the twin anchors its stand-in line at the tugger's
    # rest height, 0.19 m above the sagged load, so its line tilts 1° (the simulator's
    # force is exactly horizontal, as the candidate's).
    fit, ref = tf(state.model, chans), tf(truth, chans)
    assert np.allclose(fit[..., :6], ref[..., :6], rtol=1e-3, atol=1e-6)
    hook_err = np.abs(fit[..., 6] - ref[..., 6]) / np.abs(ref[..., 6]).max()
    assert hook_err.max() < 0.02
    # The candidate finder picks the same object and an anchor moving with the vessel.
    found = [c for c in candidate_effects(nominal, chans, effects=["lift_object_restraint"])]
    assert {c.variant for c in found} == {"x", "y", "xy"}
    assert found[0].targets["object"] == "load"


def test_body_damping_of_a_prescribed_vessel_matches_with_extra_damping(twin: dict) -> None:
    modifier = partial(with_extra_damping, dof=2, natural_period=20.0, zeta_base=0.1,
                       zeta_extra=0.1)
    truth = model_from_sim(twin["system"], twin["rao"],
                           effects=HiddenEffects(vessel_rao_modifier=modifier))
    cand = body_viscous_damping(twin["nominal"], "vessel", "heave")
    # The resonance is estimated from the RAO table itself.
    assert cand.targets["natural_period_s"] == pytest.approx(20.0, rel=0.01)
    assert cand.targets["nominal_damping_fraction_critical"] == pytest.approx(0.1, rel=0.03)
    state = cand.apply(ForwardState(twin["nominal"]), {"damping_fraction_critical": 0.1})
    # Both prescribed bodies driven by the vessel RAO (vessel and crane tip) changed.
    assert state.model.body("tip").motion.rao is state.model.body("vessel").motion.rao
    w = np.linspace(0.2, 0.5, 16)
    fit = channel_transfer_functions(state.model, None, channels(twin["nominal"]), w, BETA)
    ref = channel_transfer_functions(truth, None, channels(twin["nominal"]), w, BETA)
    i = fit.names.index("tip_z")
    assert np.allclose(fit.values[:, 0, i], ref.values[:, 0, i], rtol=0.02)
    with pytest.raises(EffectError, match="dof"):
        body_viscous_damping(twin["nominal"], "vessel", "yaw")


@settings(max_examples=25, deadline=None)
@given(wn=hst.floats(0.2, 1.2), zeta=hst.floats(0.02, 0.2), a=hst.floats(-0.2, 0.2),
       phase=hst.floats(-3.0, 3.0))
def test_resonance_estimate_recovers_a_one_dof_oscillator(wn: float, zeta: float, a: float,
                                                          phase: float) -> None:
    w = np.linspace(0.05, 3.0, 600)
    numerator = (1.0 + a * w) * np.exp(1j * phase) * wn**2
    h = numerator / (wn**2 - w**2 + 2j * zeta * wn * w)
    res = estimate_resonance(w, h)
    assert res is not None
    assert res.omega_n == pytest.approx(wn, rel=2e-3)
    assert res.zeta == pytest.approx(zeta, rel=2e-2)


def test_no_resonance_no_estimate() -> None:
    w = np.linspace(0.1, 2.0, 100)
    assert estimate_resonance(w, 1.0 / (1 + 1j * w)) is None


def _record(tau: float) -> LiftRecord:
    t = np.arange(0.0, 1200.0, 0.2)
    rng = np.random.default_rng(0)
    x = np.convolve(rng.normal(size=t.size + 50), np.ones(8) / 8, mode="same")[:t.size]
    chans = (Channel("a", "displacement", t, x, body="b", axis=np.array([0, 0, 1.0])),
             Channel("b", "displacement", t + tau, x, body="b", axis=np.array([0, 0, 1.0])))
    spec = DirectionalSpectrum(np.array([0.1, 3.0]), np.array([0.0]), np.ones((2, 1)))
    return LiftRecord("r", "", datetime(2024, 1, 1, tzinfo=UTC), chans, spec, 0.0)


def test_clock_offset_factor_is_the_delay_a_late_clock_makes() -> None:
    """Time stamps late by τ (the simulator's clock offset) read x(t − τ): e^{−iωτ}."""
    tau = 0.6
    ms = measured_cross_spectra(_record(tau), band_rad_s=(0.3, 2.0), nperseg=512)
    phase = np.angle(ms.G[:, 1, 0])  # G_ij = E[X_i conj(X_j)]: b relative to a
    cand = sensor_time_offset("b", ("b",))
    state = cand.apply(ForwardState(None), {"time_offset_s": tau})  # type: ignore[arg-type]
    f = chain_factors(state.chain, ("a", "b"), ms.omega)
    assert np.allclose(np.angle(f[:, 1]), -ms.omega * tau, atol=1e-12)
    assert np.allclose(phase, np.angle(f[:, 1] * np.conj(f[:, 0])), atol=0.05)


def test_load_cell_factor_and_chain_round_trip() -> None:
    cand = load_cell_transfer("hook")
    state = cand.apply(ForwardState(None), {"gain": 0.6, "time_constant_s": 0.5})  # type: ignore[arg-type]
    w = np.array([0.5, 1.0, 2.0])
    f = chain_factors(state.chain, ("x", "hook"), w)
    assert np.allclose(f[:, 0], 1.0)
    assert np.allclose(f[:, 1], 0.6 / (1 + 0.5j * w))
    again = chain_from_dict(chain_to_dict(state.chain))
    assert np.allclose(chain_factors(again, ("hook",), w)[:, 0], f[:, 1])
    both = ChannelCorrection(gain=2.0, lags=(1.0,), time_offset=0.1).combine(
        ChannelCorrection(gain=0.5, lags=(2.0,)))
    assert np.allclose(both.factor(w), np.exp(-0.1j * w) / ((1 + 1j * w) * (1 + 2j * w)))


def test_chain_applies_to_channel_transfer_functions(twin: dict) -> None:
    chans = channels(twin["nominal"])
    raos = channel_transfer_functions(twin["nominal"], None, chans, W, BETA)
    chain = {"hook": ChannelCorrection(gain=0.5, lags=(0.2,))}
    out = apply_chain(raos, chain)
    i = raos.names.index("hook")
    assert np.allclose(out.values[:, :, i], raos.values[:, :, i] * (0.5 / (1 + 0.2j * W))[:, None])
    j = raos.names.index("tip_z")
    assert np.allclose(out.values[:, :, j], raos.values[:, :, j])


def test_candidates_of_the_sim_twin(twin: dict) -> None:
    nominal = twin["nominal"]
    chans = channels(nominal)
    cands = candidate_effects(nominal, chans)
    labels = {c.label for c in cands}
    assert "connector_damping[load_path]" in labels
    assert "connector_stiffness[hoist]" in labels
    # Support, dampers, fixed-direction springs are not rope.
    assert not any("swing_damper" in c.variant for c in cands)
    # One vessel (the crane tip shares its RAO), heave/roll/pitch.
    bodies = {c.variant for c in cands if c.effect == "body_viscous_damping"}
    assert bodies <= {"vessel.heave", "vessel.roll", "vessel.pitch"} and bodies
    sensors = {c.variant for c in cands if c.effect == "sensor_time_offset"}
    assert sensors == {"tip", "load", "hook"}
    assert sensor_groups(chans)["load"] == ("load_x", "load_y", "load_z")
    with pytest.raises(EffectError, match="unknown effect"):
        candidate_effects(nominal, chans, effects=["wire_rot"])


def test_two_effects_combine() -> None:
    a = sensor_time_offset("tip", ("tip_z",))
    b = load_cell_transfer("hook")
    ab = combine(a, b)
    assert ab.effect == "sensor_time_offset+load_cell_transfer"
    assert [p.name for p in ab.parameters] == ["sensor_time_offset.time_offset_s",
                                              "load_cell_transfer.gain",
                                              "load_cell_transfer.time_constant_s"]
    state = ab.apply(ForwardState(None), {  # type: ignore[arg-type]
        "sensor_time_offset.time_offset_s": 0.2, "load_cell_transfer.gain": 0.5,
        "load_cell_transfer.time_constant_s": 0.1})
    assert state.chain["tip_z"].time_offset == 0.2
    assert state.chain["hook"].gain == 0.5
    assert ab.null is not None and ab.null["load_cell_transfer.gain"] == 1.0


def test_body_damping_of_a_floating_vessel_raises_its_modal_damping() -> None:
    """Floating body: ``B_33 += ζ·2√(C_33 (M + A_33))``; the heave mode's damping ratio
    (an independent estimate, ``core.modes``) rises by about ζ."""
    from liftcast.core.modes import natural_modes
    from liftcast.io.capytaine_nc import read_capytaine_nc
    from liftcast.io.model_json import read_model_json
    from liftcast.services.seed import data_dir

    model = read_model_json(data_dir() / "models" / "demo-free-hanging.json")
    hydro = {"sscv_single": read_capytaine_nc(data_dir() / "hydro" / "sscv_single.nc",
                                              checks="off")}
    cand = body_viscous_damping(model, "sscv", "heave", hydro=hydro)
    before = model.body("sscv").extra_damping
    state = cand.apply(ForwardState(model), {"damping_fraction_critical": 0.1})
    after = state.model.body("sscv").extra_damping
    crit = cand.describe({"damping_fraction_critical": 0.1})["critical_damping_N_s_per_m"]
    base = 0.0 if before is None else before[2, 2]
    assert after[2, 2] == pytest.approx(base + 0.1 * crit, rel=1e-12)

    def heave_zeta(m) -> float:
        modes = natural_modes(m, hydro)
        j = modes.dof_labels.index("sscv.heave")
        i = int(np.argmax(np.abs(modes.shapes[:, j]) * (modes.omega > 0)))
        return float(modes.damping_ratio[i])

    assert heave_zeta(state.model) - heave_zeta(model) == pytest.approx(0.1, rel=0.2)


def test_a_named_motion_rao_is_embedded_when_changed(twin: dict) -> None:
    from dataclasses import replace as dc_replace

    from liftcast.core.calibration.effects import embed_motions
    from liftcast.core.model import PrescribedMotion

    nominal = twin["nominal"]
    bodies = tuple(dc_replace(b, motion=PrescribedMotion("vessel_rao", b.motion.placement))
                   if b.kind == "prescribed" and b.name in ("vessel", "tip") else b
                   for b in nominal.bodies)
    model = dc_replace(nominal, bodies=bodies)
    motions = {"vessel_rao": twin["rao"]}
    cand = body_viscous_damping(model, "vessel", "heave", motions=motions)
    state = cand.apply(ForwardState(model, motions), {"damping_fraction_critical": 0.1})
    assert state.motions["vessel_rao"] is not twin["rao"]
    stored = embed_motions(state, motions)
    table = stored.body("vessel").motion.rao
    assert table is state.motions["vessel_rao"]
    assert np.abs(table.values[:, :, 2]).max() < np.abs(twin["rao"].values[:, :, 2]).max()
    assert embed_motions(ForwardState(model, motions), motions).body("vessel").motion.rao == (
        "vessel_rao")


def test_highpass_correction_is_the_butterworth_an_mru_runs() -> None:
    """``B(ω/ω_c)``: −3 dB and a 90° lead at the corner, (ω/ω_c)² gain far below it, 1
    far above; it matches scipy's causal digital Butterworth (what the simulator and an
    MRU run) well below Nyquist, and survives the JSON round trip of a chain."""
    import scipy.signal as ss

    wc = 2 * np.pi / 20.0
    corr = ChannelCorrection(highpass=(wc,))
    at = corr.factor([wc])[0]
    assert abs(at) == pytest.approx(1 / np.sqrt(2), rel=1e-12)
    assert np.angle(at) == pytest.approx(np.pi / 2, rel=1e-12)
    assert abs(corr.factor([wc / 100])[0]) == pytest.approx(1e-4, rel=1e-3)
    assert abs(corr.factor([wc * 100])[0]) == pytest.approx(1.0, rel=1e-3)
    fs = 20.0
    sos = ss.butter(2, wc / (2 * np.pi), btype="highpass", fs=fs, output="sos")
    w = np.linspace(0.05, 3.0, 40)
    _, h = ss.sosfreqz(sos, worN=w / (2 * np.pi), fs=fs)
    np.testing.assert_allclose(corr.factor(w), h, atol=2e-3)
    chain = {"tip_z": corr.combine(ChannelCorrection(time_offset=0.3))}
    back = chain_from_dict(chain_to_dict(chain))
    np.testing.assert_allclose(back["tip_z"].factor(w), chain["tip_z"].factor(w), rtol=1e-15)


def test_highpass_candidates_cover_position_and_velocity_channels_only() -> None:
    from liftcast.core.calibration.effects import sensor_highpass
    from liftcast.core.records import Channel

    t = np.arange(3.0)
    chans = [Channel(f"mru_{k}", k, t, np.zeros(3), body="vessel", point=np.zeros(3),
                     axis=np.array([0.0, 0.0, 1.0]))
             for k in ("displacement", "velocity", "acceleration", "angle")]
    model = StageModel("m", (RigidBody("vessel", 1e6, np.zeros(3),
                                       radii_of_gyration=np.ones(3)),))
    cand = sensor_highpass("mru", ["mru_displacement", "mru_velocity"])
    state = cand.apply(ForwardState(model), {"corner_frequency_rad_s": 0.3})
    assert set(state.chain) == {"mru_displacement", "mru_velocity"}
    found = candidate_effects(model, chans, effects=["sensor_highpass"])
    assert [c.targets["channels"] for c in found] == [["mru_displacement", "mru_velocity"]]

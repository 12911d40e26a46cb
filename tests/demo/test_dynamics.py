"""Natural modes and RAOs of the demo stage models with the shipped hydrodynamic data.

Checks against the thesis (§5.2.1 block pendulum, §6.2.2 topsides heave and boom pitch
at 70 GPa), against closed forms evaluated on the demo's own geometry (simple pendulum,
the thesis' 2-DoF crane model eq. 6.4) and plausibility of the SSCV's periods.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from liftcast.core.assembly import StaticSolution, connector_geometry
from liftcast.core.hydro import HydroDatabase
from liftcast.core.model import StageModel
from liftcast.core.modes import ModeSet, natural_modes
from liftcast.core.solver import RAOSet, solve_rao
from liftcast.demo import thesis_lift as tl

STAGES = tl.STAGES
HEADINGS = np.deg2rad([0.0, 45.0, 90.0, 135.0, 180.0])


@pytest.fixture(scope="module")
def modes(models: dict[str, StageModel],
          hydro_symmetric: dict[str, HydroDatabase]) -> dict[str, ModeSet]:
    return {s: natural_modes(models[s], hydro_symmetric) for s in STAGES}


@pytest.fixture(scope="module")
def raos(models: dict[str, StageModel], hydro: dict[str, HydroDatabase]) -> dict[str, RAOSet]:
    return {s: solve_rao(models[s], hydro, beta=HEADINGS) for s in STAGES}


def energy_shares(model: StageModel, modes: ModeSet) -> np.ndarray:
    """(nm, n) share of each dof in a mode's structural kinetic energy ``φᵢ (M φ)ᵢ``."""
    blocks = {b.name: b.mass_matrix_global() for b in model.bodies if b.kind != "prescribed"}
    names = list(dict.fromkeys(lab.split(".")[0] for lab in modes.dof_labels))
    mass = np.zeros((6 * len(names),) * 2)
    for k, n in enumerate(names):
        mass[6 * k:6 * k + 6, 6 * k:6 * k + 6] = blocks[n]
    e = modes.shapes * (modes.shapes @ mass)
    return e / np.sum(e, axis=1, keepdims=True)


def share(model: StageModel, modes: ModeSet, dofs: list[str]) -> np.ndarray:
    e = energy_shares(model, modes)
    cols = [modes.dof_labels.index(d) for d in dofs]
    return e[:, cols].sum(axis=1)


def two_dof_crane(model: StageModel, st: StaticSolution, side: str, *,
                  suspension_arm: float | None = None,
                  suspension_length: float | None = None) -> tuple[float, float]:
    """Thesis eq. 6.4 (2-DoF crane: topsides heave z, boom pitch θ) on the model's geometry:
    arms about the pin of the hoist (a) and suspension (b) lines, k_fall = hoist in series
    with the grommets' vertical stiffness, J about the hinge, M the crane's share.
    ``suspension_arm``/``suspension_length`` [m] replace the suspension's b and length
    (its stiffness scales as 1/length)."""
    boom = model.body(f"{side}_boom")
    hinge, pin = boom.point("hinge"), boom.rotation[:, 1]
    hoist = connector_geometry(model, model.connector(f"{side}_hoist"))
    susp = connector_geometry(model, model.connector(f"{side}_suspension"))
    a = abs(np.cross(hoist.point_a - hinge, hoist.e) @ pin)
    b = abs(np.cross(susp.point_b - hinge, susp.e) @ pin) if suspension_arm is None \
        else suspension_arm
    k_grommets = sum(st.axial_stiffness[f"{side}_grommet_{i}"] * connector_geometry(
        model, model.connector(f"{side}_grommet_{i}")).e[2] ** 2 for i in (1, 2))
    k_fall = 1.0 / (1.0 / st.axial_stiffness[hoist.name] + 1.0 / k_grommets)
    k_susp = st.axial_stiffness[susp.name]
    if suspension_length is not None:
        k_susp *= susp.distance / suspension_length
    j = boom.inertia_local()[1, 1] + boom.mass * float(np.sum((boom.cog - hinge) ** 2))
    m = st.tensions[hoist.name] / model.gravity - model.body(f"{side}_block").mass
    cmg = math.hypot(*(boom.cog - hinge)[:2]) * boom.mass * model.gravity
    qa = m * j
    qb = -(m * (a * a * k_fall + b * b * k_susp - cmg) + j * k_fall)
    qc = k_fall * (b * b * k_susp - cmg)
    root = math.sqrt(qb * qb - 4 * qa * qc)
    return math.sqrt((-qb - root) / (2 * qa)), math.sqrt((-qb + root) / (2 * qa))


def test_demo_suspension_has_the_arm_and_length_of_tables_6_1_and_6_3(
        models: dict[str, StageModel]) -> None:
    """The demo's A-frame tops give each boom suspension Table 6.3's length (72.4 m) and
    Table 6.1's arm about the boom pin (44.3 m), in the boom's vertical plane, behind the
    pin; the boom's own points stay Table 3.2's."""
    m = models["free-hanging"]
    for side in ("sb", "ps"):
        boom = m.body(f"{side}_boom")
        hinge, pin = boom.point("hinge"), boom.rotation[:, 1]
        susp = connector_geometry(m, m.connector(f"{side}_suspension"))
        assert susp.distance == pytest.approx(72.4, abs=1e-9)
        # The pin axis is Table 3.2's rotation (160°), the boom's plane the points' (20.0°
        # off x): they agree to ~5e-5 rad, i.e. 2 mm at the A-frame.
        assert abs(np.cross(susp.point_b - hinge, susp.e) @ pin) == pytest.approx(44.3, abs=1e-5)
        np.testing.assert_allclose(susp.point_b, tl.BOOM_POINTS[side]["suspension"])
        fall = boom.point("main_fall") - hinge
        to_top = susp.point_a - hinge
        assert abs(to_top @ pin) < 5e-3                    # in the boom's vertical plane
        assert to_top[:2] @ fall[:2] < 0.0                 # behind the pin
        assert susp.point_a[2] > hinge[2]


def test_free_hanging_rigging_modes_against_the_2dof_model_and_the_thesis(
        models: dict[str, StageModel], statics: dict[str, StaticSolution],
        modes: dict[str, ModeSet], ref: dict[str, Any]) -> None:
    """The topsides' vertical rigging modes (heave with the SB or PS crane leading) and the
    boom pitch modes agree with eq. 6.4 on the demo geometry to 5 % (eq. 6.4 hangs each
    crane's static share; in the model the topsides' roll couples the cranes), and with the thesis'
    Liftdyn model (§6.2.2: topsides heave ≈ 4.2, boom pitch ≈ 9.7 rad/s at 70 GPa) to 13 %
    and 3 %. The topsides modes sit between the thesis' full model (4.2) and its 2-DoF
    cross-check (3.42 rad/s at 70 GPa): the demo's are full-model modes on the 2-DoF
    geometry (Table 6.1's arm). With Tables 3.1-3.2's suspension (arm 75.5 m, 62.1 m long)
    the same 2-DoF model gives 5.3-5.7 and 11.9-12.1 rad/s, 25 % above the thesis.
    """
    m, st, ms = models["free-hanging"], statics["free-hanging"], modes["free-hanging"]
    vertical = share(m, ms, ["topsides.heave", "topsides.roll"])
    rigging = np.flatnonzero((ms.omega > 2.0) & (ms.omega < 8.0) & (vertical > 0.3))
    boom_pitch = np.flatnonzero((ms.omega > 8.0) & (ms.omega < 20.0))
    assert rigging.size == 2 and boom_pitch.size == 2
    model_low = sorted(two_dof_crane(m, st, side)[0] for side in ("sb", "ps"))
    model_high = sorted(two_dof_crane(m, st, side)[1] for side in ("sb", "ps"))
    np.testing.assert_allclose(ms.omega[rigging], model_low, rtol=0.05)
    np.testing.assert_allclose(ms.omega[boom_pitch], model_high, rtol=0.05)
    thesis = ref["section_6_2_2"]
    heave, pitch = thesis["topsides_heave_rad_s"], thesis["boom_pitch_rad_s"]
    np.testing.assert_allclose(ms.omega[rigging], heave, rtol=0.13)
    np.testing.assert_allclose(ms.omega[boom_pitch], pitch, rtol=0.03)
    for side in ("sb", "ps"):
        low, high = two_dof_crane(m, st, side, suspension_arm=75.5,
                                  suspension_length=62.1)
        assert 1.2 < low / heave < 1.4 and 1.2 < high / pitch < 1.3


def test_free_floating_block_pendulum(models: dict[str, StageModel],
                                      modes: dict[str, ModeSet], ref: dict[str, Any]) -> None:
    """§5.2.1: hook-load peaks at 0.40–0.45 rad/s are the blocks' pendulum modes. The
    blocks hang on the hoists only (grommets slack): √(g/L) to 2 %, L = axle − block."""
    m, ms = models["free-floating"], modes["free-floating"]
    lo, hi = ref["section_5_2_1"]["pendulum_rad_s"]
    for side in ("sb", "ps"):
        swing = share(m, ms, [f"{side}_block.surge", f"{side}_block.sway"])
        found = ms.omega[(swing > 0.5) & (ms.omega > 0.2) & (ms.omega < 1.0)]
        assert found.size == 2  # fore-aft and sideways
        geo = connector_geometry(m, m.connector(f"{side}_hoist"))
        np.testing.assert_allclose(found, math.sqrt(m.gravity / geo.distance), rtol=0.02)
        assert np.all((found > 0.92 * lo) & (found < hi))


def _vessel_mode(m: StageModel, ms: ModeSet, dof: str) -> float:
    s = share(m, ms, [f"sscv.{dof}"])
    return float(ms.omega[int(np.argmax(np.where(ms.omega > 0.05, s, 0.0)))])


def test_sscv_heave_roll_pitch_periods_are_those_of_a_large_semi(
        models: dict[str, StageModel], modes: dict[str, ModeSet]) -> None:
    """Free-floating: heave ≈ 22 s, roll ≈ 48 s, pitch ≈ 61 s (the bare demo hull, hydro
    README: 21.6, 42, 55 s; booms and blocks raise the CoG). Large semi-submersibles have
    heave beyond 20 s and roll/pitch 40–80 s, all above the wave periods."""
    m, ms = models["free-floating"], modes["free-floating"]
    periods = {d: 2 * math.pi / _vessel_mode(m, ms, d) for d in ("heave", "roll", "pitch")}
    assert 19.0 < periods["heave"] < 25.0
    assert 40.0 < periods["roll"] < 60.0
    assert 50.0 < periods["pitch"] < 75.0
    assert periods["heave"] < periods["roll"] < periods["pitch"]


@pytest.mark.parametrize("stage", ["free-floating", "free-hanging"])
def test_mooring_springs_give_horizontal_periods_of_100_to_200_s(
        stage: str, models: dict[str, StageModel], modes: dict[str, ModeSet]) -> None:
    m, ms = models[stage], modes[stage]
    floating = [b.name for b in m.bodies if b.kind == "floating"]
    for name in floating:
        for dof in ("surge", "sway", "yaw"):
            s = share(m, ms, [f"{name}.{dof}"])
            w = ms.omega[int(np.argmax(np.where(ms.omega > 1e-3, s, 0.0)))]
            assert 100.0 < 2 * math.pi / w < 200.0, (name, dof, 2 * math.pi / w)


# -- RAOs --------------------------------------------------------------------------------
@pytest.mark.parametrize("stage", STAGES)
def test_raos_are_finite_and_heave_goes_to_one_in_long_waves(
        stage: str, raos: dict[str, RAOSet], models: dict[str, StageModel]) -> None:
    r = raos[stage]
    assert r.values.shape == (36, HEADINGS.size, len(models[stage].responses))
    assert np.all(np.isfinite(r.values))
    heave = np.abs(r.sel("sscv_heave"))
    # 0.1 rad/s (63 s, λ ≈ 1.7 km at 76 m): the SSCV follows the surface; its heave
    # period (22 s) adds a few % of dynamic amplification
    np.testing.assert_allclose(heave[0], 1.0, atol=0.08)
    assert np.all(heave[-1] < 0.05)  # 2 rad/s: far above the heave resonance


@pytest.mark.parametrize("stage", STAGES)
def test_static_parts_of_the_responses_are_the_statics(
        stage: str, raos: dict[str, RAOSet], statics: dict[str, StaticSolution]) -> None:
    r, st = raos[stage], statics[stage]
    for side in ("sb", "ps"):
        assert r.static[r.index(f"hook_load_{side}")] == pytest.approx(
            st.tensions[f"{side}_hoist"], rel=1e-12)
    assert r.static[r.index("sscv_heave")] == 0.0


def test_free_hanging_topsides_follows_the_boom_tips_in_long_waves(
        models: dict[str, StageModel], raos: dict[str, RAOSet]) -> None:
    """Quasi-statically the vertical rigging is rigid: the topsides CoG heaves like the
    two boom tips interpolated at its y (lever rule), to 3 %."""
    m, r = models["free-hanging"], raos["free-hanging"]
    y = m.body("topsides").cog[1]
    y_sb, y_ps = (m.body(f"{s}_boom").point("main_fall")[1] for s in ("sb", "ps"))
    w_sb = (y_ps - y) / (y_ps - y_sb)
    tips = w_sb * r.sel("sb_main_fall_heave")[0] + (1 - w_sb) * r.sel("ps_main_fall_heave")[0]
    top = r.sel("topsides_heave")[0]
    np.testing.assert_allclose(np.abs(top - tips), 0.0, atol=0.03 * np.abs(tips).max())


def test_port_starboard_symmetry_of_head_seas(raos: dict[str, RAOSet]) -> None:
    """Head and following seas excite sway and roll only through the small asymmetry of
    the loads (SB 57 %, PS 43 %): far less than beam seas."""
    r = raos["free-hanging"]
    wave = slice(8, 25)  # 0.3–0.8 rad/s
    for name in ("sscv_roll", "sscv_sway"):
        a = np.abs(r.sel(name))[wave]
        assert a[:, 4].max() < 0.2 * a[:, 2].max()  # 180° against 90°
        assert a[:, 0].max() < 0.2 * a[:, 2].max()  # 0° against 90°


def test_relative_motion_of_the_legs_on_the_jacket_is_their_bearing_compression(
        raos: dict[str, RAOSet], models: dict[str, StageModel]) -> None:
    """Set-down: a leg on the jacket moves by its bearing's compression, F/k (mm); free-
    hanging over it, by about the topsides' heave (decimetres to metres per metre)."""
    sd, fh = raos["set-down"], raos["free-hanging"]
    k = tl.JACKET_BEARING_STIFFNESS[0]
    for leg in tl.LEGS:
        rel = np.abs(sd.sel(f"leg_{leg}_jacket_relative_heave"))
        force = np.abs(sd.sel(f"jacket_bearing_{leg}_force"))
        np.testing.assert_allclose(rel, force / k, rtol=0.05, atol=1e-4)
        assert rel.max() < 0.02
        assert np.abs(fh.sel(f"leg_{leg}_jacket_relative_heave"))[10:20].max() > 0.3


def test_slack_grommets_leave_the_hooks_with_the_blocks_only(raos: dict[str, RAOSet]) -> None:
    """Free-floating hook loads vary by the block's inertia only: two orders of magnitude
    below lift-off, where the hooks are coupled to the barge."""
    ff, lo = raos["free-floating"], raos["lift-off"]
    wave = slice(8, 25)
    for side in ("sb", "ps"):
        name = f"hook_load_{side}"
        assert np.abs(ff.sel(name))[wave].max() < 0.02 * np.abs(lo.sel(name))[wave].max()

"""The four shipped demo stage models: files, statics and static balance.

Static checks are independent of the solver's internals: they use the weights, the
connector lines' geometry and lever arms about the boom pins, and the equilibrium of
the whole system (weights against buoyancy and bearing reactions).
"""

from __future__ import annotations

import json
import logging
import math

import numpy as np
import pytest
from scripts.make_demo_models import demo_documents, documents_close, main

from liftcast.core.assembly import StaticSolution, assemble, connector_geometry
from liftcast.core.constants import RHO_SEAWATER, TONNE, G
from liftcast.core.hydro import HydroDatabase
from liftcast.core.model import StageModel
from liftcast.demo import thesis_lift as tl
from liftcast.io.model_json import model_to_dict, read_model_json
from tests.demo.conftest import DATA

STAGES = tl.STAGES


def _weight(model: StageModel, name: str) -> float:
    return model.body(name).mass * model.gravity


# -- files ------------------------------------------------------------------------------
@pytest.mark.parametrize("stage", STAGES)
def test_shipped_file_loads_round_trips_and_is_up_to_date(stage: str,
                                                          models: dict[str, StageModel]) -> None:
    path = DATA / "models" / f"{tl.model_name(stage)}.json"
    doc = json.loads(path.read_text(encoding="utf-8"))
    model = read_model_json(path)
    assert model.name == tl.model_name(stage) and model.water_depth == 76.0
    assert documents_close(model_to_dict(model), doc) is None  # JSON → model → JSON
    assert documents_close(doc, model_to_dict(models[stage])) is None  # file = fresh build
    assert read_model_json(model_to_dict(model)).body_names == models[stage].body_names


def test_check_mode_reports_up_to_date_and_detects_a_stale_file(tmp_path, capsys) -> None:
    assert main(["--check"]) == 0
    for rel, doc in demo_documents().items():
        target = tmp_path / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text(json.dumps(doc), encoding="utf-8")
    assert main(["--check", "--data", str(tmp_path)]) == 0
    stale = tmp_path / "models" / "demo-lift-off.json"
    doc = json.loads(stale.read_text())
    doc["bodies"][0]["mass_kg"] *= 1.001
    stale.write_text(json.dumps(doc))
    assert main(["--check", "--data", str(tmp_path)]) == 1
    assert "demo-lift-off.json: $.bodies[0].mass_kg" in capsys.readouterr().out


def test_stage_contents(models: dict[str, StageModel]) -> None:
    """Bodies and connectors per stage as thesis §3.3.4 / Table 3.7 describe them."""
    common = {"sscv", "sb_boom", "ps_boom", "sb_block", "ps_block", "topsides"}
    for stage in STAGES:
        m = models[stage]
        extra = {"barge"} if stage in ("free-floating", "lift-off") else set()
        assert set(m.body_names) == common | extra
        hydro = {b.hydro.database for b in m.bodies if b.hydro is not None}
        assert hydro == {tl.STAGE_HYDRO[stage]}
        grommets = [c for c in m.connectors if "grommet" in c.name]
        assert len(grommets) == 4
        assert all(c.slack for c in grommets) == (stage == "free-floating")
        assert not any(c.slack for c in m.connectors if "grommet" not in c.name)
    assert {h.name for h in models["free-floating"].hinges} == {
        "sb_boom_pin", "ps_boom_pin", "seafastening"}
    assert any(c.a.body is None or c.b.body is None for c in models["set-down"].connectors)


REQUIRED_RESPONSES = (
    "hook_load_sb", "hook_load_ps", "sb_block_heave", "ps_block_heave",
    "sb_main_fall_heave", "topsides_heave", "topsides_roll", "s1_z", "s2_z", "s4_z",
    "s1_local_heave_acceleration", "s2_local_heave_acceleration", "sscv_heave", "sscv_roll",
    "sscv_pitch", "sscv_yaw",
)


def test_responses(models: dict[str, StageModel]) -> None:
    for stage in STAGES:
        names = {r.name for r in models[stage].responses}
        assert set(REQUIRED_RESPONSES) <= names
        if stage != "free-floating":
            assert {f"{s}_grommet_{i}_tension" for s in ("sb", "ps") for i in (1, 2)} <= names
    assert "leg_sb_1_jacket_relative_heave" in {r.name for r in models["set-down"].responses}
    assert "leg_sb_1_jacket_relative_heave" in {
        r.name for r in models["free-hanging"].responses}
    # the sensors sit where Table 4.2 puts them (local axes of their bodies)
    fh = models["free-hanging"]
    top = fh.body("topsides")
    np.testing.assert_allclose(top.point("s1") - top.cog, top.rotation @ np.array(tl.S1_LOCAL),
                               atol=1e-12)
    boom = fh.body("sb_boom")
    np.testing.assert_allclose(boom.rotation.T @ (boom.point("s2") - boom.point("hinge")),
                               tl.S2_LOCAL, atol=1e-12)
    # S2 is "very near the main fall axle" (§4.2.1)
    assert np.linalg.norm(boom.point("s2") - boom.point("main_fall")) < 3.0


# -- statics ----------------------------------------------------------------------------
def _pin_arm(model: StageModel, side: str, point: np.ndarray, direction: np.ndarray) -> float:
    """Moment arm [m] of a unit force along ``direction`` at ``point`` about the boom pin."""
    boom = model.body(f"{side}_boom")
    axis = boom.rotation[:, 1]
    return float(np.cross(point - boom.point("hinge"), direction) @ axis)


@pytest.mark.parametrize("stage", STAGES)
def test_boom_suspension_balances_the_boom_about_its_pin(
        stage: str, models: dict[str, StageModel], statics: dict[str, StaticSolution]) -> None:
    m, st = models[stage], statics[stage]
    down = np.array([0.0, 0.0, -1.0])
    for side in ("sb", "ps"):
        boom = m.body(f"{side}_boom")
        hoist = connector_geometry(m, m.connector(f"{side}_hoist"))
        susp = connector_geometry(m, m.connector(f"{side}_suspension"))
        moment = (_weight(m, boom.name) * _pin_arm(m, side, boom.cog, down)
                  + st.tensions[hoist.name] * _pin_arm(m, side, hoist.point_a, hoist.e))
        expected = -moment / _pin_arm(m, side, susp.point_b, -susp.e)
        assert st.tensions[susp.name] == pytest.approx(expected, rel=1e-6)
        assert st.tensions[susp.name] > 0


def test_free_floating_hoists_carry_the_blocks(models, statics) -> None:
    m, st = models["free-floating"], statics["free-floating"]
    for side in ("sb", "ps"):
        assert st.tensions[f"{side}_hoist"] == pytest.approx(_weight(m, f"{side}_block"),
                                                             rel=1e-9)


def test_free_hanging_share_follows_the_lever_rule(models, statics) -> None:
    """All rigging hangs vertically: each crane carries its block plus the topsides' share
    from moments about the line through the lift points' x axis."""
    m, st = models["free-hanging"], statics["free-hanging"]
    w = _weight(m, "topsides")
    y_g = m.body("topsides").cog[1]
    y_sb, y_ps = (m.body("topsides").point(f"{s}_lp1")[1] for s in ("sb", "ps"))
    share = {"sb": w * (y_ps - y_g) / (y_ps - y_sb), "ps": w * (y_g - y_sb) / (y_ps - y_sb)}
    for side in ("sb", "ps"):
        assert st.tensions[f"{side}_hoist"] == pytest.approx(
            share[side] + _weight(m, f"{side}_block"), rel=1e-7)
        for i in (1, 2):
            geo = connector_geometry(m, m.connector(f"{side}_grommet_{i}"))
            # vertical component of each of the pair carries half the crane's share
            assert st.tensions[geo.name] * abs(geo.e[2]) == pytest.approx(share[side] / 2,
                                                                          rel=1e-7)
    assert share["ps"] / share["sb"] == pytest.approx(0.740, abs=1e-3)
    assert st.hook_load(["sb_hoist", "ps_hoist"], G) / TONNE == pytest.approx(
        tl.TOPSIDES_MASS_T + 2 * tl.BLOCK_MASS_T, rel=1e-7)


@pytest.mark.parametrize("stage, bearings", [("lift-off", "barge"), ("set-down", "jacket")])
def test_partial_hook_loads_and_bearing_reactions(stage, bearings, models, statics) -> None:
    """§3.3.4: the measured mean hook loads (net of the block) are on the hooks; the
    grillage or jacket carries the rest of the topsides, in compression on every leg."""
    m, st = models[stage], statics[stage]
    loads = {"sb": tl.SB_HOOK_LOAD_T[stage], "ps": tl.PS_HOOK_LOAD_T[stage]}
    for side, load_t in loads.items():
        assert st.tensions[f"{side}_hoist"] / G / TONNE == pytest.approx(
            load_t + tl.BLOCK_MASS_T, rel=1e-9)
    legs = [f"{bearings}_bearing_{leg}" for leg in tl.LEGS]
    assert all(st.tensions[n] < 0 for n in legs)
    carried = -sum(st.tensions[n] for n in legs) / G / TONNE
    assert carried == pytest.approx(tl.TOPSIDES_MASS_T - sum(loads.values()), rel=1e-7)
    guides = [c.name for c in m.connectors if "guide" in c.name]
    assert max(abs(st.tensions[n]) for n in guides) < 1e-6 * G * TONNE


@pytest.mark.parametrize("stage", STAGES)
def test_whole_system_is_in_equilibrium_with_the_demo_hulls(
        stage: str, models: dict[str, StageModel], statics: dict[str, StaticSolution],
        hydro: dict[str, HydroDatabase]) -> None:
    """Σ weights = Σ buoyancy (ρgV of the shipped databases) + jacket reactions, and the
    same for the moments about x and y: the demo's ballast condition is exact."""
    m, st = models[stage], statics[stage]
    g = m.gravity
    force = 0.0
    moment = np.zeros(2)
    for b in m.bodies:
        force -= b.mass * g
        moment -= b.mass * g * b.cog[[1, 0]] * np.array([1.0, -1.0])
        if b.hydro is not None:
            db = hydro[b.hydro.database]
            j = db.body_names.index(b.hydro.body or db.body_names[0])
            lift = db.rho * db.g * db.displaced_volume[j]
            cob = db.centre_of_buoyancy[j]
            force += lift
            moment += lift * cob[[1, 0]] * np.array([1.0, -1.0])
    for c in m.connectors:
        if c.slack or (c.a.body is not None and c.b.body is not None):
            continue
        geo = connector_geometry(m, c)  # a bearing to the fixed jacket: end b is fixed
        f = st.tensions[c.name] * geo.e  # on end a (the topsides): T pulls it towards b
        force += f[2]
        moment += f[2] * geo.point_a[[1, 0]] * np.array([1.0, -1.0])
    total = sum(b.mass for b in m.bodies) * g
    assert abs(force) < 1e-9 * total
    np.testing.assert_allclose(moment, 0.0, atol=1e-9 * total * 100.0)


@pytest.mark.parametrize("stage", STAGES)
def test_assembled_stiffness_is_symmetric_and_nothing_is_out_of_balance(
        stage: str, models: dict[str, StageModel], hydro: dict[str, HydroDatabase],
        caplog: pytest.LogCaptureFixture) -> None:
    """Symmetric C is the solver's signature of moment equilibrium of every body; the
    buoyancy check must not warn either."""
    with caplog.at_level(logging.WARNING, logger="liftcast.core.assembly"):
        system = assemble(models[stage], hydro)
    assert system.stiffness_asymmetry() < 1e-9
    relevant = [r for r in caplog.records if "not in the model" not in r.getMessage()]
    assert not relevant, [r.getMessage() for r in relevant]


def test_vessel_ballast_against_appendix_b(models: dict[str, StageModel]) -> None:
    """The demo SSCV carries the booms and blocks in its displacement (Tables B.1–B.4 do
    not) and is ballasted over the demo hull's centre of buoyancy (92.3 m, not 72.53 m):
    mass = table − 2 booms − 2 blocks (− the 40 t of Table B.3), CoG z = table."""
    rigging = 2 * (tl.BOOM_MASS_T + tl.BLOCK_MASS_T)
    for stage in STAGES:
        tab = tl.STAGE_TABLES[stage]
        sscv = models[stage].body("sscv")
        slip = 40.0 if stage == "free-hanging" else 0.0
        # (ρV of Table 1.1 is 174,722.0125 t, the tables round it)
        assert sscv.mass / TONNE == pytest.approx(tab.sscv_mass_t - rigging - slip, abs=0.05)
        assert sscv.cog[2] == tab.sscv_cog[2]
        assert sscv.cog[0] - tab.sscv_cog[0] == pytest.approx(21.0, abs=1.6)
    ff = models["free-floating"]
    barge = ff.body("barge")
    assert barge.mass / TONNE + tl.TOPSIDES_MASS_T == pytest.approx(
        RHO_SEAWATER * tl.DEMO_HULLS["barge"][0] / TONNE, rel=1e-12)
    lo = models["lift-off"].body("barge")
    # in lift-off the hooks take 1950 + 1495 t off the barge, which ballasts to keep its
    # draught (the demo hull has one), i.e. its own mass grows by the same amount
    net = tl.SB_HOOK_LOAD_T["lift-off"] + tl.PS_HOOK_LOAD_T["lift-off"]
    assert (lo.mass - barge.mass) / TONNE == pytest.approx(net, rel=1e-9)


def test_demo_hulls_are_the_shipped_databases(hydro: dict[str, HydroDatabase]) -> None:
    for name, (volume, cob) in tl.DEMO_HULLS.items():
        db = hydro["sscv_barge_multibody"]
        j = db.body_names.index(name)
        assert db.displaced_volume[j] == pytest.approx(volume, rel=1e-9)
        np.testing.assert_allclose(db.centre_of_buoyancy[j], cob, atol=1e-3)
    single = hydro["sscv_single"]
    assert single.displaced_volume[0] == pytest.approx(tl.DEMO_HULLS["sscv"][0], rel=1e-9)
    np.testing.assert_allclose(single.reference_points[0], tl.SSCV_HYDRO_ORIGIN)
    assert math.isclose(single.water_depth, tl.WATER_DEPTH)


@pytest.mark.parametrize("stage", tl.STAGES)
def test_the_tables_off_vertical_rigging_solves_too(stage: str, monkeypatch: pytest.MonkeyPatch,
                                                     statics: dict[str, StaticSolution]) -> None:
    """With the tables' own plan positions (blocks 2 cm aft of the axles, lift points
    0.22 m inboard of the blocks: chains drawn off vertical) every stage's statics
    balance, and the hook loads stay within 0.5 % of the demo's vertical rigging."""
    from liftcast.core.assembly import solve_statics

    for side, xy in tl.BLOCK_XY.items():
        monkeypatch.setitem(tl.DEMO_BLOCK_XY, side, xy)
    for lp, xy in tl.LIFT_POINTS_XY.items():
        monkeypatch.setitem(tl.DEMO_LIFT_POINTS_XY, lp, xy)
    model = tl.build_stage_model(stage)
    assert model.body("sb_block").cog[0] == pytest.approx(-33.23)
    st = solve_statics(model)
    weight = sum(b.mass for b in model.bodies if b.kind == "free") * model.gravity
    assert st.residual < 1e-3 * weight
    for hoist in ("sb_hoist", "ps_hoist"):
        assert st.tensions[hoist] == pytest.approx(statics[stage].tensions[hoist], rel=5e-3)

"""Multi-body frequency-domain solver against analytic solutions and physical invariants."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from liftcast.core.assembly import assemble, solve_statics
from liftcast.core.constants import RHO_SEAWATER, G
from liftcast.core.hydro import HydroDatabase, skew
from liftcast.core.model import (
    Attachment,
    Connector,
    Hinge,
    HydroLink,
    ModelError,
    Placement,
    PrescribedMotion,
    Response,
    RigidBody,
    StageModel,
)
from liftcast.core.rao import DisplacementRAO
from liftcast.core.solver import dynamic_matrices, imposed_motion_transfer, solve_rao
from tests.core.test_solver_fixtures import balanced_database, crane_boxes, crane_stage

#: Thesis chapter 6 values (Table 6.1, eqs. 6.14–6.19), copied with their sources.
CH6 = json.loads((Path(__file__).resolve().parents[1] / "reference" / "thesis_ch6.json")
                 .read_text())
W = np.linspace(0.15, 2.0, 12)
BETA = np.deg2rad(np.arange(0.0, 360.0, 45.0))


def diagonal_db(name: str, *, mass: float, omega: np.ndarray, beta: np.ndarray,
                ref: np.ndarray, c33: float, c44: float, c55: float,
                force: dict[int, complex], a: float = 0.3, b: float = 0.05) -> HydroDatabase:
    """One body, every coefficient diagonal: the dofs decouple exactly."""
    nw, nb = omega.size, beta.size
    diag = np.array([mass, mass, mass, mass * 100, mass * 400, mass * 400])
    added = np.zeros((nw, 6, 6))
    damp = np.zeros((nw, 6, 6))
    for j in range(6):
        added[:, j, j] = a * diag[j] * (1 + 1 / (1 + omega**2))
        damp[:, j, j] = b * diag[j] * omega**2 / (1 + omega**4)
    exc = np.zeros((nw, nb, 6), dtype=complex)
    for j, f in force.items():
        exc[:, :, j] = f * np.exp(1j * omega)[:, None] * (1 + 0.5 * np.cos(beta))[None, :]
    c = np.diag([0.0, 0.0, c33, c44, c55, 0.0])
    return HydroDatabase(omega=omega, beta=beta, body_names=(name,), added_mass=added,
                         radiation_damping=damp, excitation=exc, hydrostatic_stiffness=c,
                         reference_points=ref[None, :],
                         displaced_volume=np.array([mass / RHO_SEAWATER]))


def test_single_dof_heave_and_moored_surge_are_exact() -> None:
    m, cog = 4.0e6, np.array([10.0, -3.0, -1.0])
    db = diagonal_db("box", mass=m, omega=W, beta=BETA, ref=cog, c33=8e6, c44=2e8, c55=1e9,
                     force={0: 3e5, 2: 6e6 + 1e6j})
    k_moor, b_visc = 2e5, 4e5
    body = RigidBody("box", m, cog, kind="floating", radii_of_gyration=[10, 20, 20],
                     hydro=HydroLink("db"), extra_stiffness=np.diag([k_moor, 0, 0, 0, 0, 0]),
                     extra_damping=np.diag([b_visc, 0, 0, 0, 0, 0]))
    rao = solve_rao(StageModel("one", (body,)), {"db": db}, omega=W, beta=BETA)
    f = db.excitation
    a, b = db.added_mass, db.radiation_damping
    w = W[:, None]
    heave = f[:, :, 2] / (8e6 - w**2 * (m + a[:, 2, 2][:, None]) + 1j * w * b[:, 2, 2][:, None])
    surge = f[:, :, 0] / (k_moor - w**2 * (m + a[:, 0, 0][:, None])
                          + 1j * w * (b[:, 0, 0][:, None] + b_visc))
    np.testing.assert_allclose(rao.sel("box.heave"), heave, rtol=1e-12)
    np.testing.assert_allclose(rao.sel("box.surge"), surge, rtol=1e-12)
    for dof in ("sway", "roll", "pitch", "yaw"):
        assert np.max(np.abs(rao.sel(f"box.{dof}"))) < 1e-14


def test_two_floating_bodies_on_a_spring_damper_match_the_2x2_solution() -> None:
    m1, m2 = 3e6, 1e6
    g1, g2 = np.array([0.0, 0.0, -2.0]), np.array([60.0, 0.0, -2.0])
    db1 = diagonal_db("a", mass=m1, omega=W, beta=BETA, ref=g1, c33=1e7, c44=1e8, c55=1e9,
                      force={0: 2e5})
    db2 = diagonal_db("b", mass=m2, omega=W, beta=BETA, ref=g2, c33=4e6, c44=1e8, c55=1e9,
                      force={0: -1e5 + 5e4j})
    k, c = 3e6, 2e5
    bodies = (RigidBody("a", m1, g1, kind="floating", radii_of_gyration=[10, 20, 20],
                        hydro=HydroLink("A")),
              RigidBody("b", m2, g2, kind="floating", radii_of_gyration=[10, 20, 20],
                        hydro=HydroLink("B")))
    hawser = Connector("hawser", Attachment("a", "cog"), Attachment("b", "cog"), stiffness=k,
                       damping=c)
    model = StageModel("two", bodies, (hawser,))
    rao = solve_rao(model, {"A": db1, "B": db2}, omega=W, beta=BETA)
    w = W[:, None]
    z11 = -w**2 * (m1 + db1.added_mass[:, 0, 0][:, None]) + 1j * w * db1.radiation_damping[
        :, 0, 0][:, None] + k + 1j * w * c
    z22 = -w**2 * (m2 + db2.added_mass[:, 0, 0][:, None]) + 1j * w * db2.radiation_damping[
        :, 0, 0][:, None] + k + 1j * w * c
    z12 = -(k + 1j * w * c)
    f1, f2 = db1.excitation[:, :, 0], db2.excitation[:, :, 0]
    det = z11 * z22 - z12**2
    np.testing.assert_allclose(rao.sel("a.surge"), (z22 * f1 - z12 * f2) / det, rtol=1e-11)
    np.testing.assert_allclose(rao.sel("b.surge"), (z11 * f2 - z12 * f1) / det, rtol=1e-11)
    # Hawser tension RAO: (k + iωc)(x_b − x_a) along +x.
    np.testing.assert_allclose(rao.sel("hawser.tension"),
                               (k + 1j * w * c) * (rao.sel("b.surge") - rao.sel("a.surge")),
                               rtol=1e-11)


def _tip_and_load(m: float, length: float, k: float, *, c: float = 0.0,
                  offset: float = 0.0, radius: float = 0.05) -> StageModel:
    tip_motion = PrescribedMotion("tip")
    tip = RigidBody("tip", 0.0, [0.0, 0.0, 0.0], kind="prescribed", motion=tip_motion)
    load = RigidBody("load", m, [0.0, 0.0, -length - offset],
                     radii_of_gyration=[radius, radius, radius],
                     points={"top": [0.0, 0.0, -length]})
    wire = Connector("wire", Attachment("tip", [0.0, 0.0, 0.0]), Attachment("load", "top"),
                     stiffness=k, damping=c)
    return StageModel("pendulum", (tip, load), (wire,))


def test_hanging_load_pendulum_and_vertical_transfer() -> None:
    """Load on a wire from a moving tip: x/x_tip = ωp²/(ωp² − ω²), ωp² = g/L (geometric
    stiffness T/L), and z/z_tip = (k + icω)/(k − mω² + icω)."""
    m, length, k, c = 2.0e5, 30.0, 5e7, 3e5
    model = _tip_and_load(m, length, k, c=c)
    w = np.linspace(0.1, 20.0, 60)
    tr = imposed_motion_transfer(model, "tip", w)
    wp2 = G / length
    np.testing.assert_allclose(tr.sel("load.surge", "surge"), wp2 / (wp2 - w**2), rtol=1e-9)
    np.testing.assert_allclose(tr.sel("load.sway", "sway"), wp2 / (wp2 - w**2), rtol=1e-9)
    np.testing.assert_allclose(tr.sel("load.heave", "heave"),
                               (k + 1j * c * w) / (k - m * w**2 + 1j * c * w), rtol=1e-9)
    np.testing.assert_allclose(tr.sel("wire.tension", "heave"),
                               -(k + 1j * c * w) * (tr.sel("load.heave", "heave") - 1),
                               rtol=1e-9)


@pytest.mark.parametrize("offset_m", [0.02, 0.1, 0.3, 1.0])
def test_chain_drawn_off_vertical_swings_into_equilibrium(offset_m: float) -> None:
    """A load drawn ``a`` beside the point its wire hangs from (a block a few cm off its
    sheave): axial stiffness alone leaves its sway out of balance by ``W a/L``; with the
    tension's geometric stiffness ``T/L`` it swings back by ``a`` and the wire carries
    the weight, ``T = W`` to the order (a/L)², with the swing reported."""
    m, length, k = 2.0e5, 30.0, 5e7
    tip = RigidBody("tip", 0.0, [0.0, 0.0, 0.0], kind="prescribed",
                    motion=PrescribedMotion("tip"))
    load = RigidBody("load", m, [offset_m, 0.0, -length - 1.0],
                     radii_of_gyration=[1.0, 1.0, 1.0],
                     points={"top": [offset_m, 0.0, -length]})
    wire = Connector("wire", Attachment("tip", [0.0, 0.0, 0.0]), Attachment("load", "top"),
                     stiffness=k)
    st = solve_statics(StageModel("off-vertical", (tip, load), (wire,)))
    weight = m * G
    assert st.tensions["wire"] == pytest.approx(weight, rel=2 * (offset_m / length) ** 2 + 1e-9)
    assert st.residual < 1e-3 * weight
    stretch = weight / k
    assert st.max_displacement == pytest.approx(math.hypot(offset_m, stretch), rel=0.05)


def test_compound_pendulum_lever_arm_stiffness() -> None:
    """A rigid body hanging from a point h above its CoG: the surge–pitch pair has
    K = T [[1/L, h/L], [h/L, h²/L + h]] (potential energy of the double pendulum)."""
    m, length, h, r = 1e5, 20.0, 4.0, 3.0
    model = _tip_and_load(m, length, 1e12, offset=h, radius=r)
    system = assemble(model)
    t = m * G
    k_hand = t * np.array([[1 / length, h / length], [h / length, h**2 / length + h]])
    # Surge (0) and pitch (4) of the load; pitch θ moves the top point by +h θ along x.
    k = system.stiffness[np.ix_([0, 4], [0, 4])]
    np.testing.assert_allclose(k, k_hand, rtol=1e-10)
    lam = np.sort(np.linalg.eigvals(np.linalg.solve(np.diag([m, m * r**2]), k_hand)).real)
    from liftcast.core.modes import natural_modes

    modes = natural_modes(model)
    pitch_surge = [w for w, d in zip(modes.omega, modes.dominant_dof(), strict=True)
                   if d in ("load.surge", "load.pitch")]
    assert sorted(pitch_surge) == pytest.approx(np.sqrt(lam), rel=1e-9)


def crane_with_db(with_barge: bool = False, hook_fraction: float | None = None, **kw):
    model = crane_stage(with_barge=with_barge, hook_fraction=hook_fraction, **kw)
    db = balanced_database(model, crane_boxes(with_barge), omega=W, beta=BETA)
    return model, {"ships": db}


def test_crane_statics_by_hand() -> None:
    model = crane_stage()
    st = solve_statics(model)
    m_load, m_block = model.body("load").mass, model.body("block").mass
    assert st.tensions["hoist"] == pytest.approx((m_load + m_block) * G, rel=1e-9)
    block, lp1 = model.body("block").cog, model.body("load").point("lp1")
    cos_a = (block[2] - lp1[2]) / np.linalg.norm(block - lp1)
    assert math.degrees(math.acos(cos_a)) == pytest.approx(21.0, abs=0.05)  # thesis eq. 6.15
    assert st.tensions["grommet1"] == pytest.approx(m_load * G / (2 * cos_a), rel=1e-9)
    # Suspension from the boom's moment balance about its pin axis.
    boom = model.body("boom")
    hinge = model.hinge_point(model.hinges[0])
    axis = np.array([-math.sin(math.radians(160)), math.cos(math.radians(160)), 0.0])
    e_s = model.body("vessel").point("aframe") - boom.point("susp")
    e_s /= np.linalg.norm(e_s)
    m_w = axis @ np.cross(boom.cog - hinge, [0, 0, -boom.mass * G])
    m_h = axis @ np.cross(boom.point("tip") - hinge, [0, 0, -st.tensions["hoist"]])
    t_s = -(m_w + m_h) / (axis @ np.cross(boom.point("susp") - hinge, e_s))
    assert st.tensions["suspension"] == pytest.approx(t_s, rel=1e-6)
    # The hinge carries the rest of the crane's weight.
    assert st.hinge_forces["boom_pin"][2] + st.tensions["suspension"] * e_s[2] == pytest.approx(
        (boom.mass * G + st.tensions["hoist"]), rel=1e-9)


def test_lift_off_support_takes_the_balance_of_a_fixed_hook_load() -> None:
    model = crane_stage(with_barge=True, hook_fraction=0.65)
    st = solve_statics(model)
    m_load, m_block = model.body("load").mass, model.body("block").mass
    hook = 0.65 * (m_load + m_block) * G
    assert st.tensions["hoist"] == hook
    assert -st.tensions["support"] == pytest.approx((m_load + m_block) * G - hook, rel=1e-9)


@pytest.mark.parametrize("with_barge", [False, True])
def test_assembled_matrices_are_symmetric_at_equilibrium(with_barge: bool) -> None:
    model, hydro = crane_with_db(with_barge, 0.65 if with_barge else None)
    system = assemble(model, hydro, omega=W, beta=BETA)
    assert np.allclose(system.mass, system.mass.T, rtol=0, atol=1e-9 * system.mass.max())
    assert system.stiffness_asymmetry() < 1e-12
    # The hinge reaction couple (the hoist is a few mm out of the boom plane) is not zero,
    # so the ½S(M) couple term is exercised.
    assert np.linalg.norm(system.statics.hinge_moments["boom_pin"]) > 1e3
    z, _ = dynamic_matrices(system)
    zr = system.null_space.T @ z @ system.null_space
    # Reciprocity: Z and its inverse are complex symmetric.
    np.testing.assert_allclose(zr, np.swapaxes(zr, 1, 2), rtol=0,
                               atol=1e-12 * np.max(np.abs(zr)))
    h = np.linalg.inv(zr)
    np.testing.assert_allclose(h, np.swapaxes(h, 1, 2), rtol=0, atol=1e-9 * np.max(np.abs(h)))


def test_power_balance_two_floating_bodies_with_rigging() -> None:
    """Time-averaged wave power in equals power dissipated, at every ω and β:
    ½ Re{Fᴴ iωX} = ½ ω² Xᴴ B_total X (hydro coupling, hinges, supports, dampers)."""
    model, hydro = crane_with_db(with_barge=True, hook_fraction=0.65, damping_fraction=0.05)
    system = assemble(model, hydro, omega=W, beta=BETA)
    from liftcast.core.solver import solve_system

    x = solve_system(system)[:, :, :system.n]
    f = system.excitation
    b_tot = system.radiation_damping + system.damping[None, :, :system.n]
    w = W[:, None]
    p_in = 0.5 * np.real(np.einsum("wbi,wbi->wb", np.conj(f), 1j * w[:, :, None] * x))
    p_out = 0.5 * w**2 * np.real(np.einsum("wbi,wij,wbj->wb", np.conj(x), b_tot, x))
    assert np.all(p_out > 0)
    np.testing.assert_allclose(p_in, p_out, rtol=1e-8)


def _stiff_pin_model(k: float) -> StageModel:
    """The crane with its revolute pin replaced by two ball joints of three stiff
    connectors each, at ±1 m along the pin axis (a pin = two coincident points)."""
    model = crane_stage()
    pin = model.hinge_point(model.hinges[0])
    axis = np.array([-math.sin(math.radians(160)), math.cos(math.radians(160)), 0.0])
    conns = list(model.connectors)
    for s in (-1.0, 1.0):
        p = pin + s * axis
        for j, e in enumerate(np.eye(3)):
            conns.append(Connector(f"pin{s:+.0f}_{j}", Attachment("vessel", p + 50.0 * e),
                                   Attachment("boom", p), stiffness=k))
    return StageModel("stiff pin", model.bodies, tuple(conns), (), model.responses,
                      model.water_depth, model.gravity)


def test_hinge_is_the_limit_of_stiff_connectors() -> None:
    """The stiff-connector model differs from the exact hinge by C/k: the error halves when
    k doubles and the Richardson extrapolation 2 x(2k) − x(k) lands on the hinge."""
    model, hydro = crane_with_db()
    names = ["load.heave", "block.heave", "boom.pitch", "vessel.roll", "hoist.tension",
             "block.surge"]
    ref = solve_rao(model, hydro, omega=W, beta=BETA, responses=names)
    scale = np.max(np.abs(ref.values), axis=(0, 1))
    k = 1e13
    x1 = solve_rao(_stiff_pin_model(k), hydro, omega=W, beta=BETA, responses=names).values
    x2 = solve_rao(_stiff_pin_model(2 * k), hydro, omega=W, beta=BETA, responses=names).values
    e1 = np.max(np.abs(x1 - ref.values), axis=(0, 1)) / scale
    e2 = np.max(np.abs(x2 - ref.values), axis=(0, 1)) / scale
    assert np.all(e1 > 1e-6)  # the springs are not yet rigid ...
    np.testing.assert_allclose(e1 / e2, 2.0, rtol=0.05)  # ... and converge as 1/k
    rich = np.max(np.abs(2 * x2 - x1 - ref.values), axis=(0, 1)) / scale
    assert np.all(rich < 1e-6)
    assert np.all(rich < e1 / 30)


def test_rigid_joint_equals_one_merged_body() -> None:
    """Two parts welded by a rigid hinge respond exactly as the single body they form."""
    m1, m2 = 4e5, 2e5
    g1, g2 = np.array([2.0, 0.5, -20.0]), np.array([-3.0, -1.0, -24.0])
    i1, i2 = np.diag([3e6, 5e6, 4e6]), np.diag([1e6, 2e6, 2.5e6])
    joint = np.array([0.0, 0.0, -22.0])
    pts = {"p1": np.array([4.0, 2.0, -18.0]), "p2": np.array([-5.0, -3.0, -22.0])}
    m = m1 + m2
    g = (m1 * g1 + m2 * g2) / m

    def par(mass: float, d: np.ndarray) -> np.ndarray:
        return mass * (d @ d * np.eye(3) - np.outer(d, d))

    inertia = i1 + par(m1, g1 - g) + i2 + par(m2, g2 - g)
    pts["p3"] = np.array([-1.0, 4.0, -21.0])
    tip = RigidBody("tip", 0.0, [0, 0, 0], kind="prescribed", motion=PrescribedMotion("tip"))
    # Three vertical wires: the weight is carried statically, the sway by the wires'
    # geometric stiffness; wire 3 is on part A at a point of its own.
    wires = tuple(
        Connector(f"w{i}", Attachment("tip", pts[p] * [1, 1, 0]), Attachment(part, p),
                  stiffness=k, damping=c)
        for i, (p, part, k, c) in enumerate((("p1", "A", 4e7, 1e5), ("p2", "B", 3e7, 2e5),
                                             ("p3", "A", 2e7, 0.0)), start=1))
    welded = StageModel("welded", (
        tip,
        RigidBody("A", m1, g1, inertia=i1, points={"p1": pts["p1"], "p3": pts["p3"],
                                                    "j": joint}),
        RigidBody("B", m2, g2, inertia=i2, points={"p2": pts["p2"], "j": joint}),
    ), wires, (Hinge.rigid("weld", "A", "B", "j"),))
    merged_wires = tuple(Connector(c.name, c.a, Attachment("AB", c.b.point), stiffness=c.stiffness,
                                   damping=c.damping) for c in wires)
    merged = StageModel("merged", (tip, RigidBody("AB", m, g, inertia=inertia, points=pts)),
                        merged_wires)
    w = np.linspace(0.2, 8.0, 25)
    probe = np.array([1.0, -2.0, -30.0])
    resp = tuple(Response(f"probe.{a}", "point_motion", body=b, point=probe, axis=a)
                 for a in "xyz" for b in ("A",))
    ta = imposed_motion_transfer(StageModel("w", welded.bodies, welded.connectors,
                                            welded.hinges, resp), "tip", w)
    resp_m = tuple(Response(f"probe.{a}", "point_motion", body="AB", point=probe, axis=a)
                   for a in "xyz")
    tb = imposed_motion_transfer(StageModel("m", merged.bodies, merged.connectors, (), resp_m),
                                 "tip", w)
    np.testing.assert_allclose(ta.values, tb.values, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(
        [solve_statics(welded).tensions[n] for n in ("w1", "w2", "w3")],
        [solve_statics(merged).tensions[n] for n in ("w1", "w2", "w3")], rtol=1e-10)


def test_weightless_prestressed_free_free_system_has_rigid_body_null_space() -> None:
    """g = 0, a self-equilibrated prestress: a cable between two hinged bodies along a line
    through the ball joint, both ends on the same side of it (the cable's length is then
    a minimum, so the prestress stabilises). Rigid translations and rotations of the
    whole assembly cost no energy; the three relative rotations do."""
    h = np.array([0.0, 0.0, 0.0])
    a = RigidBody("A", 1e4, [-3.0, 1.0, 0.5], radii_of_gyration=[1, 2, 3],
                  points={"h": h, "p": [5.0, 0.0, 0.0], "q": [-2.0, 3.0, 1.0]})
    b = RigidBody("B", 2e4, [4.0, -1.0, -1.0], radii_of_gyration=[2, 1, 2],
                  points={"h": h, "p": [11.0, 0.0, 0.0], "q": [3.0, 2.0, -2.0]})
    cable = Connector("cable", Attachment("A", "p"), Attachment("B", "p"), stiffness=1e7,
                      pretension=2e6)
    tie = Connector("tie", Attachment("A", "q"), Attachment("B", "q"), stiffness=5e6)
    model = StageModel("free", (a, b), (cable, tie), (Hinge("ball", "A", "B", "h"),),
                       gravity=0.0)
    system = assemble(model)
    k = system.stiffness[:, :12]
    assert system.stiffness_asymmetry() < 1e-12
    assert np.linalg.norm(system.statics.hinge_forces["ball"]) == pytest.approx(2e6, rel=1e-9)
    rigid = []
    for j in range(3):
        q = np.zeros(12)
        q[j] = q[6 + j] = 1.0
        rigid.append(q)
    for j in range(3):
        theta = np.eye(3)[j]
        q = np.zeros(12)
        for i, body in enumerate((a, b)):
            q[6 * i:6 * i + 3] = np.cross(theta, body.cog - np.array([1.0, 2.0, 3.0]))
            q[6 * i + 3:6 * i + 6] = theta
        rigid.append(q)
    # The hinge reaction adjusts at first order, so the test is on the reduced system.
    nmat = system.null_space
    scale = np.max(np.abs(k)) * 10
    for q in rigid:
        assert np.max(np.abs(nmat.T @ k @ q)) < 1e-10 * scale
    from liftcast.core.modes import natural_modes

    modes = natural_modes(model)
    assert np.sum(modes.omega == 0) == 6 and np.all(modes.omega[6:] > 0)
    # The prestress is felt: the assembly is stiffer than without it.
    free = assemble(model.with_pretensions({"cable": 0.0}))
    assert np.max(np.abs(free.stiffness[:, :12] - k)) > 1e5


def _random_rao(seed: int, w: np.ndarray, beta: np.ndarray) -> DisplacementRAO:
    rng = np.random.default_rng(seed)
    v = rng.normal(size=(w.size, beta.size, 6)) + 1j * rng.normal(size=(w.size, beta.size, 6))
    v[..., 3:] *= 0.01
    return DisplacementRAO(w, beta, v, origin=np.array([0.0, 0.0, 0.0]))


def test_prescribed_body_drives_and_is_not_affected() -> None:
    w = np.linspace(0.2, 1.6, 8)
    beta = np.deg2rad(np.arange(0.0, 360.0, 30.0))
    rao = _random_rao(3, w, beta)
    tip = np.array([-30.0, -12.0, 120.0])

    def model(m_load: float) -> StageModel:
        vessel = RigidBody("vessel", 1e8, [0.0, 0.0, 0.0], kind="prescribed",
                           motion=PrescribedMotion("v"), points={"tip": tip})
        load = RigidBody("load", m_load, tip - [0, 0, 60.0], radii_of_gyration=[5, 5, 5])
        wire = Connector("hoist", Attachment("vessel", "tip"), Attachment("load", "cog"),
                         stiffness=3e8, damping=1e6)
        return StageModel("p", (vessel, load), (wire,))

    light = solve_rao(model(1e5), motions={"v": rao})
    heavy = solve_rao(model(5e6), motions={"v": rao})
    for d in ("surge", "sway", "heave", "roll", "pitch", "yaw"):
        np.testing.assert_array_equal(light.sel(f"vessel.{d}"), heavy.sel(f"vessel.{d}"))
    np.testing.assert_allclose(np.stack([light.sel(f"vessel.{d}") for d in
                                         ("surge", "sway", "heave", "roll", "pitch", "yaw")],
                                        axis=-1), rao.values, rtol=1e-14)
    # The load's heave follows the tip's heave as a 1-DoF base-excited oscillator.
    v = rao.values
    tip_heave = v[..., 2] + (v[..., 3] * tip[1] - v[..., 4] * tip[0])
    k, c, m = 3e8, 1e6, 5e6
    ww = w[:, None]
    np.testing.assert_allclose(heavy.sel("load.heave"),
                               (k + 1j * c * ww) / (k - m * ww**2 + 1j * c * ww) * tip_heave,
                               rtol=1e-9)


def test_prescribed_motion_placement_turns_dofs_and_phase() -> None:
    """A surge RAO given in a frame yawed 90° at (x0, y0) is a global sway with the phase
    of the wave at (x0, y0)."""
    w = np.array([0.3, 0.6, 0.9])
    beta = np.array([0.0, np.pi / 2, np.pi, 1.5 * np.pi])
    vals = np.zeros((3, 4, 6), dtype=complex)
    vals[:, 0, 0] = [1.0, 0.5j, -0.25]  # surge in the RAO frame, β_rao = 0
    rao = DisplacementRAO(w, beta, vals)
    x0, y0 = 40.0, -15.0
    body = RigidBody("v", 0.0, [x0, y0, 0.0], kind="prescribed",
                     motion=PrescribedMotion(rao, Placement([x0, y0, 0.0], math.pi / 2)))
    res = solve_rao(StageModel("pl", (body,)), omega=w, beta=np.array([np.pi / 2]),
                    responses=["v.surge", "v.sway"])
    k = w**2 / G
    np.testing.assert_allclose(res.sel("v.sway")[:, 0], vals[:, 0, 0] * np.exp(-1j * k * y0),
                               rtol=1e-12)
    assert np.max(np.abs(res.sel("v.surge"))) < 1e-15


def _two_dof_crane(k_fall: float, k_susp: float, *, c_h: float = 15.0) -> tuple[StageModel,
                                                                                float]:
    """Thesis Fig. 6.1 / Table 6.1 as a stage model: a boom pinned to the ground (J about
    the pin), the load on the fall at arm a, a vertical suspension at arm b, the boom's
    CoG c_h above the pin. Returns the model and c M_boom g."""
    ref = CH6["two_mode_model"]
    m_sb, j_boom = ref["m_sb_t"] * 1e3, ref["j_boom_t_m2"] * 1e3
    a, b = ref["a_m"], ref["b_m"]
    m_boom, x_c = 1.0037e6, 20.0
    j_cg = j_boom - m_boom * (x_c**2 + c_h**2)
    boom = RigidBody("boom", m_boom, [x_c, 0.0, c_h], inertia=np.diag([j_cg, j_cg, j_cg]),
                     points={"hinge": [0, 0, 0], "tip": [a, 0, 0], "susp": [b, 0, 0]})
    load = RigidBody("load", m_sb, [a, 0.0, -40.0], radii_of_gyration=[10, 10, 10])
    conns = (
        Connector("fall", Attachment("boom", "tip"), Attachment("load", "cog"),
                  stiffness=k_fall),
        Connector("suspension", Attachment("boom", "susp"), Attachment(None, [b, 0.0, 60.0]),
                  stiffness=k_susp),
    )
    model = StageModel("2dof", (boom, load), conns,
                       (Hinge.revolute("pin", "boom", None, "hinge", [0, 1, 0]),))
    return model, c_h * m_boom * G


def test_thesis_two_dof_crane_matches_eq_6_4() -> None:
    """Thesis §6.2.1, Table 6.1: topsides heave on k_fall at arm a of a boom (J about the
    hinge) held by k_susp at arm b. The model (hinge, two connectors, gravity) reproduces
    the roots of eq. 6.4, including the boom's −c M_boom g term from the lever arms."""
    from liftcast.core.identification import two_mode_frequencies
    from liftcast.core.modes import natural_modes

    ref = CH6["two_mode_model"]
    k_fall, k_susp = CH6["fall_stiffness"]["k_fall_kN_m"] * 1e3, 7.0e7
    model, cmg = _two_dof_crane(k_fall, k_susp)
    modes = natural_modes(model)
    w1, w2 = two_mode_frequencies(k_fall, k_susp, m_load=ref["m_sb_t"] * 1e3,
                                  j_boom=ref["j_boom_t_m2"] * 1e3, a=ref["a_m"], b=ref["b_m"],
                                  c_mboom_g=cmg)
    found = modes.omega[modes.omega > 1.0]
    assert found == pytest.approx(sorted([float(w1), float(w2)]), rel=1e-9)


def test_thesis_liftdyn_two_mode_frequencies_round_trip() -> None:
    """The thesis' 2-DoF Liftdyn model at 70 GPa had modes 3.42 and 9.09 rad/s (§6.2.2).
    Stiffnesses identified from them (eqs. 6.5–6.6, ``core.identification``) put into
    the stage model give those modes back."""
    from liftcast.core.identification import stiffness_from_two_modes
    from liftcast.core.modes import natural_modes

    ref = CH6["two_mode_model"]
    w1, w2 = ref["solvable_modes_rad_s"]
    _, cmg = _two_dof_crane(1.0, 1.0)
    sol = stiffness_from_two_modes(w1, w2, m_load=ref["m_sb_t"] * 1e3,
                                   j_boom=ref["j_boom_t_m2"] * 1e3, a=ref["a_m"], b=ref["b_m"],
                                   c_mboom_g=cmg, require_solution=True)
    for k_fall, k_susp in zip(sol.k_fall, sol.k_susp, strict=True):
        model, _ = _two_dof_crane(float(k_fall), float(k_susp))
        modes = natural_modes(model)
        assert modes.omega[modes.omega > 1.0] == pytest.approx([w1, w2], rel=1e-9)


def test_thesis_default_damping_is_665_kNs_per_m() -> None:
    """Eq. 6.17: 1.5 % of critical of the 3000 t SB load on k_fall = 1.64e5 kN/m."""
    ref = CH6["damping"]
    m, k = ref["m_sb_t"] * 1e3, ref["k_fall_kN_m"] * 1e3
    model = _tip_and_load(m, 40.0, k)
    conn = model.connectors[0]
    model = StageModel("d", model.bodies, (Connector(
        conn.name, conn.a, conn.b, stiffness=k,
        damping_fraction_critical=ref["default_fraction_of_critical"]),))
    system = assemble(model)
    assert system.connector_damping[0] / 1e3 == pytest.approx(ref["default_damping_kN_s_m"],
                                                              rel=2e-3)


def test_thesis_fixed_point_damper_lag_eq_6_18() -> None:
    """Eq. 6.13/6.18: spring to the tip, damper c_fall to a fixed point; the lag of the
    load at ω = π/8 rad/s is π/8 for c_fall = 1.72e5 kN s/m (eq. 6.19)."""
    from liftcast.core.identification import damping_from_phase_lag_fixed_point

    ref = CH6["damping"]
    m, k = ref["m_sb_t"] * 1e3, ref["k_fall_kN_m"] * 1e3
    w0, lag = ref["omega_rad_s"], ref["lag_rad"]
    c = damping_from_phase_lag_fixed_point(lag, w0, k=k, m=m)
    assert c / 1e3 == pytest.approx(ref["c_fall_kN_s_m"], rel=5e-3)
    base = _tip_and_load(m, 40.0, k)
    dash = Connector("dash", Attachment(None, [0.0, 0.0, -80.0]), Attachment("load", "top"),
                     stiffness=0.0, damping=c, geometric_stiffness=False)
    model = StageModel("6.13", base.bodies, (*base.connectors, dash))
    tr = imposed_motion_transfer(model, "tip", np.array([w0]))
    assert -np.angle(tr.sel("load.heave", "heave")[0]) == pytest.approx(lag, rel=1e-9)


@settings(max_examples=25, deadline=None)
@given(st.lists(st.floats(-40, 40), min_size=3, max_size=3),
       st.lists(st.floats(-1, 1), min_size=3, max_size=3).filter(
           lambda v: np.linalg.norm(v) > 0.1))
def test_point_motion_is_translation_plus_rotation_times_arm(p: list[float],
                                                             axis: list[float]) -> None:
    model, hydro = _POINT_CASE
    ax = np.array(axis) / np.linalg.norm(axis)
    resp = Response("probe", "point_motion", body="load", point=np.array(p), axis=ax)
    m = StageModel(model.name, model.bodies, model.connectors, model.hinges, (resp,),
                   model.water_depth, model.gravity)
    names = [f"load.{d}" for d in ("surge", "sway", "heave", "roll", "pitch", "yaw")]
    both = solve_rao(m, hydro, omega=W[:4], beta=BETA[:3], responses=["probe", *names])
    u = np.stack([both.sel(n) for n in names[:3]], axis=-1)
    th = np.stack([both.sel(n) for n in names[3:]], axis=-1)
    r = np.array(p) - model.body("load").cog
    expect = (u + np.cross(th, r)) @ ax
    np.testing.assert_allclose(both.sel("probe"), expect, rtol=1e-9,
                               atol=1e-12 * np.max(np.abs(expect)))


_POINT_CASE = crane_with_db()


def test_elongation_tension_hook_load_and_derivatives() -> None:
    model, hydro = crane_with_db()
    resp = (
        Response("rel", "relative_motion", body="block", point="cog", body_b="load",
                 point_b="lp1"),
        Response("elong", "connector_elongation", connectors=("grommet1",)),
        Response("tension", "connector_tension", connectors=("grommet1",)),
        Response("hook", "hook_load", connectors=("grommet1", "grommet2"), include_static=True),
        Response("g2", "connector_tension", connectors=("grommet2",)),
        Response("acc", "point_motion", body="load", point="cog", axis="z",
                 quantity="acceleration"),
        Response("vel", "point_motion", body="load", point="cog", axis="z", quantity="velocity"),
        Response("heave", "dof", body="load", dof="heave"),
    )
    m = StageModel(model.name, model.bodies, model.connectors, model.hinges, resp,
                   model.water_depth, model.gravity)
    res = solve_rao(m, hydro, omega=W, beta=BETA)
    np.testing.assert_allclose(res.sel("elong"), res.sel("rel"), rtol=1e-10)
    system = assemble(m, hydro, omega=W, beta=BETA)
    i = system.connector_names.index("grommet1")
    k, c = system.connector_stiffness[i], system.connector_damping[i]
    assert c > 0
    np.testing.assert_allclose(res.sel("tension"), (k + 1j * W[:, None] * c) * res.sel("elong"),
                               rtol=1e-10)
    np.testing.assert_allclose(res.sel("hook"), res.sel("tension") + res.sel("g2"), rtol=1e-9)
    st_ = system.statics.tensions
    assert res.static[res.index("hook")] == pytest.approx(st_["grommet1"] + st_["grommet2"])
    assert res.static[res.index("tension")] == 0.0
    np.testing.assert_allclose(res.sel("vel"), 1j * W[:, None] * res.sel("heave"), rtol=1e-12)
    np.testing.assert_allclose(res.sel("acc"), -(W[:, None] ** 2) * res.sel("heave"),
                               rtol=1e-12)
    assert res.units[res.index("acc")] == "m/s^2"
    np.testing.assert_allclose(res.derivative(2).sel("heave"), res.sel("acc"), rtol=1e-12)


def test_reference_point_of_the_database_does_not_change_the_physics() -> None:
    """The same hull with its database referred to another point (and placed with a yaw
    and offset) gives identical motions of every point."""
    model, hydro = crane_with_db()
    db = hydro["ships"]
    moved = db.with_reference_points(db.reference_points + np.array([[7.0, -4.0, -9.0]]))
    # Express the database in a frame turned by 30° about a point 15 m away: placing that
    # frame back must give the original.
    yaw = math.radians(30.0)
    origin = np.array([15.0, -5.0, 0.0])
    rot = np.array([[math.cos(yaw), -math.sin(yaw), 0], [math.sin(yaw), math.cos(yaw), 0],
                    [0, 0, 1]])
    inv = moved.placed(-rot.T @ origin, -yaw)
    vessel = model.body("vessel")
    # The frame of `inv` sits at `origin` (and turned by `yaw`) in the original frame.
    link = HydroLink("ships", "vessel", Placement(
        vessel.hydro.placement.origin + origin, yaw))
    bodies = tuple(
        RigidBody(b.name, b.mass, b.cog, kind=b.kind, radii_of_gyration=b.radii_of_gyration,
                  orientation=b.orientation, points=b.points, hydro=link,
                  extra_damping=b.extra_damping) if b.name == "vessel" else b
        for b in model.bodies)
    other = StageModel(model.name, bodies, model.connectors, model.hinges)
    names = ["load.heave", "load.surge", "vessel.roll", "vessel.pitch", "hoist.tension"]
    a = solve_rao(model, hydro, omega=W[1:-1], beta=BETA, responses=names)
    b = solve_rao(other, {"ships": inv}, omega=W[1:-1], beta=BETA, responses=names)
    np.testing.assert_allclose(b.values, a.values, rtol=1e-8,
                               atol=1e-10 * np.max(np.abs(a.values)))


def test_errors_name_the_problem() -> None:
    model, hydro = crane_with_db()
    with pytest.raises(ModelError, match="database 'ships'"):
        solve_rao(model, {}, omega=W, beta=BETA)
    with pytest.raises(ValueError, match="outside the database's range"):
        solve_rao(model, hydro, omega=[5.0], beta=BETA)
    with pytest.raises(ModelError, match="unknown response"):
        solve_rao(model, hydro, responses=["nope"])
    deep = StageModel(model.name, model.bodies, model.connectors, model.hinges,
                      water_depth=76.0)
    with pytest.raises(ModelError, match="water_depth"):
        solve_rao(deep, hydro)
    lonely = StageModel("lonely", (RigidBody("x", 1.0, [0, 0, 0], radii_of_gyration=[1, 1, 1]),))
    with pytest.raises(ModelError, match="not in equilibrium"):
        solve_statics(lonely)


def test_default_grid_is_the_database_grid() -> None:
    model, hydro = crane_with_db()
    res = solve_rao(model, hydro)
    np.testing.assert_array_equal(res.omega, W)
    np.testing.assert_allclose(res.beta, BETA)
    assert res.values.shape == (W.size, BETA.size, len(res.names))
    assert "vessel.heave" in res.names and "hoist.tension" in res.names


def test_skew_matches_cross_product() -> None:
    rng = np.random.default_rng(0)
    a, b = rng.normal(size=3), rng.normal(size=3)
    np.testing.assert_allclose(skew(a) @ b, np.cross(a, b))


def test_imposed_motion_inputs_about_a_point() -> None:
    """Inputs about a point P of the driver: a pitch θ about P is the CoG's pitch θ plus a
    surge (G − P) × θ, so H_P(pitch) = H_G(pitch) + (z_G − z_P) H_G(surge)."""
    tip = RigidBody("tip", 0.0, [0.0, 0.0, 5.0], kind="prescribed",
                    motion=PrescribedMotion("x"), points={"axle": [0.0, 0.0, 0.0]})
    load = RigidBody("load", 1e5, [0.0, 0.0, -30.0], radii_of_gyration=[2, 2, 2])
    wire = Connector("w", Attachment("tip", "axle"), Attachment("load", "cog"), stiffness=5e7,
                     damping=1e5)
    model = StageModel("p", (tip, load), (wire,))
    w = np.linspace(0.2, 5.0, 9)
    at_g = imposed_motion_transfer(model, "tip", w)
    at_p = imposed_motion_transfer(model, "tip", w, point="axle")
    for name in ("load.surge", "load.heave", "w.tension"):
        np.testing.assert_allclose(at_p.sel(name, "pitch"),
                                   at_g.sel(name, "pitch") + 5.0 * at_g.sel(name, "surge"),
                                   rtol=1e-10, atol=1e-12 * np.max(np.abs(at_g.values)))
        np.testing.assert_allclose(at_p.sel(name, "heave"), at_g.sel(name, "heave"), rtol=1e-12)

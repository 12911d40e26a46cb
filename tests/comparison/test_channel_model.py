"""Channel transfer functions: kinematics, frames, gravity term, tensions (analytic)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from liftcast.core.channel_model import (
    ChannelModelError,
    channel_transfer_functions,
    model_frequency_range,
)
from liftcast.core.constants import G
from liftcast.core.model import Attachment, Connector, PrescribedMotion, RigidBody, StageModel
from liftcast.core.rao import DisplacementRAO
from liftcast.core.records import Channel
from liftcast.core.signals import rotation_matrix
from tests.sim.crane_sim import analytic_vessel_rao, thesis_sb_free_hanging, vertical_chain
from tests.sim.model_from_sim import model_from_sim, rao_table, sim_static

T = np.arange(3.0)
W = np.linspace(0.2, 2.0, 10)
BETAS = np.deg2rad([0.0, 60.0, 150.0, 270.0])


def ch(name: str, kind: str, **kw) -> Channel:
    return Channel(name, kind, T, np.zeros(3), **kw)


def vessel_model(orientation: tuple[float, float] = (0.0, 0.0)
                 ) -> tuple[StageModel, DisplacementRAO]:
    """A prescribed vessel with the analytic RAO at its origin O = (10, 2, -3)."""
    origin = np.array([10.0, 2.0, -3.0])
    rao = rao_table(analytic_vessel_rao(), np.linspace(0.1, 3.0, 60),
                    np.deg2rad(np.arange(0, 360, 30.0)), origin=origin)
    body = RigidBody("vessel", 0.0, origin, kind="prescribed", orientation=orientation,
                     motion=PrescribedMotion(rao=rao))
    return StageModel("v", (body,)), rao


def rao_at(rao: DisplacementRAO, omega: np.ndarray, beta: np.ndarray) -> np.ndarray:
    """(nω, nβ, 6) RAO of the origin, evaluated with the analytic function."""
    fn = analytic_vessel_rao()
    return np.stack([fn(omega, np.full(omega.size, b)) for b in beta], axis=1)


def test_point_motion_is_rigid_body_kinematics() -> None:
    model, rao = vessel_model()
    p = np.array([-30.0, 12.0, 80.0])
    chans = [ch(f"d{i}", "displacement", body="vessel", point=p, point_frame="global",
                axis=np.eye(3)[i]) for i in range(3)]
    w = rao.omega[2:50:5]  # on the table's grid, where interpolation is exact
    h = channel_transfer_functions(model, None, chans, w, BETAS).values
    q = rao_at(rao, w, BETAS)
    # u_P = u_O + θ × (P − O)
    u = q[..., :3] + np.cross(q[..., 3:], p - rao.origin)
    assert np.max(np.abs(u)) > 0.1
    np.testing.assert_allclose(h, u, rtol=1e-9, atol=1e-12)


def test_acceleration_and_rates_are_time_derivatives() -> None:
    model, _ = vessel_model()
    p = np.array([5.0, -4.0, 30.0])
    chans = [ch("d", "displacement", body="vessel", point=p, point_frame="global",
                axis=np.array([0.3, 0.4, 0.866])),
             ch("a", "acceleration", body="vessel", point=p, point_frame="global",
                axis=np.array([0.3, 0.4, 0.866])),
             ch("r", "angle", body="vessel", axis=np.array([1.0, 1.0, 0.0])),
             ch("rr", "angular_rate", body="vessel", axis=np.array([1.0, 1.0, 0.0])),
             ch("v", "velocity", body="vessel", point=p, point_frame="global",
                axis=np.array([0.3, 0.4, 0.866]))]
    h = channel_transfer_functions(model, None, chans, W, BETAS).values
    iw = 1j * W[:, None]
    np.testing.assert_allclose(h[..., 1], iw**2 * h[..., 0], rtol=1e-12)
    np.testing.assert_allclose(h[..., 3], iw * h[..., 2], rtol=1e-12)
    np.testing.assert_allclose(h[..., 4], iw * h[..., 0], rtol=1e-12)


def test_local_axes_rotate_with_the_body_and_the_mounting() -> None:
    """A body turned 90° about z: its local x is global y; a sensor mounted with 90° yaw
    on a level body measures along y too."""
    turned, _ = vessel_model(orientation=(math.pi / 2, 0.0))
    level, _ = vessel_model()
    local_pt = np.array([3.0, -2.0, 5.0])
    a = channel_transfer_functions(turned, None, [
        ch("lx", "displacement", body="vessel", point=local_pt, axis=np.array([1.0, 0, 0]),
           axis_frame="local")], W, BETAS).values[..., 0]
    glob_pt = turned.body("vessel").cog + turned.body("vessel").rotation @ local_pt
    b = channel_transfer_functions(level, None, [
        ch("gy", "displacement", body="vessel", point=glob_pt, point_frame="global",
           axis=np.array([0.0, 1.0, 0.0]))], W, BETAS).values[..., 0]
    c = channel_transfer_functions(level, None, [
        ch("my", "displacement", body="vessel", point=glob_pt, point_frame="global",
           axis=np.array([1.0, 0, 0]), orientation=np.array([0, 0, math.pi / 2]))],
        W, BETAS).values[..., 0]
    np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(c, b, rtol=1e-12, atol=1e-15)


@settings(max_examples=25, deadline=None)
@given(st.floats(-math.pi, math.pi), st.floats(-1.2, 1.2), st.floats(-math.pi, math.pi))
def test_strapped_down_accelerometer_gravity_term(roll: float, pitch: float, yaw: float) -> None:
    """Specific force along a body-fixed axis n: n·a + g (n × e_z)·θ (first order)."""
    model, _ = vessel_model()
    n = rotation_matrix(np.array([roll, pitch, yaw])) @ np.array([1.0, 0.0, 0.0])
    p = np.array([0.0, 0.0, 40.0])
    raw = ch("raw", "acceleration", body="vessel", point=p, point_frame="global", axis=n,
             axis_frame="local")
    dyn = ch("dyn", "acceleration", body="vessel", point=p, point_frame="global", axis=n,
             axis_frame="local")
    h = channel_transfer_functions(model, None, [raw, dyn], W, BETAS,
                                   specific_force={"dyn": False}).values
    theta = channel_transfer_functions(model, None, [
        ch(f"t{i}", "angle", body="vessel", axis=np.eye(3)[i]) for i in range(3)],
        W, BETAS).values
    expected = h[..., 1] + G * theta @ np.cross(n, [0.0, 0.0, 1.0])
    np.testing.assert_allclose(h[..., 0], expected, rtol=1e-10, atol=1e-14)


def test_pitching_level_x_accelerometer_reads_minus_g_theta() -> None:
    """Bow-down pitch θ tilts a level x accelerometer down: it reads −g θ of gravity."""
    model, _ = vessel_model()
    p = model.body("vessel").cog
    raw = ch("raw", "acceleration", body="vessel", point=p, point_frame="global",
             axis=np.array([1.0, 0, 0]), axis_frame="local")
    glob = ch("g", "acceleration", body="vessel", point=p, point_frame="global",
              axis=np.array([1.0, 0, 0]))
    pitch = ch("p", "angle", body="vessel", axis=np.array([0, 1.0, 0]))
    h = channel_transfer_functions(model, None, [raw, glob, pitch], W, BETAS).values
    np.testing.assert_allclose(h[..., 0] - h[..., 1], -G * h[..., 2], rtol=1e-12)


def test_vertical_chain_transmissibility_and_hook_load() -> None:
    """Load/tip heave and hoist tension of the sim twin equal the analytic 2-dof chain."""
    system = thesis_sb_free_hanging(hoist_damping=2e6)
    rao = rao_table(analytic_vessel_rao(), np.linspace(0.05, 8.0, 400),
                    np.deg2rad(np.arange(0, 360, 15.0)))
    model = model_from_sim(system, rao)
    st_ = sim_static(system)
    chain = vertical_chain(system, st_, W)
    chans = [ch("lz", "displacement", body="load", axis=np.array([0, 0, 1.0])),
             ch("tz", "displacement", body="tip", axis=np.array([0, 0, 1.0])),
             ch("bz", "displacement", body="block", axis=np.array([0, 0, 1.0])),
             ch("hook", "tension", connectors=("hoist",)),
             ch("gsum", "tension", connectors=("grommet0", "grommet1")),
             ch("g0", "tension", connectors=("grommet0",)),
             ch("g1", "tension", connectors=("grommet1",))]
    h = channel_transfer_functions(model, None, chans, W, [math.pi]).values[:, 0]
    np.testing.assert_allclose(h[:, 0] / h[:, 1], chain["load_transfer"], rtol=1e-9)
    np.testing.assert_allclose(h[:, 2] / h[:, 1], chain["block_transfer"], rtol=1e-9)
    # hoist: (k + iωc)(u_tip − u_block) along the vertical line
    k, c = st_["stiffness"]["hoist"], st_["damping"]["hoist"]
    np.testing.assert_allclose(h[:, 3], (k + 1j * W * c) * (h[:, 1] - h[:, 2]), rtol=1e-9)
    np.testing.assert_allclose(h[:, 4], h[:, 5] + h[:, 6], rtol=1e-12)
    # block equilibrium: hoist = grommets' vertical sum + block inertia
    m_b = system.block_mass
    cos_a = math.cos(math.radians(21.0))
    resid = h[:, 3] - (-(W**2) * m_b * h[:, 2]) - h[:, 4] * cos_a
    assert np.max(np.abs(resid)) < 1e-3 * np.max(np.abs(h[:, 3]))


def test_bad_channels_name_the_problem() -> None:
    model, _ = vessel_model()
    with pytest.raises(ChannelModelError, match=r"channel 'x'\.body: unknown body 'hull'"):
        channel_transfer_functions(model, None, [ch("x", "angle", body="hull",
                                                    axis=np.array([1.0, 0, 0]))], W, BETAS)
    with pytest.raises(ChannelModelError, match="unknown connector"):
        channel_transfer_functions(model, None, [ch("t", "tension", connectors=("hoist",))],
                                   W, BETAS)
    with pytest.raises(ChannelModelError, match="channels: unknown channel"):
        channel_transfer_functions(model, None, [ch("x", "angle", body="vessel",
                                                    axis=np.array([1.0, 0, 0]))], W, BETAS,
                                   channels=["y"])
    with pytest.raises(ChannelModelError, match="omega"):
        channel_transfer_functions(model, None, [ch("x", "angle", body="vessel",
                                                    axis=np.array([1.0, 0, 0]))], [0.0], BETAS)
    with pytest.raises(ChannelModelError, match="model"):  # outside the RAO table
        channel_transfer_functions(model, None, [ch("x", "angle", body="vessel",
                                                    axis=np.array([1.0, 0, 0]))], [5.0], BETAS)


def test_frequency_range_of_the_model_data() -> None:
    model, rao = vessel_model()
    assert model_frequency_range(model) == (rao.omega[0], rao.omega[-1])
    free = StageModel("f", (RigidBody("b", 1.0, [0, 0, 0], radii_of_gyration=[1, 1, 1]),),
                      (Connector("s", Attachment("b"), Attachment(None, np.array([0, 0, 1.0])),
                                 stiffness=10.0),))
    assert model_frequency_range(free) == (0.0, np.inf)

"""Sensor orientation: rotation matrices and removal of gravity from accelerometers.

Rotation matrices here map **local → global** coordinates: ``x_global = R @ x_local``;
the columns of ``R`` are the sensor's local unit axes expressed in global axes (x bow,
y port, z up, ``docs/conventions.md``). All functions broadcast over leading (time)
axes: angles ``(..., 3)`` give matrices ``(..., 3, 3)``.

Two parametrisations are provided:

- :func:`rotation_matrix` — roll φ, pitch θ, yaw ψ [rad] about x, y, z, composed as
  ``R = Rz(ψ) Ry(θ) Rx(φ)``: the intrinsic z-y'-x'' sequence (turn by yaw, then pitch
  about the turned y axis, then roll about the twice-turned x axis), which equals the
  extrinsic x-y-z sequence. For small angles ``R ≈ I + [θ]×`` with ``θ = (φ, θ, ψ)``,
  i.e. the small rotations about global x, y, z of the conventions. This is what
  :func:`remove_gravity` uses.
- :func:`thesis_rotation` — thesis eqs. 4.1–4.3: ``A_rot = A_α A_β A_γ A_δ`` with
  ``A_α = Rz(α)``, ``A_β = Rx(β)``, ``A_γ = Rz(γ)``, ``A_δ = Rx(δ)``: the proper Euler
  z-x'-z'' sequence (α, β, γ) followed by an extra roll δ about the final local x axis.
  Note that, as printed, ``A_β`` turns about x; the thesis assigns the measured local
  pitch to β, which only holds once α and γ have turned the axes by ±90°. Use
  :func:`rotation_matrix` for roll/pitch/yaw signals.

Accelerometers measure **specific force** ``f = a − g_vec`` with ``g_vec = (0, 0, −g)``
in global axes: a sensor at rest with its z axis up reads ``(0, 0, +g)``. Hence
``a_global = R f_local − (0, 0, g)`` and ``a_local = f_local − Rᵀ (0, 0, g)`` (thesis
eq. 4.3, ``g_LCS = A_rot⁻¹ [0, 0, g]``).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from liftcast.core.constants import G
from liftcast.core.signals.filters import SignalError, as_signal

LOG = logging.getLogger(__name__)

FloatArray = npt.NDArray[np.float64]


def _angle(a: npt.ArrayLike, name: str) -> FloatArray:
    return as_signal(a, name)


def rot_x(angle: npt.ArrayLike) -> FloatArray:
    """Right-handed rotation by ``angle`` [rad] about x: shape ``(..., 3, 3)``."""
    a = _angle(angle, "angle")
    c, s = np.cos(a), np.sin(a)
    o, z = np.ones_like(a), np.zeros_like(a)
    return np.stack(
        [np.stack([o, z, z], -1), np.stack([z, c, -s], -1), np.stack([z, s, c], -1)], -2
    )


def rot_y(angle: npt.ArrayLike) -> FloatArray:
    """Right-handed rotation by ``angle`` [rad] about y (turns z towards x)."""
    a = _angle(angle, "angle")
    c, s = np.cos(a), np.sin(a)
    o, z = np.ones_like(a), np.zeros_like(a)
    return np.stack(
        [np.stack([c, z, s], -1), np.stack([z, o, z], -1), np.stack([-s, z, c], -1)], -2
    )


def rot_z(angle: npt.ArrayLike) -> FloatArray:
    """Right-handed rotation by ``angle`` [rad] about z (turns x towards y)."""
    a = _angle(angle, "angle")
    c, s = np.cos(a), np.sin(a)
    o, z = np.ones_like(a), np.zeros_like(a)
    return np.stack(
        [np.stack([c, -s, z], -1), np.stack([s, c, z], -1), np.stack([z, z, o], -1)], -2
    )


def _angles3(angles: npt.ArrayLike, name: str = "angles") -> FloatArray:
    a = as_signal(angles, name)
    if a.shape[-1] != 3:
        raise SignalError(f"{name} must have a last axis of 3 (roll, pitch, yaw), got {a.shape}")
    return a


def rotation_matrix(angles: npt.ArrayLike) -> FloatArray:
    """Local→global matrix ``Rz(ψ) Ry(θ) Rx(φ)`` from ``angles = (..., [φ, θ, ψ])`` [rad]."""
    a = _angles3(angles)
    return rot_z(a[..., 2]) @ rot_y(a[..., 1]) @ rot_x(a[..., 0])


def angles_from_matrix(matrix: npt.ArrayLike) -> FloatArray:
    """Inverse of :func:`rotation_matrix`: ``(..., 3)`` roll, pitch, yaw [rad].

    Pitch is returned in [−π/2, π/2]; at exactly ±π/2 (gimbal lock) roll is set to 0.
    """
    r = as_signal(matrix, "matrix")
    if r.shape[-2:] != (3, 3):
        raise SignalError(f"matrix must have shape (..., 3, 3), got {r.shape}")
    pitch = np.arcsin(np.clip(-r[..., 2, 0], -1.0, 1.0))
    roll = np.arctan2(r[..., 2, 1], r[..., 2, 2])
    yaw = np.arctan2(r[..., 1, 0], r[..., 0, 0])
    return np.stack([roll, pitch, yaw], -1)


def thesis_rotation(
    alpha: npt.ArrayLike, beta: npt.ArrayLike, gamma: npt.ArrayLike, delta: npt.ArrayLike
) -> FloatArray:
    """Thesis eqs. 4.1–4.3: ``A_rot = Rz(α) Rx(β) Rz(γ) Rx(δ)`` (local → global).

    Parameters
    ----------
    alpha, beta, gamma : [rad] proper Euler angles of the z-x'-z'' sequence (thesis fig.
        4.9), typically the mean mounting orientation.
    delta : [rad] extra rotation about the resulting local x axis (local roll, eq. 4.2).
    """
    return rot_z(alpha) @ rot_x(beta) @ rot_z(gamma) @ rot_x(delta)


def _orientation_matrix(mean_orientation: npt.ArrayLike | None) -> FloatArray:
    if mean_orientation is None:
        return np.eye(3)
    m = as_signal(mean_orientation, "mean_orientation")
    if m.shape == (3,):
        return rotation_matrix(m)
    if m.shape == (3, 3):
        if not np.allclose(m @ m.T, np.eye(3), atol=1e-9) or np.linalg.det(m) < 0:
            raise SignalError("mean_orientation matrix must be a proper rotation (RᵀR = I, det +1)")
        return m
    raise SignalError(
        f"mean_orientation must be (3,) roll/pitch/yaw [rad] or a (3, 3) matrix, got {m.shape}"
    )


def sensor_rotation(
    angles: npt.ArrayLike, *, mean_orientation: npt.ArrayLike | None = None
) -> FloatArray:
    """Local→global matrix of a sensor: ``R(t) = R_mean @ rotation_matrix(angles(t))``.

    Parameters
    ----------
    angles : (..., 3) [rad] roll, pitch, yaw measured about the sensor's own axes (the
        thesis' filtered rotation signals in the LCS); with ``mean_orientation=None``
        they are the full orientation relative to the global axes.
    mean_orientation : optional mounting orientation: (3,) roll/pitch/yaw [rad] or a
        (3, 3) local→global matrix (e.g. ``rot_z(ψ) @ rot_y(-α)`` for a boom at ``α``,
        the body-frame convention of ``docs/conventions.md``).
    """
    r0 = _orientation_matrix(mean_orientation)
    return r0 @ rotation_matrix(angles)


def _vectors_and_rotation(
    vectors: npt.ArrayLike, rotation: npt.ArrayLike
) -> tuple[FloatArray, FloatArray]:
    """Checked ``(vectors (..., 3), rotation (..., 3, 3))`` of a frame change."""
    v = as_signal(vectors, "vectors")
    r = as_signal(rotation, "rotation")
    if v.shape[-1] != 3 or r.shape[-2:] != (3, 3):
        raise SignalError(
            f"need vectors (..., 3) and rotation (..., 3, 3), got {v.shape}, {r.shape}"
        )
    return v, r


def local_to_global(vectors: npt.ArrayLike, rotation: npt.ArrayLike) -> FloatArray:
    """``R @ v`` for every time step: vectors ``(..., 3)``, rotation ``(..., 3, 3)``."""
    v, r = _vectors_and_rotation(vectors, rotation)
    return np.einsum("...ij,...j->...i", r, v)


def global_to_local(vectors: npt.ArrayLike, rotation: npt.ArrayLike) -> FloatArray:
    """``Rᵀ @ v`` for every time step (inverse of :func:`local_to_global`)."""
    v, r = _vectors_and_rotation(vectors, rotation)
    return np.einsum("...ji,...j->...i", r, v)


@dataclass(frozen=True)
class DynamicAcceleration:
    """Accelerometer output with gravity removed.

    Attributes
    ----------
    local : (..., 3) [m/s²] dynamic acceleration in the sensor's (rotating) axes.
    global_ : (..., 3) [m/s²] dynamic acceleration in global axes (x bow, y port, z up).
    rotation : (..., 3, 3) local→global matrices used.
    """

    local: FloatArray
    global_: FloatArray
    rotation: FloatArray


def remove_gravity(
    acc_local: npt.ArrayLike,
    angles: npt.ArrayLike,
    *,
    mean_orientation: npt.ArrayLike | None = None,
    g: float = G,
) -> DynamicAcceleration:
    """Dynamic acceleration from specific-force samples and the sensor's orientation.

    Parameters
    ----------
    acc_local : (..., 3) [m/s²] accelerometer samples (specific force, gravity included,
        a level sensor at rest reads ``(0, 0, +g)``) in the sensor's local axes.
    angles : (..., 3) [rad] roll, pitch, yaw per time step (see :func:`sensor_rotation`).
    mean_orientation : optional mounting orientation (see :func:`sensor_rotation`).
    g : [m/s²] gravitational acceleration.

    Returns
    -------
    :class:`DynamicAcceleration` with ``local = f − Rᵀ(0, 0, g)`` and
    ``global_ = R f − (0, 0, g)``.
    """
    f = as_signal(acc_local, "acc_local")
    if f.shape[-1] != 3:
        raise SignalError(f"acc_local must have a last axis of 3, got {f.shape}")
    a = _angles3(angles)
    try:
        np.broadcast_shapes(f.shape, a.shape)
    except ValueError as exc:
        raise SignalError(f"acc_local {f.shape} and angles {a.shape} do not broadcast") from exc
    if not np.isfinite(g) or g <= 0:
        raise SignalError(f"g must be a positive acceleration in m/s², got {g!r}")
    rot = sensor_rotation(a, mean_orientation=mean_orientation)
    g_vec = np.array([0.0, 0.0, g])
    a_global = local_to_global(f, rot) - g_vec
    a_local = f - global_to_local(np.broadcast_to(g_vec, rot.shape[:-1]), rot)
    return DynamicAcceleration(local=a_local, global_=a_global, rotation=rot)

"""Model transfer functions of measured record channels (unit wave → what a sensor reads).

Each :class:`~liftcast.core.records.Channel` of a lift record is a linear functional of
a stage model's body dofs. This module turns the channels into solver
:class:`~liftcast.core.model.Response` objects, solves the model **once** for all of
them (:func:`liftcast.core.solver.solve_rao`) and combines the results into one complex
transfer function per channel, per metre of wave amplitude, under ``exp(+iωt)`` with the
phase a lead on the wave crest at the global origin (``docs/conventions.md``).

What a channel measures (axes ``n`` and points ``P`` as declared in the record):

- ``displacement`` [m]: ``n · u_P`` with ``u_P = u_G + θ × (P − G)``;
- ``velocity`` [m/s]: ``iω n · u_P``;
- ``acceleration`` [m/s²]: ``(iω)² n · u_P``; for an axis in **body-local** axes (a
  strapped-down accelerometer) optionally plus the gravity component of its tilt: such
  a sensor measures specific force ``Rᵀ (a + g e_z)``, whose first-order dynamic part
  along its axis is ``n · a + g (θ × n) · e_z = n · a + g θ · (n × e_z)`` (the mean
  ``g n_z`` is removed with the record's mean). Processed channels with gravity removed
  (thesis eq. 4.3) set ``specific_force`` to False for them;
- ``angle`` [rad] and ``angular_rate`` [rad/s]: ``n · θ`` and ``iω n · θ`` (small
  rotations; a rate gyro's body-axis rate is the global rate projected on its axis);
- ``tension`` [N]: the sum of the named connectors' dynamic tensions ``(k + iωc) Δl``
  (``includes_static`` only shifts the mean, which the comparison removes).

Frames: ``point_frame='local'`` points are relative to the body's CoG in its local axes
(``R = Rz(ψ)·Ry(−α)`` of the body's orientation); ``axis_frame='local'`` axes rotate
with the body's mean orientation. A sensor ``orientation`` (roll, pitch, yaw mounting
angles, ``R_m = Rz Ry Rx`` as :func:`liftcast.core.signals.rotation_matrix`) turns the
declared axis from sensor axes into the declared frame: ``n_frame = R_m · axis``.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np
import numpy.typing as npt

from liftcast.core.hydro import DOF_NAMES, HydroDatabase
from liftcast.core.model import ModelError, Response, StageModel
from liftcast.core.rao import DisplacementRAO
from liftcast.core.records import Channel, LiftRecord
from liftcast.core.signals.orientation import rotation_matrix
from liftcast.core.solver import RAOSet, solve_rao

LOG = logging.getLogger(__name__)

FloatArray = npt.NDArray[np.float64]
ComplexArray = npt.NDArray[np.complex128]

E_Z = np.array([0.0, 0.0, 1.0])
_UNITS = {"displacement": "m", "velocity": "m/s", "acceleration": "m/s^2",
          "angular_rate": "rad/s", "angle": "rad", "tension": "N"}


class ChannelModelError(ValueError):
    """A record channel cannot be mapped onto the stage model (names channel and field)."""


@dataclass(frozen=True, eq=False)
class ChannelGeometry:
    """Where a channel sits in the model, in global axes at the mean position.

    Attributes
    ----------
    name, kind : the channel's.
    body : model body (``None`` for tension channels).
    point : (3,) [m] global sensor point (motion channels).
    axis : (3,) unit global measuring axis (motion channels).
    local_axes : True if the axis rotates with the body (strapped-down sensor).
    connectors : tension channels: the summed connectors.
    """

    name: str
    kind: str
    body: str | None
    point: FloatArray | None
    axis: FloatArray | None
    local_axes: bool
    connectors: tuple[str, ...] = ()


def channel_geometry(model: StageModel, channel: Channel) -> ChannelGeometry:
    """Global point and axis of a record channel on ``model`` (mean position).

    Raises
    ------
    ChannelModelError
        Unknown body or connector, or a bad frame name.
    """
    name = channel.name
    if channel.kind == "tension":
        known = {c.name for c in model.connectors}
        missing = [c for c in channel.connectors if c not in known]
        if not channel.connectors or missing:
            raise ChannelModelError(
                f"channel {name!r}.connectors: unknown connector(s) {missing or '(none)'}; "
                f"the model has {sorted(known)}")
        return ChannelGeometry(name, "tension", None, None, None, False,
                               tuple(channel.connectors))
    if channel.kind not in _UNITS:
        raise ChannelModelError(f"channel {name!r}.kind: unknown kind {channel.kind!r}")
    if channel.body is None or channel.body not in model.body_names:
        raise ChannelModelError(
            f"channel {name!r}.body: unknown body {channel.body!r}; the model has "
            f"{list(model.body_names)}")
    body = model.body(channel.body)
    rot = body.rotation
    if channel.point is None:
        point = body.cog.copy()
    elif channel.point_frame == "local":
        point = body.cog + rot @ np.asarray(channel.point, dtype=float)
    elif channel.point_frame == "global":
        point = np.asarray(channel.point, dtype=float).copy()
    else:
        raise ChannelModelError(f"channel {name!r}.point_frame: must be 'local' or 'global', "
                                f"got {channel.point_frame!r}")
    if channel.axis is None:
        raise ChannelModelError(f"channel {name!r}.axis: a {channel.kind} channel needs an axis")
    axis = np.asarray(channel.axis, dtype=float)
    axis = axis / np.linalg.norm(axis)
    if channel.orientation is not None:
        axis = rotation_matrix(np.asarray(channel.orientation, dtype=float)) @ axis
    if channel.axis_frame == "local":
        axis = rot @ axis
        local = True
    elif channel.axis_frame == "global":
        local = False
    else:
        raise ChannelModelError(f"channel {name!r}.axis_frame: must be 'local' or 'global', "
                                f"got {channel.axis_frame!r}")
    return ChannelGeometry(name, channel.kind, channel.body, point, axis, local)


def _wants_gravity(specific_force: bool | Mapping[str, bool], geo: ChannelGeometry) -> bool:
    if geo.kind != "acceleration" or not geo.local_axes:
        return False
    if isinstance(specific_force, Mapping):
        return bool(specific_force.get(geo.name, True))
    return bool(specific_force)


def channel_responses(
    model: StageModel, channels: Sequence[Channel], *,
    specific_force: bool | Mapping[str, bool] = True,
) -> tuple[tuple[Response, ...], FloatArray, tuple[ChannelGeometry, ...]]:
    """Solver responses and the real combination matrix that makes the channels of them.

    Returns
    -------
    responses : unique :class:`Response` objects (point motions with their quantity,
        dof rotations, hook-load sums).
    combine : (nc, nr) real: ``channel_c = Σ_r combine[c, r] · response_r``.
    geometry : per channel, its :class:`ChannelGeometry`.
    """
    responses: list[Response] = []
    index: dict[tuple, int] = {}

    def use(key: tuple, make: object) -> int:
        if key not in index:
            index[key] = len(responses)
            responses.append(make())  # type: ignore[operator]
        return index[key]

    rows: list[dict[int, float]] = []
    geos: list[ChannelGeometry] = []
    g = float(model.gravity)
    for ch in channels:
        geo = channel_geometry(model, ch)
        geos.append(geo)
        row: dict[int, float] = {}
        if geo.kind == "tension":
            conns = geo.connectors
            j = use(("tension", conns), lambda c=conns: Response(
                f"__tension[{'+'.join(c)}]", "hook_load", connectors=c))
            row[j] = 1.0
        elif geo.kind in ("displacement", "velocity", "acceleration"):
            quantity = geo.kind
            p, n = geo.point, geo.axis
            assert p is not None and n is not None
            key = ("point", geo.body, tuple(np.round(p, 12)), tuple(np.round(n, 12)), quantity)
            k = len(index)
            j = use(key, lambda b=geo.body, p=p, n=n, q=quantity, k=k: Response(
                f"__point[{k}]", "point_motion", body=b, point=p, axis=n, quantity=q))
            row[j] = 1.0
            if _wants_gravity(specific_force, geo):
                coef = g * np.cross(n, E_Z)
                for d in range(3):
                    if abs(coef[d]) > 1e-15:
                        dof = DOF_NAMES[3 + d]
                        j = use(("dof", geo.body, dof, "displacement"),
                                lambda b=geo.body, dof=dof: Response(
                                    f"__dof[{b}.{dof}]", "dof", body=b, dof=dof))
                        row[j] = row.get(j, 0.0) + float(coef[d])
        else:  # angle, angular_rate
            quantity = "displacement" if geo.kind == "angle" else "velocity"
            n = geo.axis
            assert n is not None
            for d in range(3):
                if abs(n[d]) > 1e-15:
                    dof = DOF_NAMES[3 + d]
                    j = use(("dof", geo.body, dof, quantity),
                            lambda b=geo.body, dof=dof, q=quantity: Response(
                                f"__dof[{b}.{dof}.{q}]", "dof", body=b, dof=dof, quantity=q))
                    row[j] = row.get(j, 0.0) + float(n[d])
        rows.append(row)
    combine = np.zeros((len(channels), len(responses)))
    for c, row in enumerate(rows):
        for j, v in row.items():
            combine[c, j] = v
    return tuple(responses), combine, tuple(geos)


def channel_transfer_functions(
    model: StageModel,
    hydro: Mapping[str, HydroDatabase] | None,
    record: LiftRecord | Sequence[Channel],
    omega: npt.ArrayLike,
    beta: npt.ArrayLike,
    *,
    channels: Sequence[str] | None = None,
    motions: Mapping[str, DisplacementRAO] | None = None,
    specific_force: bool | Mapping[str, bool] = True,
) -> RAOSet:
    """Complex transfer functions from unit wave amplitude to each record channel.

    Parameters
    ----------
    model : the stage model (its own responses are ignored).
    hydro : hydrodynamic databases by name (``None`` for models of prescribed bodies only).
    record : a lift record, or its channels.
    omega : (nω,) [rad/s] frequencies, > 0.
    beta : (nβ,) [rad] vessel-relative wave propagation directions (``docs/conventions``).
    channels : names to use (default all, in record order).
    motions : displacement RAOs of prescribed bodies supplied by name.
    specific_force : local-axis acceleration channels include the gravity component of
        their tilt (raw accelerometers); ``False``, or a ``{channel: bool}`` mapping,
        for channels processed to dynamic acceleration.

    Returns
    -------
    :class:`~liftcast.core.solver.RAOSet` with ``names`` the channel names and
    ``values`` (nω, nβ, nc) [channel unit per m of wave amplitude].

    Raises
    ------
    ChannelModelError
        A channel does not fit the model, or the model cannot be solved on the grid.
    """
    all_channels = tuple(record.channels) if isinstance(record, LiftRecord) else tuple(record)
    if channels is not None:
        by_name = {c.name: c for c in all_channels}
        missing = [n for n in channels if n not in by_name]
        if missing:
            raise ChannelModelError(f"channels: unknown channel(s) {missing}; the record has "
                                    f"{list(by_name)}")
        chosen = tuple(by_name[n] for n in channels)
    else:
        chosen = all_channels
    if not chosen:
        raise ChannelModelError("channels: no channel to model")
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    b = np.atleast_1d(np.asarray(beta, dtype=float))
    if w.ndim != 1 or np.any(~np.isfinite(w)) or np.any(w <= 0):
        raise ChannelModelError("omega: frequencies must be finite and > 0 rad/s")
    responses, combine, _ = channel_responses(model, chosen, specific_force=specific_force)
    solvable = replace(model, responses=responses)
    try:
        raos = solve_rao(solvable, hydro, omega=w, beta=b, motions=motions,
                         responses=[r.name for r in responses])
    except ModelError as exc:
        raise ChannelModelError(f"model: {exc}") from exc
    except ValueError as exc:  # grid outside the hydro/RAO data, heading not covered
        raise ChannelModelError(f"model: {exc}") from exc
    values = raos.values @ combine.T.astype(complex)
    return RAOSet(raos.omega, raos.beta, tuple(c.name for c in chosen), values,
                  tuple(_UNITS[c.kind] for c in chosen))


def model_frequency_range(
    model: StageModel, hydro: Mapping[str, HydroDatabase] | None = None,
    motions: Mapping[str, DisplacementRAO] | None = None,
) -> tuple[float, float]:
    """[rad/s] frequency range covered by all hydrodynamic and motion data of a model.

    ``(0, inf)`` when the model needs none (only free bodies and fixed points).
    """
    lo, hi = 0.0, np.inf
    hydro = hydro or {}
    motions = motions or {}
    for b in model.bodies:
        grid = None
        if b.hydro is not None and b.hydro.database in hydro:
            grid = hydro[b.hydro.database].omega
        elif b.motion is not None:
            spec = b.motion.rao
            rao = motions.get(spec) if isinstance(spec, str) else spec
            if rao is not None:
                grid = rao.omega
        if grid is not None and grid.size:
            lo, hi = max(lo, float(grid[0])), min(hi, float(grid[-1]))
    return lo, hi


__all__ = [
    "ChannelGeometry", "ChannelModelError", "channel_geometry", "channel_responses",
    "channel_transfer_functions", "model_frequency_range",
]

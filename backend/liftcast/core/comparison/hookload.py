"""Hook load from measured relative motion (thesis §5.3, eqs. 5.2–5.4; Table 7.1).

σ of a tension channel calculated from the measured motions of the hoist's ends with the
quasi-static block equilibrium, next to its measured and modelled σ. Forces in N,
frequencies in rad/s.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from liftcast.core.assembly import solve_statics
from liftcast.core.channel_model import E_Z, channel_geometry
from liftcast.core.comparison.jsonable import _num
from liftcast.core.hydro import point_transfer_matrix, skew
from liftcast.core.model import StageModel
from liftcast.core.records import Channel, LiftRecord
from liftcast.core.signals.filters import SignalError, bandpass_fft
from liftcast.core.signals.hookload import EquilibriumError, block_equilibrium
from liftcast.core.signals.integrate import integrate_fd
from liftcast.core.signals.resample import resample_to_common

FloatArray = npt.NDArray[np.float64]
TWO_PI = 2.0 * np.pi


@dataclass(frozen=True)
class HookLoadCheck:
    """σ of a hook-load channel: measured, modelled and calculated from measured motion.

    ``sigma_calc`` is the band-passed hoist tension of the quasi-static block equilibrium
    (:func:`liftcast.core.signals.block_equilibrium`) driven by the measured motions of
    the hoist's upper end and the grommets' lower ends; ``None`` with ``note`` saying
    what is missing when the record does not determine those motions.

    Attributes
    ----------
    channel : the tension channel; hoist : its connector; grommets : connectors from the
        block to the load.
    sigma_meas, sigma_model, sigma_calc : [N] standard deviations in the analysis band.
    used_channels : motion channels the calculation used.
    note : why ``sigma_calc`` is missing, or how it was obtained.
    """

    channel: str
    hoist: str | None
    grommets: tuple[str, ...]
    sigma_meas: float
    sigma_model: float
    sigma_calc: float | None
    used_channels: tuple[str, ...] = ()
    note: str = ""

    def to_dict(self) -> dict[str, Any]:
        return {"channel": self.channel, "hoist": self.hoist, "grommets": list(self.grommets),
                "sigma_meas_N": _num(self.sigma_meas), "sigma_model_N": _num(self.sigma_model),
                "sigma_calc_N": None if self.sigma_calc is None else _num(self.sigma_calc),
                "used_channels": list(self.used_channels), "note": self.note}


def _hoist_topology(model: StageModel, connectors: Sequence[str]
                    ) -> tuple[Any, str, list[Any]] | str:
    """(hoist connector, block body, grommet connectors), or a reason string."""
    if len(connectors) != 1:
        return ("the channel sums several connectors; the block equilibrium takes one hoist "
                "per block")
    hoist = model.connector(connectors[0])
    for end in (hoist.b, hoist.a):
        if end.body is None or model.body(end.body).kind != "free":
            continue
        grommets = [c for c in model.connectors if not c.slack and c.name != hoist.name
                    and end.body in (c.a.body, c.b.body)]
        if grommets:
            return hoist, end.body, grommets
    return f"connector {hoist.name!r} does not hang a free block carrying other connectors"


def _motion_rows(model: StageModel, chans: Sequence[Channel], body: str,
                 specific_force: bool | Mapping[str, bool]
                 ) -> list[tuple[int, FloatArray, str, FloatArray | None]]:
    """Channels on ``body`` usable for its rigid-body motion.

    Returns ``(index, row (6,), how, gravity)``: ``row`` maps the body's CoG dofs to the
    channel (displacement-like), ``how`` says how to turn the signal into that
    (``displacement``, ``angle``: band-pass; ``acceleration``: integrate twice;
    ``angular_rate``: once) and ``gravity`` is ``g (n × e_z)`` for a strapped-down
    accelerometer whose tilt term must be removed with the measured rotations first.
    """
    b = model.body(body)
    out = []
    for i, ch in enumerate(chans):
        if ch.kind == "tension" or ch.body != body:
            continue
        geo = channel_geometry(model, ch)
        n = geo.axis
        assert n is not None
        grav = None
        if ch.kind in ("displacement", "velocity", "acceleration"):
            if ch.kind == "acceleration" and geo.local_axes and (
                    specific_force.get(ch.name, True) if isinstance(specific_force, Mapping)
                    else specific_force):
                grav = model.gravity * np.cross(n, E_Z)
            assert geo.point is not None
            row = np.concatenate([n, -(n @ skew(geo.point - b.cog))])
            how = ch.kind
        else:
            row = np.concatenate([np.zeros(3), n])
            how = "angle" if ch.kind == "angle" else "angular_rate"
        out.append((i, row, how, grav))
    return out


def _in_row_space(target: FloatArray, rows: FloatArray) -> bool:
    if rows.size == 0:
        return not np.any(target)
    resid = target - target @ np.linalg.pinv(rows) @ rows
    return bool(np.max(np.abs(resid)) <= 1e-6 * (1.0 + np.max(np.abs(target))))


def _longest_valid_run(valid: npt.NDArray[np.bool_]) -> slice:
    edges = np.flatnonzero(np.diff(np.concatenate([[0], valid.astype(int), [0]])))
    starts, ends = edges[::2], edges[1::2]
    k = int(np.argmax(ends - starts))
    return slice(int(starts[k]), int(ends[k]))


def hook_load_from_motion(
    record: LiftRecord, model: StageModel, channel: str, *, band_rad_s: tuple[float, float],
    rate_hz: float, specific_force: bool | Mapping[str, bool] = True,
) -> tuple[FloatArray | None, FloatArray | None, str, tuple[str, ...]]:
    """Hoist tension [N] from the measured motions via the block equilibrium (eqs. 5.2–5.4).

    The motions of the hoist's upper end and the grommets' lower ends are reconstructed
    from the record's motion channels on their bodies (least squares on the rigid-body
    dofs; displacements and angles band-passed, accelerations and rates integrated in
    the band), added to the static geometry, and the block is put in static equilibrium
    at every time step between the hoist (``EA = k l0``, ``l0 = d − T/k`` from the
    model's statics) and the grommets.

    Returns
    -------
    (time [s], hoist tension fluctuation [N] band-passed, note, used channels); the two
    arrays are ``None`` when the motions are not determined by the channels.
    """
    ch = record.channel(channel)
    topo = _hoist_topology(model, ch.connectors)
    if isinstance(topo, str):
        return None, None, topo, ()
    hoist, block, grommets = topo
    block_end = hoist.b if hoist.b.body == block else hoist.a
    top_end = hoist.a if block_end is hoist.b else hoist.b
    needed = [(top_end.body, model.attachment_point(top_end))]
    for c in grommets:
        far = c.b if c.a.body == block else c.a
        needed.append((far.body, model.attachment_point(far)))
    motion_ch = [c for c in record.channels if c.kind != "tension"]
    lo, hi = band_rad_s
    per_body: dict[str, tuple[FloatArray, list[int], list[str], list[FloatArray | None]]] = {}
    for body, _ in needed:
        if body is None or body in per_body:
            continue
        rows = _motion_rows(model, motion_ch, body, specific_force)
        rot_rows = np.array([r[3:] for _, r, h, _ in rows if h in ("angle", "angular_rate")]
                            ).reshape(-1, 3)
        # A strapped-down accelerometer is usable once its tilt term is observable.
        rows = [r for r in rows if r[3] is None or _in_row_space(r[3], rot_rows)]
        if not rows:
            return None, None, f"no usable motion channel on body {body!r}", ()
        a = np.array([r for _, r, _, _ in rows])
        per_body[body] = (a, [i for i, _, _, _ in rows], [h for _, _, h, _ in rows],
                          [gv for _, _, _, gv in rows])
    ops: list[tuple[FloatArray, str | None, FloatArray]] = []
    for body, p in needed:
        if body is None:
            ops.append((np.zeros((3, 6)), None, p))
            continue
        a = per_body[body][0]
        t_op = point_transfer_matrix(p - model.body(body).cog)[:3]
        pinv = np.linalg.pinv(a)
        resid = t_op - t_op @ pinv @ a
        if np.max(np.abs(resid)) > 1e-6 * (1.0 + np.max(np.abs(t_op))):
            return None, None, (f"the motion channels on {body!r} do not determine the motion "
                                f"of point {np.round(p, 3).tolist()} (need translations there "
                                "or enough channels for the rotations)"), ()
        ops.append((t_op @ pinv, body, p))
    used = sorted({i for _, idx, _, _ in per_body.values() for i in idx})
    chans = [motion_ch[i] for i in used]
    res = resample_to_common([c.time for c in chans], [c.values for c in chans], rate_hz=rate_hz,
                             method="fft", names=[c.name for c in chans])
    run = _longest_valid_run(res.all_valid)
    x = res.values[:, run]
    t = res.time_s[run]
    if t.size < 16:
        return None, None, "the motion channels share too short a gap-free stretch", ()
    pos = {c.name: k for k, c in enumerate(chans)}
    series: dict[str, FloatArray] = {}
    for body, (a, idx, how, grav) in per_body.items():
        sig: list[FloatArray | None] = []
        for i, kind in zip(idx, how, strict=True):
            xi = x[pos[motion_ch[i].name]]
            xi = xi - xi.mean()
            if kind in ("displacement", "angle"):
                y = bandpass_fft(xi, rate_hz, omega_low=lo, omega_high=hi, end_taper=0.05)
            elif kind in ("angular_rate", "velocity"):
                y = integrate_fd(xi, rate_hz, n=1, omega_highpass=lo, omega_lowpass=hi,
                                 taper=0.2)
            else:
                y = None  # accelerations: after the rotations are known
            sig.append(y)
        rot = [k for k, h in enumerate(how) if h in ("angle", "angular_rate")]
        theta = None
        if rot:
            theta = np.linalg.pinv(a[rot, 3:]) @ np.array([sig[k] for k in rot])
        for k, (i, kind) in enumerate(zip(idx, how, strict=True)):
            if kind != "acceleration":
                continue
            xi = x[pos[motion_ch[i].name]]
            xi = xi - xi.mean()
            if grav[k] is not None and theta is not None:
                # remove the tilt's gravity component g (n × e_z)·θ (band-limited angles)
                xi = bandpass_fft(xi, rate_hz, omega_low=lo, omega_high=hi, end_taper=0.05)
                xi = xi - grav[k] @ theta
            sig[k] = integrate_fd(xi, rate_hz, n=2, omega_highpass=lo, omega_lowpass=hi,
                                  taper=0.2)
        series[body] = np.array(sig)
    p_pts = []
    for op, body, p in ops:
        u = np.zeros((t.size, 3)) if body is None else (op @ series[body]).T
        p_pts.append(p[None, :] + u)
    statics = solve_statics(model)

    def spring(c: Any) -> tuple[float, float]:
        pa, pb = model.attachment_point(c.a), model.attachment_point(c.b)
        d = float(np.linalg.norm(pb - pa))
        k, tension = statics.axial_stiffness[c.name], statics.tensions[c.name]
        l0 = d - tension / k
        return k * l0, l0

    ea_h, l_h = spring(hoist)
    eg = np.array([spring(c) for c in grommets])
    try:
        eq = block_equilibrium(p_pts[0], np.stack(p_pts[1:], axis=1), ea_hoist=ea_h,
                               l_hoist=l_h, ea_grommets=eg[:, 0], l_grommets=eg[:, 1],
                               block_mass=model.body(block).mass, g=model.gravity,
                               initial=model.body(block).cog)
    except (EquilibriumError, SignalError) as exc:
        return None, None, f"block equilibrium failed: {exc}", ()
    fluct = bandpass_fft(eq.hoist_tension - eq.hoist_tension.mean(), rate_hz, omega_low=lo,
                         omega_high=hi, end_taper=0.05)
    # Drop the tapered ends of the filters (two periods of the low band edge each side).
    cut = min(int(2 * TWO_PI / lo * rate_hz), t.size // 4)
    note = (f"block equilibrium from {len(chans)} motion channel(s); hoist EA {ea_h:.4g} N, "
            f"l0 {l_h:.4g} m")
    return t[cut:t.size - cut], fluct[cut:t.size - cut], note, tuple(c.name for c in chans)


def _grommet_names(model: StageModel, connectors: Sequence[str]) -> tuple[str, ...]:
    topo = _hoist_topology(model, connectors) if connectors else "none"
    return () if isinstance(topo, str) else tuple(c.name for c in topo[2])

"""Assembly of a stage model's equations of motion, and its statics.

For the active bodies (``free`` and ``floating``; six dofs each at the CoG in global
axes, see :mod:`liftcast.core.model`) this module builds

``[−ω² (M + A(ω)) + iω (B(ω) + B_ext + B_conn) + C_total] x = F(ω, β) − Z_p x_p``

where ``x_p`` are the imposed motions of the ``prescribed`` bodies (one-way: their own
equations are dropped) and hinges are eliminated exactly: ``x = N ξ + P x_p`` with ``N``
a basis of the null space of the constraint matrix.

Stiffness ``C_total`` is the sum of

- the buoyancy part of the hydrostatics, moved from the database's reference points to
  the CoGs (:meth:`~liftcast.core.hydro.HydroDatabase.with_reference_points`, which adds
  ``ρ g V (z_ref − z_G)`` so that roll stiffness about the CoG is ``ρ g V GM``). The
  weight acts at the CoG, the dofs' reference point, so it adds nothing;
- connector line stiffness ``k e eᵀ + (T/d)(I − e eᵀ)`` on the relative motion of the
  two ends (axial, and geometric: the pendulum stiffness of a line under tension);
- the *lever-arm* stiffness of every static load acting away from a body's CoG: a force
  ``F`` at arm ``r`` gives ``−S(F) S(r)`` in the body's rotation block (connector
  pretensions, hinge reaction forces). This is the term that makes ``C_total`` symmetric
  for a system in static equilibrium (the skew parts ``½ S(r × F)`` add up to half the
  body's net static moment) and gives, for example, the ``−c M_boom g`` term of thesis
  eq. 6.1 for a boom pivoting about its hinge. Reaction couples of rotational hinge
  constraints add the stiffness of the force pair on the pin that carries them
  (:func:`couple_stiffness`);
- extra stiffness (mooring, DP) and free-surface corrections given per body.

Statics (thesis §3.3.4, eqs. 3.2–3.3): :func:`solve_statics` finds the connector
pretensions and hinge reactions that carry the weights of the free bodies (the suspended
chain load → grommets → block → hoist → boom tip, the booms on their suspension and
hinge) with floating and prescribed bodies held (their ballast carries the hook loads);
:func:`loaded_vessel_mass_cog` gives the crane vessel's loaded mass and CoG.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt
import scipy.linalg

from liftcast.core.conventions import incident_wave_phase_factor
from liftcast.core.hydro import (
    DOF_NAMES,
    HydroDatabase,
    frequency_weights,
    heading_weights,
    lever_arm_stiffness,
    point_transfer_matrix,
    skew,
    yaw_rotation,
)
from liftcast.core.model import COG, Attachment, Connector, ModelError, RigidBody, StageModel
from liftcast.core.rao import DisplacementRAO

LOG = logging.getLogger(__name__)

FloatArray = npt.NDArray[np.float64]
ComplexArray = npt.NDArray[np.complex128]

#: Statics: an out-of-balance load above this fraction of the loads is reported ...
STATICS_RTOL = 1e-6
#: ... and above this one refused (a mechanism under load rather than drawing tolerance).
STATICS_WARN = 1e-2
#: A static mode that would deflect more than this [m] (or a tenth of the longest
#: connector) under its load is treated as a mechanism: it carries nothing.
STATICS_MAX_DEFLECTION = 2.0


# -- dof layout -------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class DofLayout:
    """Where each body's six dofs sit in the full vector ``[x_active, x_prescribed]``.

    Attributes
    ----------
    active : names of the free and floating bodies (model order), dofs ``0 … 6 na − 1``.
    prescribed : names of the prescribed bodies, dofs ``6 na …``.
    """

    active: tuple[str, ...]
    prescribed: tuple[str, ...]

    @classmethod
    def of(cls, model: StageModel) -> DofLayout:
        return cls(tuple(b.name for b in model.bodies if b.kind != "prescribed"),
                   tuple(b.name for b in model.bodies if b.kind == "prescribed"))

    @property
    def n_active(self) -> int:
        return 6 * len(self.active)

    @property
    def n_prescribed(self) -> int:
        return 6 * len(self.prescribed)

    @property
    def n_all(self) -> int:
        return self.n_active + self.n_prescribed

    def start(self, body: str) -> int:
        """First index of ``body`` in the full vector."""
        if body in self.active:
            return 6 * self.active.index(body)
        if body in self.prescribed:
            return self.n_active + 6 * self.prescribed.index(body)
        raise ModelError(f"unknown body {body!r}")

    def labels(self, *, prescribed: bool = False) -> list[str]:
        """``body.dof`` labels of the active (or also prescribed) dofs."""
        names = self.active + (self.prescribed if prescribed else ())
        return [f"{b}.{d}" for b in names for d in DOF_NAMES]


def point_operator(layout: DofLayout, body: RigidBody, point: npt.ArrayLike) -> FloatArray:
    """(3, n_all) matrix giving the global displacement of a body point from all dofs."""
    j = np.zeros((3, layout.n_all))
    s = layout.start(body.name)
    j[:, s:s + 3] = np.eye(3)
    j[:, s + 3:s + 6] = -skew(np.asarray(point, dtype=float) - body.cog)
    return j


@dataclass(frozen=True, eq=False)
class ConnectorGeometry:
    """Static line of a connector: ends, unit vector ``e`` from a to b, distance."""

    name: str
    point_a: FloatArray
    point_b: FloatArray
    e: FloatArray
    distance: float


def connector_geometry(model: StageModel, c: Connector) -> ConnectorGeometry:
    pa, pb = model.attachment_point(c.a), model.attachment_point(c.b)
    d = float(np.linalg.norm(pb - pa))
    return ConnectorGeometry(c.name, pa, pb, (pb - pa) / d, d)


def _end_operator(model: StageModel, layout: DofLayout, end: Attachment,
                  point: FloatArray) -> FloatArray:
    if end.body is None:
        return np.zeros((3, layout.n_all))
    return point_operator(layout, model.body(end.body), point)


def relative_operator(model: StageModel, layout: DofLayout, c: Connector,
                      geo: ConnectorGeometry) -> FloatArray:
    """(3, n_all): displacement of end b minus end a."""
    return (_end_operator(model, layout, c.b, geo.point_b)
            - _end_operator(model, layout, c.a, geo.point_a))


# -- statics ----------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class StaticSolution:
    """Static connector tensions and hinge reactions of a stage.

    Attributes
    ----------
    tensions : [N] static tension of every non-slack connector (> 0 pulls the ends
        together; a support in compression is negative).
    axial_stiffness : [N/m] of every non-slack connector at that tension.
    hinge_forces : [N] force on each hinge's ``body_a`` from ``body_b`` (or the ground),
        global axes; zero for hinges between two held (floating/prescribed) bodies.
    hinge_moments : [N m] reaction couple on ``body_a`` (rotational constraints).
    residual : [N, N m] largest out-of-balance generalised force on a free body.
    max_displacement : [m] largest elastic static deflection of a free body's point (the
        stretch of the rigging under load; the given geometry is the loaded one).
    iterations : passes of the tension / stiffness update.
    """

    tensions: dict[str, float]
    axial_stiffness: dict[str, float]
    hinge_forces: dict[str, FloatArray] = field(default_factory=dict)
    hinge_moments: dict[str, FloatArray] = field(default_factory=dict)
    residual: float = 0.0
    max_displacement: float = 0.0
    iterations: int = 1

    def hook_load(self, connectors: Sequence[str], g: float) -> float:
        """Sum of the named connectors' tensions as a mass [kg] (``T / g``)."""
        return sum(self.tensions[c] for c in connectors) / g


def _hinge_rows(model: StageModel, layout: DofLayout,
                movable: set[str]) -> tuple[FloatArray, list[tuple[str, int, int]]]:
    """Constraint rows ``G x_all = 0`` for hinges touching at least one ``movable`` body.

    Returns the rows and, per hinge, (name, first row, number of rows).
    """
    rows: list[FloatArray] = []
    index: list[tuple[str, int, int]] = []
    for h in model.hinges:
        if h.body_a not in movable and h.body_b not in movable:
            continue
        hp = model.hinge_point(h)
        ga = point_operator(layout, model.body(h.body_a), hp)
        gb = (point_operator(layout, model.body(h.body_b), hp) if h.body_b is not None
              else np.zeros_like(ga))
        block = [ga - gb]
        for axis in h.constrained_rotation_axes:
            r = np.zeros((1, layout.n_all))
            sa = layout.start(h.body_a)
            r[0, sa + 3:sa + 6] = axis
            if h.body_b is not None:
                sb = layout.start(h.body_b)
                r[0, sb + 3:sb + 6] -= axis
            block.append(r)
        stacked = np.vstack(block)
        index.append((h.name, sum(r.shape[0] for r in rows), stacked.shape[0]))
        rows.append(stacked)
    if not rows:
        return np.zeros((0, layout.n_all)), index
    return np.vstack(rows), index


def structural_stiffness(
    model: StageModel,
    layout: DofLayout,
    tensions: Mapping[str, float],
    stiffness: Mapping[str, float],
    hinge_forces: Mapping[str, FloatArray],
    hinge_moments: Mapping[str, FloatArray],
    *,
    axial: set[str] | None = None,
) -> tuple[FloatArray, dict[str, list[tuple[FloatArray, FloatArray]]]]:
    """Stiffness (n_all, n_all) of connectors, static loads' lever arms and extra springs.

    Per live connector: ``k e eᵀ`` (only for names in ``axial``; default all) plus, with
    geometric stiffness, ``(T/d)(I − e eᵀ)`` on the relative motion of its ends. Per
    body: ``−S(F) S(r)`` for each static force ``F`` at arm ``r`` from the CoG
    (pretensions, hinge reactions), :func:`couple_stiffness` for hinge reaction couples,
    and the body's ``extra_stiffness`` and ``free_surface_correction``.

    Returns the matrix and the static forces (force, point) acting on each body.
    """
    kmat = np.zeros((layout.n_all, layout.n_all))
    forces: dict[str, list[tuple[FloatArray, FloatArray]]] = {b.name: [] for b in model.bodies}
    couples: dict[str, FloatArray] = {b.name: np.zeros((3, 3)) for b in model.bodies}
    for c in model.connectors:
        if c.slack:
            continue
        geo = connector_geometry(model, c)
        rel = relative_operator(model, layout, c, geo)
        t0 = tensions.get(c.name, 0.0)
        ee = np.outer(geo.e, geo.e)
        kt = stiffness[c.name] * ee if axial is None or c.name in axial else np.zeros((3, 3))
        if c.geometric_stiffness:
            kt = kt + (t0 / geo.distance) * (np.eye(3) - ee)
        kmat += rel.T @ kt @ rel
        if c.a.body is not None:
            forces[c.a.body].append((t0 * geo.e, geo.point_a))
        if c.b.body is not None:
            forces[c.b.body].append((-t0 * geo.e, geo.point_b))
    for h in model.hinges:
        fa = hinge_forces.get(h.name, np.zeros(3))
        ma = hinge_moments.get(h.name, np.zeros(3))
        hp = model.hinge_point(h)
        forces[h.body_a].append((fa, hp))
        kc = couple_stiffness(ma, h.constrained_rotation_axes)
        couples[h.body_a] = couples[h.body_a] + kc
        if h.body_b is not None:
            forces[h.body_b].append((-fa, hp))
            couples[h.body_b] = couples[h.body_b] - kc
    for body in model.bodies:
        s = layout.start(body.name)
        rot = slice(s + 3, s + 6)
        for force, point in forces[body.name]:
            kmat[rot, rot] += lever_arm_stiffness(force, point - body.cog)
        kmat[rot, rot] += couples[body.name]
        for extra in (body.extra_stiffness, body.free_surface_correction):
            if extra is not None:
                kmat[s:s + 6, s:s + 6] += extra
    return kmat, forces


def couple_stiffness(moment: npt.ArrayLike, constrained_axes: npt.ArrayLike) -> FloatArray:
    """3×3 rotational stiffness of a hinge's static reaction couple ``M`` on one body.

    A revolute joint (one free axis ``n``) transmits ``M ⊥ n`` as a pair of forces at two
    points of its pin, ``±D`` at ``±a n`` with ``a n × D = M``. The lever-arm stiffness of
    that pair, summed, is independent of ``a``::

        K = ½ S(M) − ½ (n (M × n)ᵀ + (M × n) nᵀ)

    (the skew part ``½ S(M)`` is what makes a body's total stiffness symmetric when its
    static moments balance). This is the limit of the pin modelled by two stiff ball
    joints. A rigid joint (no free axis) moves both bodies together, so only the skew
    part matters; with two free axes the first one stands in for the pin (approximate).
    """
    m = np.asarray(moment, dtype=float)
    k = 0.5 * skew(m)
    axes = np.asarray(constrained_axes, dtype=float).reshape(-1, 3)
    if 0 < axes.shape[0] < 3 and np.any(m):
        free = scipy.linalg.null_space(axes).T  # orthonormal free axes
        n = free[0]
        mn = np.cross(m, n)
        k -= 0.5 * (np.outer(n, mn) + np.outer(mn, n))
    return k


def solve_statics(model: StageModel, *, max_iter: int = 50, tol: float = 1e-10) -> StaticSolution:
    """Static pretensions and hinge reactions that carry the free bodies' weights.

    Floating and prescribed bodies are held in place (a crane vessel ballasts to carry
    the hook loads, thesis eqs. 3.2–3.3; a barge's buoyancy carries its deck load), so
    the unknowns are the small static displacements ``x`` of the free bodies from the
    given geometry. Each connector without a given ``pretension`` is an axial spring
    (``T = k Δl``); those with one apply that force. The equilibrium
    ``K(T) x = f_gravity + f_fixed`` (hinges eliminated) includes the geometric and
    lever-arm stiffness of the tensions and reactions, iterated to a fixed point
    together with any modulus curve (E at T/MBL). This gives the tensions of a statically
    determinate chain (load → grommets → block → hoist → boom tip; the boom on its
    suspension and hinge) independent of ``k``, distributes an indeterminate one by
    stiffness, and lets a chain drawn slightly off-vertical swing into equilibrium
    instead of leaving an unbalanced horizontal force (``max_displacement`` reports it).

    Raises
    ------
    ModelError
        If a free body's weight cannot be carried (a mechanism under load), naming the
        body and the out-of-balance force.
    """
    layout = DofLayout.of(model)
    g = model.gravity
    free = [b for b in model.bodies if b.kind == "free"]
    free_names = {b.name for b in free}
    live = [c for c in model.connectors if not c.slack]
    geos = {c.name: connector_geometry(model, c) for c in live}
    springs = [c for c in live if c.pretension is None]
    spring_names = {c.name for c in springs}
    tensions = {c.name: float(c.pretension) if c.pretension is not None else 0.0 for c in live}
    stiff = {c.name: c.axial_stiffness(geos[c.name].distance, tensions[c.name]) for c in live}
    n_all = layout.n_all
    sel = np.zeros(n_all, dtype=bool)
    for b in free:
        s = layout.start(b.name)
        sel[s:s + 6] = True
    ops = {c.name: relative_operator(model, layout, c, geos[c.name]) for c in live}
    f = np.zeros(n_all)
    for b in free:
        s = layout.start(b.name)
        f[s + 2] -= b.mass * g
    for c in live:
        if c.pretension is not None:
            # T pulls end a towards b (+T e) and end b towards a (−T e): on the relative
            # displacement Δ = u_b − u_a that is the generalised force −opᵀ T e.
            f -= ops[c.name].T @ (tensions[c.name] * geos[c.name].e)
    gmat, hinge_index = _hinge_rows(model, layout, free_names)
    gsel = gmat[:, sel]
    basis = scipy.linalg.null_space(gsel) if gsel.shape[0] else np.eye(int(sel.sum()))
    hinge_forces: dict[str, npt.NDArray[Any]] = {h.name: np.zeros(3) for h in model.hinges}
    hinge_moments: dict[str, npt.NDArray[Any]] = {h.name: np.zeros(3) for h in model.hinges}
    weight = sum(b.mass for b in free) * g
    sizes = np.ones(n_all)
    for b in free:
        st0 = layout.start(b.name)
        extent = max([1.0, *(float(np.linalg.norm(p - b.cog)) for p in b.points.values())])
        sizes[st0 + 3:st0 + 6] = extent
    # Basis columns mix dofs: their length scale is the largest one they touch.
    reach_len = np.max(np.abs(basis) * sizes[sel][:, None], axis=0) / np.maximum(
        np.max(np.abs(basis), axis=0), 1e-300) if basis.size else np.zeros(0)
    max_defl = max(STATICS_MAX_DEFLECTION,
                   0.1 * max((geos[c.name].distance for c in live), default=0.0))
    lam: npt.NDArray[Any] = np.zeros(gsel.shape[0])
    fixed = {c.name: tensions[c.name] for c in live if c.pretension is not None}
    stiff0 = dict(stiff)

    def passes(swing: Mapping[str, float] | None
               ) -> tuple[FloatArray, FloatArray, dict[str, float], dict[str, float], int]:
        """Solve ``K x = f`` to a fixed point of the moduli (and, given the ``swing``
        tensions to start from, of the tensions' geometric and lever-arm stiffness)."""
        t_now = dict(tensions)
        k_now = dict(stiff0)
        geometric = {**fixed, **(swing or {})}
        x_sel = np.zeros(int(sel.sum()))
        ksel = np.zeros((int(sel.sum()),) * 2)
        n = 0
        for _ in range(max_iter):
            n += 1
            kmat, _ = structural_stiffness(model, layout, {} if swing is None else geometric,
                                           k_now, {}, {}, axial=spring_names)
            ksel = kmat[np.ix_(sel, sel)]
            kr = basis.T @ ksel @ basis
            # Deflection measure of the reduced modes, through the hinge basis.
            x_sel = basis @ _solve_semidefinite(kr, basis.T @ f[sel], reach_len, max_defl)
            x_all = np.zeros(n_all)
            x_all[sel] = x_sel
            # The axial pass converges on the tensions, the swing on the tensions its
            # geometric stiffness was built from.
            old = dict(t_now) if swing is None else geometric
            for c in springs:
                t_now[c.name] = k_now[c.name] * float(geos[c.name].e @ ops[c.name] @ x_all)
            k_new = {c.name: c.axial_stiffness(geos[c.name].distance, t_now[c.name])
                     for c in live}
            k_ok = all(math.isclose(k_new[k], k_now[k], rel_tol=tol) for k in k_now)
            k_now = k_new
            scale = max(weight, max((abs(t) for t in t_now.values()), default=0.0), 1.0)
            converged = max((abs(t_now[k] - old[k]) for k in t_now), default=0.0) <= tol * scale
            geometric = dict(t_now)
            if (k_ok or converged) if swing is None else (k_ok and converged):
                break
        else:
            LOG.warning("statics: did not converge in %d passes", max_iter)
        return x_sel, ksel, t_now, k_now, n

    def out_of_balance(x_sel: FloatArray, ksel: FloatArray) -> float:
        unb = ksel @ x_sel - f[sel]
        if gsel.shape[0]:
            unb = unb - gsel.T @ np.linalg.lstsq(gsel.T, unb, rcond=1e-12)[0]
        return float(np.max(np.abs(unb), initial=0.0))

    x_sel, ksel, t_axial, stiff, it = passes(None)
    load_scale = max(weight, max((abs(t) for t in t_axial.values()), default=0.0), 1.0)
    swung = None
    axial_out = out_of_balance(x_sel, ksel)
    if axial_out > STATICS_RTOL * load_scale:
        # A chain drawn off vertical (a block a few cm beside its sheave, lift points off
        # the block's plane) leaves its sway unbalanced with axial stiffness alone. With
        # the tensions' geometric stiffness it hangs as a pendulum and swings into
        # equilibrium; the given geometry stays the model's (the swing is reported).
        # Where the axial pass carried nothing (the whole load on a dropped mechanism),
        # the swing starts from the weight along the line: any positive guess makes
        # the pendulum stiff, and the passes correct it.
        t_start = {c.name: t_axial[c.name] if t_axial[c.name] > 0.0
                   else weight * abs(float(geos[c.name].e[2])) for c in springs}
        swung = passes(t_start)
        if out_of_balance(swung[0], swung[1]) >= axial_out:
            swung = None
    if swung is None:
        tensions = t_axial
    else:
        x_sel, ksel, tensions, stiff, n_swing = swung
        it += n_swing
    # Reactions: K x − f = Gᵀ λ on the free dofs; what is left is out of balance.
    unbalanced = ksel @ x_sel - f[sel]
    if gsel.shape[0]:
        lam = np.linalg.lstsq(gsel.T, unbalanced, rcond=1e-12)[0]
        for name, start, nrow in hinge_index:
            h = next(x for x in model.hinges if x.name == name)
            part = lam[start:start + nrow]
            hinge_forces[name] = part[:3].copy()
            hinge_moments[name] = (part[3:] @ h.constrained_rotation_axes if nrow > 3
                                   else np.zeros(3))
        resid_vec = unbalanced - gsel.T @ lam
    else:
        resid_vec = unbalanced
    scale = max(weight, max((abs(t) for t in tensions.values()), default=0.0), 1.0)
    residual = float(np.max(np.abs(resid_vec), initial=0.0))
    if residual > STATICS_RTOL * scale:
        k = int(np.argmax(np.abs(resid_vec)))
        idx = int(np.flatnonzero(sel)[k])
        msg = (f"statics: body {_body_of_index(layout, idx)!r} is not in equilibrium in the "
               f"given geometry — an out-of-balance {DOF_NAMES[idx % 6]} load of "
               f"{resid_vec[k]:.6g} N (N m), {residual / scale:.2g} of the loads")
        if residual > STATICS_WARN * scale:
            raise ModelError(msg + ", is carried by nothing (add a connector or hinge, fix "
                             "pretensions consistently, or correct the geometry)")
        # Below 1e-4 of the loads this is rounding of the input coordinates: not worth a
        # warning on every solve.
        level = logging.WARNING if residual > 1e-4 * scale else logging.DEBUG
        LOG.log(level, "%s: the geometry is slightly off its equilibrium (e.g. a hanging "
                "chain not exactly below its suspension point); the model stays as given", msg)
    x_all = np.zeros(n_all)
    x_all[sel] = x_sel
    max_disp = 0.0
    for b in free:
        s = layout.start(b.name)
        pts = [b.cog, *b.points.values()]
        for p in pts:
            u = x_all[s:s + 3] + np.cross(x_all[s + 3:s + 6], p - b.cog)
            max_disp = max(max_disp, float(np.linalg.norm(u)))
    for c in live:
        t = tensions[c.name]
        if c.geometric_stiffness and t < -1e-9 * scale:
            LOG.warning("connector %r is in compression (T = %.6g N) with geometric "
                        "stiffness on, so its sideways stiffness T/d is negative: fine for a "
                        "strut, but a rope cannot push (mark it slack or fix its pretension)",
                        c.name, t)
    return StaticSolution(tensions=tensions, axial_stiffness=stiff, hinge_forces=hinge_forces,
                          hinge_moments=hinge_moments, residual=residual,
                          max_displacement=max_disp, iterations=it)


def _solve_semidefinite(k: FloatArray, f: FloatArray, lengths: FloatArray,
                        max_deflection: float) -> FloatArray:
    """Least-squares ``k x = f`` for a symmetric positive semi-definite static stiffness.

    In the eigenbasis of the Jacobi-scaled ``k`` (units of m and rad made comparable),
    a mode is dropped — left undeflected, its load unbalanced — if it has no stiffness
    or if carrying its share of the load would move a body point by more than
    ``max_deflection`` [m] (``lengths``: 1 for translations, the body's size for
    rotations). That is a mechanism in practice: a hanging chain's sway, resisted only by
    a line drawn a few centimetres off vertical, would otherwise take a wild displacement
    that distorts every tension. Genuine elastic stretch is far smaller.
    """
    if k.size == 0:
        return np.zeros(0)
    root = np.sqrt(np.abs(np.diag(k)))
    d = np.where(root > 0, 1.0 / np.where(root > 0, root, 1.0), 1.0)
    ks = d[:, None] * k * d[None, :]
    lam, vec = np.linalg.eigh(0.5 * (ks + ks.T))
    load = vec.T @ (d * f)
    positive = lam > 1e-13 * max(float(np.max(lam, initial=0.0)), 1e-300)
    y = np.where(positive, load / np.where(positive, lam, 1.0), 0.0)
    reach = np.max(np.abs(d[:, None] * vec) * lengths[:, None], axis=0) * np.abs(y)
    keep = positive & (reach <= max_deflection)
    return d * (vec[:, keep] @ y[keep])


def _body_of_index(layout: DofLayout, idx: int) -> str:
    names = layout.active + layout.prescribed
    return names[idx // 6]


def loaded_vessel_mass_cog(
    unloaded_mass: float, unloaded_cog: npt.ArrayLike,
    hook_loads: Sequence[tuple[float, npt.ArrayLike]],
) -> tuple[float, FloatArray]:
    """Crane vessel mass and CoG with hook loads carried by the cranes (thesis eqs. 3.2–3.3).

    The vessel keeps its displacement, heel and trim by deballasting exactly the hook
    loads and moving ballast to balance their moments::

        M_loaded   = M_unloaded − Σ L_i                                   (3.2)
        CoG_loaded = (M_unloaded CoG_unloaded − Σ L_i P_i) / M_loaded      (3.3)

    Parameters
    ----------
    unloaded_mass : [kg]; unloaded_cog : (3,) [m] global.
    hook_loads : (mass [kg], point (3,) [m]) per crane: the hook load and where it acts
        on the vessel (the boom main-fall axle).
    """
    m0 = float(unloaded_mass)
    if not m0 > 0:
        raise ModelError(f"unloaded_mass: must be > 0 kg, got {unloaded_mass!r}")
    moment = m0 * np.asarray(unloaded_cog, dtype=float)
    m = m0
    for i, (load, point) in enumerate(hook_loads):
        if not float(load) >= 0:
            raise ModelError(f"hook_loads[{i}]: load must be >= 0 kg, got {load!r}")
        m -= float(load)
        moment = moment - float(load) * np.asarray(point, dtype=float)
    if not m > 0:
        raise ModelError("hook_loads: the loads exceed the vessel's unloaded mass")
    return m, moment / m


# -- dynamic assembly ------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class _HydroPart:
    """A database placed in the global frame and referred to its bodies' CoGs."""

    db: HydroDatabase
    model_rows: npt.NDArray[np.intp]  # active dofs fed by this database
    db_rows: npt.NDArray[np.intp]


@dataclass(frozen=True, eq=False)
class AssembledSystem:
    """The assembled linear system of a stage model.

    ``n`` active dofs, ``n_p`` prescribed dofs, ``m`` dofs after hinge elimination.

    Attributes
    ----------
    model, layout, statics : the inputs and static solution.
    omega : (nω,) [rad/s] or None; beta : (nβ,) [rad] global headings or None.
    mass : (n, n) structural mass [kg …].
    stiffness : (n, n_all) total stiffness rows of the active dofs (columns: active,
        then prescribed) [N/m …]; damping : (n, n_all) structural damping (connectors,
        extra) [N s/m …].
    hydro_rows : (nh,) the active dofs of floating bodies (the only ones with
        hydrodynamic coefficients); added_mass_h, radiation_damping_h : (nω, nh, nh);
        excitation_h : (nω, nβ, nh) complex [N/m …] or None. The full-size arrays are
        the properties :attr:`added_mass`, :attr:`radiation_damping`, :attr:`excitation`.
    prescribed_motion : (nω, nβ, n_p) complex imposed motions of the prescribed bodies'
        CoG dofs, or None.
    null_space : (n, m) basis ``N`` or None (no hinges); particular : (n, n_p) ``P``.
    connector_names, connector_operator (nc, n_all) elongation from all dofs,
    connector_stiffness (nc,) [N/m], connector_damping (nc,) [N s/m],
    connector_pretension (nc,) [N] of the non-slack connectors.
    """

    model: StageModel
    layout: DofLayout
    statics: StaticSolution
    omega: FloatArray | None
    beta: FloatArray | None
    mass: FloatArray
    stiffness: FloatArray
    damping: FloatArray
    hydro_rows: npt.NDArray[np.intp]
    added_mass_h: FloatArray | None
    radiation_damping_h: FloatArray | None
    excitation_h: ComplexArray | None
    prescribed_motion: ComplexArray | None
    null_space: FloatArray | None
    particular: FloatArray | None
    connector_names: tuple[str, ...]
    connector_operator: FloatArray
    connector_stiffness: FloatArray
    connector_damping: FloatArray
    connector_pretension: FloatArray
    hydro_parts: tuple[_HydroPart, ...] = ()

    @property
    def n(self) -> int:
        return self.layout.n_active

    def _full(self, compact: npt.NDArray[np.inexact] | None, square: bool
              ) -> Any:
        if compact is None:
            return None
        r = self.hydro_rows
        if square:
            out = np.zeros((compact.shape[0], self.n, self.n), dtype=compact.dtype)
            out[:, r[:, None], r[None, :]] = compact
        else:
            out = np.zeros((*compact.shape[:2], self.n), dtype=compact.dtype)
            out[:, :, r] = compact
        return out

    @property
    def added_mass(self) -> FloatArray | None:
        """(nω, n, n) added mass over all active dofs."""
        return self._full(self.added_mass_h, True)

    @property
    def radiation_damping(self) -> FloatArray | None:
        """(nω, n, n) radiation damping over all active dofs."""
        return self._full(self.radiation_damping_h, True)

    @property
    def excitation(self) -> ComplexArray | None:
        """(nω, nβ, n) wave excitation over all active dofs."""
        return self._full(self.excitation_h, False)

    def radiation(self, omega: npt.ArrayLike, *, outside: str = "error"
                  ) -> tuple[FloatArray, FloatArray]:
        """Added mass and radiation damping (nq, n, n) at any ``omega`` [rad/s]."""
        a, b = self.radiation_h(omega, outside=outside)
        return self._full(a, True), self._full(b, True)

    def radiation_h(self, omega: npt.ArrayLike, *, outside: str = "error"
                    ) -> tuple[FloatArray, FloatArray]:
        """Added mass and radiation damping (nq, nh, nh) on :attr:`hydro_rows`."""
        w = np.asarray(omega, dtype=float).ravel()
        nh = self.hydro_rows.size
        a = np.zeros((w.size, nh, nh))
        b = np.zeros((w.size, nh, nh))
        o = 0
        for part in self.hydro_parts:
            ap, bp = part.db.radiation_at(w, outside=outside)
            d = part.db_rows
            k = d.size
            a[:, o:o + k, o:o + k] = ap[:, d[:, None], d[None, :]]
            b[:, o:o + k, o:o + k] = bp[:, d[:, None], d[None, :]]
            o += k
        return a, b

    def stiffness_asymmetry(self) -> float:
        """``max |C − Cᵀ| / max |C|`` of the active block (0 for a balanced model)."""
        c = self.stiffness[:, :self.n]
        scale = float(np.max(np.abs(c), initial=0.0)) or 1.0
        return float(np.max(np.abs(c - c.T), initial=0.0)) / scale


def assemble(
    model: StageModel,
    hydro: Mapping[str, HydroDatabase] | None = None,
    *,
    omega: npt.ArrayLike | None = None,
    beta: npt.ArrayLike | None = None,
    motions: Mapping[str, DisplacementRAO] | None = None,
    statics: StaticSolution | None = None,
) -> AssembledSystem:
    """Assemble mass, damping, stiffness, hydrodynamics and excitation of a stage model.

    Parameters
    ----------
    model : the stage model.
    hydro : databases by the names the floating bodies use.
    omega : (nω,) [rad/s] > 0 frequencies (``None``: only frequency-independent parts).
    beta : (nβ,) [rad] headings in the global frame (``None``: no excitation).
    motions : displacement RAOs by the names prescribed bodies use.
    statics : a precomputed :func:`solve_statics` result (default: computed here).
    """
    hydro = dict(hydro or {})
    motions = dict(motions or {})
    layout = DofLayout.of(model)
    n, n_all = layout.n_active, layout.n_all
    st = statics if statics is not None else solve_statics(model)
    w = None if omega is None else _check_grid(omega, "omega", positive=True)
    b = None if beta is None else _check_grid(beta, "beta", positive=False)

    mass = np.zeros((n, n))
    for body in model.bodies:
        if body.kind != "prescribed":
            s = layout.start(body.name)
            mass[s:s + 6, s:s + 6] = body.mass_matrix_global()
    kmat, static_forces = structural_stiffness(model, layout, st.tensions, st.axial_stiffness,
                                               st.hinge_forces, st.hinge_moments)
    cmat = np.zeros((n_all, n_all))
    names: list[str] = []
    ops: list[FloatArray] = []
    ks: list[float] = []
    cs: list[float] = []
    ts: list[float] = []
    for c in model.connectors:
        if c.slack:
            continue
        geo = connector_geometry(model, c)
        rel = relative_operator(model, layout, c, geo)
        t0, k = st.tensions[c.name], st.axial_stiffness[c.name]
        damp = _connector_damping(model, c, k, t0)
        op = geo.e @ rel
        cmat += damp * np.outer(op, op)
        names.append(c.name)
        ops.append(op)
        ks.append(k)
        cs.append(damp)
        ts.append(t0)
    for body in model.bodies:
        if body.extra_damping is not None:
            s = layout.start(body.name)
            cmat[s:s + 6, s:s + 6] += body.extra_damping

    # Hydrodynamics of the floating bodies.
    parts = _hydro_parts(model, layout, hydro, static_forces)
    for part in parts:
        ix = np.ix_(part.model_rows, part.model_rows)
        kmat[ix] += part.db.hydrostatic_stiffness[np.ix_(part.db_rows, part.db_rows)]
    hrows = (np.concatenate([p.model_rows for p in parts]) if parts
             else np.zeros(0, dtype=np.intp))
    nh = hrows.size
    added = damping_rad = None
    excitation = None
    if w is not None:
        added = np.zeros((w.size, nh, nh))
        damping_rad = np.zeros((w.size, nh, nh))
        if b is not None:
            excitation = np.zeros((w.size, b.size, nh), dtype=complex)
        o = 0
        for part in parts:
            ap, bp = part.db.radiation_at(w)
            d = part.db_rows
            k = d.size
            added[:, o:o + k, o:o + k] = ap[:, d[:, None], d[None, :]]
            damping_rad[:, o:o + k, o:o + k] = bp[:, d[:, None], d[None, :]]
            if excitation is not None and b is not None:
                excitation[:, :, o:o + k] = part.db.excitation_at(w, b)[:, :, d]
            o += k

    # Prescribed motions.
    presc = None
    if layout.prescribed and w is not None and b is not None:
        presc = np.zeros((w.size, b.size, layout.n_prescribed), dtype=complex)
        for i, pname in enumerate(layout.prescribed):
            body = model.body(pname)
            presc[:, :, 6 * i:6 * i + 6] = prescribed_motion_at(
                body, motions, w, b, model.water_depth)

    # Hinges: x_active = N ξ + P x_p.
    gmat, _ = _hinge_rows(model, layout, set(layout.active))
    null = part_p = None
    if gmat.shape[0]:
        ga, gp = gmat[:, :n], gmat[:, n:]
        null = scipy.linalg.null_space(ga)
        part_p = -np.linalg.pinv(ga) @ gp
    nc = len(names)
    system = AssembledSystem(
        model=model, layout=layout, statics=st, omega=w, beta=b, mass=mass,
        stiffness=kmat[:n], damping=cmat[:n], hydro_rows=hrows.astype(np.intp),
        added_mass_h=added, radiation_damping_h=damping_rad, excitation_h=excitation,
        prescribed_motion=presc,
        null_space=null, particular=part_p, connector_names=tuple(names),
        connector_operator=np.array(ops).reshape(nc, n_all),
        connector_stiffness=np.array(ks), connector_damping=np.array(cs),
        connector_pretension=np.array(ts), hydro_parts=tuple(parts),
    )
    asym = system.stiffness_asymmetry()
    if asym > 1e-6:
        LOG.warning("stage %r: the assembled stiffness is not symmetric (relative skew %.3g): "
                    "the static loads are not in moment equilibrium (check masses, CoGs, "
                    "buoyancy and pretensions)", model.name, asym)
    return system


def _check_grid(values: npt.ArrayLike, name: str, *, positive: bool) -> FloatArray:
    v = np.atleast_1d(np.asarray(values, dtype=float)).ravel()
    if v.size == 0 or not np.all(np.isfinite(v)):
        raise ModelError(f"{name}: must be a non-empty array of finite values")
    if positive and np.any(v <= 0):
        raise ModelError(f"{name}: frequencies must be > 0 rad/s")
    return v


def _connector_damping(model: StageModel, c: Connector, k: float, t0: float) -> float:
    """Axial damping [N s/m]; fraction of critical uses ``m_eff`` as documented on
    :class:`~liftcast.core.model.Connector`."""
    if c.damping is not None:
        return c.damping
    zeta = c.damping_fraction_critical
    if not zeta:
        return 0.0
    if c.critical_mass is not None:
        m_eff = c.critical_mass
    elif t0 != 0 and model.gravity > 0:
        m_eff = abs(t0) / model.gravity
    else:
        masses = [model.body(e.body).mass for e in (c.a, c.b)
                  if e.body is not None and model.body(e.body).kind != "prescribed"]
        if not masses:
            raise ModelError(f"connectors[{c.name!r}].critical_mass: needed for a fraction of "
                             "critical damping between two held ends")
        m_eff = masses[0] if len(masses) == 1 else masses[0] * masses[1] / sum(masses)
    return zeta * 2.0 * math.sqrt(k * m_eff)


def _hydro_parts(model: StageModel, layout: DofLayout, hydro: Mapping[str, HydroDatabase],
                 static_forces: Mapping[str, list[tuple[FloatArray, FloatArray]]]
                 ) -> list[_HydroPart]:
    groups: dict[str, list[RigidBody]] = {}
    for body in model.bodies:
        if body.kind == "floating":
            groups.setdefault(body.hydro.database, []).append(body)  # type: ignore[union-attr]
    parts = []
    for dbname, bodies in groups.items():
        if dbname not in hydro:
            raise ModelError(f"bodies[{bodies[0].name!r}].hydro.database: no database "
                             f"{dbname!r} supplied (have {sorted(hydro)})")
        db = hydro[dbname]
        if not _same_depth(db.water_depth, model.water_depth):
            raise ModelError(f"water_depth: the model has {model.water_depth} m but database "
                             f"{dbname!r} was computed for {db.water_depth} m")
        pl = bodies[0].hydro.placement  # type: ignore[union-attr]
        for other in bodies[1:]:
            op = other.hydro.placement  # type: ignore[union-attr]
            if not (np.allclose(op.origin, pl.origin, atol=1e-9)
                    and math.isclose(op.yaw, pl.yaw, abs_tol=1e-12)):
                raise ModelError(f"bodies[{other.name!r}].hydro.placement: bodies of database "
                                 f"{dbname!r} must share one placement")
        placed = db.placed(pl.origin, pl.yaw)
        points = placed.reference_points.copy()
        buoy = np.zeros(db.n_bodies)
        rows_m: list[int] = []
        rows_d: list[int] = []
        for body in bodies:
            dbody = body.hydro.body or (  # type: ignore[union-attr]
                db.body_names[0] if db.n_bodies == 1 else body.name)
            j = db.body_slice(dbody).start // 6
            points[j] = body.cog
            wb = db.buoyancy_force()
            support = body.mass * model.gravity - sum(
                f[2] for f, _ in static_forces[body.name])
            if wb is None:
                buoy[j] = support
                LOG.info("database %r has no displaced volume: buoyancy of %r taken from "
                         "vertical equilibrium, %.6g N", dbname, body.name, support)
            else:
                buoy[j] = wb[j]
                if not math.isclose(wb[j], support, rel_tol=1e-3):
                    LOG.warning("body %r: buoyancy ρgV = %.6g N but weight plus static "
                                "connector loads = %.6g N (not in vertical equilibrium)",
                                body.name, wb[j], support)
            s = layout.start(body.name)
            rows_m.extend(range(s, s + 6))
            rows_d.extend(range(6 * j, 6 * j + 6))
        unused = set(db.body_names) - {b.hydro.body or (  # type: ignore[union-attr]
            db.body_names[0] if db.n_bodies == 1 else b.name) for b in bodies}
        if unused:
            LOG.warning("database %r: bodies %s are not in the model and are held fixed",
                        dbname, sorted(unused))
        moved = placed.with_reference_points(points, buoyancy=buoy)
        parts.append(_HydroPart(moved, np.array(rows_m, dtype=np.intp),
                                np.array(rows_d, dtype=np.intp)))
    return parts


def _same_depth(a: float, b: float) -> bool:
    if math.isinf(a) or math.isinf(b):
        return math.isinf(a) and math.isinf(b)
    return math.isclose(a, b, rel_tol=1e-6)


def prescribed_motion_at(body: RigidBody, motions: Mapping[str, DisplacementRAO],
                         omega: FloatArray, beta: FloatArray, depth: float) -> ComplexArray:
    """CoG dofs (nω, nβ, 6) of a prescribed body in global axes and global wave phase.

    The RAO gives the motion of its ``origin`` in its own frame; the frame is placed by
    ``body.motion.placement`` (origin offset, yaw). Headings turn by the yaw, dofs rotate
    into global axes, the phase is re-referred to the global origin (finite-depth k at
    ``depth``) and the motion is carried to the CoG: ``u_G = u_O + θ × (G − O)``.
    """
    spec = body.motion
    assert spec is not None
    rao = spec.rao
    if isinstance(rao, str):
        if rao not in motions:
            raise ModelError(f"bodies[{body.name!r}].motion.rao: no motion RAO {rao!r} "
                             f"supplied (have {sorted(motions)})")
        rao = motions[rao]
    pl = spec.placement
    rot = yaw_rotation(pl.yaw)
    origin_global = pl.origin + rot @ rao.origin
    w_lo, w_hi = rao.omega[0], rao.omega[-1]
    tol = 1e-9 * max(w_hi, 1.0)
    if np.any(omega < w_lo - tol) or np.any(omega > w_hi + tol):
        raise ModelError(f"bodies[{body.name!r}].motion: the RAO covers {w_lo:.6g}–{w_hi:.6g} "
                         f"rad/s, requested {omega.min():.6g}–{omega.max():.6g} rad/s")
    j0, j1, v = heading_weights(rao.beta, beta - pl.yaw)
    vb = v[None, :, None]
    i0, i1, u = frequency_weights(rao.omega, omega, outside="error", what="motion RAO")
    ua = u[:, None, None]
    lo = rao.values[i0][:, j0] * (1 - vb) + rao.values[i0][:, j1] * vb
    hi = rao.values[i1][:, j0] * (1 - vb) + rao.values[i1][:, j1] * vb
    local = lo * (1 - ua) + hi * ua
    # The RAO phase refers to a crest at the RAO frame's origin.
    phase = incident_wave_phase_factor(omega[:, None], beta[None, :], pl.origin[0],
                                       pl.origin[1], depth)
    q = np.kron(np.eye(2), rot)
    glob = (local @ q.T) * phase[:, :, None]
    # q_O = T(O − G) q_G, hence q_G = T(G − O) q_O.
    return glob @ point_transfer_matrix(body.cog - origin_global).T


def body_point(model: StageModel, body: str | None, point: str | npt.ArrayLike) -> FloatArray:
    """Global coordinates of ``point`` (a name on ``body`` or coordinates)."""
    if isinstance(point, str):
        if body is None:
            raise ModelError(f"point {point!r} needs a body")
        return model.body(body).point(point)
    return np.asarray(point, dtype=float)


__all__ = [
    "COG", "AssembledSystem", "ConnectorGeometry", "DofLayout", "StaticSolution", "assemble",
    "body_point", "connector_geometry", "couple_stiffness", "loaded_vessel_mass_cog",
    "point_operator", "prescribed_motion_at", "relative_operator", "solve_statics",
    "structural_stiffness",
]

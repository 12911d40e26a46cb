"""The candidate-effect library: parametrised changes to a model or its measurement chain.

Each candidate is one physical hypothesis for a model-vs-measurement discrepancy, with
physically plausible parameter bounds and a statement of its signature (which
channels, bands, gain or phase it changes). Names (thesis chapters 5–8 list the causes
the author could not tell apart by hand):

=========================  ==================================================================
``connector_damping``      extra linear axial damping on named connectors (hoist, grommets,
                           suspension), a fraction of each connector's critical damping
                           ``2 √(k m)`` with ``m`` the mass it carries (thesis eq. 6.17).
``connector_stiffness``    Young's modulus of the rope of named connectors, 20–210 GPa
                           (steel wire rope; the thesis rejects 0.1 GPa as impossible).
``body_viscous_damping``   linear(ised) viscous damping in heave, roll or pitch of a floating
                           body (added to B) or of a prescribed body (its RAO is modified as a
                           1-DoF oscillator, ``D(ζ₀)/D(ζ₀ + ζ)``, ``D = 1 − r² + 2iζr``).
``body_restoring``         loss of roll or pitch restoring of a floating body (free surfaces
                           of ballast water, a higher CoG; thesis §7.4.3: measured barge roll
                           twice the modelled), a fraction ``f`` of ``C``: the resonance
                           moves to ``T/√(1 − f)``. Prescribed body: its RAO × ``D₀/D₁``,
                           ``D₁ = 1 − f − r² + 2iζr``.
``sensor_time_offset``     a clock offset τ of one sensor against the others: its channels
                           × ``e^{−iωτ}`` (τ > 0: time stamps late, the signal appears to lag).
``sensor_highpass``        a motion sensor's position/velocity outputs are high-passed (an
                           MRU's heave filter; thesis §7.3.1: its real-time heave carries a
                           phase lag): 2nd-order Butterworth, corner ω_c — gain falls and the
                           phase leads below ω_c, unlike a clock offset's −ωτ.
``load_cell_transfer``     the load pin does not read the hook load: gain ``g`` and a
                           first-order lag on the dynamic part, ``g/(1 + iωT)`` (thesis root
                           causes 2 and 3).
``lift_object_restraint``  tugger lines: horizontal spring-damper(s) from the lifted object to
                           the crane vessel.
``none``                   the nominal model.
=========================  ==================================================================

Model effects return a changed :class:`ForwardState` model (or prescribed-motion RAO);
measurement-chain effects return a changed :class:`MeasurementChain` applied to the
channel transfer functions. Every candidate is a :class:`Candidate`; the variants of
one effect (which connectors, which sensor, which dof) are separate candidates sharing
the effect name. :func:`candidate_effects` enumerates them for a model and record.
"""

from __future__ import annotations

import logging
import math
import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import numpy.typing as npt

from liftcast.core.assembly import StaticSolution, solve_statics
from liftcast.core.hydro import DOF_NAMES, HydroDatabase
from liftcast.core.model import (
    Attachment,
    Connector,
    ModelError,
    PrescribedMotion,
    RigidBody,
    StageModel,
)
from liftcast.core.rao import DisplacementRAO
from liftcast.core.rope import ModulusCurve

LOG = logging.getLogger(__name__)

FloatArray = npt.NDArray[np.float64]
ComplexArray = npt.NDArray[np.complex128]

EFFECT_NAMES: tuple[str, ...] = (
    "connector_damping", "connector_stiffness", "body_viscous_damping", "body_restoring",
    "sensor_time_offset", "sensor_highpass", "load_cell_transfer", "lift_object_restraint",
    "none",
)
MODEL_EFFECTS = frozenset({"connector_damping", "connector_stiffness", "body_viscous_damping",
                           "body_restoring", "lift_object_restraint"})
#: Plausible Young's modulus of steel wire rope and grommets [Pa] (thesis §6.2.3: 70–135
#: GPa for hoist wire; softer when lightly loaded; a steel rod is 210 GPa).
ROPE_MODULUS_BOUNDS: tuple[float, float] = (20e9, 210e9)
#: Modulus assumed for a connector given by EA or stiffness only [Pa] (thesis §6.3.1:
#: 100 GPa for lightly loaded hoist wire).
ASSUMED_ROPE_MODULUS = 100e9
#: Connector damping bounds, fraction of critical (thesis: default 1.5 %; its fixed-
#: point model wanted ~4× critical, which is why the upper bound is that large).
CONNECTOR_DAMPING_BOUNDS = (1e-4, 5.0)
#: Extra viscous body damping bounds, fraction of critical of the dof.
BODY_DAMPING_BOUNDS = (1e-3, 1.0)
#: Lost fraction of a roll/pitch restoring: from a trace to most of it (free surfaces of
#: slack ballast tanks can take a barge's GM close to zero).
RESTORING_LOSS_BOUNDS = (5e-3, 0.9)
#: Largest sensor clock offset considered [s].
MAX_TIME_OFFSET = 10.0
#: Corner frequencies of a motion sensor's high-pass [rad/s]: from far below any wave
#: (no filter: the lower bound is absence) to a 2 s corner period.
HIGHPASS_CORNER_BOUNDS = (5e-3, math.pi)
#: Channel kinds an MRU integrates (and so high-passes): position and velocity.
HIGHPASSED_KINDS = ("displacement", "velocity")
LOAD_CELL_GAIN_BOUNDS = (0.01, 3.0)
LOAD_CELL_LAG_BOUNDS = (1e-3, 30.0)
RESTRAINT_STIFFNESS_BOUNDS = (1e3, 1e8)
RESTRAINT_DAMPING_BOUNDS = (1e2, 1e7)
#: Length [m] of the stand-in line of a restraint (only its direction matters).
RESTRAINT_LINE_LENGTH = 30.0

_HOIST = re.compile(r"hoist|fall|main_?wire", re.IGNORECASE)
_GROMMET = re.compile(r"grommet|sling|rigging", re.IGNORECASE)
_SUSPENSION = re.compile(r"suspension|pendant|luffing|boom_wire", re.IGNORECASE)
_EXCLUDED = re.compile(r"support|deck|tugger|mooring|fender|grillage|restraint",
                       re.IGNORECASE)


class EffectError(ValueError):
    """A candidate effect cannot be built or applied (names the field and the problem)."""


# -- parameters and the forward state ---------------------------------------------------
@dataclass(frozen=True)
class ParameterSpec:
    """One fitted parameter of a candidate.

    Attributes
    ----------
    name : key in the parameter dictionary (unit in the name).
    lower, upper : physically plausible bounds.
    log : fit in ``log`` (positive scales) instead of linearly.
    lower_is_absence : the lower bound means "no effect" (a fit there is a null
        result, not an impossible value); otherwise reaching a bound means the data
        want a value outside the plausible range.
    description : what it is.
    """

    name: str
    lower: float
    upper: float
    log: bool = True
    lower_is_absence: bool = False
    description: str = ""

    def to_internal(self, value: float) -> float:
        return math.log(value) if self.log else float(value)

    def from_internal(self, x: float) -> float:
        return math.exp(x) if self.log else float(x)

    @property
    def internal_bounds(self) -> tuple[float, float]:
        return self.to_internal(self.lower), self.to_internal(self.upper)


@dataclass(frozen=True)
class ChannelCorrection:
    """Measurement-chain correction of one channel:
    ``gain · Π 1/(1 + iωT_k) · Π B(ω/ω_c) · e^{−iωτ}``.

    Attributes
    ----------
    gain : [-] multiplies the dynamic part.
    lags : [s] time constants of first-order lags.
    time_offset : [s] τ > 0: the channel's time stamps are late by τ.
    highpass : [rad/s] corner frequencies ω_c of 2nd-order Butterworth high-passes
        ``B(x) = (ix)² / (1 + √2 ix + (ix)²)``.
    """

    gain: float = 1.0
    lags: tuple[float, ...] = ()
    time_offset: float = 0.0
    highpass: tuple[float, ...] = ()

    def factor(self, omega: npt.ArrayLike) -> ComplexArray:
        """(nω,) complex factor on the channel's transfer function."""
        w = np.asarray(omega, dtype=float)
        f = np.asarray(self.gain * np.exp(-1j * w * self.time_offset), dtype=complex)
        for tc in self.lags:
            f = f / (1.0 + 1j * w * tc)
        for wc in self.highpass:
            s = 1j * w / wc
            f = f * s**2 / (1.0 + math.sqrt(2.0) * s + s**2)
        return np.asarray(f, dtype=complex)

    def combine(self, other: ChannelCorrection) -> ChannelCorrection:
        return ChannelCorrection(self.gain * other.gain, self.lags + other.lags,
                                 self.time_offset + other.time_offset,
                                 self.highpass + other.highpass)

    def to_dict(self) -> dict[str, Any]:
        return {"gain": self.gain, "time_constants_s": list(self.lags),
                "time_offset_s": self.time_offset,
                "highpass_corner_rad_s": list(self.highpass)}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> ChannelCorrection:
        return cls(float(d.get("gain", 1.0)),
                   tuple(float(x) for x in d.get("time_constants_s", ())),
                   float(d.get("time_offset_s", 0.0)),
                   tuple(float(x) for x in d.get("highpass_corner_rad_s", ())))


#: Channel name → correction (channels not listed are read as modelled).
MeasurementChain = Mapping[str, ChannelCorrection]


def chain_factors(chain: MeasurementChain, names: Sequence[str],
                  omega: npt.ArrayLike) -> ComplexArray:
    """(nω, nc) factors of a measurement chain on channels ``names``."""
    w = np.asarray(omega, dtype=float)
    out = np.ones((w.size, len(names)), dtype=complex)
    for j, n in enumerate(names):
        if n in chain:
            out[:, j] = chain[n].factor(w)
    return out


def apply_chain(raos: Any, chain: MeasurementChain) -> Any:
    """Channel transfer functions (a :class:`~liftcast.core.solver.RAOSet` from
    :func:`~liftcast.core.channel_model.channel_transfer_functions`) as the sensors read
    them: each named channel × its correction's factor."""
    f = chain_factors(chain, raos.names, raos.omega)  # (nω, nc)
    return replace(raos, values=raos.values * f[:, None, :])


def chain_to_dict(chain: MeasurementChain) -> dict[str, Any]:
    """JSON form ``{channel: {"gain", "time_constants_s", "time_offset_s"}}``."""
    return {k: v.to_dict() for k, v in chain.items()}


def chain_from_dict(d: Mapping[str, Any] | None) -> dict[str, ChannelCorrection]:
    return {str(k): ChannelCorrection.from_dict(v) for k, v in (d or {}).items()}


@dataclass(frozen=True, eq=False)
class ForwardState:
    """What a trial model is: the stage model, prescribed-motion RAOs and the sensor chain.

    Attributes
    ----------
    model : the stage model.
    motions : displacement RAOs of prescribed bodies by name (solve-time data).
    chain : measurement-chain corrections by channel.
    """

    model: StageModel
    motions: Mapping[str, DisplacementRAO] = field(default_factory=dict)
    chain: MeasurementChain = field(default_factory=dict)


def embed_motions(state: ForwardState,
                  nominal: Mapping[str, DisplacementRAO] | None = None) -> StageModel:
    """The state's model with every prescribed-motion RAO that the calibration changed
    (supplied by name in ``state.motions``, differing from ``nominal``) written into the
    model as a table, so that storing the model keeps the change."""
    nominal = nominal or {}
    bodies = []
    for b in state.model.bodies:
        spec = b.motion.rao if b.motion is not None else None
        if (isinstance(spec, str) and spec in state.motions
                and state.motions[spec] is not nominal.get(spec)):
            assert b.motion is not None
            b = replace(b, motion=PrescribedMotion(state.motions[spec], b.motion.placement))
        bodies.append(b)
    return replace(state.model, bodies=tuple(bodies))


# -- candidates -------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class Candidate:
    """One hypothesis: an effect on given targets with its fitted parameters.

    Attributes
    ----------
    effect : library name (:data:`EFFECT_NAMES`).
    variant : which targets (connector group, sensor, ``body.dof``, direction).
    parameters : the fitted parameters.
    signature : what it changes in the data (channels, bands, gain or phase).
    targets : JSON-able description of the targets.
    apply_fn : ``(state, values) → state``.
    describe_fn : ``values → {parameter: value}`` for the report (adds derived values).
    initial : a starting point for the fit.
    null : parameter values that (nearly) reproduce the nominal model; the fit is never
        worse than this point.
    screen_by : variants of the same effect that must each improve the fit before this
        one is tried (a sub-group is only fitted when its whole group shows the effect).
    """

    effect: str
    variant: str
    parameters: tuple[ParameterSpec, ...]
    signature: str
    targets: Mapping[str, Any]
    apply_fn: Callable[[ForwardState, Mapping[str, float]], ForwardState]
    describe_fn: Callable[[Mapping[str, float]], dict[str, Any]] | None = None
    initial: Mapping[str, float] = field(default_factory=dict)
    null: Mapping[str, float] | None = None
    screen_by: tuple[str, ...] = ()

    @property
    def kind(self) -> str:
        """``'model'`` or ``'measurement'``."""
        parts = self.effect.split("+")
        return "model" if any(p in MODEL_EFFECTS for p in parts) else "measurement"

    @property
    def label(self) -> str:
        return f"{self.effect}[{self.variant}]" if self.variant else self.effect

    def apply(self, state: ForwardState, values: Mapping[str, float]) -> ForwardState:
        missing = [p.name for p in self.parameters if p.name not in values]
        if missing:
            raise EffectError(f"{self.label}: missing parameter(s) {missing}")
        return self.apply_fn(state, values)

    def describe(self, values: Mapping[str, float]) -> dict[str, Any]:
        out: dict[str, Any] = {p.name: float(values[p.name]) for p in self.parameters}
        if self.describe_fn is not None:
            out.update(self.describe_fn(values))
        return out


# -- connector effects ------------------------------------------------------------------
def connector_groups(model: StageModel, statics: StaticSolution | None = None
                     ) -> dict[str, tuple[str, ...]]:
    """Named groups of the load-path ropes.

    ``hoist``, ``grommets``, ``suspension`` (by name), unrecognised ropes by their own
    name, ``load_path`` (hoists + grommets) and, with several cranes, one group per crane
    prefix (``sb_hoist``, ``ps_grommets``, ``sb_load_path``: the name part before the
    role word). Only rope is grouped — connectors in tension along their line (geometric
    stiffness); supports, tuggers, dampers, moorings, fixed-direction springs and slack
    connectors are left out.
    """
    roles = {"hoist": _HOIST, "grommets": _GROMMET, "suspension": _SUSPENSION}
    groups: dict[str, list[str]] = {r: [] for r in roles}
    by_prefix: dict[tuple[str, str], list[str]] = {}
    other: list[str] = []
    tensions = statics.tensions if statics is not None else {}
    top = max((abs(t) for t in tensions.values()), default=0.0)
    for c in model.connectors:
        if c.slack or _EXCLUDED.search(c.name) or not c.geometric_stiffness:
            continue
        if statics is not None and not tensions.get(c.name, 0.0) > 1e-3 * top:
            continue
        for role, pattern in roles.items():
            m = pattern.search(c.name)
            if m:
                groups[role].append(c.name)
                prefix = c.name[:m.start()].strip("_-. ")
                by_prefix.setdefault((role, prefix), []).append(c.name)
                break
        else:
            other.append(c.name)
    out = {k: tuple(v) for k, v in groups.items() if v}
    for name in other:
        out[name] = (name,)
    if "hoist" in out and "grommets" in out:
        out["load_path"] = out["hoist"] + out["grommets"]
    prefixes = sorted({p for (_, p) in by_prefix if p})
    if len(prefixes) > 1:
        for (role, prefix), names in by_prefix.items():
            if prefix:
                out.setdefault(f"{prefix}_{role}", tuple(names))
        for prefix in prefixes:
            path = by_prefix.get(("hoist", prefix), []) + by_prefix.get(("grommets", prefix), [])
            if by_prefix.get(("hoist", prefix)) and by_prefix.get(("grommets", prefix)):
                out.setdefault(f"{prefix}_load_path", tuple(path))
    return out


def group_parents(groups: Mapping[str, Sequence[str]]) -> dict[str, str | None]:
    """Each group's smallest strict super-group (``None`` at the top)."""
    out: dict[str, str | None] = {}
    for name, members in groups.items():
        sup = [(len(v), k) for k, v in groups.items()
               if k != name and set(members) < set(v)]
        out[name] = min(sup)[1] if sup else None
    return out


def _static_solution(model: StageModel) -> StaticSolution:
    try:
        return solve_statics(model)
    except ModelError as exc:
        raise EffectError(f"model: statics failed: {exc}") from exc


def _carried_mass(model: StageModel, c: Connector, tension: float) -> float:
    """Mass [kg] used for a connector's critical damping (as the assembly does)."""
    if c.critical_mass is not None:
        return float(c.critical_mass)
    if tension != 0 and model.gravity > 0:
        return abs(tension) / model.gravity
    masses = [model.body(e.body).mass for e in (c.a, c.b)
              if e.body is not None and model.body(e.body).kind != "prescribed"]
    if not masses:
        raise EffectError(f"connectors[{c.name!r}]: no mass to refer critical damping to")
    return masses[0] if len(masses) == 1 else masses[0] * masses[1] / sum(masses)


def _existing_damping(model: StageModel, c: Connector, k: float, t0: float) -> float:
    if c.damping is not None:
        return float(c.damping)
    if c.damping_fraction_critical:
        return float(c.damping_fraction_critical) * 2.0 * math.sqrt(
            k * _carried_mass(model, c, t0))
    return 0.0


def connector_damping(model: StageModel, group: str, connectors: Sequence[str], *,
                      statics: StaticSolution | None = None) -> Candidate:
    """Extra axial damping ``Δc_i = ζ · 2√(k_i m_i)`` on ``connectors`` (one ζ for all).

    ``k_i`` is the connector's axial stiffness and ``m_i`` the mass it carries (static
    tension / g), so ζ is each connector's own fraction of critical, as in the thesis'
    1.5 % default (eq. 6.17) and the simulator's ``*_damping_ratio``.
    """
    st = statics or _static_solution(model)
    names = tuple(connectors)
    crit: dict[str, float] = {}
    base: dict[str, float] = {}
    for n in names:
        c = model.connector(n)
        if n not in st.axial_stiffness:
            raise EffectError(f"connector_damping: connector {n!r} is slack")
        k, t0 = st.axial_stiffness[n], st.tensions[n]
        crit[n] = 2.0 * math.sqrt(k * _carried_mass(model, c, t0))
        base[n] = _existing_damping(model, c, k, t0)
    spec = ParameterSpec("damping_fraction_critical", *CONNECTOR_DAMPING_BOUNDS,
                         lower_is_absence=True,
                         description="extra damping, fraction of each connector's critical")

    def apply(state: ForwardState, v: Mapping[str, float]) -> ForwardState:
        zeta = float(v[spec.name])
        conns = tuple(
            replace(c, damping=base[c.name] + zeta * crit[c.name], damping_fraction_critical=None)
            if c.name in crit else c for c in state.model.connectors)
        return replace(state, model=replace(state.model, connectors=conns))

    def describe(v: Mapping[str, float]) -> dict[str, Any]:
        zeta = float(v[spec.name])
        return {"connectors": list(names),
                "extra_damping_N_s_per_m": {n: zeta * crit[n] for n in names},
                "critical_damping_N_s_per_m": dict(crit)}

    return Candidate(
        "connector_damping", group, (spec,),
        "axial damping of the rope: hook load and the motions of everything hanging from "
        "it, mostly near the rigging's bounce resonance; at wave frequencies far below it "
        "the lag of the load behind the tip is at most ≈ (ω/ωn)²/2",
        {"connectors": list(names)}, apply, describe, {spec.name: 0.05},
        {spec.name: spec.lower})


def _rope_modulus(c: Connector) -> tuple[float, bool]:
    """Nominal modulus [Pa] of a connector's rope and whether it was assumed."""
    if c.rope is not None:
        if c.rope.youngs_modulus is not None:
            return float(c.rope.youngs_modulus), False
        curve = c.rope.modulus_curve
        assert curve is not None
        return float(np.median(curve.modulus)), False
    return ASSUMED_ROPE_MODULUS, True


def _scale_connector(c: Connector, s: float) -> Connector:
    if c.stiffness is not None:
        return replace(c, stiffness=c.stiffness * s)
    if c.ea is not None:
        return replace(c, ea=c.ea * s)
    rope = c.rope
    assert rope is not None
    if rope.youngs_modulus is not None:
        return replace(c, rope=replace(rope, youngs_modulus=rope.youngs_modulus * s))
    curve = rope.modulus_curve
    assert curve is not None
    return replace(c, rope=replace(rope, modulus_curve=ModulusCurve(
        curve.load_ratio, curve.modulus * s)))


def connector_stiffness(model: StageModel, group: str, connectors: Sequence[str], *,
                        nominal_modulus: Mapping[str, float] | None = None,
                        modulus_bounds: tuple[float, float] = ROPE_MODULUS_BOUNDS) -> Candidate:
    """Rope modulus of ``connectors`` scaled by one factor ``s`` (E_i = s · E_i,nominal).

    Bounds keep every connector's modulus inside ``modulus_bounds`` (20–210 GPa). A
    connector given by EA or stiffness is taken to be rope of ``nominal_modulus[name]``
    or :data:`ASSUMED_ROPE_MODULUS` (the report says so).
    """
    names = tuple(connectors)
    e0: dict[str, float] = {}
    assumed: list[str] = []
    for n in names:
        c = model.connector(n)
        if nominal_modulus and n in nominal_modulus:
            e0[n] = float(nominal_modulus[n])
        else:
            e0[n], guess = _rope_modulus(c)
            if guess:
                assumed.append(n)
    lo = max(modulus_bounds[0] / e for e in e0.values())
    hi = min(modulus_bounds[1] / e for e in e0.values())
    if not lo < hi:
        raise EffectError(f"connector_stiffness[{group}]: the nominal moduli "
                          f"{ {k: v / 1e9 for k, v in e0.items()} } GPa leave no common "
                          "scale inside the plausible range")
    spec = ParameterSpec("modulus_scale", lo, hi,
                         description="factor on the rope modulus E of the connectors")

    def apply(state: ForwardState, v: Mapping[str, float]) -> ForwardState:
        s = float(v[spec.name])
        conns = tuple(_scale_connector(c, s) if c.name in e0 else c
                      for c in state.model.connectors)
        return replace(state, model=replace(state.model, connectors=conns))

    def describe(v: Mapping[str, float]) -> dict[str, Any]:
        s = float(v[spec.name])
        out: dict[str, Any] = {"connectors": list(names),
                               "youngs_modulus_Pa": {n: s * e for n, e in e0.items()},
                               "nominal_youngs_modulus_Pa": dict(e0)}
        if assumed:
            out["assumed_nominal_modulus"] = assumed
        return out

    return Candidate(
        "connector_stiffness", group, (spec,),
        "axial stiffness of the rope: hook load ∝ stiffness × relative motion where the load "
        "is held (lift-off, set-down); shifts the bounce resonance; free-hanging at wave "
        "frequencies far below resonance it barely shows",
        {"connectors": list(names), "modulus_bounds_Pa": list(modulus_bounds)},
        apply, describe, {spec.name: min(max(1.0, lo * 1.01), hi / 1.01)},
        {spec.name: 1.0} if lo <= 1.0 <= hi else None)


# -- body damping -----------------------------------------------------------------------
@dataclass(frozen=True)
class Resonance:
    """A dof's 1-DoF resonance: natural frequency [rad/s] and damping ratio [-]."""

    omega_n: float
    zeta: float


def estimate_resonance(omega: npt.ArrayLike, values: npt.ArrayLike) -> Resonance | None:
    """Natural frequency and damping ratio of a resonant RAO ``values(ω)``.

    Near a resonance the RAO of a 1-DoF oscillator is ``P(ω)/(ω_n² − ω² + 2iζω_nω)``
    with a smooth numerator (wave-force and phase-reference factors). ``P`` is taken
    as a complex quadratic in ω over the peak region and (ω_n, ζ) are found by variable
    projection (linear least squares for ``P`` inside a bounded search on (ω_n, ζ)),
    on the relative error. Returns ``None`` without a clear interior peak.
    """
    w = np.asarray(omega, dtype=float)
    h = np.asarray(values, dtype=complex)
    mag = np.abs(h)
    if w.size < 7 or not np.any(mag > 0):
        return None
    i = int(np.argmax(mag))
    if i < 2 or i > w.size - 3:
        return None
    half = mag[i] / math.sqrt(2.0)
    lo_i, hi_i = i, i
    while lo_i > 0 and mag[lo_i] > half:
        lo_i -= 1
    while hi_i < w.size - 1 and mag[hi_i] > half:
        hi_i += 1
    if mag[lo_i] > half or mag[hi_i] > half:
        return None  # not a resonance peak inside the table
    wp = w[i]
    width = max(w[hi_i] - w[lo_i], 2 * (w[1] - w[0]))
    sel = (w >= wp - 1.5 * width) & (w <= wp + 1.5 * width)
    if np.count_nonzero(sel) < 5:
        sel = np.zeros_like(sel)
        sel[max(i - 3, 0): i + 4] = True
    ws, hs = w[sel], h[sel]
    basis = np.column_stack([np.ones_like(ws), ws - wp, (ws - wp) ** 2]).astype(complex)

    def residual(p: FloatArray) -> float:
        wn, zeta = p
        d = wn**2 - ws**2 + 2j * zeta * wn * ws
        a = basis / d[:, None]
        coef, *_ = np.linalg.lstsq(a / np.abs(hs)[:, None], hs / np.abs(hs), rcond=None)
        r = (a @ coef - hs) / np.abs(hs)
        return float(np.sum(np.abs(r) ** 2))

    import scipy.optimize as so

    z0 = max(width / (2 * wp), 1e-3)
    best = so.minimize(residual, [wp, z0], method="Nelder-Mead",
                       options={"xatol": 1e-7, "fatol": 1e-14, "maxiter": 2000})
    wn, zeta = (float(x) for x in best.x)
    if not (w[0] < wn < w[-1] and 0 < zeta < 1):
        return None
    return Resonance(wn, zeta)


def _resolve_rao(model: StageModel, body: RigidBody,
                 motions: Mapping[str, DisplacementRAO]) -> DisplacementRAO:
    assert body.motion is not None
    spec = body.motion.rao
    if isinstance(spec, DisplacementRAO):
        return spec
    if spec not in motions:
        raise EffectError(f"bodies[{body.name!r}].motion.rao: RAO {spec!r} not supplied")
    return motions[spec]


def _dof_resonance(rao: DisplacementRAO, dof: int) -> Resonance | None:
    """The dof's resonance on the heading where it responds most."""
    mag = np.abs(rao.values[:, :, dof])
    if not np.any(mag > 0):
        return None
    j = int(np.argmax(mag.max(axis=0)))
    return estimate_resonance(rao.omega, rao.values[:, j, dof])


def body_viscous_damping(model: StageModel, body: str, dof: str, *,
                         hydro: Mapping[str, HydroDatabase] | None = None,
                         motions: Mapping[str, DisplacementRAO] | None = None,
                         resonance: Resonance | None = None) -> Candidate:
    """Extra linear viscous damping ζ (fraction of critical) on one dof of a body.

    - Prescribed body: its RAO's ``dof`` column (in the RAO frame) is multiplied by
      ``D(ζ₀)/D(ζ₀ + ζ)``, ``D(ζ) = 1 − r² + 2iζr``, ``r = ω/ω_n``, with ``(ω_n, ζ₀)``
      given or estimated from the RAO (:func:`estimate_resonance`) — the simulator's
      ``with_extra_damping``.
    - Floating body: ``B_dd += ζ · 2√(C_dd (M_dd + A_dd(ω_n)))`` in its
      ``extra_damping`` (global axes at the CoG), ω_n from ``C/(M + A)`` iterated.
    """
    if dof not in ("heave", "roll", "pitch"):
        raise EffectError(f"body_viscous_damping: dof must be heave, roll or pitch, got {dof!r}")
    b = model.body(body)
    idx = DOF_NAMES.index(dof)
    spec = ParameterSpec("damping_fraction_critical", *BODY_DAMPING_BOUNDS,
                         lower_is_absence=True,
                         description=f"extra viscous {dof} damping of {body}, fraction of "
                         "critical")
    motions = dict(motions or {})
    if b.kind == "prescribed":
        res = _prescribed_resonance(model, b, idx, motions, resonance, "body_viscous_damping",
                                    "damp")

        def factor(w: FloatArray, zeta: float) -> ComplexArray:
            x = w / res.omega_n
            return np.asarray((1.0 - x**2 + 2j * res.zeta * x)
                              / (1.0 - x**2 + 2j * (res.zeta + zeta) * x), dtype=complex)

        apply = _prescribed_dof_change(body, idx, spec.name, factor)

        def describe(v: Mapping[str, float]) -> dict[str, Any]:
            return {"body": body, "dof": dof, "natural_period_s": 2 * math.pi / res.omega_n,
                    "nominal_damping_fraction_critical": res.zeta,
                    "applied_to": "prescribed-motion RAO"}

        targets = {"body": body, "dof": dof, "natural_period_s": 2 * math.pi / res.omega_n,
                   "nominal_damping_fraction_critical": res.zeta}
    elif b.kind == "floating":
        c, m = _floating_restoring(model, body, idx, hydro or {}, motions)
        crit = 2.0 * math.sqrt(c * m)

        def apply(state: ForwardState, v: Mapping[str, float]) -> ForwardState:
            zeta = float(v[spec.name])
            body_now = state.model.body(body)
            extra = (np.zeros((6, 6)) if body_now.extra_damping is None
                     else body_now.extra_damping.copy())
            extra[idx, idx] += zeta * crit
            bodies = tuple(replace(x, extra_damping=extra) if x.name == body else x
                           for x in state.model.bodies)
            return replace(state, model=replace(state.model, bodies=bodies))

        def describe(v: Mapping[str, float]) -> dict[str, Any]:
            unit = "N_s_per_m" if idx < 3 else "N_m_s_per_rad"
            return {"body": body, "dof": dof, f"extra_damping_{unit}": v[spec.name] * crit,
                    f"critical_damping_{unit}": crit, "applied_to": "extra_damping"}

        targets = {"body": body, "dof": dof}
    else:
        raise EffectError(f"body_viscous_damping: body {body!r} is {b.kind!r}; only floating "
                          "and prescribed bodies have hydrodynamic damping")
    return Candidate(
        "body_viscous_damping", f"{body}.{dof}", (spec,),
        f"lower {dof} response of {body} near its natural frequency, and of every channel "
        "driven by it; no change away from that resonance",
        targets, apply, describe, {spec.name: 0.05}, {spec.name: spec.lower})


def _prescribed_resonance(model: StageModel, b: RigidBody, idx: int,
                          motions: Mapping[str, DisplacementRAO], given: Resonance | None,
                          effect: str, verb: str) -> Resonance:
    """The resonance of a prescribed body's dof: ``given`` or estimated from its RAO."""
    res = given or _dof_resonance(_resolve_rao(model, b, motions), idx)
    if res is None:
        raise EffectError(f"{effect}[{b.name}.{DOF_NAMES[idx]}]: the motion RAO shows no "
                          f"{DOF_NAMES[idx]} resonance to {verb}")
    return res


def _prescribed_dof_change(body: str, idx: int, name: str,
                           factor: Callable[[FloatArray, float], ComplexArray]
                           ) -> Callable[[ForwardState, Mapping[str, float]], ForwardState]:
    """``apply`` of an effect that multiplies one dof of a prescribed body's RAO by
    ``factor(ω, parameter)``."""

    def modified(r: DisplacementRAO, value: float) -> DisplacementRAO:
        vals = r.values.copy()
        vals[:, :, idx] *= factor(r.omega, value)[:, None]
        return replace(r, values=vals)

    def apply(state: ForwardState, v: Mapping[str, float]) -> ForwardState:
        value = float(v[name])
        body_now = state.model.body(body)
        assert body_now.motion is not None
        src = body_now.motion.rao
        if isinstance(src, DisplacementRAO):
            # Every body driven by this RAO (a vessel and its crane tip) moves with it.
            new_rao = modified(src, value)
            bodies = tuple(
                replace(x, motion=PrescribedMotion(new_rao, x.motion.placement))
                if x.motion is not None and x.motion.rao is src else x
                for x in state.model.bodies)
            return replace(state, model=replace(state.model, bodies=bodies))
        mots = dict(state.motions)
        mots[src] = modified(_resolve_rao(state.model, body_now, state.motions), value)
        return replace(state, motions=mots)

    return apply


def _floating_restoring(model: StageModel, body: str, idx: int,
                        hydro: Mapping[str, HydroDatabase],
                        motions: Mapping[str, DisplacementRAO]) -> tuple[float, float]:
    """Restoring ``C`` and inertia ``M + A(ω_n)`` of one dof of a floating body (SI).

    ``C`` is the dof's restoring against the earth: hydrostatics, moorings and the
    tension (geometric) terms. The connectors' axial stiffness is left out: it ties the
    body to the booms and loads that ride along in its heave/roll/pitch mode, so it is
    no restoring of that mode (a steep boom suspension would otherwise double C33)."""
    from liftcast.core.assembly import assemble

    b = model.body(body)
    assert b.hydro is not None
    db = hydro.get(b.hydro.database)
    if db is None:
        raise EffectError(f"bodies[{body!r}].hydro: database {b.hydro.database!r} not supplied")
    w = float(np.median(db.omega))
    for _ in range(6):
        system = assemble(model, hydro, omega=[w], motions=motions)
        s = system.layout.start(body) + idx
        ops = system.connector_operator[:, s]
        c = float(system.stiffness[s, s] - np.sum(system.connector_stiffness * ops**2))
        a = system.added_mass
        m = float(system.mass[s, s] + (a[0, s, s] if a is not None else 0.0))
        if not (c > 0 and m > 0):
            raise EffectError(f"body_viscous_damping[{body}.{DOF_NAMES[idx]}]: no restoring "
                              "stiffness (not a resonant dof)")
        w_new = math.sqrt(c / m)
        w_new = min(max(w_new, float(db.omega[0])), float(db.omega[-1]))
        if abs(w_new - w) < 1e-4 * w:
            break
        w = w_new
    return c, m


def body_restoring(model: StageModel, body: str, dof: str, *,
                   hydro: Mapping[str, HydroDatabase] | None = None,
                   motions: Mapping[str, DisplacementRAO] | None = None,
                   resonance: Resonance | None = None) -> Candidate:
    """A fraction ``f`` of a body's roll or pitch restoring lost.

    Free surfaces of ballast water lower the metacentric height by ``Σ ρ i_t / Δ`` (the
    tanks' free-surface moments of inertia); a CoG higher than modelled does the same.
    Wave excitation, inertia and damping stay.

    - Floating body: ``C_dd −= f C_dd`` in its ``free_surface_correction`` (``C`` as in
      :func:`body_viscous_damping`, i.e. without the connectors' axial stiffness); the
      equivalent GM loss ``f C / (m g)`` is reported.
    - Prescribed body: its RAO's ``dof`` column × ``D₀/D₁``, ``D₀ = 1 − r² + 2iζr``,
      ``D₁ = 1 − f − r² + 2iζr``, ``r = ω/ω_n``, with ``(ω_n, ζ)`` given or estimated
      from the RAO (:func:`estimate_resonance`).
    """
    if dof not in ("roll", "pitch"):
        raise EffectError(f"body_restoring: dof must be roll or pitch, got {dof!r}")
    b = model.body(body)
    idx = DOF_NAMES.index(dof)
    spec = ParameterSpec("restoring_reduction", *RESTORING_LOSS_BOUNDS, lower_is_absence=True,
                         description=f"fraction of the {dof} restoring of {body} lost (free "
                         "surfaces, CoG height)")
    motions = dict(motions or {})
    if b.kind == "prescribed":
        res = _prescribed_resonance(model, b, idx, motions, resonance, "body_restoring",
                                    "shift")

        def factor(w: FloatArray, f: float) -> ComplexArray:
            x = w / res.omega_n
            return np.asarray((1.0 - x**2 + 2j * res.zeta * x)
                              / (1.0 - f - x**2 + 2j * res.zeta * x), dtype=complex)

        apply = _prescribed_dof_change(body, idx, spec.name, factor)
        period = 2 * math.pi / res.omega_n

        def describe(v: Mapping[str, float]) -> dict[str, Any]:
            f = v[spec.name]
            return {"body": body, "dof": dof, "natural_period_s": period,
                    "natural_period_after_s": period / math.sqrt(1.0 - f),
                    "nominal_damping_fraction_critical": res.zeta,
                    "applied_to": "prescribed-motion RAO"}

        targets = {"body": body, "dof": dof, "natural_period_s": period}
    elif b.kind == "floating":
        c, m = _floating_restoring(model, body, idx, hydro or {}, motions)
        period = 2 * math.pi * math.sqrt(m / c)
        weight = b.mass * model.gravity

        def apply(state: ForwardState, v: Mapping[str, float]) -> ForwardState:
            body_now = state.model.body(body)
            fsc = (np.zeros((6, 6)) if body_now.free_surface_correction is None
                   else body_now.free_surface_correction.copy())
            fsc[idx, idx] -= float(v[spec.name]) * c
            bodies = tuple(replace(x, free_surface_correction=fsc) if x.name == body else x
                           for x in state.model.bodies)
            return replace(state, model=replace(state.model, bodies=bodies))

        def describe(v: Mapping[str, float]) -> dict[str, Any]:
            f = v[spec.name]
            return {"body": body, "dof": dof, "restoring_N_m_per_rad": c,
                    "restoring_loss_N_m_per_rad": f * c, "gm_loss_m": f * c / weight,
                    "natural_period_s": period,
                    "natural_period_after_s": period / math.sqrt(1.0 - f),
                    "applied_to": "free_surface_correction"}

        targets = {"body": body, "dof": dof, "natural_period_s": period}
    else:
        raise EffectError(f"body_restoring: body {body!r} is {b.kind!r}; only floating and "
                          "prescribed bodies have hydrostatic restoring")
    return Candidate(
        "body_restoring", f"{body}.{dof}", (spec,),
        f"{dof} resonance of {body} at a longer period and higher, and every channel driven "
        "by it; little change at shorter periods",
        targets, apply, describe, {spec.name: 0.1}, {spec.name: spec.lower})


# -- measurement-chain effects ----------------------------------------------------------
def sensor_time_offset(sensor: str, channels: Sequence[str], *,
                       max_offset: float = MAX_TIME_OFFSET) -> Candidate:
    """Clock offset τ [s] of one sensor's channels relative to the others.

    Recorded time = true time + τ, so the channel reads ``x(t − τ)``: ``× e^{−iωτ}``
    (phase −ωτ, proportional to frequency; gains unchanged).
    """
    names = tuple(channels)
    spec = ParameterSpec("time_offset_s", -max_offset, max_offset, log=False,
                         description="clock offset: positive = time stamps late")

    def apply(state: ForwardState, v: Mapping[str, float]) -> ForwardState:
        tau = float(v[spec.name])
        chain = dict(state.chain)
        for n in names:
            chain[n] = chain.get(n, ChannelCorrection()).combine(ChannelCorrection(
                time_offset=tau))
        return replace(state, chain=chain)

    def describe(v: Mapping[str, float]) -> dict[str, Any]:
        return {"sensor": sensor, "channels": list(names)}

    return Candidate(
        "sensor_time_offset", sensor, (spec,),
        f"phase of {', '.join(names)} against every other channel shifted by −ωτ "
        "(proportional to frequency); no auto-spectrum changes",
        {"sensor": sensor, "channels": list(names)}, apply, describe, {spec.name: 0.0},
        {spec.name: 0.0})


def sensor_highpass(sensor: str, channels: Sequence[str]) -> Candidate:
    """A 2nd-order Butterworth high-pass of corner ω_c on one sensor's position and
    velocity channels: the heave filter of an MRU, whose heave is integrated from
    accelerations and must be high-passed against drift. Below ω_c its gain falls as
    (ω/ω_c)² and its phase leads (π at ω → 0, π/2 at ω_c)."""
    names = tuple(channels)
    spec = ParameterSpec("corner_frequency_rad_s", *HIGHPASS_CORNER_BOUNDS,
                         lower_is_absence=True,
                         description="corner of the sensor's high-pass (2π / heave-filter "
                         "period)")

    def apply(state: ForwardState, v: Mapping[str, float]) -> ForwardState:
        chain = dict(state.chain)
        for n in names:
            chain[n] = chain.get(n, ChannelCorrection()).combine(ChannelCorrection(
                highpass=(float(v[spec.name]),)))
        return replace(state, chain=chain)

    def describe(v: Mapping[str, float]) -> dict[str, Any]:
        return {"sensor": sensor, "channels": list(names),
                "corner_period_s": 2 * math.pi / v[spec.name]}

    return Candidate(
        "sensor_highpass", sensor, (spec,),
        f"{', '.join(names)} only: gain falling as (ω/ω_c)² and a phase lead growing to π "
        "below ω_c; accelerations, rates and other sensors unchanged",
        {"sensor": sensor, "channels": list(names)}, apply, describe,
        {spec.name: 0.05}, {spec.name: spec.lower})


def load_cell_transfer(channel: str) -> Candidate:
    """Load-pin transfer ``g/(1 + iωT)`` on the dynamic part of a tension channel."""
    gain = ParameterSpec("gain", *LOAD_CELL_GAIN_BOUNDS,
                         description="load-pin gain on the dynamic hook load")
    lag = ParameterSpec("time_constant_s", *LOAD_CELL_LAG_BOUNDS, lower_is_absence=True,
                        description="first-order lag of the load-pin chain")

    def apply(state: ForwardState, v: Mapping[str, float]) -> ForwardState:
        chain = dict(state.chain)
        chain[channel] = chain.get(channel, ChannelCorrection()).combine(
            ChannelCorrection(gain=float(v[gain.name]), lags=(float(v[lag.name]),)))
        return replace(state, chain=chain)

    def describe(v: Mapping[str, float]) -> dict[str, Any]:
        return {"channel": channel}

    return Candidate(
        "load_cell_transfer", channel, (gain, lag),
        f"{channel} only: gain g at all frequencies, falling as 1/√(1 + ω²T²) with a lag "
        "atan(ωT) above 1/T; no motion channel changes",
        {"channel": channel}, apply, describe, {gain.name: 1.0, lag.name: 0.01},
        {gain.name: 1.0, lag.name: lag.lower})


# -- lift-object restraint --------------------------------------------------------------
def lift_object_restraint(model: StageModel, obj: str, anchor: str, direction: str, *,
                          point: npt.ArrayLike | None = None) -> Candidate:
    """Horizontal spring-damper(s) from the lifted object ``obj`` to ``anchor`` (vessel).

    ``direction`` is ``'x'``, ``'y'`` or ``'xy'`` (one line along each, equal
    properties). Each line is a connector from ``point`` (default the object's CoG) on
    the object to a point of the anchor body :data:`RESTRAINT_LINE_LENGTH` m away along
    the line, without pretension or geometric stiffness: linearised, it resists the
    relative motion along its direction with ``k`` and ``c``, as a tugger winch does.
    """
    ob = model.body(obj)
    model.body(anchor)
    p = ob.cog.copy() if point is None else np.asarray(point, dtype=float)
    axes = {"x": np.array([1.0, 0.0, 0.0]), "y": np.array([0.0, 1.0, 0.0])}
    if direction not in ("x", "y", "xy"):
        raise EffectError(f"lift_object_restraint: direction must be 'x', 'y' or 'xy', "
                          f"got {direction!r}")
    k = ParameterSpec("stiffness_N_per_m", *RESTRAINT_STIFFNESS_BOUNDS, lower_is_absence=True,
                      description="horizontal stiffness of each restraint line")
    c = ParameterSpec("damping_N_s_per_m", *RESTRAINT_DAMPING_BOUNDS, lower_is_absence=True,
                      description="damping of each restraint line")
    names = [f"calibration_restraint_{d}" for d in direction]
    existing = {x.name for x in model.connectors}
    if existing & set(names):
        raise EffectError(f"lift_object_restraint: model already has connectors {names}")

    def apply(state: ForwardState, v: Mapping[str, float]) -> ForwardState:
        new = [Connector(n, Attachment(obj, p), Attachment(
            anchor, p - RESTRAINT_LINE_LENGTH * axes[d]), stiffness=float(v[k.name]),
            damping=float(v[c.name]), geometric_stiffness=False)
            for n, d in zip(names, direction, strict=True)]
        return replace(state, model=replace(state.model,
                                            connectors=state.model.connectors + tuple(new)))

    def describe(v: Mapping[str, float]) -> dict[str, Any]:
        return {"object": obj, "anchor": anchor, "direction": direction,
                "point_m": p.tolist(), "connectors": names}

    return Candidate(
        "lift_object_restraint", direction, (k, c),
        f"horizontal ({direction}) motion of {obj} held towards the vessel: its pendulum "
        "response falls and its natural frequency rises; vertical channels and the hook "
        "load barely change",
        {"object": obj, "anchor": anchor, "direction": direction}, apply, describe,
        {k.name: 1e5, c.name: 1e4}, {k.name: k.lower, c.name: c.lower})


# -- enumeration ------------------------------------------------------------------------
def sensor_groups(channels: Sequence[Any]) -> dict[str, tuple[str, ...]]:
    """Channels sharing one device: the same body and point (tension channels alone).

    A record channel carries no device id; channels measured at the same point of the
    same body come from one motion sensor and share its clock. Each group is named by
    its channels' common name prefix (``load_x``, ``load_z`` → ``load``).
    """
    members: dict[tuple[Any, ...], list[str]] = {}
    for ch in channels:
        if ch.kind == "tension" or ch.body is None or ch.point is None:
            key: tuple[Any, ...] = ("channel", ch.name)
        else:
            key = (ch.body, ch.point_frame,
                   *np.round(np.asarray(ch.point, dtype=float), 6).tolist())
        members.setdefault(key, []).append(ch.name)
    out: dict[str, tuple[str, ...]] = {}
    for names in members.values():
        label = _shared_prefix(names) if len(names) > 1 else names[0]
        label = label or names[0]
        while label in out:
            label += "'"
        out[label] = tuple(names)
    return out


def _shared_prefix(names: Sequence[str]) -> str:
    prefix = names[0]
    for n in names[1:]:
        while not n.startswith(prefix):
            prefix = prefix[:-1]
    return prefix.rstrip("_-. ")


def _lifted_object(model: StageModel, hook_connectors: Sequence[str]) -> str | None:
    """The heaviest free body hanging from the crane (below the hoist)."""
    free = [b for b in model.bodies if b.kind == "free"]
    if not free:
        return None
    hung = set()
    for c in model.connectors:
        if _GROMMET.search(c.name) or c.name in hook_connectors:
            for e in (c.a, c.b):
                if e.body is not None and model.body(e.body).kind == "free":
                    hung.add(e.body)
    pool = [b for b in free if b.name in hung] or free
    return max(pool, key=lambda b: b.mass).name


def _crane_vessel(model: StageModel) -> str | None:
    """The body carrying the crane: the top end of the hoist, followed through hinges."""
    for c in model.connectors:
        if not _HOIST.search(c.name):
            continue
        for e in (c.a, c.b):
            if e.body is None:
                continue
            b = model.body(e.body)
            if b.kind in ("floating", "prescribed"):
                return b.name
            for h in model.hinges:
                other = h.body_b if h.body_a == b.name else (
                    h.body_a if h.body_b == b.name else None)
                if other is not None and model.body(other).kind in ("floating", "prescribed"):
                    return other
    held = [b for b in model.bodies if b.kind in ("floating", "prescribed")]
    return held[0].name if held else None


def candidate_effects(
    model: StageModel,
    channels: Sequence[Any],
    *,
    hydro: Mapping[str, HydroDatabase] | None = None,
    motions: Mapping[str, DisplacementRAO] | None = None,
    effects: Sequence[str] | None = None,
    options: Mapping[str, Any] | None = None,
) -> list[Candidate]:
    """Every candidate (effect × variant) that applies to this model and these channels.

    Parameters
    ----------
    model, hydro, motions : the nominal stage model and its data.
    channels : the record channels used (:class:`~liftcast.core.records.Channel`).
    effects : restrict to these effect names (default all but ``none``).
    options : per-effect settings: ``nominal_modulus_Pa`` ({connector: E}),
        ``connector_groups`` ({group: [connectors]}), ``sensors`` ({sensor:
        [channels]}), ``resonances`` ({"body.dof": [T_n s, ζ₀]}), ``lifted_object``,
        ``restraint_anchor``, ``max_time_offset_s``.

    Variants that cannot apply (a dof without resonance, a single sensor) are skipped
    with a log message.
    """
    opts = dict(options or {})
    wanted = tuple(effects) if effects is not None else EFFECT_NAMES[:-1]
    unknown = set(wanted) - set(EFFECT_NAMES)
    if unknown:
        raise EffectError(f"effects: unknown effect(s) {sorted(unknown)}; known are "
                          f"{list(EFFECT_NAMES)}")
    out: list[Candidate] = []
    statics = None
    if {"connector_damping", "connector_stiffness"} & set(wanted) and model.connectors:
        statics = _static_solution(model)
    groups = {k: tuple(v) for k, v in (opts.get("connector_groups") or
                                       connector_groups(model, statics)).items()}
    # Larger groups first; a group's parts only when the group shows the effect.
    parents = group_parents(groups)
    for name in sorted(groups, key=lambda n: -len(groups[n])):
        conns = groups[name]
        parent = parents[name]
        screen = (parent,) if parent is not None else ()
        if "connector_damping" in wanted:
            out.append(replace(connector_damping(model, name, conns, statics=statics),
                               screen_by=screen))
        if "connector_stiffness" in wanted:
            try:
                out.append(replace(connector_stiffness(
                    model, name, conns, nominal_modulus=opts.get("nominal_modulus_Pa")),
                    screen_by=screen))
            except EffectError as exc:
                LOG.info("skipped: %s", exc)
    body_effects = [e for e in ("body_viscous_damping", "body_restoring") if e in wanted]
    if body_effects:
        given = opts.get("resonances") or {}
        seen_raos: list[Any] = []
        for b in model.bodies:
            if b.kind not in ("floating", "prescribed"):
                continue
            if b.kind == "prescribed":
                # Bodies driven by one RAO (a vessel and its crane tip) are one vessel.
                assert b.motion is not None
                rao_id = b.motion.rao if isinstance(b.motion.rao, str) else id(b.motion.rao)
                if rao_id in seen_raos:
                    continue
                seen_raos.append(rao_id)
            for dof in ("heave", "roll", "pitch"):
                res = None
                if f"{b.name}.{dof}" in given:
                    period, zeta = given[f"{b.name}.{dof}"]
                    res = Resonance(2 * math.pi / float(period), float(zeta))
                for effect in body_effects:
                    if effect == "body_restoring" and dof == "heave":
                        continue  # free surfaces and CoG height change roll and pitch only
                    make = body_viscous_damping if effect == "body_viscous_damping" \
                        else body_restoring
                    try:
                        out.append(make(model, b.name, dof, hydro=hydro, motions=motions,
                                        resonance=res))
                    except (EffectError, ModelError) as exc:
                        LOG.info("skipped: %s", exc)
    names = [c.name for c in channels]
    if "sensor_time_offset" in wanted:
        sensors = opts.get("sensors") or sensor_groups(channels)
        if len(sensors) > 1:
            for sensor, chans in sensors.items():
                chans = tuple(c for c in chans if c in names)
                if chans and len(chans) < len(names):
                    out.append(sensor_time_offset(sensor, chans, max_offset=float(
                        opts.get("max_time_offset_s", MAX_TIME_OFFSET))))
    if "sensor_highpass" in wanted:
        kinds = {c.name: c.kind for c in channels}
        for sensor, chans in (opts.get("sensors") or sensor_groups(channels)).items():
            filtered = tuple(c for c in chans if kinds.get(c) in HIGHPASSED_KINDS)
            if filtered:
                out.append(sensor_highpass(sensor, filtered))
    hook = [c for c in channels if c.kind == "tension"]
    if "load_cell_transfer" in wanted:
        for ch in hook:
            out.append(load_cell_transfer(ch.name))
    if "lift_object_restraint" in wanted:
        hook_conns = [n for c in hook for n in c.connectors]
        obj = opts.get("lifted_object") or _lifted_object(model, hook_conns)
        anchor = opts.get("restraint_anchor") or _crane_vessel(model)
        if obj is not None and anchor is not None:
            for d in ("x", "y", "xy"):
                out.append(replace(lift_object_restraint(model, obj, anchor, d),
                                   screen_by=("x", "y") if d == "xy" else ()))
        else:
            LOG.info("skipped lift_object_restraint: no lifted object or crane vessel found")
    return out


def none_candidate() -> Candidate:
    """The nominal model (no parameters)."""
    return Candidate("none", "", (), "the nominal model", {}, lambda s, v: s, None)


def combine(a: Candidate, b: Candidate) -> Candidate:
    """Two effects together (parameters prefixed by each effect's name)."""
    pa = tuple(replace(p, name=f"{a.effect}.{p.name}") for p in a.parameters)
    pb = tuple(replace(p, name=f"{b.effect}.{p.name}") for p in b.parameters)

    def split(v: Mapping[str, float], prefix: str) -> dict[str, float]:
        n = len(prefix) + 1
        return {k[n:]: x for k, x in v.items() if k.startswith(prefix + ".")}

    def apply(state: ForwardState, v: Mapping[str, float]) -> ForwardState:
        return b.apply(a.apply(state, split(v, a.effect)), split(v, b.effect))

    def describe(v: Mapping[str, float]) -> dict[str, Any]:
        return {a.effect: a.describe(split(v, a.effect)),
                b.effect: b.describe(split(v, b.effect))}

    init = {f"{a.effect}.{k}": x for k, x in a.initial.items()}
    init |= {f"{b.effect}.{k}": x for k, x in b.initial.items()}
    null = None
    if a.null is not None and b.null is not None:
        null = {f"{a.effect}.{k}": x for k, x in a.null.items()}
        null |= {f"{b.effect}.{k}": x for k, x in b.null.items()}
    return Candidate(f"{a.effect}+{b.effect}", f"{a.variant}+{b.variant}", pa + pb,
                     f"{a.signature}; and {b.signature}",
                     {a.effect: dict(a.targets), b.effect: dict(b.targets)}, apply, describe,
                     init, null)


__all__ = [
    "EFFECT_NAMES",
    "Candidate",
    "ChannelCorrection",
    "EffectError",
    "ForwardState",
    "MeasurementChain",
    "ParameterSpec",
    "Resonance",
    "apply_chain",
    "body_viscous_damping",
    "candidate_effects",
    "chain_factors",
    "chain_from_dict",
    "chain_to_dict",
    "combine",
    "connector_damping",
    "connector_groups",
    "connector_stiffness",
    "estimate_resonance",
    "lift_object_restraint",
    "load_cell_transfer",
    "none_candidate",
    "sensor_groups",
    "sensor_time_offset",
]

"""Independent time-domain simulator of a crane lift, for test records with known truth.

This is test-support code: it generates measured-looking lift records (crane-tip and
load motions, hook load, wave elevation) from a model whose every parameter is known,
optionally with *hidden effects* that a calibration should find (extra connector
damping, changed rope stiffness, extra vessel damping, a sensor clock offset, a
load-cell lag, tugger lines). It deliberately shares nothing with the frequency-domain
solver: the suspended system is integrated in the time domain with its full nonlinear
cable geometry.

Model (all SI, global frame x bow, y port, z up, ``docs/conventions.md``)
-------------------------------------------------------------------------
- **Waves**: a random-phase sum of ``N`` components (``WaveComponents``) drawn from a
  1-D spectrum per rad/s with a fixed seed; each component has a frequency jittered
  inside its bin (no repeat period), an amplitude ``√(2 S Δω)``, a uniform random phase
  and a propagation direction ``β`` (vessel-relative, counter-clockwise from the bow,
  travelling towards), either one mean direction or drawn from a ``cos^2s`` spreading.
  Elevation at (x, y): ``ζ = Re Σ a e^{iε} e^{i(ωt − k(x cos β + y sin β))}``.
- **Vessel** (and barge): prescribed rigid-body motion ``Re Σ a e^{iε} H(ω, β) e^{iωt}``
  with ``H`` a displacement RAO (surge, sway, heave [m/m], roll, pitch, yaw [rad/m]) at
  the vessel's ``origin``, phase relative to the crest at the global origin; points
  move as ``u_P = u + θ × (P − origin)`` (linear, as RAOs are).
- **Crane tip**: a vessel point (the main-fall axle), or with ``TipFlexibility`` a
  lumped mass on three orthogonal spring-dampers to that vessel point (boom/suspension
  flexibility).
- **Main block**: point mass (3 dof), **load**: point mass (3 dof) or, with an
  inertia tensor, a rigid body (6 dof; rotation vector ``θ`` with exact Rodrigues
  kinematics for point positions and the constant-inertia kinetic energy ``½ θ̇ᵀ I θ̇``,
  valid for rotations of a few degrees).
- **Connectors**: hoist (tip → block) and grommets (block → lift points) are cables
  along the current chord, tension ``T = k (L − L0) + c L̇`` with ``k = EA/L0``,
  tension-only optional (default on). Unstretched lengths default to the nominal
  (input) geometry; the static equilibrium is solved first (the block and load sink by
  the static stretch) and is the reference state.
- **Tugger lines**: linear spring-dampers along a fixed (horizontal) direction between a
  load point and a vessel point. **Deck support** (lift-off / set-down): a vertical,
  compression-only spring-damper between a load point and the barge deck (prescribed
  barge motion); the hoist is paid in so that a given fraction of the load weight rests
  on the deck in static equilibrium.
- **Integration**: generalised-α (Chung & Hulbert 1993, spectral radius ``rho_inf``)
  with fixed step ``dt`` (default 0.04 s) and Newton iterations on a finite-difference
  tangent (``newton='full'``: to 1e-9 m every step; ``'single'``, the default: one
  Newton step on a tangent refreshed every 25 steps and whenever a cable goes slack or
  taut — its error is far below the step's own, tested). Second-order accurate;
  numerical damping only at high frequency. Statics by potential-energy minimisation.
  The run starts in static equilibrium; waves are ramped in during ``warmup`` seconds
  that are not recorded. A 30-min record with a few sensors takes a few seconds; use a
  smaller ``dt`` (e.g. 0.002 s) to resolve the block and load bounce modes exactly.
- **Sensors → records**: each sensor samples its signal at its own rate with optional
  timestamp jitter, white noise, bias, dropouts (NaN) and clock offset; the hook-load
  channel goes through the load-cell model ``static + gain × lag(dynamic)``. Signals are
  evaluated on the internal grid and interpolated to the sample times (cubic Hermite).

Output: :class:`SimRecord` with ``channels`` (name → :class:`Channel` with ``time_s``,
``values``, ``kind``, ``units``, ``body``, ``point``, ``axis``) and ``truth`` (all
parameters, the static state, clean signals on the internal grid and clean channel
values). :meth:`SimRecord.to_dict` gives plain dicts.
"""

from __future__ import annotations

import dataclasses
import json
import logging
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
import numpy.typing as npt
import scipy.interpolate as si
import scipy.optimize as so
import scipy.signal as ss

from liftcast.core.constants import G
from liftcast.core.conventions import wavenumber
from liftcast.core.rao import DisplacementRAO

LOG = logging.getLogger(__name__)

FloatArray = npt.NDArray[np.float64]
ComplexArray = npt.NDArray[np.complex128]
RAOFunction = Callable[[FloatArray, FloatArray], ComplexArray]

TWO_PI = 2.0 * np.pi
E_Z = np.array([0.0, 0.0, 1.0])


class SimError(ValueError):
    """Inconsistent simulator input (the message names the field)."""


def _vec3(v: npt.ArrayLike, name: str) -> FloatArray:
    a = np.asarray(v, dtype=float)
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise SimError(f"{name} must be a finite (3,) vector [m], got {v!r}")
    return a


# =========================================================================================
# Waves
# =========================================================================================


def jonswap(omega: npt.ArrayLike, *, hs: float, tp: float, gamma: float = 3.3) -> FloatArray:
    """JONSWAP spectrum per rad/s [m² s/rad], scaled so that ``4 √m0 = hs`` exactly.

    Shape after DNV-RP-C205 §3.5.5 (Pierson–Moskowitz × γ^exp(−(ω−ωp)²/(2σ²ωp²)),
    σ = 0.07/0.09); the normalisation is numerical on a fine grid.
    """
    w = np.asarray(omega, dtype=float)
    if not (hs > 0 and tp > 0 and gamma >= 1):
        raise SimError(f"jonswap needs hs > 0 m, tp > 0 s, gamma >= 1; got {hs}, {tp}, {gamma}")
    wp = TWO_PI / tp

    def shape(x: FloatArray) -> FloatArray:
        out = np.zeros_like(x)
        pos = x > 0
        xp = x[pos]
        sigma = np.where(xp <= wp, 0.07, 0.09)
        pm = xp**-5 * np.exp(-1.25 * (xp / wp) ** -4)
        out[pos] = pm * gamma ** np.exp(-0.5 * ((xp - wp) / (sigma * wp)) ** 2)
        return out

    fine = np.linspace(1e-3, 20.0 * wp, 200_001)
    m0 = np.trapezoid(shape(fine), fine)
    return shape(w) * (hs**2 / 16.0) / m0


@dataclass(frozen=True, eq=False)
class WaveComponents:
    """A finite sum of regular wave components (one realisation of a sea state).

    Attributes
    ----------
    omega : (n,) [rad/s] component frequencies.
    amplitude : (n,) [m] elevation amplitudes.
    phase : (n,) [rad] phases (lead) at the global origin at t = 0.
    beta : (n,) [rad] propagation directions, vessel-relative, counter-clockwise from
        the bow, travelling towards (π = head seas).
    depth : [m] water depth for the dispersion relation (``inf``: deep water).
    """

    omega: FloatArray
    amplitude: FloatArray
    phase: FloatArray
    beta: FloatArray
    depth: float = np.inf

    def __post_init__(self) -> None:
        arrs = [
            np.atleast_1d(np.asarray(getattr(self, n), dtype=float))
            for n in ("omega", "amplitude", "phase", "beta")
        ]
        n = arrs[0].size
        if any(a.shape != (n,) for a in arrs):
            raise SimError("omega, amplitude, phase and beta must be 1-D of equal length")
        if np.any(arrs[0] <= 0) or np.any(arrs[1] < 0):
            raise SimError("wave component omega must be > 0 rad/s and amplitude >= 0 m")
        for name, a in zip(("omega", "amplitude", "phase", "beta"), arrs, strict=True):
            object.__setattr__(self, name, a)

    @property
    def complex_amplitude(self) -> ComplexArray:
        """(n,) ``a e^{iε}`` [m] at the global origin."""
        return self.amplitude * np.exp(1j * self.phase)

    @property
    def variance(self) -> float:
        """[m²] ``Σ a²/2``."""
        return float(np.sum(self.amplitude**2) / 2.0)

    def elevation(self, t: npt.ArrayLike, x: float = 0.0, y: float = 0.0) -> FloatArray:
        """Wave elevation [m] at (x, y) [m] at times ``t`` [s]."""
        k = wavenumber(self.omega, self.depth)
        c = self.complex_amplitude * np.exp(
            -1j * k * (x * np.cos(self.beta) + y * np.sin(self.beta))
        )
        return harmonic_sum(np.asarray(t, dtype=float), self.omega, c[:, None])[:, 0]

    @classmethod
    def regular(
        cls,
        omega: float,
        amplitude: float,
        *,
        phase: float = 0.0,
        beta: float = np.pi,
        depth: float = np.inf,
    ) -> WaveComponents:
        """A single regular wave."""
        return cls(
            np.array([omega]), np.array([amplitude]), np.array([phase]), np.array([beta]), depth
        )

    @classmethod
    def from_spectrum(
        cls,
        omega: npt.ArrayLike,
        density: npt.ArrayLike,
        *,
        seed: int,
        n_components: int = 400,
        omega_min: float | None = None,
        omega_max: float | None = None,
        mean_beta: float = np.pi,
        spreading_s: float | None = None,
        depth: float = np.inf,
    ) -> WaveComponents:
        """Random-phase realisation of a 1-D spectrum ``S(ω)`` [m² s/rad].

        Parameters
        ----------
        omega, density : tabulated spectrum (linearly interpolated, zero outside).
        seed : random seed (phases, frequency jitter, directions).
        n_components : number of components, in equal bins over
            ``[omega_min, omega_max]`` (default: where ``S`` exceeds 1e-4 of its peak).
        mean_beta : [rad] mean propagation direction (vessel-relative).
        spreading_s : ``s`` of a ``cos^{2s}((β − β̄)/2)`` spreading; each component gets
            one direction drawn from it (keeps the sum ergodic). ``None``: long-crested.
        depth : [m] water depth.
        """
        w_tab = np.asarray(omega, dtype=float)
        s_tab = np.asarray(density, dtype=float)
        if w_tab.ndim != 1 or w_tab.shape != s_tab.shape or w_tab.size < 2:
            raise SimError("spectrum omega and density must be 1-D arrays of equal length >= 2")
        if np.any(np.diff(w_tab) <= 0) or np.any(s_tab < 0):
            raise SimError("spectrum omega must increase and density must be >= 0")
        if n_components < 1:
            raise SimError(f"n_components must be >= 1, got {n_components}")
        significant = w_tab[s_tab > 1e-4 * s_tab.max()]
        lo = float(significant[0]) if omega_min is None else float(omega_min)
        hi = float(significant[-1]) if omega_max is None else float(omega_max)
        if not 0 < lo < hi:
            raise SimError(f"need 0 < omega_min < omega_max, got {lo}, {hi}")
        rng = np.random.default_rng(seed)
        edges = np.linspace(lo, hi, n_components + 1)
        dw = np.diff(edges)
        w = edges[:-1] + dw * rng.uniform(0.0, 1.0, n_components)
        s = np.interp(w, w_tab, s_tab, left=0.0, right=0.0)
        amp = np.sqrt(2.0 * s * dw)
        phase = rng.uniform(0.0, TWO_PI, n_components)
        if spreading_s is None:
            beta = np.full(n_components, float(mean_beta))
        else:
            if not spreading_s > 0:
                raise SimError(f"spreading_s must be > 0, got {spreading_s}")
            grid = np.linspace(-np.pi, np.pi, 4001)
            pdf = np.cos(grid / 2.0) ** (2.0 * spreading_s)
            cdf = np.concatenate([[0.0], np.cumsum(0.5 * (pdf[1:] + pdf[:-1]) * np.diff(grid))])
            cdf /= cdf[-1]
            beta = mean_beta + np.interp(rng.uniform(0.0, 1.0, n_components), cdf, grid)
        return cls(w, amp, phase, np.mod(beta, TWO_PI), depth)


def harmonic_sum(
    t: FloatArray,
    omega: FloatArray,
    coeff: ComplexArray,
    *,
    derivative: int = 0,
    chunk: int = 2048,
) -> FloatArray:
    """``Re Σ_i (iω_i)^d C_ij e^{iω_i t}`` for all ``t``: shape ``(nt, m)``.

    ``coeff`` is ``(n_components, m)``. Evaluated in time chunks; on a uniform grid each
    chunk reuses the exponentials of the first one times ``e^{iω t_chunk}``.
    """
    c = np.asarray(coeff, dtype=complex) * (1j * omega[:, None]) ** derivative
    t = np.asarray(t, dtype=float)
    out = np.empty((t.size, c.shape[1]))
    if t.size == 0:
        return out
    dt = np.diff(t)
    uniform = t.size > 2 and np.allclose(dt, dt[0], rtol=1e-12, atol=1e-12 * abs(t).max())
    base = None
    if uniform:
        base = np.exp(1j * np.outer(np.arange(min(chunk, t.size)) * dt[0], omega))
    for i0 in range(0, t.size, chunk):
        tt = t[i0 : i0 + chunk]
        if base is not None:
            e = base[: tt.size] * np.exp(1j * omega * tt[0])
        else:
            e = np.exp(1j * np.outer(tt, omega))
        out[i0 : i0 + chunk] = (e @ c).real
    return out


# =========================================================================================
# RAOs
# =========================================================================================


def rao_from_table(rao: DisplacementRAO) -> RAOFunction:
    """RAO function interpolating a :class:`~liftcast.core.rao.DisplacementRAO`.

    Real and imaginary parts are interpolated linearly in ω (held at the end values
    outside the table) and periodically in β. The RAO's phase must refer to a crest at
    the global origin (the simulator's frame).
    """
    om, be, val = rao.omega, rao.beta, rao.values

    def fn(omega: FloatArray, beta: FloatArray) -> ComplexArray:
        omega = np.asarray(omega, dtype=float)
        beta = np.mod(np.asarray(beta, dtype=float), TWO_PI)
        if np.any(omega < om[0]) or np.any(omega > om[-1]):
            LOG.warning("wave frequencies outside the RAO table; end values held")
        if be.size == 1:
            per_beta = val[:, 0, :]
            out = np.empty((omega.size, 6), dtype=complex)
            for j in range(6):
                out[:, j] = np.interp(omega, om, per_beta[:, j].real) + 1j * np.interp(
                    omega, om, per_beta[:, j].imag
                )
            return out
        bb = np.concatenate([be, [be[0] + TWO_PI]])
        vv = np.concatenate([val, val[:, :1, :]], axis=1)
        wi = np.clip(np.searchsorted(om, omega) - 1, 0, om.size - 2)
        fw = np.clip((omega - om[wi]) / (om[wi + 1] - om[wi]), 0.0, 1.0)
        bi = np.clip(np.searchsorted(bb, beta, side="right") - 1, 0, bb.size - 2)
        fb = (beta - bb[bi]) / (bb[bi + 1] - bb[bi])
        if om.size == 1:
            wi = np.zeros_like(wi)
            fw = np.zeros_like(fw)
            vv = np.concatenate([vv, vv], axis=0)
        v00 = vv[wi, bi]
        v01 = vv[wi, bi + 1]
        v10 = vv[wi + 1, bi]
        v11 = vv[wi + 1, bi + 1]
        fw, fb = fw[:, None], fb[:, None]
        return (1 - fw) * ((1 - fb) * v00 + fb * v01) + fw * ((1 - fb) * v10 + fb * v11)

    return fn


def _dyn_amp(omega: FloatArray, period: float | None, zeta: float) -> ComplexArray:
    """1-DoF dynamic amplification ``1 / (1 − r² + 2iζr)``, ``r = ω T/2π`` (1 if None)."""
    if period is None:
        return np.ones_like(omega, dtype=complex)
    r = omega * period / TWO_PI
    return 1.0 / (1.0 - r**2 + 2j * zeta * r)


def analytic_vessel_rao(
    *,
    heave: tuple[float, float] | None = (20.0, 0.1),
    roll: tuple[float, float] | None = (40.0, 0.05),
    pitch: tuple[float, float] | None = (30.0, 0.08),
    surge_scale: float = 0.5,
    sway_scale: float = 0.5,
    heave_scale: float = 1.0,
    roll_scale: float = 0.5,
    pitch_scale: float = 0.5,
    attenuation_depth: float = 10.0,
    centre: tuple[float, float] = (0.0, 0.0),
    depth: float = np.inf,
) -> RAOFunction:
    """A simple analytic displacement-RAO set (test support, not a hydrodynamic model).

    Each dof follows the long-wave kinematics at the vessel ``centre`` (elevation for
    heave, slope for roll and pitch, orbital displacement for surge and sway), scaled by
    ``*_scale``, attenuated by ``e^{−k d}`` (``d = attenuation_depth``: a crude size
    effect) and multiplied by a 1-DoF amplification with natural period [s] and damping
    ratio ``(T, ζ)`` (``None``: no resonance). Yaw is zero. Phases refer to the crest at
    the global origin, ``exp(+iωt)``.

    Kinematics with ``ζ = e^{i(ωt − k(x cos β + y sin β))}``: slope ``∂ζ/∂x = −ik cos β ζ``;
    pitch (about +y, bow down positive) ``= −∂ζ/∂x``, roll (about +x, port up) ``= ∂ζ/∂y``;
    orbital horizontal displacement ``−i (cos β, sin β) ζ``.
    """

    def fn(omega: FloatArray, beta: FloatArray) -> ComplexArray:
        omega = np.asarray(omega, dtype=float)
        beta = np.asarray(beta, dtype=float)
        k = wavenumber(omega, depth)
        zeta = np.exp(-1j * k * (centre[0] * np.cos(beta) + centre[1] * np.sin(beta)))
        zeta = zeta * np.exp(-k * attenuation_depth)
        out = np.zeros((omega.size, 6), dtype=complex)
        out[:, 0] = surge_scale * (-1j) * np.cos(beta) * zeta
        out[:, 1] = sway_scale * (-1j) * np.sin(beta) * zeta
        out[:, 2] = heave_scale * zeta * _dyn_amp(omega, *(heave or (None, 0.0)))
        out[:, 3] = (
            roll_scale * (-1j) * k * np.sin(beta) * zeta * _dyn_amp(omega, *(roll or (None, 0.0)))
        )
        out[:, 4] = (
            pitch_scale * (1j) * k * np.cos(beta) * zeta * _dyn_amp(omega, *(pitch or (None, 0.0)))
        )
        return out

    return fn


def heave_only_rao(transfer: Callable[[FloatArray], ComplexArray] | None = None) -> RAOFunction:
    """RAO with heave only (``transfer(ω)``, default 1) and all other dofs zero."""

    def fn(omega: FloatArray, beta: FloatArray) -> ComplexArray:
        omega = np.asarray(omega, dtype=float)
        out = np.zeros((omega.size, 6), dtype=complex)
        out[:, 2] = 1.0 if transfer is None else transfer(omega)
        return out

    return fn


def with_extra_damping(
    rao: RAOFunction, *, dof: int, natural_period: float, zeta_base: float, zeta_extra: float
) -> RAOFunction:
    """Hidden effect: extra linear viscous damping on one vessel dof.

    Treating the dof as a 1-DoF oscillator with natural period ``natural_period`` [s]
    and damping ratio ``zeta_base``, extra damping ``zeta_extra`` changes its RAO by
    ``D(ζ_base) / D(ζ_base + ζ_extra)`` with ``D(ζ) = 1 − r² + 2iζr``.
    """
    if dof not in range(6):
        raise SimError(f"dof must be 0..5, got {dof}")

    def fn(omega: FloatArray, beta: FloatArray) -> ComplexArray:
        out = np.array(rao(omega, beta), dtype=complex)
        r = np.asarray(omega) * natural_period / TWO_PI
        d0 = 1.0 - r**2 + 2j * zeta_base * r
        d1 = 1.0 - r**2 + 2j * (zeta_base + zeta_extra) * r
        out[:, dof] *= d0 / d1
        return out

    return fn


def with_reduced_restoring(
    rao: RAOFunction, *, dof: int, natural_period: float, zeta: float, fraction: float
) -> RAOFunction:
    """Hidden effect: a fraction of one vessel dof's restoring is lost (free surfaces of
    ballast water in roll or pitch, a higher CoG).

    As a 1-DoF oscillator of natural period ``natural_period`` [s] and damping ratio
    ``zeta`` the RAO is ``F / (C − ω²M + iωB)``; losing ``fraction`` of ``C`` with ``F``,
    ``M`` and ``B`` unchanged multiplies it by ``D₀ / D₁``, ``D₀ = 1 − r² + 2iζr``,
    ``D₁ = 1 − fraction − r² + 2iζr``: the resonance moves to ``T / √(1 − fraction)``.
    """
    if dof not in range(6):
        raise SimError(f"dof must be 0..5, got {dof}")
    if not 0.0 <= fraction < 1.0:
        raise SimError(f"fraction must be in [0, 1), got {fraction}")

    def fn(omega: FloatArray, beta: FloatArray) -> ComplexArray:
        out = np.array(rao(omega, beta), dtype=complex)
        r = np.asarray(omega) * natural_period / TWO_PI
        d0 = 1.0 - r**2 + 2j * zeta * r
        d1 = 1.0 - fraction - r**2 + 2j * zeta * r
        out[:, dof] *= d0 / d1
        return out

    return fn


# =========================================================================================
# System description
# =========================================================================================


@dataclass(frozen=True)
class TipFlexibility:
    """Boom-tip flexibility: a lumped tip mass on orthogonal spring-dampers to the vessel.

    Attributes
    ----------
    mass : [kg] lumped boom-tip mass.
    stiffness : (3,) [N/m] along global x, y, z.
    damping : (3,) [N s/m].
    """

    mass: float
    stiffness: tuple[float, float, float]
    damping: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Tugger:
    """Tugger line: linear spring-damper along ``direction`` from a load point to the vessel.

    Attributes
    ----------
    name : element name (its force can be recorded as a ``'tension'`` channel).
    load_point : (3,) [m] attachment on the load, global coordinates at rest.
    direction : (3,) unit vector along which the line acts (normally horizontal).
    stiffness : [N/m]; damping : [N s/m].
    vessel_point : (3,) [m] anchor on the vessel; default: the load point itself.
    """

    name: str
    load_point: tuple[float, float, float]
    direction: tuple[float, float, float]
    stiffness: float
    damping: float = 0.0
    vessel_point: tuple[float, float, float] | None = None


@dataclass(frozen=True)
class DeckSupport:
    """Barge deck under the load (lift-off/set-down): vertical compression-only spring.

    Attributes
    ----------
    load_point : (3,) [m] contact point on the load (global, at rest).
    stiffness : [N/m] vertical contact stiffness; damping : [N s/m].
    weight_fraction : [-] fraction of the load weight on the deck in static equilibrium
        (the hoist is paid in/out to achieve it), 0 <= f < 1.
    barge_origin : (3,) [m] the barge RAO's reference point.
    """

    load_point: tuple[float, float, float]
    stiffness: float
    weight_fraction: float
    damping: float = 0.0
    barge_origin: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class LiftSystem:
    """Geometry, masses and connectors of the suspended system (global coordinates at rest).

    Attributes
    ----------
    tip_point : (3,) [m] main-fall axle (hoist top) on the vessel.
    block_point : (3,) [m] main block, nominal.
    load_cog : (3,) [m] load centre of gravity, nominal.
    lift_points : (n, 3) [m] grommet lower ends on the load, nominal.
    block_mass, load_mass : [kg].
    ea_hoist : [N] axial rigidity of the reeved hoist (all parts of line).
    ea_grommets : (n,) or scalar [N].
    hoist_damping, grommet_damping : [N s/m] connector dampers (scalar or per grommet).
    hoist_length, grommet_lengths : [m] unstretched lengths; default the nominal
        distances (the static stretch then lowers block and load).
    load_inertia : (3, 3) [kg m²] about the CoG (global axes) for a 6-dof load; ``None``
        for a 3-dof (translating) load.
    tension_only : cables go slack instead of carrying compression.
    vessel_origin : (3,) [m] the vessel RAO's reference point.
    tip_flexibility : optional :class:`TipFlexibility`.
    tuggers : tugger lines (also addable as a hidden effect).
    support : optional :class:`DeckSupport` (lift-off stage).
    g : [m/s²].
    """

    tip_point: tuple[float, float, float]
    block_point: tuple[float, float, float]
    load_cog: tuple[float, float, float]
    lift_points: Sequence[tuple[float, float, float]]
    block_mass: float
    load_mass: float
    ea_hoist: float
    ea_grommets: float | Sequence[float]
    hoist_damping: float = 0.0
    grommet_damping: float | Sequence[float] = 0.0
    hoist_length: float | None = None
    grommet_lengths: Sequence[float] | None = None
    load_inertia: Sequence[Sequence[float]] | None = None
    tension_only: bool = True
    vessel_origin: tuple[float, float, float] = (0.0, 0.0, 0.0)
    tip_flexibility: TipFlexibility | None = None
    tuggers: Sequence[Tugger] = ()
    support: DeckSupport | None = None
    g: float = G

    @property
    def n_grommets(self) -> int:
        return len(self.lift_points)


@dataclass(frozen=True)
class LoadCell:
    """Load-cell transfer: ``measured = static + gain × lag(T − static)``.

    ``lag`` is a first-order low-pass ``1/(1 + iωτ)`` (τ = ``time_constant`` [s]); a
    ``delay`` [s] shifts the dynamic part later in time as well.
    """

    gain: float = 1.0
    time_constant: float = 0.0
    delay: float = 0.0


@dataclass(frozen=True)
class HiddenEffects:
    """Effects a calibration should discover; all default to 'absent'.

    Attributes
    ----------
    hoist_damping, grommet_damping : [N s/m] extra absolute connector damping.
    hoist_damping_ratio, grommet_damping_ratio : extra damping as a fraction of the
        connector's critical damping ``2 √(k m)``, ``m`` = static tension / g (the mass
        it carries).
    hoist_ea_scale, grommet_ea_scale : multipliers on EA (changed rope modulus E).
    vessel_rao_modifier : function ``rao → rao`` applied to the vessel RAO (e.g. a
        partial of :func:`with_extra_damping`).
    clock_offsets : ``{sensor or channel name: τ [s]}``; the recorded timestamps are
        the true sampling instants plus τ (the channel lags by τ: phase −ωτ).
    load_cell : :class:`LoadCell` applied to ``'hook_load'`` channels.
    tuggers : extra tugger lines restraining the load.
    highpass : ``{sensor name: corner period [s]}``; the sensor's displacement and
        velocity outputs pass a causal 2nd-order Butterworth high-pass (an MRU's heave
        filter), run on the simulation's time grid from the start of the warm-up.
    """

    hoist_damping: float = 0.0
    grommet_damping: float = 0.0
    hoist_damping_ratio: float = 0.0
    grommet_damping_ratio: float = 0.0
    hoist_ea_scale: float = 1.0
    grommet_ea_scale: float = 1.0
    vessel_rao_modifier: Callable[[RAOFunction], RAOFunction] | None = None
    clock_offsets: Mapping[str, float] = field(default_factory=dict)
    load_cell: LoadCell | None = None
    tuggers: Sequence[Tugger] = ()
    highpass: Mapping[str, float] = field(default_factory=dict)


SensorKind = Literal[
    "displacement",
    "velocity",
    "acceleration",
    "specific_force",
    "rotation",
    "angular_rate",
    "tension",
    "hook_load",
    "wave_elevation",
]

_UNITS = {
    "displacement": "m",
    "velocity": "m/s",
    "acceleration": "m/s^2",
    "specific_force": "m/s^2",
    "rotation": "rad",
    "angular_rate": "rad/s",
    "tension": "kN",
    "hook_load": "kN",
    "wave_elevation": "m",
}


@dataclass(frozen=True)
class Sensor:
    """A measuring device producing one channel per axis.

    Attributes
    ----------
    name : sensor name; channels are ``f"{name}_{axis}"`` for vector kinds and ``name``
        for scalar kinds (tension, hook_load, wave_elevation).
    kind : what is measured (see ``SensorKind``). Motion kinds ``displacement``,
        ``velocity``, ``acceleration`` are along global axes (displacement from the
        static-equilibrium position); ``specific_force`` (accelerometer incl. gravity)
        and ``angular_rate`` are in the sensor's rotating axes; ``rotation`` gives
        roll/pitch/yaw [rad] (``Rz Ry Rx`` convention of ``liftcast.core.signals``) of
        the sensor axes relative to ``mounting``.
    body : ``'vessel'``, ``'tip'``, ``'block'``, ``'load'``, ``'barge'``; or for
        tensions the element (``'hoist'``, ``'grommet0'``…, a tugger name, ``'support'``);
        ``'waves'`` for wave elevation.
    point : (3,) [m] sensor position at rest (global); for waves (x, y, ·).
    axes : which of ``'xyz'`` to output (vector kinds).
    rate_hz : [Hz] nominal sample rate.
    noise_std : white-noise standard deviation, channel units (per axis or scalar).
    bias : constant offset, channel units (per axis or scalar).
    jitter_std : [s] standard deviation of the sampling-instant jitter.
    mounting : (3, 3) local→global rotation of the sensor axes at rest (default I).
    dropouts : ``((t0, t1), …)`` [s] intervals with NaN samples.
    """

    name: str
    kind: SensorKind
    body: str
    point: tuple[float, float, float] = (0.0, 0.0, 0.0)
    axes: str = "xyz"
    rate_hz: float = 25.0
    noise_std: float | Sequence[float] = 0.0
    bias: float | Sequence[float] = 0.0
    jitter_std: float = 0.0
    mounting: Sequence[Sequence[float]] | None = None
    dropouts: Sequence[tuple[float, float]] = ()


@dataclass(frozen=True)
class Channel:
    """One recorded channel.

    Attributes
    ----------
    name, kind, units, body : identification; ``point`` (3,) [m] at rest; ``axis``
        ``'x'|'y'|'z'`` (or ``''`` for scalars); ``sensor`` the device name.
    time_s : (n,) recorded timestamps [s] (clock offset included).
    values : (n,) recorded samples (noise, bias, dropouts included).
    rate_hz : nominal rate.
    """

    name: str
    kind: str
    units: str
    body: str
    point: FloatArray
    axis: str
    sensor: str
    time_s: FloatArray
    values: FloatArray
    rate_hz: float

    def to_dict(self) -> dict[str, Any]:
        return {
            "time_s": self.time_s,
            "values": self.values,
            "kind": self.kind,
            "units": self.units,
            "body": self.body,
            "point": self.point,
            "axis": self.axis,
            "sensor": self.sensor,
            "rate_hz": self.rate_hz,
        }


@dataclass
class SimRecord:
    """Simulated lift record: recorded channels and the truth behind them."""

    channels: dict[str, Channel]
    truth: dict[str, Any]

    def to_dict(self) -> dict[str, Any]:
        return {
            "channels": {k: c.to_dict() for k, c in self.channels.items()},
            "truth": self.truth,
        }


# =========================================================================================
# Internal multi-body model
# =========================================================================================


@dataclass
class _Body:
    name: str
    rigid: bool
    mass: float
    inertia: FloatArray  # (3, 3), zeros for point masses
    offset: int  # first dof index
    rest: FloatArray  # (3,) reference position at rest (nominal)


@dataclass
class _Point:
    owner: Literal["dyn", "presc"]
    index: int  # body index (dyn) or prescribed-point index (presc)
    r: FloatArray  # offset from the body reference at rest (dyn)
    rest: FloatArray  # global position at rest


@dataclass
class _Cable:
    name: str
    ia: int
    ib: int
    ea: float
    l0: float
    c: float
    tension_only: bool


@dataclass
class _Spring:
    name: str
    ia: int
    ib: int
    n: FloatArray
    k: float
    c: float
    compression_only: bool


@dataclass
class _Prescribed:
    source: Literal["vessel", "barge"]
    rest: FloatArray
    arm: FloatArray  # rest − origin of the source body


def _rodrigues(theta: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Batch ``(R, s2, s3)`` of rotation vectors ``(B, 3)``: ``R = I + s1[θ]× + s2[θ]×²``.

    ``s2 = (1 − cos φ)/φ²``, ``s3 = (φ − sin φ)/φ³`` (series for small φ) are also the
    coefficients of the tangent map ``T = I + s2[θ]× + s3[θ]×²`` (ω = T θ̇).
    """
    phi2 = np.einsum("bi,bi->b", theta, theta)
    phi = np.sqrt(phi2)
    small = phi < 1e-4
    safe = np.where(small, 1.0, phi)
    s1 = np.where(small, 1.0 - phi2 / 6.0, np.sin(safe) / safe)
    s2 = np.where(small, 0.5 - phi2 / 24.0, (1.0 - np.cos(safe)) / safe**2)
    s3 = np.where(small, 1.0 / 6.0 - phi2 / 120.0, (safe - np.sin(safe)) / safe**3)
    k = _skew(theta)
    eye = np.broadcast_to(np.eye(3), k.shape)
    r = eye + s1[:, None, None] * k + s2[:, None, None] * (k @ k)
    return r, s2, s3


def _skew(v: FloatArray) -> FloatArray:
    z = np.zeros(v.shape[:-1])
    return np.stack(
        [
            np.stack([z, -v[..., 2], v[..., 1]], -1),
            np.stack([v[..., 2], z, -v[..., 0]], -1),
            np.stack([-v[..., 1], v[..., 0], z], -1),
        ],
        -2,
    )


def _tangent_apply(
    theta: FloatArray, w: FloatArray, s2: FloatArray, s3: FloatArray, transpose: bool
) -> FloatArray:
    """``T w`` (or ``Tᵀ w``) for batches: ``T = I + s2[θ]× + s3[θ]×²``."""
    c1 = np.cross(theta, w)
    c2 = np.cross(theta, c1)
    sign = -1.0 if transpose else 1.0
    return w + sign * s2[:, None] * c1 + s3[:, None] * c2


class _Model:
    """Dofs, points and elements of the suspended system, with batch force evaluation."""

    def __init__(self, system: LiftSystem, effects: HiddenEffects) -> None:
        self.system = system
        self.effects = effects
        g = float(system.g)
        self.g = g
        lift = np.asarray(system.lift_points, dtype=float).reshape(-1, 3)
        n_g = lift.shape[0]
        if n_g < 1:
            raise SimError("lift_points must hold at least one point")
        tip = _vec3(system.tip_point, "tip_point")
        block = _vec3(system.block_point, "block_point")
        cog = _vec3(system.load_cog, "load_cog")
        vorigin = _vec3(system.vessel_origin, "vessel_origin")
        for name in ("block_mass", "load_mass", "ea_hoist"):
            if not getattr(system, name) > 0:
                raise SimError(f"{name} must be > 0, got {getattr(system, name)!r}")

        self.bodies: list[_Body] = []
        self.points: list[_Point] = []
        self.presc: list[_Prescribed] = []
        self.cables: list[_Cable] = []
        self.springs: list[_Spring] = []
        ndof = 0

        def add_body(name: str, rigid: bool, mass: float, inertia, rest) -> int:
            nonlocal ndof
            self.bodies.append(
                _Body(name, rigid, mass, np.asarray(inertia, float), ndof, np.asarray(rest))
            )
            ndof += 6 if rigid else 3
            return len(self.bodies) - 1

        def dyn_point(body: int, pos: FloatArray) -> int:
            b = self.bodies[body]
            self.points.append(_Point("dyn", body, pos - b.rest, pos.copy()))
            return len(self.points) - 1

        def presc_point(
            source: Literal["vessel", "barge"], pos: FloatArray, origin: FloatArray
        ) -> int:
            self.presc.append(_Prescribed(source, pos.copy(), pos - origin))
            self.points.append(_Point("presc", len(self.presc) - 1, np.zeros(3), pos.copy()))
            return len(self.points) - 1

        self.i_block = add_body("block", False, float(system.block_mass), np.zeros((3, 3)), block)
        rigid_load = system.load_inertia is not None
        inertia = np.zeros((3, 3)) if not rigid_load else np.asarray(system.load_inertia, float)
        if rigid_load and (
            inertia.shape != (3, 3) or np.any(np.linalg.eigvalsh(0.5 * (inertia + inertia.T)) <= 0)
        ):
            raise SimError("load_inertia must be a symmetric positive-definite (3, 3) [kg m²]")
        self.i_load = add_body("load", rigid_load, float(system.load_mass), inertia, cog)
        flex = system.tip_flexibility
        if flex is not None:
            self.i_tip = add_body("tip", False, float(flex.mass), np.zeros((3, 3)), tip)
            p_tip = dyn_point(self.i_tip, tip)
            anchor = presc_point("vessel", tip, vorigin)
            for j, axis in enumerate(np.eye(3)):
                self.springs.append(
                    _Spring(
                        f"tip_{'xyz'[j]}",
                        p_tip,
                        anchor,
                        axis,
                        float(flex.stiffness[j]),
                        float(flex.damping[j]),
                        False,
                    )
                )
        else:
            self.i_tip = None
            p_tip = presc_point("vessel", tip, vorigin)
        self.p_tip = p_tip
        self.ndof = ndof

        # Connectors
        ea_g = np.broadcast_to(np.asarray(system.ea_grommets, float), (n_g,))
        c_g = np.broadcast_to(np.asarray(system.grommet_damping, float), (n_g,))
        if np.any(ea_g <= 0):
            raise SimError("ea_grommets must be > 0 N")
        p_block = dyn_point(self.i_block, block)
        l_h = (
            float(np.linalg.norm(block - tip))
            if system.hoist_length is None
            else float(system.hoist_length)
        )
        self.cables.append(
            _Cable(
                "hoist",
                p_tip,
                p_block,
                float(system.ea_hoist) * effects.hoist_ea_scale,
                l_h,
                float(system.hoist_damping) + effects.hoist_damping,
                system.tension_only,
            )
        )
        l_g = (
            np.linalg.norm(lift - block, axis=1)
            if system.grommet_lengths is None
            else np.asarray(system.grommet_lengths, float)
        )
        if l_g.shape != (n_g,) or np.any(l_g <= 0) or l_h <= 0:
            raise SimError("hoist_length and grommet_lengths must be > 0 m (one per grommet)")
        self.p_lift = []
        for j in range(n_g):
            pl = dyn_point(self.i_load, lift[j])
            self.p_lift.append(pl)
            self.cables.append(
                _Cable(
                    f"grommet{j}",
                    p_block,
                    pl,
                    float(ea_g[j]) * effects.grommet_ea_scale,
                    float(l_g[j]),
                    float(c_g[j]) + effects.grommet_damping,
                    system.tension_only,
                )
            )
        for tg in (*system.tuggers, *effects.tuggers):
            lp = _vec3(tg.load_point, f"tugger {tg.name} load_point")
            vp = lp if tg.vessel_point is None else _vec3(tg.vessel_point, "vessel_point")
            n = _vec3(tg.direction, f"tugger {tg.name} direction")
            n = n / np.linalg.norm(n)
            ia = dyn_point(self.i_load, lp)
            ib = presc_point("vessel", vp, vorigin)
            self.springs.append(
                _Spring(tg.name, ia, ib, n, float(tg.stiffness), float(tg.damping), False)
            )
        self.support_index = None
        if system.support is not None:
            sp = system.support
            if not 0 <= sp.weight_fraction < 1:
                raise SimError(
                    f"support weight_fraction must be in [0, 1), got {sp.weight_fraction}"
                )
            lp = _vec3(sp.load_point, "support load_point")
            ia = dyn_point(self.i_load, lp)
            ib = presc_point("barge", lp, _vec3(sp.barge_origin, "barge_origin"))
            self.springs.append(
                _Spring("support", ia, ib, E_Z.copy(), float(sp.stiffness), float(sp.damping), True)
            )
            self.support_index = len(self.springs) - 1

        # Mass matrix (block diagonal) and index arrays for the batch evaluation.
        m = np.zeros((ndof, ndof))
        for b in self.bodies:
            o = b.offset
            m[o : o + 3, o : o + 3] = b.mass * np.eye(3)
            if b.rigid:
                m[o + 3 : o + 6, o + 3 : o + 6] = b.inertia
        self.mass = m
        self.mass_inv = np.linalg.inv(m)
        self.q_rest = np.zeros(ndof)
        for b in self.bodies:
            self.q_rest[b.offset : b.offset + 3] = b.rest
        self._index()

    def _index(self) -> None:
        self.dyn_pts = [i for i, p in enumerate(self.points) if p.owner == "dyn"]
        self.presc_pts = [i for i, p in enumerate(self.points) if p.owner == "presc"]
        self.cab_a = np.array([c.ia for c in self.cables])
        self.cab_b = np.array([c.ib for c in self.cables])
        self.cab_tonly = np.array([c.tension_only for c in self.cables])
        self.spr_a = np.array([s.ia for s in self.springs], dtype=int)
        self.spr_b = np.array([s.ib for s in self.springs], dtype=int)
        self.spr_n = np.array([s.n for s in self.springs]).reshape(-1, 3)
        self.spr_k = np.array([s.k for s in self.springs])
        self.spr_c = np.array([s.c for s in self.springs])
        self.spr_conly = np.array([s.compression_only for s in self.springs], dtype=bool)
        self.refresh_cables()

    def refresh_cables(self) -> None:
        self.cab_l0 = np.array([c.l0 for c in self.cables])
        self.cab_k = np.array([c.ea / c.l0 for c in self.cables])
        self.cab_c = np.array([c.c for c in self.cables])

    # -- kinematics ----------------------------------------------------------------------
    def point_states(
        self, q: FloatArray, v: FloatArray, pp: FloatArray, vp: FloatArray
    ) -> tuple[FloatArray, FloatArray, dict[int, tuple]]:
        """Positions and velocities ``(B, n_points, 3)`` of all points; rigid-body data."""
        bsz = q.shape[0]
        pos = np.empty((bsz, len(self.points), 3))
        vel = np.empty_like(pos)
        rig: dict[int, tuple] = {}
        for bi, b in enumerate(self.bodies):
            if b.rigid:
                th = q[:, b.offset + 3 : b.offset + 6]
                thd = v[:, b.offset + 3 : b.offset + 6]
                r, s2, s3 = _rodrigues(th)
                omega = _tangent_apply(th, thd, s2, s3, transpose=False)
                rig[bi] = (r, s2, s3, omega, th)
        for i, p in enumerate(self.points):
            if p.owner == "presc":
                pos[:, i] = pp[:, p.index]
                vel[:, i] = vp[:, p.index]
                continue
            b = self.bodies[p.index]
            x = q[:, b.offset : b.offset + 3]
            xd = v[:, b.offset : b.offset + 3]
            if b.rigid:
                r, _, _, omega, _ = rig[p.index]
                arm = r @ p.r
                pos[:, i] = x + arm
                vel[:, i] = xd + np.cross(omega, arm)
            else:
                pos[:, i] = x + p.r
                vel[:, i] = xd
        return pos, vel, rig

    # -- forces --------------------------------------------------------------------------
    def forces(
        self, q: FloatArray, v: FloatArray, pp: FloatArray, vp: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Generalised forces ``(B, ndof)``, cable tensions ``(B, nc)``, spring forces.

        Spring force is the scalar ``k δ + c δ̇`` with ``δ = n·(P_a − P_b)`` (positive
        in tension for tuggers; negative = pushing for the deck support).
        """
        pos, vel, rig = self.point_states(q, v, pp, vp)
        bsz = q.shape[0]
        fpts = np.zeros_like(pos)
        # Cables: T along the chord a→b; pulls a towards b and b towards a.
        d = pos[:, self.cab_b] - pos[:, self.cab_a]
        length = np.linalg.norm(d, axis=-1)
        e = d / length[..., None]
        ldot = np.einsum("bci,bci->bc", e, vel[:, self.cab_b] - vel[:, self.cab_a])
        tension = self.cab_k * (length - self.cab_l0) + self.cab_c * ldot
        slack = self.cab_tonly & ((length <= self.cab_l0) | (tension < 0))
        tension = np.where(slack, 0.0, tension)
        fc = tension[..., None] * e
        np.add.at(fpts, (slice(None), self.cab_a), fc)
        np.add.at(fpts, (slice(None), self.cab_b), -fc)
        # Directional springs.
        sforce = np.zeros((bsz, len(self.springs)))
        if self.springs:
            rel = pos[:, self.spr_a] - pos[:, self.spr_b]
            reld = vel[:, self.spr_a] - vel[:, self.spr_b]
            delta = np.einsum("bsi,si->bs", rel, self.spr_n)
            deltad = np.einsum("bsi,si->bs", reld, self.spr_n)
            sforce = self.spr_k * delta + self.spr_c * deltad
            sforce = np.where(self.spr_conly & (sforce > 0), 0.0, sforce)
            fs = -sforce[..., None] * self.spr_n
            np.add.at(fpts, (slice(None), self.spr_a), fs)
            np.add.at(fpts, (slice(None), self.spr_b), -fs)
        gen = np.zeros((bsz, self.ndof))
        for bi, b in enumerate(self.bodies):
            o = b.offset
            gen[:, o + 2] -= b.mass * self.g
            moment = np.zeros((bsz, 3))
            for i, p in enumerate(self.points):
                if p.owner != "dyn" or p.index != bi:
                    continue
                gen[:, o : o + 3] += fpts[:, i]
                if b.rigid:
                    r = rig[bi][0]
                    moment += np.cross(r @ p.r, fpts[:, i])
            if b.rigid:
                _, s2, s3, _, th = rig[bi]
                gen[:, o + 3 : o + 6] += _tangent_apply(th, moment, s2, s3, transpose=True)
        return gen, tension, sforce

    def jacobians(
        self, q: FloatArray, v: FloatArray, pp: FloatArray, vp: FloatArray, eps: float = 1e-6
    ) -> tuple[FloatArray, FloatArray]:
        """``K = −∂F/∂q`` and ``C = −∂F/∂v`` by central differences (one batch call)."""
        n = self.ndof
        eye = np.eye(n) * eps
        qb = np.concatenate([q + eye, q - eye, np.repeat(q[None], 2 * n, 0)])
        vb = np.concatenate([np.repeat(v[None], 2 * n, 0), v + eye, v - eye])
        ppb = np.repeat(pp[None], 4 * n, 0)
        vpb = np.repeat(vp[None], 4 * n, 0)
        f, _, _ = self.forces(qb, vb, ppb, vpb)
        k = -(f[:n] - f[n : 2 * n]).T / (2 * eps)
        c = -(f[2 * n : 3 * n] - f[3 * n :]).T / (2 * eps)
        return k, c


# =========================================================================================
# Fast scalar force evaluation for the time stepping
# =========================================================================================


class _ScalarForces:
    """Pure-Python version of :meth:`_Model.forces` for one state (no numpy overhead).

    Compiled from the model's element lists; tested against the batch version.
    """

    def __init__(self, model: _Model) -> None:
        self.ndof = model.ndof
        self.g = model.g
        self.bodies = [(b.offset, b.rigid, b.mass) for b in model.bodies]
        self.rigid_bodies = [i for i, b in enumerate(model.bodies) if b.rigid]
        # point: (kind 0=dyn 1=presc, body or presc index, rx, ry, rz, body offset, rigid)
        self.points = []
        for p in model.points:
            if p.owner == "dyn":
                b = model.bodies[p.index]
                self.points.append((0, p.index, *p.r.tolist(), b.offset, b.rigid))
            else:
                self.points.append((1, p.index, 0.0, 0.0, 0.0, 0, False))
        self.model = model

    def __call__(
        self, q: list[float], v: list[float], pp: list, vp: list
    ) -> tuple[list[float], int]:
        """Generalised forces and a bit mask of the inactive (slack) one-sided elements."""
        model = self.model
        mask = 0
        sqrt = math.sqrt
        rot: dict[int, tuple] = {}
        for bi in self.rigid_bodies:
            o = self.bodies[bi][0] + 3
            a, b, c = q[o], q[o + 1], q[o + 2]
            ad, bd, cd = v[o], v[o + 1], v[o + 2]
            p2 = a * a + b * b + c * c
            if p2 < 1e-8:
                s1 = 1.0 - p2 / 6.0
                s2 = 0.5 - p2 / 24.0
                s3 = 1.0 / 6.0 - p2 / 120.0
            else:
                ph = sqrt(p2)
                s1 = math.sin(ph) / ph
                s2 = (1.0 - math.cos(ph)) / p2
                s3 = (ph - math.sin(ph)) / (p2 * ph)
            # R = I + s1 K + s2 K², K = [θ]×
            r00 = 1.0 - s2 * (b * b + c * c)
            r11 = 1.0 - s2 * (a * a + c * c)
            r22 = 1.0 - s2 * (a * a + b * b)
            r01 = -s1 * c + s2 * a * b
            r10 = s1 * c + s2 * a * b
            r02 = s1 * b + s2 * a * c
            r20 = -s1 * b + s2 * a * c
            r12 = -s1 * a + s2 * b * c
            r21 = s1 * a + s2 * b * c
            # ω = T θ̇ = θ̇ + s2 θ×θ̇ + s3 θ×(θ×θ̇)
            c1x, c1y, c1z = b * cd - c * bd, c * ad - a * cd, a * bd - b * ad
            c2x, c2y, c2z = b * c1z - c * c1y, c * c1x - a * c1z, a * c1y - b * c1x
            wx = ad + s2 * c1x + s3 * c2x
            wy = bd + s2 * c1y + s3 * c2y
            wz = cd + s2 * c1z + s3 * c2z
            rot[bi] = (
                r00,
                r01,
                r02,
                r10,
                r11,
                r12,
                r20,
                r21,
                r22,
                wx,
                wy,
                wz,
                s2,
                s3,
                [0.0, 0.0, 0.0],
            )
        npts = len(self.points)
        px = [0.0] * npts
        py = [0.0] * npts
        pz = [0.0] * npts
        vx = [0.0] * npts
        vy = [0.0] * npts
        vz = [0.0] * npts
        arms: list[tuple[float, float, float] | None] = [None] * npts
        for i, (kind, idx, rx, ry, rz, o, rigid) in enumerate(self.points):
            if kind == 1:
                pi_ = pp[idx]
                vi_ = vp[idx]
                px[i], py[i], pz[i] = pi_[0], pi_[1], pi_[2]
                vx[i], vy[i], vz[i] = vi_[0], vi_[1], vi_[2]
            elif rigid:
                r00, r01, r02, r10, r11, r12, r20, r21, r22, wx, wy, wz = rot[idx][:12]
                ax = r00 * rx + r01 * ry + r02 * rz
                ay = r10 * rx + r11 * ry + r12 * rz
                az = r20 * rx + r21 * ry + r22 * rz
                arms[i] = (ax, ay, az)
                px[i], py[i], pz[i] = q[o] + ax, q[o + 1] + ay, q[o + 2] + az
                vx[i] = v[o] + wy * az - wz * ay
                vy[i] = v[o + 1] + wz * ax - wx * az
                vz[i] = v[o + 2] + wx * ay - wy * ax
            else:
                px[i], py[i], pz[i] = q[o] + rx, q[o + 1] + ry, q[o + 2] + rz
                vx[i], vy[i], vz[i] = v[o], v[o + 1], v[o + 2]
        fx = [0.0] * npts
        fy = [0.0] * npts
        fz = [0.0] * npts
        for ci, (cab, k) in enumerate(zip(model.cables, model.cab_k.tolist(), strict=True)):
            ia, ib = cab.ia, cab.ib
            dx, dy, dz = px[ib] - px[ia], py[ib] - py[ia], pz[ib] - pz[ia]
            length = sqrt(dx * dx + dy * dy + dz * dz)
            ex, ey, ez = dx / length, dy / length, dz / length
            ld = ex * (vx[ib] - vx[ia]) + ey * (vy[ib] - vy[ia]) + ez * (vz[ib] - vz[ia])
            t = k * (length - cab.l0) + cab.c * ld
            if cab.tension_only and (length <= cab.l0 or t < 0.0):
                mask |= 1 << ci
                continue
            fx[ia] += t * ex
            fy[ia] += t * ey
            fz[ia] += t * ez
            fx[ib] -= t * ex
            fy[ib] -= t * ey
            fz[ib] -= t * ez
        nc = len(model.cables)
        for si_, spr in enumerate(model.springs):
            ia, ib = spr.ia, spr.ib
            nx, ny, nz = spr.n[0], spr.n[1], spr.n[2]
            dl = nx * (px[ia] - px[ib]) + ny * (py[ia] - py[ib]) + nz * (pz[ia] - pz[ib])
            dd = nx * (vx[ia] - vx[ib]) + ny * (vy[ia] - vy[ib]) + nz * (vz[ia] - vz[ib])
            s = spr.k * dl + spr.c * dd
            if spr.compression_only and s > 0.0:
                mask |= 1 << (nc + si_)
                continue
            fx[ia] -= s * nx
            fy[ia] -= s * ny
            fz[ia] -= s * nz
            fx[ib] += s * nx
            fy[ib] += s * ny
            fz[ib] += s * nz
        gen = [0.0] * self.ndof
        for o, _rigid, mass in self.bodies:
            gen[o + 2] -= mass * self.g
        for i, (kind, idx, _rx, _ry, _rz, o, rigid) in enumerate(self.points):
            if kind == 1:
                continue
            gen[o] += fx[i]
            gen[o + 1] += fy[i]
            gen[o + 2] += fz[i]
            if rigid:
                ax, ay, az = arms[i]  # type: ignore[misc]
                m = rot[idx][14]
                m[0] += ay * fz[i] - az * fy[i]
                m[1] += az * fx[i] - ax * fz[i]
                m[2] += ax * fy[i] - ay * fx[i]
        for bi in self.rigid_bodies:
            o = self.bodies[bi][0] + 3
            s2, s3, m = rot[bi][12], rot[bi][13], rot[bi][14]
            a, b, c = q[o], q[o + 1], q[o + 2]
            # Tᵀ M = M − s2 θ×M + s3 θ×(θ×M)
            c1x, c1y, c1z = b * m[2] - c * m[1], c * m[0] - a * m[2], a * m[1] - b * m[0]
            c2x, c2y, c2z = b * c1z - c * c1y, c * c1x - a * c1z, a * c1y - b * c1x
            gen[o] += m[0] - s2 * c1x + s3 * c2x
            gen[o + 1] += m[1] - s2 * c1y + s3 * c2y
            gen[o + 2] += m[2] - s2 * c1z + s3 * c2z
        return gen, mask


# =========================================================================================
# Statics, prescribed motion, time integration
# =========================================================================================


def _potential(model: _Model, q: FloatArray, pp_rest: FloatArray) -> float:
    """Potential energy [J] of a static state: elastic (two-way cables) plus gravity."""
    pos, _, _ = model.point_states(
        q[None], np.zeros((1, model.ndof)), pp_rest[None], np.zeros((1, *pp_rest.shape))
    )
    d = pos[0, model.cab_b] - pos[0, model.cab_a]
    stretch = np.linalg.norm(d, axis=-1) - model.cab_l0
    energy = 0.5 * float(np.sum(model.cab_k * stretch**2))
    if model.springs:
        delta = np.einsum("si,si->s", pos[0, model.spr_a] - pos[0, model.spr_b], model.spr_n)
        on = ~(model.spr_conly & (delta > 0))
        energy += 0.5 * float(np.sum(np.where(on, model.spr_k * delta**2, 0.0)))
    for b in model.bodies:
        energy += b.mass * model.g * float(q[b.offset + 2])
    return energy


def _static_equilibrium(model: _Model, pp_rest: FloatArray, tol: float = 1e-10) -> FloatArray:
    """Static state ``q`` with all prescribed points at rest.

    The potential energy is minimised by a trust-region Newton method (robust against the
    singular pendulum and yaw directions of the unstretched start) and the result is
    polished by Newton iterations on ``F = 0``. Cables are two-way springs meanwhile
    and checked to be taut at the end. With a deck support, the hoist is paid in/out
    (secant iteration on its unstretched length) until the support carries its weight
    fraction.
    """
    n = model.ndof
    zeros = np.zeros((1, n))
    pp = pp_rest[None]
    vp = np.zeros_like(pp)
    tonly = model.cab_tonly.copy()
    model.cab_tonly = np.zeros_like(tonly)
    hoist = model.cables[0]

    def forces(q: FloatArray) -> tuple[FloatArray, FloatArray]:
        f, _, sf = model.forces(q[None], zeros, pp, vp)
        return f[0], sf[0]

    def stiffness(q: FloatArray) -> FloatArray:
        k, _ = model.jacobians(q, np.zeros(n), pp_rest, np.zeros_like(pp_rest))
        return 0.5 * (k + k.T)

    def solve(q0: FloatArray) -> FloatArray:
        out = so.minimize(
            lambda q: _potential(model, q, pp_rest),
            q0,
            jac=lambda q: -forces(q)[0],
            hess=stiffness,
            method="trust-exact",
            options={"gtol": 1e-7 * model.bodies[model.i_load].mass * model.g},
        )
        q = out.x
        for _ in range(30):
            f, _ = forces(q)
            step = np.linalg.lstsq(stiffness(q), f, rcond=1e-12)[0]
            q = q + step
            if np.max(np.abs(step)) < tol:
                break
        else:
            raise SimError(
                f"static equilibrium not converged (last step {np.max(np.abs(step)):.3g} m)"
            )
        return q

    try:
        q = solve(model.q_rest.copy())
        sp = model.system.support
        if sp is not None:
            target = sp.weight_fraction * model.bodies[model.i_load].mass * model.g
            j = model.support_index

            def mismatch(l0: float) -> float:
                nonlocal q
                hoist.l0 = l0
                model.refresh_cables()
                q = solve(q)
                return float(-forces(q)[1][j] - target)

            l_a = hoist.l0
            f_a = mismatch(l_a)
            l_b = l_a - f_a / model.cab_k[0]  # a stiff hoist: first guess from its stiffness
            for _ in range(40):
                f_b = mismatch(l_b)
                if abs(f_b) < 1e-6 * target + 1e-3 or l_b == l_a:
                    break
                l_a, l_b, f_a = l_b, l_b - f_b * (l_b - l_a) / (f_b - f_a), f_b
            else:
                raise SimError("could not reach the deck-support weight fraction")
    finally:
        model.cab_tonly = tonly
    _, tension, sf = model.forces(q[None], zeros, pp, vp)
    slack = [
        c.name for c, t in zip(model.cables, tension[0], strict=True) if c.tension_only and t <= 0
    ]
    if slack:
        raise SimError(f"connectors slack in static equilibrium: {slack}")
    if model.support_index is not None and -sf[0, model.support_index] < 0:
        raise SimError("deck support in tension in static equilibrium")
    return q


@dataclass
class _Prescribed6:
    """6-dof prescribed motion of a source body on the step grid."""

    disp: FloatArray
    vel: FloatArray
    acc: FloatArray
    jerk: FloatArray


def _ramp(t: FloatArray, t0: float, length: float) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Half-cosine ramp 0→1 over ``[t0, t0 + length]`` and its two derivatives."""
    if length <= 0:
        one = np.ones_like(t)
        return one, np.zeros_like(t), np.zeros_like(t)
    s = np.clip((t - t0) / length, 0.0, 1.0)
    inside = (t > t0) & (t < t0 + length)
    r = 0.5 * (1.0 - np.cos(np.pi * s))
    rd = np.where(inside, 0.5 * np.pi / length * np.sin(np.pi * s), 0.0)
    rdd = np.where(inside, 0.5 * (np.pi / length) ** 2 * np.cos(np.pi * s), 0.0)
    return r, rd, rdd


def _prescribed_motion(
    t: FloatArray,
    waves: WaveComponents,
    rao: RAOFunction | None,
    ramp: tuple[FloatArray, FloatArray, FloatArray],
) -> _Prescribed6:
    if rao is None:
        z = np.zeros((t.size, 6))
        return _Prescribed6(z, z.copy(), z.copy(), z.copy())
    h = np.asarray(rao(waves.omega, waves.beta), dtype=complex)
    if h.shape != (waves.omega.size, 6):
        raise SimError(f"RAO function returned shape {h.shape}, expected ({waves.omega.size}, 6)")
    coeff = waves.complex_amplitude[:, None] * h
    iw = 1j * waves.omega[:, None]
    allc = np.concatenate([coeff * iw**k for k in range(4)], axis=1)
    series = harmonic_sum(t, waves.omega, allc)
    d = [series[:, 6 * k : 6 * k + 6] for k in range(4)]
    r, rd, rdd = (x[:, None] for x in ramp)
    # Product rule with the ramp (the jerk's ramp terms are negligible: ramp is smooth and
    # only active during the unrecorded warm-up).
    return _Prescribed6(
        disp=r * d[0],
        vel=r * d[1] + rd * d[0],
        acc=r * d[2] + 2 * rd * d[1] + rdd * d[0],
        jerk=r * d[3],
    )


def _points_motion(model: _Model, src: dict[str, _Prescribed6]) -> tuple[FloatArray, FloatArray]:
    """Positions and velocities ``(nt, n_presc, 3)`` of all prescribed points."""
    nt = next(iter(src.values())).disp.shape[0]
    pos = np.empty((nt, len(model.presc), 3))
    vel = np.empty_like(pos)
    for i, p in enumerate(model.presc):
        m = src[p.source]
        pos[:, i] = p.rest + m.disp[:, :3] + np.cross(m.disp[:, 3:], p.arm)
        vel[:, i] = m.vel[:, :3] + np.cross(m.vel[:, 3:], p.arm)
    return pos, vel


def _generalized_alpha(
    model: _Model,
    q0: FloatArray,
    v0: FloatArray,
    pp: FloatArray,
    vp: FloatArray,
    h: float,
    rho_inf: float,
    newton: Literal["full", "single"] = "single",
    jacobian_interval: int = 25,
) -> tuple[FloatArray, FloatArray, FloatArray, int]:
    """Integrate ``M q̈ = F(q, q̇, t)`` on the grid of ``pp`` (nt steps) by generalised-α."""
    if not 0.0 <= rho_inf <= 1.0:
        raise SimError(f"rho_inf must be in [0, 1], got {rho_inf}")
    am = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0)
    af = rho_inf / (rho_inf + 1.0)
    gam = 0.5 - am + af
    bet = 0.25 * (1.0 - am + af) ** 2
    n = model.ndof
    nt = pp.shape[0]
    scalar = _ScalarForces(model)
    mass = model.mass
    ppa = ((1.0 - af) * pp[1:] + af * pp[:-1]).tolist()
    vpa = ((1.0 - af) * vp[1:] + af * vp[:-1]).tolist()
    qs = np.empty((nt, n))
    vs = np.empty((nt, n))
    as_ = np.empty((nt, n))
    q = q0.tolist()
    v = v0.tolist()
    f0, mask0 = scalar(q, v, pp[0].tolist(), vp[0].tolist())
    a = (model.mass_inv @ np.array(f0)).tolist()
    qs[0], vs[0], as_[0] = q, v, a
    tol = 1e-9 / (bet * h * h)  # acceleration change that moves q by 1e-9 m
    hh_b = bet * h * h
    hh_1b = (0.5 - bet) * h * h
    h_g = gam * h
    h_1g = (1.0 - gam) * h
    c_am = 1.0 - am
    c_af = 1.0 - af
    m_cam = c_am * mass
    m_am = am * mass

    def iteration_matrix(qq: FloatArray, vv: FloatArray, k: int) -> FloatArray:
        kk, cc = model.jacobians(qq, vv, pp[k], vp[k])
        jac = c_am * mass + c_af * (hh_b * kk + h_g * cc)
        return np.linalg.inv(jac)

    qv = np.array(q)
    vv = np.array(v)
    av = np.array(a)
    jinv = iteration_matrix(qv, vv, 0)
    jac_mask = mask0
    jac_age = 0
    refreshes = 1
    single = newton == "single"
    for step in range(nt - 1):
        pa, va = ppa[step], vpa[step]
        base_q = qv + h * vv + hh_1b * av
        base_v = vv + h_1g * av
        # α-point state = const + factor × a_{n+1}
        qa0 = c_af * base_q + af * qv
        va0 = c_af * base_v + af * vv
        r0 = m_am @ av
        an = av.copy()
        if single and jac_age >= jacobian_interval:
            jinv = iteration_matrix(qa0 + c_af * hh_b * an, va0 + c_af * h_g * an, step + 1)
            jac_age = 0
            refreshes += 1
        jac_age += 1
        converged = False
        step_refreshes = 0
        for it in range(40):
            f, mask = scalar(
                (qa0 + (c_af * hh_b) * an).tolist(), (va0 + (c_af * h_g) * an).tolist(), pa, va
            )
            da = jinv @ (m_cam @ an + r0 - np.array(f))
            an -= da
            small = np.max(np.abs(da)) < tol
            if (mask != jac_mask or it in (3, 10)) and step_refreshes < 4 and not small:
                # a one-sided element changed state, or slow convergence: fresh tangent
                jinv = iteration_matrix(qa0 + c_af * hh_b * an, va0 + c_af * h_g * an, step + 1)
                jac_mask = mask
                jac_age = 0
                refreshes += 1
                step_refreshes += 1
                continue
            # 'single': one Newton step on a recent tangent leaves an error of second
            # order in the (small) correction, well below the scheme's own O(h²) error.
            if small or (single and it == 0 and mask == jac_mask):
                converged = True
                break
        if not converged:
            raise SimError(f"time step {step} did not converge (slack/impact too violent?)")
        qv = base_q + hh_b * an
        vv = base_v + h_g * an
        av = an
        qs[step + 1], vs[step + 1], as_[step + 1] = qv, vv, av
    return qs, vs, as_, refreshes


def _lowpass_first_order(x: FloatArray, h: float, tau: float) -> FloatArray:
    """``1/(1 + iωτ)`` on a uniform grid (bilinear transform, zero initial deviation)."""
    if tau <= 0:
        return x.copy()
    b, a = ss.bilinear([1.0], [tau, 1.0], fs=1.0 / h)
    zi = ss.lfilter_zi(b, a) * x[0]
    return ss.lfilter(b, a, x, zi=zi)[0]


# =========================================================================================
# Simulation entry point
# =========================================================================================


def _per_axis(value: float | Sequence[float], n: int, name: str) -> FloatArray:
    a = np.asarray(value, dtype=float)
    if a.ndim == 0:
        return np.full(n, float(a))
    if a.shape != (n,):
        raise SimError(f"{name} must be a scalar or one value per axis ({n}), got {value!r}")
    return a


def _axes(sensor: Sensor) -> list[int]:
    if sensor.kind in ("tension", "hook_load", "wave_elevation"):
        return [0]
    if not sensor.axes or any(c not in "xyz" for c in sensor.axes):
        raise SimError(
            f"sensor {sensor.name!r}: axes must be letters of 'xyz', got {sensor.axes!r}"
        )
    return ["xyz".index(c) for c in sensor.axes]


def _rotation_zyx(angles: FloatArray) -> FloatArray:
    """``Rz(ψ) Ry(θ) Rx(φ)`` for ``(..., 3)`` roll, pitch, yaw (same as liftcast.core.signals)."""
    cr, sr = np.cos(angles[..., 0]), np.sin(angles[..., 0])
    cp, sp = np.cos(angles[..., 1]), np.sin(angles[..., 1])
    cy, sy = np.cos(angles[..., 2]), np.sin(angles[..., 2])
    r = np.empty((*angles.shape[:-1], 3, 3))
    r[..., 0, 0] = cy * cp
    r[..., 0, 1] = cy * sp * sr - sy * cr
    r[..., 0, 2] = cy * sp * cr + sy * sr
    r[..., 1, 0] = sy * cp
    r[..., 1, 1] = sy * sp * sr + cy * cr
    r[..., 1, 2] = sy * sp * cr - cy * sr
    r[..., 2, 0] = -sp
    r[..., 2, 1] = cp * sr
    r[..., 2, 2] = cp * cr
    return r


def _angles_zyx(r: FloatArray) -> FloatArray:
    pitch = np.arcsin(np.clip(-r[..., 2, 0], -1.0, 1.0))
    return np.stack(
        [np.arctan2(r[..., 2, 1], r[..., 2, 2]), pitch, np.arctan2(r[..., 1, 0], r[..., 0, 0])],
        -1,
    )


@dataclass
class _BodyKinematics:
    """Grid signals of one body needed by the sensors (global axes)."""

    x: FloatArray  # (nt, 3) reference point position
    v: FloatArray
    a: FloatArray
    j: FloatArray | None  # jerk (prescribed bodies) or None
    rot: FloatArray  # (nt, 3, 3) body orientation relative to rest
    omega: FloatArray  # (nt, 3) angular velocity
    alpha: FloatArray  # (nt, 3) angular acceleration
    theta: FloatArray  # (nt, 3) rotation parameters (small-angle rotations / rot. vector)
    rest: FloatArray  # (3,) reference point at rest
    static: FloatArray  # (3,) reference point in static equilibrium
    rot_static: FloatArray  # (3, 3)
    jerk_rot: FloatArray | None = None  # (nt, 3) third derivative of θ (prescribed)
    prescribed: bool = False  # RAO (linear) point kinematics


def _point_signals(kin: _BodyKinematics, point: FloatArray, linear: bool):
    """Position, velocity, acceleration (nt, 3) of a body point given at rest."""
    arm0 = point - kin.rest
    if linear:  # prescribed bodies: RAO (linear) kinematics
        pos = kin.x + arm0 + np.cross(kin.theta, arm0)
        vel = kin.v + np.cross(kin.omega, arm0)
        acc = kin.a + np.cross(kin.alpha, arm0)
        jerk = None
        if kin.j is not None and kin.jerk_rot is not None:
            jerk = kin.j + np.cross(kin.jerk_rot, arm0)
        static = kin.static + arm0
        return pos, vel, acc, jerk, static
    arm = np.einsum("tij,j->ti", kin.rot, arm0)
    pos = kin.x + arm
    vel = kin.v + np.cross(kin.omega, arm)
    acc = kin.a + np.cross(kin.alpha, arm) + np.cross(kin.omega, np.cross(kin.omega, arm))
    static = kin.static + kin.rot_static @ arm0
    return pos, vel, acc, None, static


def simulate(
    system: LiftSystem,
    waves: WaveComponents,
    vessel_rao: RAOFunction | DisplacementRAO | None,
    sensors: Sequence[Sensor] = (),
    *,
    duration: float,
    dt: float = 0.04,
    effects: HiddenEffects | None = None,
    barge_rao: RAOFunction | DisplacementRAO | None = None,
    warmup: float = 120.0,
    ramp: float | None = None,
    rho_inf: float = 0.9,
    newton: Literal["full", "single"] = "single",
    noise_seed: int = 0,
    initial_offset: Mapping[str, Sequence[float]] | None = None,
) -> SimRecord:
    """Simulate a lift and record the sensors.

    Parameters
    ----------
    system : the suspended system (:class:`LiftSystem`).
    waves : the sea realisation (:class:`WaveComponents`).
    vessel_rao : vessel displacement RAO (function ``(ω, β) → (n, 6)`` or a
        :class:`~liftcast.core.rao.DisplacementRAO`); ``None``: vessel at rest.
    sensors : devices to record (:class:`Sensor`).
    duration : [s] recorded length (records cover ``[0, duration]``).
    dt : [s] internal time step.
    effects : :class:`HiddenEffects`.
    barge_rao : barge RAO for the deck support (``None``: barge at rest).
    warmup : [s] unrecorded run-in before t = 0 (waves ramped in over ``ramp``, default
        half the warm-up).
    rho_inf : generalised-α high-frequency spectral radius (1: no numerical damping).
    newton : ``'full'`` iterates every step to 1e-9 m; ``'single'`` (default, ~2× faster)
        takes one Newton step per time step on a tangent refreshed every 25 steps and
        whenever a cable goes slack or taut (differences from 'full' are ~1e-8 relative,
        tested).
    noise_seed : seed of sensor noise and timing jitter.
    initial_offset : ``{'block'|'load'|'tip': offset}`` added to the static state at the
        start ((3,) translation or (6,) with rotation for a rigid load) — free decay.

    Returns
    -------
    :class:`SimRecord`.
    """
    effects = effects or HiddenEffects()
    if not duration > 0 or not dt > 0 or warmup < 0:
        raise SimError("duration and dt must be > 0 s and warmup >= 0 s")
    if isinstance(vessel_rao, DisplacementRAO):
        vessel_rao = rao_from_table(vessel_rao)
    if isinstance(barge_rao, DisplacementRAO):
        barge_rao = rao_from_table(barge_rao)
    if vessel_rao is not None and effects.vessel_rao_modifier is not None:
        vessel_rao = effects.vessel_rao_modifier(vessel_rao)
    model = _Model(system, effects)

    n_warm = math.ceil(warmup / dt - 1e-9)
    n_rec = math.ceil(duration / dt - 1e-9)
    t = (np.arange(n_warm + n_rec + 1) - n_warm) * dt
    ramp_len = 0.5 * n_warm * dt if ramp is None else float(ramp)
    rmp = _ramp(t, -n_warm * dt, ramp_len) if n_warm > 0 else _ramp(t, 0.0, 0.0)
    src = {
        "vessel": _prescribed_motion(t, waves, vessel_rao, rmp),
        "barge": _prescribed_motion(t, waves, barge_rao, rmp),
    }
    pp, vp = _points_motion(model, src)
    pp_rest = np.array([p.rest for p in model.presc])

    q_static = _static_equilibrium(model, pp_rest)
    zeros1 = np.zeros((1, model.ndof))
    _, tens_s, sf_s = model.forces(
        q_static[None], zeros1, pp_rest[None], np.zeros_like(pp_rest)[None]
    )
    tens_s, sf_s = tens_s[0], sf_s[0]
    # Damping ratios relative to each cable's critical damping 2√(k m), m = T_static / g.
    for i, cab in enumerate(model.cables):
        ratio = effects.hoist_damping_ratio if i == 0 else effects.grommet_damping_ratio
        if ratio:
            cab.c += ratio * 2.0 * math.sqrt(model.cab_k[i] * tens_s[i] / model.g)
    model.refresh_cables()
    k_lin, c_lin = model.jacobians(q_static, np.zeros(model.ndof), pp_rest, np.zeros_like(pp_rest))

    q0 = q_static.copy()
    if initial_offset:
        for name, off in initial_offset.items():
            b = next((b for b in model.bodies if b.name == name), None)
            if b is None:
                raise SimError(f"initial_offset: no dynamic body {name!r}")
            off = np.asarray(off, dtype=float)
            if off.shape not in ((3,), (6,)) or (off.shape == (6,) and not b.rigid):
                raise SimError(f"initial_offset[{name!r}] must be (3,) (or (6,) for a rigid load)")
            q0[b.offset : b.offset + off.size] += off
    qs, vs, _, refreshes = _generalized_alpha(
        model, q0, np.zeros(model.ndof), pp, vp, dt, rho_inf, newton
    )
    LOG.info("simulated %d steps, %d tangent refreshes", t.size - 1, refreshes)

    gen, tens, sforce = model.forces(qs, vs, pp, vp)
    acc = gen @ model.mass_inv.T

    rec = t >= -1e-9
    hoist_t = tens[:, 0]
    lc = effects.load_cell
    hook_meas = hoist_t.copy()
    if lc is not None:
        dyn = _lowpass_first_order(hoist_t - tens_s[0], dt, lc.time_constant) * lc.gain
        if lc.delay:
            dyn = np.interp(t - lc.delay, t, dyn)
        hook_meas = tens_s[0] + dyn

    kin = _kinematics(model, t, qs, vs, acc, src, q_static)
    rng = np.random.default_rng(noise_seed)
    channels: dict[str, Channel] = {}
    clean: dict[str, Any] = {}
    for sensor in sensors:
        _record_sensor(
            sensor,
            model,
            waves,
            t,
            kin,
            tens,
            sforce,
            hook_meas,
            duration,
            effects,
            rng,
            channels,
            clean,
        )

    energy = _energy(model, qs, vs, pp, vp, tens, sforce)
    body_sig = {}
    for b in model.bodies:
        o = b.offset
        body_sig[f"{b.name}_position"] = qs[rec, o : o + 3]
        body_sig[f"{b.name}_velocity"] = vs[rec, o : o + 3]
        body_sig[f"{b.name}_acceleration"] = acc[rec, o : o + 3]
        if b.rigid:
            body_sig[f"{b.name}_rotation"] = qs[rec, o + 3 : o + 6]
    tip_pos = kin["tip"].x if "tip" in kin else None
    signals = {
        "wave_elevation": waves.elevation(t[rec]),
        "vessel_motion": src["vessel"].disp[rec],
        "barge_motion": src["barge"].disp[rec],
        "tip_position": tip_pos[rec] if tip_pos is not None else None,
        **body_sig,
        "tensions": {c.name: tens[rec, i] for i, c in enumerate(model.cables)},
        "spring_forces": {s.name: sforce[rec, i] for i, s in enumerate(model.springs)},
        "hook_load_N": hoist_t[rec],
        "hook_load_measured_N": hook_meas[rec],
    }
    static = {
        "q": q_static,
        "positions": {b.name: q_static[b.offset : b.offset + 3] for b in model.bodies},
        "tensions": {c.name: float(tens_s[i]) for i, c in enumerate(model.cables)},
        "spring_forces": {s.name: float(sf_s[i]) for i, s in enumerate(model.springs)},
        "unstretched_lengths": {c.name: c.l0 for c in model.cables},
        "stiffness": {c.name: float(model.cab_k[i]) for i, c in enumerate(model.cables)},
        "damping": {c.name: c.c for c in model.cables},
        "hook_load_N": float(tens_s[0]),
    }
    truth = {
        "parameters": {
            "system": dataclasses.asdict(system),
            "effects": {
                k: v for k, v in dataclasses.asdict(effects).items() if k != "vessel_rao_modifier"
            }
            | {"vessel_rao_modified": effects.vessel_rao_modifier is not None},
            "settings": {
                "duration": duration,
                "dt": dt,
                "warmup": n_warm * dt,
                "ramp": ramp_len,
                "rho_inf": rho_inf,
                "noise_seed": noise_seed,
            },
        },
        "dof_layout": {b.name: (b.offset, b.offset + (6 if b.rigid else 3)) for b in model.bodies},
        "static": static,
        "linear": {"mass": model.mass.copy(), "stiffness": k_lin, "damping": c_lin},
        "waves": waves,
        "time_s": t[rec],
        "signals": signals,
        "energy": {k: v[rec] for k, v in energy.items()},
        "channels": clean,
        "tangent_refreshes": refreshes,
    }
    return SimRecord(channels=channels, truth=truth)


def _kinematics(
    model: _Model,
    t: FloatArray,
    qs: FloatArray,
    vs: FloatArray,
    acc: FloatArray,
    src: dict[str, _Prescribed6],
    q_static: FloatArray,
) -> dict[str, _BodyKinematics]:
    kin: dict[str, _BodyKinematics] = {}
    nt = t.size
    eye = np.broadcast_to(np.eye(3), (nt, 3, 3))
    origins = {"vessel": _vec3(model.system.vessel_origin, "vessel_origin")}
    if model.system.support is not None:
        origins["barge"] = _vec3(model.system.support.barge_origin, "barge_origin")
    else:
        origins["barge"] = np.zeros(3)
    for name, m in src.items():
        o = origins[name]
        kin[name] = _BodyKinematics(
            x=o + m.disp[:, :3],
            v=m.vel[:, :3],
            a=m.acc[:, :3],
            j=m.jerk[:, :3],
            rot=_rotation_zyx(m.disp[:, 3:]),
            omega=m.vel[:, 3:],
            alpha=m.acc[:, 3:],
            theta=m.disp[:, 3:],
            rest=o,
            static=o,
            rot_static=np.eye(3),
            jerk_rot=m.jerk[:, 3:],
            prescribed=True,
        )
    for b in model.bodies:
        o = b.offset
        if b.rigid:
            th = qs[:, o + 3 : o + 6]
            r, s2, s3 = _rodrigues(th)
            omega = _tangent_apply(th, vs[:, o + 3 : o + 6], s2, s3, transpose=False)
            alpha = _tangent_apply(th, acc[:, o + 3 : o + 6], s2, s3, transpose=False)
            r_static = _rodrigues(q_static[None, o + 3 : o + 6])[0][0]
        else:
            th = np.zeros((nt, 3))
            r, omega, alpha, r_static = eye, th, th, np.eye(3)
        kin[b.name] = _BodyKinematics(
            x=qs[:, o : o + 3],
            v=vs[:, o : o + 3],
            a=acc[:, o : o + 3],
            j=None,
            rot=r,
            omega=omega,
            alpha=alpha,
            theta=th,
            rest=b.rest,
            static=q_static[o : o + 3],
            rot_static=r_static,
        )
    if model.i_tip is None:
        # Rigid crane tip: the vessel's tip point, re-referenced so that 'tip' sensors work.
        kv = kin["vessel"]
        tip = model.presc[model.points[model.p_tip].index].rest
        pos, vel, accel, jerk, _ = _point_signals(kv, tip, linear=True)
        kin["tip"] = _BodyKinematics(
            x=pos,
            v=vel,
            a=accel,
            j=jerk,
            rot=kv.rot,
            omega=kv.omega,
            alpha=kv.alpha,
            theta=kv.theta,
            rest=tip,
            static=tip,
            rot_static=np.eye(3),
            jerk_rot=kv.jerk_rot,
            prescribed=True,
        )
    return kin


def _sample_times(sensor: Sensor, duration: float, rng: np.random.Generator) -> FloatArray:
    if not sensor.rate_hz > 0:
        raise SimError(f"sensor {sensor.name!r}: rate_hz must be > 0")
    n = math.floor(duration * sensor.rate_hz + 1e-9) + 1
    ts = np.arange(n) / sensor.rate_hz
    if sensor.jitter_std > 0:
        jit = rng.normal(0.0, sensor.jitter_std, n)
        ts = ts + np.clip(jit, -0.45 / sensor.rate_hz, 0.45 / sensor.rate_hz)
        ts = np.clip(ts, 0.0, duration)
    return ts


def _interp(t: FloatArray, y: FloatArray, dy: FloatArray | None, ts: FloatArray) -> FloatArray:
    if dy is not None:
        return si.CubicHermiteSpline(t, y, dy, axis=0)(ts)
    return si.CubicSpline(t, y, axis=0)(ts)


def _record_sensor(
    sensor: Sensor,
    model: _Model,
    waves: WaveComponents,
    t: FloatArray,
    kin: dict[str, _BodyKinematics],
    tens: FloatArray,
    sforce: FloatArray,
    hook_meas: FloatArray,
    duration: float,
    effects: HiddenEffects,
    rng: np.random.Generator,
    channels: dict[str, Channel],
    clean: dict[str, Any],
) -> None:
    axes = _axes(sensor)
    ts = _sample_times(sensor, duration, rng)
    point = np.asarray(sensor.point, dtype=float)
    kind = sensor.kind
    if kind not in _UNITS:
        raise SimError(f"sensor {sensor.name!r}: unknown kind {kind!r}")
    mount = np.eye(3) if sensor.mounting is None else np.asarray(sensor.mounting, float)
    if kind == "wave_elevation":
        vals = waves.elevation(ts, float(point[0]), float(point[1]))[:, None]
    elif kind in ("tension", "hook_load"):
        names = [c.name for c in model.cables]
        snames = [s.name for s in model.springs]
        if kind == "hook_load":
            if sensor.body != "hoist":
                raise SimError(f"sensor {sensor.name!r}: hook_load is measured on 'hoist'")
            y = hook_meas
        elif sensor.body in names:
            y = tens[:, names.index(sensor.body)]
        elif sensor.body in snames:
            j = snames.index(sensor.body)
            y = -sforce[:, j] if sensor.body == "support" else sforce[:, j]
        else:
            raise SimError(
                f"sensor {sensor.name!r}: no element {sensor.body!r}; have {names + snames}"
            )
        vals = _interp(t, y, None, ts)[:, None] / 1000.0
    else:
        if sensor.body not in kin:
            raise SimError(
                f"sensor {sensor.name!r}: unknown body {sensor.body!r}; have {sorted(kin)}"
            )
        kb = kin[sensor.body]
        linear = kb.prescribed
        pos, vel, acc, jerk, static = _point_signals(kb, point, linear)
        corner = effects.highpass.get(sensor.name)
        if corner is not None and kind in ("displacement", "velocity"):
            # Filtering is linear and time-invariant: the filtered velocity is the
            # derivative of the filtered position, as the Hermite interpolation needs.
            sos = ss.butter(2, 1.0 / corner, btype="highpass", fs=1.0 / float(t[1] - t[0]),
                            output="sos")
            pos, vel, acc = (ss.sosfilt(sos, x, axis=0) for x in (pos - static, vel, acc))
            static = np.zeros_like(static)
        if kind == "displacement":
            vals = _interp(t, pos, vel, ts) - static
        elif kind == "velocity":
            vals = _interp(t, vel, acc, ts)
        elif kind == "acceleration":
            vals = _interp(t, acc, jerk, ts)
        elif kind == "specific_force":
            a_s = _interp(t, acc, jerk, ts)
            rot = _interp(t, kb.theta, kb.omega, ts)
            rmat = _rotation_zyx(rot) if linear else _rodrigues(rot)[0]
            r_tot = rmat @ mount
            vals = np.einsum("tji,tj->ti", r_tot, a_s + model.g * E_Z)
        elif kind == "rotation":
            rot = _interp(t, kb.theta, kb.omega, ts)
            rmat = _rotation_zyx(rot) if linear else _rodrigues(rot)[0]
            vals = _angles_zyx(mount.T @ rmat @ mount)
        else:  # angular_rate
            w = _interp(t, kb.omega, kb.alpha, ts)
            rot = _interp(t, kb.theta, kb.omega, ts)
            rmat = _rotation_zyx(rot) if linear else _rodrigues(rot)[0]
            vals = np.einsum("tji,tj->ti", rmat @ mount, w)
    scalar = kind in ("tension", "hook_load", "wave_elevation")
    noise = _per_axis(sensor.noise_std, len(axes), f"{sensor.name}.noise_std")
    bias = _per_axis(sensor.bias, len(axes), f"{sensor.name}.bias")
    for j, ax in enumerate(axes):
        cname = sensor.name if scalar else f"{sensor.name}_{'xyz'[ax]}"
        offsets = effects.clock_offsets
        offset = float(offsets.get(cname, offsets.get(sensor.name, 0.0)))
        y_clean = vals[:, 0 if scalar else ax]
        y = y_clean + bias[j] + (rng.normal(0.0, noise[j], ts.size) if noise[j] > 0 else 0.0)
        for t0, t1 in sensor.dropouts:
            y = np.where((ts >= t0) & (ts <= t1), np.nan, y)
        channels[cname] = Channel(
            name=cname,
            kind=kind,
            units=_UNITS[kind],
            body=sensor.body,
            point=point.copy(),
            axis="" if scalar else "xyz"[ax],
            sensor=sensor.name,
            time_s=ts + offset,
            values=y,
            rate_hz=float(sensor.rate_hz),
        )
        clean[cname] = {
            "true_time_s": ts,
            "clean_values": y_clean,
            "clock_offset_s": offset,
            "noise_std": float(noise[j]),
            "bias": float(bias[j]),
        }


def _energy(
    model: _Model,
    qs: FloatArray,
    vs: FloatArray,
    pp: FloatArray,
    vp: FloatArray,
    tens: FloatArray,
    sforce: FloatArray,
) -> dict[str, FloatArray]:
    """Mechanical energy terms [J] and powers [W] on the grid (for balance checks).

    ``kinetic`` uses the model's ``½ q̇ᵀ M q̇``; ``strain`` the taut cables and springs;
    ``potential`` gravity; ``dissipation`` the dampers' power; ``input`` the power the
    prescribed points (vessel, barge) put into the system.
    """
    pos, vel, _ = model.point_states(qs, vs, pp, vp)
    kinetic = 0.5 * np.einsum("ti,ij,tj->t", vs, model.mass, vs)
    potential = np.zeros(qs.shape[0])
    for b in model.bodies:
        potential += b.mass * model.g * qs[:, b.offset + 2]
    d = pos[:, model.cab_b] - pos[:, model.cab_a]
    length = np.linalg.norm(d, axis=-1)
    e = d / length[..., None]
    ldot = np.einsum("tci,tci->tc", e, vel[:, model.cab_b] - vel[:, model.cab_a])
    stretch = length - model.cab_l0
    taut = ~(model.cab_tonly & (stretch <= 0))
    strain = 0.5 * np.sum(np.where(taut, model.cab_k * stretch**2, 0.0), axis=1)
    active = tens > 0 if np.any(model.cab_tonly) else np.ones_like(tens, dtype=bool)
    dissipation = np.sum(np.where(active | ~model.cab_tonly, model.cab_c * ldot**2, 0.0), axis=1)
    inp = np.zeros(qs.shape[0])
    # Power into the system at prescribed cable ends: F_on_system · V (the end moves).
    for i, cab in enumerate(model.cables):
        for end, sign in ((cab.ia, 1.0), (cab.ib, -1.0)):
            if model.points[end].owner == "presc":
                # the vessel pulls the cable end with −T e (end a) or +T e (end b)
                inp -= sign * tens[:, i] * np.einsum("ti,ti->t", e[:, i], vel[:, end])
    if model.springs:
        rel = pos[:, model.spr_a] - pos[:, model.spr_b]
        reld = vel[:, model.spr_a] - vel[:, model.spr_b]
        delta = np.einsum("tsi,si->ts", rel, model.spr_n)
        deltad = np.einsum("tsi,si->ts", reld, model.spr_n)
        on = ~(model.spr_conly & (sforce >= 0))
        strain = strain + 0.5 * np.sum(np.where(on, model.spr_k * delta**2, 0.0), axis=1)
        dissipation = dissipation + np.sum(np.where(on, model.spr_c * deltad**2, 0.0), axis=1)
        for i, spr in enumerate(model.springs):
            if model.points[spr.ib].owner == "presc":
                # the spring pushes b with +s n, so b acts on the system with −s n
                inp -= sforce[:, i] * np.einsum("ti,i->t", vel[:, spr.ib], spr.n)
    return {
        "kinetic": kinetic,
        "strain": strain,
        "potential": potential,
        "dissipation": dissipation,
        "input": inp,
    }


# =========================================================================================
# A thesis-like configuration
# =========================================================================================

_REFERENCE = Path(__file__).resolve().parents[1] / "reference" / "thesis_sb_crane_free_hanging.json"


def thesis_reference() -> dict[str, float]:
    """Values of ``tests/reference/thesis_sb_crane_free_hanging.json`` (thesis units)."""
    raw = json.loads(_REFERENCE.read_text())
    return {k: float(v["value"]) for k, v in raw.items() if not k.startswith("_")}


def thesis_sb_free_hanging(
    *,
    block_mass: float | None = None,
    load_mass: float | None = None,
    load_inertia: Sequence[Sequence[float]] | None = None,
    hoist_damping: float = 0.0,
    grommet_damping: float = 0.0,
    tip_point: tuple[float, float, float] = (-33.25, -12.72, 123.92),
    **overrides: Any,
) -> LiftSystem:
    """The SB crane of the thesis in the free-hanging stage (approximate geometry).

    Main-fall axle at Table 3.2's SB PoI 3, hoist 44.4 m vertical below it (100 GPa,
    1.05e5 mm², §6.3.1), two grommets of 23.4 m at ±21° to the vertical in the x–z
    plane (EA 6.74e6 kN each, eq. 6.15), 186.2 t block (Table 3.3), 3000 t load
    (M_SB, §6.3.1) with its CoG 19.82 m below the lift points (Table B.3). SI units.
    """
    ref = thesis_reference()
    tip = np.asarray(tip_point, dtype=float)
    l_h = ref["hoist_length_m"]
    l_g = ref["grommet_length_m"]
    alpha = math.radians(ref["grommet_angle_deg"])
    block = tip - np.array([0.0, 0.0, l_h])
    lifts = [
        block + l_g * np.array([s * math.sin(alpha), 0.0, -math.cos(alpha)]) for s in (1.0, -1.0)
    ]
    cog_drop = ref["lift_points_z_free_hanging_m"] - ref["topsides_cog_z_free_hanging_m"]
    cog = block - np.array([0.0, 0.0, l_g * math.cos(alpha) + cog_drop])
    kw: dict[str, Any] = dict(
        tip_point=tuple(tip),
        block_point=tuple(block),
        load_cog=tuple(cog),
        lift_points=[tuple(p) for p in lifts],
        block_mass=(ref["block_mass_t"] * 1e3 if block_mass is None else block_mass),
        load_mass=(ref["load_mass_sb_t"] * 1e3 if load_mass is None else load_mass),
        ea_hoist=ref["hoist_modulus_GPa"] * 1e9 * ref["hoist_area_mm2"] * 1e-6,
        ea_grommets=ref["grommet_ea_kN"] * 1e3,
        hoist_damping=hoist_damping,
        grommet_damping=grommet_damping,
        hoist_length=l_h,
        grommet_lengths=[l_g, l_g],
        load_inertia=load_inertia,
    )
    kw.update(overrides)
    return LiftSystem(**kw)


def vertical_chain(
    system: LiftSystem, static: Mapping[str, Any], omega: npt.ArrayLike
) -> dict[str, Any]:
    """Analytic linear vertical model of a symmetric free-hanging system (independent of
    the simulator's own linearisation), from its static state.

    Hoist (vertical, axial stiffness ``k_h``, damper ``c_h``) between the prescribed tip
    and the block; each grommet at angle α to the vertical contributes the vertical
    stiffness ``k_g cos²α + (T_g/L_g) sin²α`` (axial plus geometric) and damping
    ``c_g cos²α``. Returns ``k_series``, the 2-DoF mass/stiffness/damping matrices, the
    complex eigenvalues and the tip→load and tip→block transfer functions at ``omega``.
    """
    lift = np.asarray(system.lift_points, float)
    block = np.asarray(static["positions"]["block"])
    load_now = np.asarray(static["positions"]["load"])
    load_rest = np.asarray(system.load_cog, float)
    lift_now = lift + (load_now - load_rest)
    k_h = static["stiffness"]["hoist"]
    c_h = static["damping"]["hoist"]
    k_gv = 0.0
    c_gv = 0.0
    for j in range(lift.shape[0]):
        d = lift_now[j] - block
        length = float(np.linalg.norm(d))
        cos2 = (d[2] / length) ** 2
        name = f"grommet{j}"
        k_gv += static["stiffness"][name] * cos2 + static["tensions"][name] / length * (1 - cos2)
        c_gv += static["damping"][name] * cos2
    m = np.diag([system.block_mass, system.load_mass])
    k = np.array([[k_h + k_gv, -k_gv], [-k_gv, k_gv]])
    c = np.array([[c_h + c_gv, -c_gv], [-c_gv, c_gv]])
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    dyn = k[None] - w[:, None, None] ** 2 * m[None] + 1j * w[:, None, None] * c[None]
    rhs = np.zeros((w.size, 2), dtype=complex)
    rhs[:, 0] = k_h + 1j * w * c_h
    z = np.linalg.solve(dyn, rhs[..., None])[..., 0]
    a = np.block([[np.zeros((2, 2)), np.eye(2)], [-np.linalg.solve(m, k), -np.linalg.solve(m, c)]])
    lam = np.linalg.eigvals(a)
    lam = lam[np.argsort(np.abs(lam))]
    return {
        "k_hoist": k_h,
        "k_grommets_vertical": k_gv,
        "k_series": k_h * k_gv / (k_h + k_gv),
        "mass": m,
        "stiffness": k,
        "damping": c,
        "eigenvalues": lam,
        "load_transfer": z[:, 1],
        "block_transfer": z[:, 0],
    }

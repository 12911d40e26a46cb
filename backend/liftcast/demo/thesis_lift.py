"""The thesis lift as Liftcast's demo: four stage models and the planned operation.

Source: T. Hartmans, *Hook Load Fluctuations during Offshore Heavy Lifting*, MSc thesis,
TU Delft 2016 ("the thesis"): an SSCV lifts a 5,300 t topsides off a cargo barge moored
at its stern with its two stern cranes (tandem lift) and sets it on a jacket. Every
number below carries the table or section it comes from; numbers that are *choices of
the demo* (the thesis gives none) say so. ``docs/formats.md`` ("Demo lift") describes how
the demo differs from the real vessel.

Frames and units follow ``docs/conventions.md``: SI, the thesis' global frame (§3.3.1:
origin on the SSCV centreline at the stern, at the still waterline, x bow, y port, z up),
local axes ``R = Rz(ψ)·Ry(−α)`` from the tables' horizontal and vertical rotations.

What the four stages contain (thesis §1.2.3, §3.3.4, Table 3.7, appendix B):

================  =======================================================================
free-floating     SSCV and barge in one multi-body database; grommets slack (kept in the
                  model, excluded from the analysis); topsides seafastened to the barge
                  (rigid joint); blocks hang from the main hoists (pendulum ≈ 0.4 rad/s).
lift-off          as free-floating but the grommets are taut with the measured mean hook
                  loads (SB 1950 t, PS from Table B.2) and the topsides rests on the
                  barge's grillage through four bearing connectors (compression) with
                  friction springs.
free-hanging      SSCV alone (single-body database); the whole topsides hangs from the
                  hooks; SB/PS share from statics.
set-down          SSCV alone; the topsides rests on the jacket (bearings to fixed points)
                  with SB 1200 t on the hook (§3.3.4), PS from Table B.4.
================  =======================================================================

Static balance of the floating bodies. The solver holds floating bodies in statics and
only checks that their buoyancy ``ρgV`` (from the database) carries their weight and
what hangs on them. The thesis keeps the SSCV at constant draught, heel and trim by
ballasting (§3.3.4, eqs. 3.2–3.3); the demo does the same *exactly* for the demo hulls:
each floating body's stage mass and CoG (x, y) are those that put it in equilibrium with
the static connector and hinge loads of the stage and the buoyancy of its demo hull
(:func:`balance_floating_bodies`). The CoG heights are the thesis' (Tables B.1–B.4).
Where this departs from the tables (the demo hull's centre of buoyancy is 19.8 m forward
of the thesis' CoG; the tables do not deduct the booms and blocks from the displacement)
is listed in ``docs/formats.md`` and checked in ``tests/demo``.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import numpy.typing as npt

from liftcast.core.assembly import StaticSolution, connector_geometry, solve_statics
from liftcast.core.constants import RHO_SEAWATER, TONNE, G
from liftcast.core.model import (
    Attachment,
    Connector,
    Hinge,
    HydroLink,
    ModelError,
    Response,
    RigidBody,
    RopeSpec,
    StageModel,
    local_axes,
    local_point_to_global,
)

LOG = logging.getLogger(__name__)

FloatArray = npt.NDArray[np.float64]

#: The lift stages in the order of the operation (thesis §1.2.3).
STAGES: tuple[str, ...] = ("free-floating", "lift-off", "free-hanging", "set-down")

# =======================================================================================
# Thesis numbers (tonnes and metres as printed; converted to SI where used)
# =======================================================================================
#: [m] water depth of the diffraction analyses (Table 3.7).
WATER_DEPTH = 76.0

# -- SSCV (Table 3.1) --------------------------------------------------------------------
SSCV_RADII = (38.0, 59.0, 65.0)                  # [m] Table 3.1, about the LCS axes
SSCV_HYDRO_ORIGIN = (72.53, 0.0, 0.0)            # [m] Table 3.1 hydrodynamic origin
SSCV_POINTS = {                                  # [m] Table 3.1 PoIs 1-4
    "sb_hinge": (2.21, -25.62, 47.28),
    "sb_aframe": (28.20, -35.08, 118.61),        # not used: see DEMO_SSCV_POINTS
    "ps_hinge": (2.21, 25.62, 47.28),
    "ps_aframe": (28.20, 35.08, 118.61),
}
CRANE_CAPACITY_T = 7100.0                        # [t] Table 1.1, SB and PS cranes

# -- crane booms (Table 3.2) ----------------------------------------------------------------
BOOM_MASS_T = 1003.7                             # [t] Table 3.2
BOOM_RADII = (1.0, 36.05, 36.05)                 # [m] Table 3.2, about the LCS axes
BOOM_ORIENTATION_DEG = {"sb": (160.0, 66.18), "ps": (200.0, 66.18)}   # Table 3.2
BOOM_COG = {"sb": (-21.23, -17.09, 103.27), "ps": (-21.23, 17.09, 103.27)}   # Table 3.2
BOOM_POINTS = {                                  # [m] Table 3.2 PoIs 1-3
    "sb": {"hinge": (2.21, -25.62, 47.28), "suspension": (-28.91, -14.29, 131.42),
           "main_fall": (-33.25, -12.72, 123.92)},
    "ps": {"hinge": (2.21, 25.62, 47.28), "suspension": (-28.91, 14.29, 131.42),
           "main_fall": (-33.25, 12.72, 123.92)},
}

# -- blocks (Table 3.3) -------------------------------------------------------------------
BLOCK_MASS_T = 186.2                             # [t] Table 3.3
BLOCK_RADII = (1.0, 1.0, 1.0)                    # [m] Table 3.3
BLOCK_XY = {"sb": (-33.23, -12.72), "ps": (-33.23, 12.72)}   # [m] Table 3.3 (z: app. B)

# -- barge H-542 (Table 3.4) --------------------------------------------------------------
BARGE_MASS_T = 28890.12                          # [t] Table 3.4
BARGE_COG_XY = (-33.23, 53.72)                   # [m] Table 3.4 (replaced by the balance)
BARGE_ORIENTATION_DEG = (90.0, 0.0)              # Table 3.4: LCS rotated 90°
BARGE_HYDRO_ORIGIN = (-33.23, 55.52, 0.0)        # [m] Table 3.4
BARGE_RADII = (11.29, 44.95, 45.99)              # [m] Table 3.4, about the LCS axes
BARGE_GRILLAGE_XY = (-33.23, -1.90)              # [m] Table 3.4 PoI 1 (z: app. B)

# -- topsides (Table 3.5) -----------------------------------------------------------------
TOPSIDES_MASS_T = 5300.0                         # [t] Table 3.5
TOPSIDES_COG_XY = (-33.23, -1.90)                # [m] Table 3.5 (z: app. B)
TOPSIDES_ORIENTATION_DEG = (90.0, 0.0)           # Table 3.5: LCS rotated 90°
TOPSIDES_RADII = (16.23, 13.54, 16.09)           # [m] Table 3.5, about the LCS axes
LIFT_POINTS_XY = {                               # [m] Table 3.5 PoIs 1-4 (z: app. B)
    "sb_lp1": (-24.85, -12.50), "sb_lp2": (-41.61, -12.50),
    "ps_lp1": (-24.85, 12.50), "ps_lp2": (-41.61, 12.50),
}

# -- connectors (Table 3.6, eq. 3.1, §3.3.3) ------------------------------------------------
YOUNGS_MODULUS = 70e9                            # [Pa] §3.3.3 (HMC 2005), all ropes
DAMPING_FRACTION = 0.015                         # [-] §3.3.3: Liftdyn default, 1.5 % crit.
SUSPENSION_ROPE = (61.7e-3, 56)                  # [m], parts: Table 3.6 boom suspension
HOIST_ROPE = (61.7e-3, 80)                       # [m], parts: Table 3.6 main hoist
GROMMET_ROPE = {"sb": (0.299, 4), "ps": (0.231, 4)}   # [m], parts: Table 3.6 grommets

#: [m] the boom suspension's arm about the boom pin (Table 6.1, "b") and its length
#: (Table 6.3). Tables 3.1-3.2's PoIs give 75.5 m and 62.1 m instead; see
#: :func:`_demo_aframe` for which the demo follows and why.
SUSPENSION_ARM = 44.3
SUSPENSION_LENGTH = 72.4

# -- motion sensors (Table 4.2, local axes of the body) --------------------------------------
S1_LOCAL = (0.0, -20.88, -15.29)                 # [m] w.r.t. the topsides CoG
S2_LOCAL = (85.0, 0.0, -3.55)                    # [m] w.r.t. the SB boom hinge
S4_LOCAL = (47.95, 0.97, 48.39)                  # [m] w.r.t. the Thialf CoG (Table B.1)


@dataclass(frozen=True)
class StageTable:
    """Stage-dependent parameters of appendix B (t, m; z coordinates in the GCS)."""

    table: str
    sscv_mass_t: float
    sscv_cog: tuple[float, float, float]
    sb_block_z: float
    ps_block_z: float
    topsides_cog_z: float
    lift_points_z: float
    topsides_grillage_z: float           # topsides PoI 5
    barge_cog_z: float | None = None
    barge_grillage_z: float | None = None   # H-542 PoI 1


#: Appendix B, Tables B.1-B.4.
STAGE_TABLES: dict[str, StageTable] = {
    "free-floating": StageTable("B.1", 174722.0, (72.53, 0.0, -4.44), 61.65, 57.61,
                                19.89, 39.81, 3.44, barge_cog_z=1.19, barge_grillage_z=2.75),
    "lift-off": StageTable("B.2", 171277.0, (74.66, 0.03, -6.49), 62.13, 58.09,
                           20.37, 40.29, 3.92, barge_cog_z=1.67, barge_grillage_z=2.75),
    "free-hanging": StageTable("B.3", 169462.0, (75.84, 0.05, -7.62), 79.48, 75.44,
                               37.72, 57.54, 21.27),
    "set-down": StageTable("B.4", 172602.0, (73.83, 0.02, -5.69), 75.48, 71.44,
                           33.72, 53.54, 17.27),
}

#: [t] mean SB hook loads, §3.3.4 (measured; lift-off and set-down).
SB_HOOK_LOAD_T = {"lift-off": 1950.0, "set-down": 1200.0}
#: [t] PS hook loads: the displacement the SSCV gives up in Tables B.2/B.4 (eq. 3.2,
#: 174,722 t − stage mass) less the SB load: 1495 t and 920 t, i.e. PS ≈ 0.767 SB,
#: the "≈ 0.77" of §3.3.4.
PS_HOOK_LOAD_T = {
    stage: STAGE_TABLES["free-floating"].sscv_mass_t - STAGE_TABLES[stage].sscv_mass_t
    - SB_HOOK_LOAD_T[stage] for stage in ("lift-off", "set-down")
}

# =======================================================================================
# Choices of the demo (the thesis gives none; see docs/formats.md "Demo lift")
# =======================================================================================
#: Demo hulls of ``backend/liftcast/data/hydro`` (README there): displaced volume [m³]
#: and centre of buoyancy [m, global]. The SSCV's volume is Table 1.1's; its centre of
#: buoyancy lies at the middle of the 184.6 m pontoons. The barge's volume is Table 3.4's
#: mass / ρ, its centre at the hydrodynamic origin of Table 3.4.
DEMO_HULLS: dict[str, tuple[float, tuple[float, float, float]]] = {
    "sscv": (170460.5, (92.3, 0.0, -16.6573)),
    "barge": (28890.12e3 / RHO_SEAWATER, (-33.23, 55.52, -2.0018)),
}
#: Hydrodynamic database references of the stage models → shipped file names.
HYDRO_FILES: dict[str, str] = {
    "sscv_barge_multibody": "sscv_barge_multibody.nc",
    "sscv_single": "sscv_single.nc",
}
#: Database reference per stage (thesis Table 3.7: multi-body where the barge is close).
STAGE_HYDRO: dict[str, str] = {
    "free-floating": "sscv_barge_multibody", "lift-off": "sscv_barge_multibody",
    "free-hanging": "sscv_single", "set-down": "sscv_single",
}

#: Mooring/DP horizontal springs about each floating body's CoG (the thesis chose them
#: "somewhat arbitrarily", §7.4.1): k = (M + A(0.1 rad/s)) (2π/150 s)² for surge, sway
#: and yaw of the demo hulls, rounded; natural periods come out at ~150 s (tested).
SSCV_MOORING = (4.0e5, 6.5e5, 1.8e9)             # [N/m, N/m, N m/rad] surge, sway, yaw
BARGE_MOORING = (6.5e4, 5.5e4, 1.5e8)            # [N/m, N/m, N m/rad] global x, y, yaw

#: Topsides bearings: four legs under the lift points (assumed), bottom at PoI 5 height.
#: Axial stiffness of one bearing [N/m], vertical and horizontal (friction/guides): a
#: stiff grillage on a barge deck (1 cm under ~1000 t) and a jacket leg (twice that).
BARGE_BEARING_STIFFNESS = (1.0e9, 2.5e8)
JACKET_BEARING_STIFFNESS = (2.0e9, 5.0e8)

#: Linearised viscous damping of the demo SSCV in heave, roll and pitch [N s/m, N m s/rad]
#: about its CoG: 5 % of critical, ``0.05 · 2 √(C (M + A))`` with the free-floating demo
#: hull's C33 = 3.48e7 N/m, C44 = 1.12e10, C55 = 1.69e10 N m/rad and M + A at the natural
#: periods (4.36e8 kg; 4.74e11, 1.27e12 kg m²). A typical value for a semi-submersible;
#: the thesis models none, and potential damping alone leaves the resonances (heave
#: ≈ 22 s, roll ≈ 48 s, pitch ≈ 60 s) almost undamped (measured roll was far below the
#: modelled, §5.2.1).
SSCV_VISCOUS_DAMPING = {"heave": 1.23e7, "roll": 7.3e9, "pitch": 1.46e10}

#: Topsides legs and the lift point each stands under.
LEGS = {"sb_1": "sb_lp1", "sb_2": "sb_lp2", "ps_1": "ps_lp1", "ps_2": "ps_lp2"}
_DOF_INDEX = {"surge": 0, "sway": 1, "heave": 2, "roll": 3, "pitch": 4, "yaw": 5}


def _demo_rigging_plan() -> tuple[dict[str, tuple[float, float]], dict[str, tuple[float, float]],
                                  tuple[float, float]]:
    """Block, lift-point and topsides-CoG plan positions of the demo [m].

    The thesis' tables put the blocks 2 cm aft of the main-fall axles (Tables 3.2, 3.3)
    and the lift points 0.22 m inboard of the blocks (Table 3.5), so its hanging chains
    are drawn slightly off vertical. The demo hangs every chain exactly vertical: blocks
    under the axles, each crane's two lift points in the vertical plane through its
    block, symmetric about it with Table 3.5's spacing (16.76 m), and the topsides CoG
    under the blocks' mean x (its y stays −1.90 m). Moves: 2 cm in x, 0.22 m in y.
    """
    half = 0.5 * (LIFT_POINTS_XY["sb_lp1"][0] - LIFT_POINTS_XY["sb_lp2"][0])
    blocks, lps = {}, {}
    for side in ("sb", "ps"):
        x, y = BOOM_POINTS[side]["main_fall"][:2]
        blocks[side] = (x, y)
        lps[f"{side}_lp1"] = (x + half, y)
        lps[f"{side}_lp2"] = (x - half, y)
    cog = (0.5 * (blocks["sb"][0] + blocks["ps"][0]), TOPSIDES_COG_XY[1])
    return blocks, lps, cog


#: Demo plan positions [m]: blocks, lift points, topsides CoG (and grillage).
DEMO_BLOCK_XY, DEMO_LIFT_POINTS_XY, DEMO_TOPSIDES_XY = _demo_rigging_plan()


def _demo_aframe(side: str) -> tuple[float, float, float]:
    """A-frame top of one crane [m, global]: the SSCV end of its boom suspension.

    The thesis gives the suspension twice, and the two disagree: Tables 3.1-3.2's points
    (A-frame top to boom suspension point) make a line 62.1 m long acting at 75.5 m from
    the boom pin; Table 6.1 takes an arm of 44.3 m and Table 6.3 a length of 72.4 m. The
    arm sets the boom's pitch stiffness (``b² k_susp``, eq. 6.1) and so the free-hanging
    rigging modes: with Tables 3.1-3.2 they come out at 5.2 and 11.9 rad/s, with Tables
    6.1/6.3 at 3.7-3.9 and 9.5-9.8 rad/s against the ≈ 4.2 and ≈ 9.7 rad/s the thesis
    reports from its Liftdyn model (§6.2.2). Two tables and the model's reported modes
    outvote one set of points, so the demo keeps the boom's suspension point (Table 3.2)
    and places the A-frame top where the line has Table 6.3's length and Table 6.1's arm:
    in the boom's vertical plane, behind the pin. It lands 33 m lower than Table 3.1's.
    """
    hinge = np.asarray(BOOM_POINTS[side]["hinge"], dtype=float)
    r = np.asarray(BOOM_POINTS[side]["suspension"], dtype=float) - hinge
    horizontal = np.array([r[0], r[1], 0.0]) / math.hypot(r[0], r[1])
    along, up = float(r @ horizontal), float(r[2])      # the point in the boom's plane
    # The line leaves the suspension point turned by γ off the direction to the pin,
    # arm = |r| sin γ; turning towards the horizontal puts the A-frame behind the pin.
    gamma = math.asin(SUSPENSION_ARM / math.hypot(along, up))
    phi = math.atan2(-up, -along) - gamma
    top = hinge + (along + SUSPENSION_LENGTH * math.cos(phi)) * horizontal
    top[2] += up + SUSPENSION_LENGTH * math.sin(phi)
    return float(top[0]), float(top[1]), float(top[2])


#: [m] SSCV points of the demo: Table 3.1's with the A-frame tops of :func:`_demo_aframe`.
DEMO_SSCV_POINTS = {**SSCV_POINTS, "sb_aframe": _demo_aframe("sb"),
                    "ps_aframe": _demo_aframe("ps")}


def _t(tonnes: float) -> float:
    return tonnes * TONNE


def _vec(v: Sequence[float]) -> FloatArray:
    return np.asarray(v, dtype=float)


# -- bodies -------------------------------------------------------------------------------
def _viscous_damping() -> FloatArray:
    """Diagonal 6×6 viscous damping of the SSCV (:data:`SSCV_VISCOUS_DAMPING`)."""
    out = np.zeros((6, 6))
    for dof, value in SSCV_VISCOUS_DAMPING.items():
        i = _DOF_INDEX[dof]
        out[i, i] = value
    return out


def _sscv(stage: str, hydro: str) -> RigidBody:
    tab = STAGE_TABLES[stage]
    pts = {k: _vec(v) for k, v in DEMO_SSCV_POINTS.items()}
    # S4 is a fixed place on the hull (under the bridge). Table 4.2 gives it from "the
    # Thialf CoG", which moves between stages; the demo takes Table B.1's.
    pts["s4"] = _vec(STAGE_TABLES["free-floating"].sscv_cog) + _vec(S4_LOCAL)
    stiff = np.zeros((6, 6))
    stiff[0, 0], stiff[1, 1], stiff[5, 5] = SSCV_MOORING
    _, cob = DEMO_HULLS["sscv"]
    return RigidBody(
        name="sscv", kind="floating", mass=_t(tab.sscv_mass_t),
        cog=_vec((cob[0], cob[1], tab.sscv_cog[2])), radii_of_gyration=_vec(SSCV_RADII),
        points=pts, hydro=HydroLink(database=hydro, body="sscv" if hydro ==
                                    "sscv_barge_multibody" else None),
        extra_stiffness=stiff, extra_damping=_viscous_damping(),
    )


def _boom(side: str) -> RigidBody:
    psi, alpha = (math.radians(a) for a in BOOM_ORIENTATION_DEG[side])
    cog = _vec(BOOM_COG[side])
    pts = {k: _vec(v) for k, v in BOOM_POINTS[side].items()}
    if side == "sb":
        pts["s2"] = local_point_to_global(cog, local_axes(psi, alpha), S2_LOCAL,
                                          origin=pts["hinge"])
    return RigidBody(name=f"{side}_boom", mass=_t(BOOM_MASS_T), cog=cog,
                     radii_of_gyration=_vec(BOOM_RADII), orientation=(psi, alpha), points=pts)


def _block(side: str, stage: str) -> RigidBody:
    tab = STAGE_TABLES[stage]
    z = tab.sb_block_z if side == "sb" else tab.ps_block_z
    return RigidBody(name=f"{side}_block", mass=_t(BLOCK_MASS_T),
                     cog=_vec((*DEMO_BLOCK_XY[side], z)), radii_of_gyration=_vec(BLOCK_RADII))


def _topsides(stage: str) -> RigidBody:
    tab = STAGE_TABLES[stage]
    psi = math.radians(TOPSIDES_ORIENTATION_DEG[0])
    cog = _vec((*DEMO_TOPSIDES_XY, tab.topsides_cog_z))
    pts = {k: _vec((*xy, tab.lift_points_z)) for k, xy in DEMO_LIFT_POINTS_XY.items()}
    pts["grillage"] = _vec((*DEMO_TOPSIDES_XY, tab.topsides_grillage_z))
    for leg, lp in LEGS.items():
        pts[f"leg_{leg}"] = _vec((*DEMO_LIFT_POINTS_XY[lp], tab.topsides_grillage_z))
    pts["s1"] = local_point_to_global(cog, local_axes(psi, 0.0), S1_LOCAL)
    return RigidBody(name="topsides", mass=_t(TOPSIDES_MASS_T), cog=cog,
                     radii_of_gyration=_vec(TOPSIDES_RADII), orientation=(psi, 0.0),
                     points=pts)


def _barge(stage: str) -> RigidBody:
    tab = STAGE_TABLES[stage]
    assert tab.barge_cog_z is not None and tab.barge_grillage_z is not None
    psi = math.radians(BARGE_ORIENTATION_DEG[0])
    # the grillage is under the topsides (Table 3.4 PoI 1 = Table 3.5 PoI 5 in plan)
    pts = {"deck_grillage": _vec((*DEMO_TOPSIDES_XY, tab.barge_grillage_z))}
    for leg, lp in LEGS.items():
        pts[f"bearing_{leg}"] = _vec((*DEMO_LIFT_POINTS_XY[lp], tab.barge_grillage_z))
    stiff = np.zeros((6, 6))
    stiff[0, 0], stiff[1, 1], stiff[5, 5] = BARGE_MOORING
    _, cob = DEMO_HULLS["barge"]
    return RigidBody(name="barge", kind="floating", mass=_t(BARGE_MASS_T),
                     cog=_vec((cob[0], cob[1], tab.barge_cog_z)),
                     radii_of_gyration=_vec(BARGE_RADII), orientation=(psi, 0.0), points=pts,
                     hydro=HydroLink(database="sscv_barge_multibody", body="barge"),
                     extra_stiffness=stiff)


# -- connectors ---------------------------------------------------------------------------
def _rope(spec: tuple[float, int], e: float) -> RopeSpec:
    return RopeSpec(diameter=spec[0], parts=spec[1], youngs_modulus=e)


def _crane_connectors(side: str, stage: str, e: float, zeta: float) -> list[Connector]:
    """Boom suspension, main hoist and the two grommets of one crane (Table 3.6)."""
    conns = [
        Connector(f"{side}_suspension", Attachment("sscv", f"{side}_aframe"),
                  Attachment(f"{side}_boom", "suspension"), rope=_rope(SUSPENSION_ROPE, e),
                  damping_fraction_critical=zeta),
        Connector(f"{side}_hoist", Attachment(f"{side}_boom", "main_fall"),
                  Attachment(f"{side}_block"), rope=_rope(HOIST_ROPE, e),
                  damping_fraction_critical=zeta),
    ]
    fixed = (SB_HOOK_LOAD_T if side == "sb" else PS_HOOK_LOAD_T).get(stage)
    pretension = None
    if fixed is not None:
        # Lift-off and set-down: the measured mean hook load (net of the block) is the
        # vertical resultant of the crane's two grommets, which hang symmetrically in
        # the vertical plane through the block: T = L g / (2 cos θ).
        tab = STAGE_TABLES[stage]
        rise = (tab.sb_block_z if side == "sb" else tab.ps_block_z) - tab.lift_points_z
        half = DEMO_LIFT_POINTS_XY[f"{side}_lp1"][0] - DEMO_BLOCK_XY[side][0]
        pretension = _t(fixed) * G / (2.0 * rise / math.hypot(rise, half))
    for i in (1, 2):
        conns.append(Connector(
            f"{side}_grommet_{i}", Attachment("topsides", f"{side}_lp{i}"),
            Attachment(f"{side}_block"), rope=_rope(GROMMET_ROPE[side], e),
            damping_fraction_critical=zeta, pretension=pretension,
            slack=stage == "free-floating"))
    return conns


def _bearings(stage: str, zeta: float) -> list[Connector]:
    """Topsides legs on the barge grillage (lift-off) or on the jacket (set-down).

    One vertical bearing per leg (compression, no pendulum stiffness) and two horizontal
    springs (friction on the grillage; stabbing guides on the jacket).
    """
    on_barge = stage == "lift-off"
    k_v, k_h = BARGE_BEARING_STIFFNESS if on_barge else JACKET_BEARING_STIFFNESS
    tab = STAGE_TABLES[stage]
    out = []
    for leg, lp in LEGS.items():
        top = _vec((*DEMO_LIFT_POINTS_XY[lp], tab.topsides_grillage_z))
        if on_barge:
            support: Attachment = Attachment("barge", f"bearing_{leg}")
        else:
            # the jacket is rigid and fixed: a bearing 1 m below the leg (only the
            # direction of the line matters, its stiffness is given).
            support = Attachment(None, top - _vec((0.0, 0.0, 1.0)))
        name = "barge" if on_barge else "jacket"
        out.append(Connector(f"{name}_bearing_{leg}", Attachment("topsides", f"leg_{leg}"),
                             support, stiffness=k_v, damping_fraction_critical=zeta,
                             geometric_stiffness=False))
        for axis, step in (("x", (1.0, 0.0, 0.0)), ("y", (0.0, 1.0, 0.0))):
            other = top + _vec(step)
            far: Attachment = (Attachment("barge", other) if on_barge
                               else Attachment(None, other))
            out.append(Connector(f"{name}_guide_{leg}_{axis}",
                                 Attachment("topsides", f"leg_{leg}"), far, stiffness=k_h,
                                 damping_fraction_critical=zeta, geometric_stiffness=False))
    return out


#: Tugger lines holding the hanging topsides (thesis §7.4.4: tugger winches restrain the
#: lift object's horizontal motions relative to the vessel; the thesis' Liftdyn models left
#: them out and over-predicted the pendulum motions). Demo choice, not from the thesis:
#: one line per leg to the SSCV's stern deck, at the leg's height, 15 m outboard and 25 m
#: forward. Tugger winches run in constant-tension mode, so their lines are soft (axial
#: stiffness N/m) but render against friction, which damps (N s/m): together they damp the
#: ~0.35 rad/s pendulum modes by ~10-20 % of critical without holding the topsides rigidly.
TUGGER_STIFFNESS = 1.0e4
TUGGER_DAMPING = 2.0e5
TUGGER_OFFSET_M = (25.0, 15.0)


def _tuggers(stage: str) -> list[Connector]:
    """Horizontal tugger lines from the topsides legs to the SSCV (free-hanging only)."""
    tab = STAGE_TABLES[stage]
    out = []
    for leg, lp in LEGS.items():
        x, y = DEMO_LIFT_POINTS_XY[lp]
        dx, dy = TUGGER_OFFSET_M
        deck = _vec((x + dx, y + math.copysign(dy, y), tab.topsides_grillage_z))
        out.append(Connector(f"tugger_{leg}", Attachment("topsides", f"leg_{leg}"),
                             Attachment("sscv", deck), stiffness=TUGGER_STIFFNESS,
                             damping=TUGGER_DAMPING, geometric_stiffness=False))
    return out


# -- responses ----------------------------------------------------------------------------
DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")


def _responses(stage: str) -> list[Response]:
    r: list[Response] = [Response(f"sscv_{d}", "dof", body="sscv", dof=d) for d in DOFS]
    for side in ("sb", "ps"):
        r.append(Response(f"hook_load_{side}", "hook_load", connectors=(f"{side}_hoist",),
                          include_static=True))
        r += [Response(f"{side}_block_{d}", "dof", body=f"{side}_block", dof=d)
              for d in ("surge", "sway", "heave")]
        r.append(Response(f"{side}_main_fall_heave", "point_motion", body=f"{side}_boom",
                          point="main_fall", axis="z"))
        r.append(Response(f"{side}_suspension_tension", "connector_tension",
                          connectors=(f"{side}_suspension",), include_static=True))
        if stage != "free-floating":
            r += [Response(f"{side}_grommet_{i}_tension", "connector_tension",
                           connectors=(f"{side}_grommet_{i}",), include_static=True)
                  for i in (1, 2)]
        else:
            # hook-on: vertical motion of the block relative to the (slack) grommets'
            # lift point, i.e. how far the slack is taken up.
            r += [Response(f"{side}_block_lp{i}_relative_heave", "relative_motion",
                           body="topsides", point=f"{side}_lp{i}", body_b=f"{side}_block",
                           point_b="cog", axis="z") for i in (1, 2)]
    r += [Response(f"topsides_{d}", "dof", body="topsides", dof=d) for d in DOFS]
    for body, point, label in (("topsides", "s1", "s1"), ("sb_boom", "s2", "s2"),
                               ("sscv", "s4", "s4")):
        r += [Response(f"{label}_{ax}", "point_motion", body=body, point=point, axis=ax)
              for ax in ("x", "y", "z")]
        r.append(Response(f"{label}_local_heave_acceleration", "point_motion", body=body,
                          point=point, axis="z", frame="local", quantity="acceleration"))
    r.append(Response("topsides_s1_vertical_acceleration", "point_motion", body="topsides",
                      point="s1", axis="z", quantity="acceleration"))
    if stage in ("free-floating", "lift-off"):
        r += [Response(f"barge_{d}", "dof", body="barge", dof=d) for d in DOFS]
    if stage == "lift-off":
        names = tuple(f"barge_bearing_{leg}" for leg in LEGS)
        r.append(Response("barge_bearing_total", "hook_load", connectors=names,
                          include_static=True))
        r += [Response(f"{n}_force", "connector_tension", connectors=(n,), include_static=True)
              for n in names]
    if stage == "free-hanging":
        # approach over the jacket: the legs' height above their set-down position
        # (the jacket top of Table B.4, 4 m below; the jacket does not move).
        jacket_z = STAGE_TABLES["set-down"].topsides_grillage_z
        r += [Response(f"leg_{leg}_jacket_relative_heave", "relative_motion", body="topsides",
                       point=f"leg_{leg}", body_b=None,
                       point_b=_vec((*DEMO_LIFT_POINTS_XY[lp], jacket_z)), axis="z")
              for leg, lp in LEGS.items()]
    if stage == "set-down":
        names = tuple(f"jacket_bearing_{leg}" for leg in LEGS)
        r.append(Response("jacket_bearing_total", "hook_load", connectors=names,
                          include_static=True))
        r += [Response(f"{n}_force", "connector_tension", connectors=(n,), include_static=True)
              for n in names]
        tab = STAGE_TABLES["set-down"]
        r += [Response(f"leg_{leg}_jacket_relative_heave", "relative_motion", body="topsides",
                       point=f"leg_{leg}", body_b=None,
                       point_b=_vec((*DEMO_LIFT_POINTS_XY[lp], tab.topsides_grillage_z)),
                       axis="z")
              for leg, lp in LEGS.items()]
    return r


# -- static balance of the floating bodies ---------------------------------------------------
@dataclass(frozen=True)
class FloatingBalance:
    """Mass and CoG that put a floating body in equilibrium with its buoyancy.

    Attributes
    ----------
    body : name.
    mass : [kg] ``(ρgV + F_z) / g`` with ``F_z`` the vertical static load on the body.
    cog : (3,) [m] x, y from the moment balance about the centre of buoyancy; z as given.
    load_force : (3,) [N] resultant static connector and hinge force on the body.
    load_moment : (3,) [N m] their moment about the centre of buoyancy.
    """

    body: str
    mass: float
    cog: FloatArray
    load_force: FloatArray
    load_moment: FloatArray


def static_loads(model: StageModel, statics: StaticSolution, body: str,
                 about: npt.ArrayLike) -> tuple[FloatArray, FloatArray]:
    """Resultant force [N] and moment [N m] about ``about`` of the static connector
    tensions and hinge reactions acting on ``body``."""
    centre = np.asarray(about, dtype=float)
    force = np.zeros(3)
    moment = np.zeros(3)
    for c in model.connectors:
        if c.slack:
            continue
        geo = connector_geometry(model, c)
        t = statics.tensions[c.name]
        for end, point, sign in ((c.a, geo.point_a, 1.0), (c.b, geo.point_b, -1.0)):
            if end.body == body:
                f = sign * t * geo.e  # a tension pulls each end towards the other
                force += f
                moment += np.cross(point - centre, f)
    for h in model.hinges:
        hp = model.hinge_point(h)
        fa = statics.hinge_forces.get(h.name, np.zeros(3))
        ma = statics.hinge_moments.get(h.name, np.zeros(3))
        for name, sign in ((h.body_a, 1.0), (h.body_b, -1.0)):
            if name == body:
                force += sign * fa
                moment += np.cross(hp - centre, sign * fa) + sign * ma
    return force, moment


def balance_floating_bodies(model: StageModel, hulls: Mapping[str, tuple[float, Sequence[float]]],
                            *, rho: float = RHO_SEAWATER,
                            statics: StaticSolution | None = None) -> list[FloatingBalance]:
    """Mass and CoG (x, y) of each floating body in equilibrium with its hull's buoyancy.

    The static loads of the free bodies on the floating ones do not depend on the
    floating bodies' own mass or CoG (they are held in statics), so one static solution
    gives the ballast condition directly: vertical ``ρgV − M g + F_z = 0`` and, about the
    centre of buoyancy B, ``M_load + (G − B) × (−M g e_z) = 0`` for the x and y moments
    (the generalisation of thesis eqs. 3.2–3.3 to every load a body carries).

    Parameters
    ----------
    model : the stage model (floating bodies at any provisional mass and CoG).
    hulls : per floating body name, (displaced volume [m³], centre of buoyancy (3,) [m]).
    rho : [kg/m³] water density of the hydrodynamic data.
    """
    st = statics if statics is not None else solve_statics(model)
    g = model.gravity
    out = []
    for body in model.bodies:
        if body.kind != "floating":
            continue
        if body.name not in hulls:
            raise ModelError(f"bodies[{body.name!r}]: no hull volume and centre of buoyancy "
                             "given for the balance")
        volume, cob = hulls[body.name]
        b = np.asarray(cob, dtype=float)
        force, moment = static_loads(model, st, body.name, b)
        mass = (rho * g * volume + force[2]) / g
        if not mass > 0:
            raise ModelError(f"bodies[{body.name!r}]: its loads exceed its buoyancy")
        w = mass * g
        cog = np.array([b[0] - moment[1] / w, b[1] + moment[0] / w, body.cog[2]])
        out.append(FloatingBalance(body.name, float(mass), cog, force, moment))
    return out


# -- stage models --------------------------------------------------------------------------
def build_stage_model(stage: str, *, youngs_modulus: float = YOUNGS_MODULUS,
                      damping_fraction: float = DAMPING_FRACTION) -> StageModel:
    """The demo stage model of one lift stage (thesis Tables 3.1–3.6, appendix B).

    Parameters
    ----------
    stage : one of :data:`STAGES`.
    youngs_modulus : [Pa] of all ropes and grommets (thesis default 70 GPa, §3.3.3).
    damping_fraction : [-] connector damping as a fraction of critical (1.5 %).
    """
    if stage not in STAGES:
        raise ModelError(f"stage: must be one of {STAGES}, got {stage!r}")
    hydro = STAGE_HYDRO[stage]
    bodies = [_sscv(stage, hydro), _boom("sb"), _boom("ps"), _block("sb", stage),
              _block("ps", stage), _topsides(stage)]
    if stage in ("free-floating", "lift-off"):
        bodies.append(_barge(stage))
    conns = (_crane_connectors("sb", stage, youngs_modulus, damping_fraction)
             + _crane_connectors("ps", stage, youngs_modulus, damping_fraction))
    if stage in ("lift-off", "set-down"):
        conns += _bearings(stage, damping_fraction)
    if stage == "free-hanging":
        conns += _tuggers(stage)
    hinges = []
    for side in ("sb", "ps"):
        boom = next(b for b in bodies if b.name == f"{side}_boom")
        pin = boom.rotation[:, 1]  # the boom's local y axis: horizontal, across the boom
        hinges.append(Hinge.revolute(f"{side}_boom_pin", f"{side}_boom", "sscv", "hinge", pin))
    if stage == "free-floating":
        # seafastening: the topsides moves with the barge until it is cut (§1.2.3)
        hinges.append(Hinge.rigid("seafastening", "topsides", "barge", "grillage"))
    description = (f"Demo {stage} stage of the thesis lift (Hartmans 2016, Tables 3.1-3.6, "
                   f"{STAGE_TABLES[stage].table}); generic demo hulls, computed hydrodynamics "
                   f"({HYDRO_FILES[hydro]}); built by liftcast.demo.thesis_lift")
    model = StageModel(name=f"demo-{stage}", bodies=tuple(bodies), connectors=tuple(conns),
                       hinges=tuple(hinges), responses=tuple(_responses(stage)),
                       water_depth=WATER_DEPTH, description=description)
    # Ballast the floating bodies to equilibrium with the stage's static loads.
    statics = solve_statics(model)
    balanced = {b.body: b for b in balance_floating_bodies(model, DEMO_HULLS,
                                                           statics=statics)}
    new_bodies = []
    for body in model.bodies:
        if body.name in balanced:
            fb = balanced[body.name]
            body = replace(body, mass=fb.mass, cog=fb.cog, points=dict(body.points))
            LOG.debug("stage %s: %s ballasted to %.1f t at %s m", stage, body.name,
                      fb.mass / TONNE, np.round(fb.cog, 3).tolist())
        new_bodies.append(body)
    return replace(model, bodies=tuple(new_bodies))


def build_all_stage_models(**kwargs: Any) -> dict[str, StageModel]:
    """The four demo stage models by stage name (keyword arguments as
    :func:`build_stage_model`)."""
    return {stage: build_stage_model(stage, **kwargs) for stage in STAGES}


def model_name(stage: str) -> str:
    """Stored name and file stem of a stage's demo model (``demo-lift-off``)."""
    return f"demo-{stage}"


# =======================================================================================
# The demo operation
# =======================================================================================
#: Planned durations and contingencies [h] (free-hanging includes the transit to the
#: jacket); contingency 50 % of each stage, a planning assumption.
STAGE_DURATIONS_H: dict[str, tuple[float, float]] = {
    "free-floating": (2.0, 1.0), "lift-off": (1.0, 0.5), "free-hanging": (4.0, 2.0),
    "set-down": (1.0, 0.5),
}
#: [deg] allowed vessel headings (nautical, clockwise from the first to the second).
#: Lift-off happens in open water with the SSCV on DP and the barge moored at its stern:
#: any heading (the search picks the best). For the transit's end and the set-down the
#: SSCV must present its stern to the jacket face: the demo jacket allows headings within
#: ±45° of 210° (the swell of the demo site comes from the SSW, ≈ 200°).
HEADING_RANGE_DEG: dict[str, tuple[float, float]] = {
    "free-floating": (0.0, 359.9), "lift-off": (0.0, 359.9),
    "free-hanging": (165.0, 255.0), "set-down": (165.0, 255.0),
}
#: Dynamic amplification factor the rigging is designed for (DNV-ST-N001 16.2.5: 1.10
#: for offshore lifts above 2,500 t): hook load and grommet tension limits are this
#: times their free-hanging static values.
RIGGING_DAF = 1.10
#: Slack-sling margin: the lowest dynamic grommet tension stays above this fraction of
#: its static tension (DNV-RP-H103 §4.7: snap loads are avoided if slings never go slack).
SLACK_MARGIN = 0.10
#: [rad] SSCV dynamic roll and pitch amplitude limit (crane operating limit, assumption).
SSCV_ANGLE_LIMIT = math.radians(1.0)
#: [m] relative vertical motion block vs lift point before the grommets are tensioned
#: (the slack left in the grommets, assumption).
HOOK_ON_RELATIVE_LIMIT = 1.0
#: [m] topsides horizontal excursion while free-hanging (clearance to the boom and the
#: jacket guides; tuggers are not modelled, thesis §7.4.3).
TOPSIDES_EXCURSION_LIMIT = 2.0
#: [m/s²] topsides vertical acceleration at S1 (0.05 g: sea-fastening-free equipment).
TOPSIDES_ACCELERATION_LIMIT = 0.05 * G
#: [m] vertical motion of the legs relative to the jacket on the final approach
#: (guide cones / bumpers accept about this much).
APPROACH_RELATIVE_LIMIT = 1.0


def _criterion(response: str, kind: str, limit: float, static: float = 0.0) -> dict[str, Any]:
    return {"response": response, "kind": kind, "limit": float(limit), "static": float(static),
            "exceedance_probability": None}


def demo_operation(models: Mapping[str, StageModel] | None = None) -> dict[str, Any]:
    """The demo operation as an ``OperationCreate`` document (``liftcast.api.schemas``)
    plus a ``rationale`` entry per criterion.

    Static values (mean hook loads, grommet and bearing forces) come from the stage
    models' statics, so the criteria stay consistent with the shipped models.
    """
    models = dict(models) if models is not None else build_all_stage_models()
    statics = {s: solve_statics(models[s]) for s in STAGES}
    fh = statics["free-hanging"].tensions
    stages: list[dict[str, Any]] = []
    rationale: dict[str, str] = {}
    for k, stage in enumerate(STAGES):
        st = statics[stage].tensions
        crit: list[dict[str, Any]] = []

        def add(c: dict[str, Any], why: str, stage: str = stage,
                crit: list[dict[str, Any]] = crit) -> None:
            crit.append(c)
            rationale[f"{stage}: {c['response']} {c['kind']}"] = why

        for name in ("sscv_roll", "sscv_pitch"):
            add(_criterion(name, "abs", SSCV_ANGLE_LIMIT),
                "crane operating limit on dynamic heel/trim of the SSCV: 1 deg (assumption)")
        for side in ("sb", "ps"):
            hoist = f"{side}_hoist"
            if stage == "free-floating":
                for i in (1, 2):
                    add(_criterion(f"{side}_block_lp{i}_relative_heave", "abs",
                                   HOOK_ON_RELATIVE_LIMIT),
                        "slack grommets: relative heave of block and lift point within the "
                        "slack left in the grommets (1 m), else a grommet snatches before "
                        "it is tensioned. (The blocks' pendulum swing is not a criterion: "
                        "the model has it undamped, the slack grommets damp it, §5.2.1.)")
                continue
            if stage == "lift-off":
                add(_criterion(f"hook_load_{side}", "max", CRANE_CAPACITY_T * TONNE * G,
                               st[hoist]),
                    f"crane capacity {CRANE_CAPACITY_T:.0f} t (Table 1.1). The rigging's "
                    "DAF limit is not applied while the barge still carries the topsides: "
                    "the bearing criterion keeps the hook loads below the topsides weight")
            else:
                add(_criterion(f"hook_load_{side}", "max", RIGGING_DAF * fh[hoist],
                               st[hoist]),
                    f"rigging design load: DAF {RIGGING_DAF} x the free-hanging static hook "
                    f"load ({fh[hoist] / G / TONNE:.0f} t incl. block; DNV-ST-N001); the "
                    f"crane capacity, {CRANE_CAPACITY_T:.0f} t (Table 1.1), does not govern")
            for i in (1, 2):
                g_name = f"{side}_grommet_{i}"
                add(_criterion(f"{g_name}_tension", "min", SLACK_MARGIN * st[g_name],
                               st[g_name]),
                    f"slack-sling margin: lowest tension >= {SLACK_MARGIN:.0%} of static "
                    "(no snap loads)")
        if stage == "lift-off":
            total = sum(st[f"barge_bearing_{leg}"] for leg in LEGS)
            add(_criterion("barge_bearing_total", "max", 0.0, total),
                "no bumping: the topsides stays on the grillage (bearing force remains "
                "compressive) until the final quick hoist (§1.2.3)")
        if stage == "set-down":
            total = sum(st[f"jacket_bearing_{leg}"] for leg in LEGS)
            add(_criterion("jacket_bearing_total", "max", 0.0, total),
                "the dynamic hook load must not lift the topsides off the jacket again "
                "(thesis §1.2.3): the bearing force stays compressive")
        if stage == "free-hanging":
            for name in ("topsides_surge", "topsides_sway"):
                add(_criterion(name, "abs", TOPSIDES_EXCURSION_LIMIT),
                    "pendulum excursion of the hanging topsides: clearance to the booms and "
                    "the jacket guides (tugger lines restrain and damp it, §7.4.4)")
            add(_criterion("topsides_s1_vertical_acceleration", "abs",
                           TOPSIDES_ACCELERATION_LIMIT),
                "vertical acceleration of the topsides deck (S1) <= 0.05 g (equipment)")
            for leg in LEGS:
                add(_criterion(f"leg_{leg}_jacket_relative_heave", "abs",
                               APPROACH_RELATIVE_LIMIT),
                    "final approach: vertical motion of each leg relative to its jacket "
                    "receptacle within what the guide cones accept")
        dur, cont = STAGE_DURATIONS_H[stage]
        stages.append({
            "name": stage, "stage_model": model_name(stage), "stage_model_version": None,
            "duration_h": dur, "contingency_h": cont, "heading_deg": None,
            "heading_range_deg": list(HEADING_RANGE_DEG[stage]),
            # after lift-off the SSCV may re-head for the transit and the set-down
            "heading_per_stage": k == 2,
            "criteria": crit,
        })
    return {
        "name": "demo",
        "description": ("Demo tandem lift of a 5,300 t topsides from a barge onto a jacket "
                        "after Hartmans (2016); four stages; limits and their rationale in "
                        "'rationale' and docs/formats.md (Demo lift)."),
        "alpha_table": "dnv-os-h101-2011",
        "stages": stages,
        "rationale": rationale,
    }


__all__ = [
    "DEMO_HULLS", "HYDRO_FILES", "STAGES", "STAGE_HYDRO", "STAGE_TABLES", "FloatingBalance",
    "StageTable", "balance_floating_bodies", "build_all_stage_models", "build_stage_model",
    "demo_operation", "model_name", "static_loads",
]

"""The hidden-effect record set: simulated lift records whose discrepancy is known.

Each :class:`Scenario` runs the independent time-domain simulator
(``tests/sim/crane_sim.py``) with a fixed seed and one hidden effect (or none), records
the sensors as a :class:`~liftcast.core.records.LiftRecord` and pairs it with the
*nominal* frequency-domain model (``tests/sim/model_from_sim.py`` of the nominal
system, never containing the hidden effect). The calibration must find the effect.

Systems:

- ``thesis`` — the SB crane of the thesis free-hanging (3000 t topsides, 186 t block,
  44.4 m hoist of 100 GPa, two 23.4 m grommets at 21°; thesis §6.3.1, eqs. 6.14–6.16);
  ``lift-off`` adds a stiff barge-deck support carrying half the topsides' weight;
- ``soft`` — a deep-water lowering: a 400 t module on 800 m of wire (100 GPa,
  0.0105 m²), whose bounce mode (≈ 1.7 rad/s) lies in the wave band, so connector
  damping and stiffness are visible in free-hanging (with the thesis rig they are not:
  its bounce mode is at ≈ 7 rad/s).

Records are 20 min at 5 Hz with declared white sensor noise. A simulation takes a
couple of seconds; results are cached on disk (keyed by the scenario and the source
of the simulator) so repeated test sessions skip them.
"""

from __future__ import annotations

import hashlib
import math
import pickle
import tempfile
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
from tests.sim import crane_sim
from tests.sim.crane_sim import (
    DeckSupport,
    HiddenEffects,
    LiftSystem,
    LoadCell,
    Sensor,
    Tugger,
    WaveComponents,
    analytic_vessel_rao,
    jonswap,
    simulate,
    thesis_sb_free_hanging,
    with_extra_damping,
    with_reduced_restoring,
)
from tests.sim.model_from_sim import model_from_sim, rao_table, record_from_sim, sim_wave_spectrum

from liftcast.core.model import StageModel
from liftcast.core.records import LiftRecord

DURATION_S = 1200.0
RATE_HZ = 5.0
DT_S = 0.05
HEADING_DEG = 30.0
OMEGA_TABLE = np.arange(0.05, 3.0001, 0.01)
BETA_TABLE = np.deg2rad(np.arange(0.0, 360.0, 15.0))
CACHE = Path(tempfile.gettempdir()) / "liftcast-calibration-sim"


@dataclass(frozen=True)
class Scenario:
    """One simulated record with a known hidden effect.

    Attributes
    ----------
    name : identifier.
    effect : the hidden effect's library name (``"none"`` for controls).
    system : ``"thesis"`` or ``"soft"``.
    stage : ``"free-hanging"`` or ``"lift-off"``.
    hs, tp : [m], [s] JONSWAP sea state; beta_deg : vessel-relative propagation
        direction (180 = head seas); spreading_s : cos-2s spreading (None: long-crested).
    seed : wave and noise seed.
    hidden : keyword arguments of :class:`~tests.sim.crane_sim.HiddenEffects` (a vessel
        RAO modifier is given by ``vessel_damping``).
    vessel_damping : ``(dof, natural period s, ζ₀, ζ_extra)`` hidden extra vessel damping.
    vessel_restoring : ``(dof, natural period s, ζ, fraction)`` hidden loss of a vessel
        dof's restoring (free surfaces).
    roll : ``(T_n, ζ)`` of the vessel's roll resonance.
    truth : expected fitted values (parameter name → value) for the assertions.
    variant : expected variant (sensor, connector group, ``body.dof``, direction) or "".
    affected : channels whose gap must fall.
    gap_metric : ``"gap"`` (the comparison's auto-spectral gap) or ``"phase_gap_rad"``
        (cross-spectral phase: a clock offset changes nothing else).
    may_be_undecidable : effects an honest "undecidable" may name together with the truth.
    """

    name: str
    effect: str
    system: str = "thesis"
    stage: str = "free-hanging"
    hs: float = 2.0
    tp: float = 10.0
    beta_deg: float = 165.0
    spreading_s: float | None = None
    seed: int = 1
    hidden: dict[str, Any] = field(default_factory=dict)
    vessel_damping: tuple[int, float, float, float] | None = None
    vessel_restoring: tuple[int, float, float, float] | None = None
    roll: tuple[float, float] = (40.0, 0.05)
    truth: dict[str, float] = field(default_factory=dict)
    variant: str = ""
    affected: tuple[str, ...] = ()
    gap_metric: str = "gap"
    may_be_undecidable: tuple[str, ...] = ()


# -- systems ----------------------------------------------------------------------------
def _c_crit(k: float, m: float) -> float:
    return 2.0 * math.sqrt(k * m)


def swing_dampers(cog: tuple[float, float, float], damping: float) -> tuple[Tugger, ...]:
    """Horizontal dampers (no stiffness) on the load: without any, the pendulum swing
    started by the wave ramp-in would never decay, and its second-order vertical motion
    would swamp the linear response the frequency-domain model describes."""
    return tuple(Tugger(f"swing_damper_{a}", cog, d, 0.0, damping)
                 for a, d in (("x", (1.0, 0.0, 0.0)), ("y", (0.0, 1.0, 0.0))))


def thesis_system(stage: str) -> LiftSystem:
    """The thesis SB crane, free-hanging or in lift-off (half the weight on the deck)."""
    base = thesis_sb_free_hanging()
    # 1.5 % of critical in hoist and grommets (thesis eq. 6.17), so the nominal model is
    # not undamped at its (high-frequency) bounce mode.
    k_h = base.ea_hoist / 44.4
    c_h = 0.015 * _c_crit(k_h, base.load_mass + base.block_mass)
    # ~10 % of critical on the ≈ 0.35 rad/s pendulum swing.
    system = replace(base, hoist_damping=c_h, tuggers=swing_dampers(base.load_cog, 2.2e5))
    if stage == "lift-off":
        cog = np.asarray(base.load_cog)
        support = DeckSupport(load_point=(cog[0], cog[1], cog[2] - 10.0), stiffness=1e8,
                              weight_fraction=0.5, damping=2e6,
                              barge_origin=(cog[0], cog[1], 0.0))
        system = replace(system, support=support)
    return system


def soft_system() -> LiftSystem:
    """Deep-water lowering: 400 t on 800 m of 100 GPa wire (0.0105 m²), bounce ≈ 1.7 rad/s."""
    tip = np.array([-33.25, -12.72, 123.92])
    l_h, l_g, alpha = 800.0, 10.0, math.radians(30.0)
    block = tip - np.array([0.0, 0.0, l_h])
    lifts = [block + l_g * np.array([s * math.sin(alpha), 0.0, -math.cos(alpha)])
             for s in (1.0, -1.0)]
    cog = block - np.array([0.0, 0.0, l_g * math.cos(alpha) + 3.0])
    ea_h = 100e9 * 0.0105
    m_load, m_block = 4.0e5, 2.0e4
    c_h = 0.02 * _c_crit(ea_h / l_h, m_load + m_block)
    return LiftSystem(tip_point=tuple(tip), block_point=tuple(block), load_cog=tuple(cog),
                      lift_points=[tuple(p) for p in lifts], block_mass=m_block,
                      load_mass=m_load, ea_hoist=ea_h, ea_grommets=2.0e9, hoist_damping=c_h,
                      hoist_length=l_h, grommet_lengths=[l_g, l_g],
                      tuggers=swing_dampers(tuple(cog), 1.0e4))


def system_of(sc: Scenario) -> LiftSystem:
    return soft_system() if sc.system == "soft" else thesis_system(sc.stage)


def vessel_rao_fn(sc: Scenario) -> crane_sim.RAOFunction:
    att = 4.0 if sc.system == "soft" else 10.0
    # Scales after an SSCV (Thialf-like: pitch ≈ 0.1–0.2 deg/m at wave periods).
    return analytic_vessel_rao(heave=(20.0, 0.1), roll=sc.roll, pitch=(30.0, 0.08),
                               surge_scale=0.3, sway_scale=0.3, roll_scale=0.15,
                               pitch_scale=0.1, attenuation_depth=att, centre=(60.0, 0.0))


def barge_rao_fn() -> crane_sim.RAOFunction:
    """A large transport barge moored alongside: it heaves with a fraction of the wave."""
    return analytic_vessel_rao(heave=(5.0, 0.3), roll=(9.0, 0.1), pitch=(8.0, 0.12),
                               attenuation_depth=6.0, centre=(-33.25, -12.72),
                               surge_scale=0.2, sway_scale=0.2, heave_scale=0.3,
                               roll_scale=0.2, pitch_scale=0.2)


def sensors_of(sc: Scenario, system: LiftSystem) -> list[Sensor]:
    out = [
        Sensor("tip", "displacement", "tip", point=system.tip_point, rate_hz=RATE_HZ,
               noise_std=0.002),
        Sensor("load", "displacement", "load", point=system.load_cog, rate_hz=RATE_HZ,
               noise_std=0.002),
        Sensor("hook", "hook_load", "hoist", rate_hz=RATE_HZ, noise_std=2.0),
        Sensor("mru", "rotation", "vessel", point=(40.0, 0.0, 10.0), axes="xy",
               rate_hz=RATE_HZ, noise_std=2e-5),
    ]
    if system.support is not None:
        p = system.support.load_point
        out.append(Sensor("barge", "displacement", "barge", point=(p[0], p[1], 0.0), axes="z",
                          rate_hz=RATE_HZ, noise_std=0.002))
    return out


def hidden_effects(sc: Scenario) -> HiddenEffects:
    kw = dict(sc.hidden)
    if "load_cell" in kw and isinstance(kw["load_cell"], dict):
        kw["load_cell"] = LoadCell(**kw["load_cell"])
    if "tuggers" in kw:
        kw["tuggers"] = tuple(Tugger(**t) for t in kw["tuggers"])
    if sc.vessel_damping is not None:
        dof, period, z0, zx = sc.vessel_damping

        def modifier(rao: crane_sim.RAOFunction) -> crane_sim.RAOFunction:
            return with_extra_damping(rao, dof=dof, natural_period=period, zeta_base=z0,
                                      zeta_extra=zx)

        kw["vessel_rao_modifier"] = modifier
    if sc.vessel_restoring is not None:
        dof_r, period_r, zeta_r, frac = sc.vessel_restoring

        def reduced(rao: crane_sim.RAOFunction) -> crane_sim.RAOFunction:
            return with_reduced_restoring(rao, dof=dof_r, natural_period=period_r,
                                          zeta=zeta_r, fraction=frac)

        kw["vessel_rao_modifier"] = reduced
    return HiddenEffects(**kw)


# -- generation -------------------------------------------------------------------------
def _source_hash() -> str:
    h = hashlib.sha256()
    for mod in ("crane_sim.py", "model_from_sim.py"):
        h.update((Path(crane_sim.__file__).parent / mod).read_bytes())
    h.update(Path(__file__).read_bytes())
    return h.hexdigest()[:16]


def _simulate(sc: Scenario) -> dict[str, Any]:
    system = system_of(sc)
    w = np.linspace(0.05, 3.0, 600)
    s = jonswap(w, hs=sc.hs, tp=sc.tp)
    waves = WaveComponents.from_spectrum(w, s, seed=sc.seed, n_components=300,
                                         mean_beta=math.radians(sc.beta_deg),
                                         spreading_s=sc.spreading_s)
    v_rao = rao_table(vessel_rao_fn(sc), OMEGA_TABLE, BETA_TABLE)
    b_rao = rao_table(barge_rao_fn(), OMEGA_TABLE, BETA_TABLE) if system.support else None
    sensors = sensors_of(sc, system)
    sim = simulate(system, waves, v_rao, sensors, duration=DURATION_S, dt=DT_S,
                   effects=hidden_effects(sc), barge_rao=b_rao, warmup=200.0,
                   noise_seed=sc.seed + 1000)
    keep = {k: sim.truth[k] for k in ("static", "dof_layout", "channels")}
    return {"channels": sim.channels, "truth": keep, "omega": w, "density": s}


def simulated(sc: Scenario, *, cache: bool = True) -> dict[str, Any]:
    """The scenario's simulator output (cached on disk)."""
    key = hashlib.sha256(repr(sc).encode() + _source_hash().encode()).hexdigest()[:24]
    path = CACHE / f"{sc.name}-{key}.pkl"
    if cache and path.exists():
        try:
            with path.open("rb") as fh:
                return pickle.load(fh)
        except (OSError, pickle.UnpicklingError, EOFError):
            pass
    out = _simulate(sc)
    if cache:
        CACHE.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(".tmp")
        with tmp.open("wb") as fh:
            pickle.dump(out, fh)
        tmp.replace(path)
    return out


def build(sc: Scenario) -> tuple[LiftRecord, StageModel]:
    """The scenario's lift record and the nominal stage model."""
    system = system_of(sc)
    out = simulated(sc)
    sim = crane_sim.SimRecord(channels=out["channels"], truth=out["truth"])
    spec = sim_wave_spectrum(out["omega"], out["density"], heading_deg=HEADING_DEG,
                             mean_beta=math.radians(sc.beta_deg), spreading_s=sc.spreading_s)
    record = record_from_sim(sim, sensors_of(sc, system), system, wave_spectrum=spec,
                             heading_deg=HEADING_DEG, name=sc.name, stage=sc.stage)
    v_rao = rao_table(vessel_rao_fn(sc), OMEGA_TABLE, BETA_TABLE)
    b_rao = rao_table(barge_rao_fn(), OMEGA_TABLE, BETA_TABLE) if system.support else None
    model = model_from_sim(system, v_rao, barge_rao=b_rao, name=f"{sc.name} nominal")
    return record, model


# -- the set ----------------------------------------------------------------------------
_COG = tuple(float(x) for x in thesis_sb_free_hanging().load_cog)

SCENARIOS: tuple[Scenario, ...] = (
    # Controls: the nominal model is the truth.
    Scenario("control_free_hanging", "none", hs=0.8, tp=9.0, seed=11),
    Scenario("control_lift_off", "none", stage="lift-off", hs=0.6, tp=8.0, beta_deg=170.0,
             seed=12),
    Scenario("control_soft", "none", system="soft", hs=1.5, tp=7.0, seed=13),
    # The thesis' situation: the topsides sensor lags the crane tip by ~1 s at 16 s.
    Scenario("thesis_topsides_lag", "sensor_time_offset", hs=1.0, tp=16.0, seed=21,
             hidden={"clock_offsets": {"load": 1.0}}, truth={"time_offset_s": 1.0},
             variant="load", affected=("load_x", "load_z"), gap_metric="phase_gap_rad"),
    Scenario("tip_clock_offset", "sensor_time_offset", hs=0.8, tp=9.0, beta_deg=150.0,
             seed=22, hidden={"clock_offsets": {"tip": -0.4}}, truth={"time_offset_s": -0.4},
             variant="tip", affected=("tip_x", "tip_z"), gap_metric="phase_gap_rad"),
    # Confounded: a topsides clock offset where connector damping does make lags.
    Scenario("confounded_soft_lag", "sensor_time_offset", system="soft", hs=1.5, tp=7.0,
             seed=23, hidden={"clock_offsets": {"load": 0.5}}, truth={"time_offset_s": 0.5},
             variant="load", affected=("load_z",), gap_metric="phase_gap_rad"),
    # Connector damping.
    Scenario("hoist_damping_soft", "connector_damping", system="soft", hs=1.5, tp=6.5,
             seed=31, hidden={"hoist_damping_ratio": 0.10},
             truth={"damping_fraction_critical": 0.10}, variant="hoist", affected=("hook",)),
    Scenario("hoist_damping_lift_off", "connector_damping", stage="lift-off", hs=0.6,
             tp=7.0, beta_deg=170.0, seed=32, hidden={"hoist_damping_ratio": 1.5},
             truth={"damping_fraction_critical": 1.5}, variant="hoist", affected=("hook",),
             gap_metric="phase_gap_rad"),
    # Rope stiffness.
    Scenario("soft_rope_lowering", "connector_stiffness", system="soft", hs=1.5, tp=7.0,
             seed=41, hidden={"hoist_ea_scale": 0.7}, truth={"modulus_scale": 0.7},
             variant="hoist", affected=("hook", "load_z")),
    Scenario("stiff_rope_lift_off", "connector_stiffness", stage="lift-off", hs=0.6,
             tp=8.0, beta_deg=170.0, seed=42,
             hidden={"hoist_ea_scale": 1.4, "grommet_ea_scale": 1.4},
             truth={"modulus_scale": 1.4}, variant="load_path", affected=("hook",),
             may_be_undecidable=("load_cell_transfer",)),
    # Load-cell transfer (thesis root causes 2 and 3).
    Scenario("load_pin_free_hanging", "load_cell_transfer", hs=0.8, tp=9.0, seed=51,
             hidden={"load_cell": {"gain": 0.6, "time_constant": 0.5}},
             truth={"gain": 0.6, "time_constant_s": 0.5}, variant="hook", affected=("hook",)),
    Scenario("load_pin_lift_off", "load_cell_transfer", stage="lift-off", hs=0.6, tp=7.0,
             beta_deg=170.0, seed=52, hidden={"load_cell": {"gain": 0.3, "time_constant": 1.5}},
             truth={"gain": 0.3, "time_constant_s": 1.5}, variant="hook", affected=("hook",)),
    # Vessel viscous damping (prescribed vessel: RAO modified).
    Scenario("vessel_heave_damping", "body_viscous_damping", hs=1.0, tp=18.0, seed=61,
             vessel_damping=(2, 20.0, 0.1, 0.1), truth={"damping_fraction_critical": 0.1},
             variant="vessel.heave", affected=("tip_z",)),
    Scenario("vessel_roll_damping", "body_viscous_damping", hs=0.8, tp=13.0, beta_deg=120.0,
             seed=62, roll=(14.0, 0.05), vessel_damping=(3, 14.0, 0.05, 0.06),
             truth={"damping_fraction_critical": 0.06}, variant="vessel.roll",
             affected=("tip_y", "mru_x")),
    # Lost roll restoring of the vessel (free surfaces; prescribed vessel: RAO modified).
    Scenario("vessel_roll_free_surface", "body_restoring", hs=0.8, tp=14.0, beta_deg=120.0,
             seed=91, roll=(14.0, 0.05), vessel_restoring=(3, 14.0, 0.05, 0.3),
             truth={"restoring_reduction": 0.3}, variant="vessel.roll",
             affected=("tip_y", "mru_x")),
    Scenario("vessel_roll_gm_loss_long_swell", "body_restoring", hs=1.0, tp=18.0,
             beta_deg=100.0, seed=92, roll=(16.0, 0.04),
             vessel_restoring=(3, 16.0, 0.04, 0.2), truth={"restoring_reduction": 0.2},
             variant="vessel.roll", affected=("tip_y", "mru_x")),
    # An MRU heave filter: the sensor's displacements high-passed (corner period 20/15 s).
    Scenario("tip_heave_filter", "sensor_highpass", hs=1.0, tp=14.0, beta_deg=150.0,
             seed=101, hidden={"highpass": {"tip": 20.0}},
             truth={"corner_frequency_rad_s": 2 * math.pi / 20.0}, variant="tip",
             affected=("tip_z",)),
    Scenario("load_heave_filter_lift_off", "sensor_highpass", stage="lift-off", hs=0.6,
             tp=12.0, beta_deg=170.0, seed=102, hidden={"highpass": {"load": 15.0}},
             truth={"corner_frequency_rad_s": 2 * math.pi / 15.0}, variant="load",
             affected=("load_z",), gap_metric="phase_gap_rad"),
    # Tugger lines on the topsides.
    Scenario("tugger_surge", "lift_object_restraint", hs=0.8, tp=10.0, beta_deg=170.0,
             seed=71, hidden={"tuggers": [{"name": "tug_x", "load_point": _COG,
                                           "direction": (1.0, 0.0, 0.0), "stiffness": 3e5,
                                           "damping": 1e5}]},
             truth={"stiffness_N_per_m": 3e5, "damping_N_s_per_m": 1e5}, variant="x",
             affected=("load_x",)),
    Scenario("tugger_sway", "lift_object_restraint", hs=0.8, tp=11.0, beta_deg=120.0,
             seed=72, hidden={"tuggers": [{"name": "tug_y", "load_point": _COG,
                                           "direction": (0.0, 1.0, 0.0), "stiffness": 2e5,
                                           "damping": 2e5}]},
             truth={"stiffness_N_per_m": 2e5, "damping_N_s_per_m": 2e5}, variant="y",
             affected=("load_y",)),
)

BY_NAME = {sc.name: sc for sc in SCENARIOS}

#: Two effects at once: no single candidate explains the record, a pair does.
TWO_EFFECTS = Scenario(
    "tip_offset_and_load_pin", "sensor_time_offset+load_cell_transfer", hs=0.8, tp=9.0,
    beta_deg=150.0, seed=81,
    hidden={"clock_offsets": {"tip": -0.4}, "load_cell": {"gain": 0.6, "time_constant": 0.5}},
    truth={"sensor_time_offset.time_offset_s": -0.4, "load_cell_transfer.gain": 0.6,
           "load_cell_transfer.time_constant_s": 0.5},
    variant="tip+hook", affected=("hook",))
BY_NAME[TWO_EFFECTS.name] = TWO_EFFECTS

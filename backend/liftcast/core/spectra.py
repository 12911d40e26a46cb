"""Parametric wave spectra (DNV-RP-C205 §3.5) and directional sea states built from them.

All 1-D spectra are per rad/s, ``S(ω)`` [m² s/rad], at angular frequencies ω [rad/s];
``hs`` [m] is the significant wave height ``4 √m0`` and ``tp`` [s] the peak period.
Every argument broadcasts with plain numpy rules: ``omega`` of shape ``(nω,)`` with
``hs`` of shape ``(nt, 1)`` gives ``(nt, nω)`` spectra for ``nt`` sea states at once.

Formulas (DNV-RP-C205, 2010/2019 editions, same text):

- Pierson-Moskowitz (§3.5.5.1):
  ``S_PM = 5/16 Hs² ωp⁴ ω⁻⁵ exp(−5/4 (ω/ωp)⁻⁴)``, ``ωp = 2π/Tp``; ``m0 = Hs²/16`` exactly.
- JONSWAP (§3.5.5.2–5): ``S_J = A_γ S_PM γ^exp(−½((ω−ωp)/(σ ωp))²)`` with
  ``A_γ = 1 − 0.287 ln γ``, ``σ = σa`` for ω <= ωp, ``σb`` above. The DNV ``A_γ`` is
  an approximation: ``Hs`` is reproduced within 1 % for 1 <= γ <= 7 (an exact,
  numerically integrated factor is available with ``normalisation="exact"``).
  Default γ (§3.5.5.5) from ``Tp/√Hs`` (Tp in s, Hs in m).
- Torsethaugen two-peak spectrum (§3.5.7, Torsethaugen & Haver 2004 simplified model),
  see :func:`torsethaugen`.

Directional sea states (:func:`directional_spectrum`) are sums of partitions
(:class:`Partition`, the one container of a parametric wave system, also used by the
sea-state series of :mod:`liftcast.core.seastate`), each a 1-D spectrum times a
spreading function integrated exactly over the direction bins
(:func:`liftcast.core.spreading.spreading_weights`), on the nautical coming-from grid of
:class:`liftcast.core.spectrum2d.DirectionalSpectrum`.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, fields
from typing import Any, Literal

import numpy as np
import numpy.typing as npt

from liftcast.core.constants import G
from liftcast.core.directional import cos2s_s_from_spread
from liftcast.core.spectrum2d import DirectionalSpectrum
from liftcast.core.spreading import (
    SpreadingError,
    canonical_kind,
    first_circular_moment,
    spreading_weights,
)

LOG = logging.getLogger(__name__)

FloatArray = npt.NDArray[np.float64]
SpectrumKind = Literal["pm", "jonswap", "torsethaugen"]

TWO_PI = 2.0 * np.pi
SPECTRUM_KINDS: tuple[str, ...] = ("pm", "jonswap", "torsethaugen")
_KIND_ALIASES = {
    "pm": "pm",
    "piersonmoskowitz": "pm",
    "jonswap": "jonswap",
    "torsethaugen": "torsethaugen",
}

#: Spreading kinds of a :class:`Partition`: the cos-2s and cos-n functions of
#: :mod:`liftcast.core.spreading`, or ``"spread"``, a Kuik circular spread σ [rad] realised as
#: the cos-2s function of the same spread.
PARTITION_SPREADING_KINDS: tuple[str, ...] = ("cos2s", "cosn", "spread")

#: Default spreading parameters when a partition gives none: DNV-RP-C205 §3.5.8.4 calls
#: cos^n with n = 2–4 typical of wind sea; n = 2 is used, and for cos-2s the s with the same
#: circular spread (r1 = 8/(3π) for n = 2, so s = r1/(1 − r1) = 8/(3π − 8) ≈ 5.61), for
#: "spread" that circular spread itself, σ = √(2 (1 − r1)) ≈ 0.55 rad (31.5°).
DEFAULT_SPREADING: dict[str, float] = {
    "cosn": 2.0,
    "cos2s": 8.0 / (3.0 * math.pi - 8.0),
    "spread": math.sqrt(2.0 * (1.0 - 8.0 / (3.0 * math.pi))),
}

#: Torsethaugen & Haver (2004) simplified model constants, as tabulated in DNV-RP-C205 §3.5.7.
TORSETHAUGEN_CONSTANTS: dict[str, float] = {
    "af": 6.6,  # s m^-1/3: Tf = af Hs^(1/3), peak period of a fully developed sea
    "ae": 2.0,  # s m^-1/2: Tl = ae Hs^(1/2), lower limit of wind-sea peak period
    "au": 25.0,  # s: Tu, upper limit of swell peak period
    "a10": 0.7,
    "a1": 0.5,
    "kg": 35.0,
    "b1": 2.0,  # s: secondary (swell) peak of a wind-dominated sea at Tf + b1
    "a20": 0.6,
    "a2": 0.3,
    "a3": 6.0,
    "g0": 3.26,  # normalising constant of the omega^-4 gamma spectrum (N = M = 4)
    "gamma_exponent": 0.857,
}

# A_gamma = 1 - 0.287 ln(gamma) must stay positive
_GAMMA_MAX = math.exp(1.0 / 0.287)


class SpectrumParameterError(ValueError):
    """Bad input to a wave spectrum (names the field and the problem)."""


# -- input checks ------------------------------------------------------------------------
def _omega(omega: npt.ArrayLike) -> FloatArray:
    w = np.asarray(omega, dtype=float)
    if not np.all(np.isfinite(w)) or np.any(w < 0):
        raise SpectrumParameterError("omega must be finite and >= 0 [rad/s]")
    return w


def _hs_tp(hs: npt.ArrayLike, tp: npt.ArrayLike) -> tuple[FloatArray, FloatArray]:
    h = np.asarray(hs, dtype=float)
    t = np.asarray(tp, dtype=float)
    if not np.all(np.isfinite(h)) or np.any(h < 0):
        raise SpectrumParameterError(f"hs must be finite and >= 0 m, got {hs!r}")
    if not np.all(np.isfinite(t)) or np.any(t <= 0):
        raise SpectrumParameterError(f"tp must be finite and > 0 s, got {tp!r}")
    return h, t


def _gamma_core(x: FloatArray, gamma: FloatArray, sigma_a: Any, sigma_b: Any) -> FloatArray:
    """Peak-enhancement factor ``γ^exp(−(x−1)²/(2σ²))`` at ``x = ω/ωp``."""
    sigma = np.where(x <= 1.0, sigma_a, sigma_b)
    return np.asarray(gamma ** np.exp(-0.5 * ((x - 1.0) / sigma) ** 2))


def _pm_shape(x: FloatArray) -> FloatArray:
    """Dimensionless PM shape ``5/16 x⁻⁵ exp(−5/4 x⁻⁴)``, zero at x = 0."""
    with np.errstate(divide="ignore", over="ignore", under="ignore", invalid="ignore"):
        xs = np.where(x > 0, x, 1.0)
        val = 5.0 / 16.0 * xs**-5 * np.exp(-1.25 * xs**-4)
    return np.where(x > 0, val, 0.0)


# -- 1-D spectra -------------------------------------------------------------------------
def dnv_default_gamma(hs: npt.ArrayLike, tp: npt.ArrayLike) -> FloatArray:
    """DNV-RP-C205 §3.5.5.5 default peak-enhancement factor γ [-].

    ``γ = 5`` for ``Tp/√Hs <= 3.6``, ``exp(5.75 − 1.15 Tp/√Hs)`` for ``3.6 < Tp/√Hs < 5``,
    ``1`` for ``Tp/√Hs >= 5`` (Tp in s, Hs in m). ``Hs = 0`` gives γ = 1.
    """
    h, t = _hs_tp(hs, tp)
    with np.errstate(divide="ignore"):
        ratio = t / np.sqrt(h)
    mid = np.exp(5.75 - 1.15 * np.clip(ratio, 3.6, 5.0))
    return np.asarray(np.where(ratio <= 3.6, 5.0, np.where(ratio >= 5.0, 1.0, mid)))


def pierson_moskowitz(omega: npt.ArrayLike, *, hs: npt.ArrayLike, tp: npt.ArrayLike) -> FloatArray:
    """Pierson-Moskowitz spectrum (DNV-RP-C205 §3.5.5.1) [m² s/rad].

    Parameters
    ----------
    omega : [rad/s] >= 0; ``S(0) = 0``.
    hs : [m] significant wave height, >= 0.
    tp : [s] peak period, > 0.
    """
    w = _omega(omega)
    h, t = _hs_tp(hs, tp)
    wp = TWO_PI / t
    return np.asarray(h**2 / wp * _pm_shape(w / wp))


def _jonswap_exact_factor(gamma: FloatArray, sigma_a: Any, sigma_b: Any) -> FloatArray:
    """Exact normalising factor ``1 / ∫ S_PM γ^r dx`` (16 m0 of the unit shape), per γ.

    Integrated on a fixed dimensionless grid with the analytic ``x⁻⁵`` tail beyond it;
    relative accuracy ~1e-7.
    """
    g, sa, sb = np.broadcast_arrays(
        np.asarray(gamma, dtype=float), np.asarray(sigma_a, float), np.asarray(sigma_b, float)
    )
    x = np.concatenate([np.linspace(0.3, 0.6, 61)[:-1], np.linspace(0.6, 1.8, 2401)[:-1],
                        np.geomspace(1.8, 40.0, 1200)])
    xw = np.zeros_like(x)
    dx = np.diff(x)
    xw[:-1] += dx / 2
    xw[1:] += dx / 2
    shape = _pm_shape(x) * 16.0  # integrates to 1 over (0, inf) for gamma = 1
    flat_g, flat_a, flat_b = g.ravel(), sa.ravel(), sb.ravel()
    key = np.stack([flat_g, flat_a, flat_b], axis=-1)
    uniq, inverse = np.unique(key, axis=0, return_inverse=True)
    enh = _gamma_core(x[None, :], uniq[:, :1], uniq[:, 1:2], uniq[:, 2:3])
    # tail beyond 40 of 5 x^-5 exp(-1.25 x^-4) is 5/4 x^-4 to first order (gamma ~ 1 there)
    integral = (shape * enh) @ xw + 1.25 * x[-1] ** -4
    return np.asarray((1.0 / integral)[inverse.ravel()].reshape(g.shape))


def jonswap(
    omega: npt.ArrayLike,
    *,
    hs: npt.ArrayLike,
    tp: npt.ArrayLike,
    gamma: npt.ArrayLike | None = None,
    sigma_a: float = 0.07,
    sigma_b: float = 0.09,
    normalisation: Literal["dnv", "exact"] = "dnv",
) -> FloatArray:
    """JONSWAP spectrum, DNV-RP-C205 §3.5.5 [m² s/rad].

    Parameters
    ----------
    omega : [rad/s] >= 0.
    hs : [m] >= 0; tp : [s] > 0.
    gamma : [-] peak-enhancement factor(s); ``None`` (or NaN entries) use the DNV default
        from ``Tp/√Hs`` (:func:`dnv_default_gamma`). Must be in (0, 32.6) so that
        ``A_γ > 0``; DNV gives the formula for 1 <= γ <= 7.
    sigma_a, sigma_b : [-] spectral widths below / above the peak.
    normalisation : ``"dnv"`` uses ``A_γ = 1 − 0.287 ln γ`` (the standard's text,
        Hs within 1 % for γ <= 7); ``"exact"`` replaces it by the exact factor so that
        ``4 √m0 = hs`` to 1e-6 for any γ.

    ``gamma = 1`` reduces to :func:`pierson_moskowitz`.
    """
    w = _omega(omega)
    h, t = _hs_tp(hs, tp)
    if gamma is None:
        g = dnv_default_gamma(h, t)
    else:
        g = np.asarray(gamma, dtype=float)
        if np.any(np.isnan(g)):
            g = np.where(np.isnan(g), dnv_default_gamma(h, t), g)
    if np.any(~np.isfinite(g)) or np.any(g <= 0) or np.any(g >= _GAMMA_MAX):
        raise SpectrumParameterError(
            f"gamma must be in (0, {_GAMMA_MAX:.1f}) so that A_gamma > 0, got {gamma!r}"
        )
    if not (sigma_a > 0 and sigma_b > 0):
        raise SpectrumParameterError(
            f"sigma_a and sigma_b must be > 0, got {sigma_a!r}, {sigma_b!r}"
        )
    if normalisation == "dnv":
        a_gamma = 1.0 - 0.287 * np.log(g)
    elif normalisation == "exact":
        a_gamma = _jonswap_exact_factor(g, sigma_a, sigma_b)
    else:
        raise SpectrumParameterError(
            f"normalisation must be 'dnv' or 'exact', got {normalisation!r}"
        )
    wp = TWO_PI / t
    x = w / wp
    return np.asarray(a_gamma * h**2 / wp * _pm_shape(x) * _gamma_core(x, g, sigma_a, sigma_b))


def torsethaugen_parameters(hs: npt.ArrayLike, tp: npt.ArrayLike) -> dict[str, FloatArray]:
    """Parameters of the two Torsethaugen sea systems (DNV-RP-C205 §3.5.7).

    ``Tf = 6.6 Hs^(1/3)`` separates wind-dominated (``Tp <= Tf``) from swell-dominated seas.

    Wind dominated: ``εl = (Tf − Tp)/(Tf − Tl)``, ``Tl = 2 √Hs``,
    ``rw = (1 − a10) exp(−(εl/a1)²) + a10``; primary ``H1 = rw Hs``, ``Tp1 = Tp``,
    ``γ1 = kg (2π H1/(g Tp²))^0.857``; secondary (swell) ``H2 = √(1 − rw²) Hs``,
    ``Tp2 = Tf + b1``, ``γ2 = 1``.

    Swell dominated: ``εu = (Tp − Tf)/(Tu − Tf)``, ``Tu = 25 s``,
    ``rs = (1 − a20) exp(−(εu/a2)²) + a20``; primary ``H1 = rs Hs``, ``Tp1 = Tp``,
    ``γ1 = kg (2π Hs/(g Tf²))^0.857 (1 + a3 εu)``; secondary (wind sea)
    ``H2 = √(1 − rs²) Hs``, ``Tp2 = af H2^(1/3)``, ``γ2 = 1``.

    The power law for γ1 drops below 1 in low, long seas (e.g. Hs < ~1.2 m at Tp ≈ Tf),
    where its ``A_γ`` would be undefined; γ1 is clamped at 1 (a PM-shaped peak) there.

    Returns
    -------
    dict with arrays ``h1, tp1, gamma1, h2, tp2`` [m, s, -, m, s] and boolean
    ``wind_dominated``, all of shape ``broadcast(hs, tp)``.
    """
    c = TORSETHAUGEN_CONSTANTS
    h, t = _hs_tp(hs, tp)
    h, t = np.broadcast_arrays(h, t)
    if np.any(h >= 50.0):
        raise SpectrumParameterError(
            f"hs must be < 50 m for the Torsethaugen model (Tf reaches Tu = 25 s at 53.6 m), "
            f"got {hs!r}"
        )
    hsafe = np.where(h > 0, h, 1.0)
    tf = c["af"] * hsafe ** (1.0 / 3.0)
    tl = c["ae"] * np.sqrt(hsafe)
    wind = t <= tf
    eps_l = (tf - t) / (tf - tl)
    eps_u = (t - tf) / (c["au"] - tf)
    rw = (1.0 - c["a10"]) * np.exp(-((eps_l / c["a1"]) ** 2)) + c["a10"]
    rs = (1.0 - c["a20"]) * np.exp(-((eps_u / c["a2"]) ** 2)) + c["a20"]
    r = np.where(wind, rw, rs)
    h1 = r * h
    h2 = np.sqrt(np.clip(1.0 - r**2, 0.0, None)) * h
    gam_w = c["kg"] * (TWO_PI * h1 / (G * t**2)) ** c["gamma_exponent"]
    gam_s = c["kg"] * (TWO_PI * h / (G * tf**2)) ** c["gamma_exponent"] * (1.0 + c["a3"] * eps_u)
    gamma1 = np.maximum(np.where(wind, gam_w, gam_s), 1.0)
    tp2 = np.where(wind, tf + c["b1"], c["af"] * np.cbrt(h2))
    # a vanishing secondary system needs a finite dummy period (its energy is zero)
    tp2 = np.where(h2 > 0, tp2, 1.0)
    return {
        "h1": np.asarray(h1),
        "tp1": np.asarray(t, dtype=float),
        "gamma1": np.asarray(gamma1),
        "h2": np.asarray(h2),
        "tp2": np.asarray(tp2),
        "wind_dominated": np.asarray(wind),
    }


def _torsethaugen_system(
    w: FloatArray, h: FloatArray, tp: FloatArray, gamma: FloatArray
) -> FloatArray:
    """One system: ``E S_n(ω Tp/2π)``, ``E = H² Tp/(16·2π)``, ``S_n = G0 A_γ x⁻⁴ e^(−x⁻⁴) γ^r``."""
    c = TORSETHAUGEN_CONSTANTS
    x = w * tp / TWO_PI
    with np.errstate(divide="ignore", over="ignore", under="ignore", invalid="ignore"):
        xs = np.where(x > 0, x, 1.0)
        base = np.where(x > 0, xs**-4 * np.exp(-(xs**-4)), 0.0)
    a_gamma = (1.0 + 1.1 * np.log(gamma) ** 1.19) / gamma
    energy = h**2 * tp / (16.0 * TWO_PI)
    return np.asarray(energy * c["g0"] * a_gamma * base * _gamma_core(x, gamma, 0.07, 0.09))


def torsethaugen(omega: npt.ArrayLike, *, hs: npt.ArrayLike, tp: npt.ArrayLike) -> FloatArray:
    """Torsethaugen two-peak spectrum (wind sea + swell), DNV-RP-C205 §3.5.7 [m² s/rad].

    ``S(ω) = Σ_j E_j S_n(ω Tpj/2π; γj)``, ``E_j = Hj² Tpj / (16 · 2π)``,
    ``S_n(x) = G0 A_γ x⁻⁴ exp(−x⁻⁴) γ^exp(−(x−1)²/(2σ²))``, ``G0 = 3.26``,
    ``A_γ = (1 + 1.1 (ln γ)^1.19)/γ``, ``σ = 0.07 (x <= 1), 0.09``. System parameters
    from :func:`torsethaugen_parameters`. ``tp`` is the primary peak period (in low,
    steep wind seas the secondary swell peak can be the taller one). The model's ``G0`` and
    ``A_γ`` fit normalise each system to within ~3.5 % in energy: ``4 √m0`` is within
    2 % of ``hs``.

    Parameters
    ----------
    omega : [rad/s] >= 0.
    hs : [m] in [0, 50); tp : [s] > 0.
    """
    w = _omega(omega)
    p = torsethaugen_parameters(hs, tp)
    s1 = _torsethaugen_system(w, p["h1"], p["tp1"], p["gamma1"])
    s2 = _torsethaugen_system(w, p["h2"], p["tp2"], np.ones_like(p["h2"]))
    return np.asarray(s1 + s2)


def canonical_spectrum(kind: str) -> str:
    """Canonical spectrum name, ``"pm"``, ``"jonswap"`` or ``"torsethaugen"`` (accepts
    e.g. ``"pierson_moskowitz"``, ``"JONSWAP"``)."""
    k = str(kind).lower().replace("-", "").replace("_", "").replace(" ", "")
    if k not in _KIND_ALIASES:
        raise SpectrumParameterError(f"spectrum kind must be one of {SPECTRUM_KINDS}, got {kind!r}")
    return _KIND_ALIASES[k]


def spectrum_1d(
    kind: str,
    omega: npt.ArrayLike,
    *,
    hs: npt.ArrayLike,
    tp: npt.ArrayLike,
    gamma: npt.ArrayLike | None = None,
) -> FloatArray:
    """Dispatch by name: ``"pm"``, ``"jonswap"`` or ``"torsethaugen"`` [m² s/rad].

    ``gamma`` is a JONSWAP parameter; for the other kinds it must be ``None`` (or NaN).
    """
    k = canonical_spectrum(kind)
    if k == "jonswap":
        return jonswap(omega, hs=hs, tp=tp, gamma=gamma)
    if gamma is not None and not np.all(np.isnan(np.asarray(gamma, dtype=float))):
        raise SpectrumParameterError(f"gamma is a JONSWAP parameter; it is not used by {k!r}")
    if k == "pm":
        return pierson_moskowitz(omega, hs=hs, tp=tp)
    return torsethaugen(omega, hs=hs, tp=tp)


# -- directional sea states --------------------------------------------------------------
_MAPPING_KEYS = {
    "hs": "hs",
    "hs_m": "hs",
    "tp": "tp",
    "tp_s": "tp",
    "direction_from": "direction_from",
    "direction_from_rad": "direction_from",
    "spreading_kind": "spreading_kind",
    "spreading": "spreading",
    "spectrum": "spectrum",
    "gamma": "gamma",
    "label": "label",
}


def _spreading_kind(kind: str) -> str:
    """Canonical partition spreading kind, one of :data:`PARTITION_SPREADING_KINDS`."""
    if str(kind).lower().replace("-", "").replace("_", "").replace(" ", "") == "spread":
        return "spread"
    try:
        return canonical_kind(kind)
    except SpreadingError:
        raise SpreadingError(
            f"spreading kind must be one of {PARTITION_SPREADING_KINDS}, got {kind!r}"
        ) from None


@dataclass(frozen=True)
class Partition:
    """One parametric wave system of a sea state (swell or wind sea).

    Attributes
    ----------
    hs : [m] significant wave height, >= 0.
    tp : [s] peak period, > 0.
    direction_from : [rad] mean direction, nautical coming-from (clockwise from North).
    spreading_kind : ``"cos2s"`` (``spreading`` is s of ``cos^{2s}(Δθ/2)``), ``"cosn"``
        (n of ``cos^n(Δθ)``) or ``"spread"`` (the Kuik circular spread σ [rad],
        ``σ = √(2 (1 − r1))``, realised as the cos-2s function of that spread; see
        :attr:`spreading_function`).
    spreading : s, n or σ; long-crested is s or n = ``inf``, σ = 0; ``None`` =
        :data:`DEFAULT_SPREADING` of the kind (DNV's wind-sea cos²).
    spectrum : ``"jonswap"``, ``"pm"`` or ``"torsethaugen"`` (aliases such as
        ``"pierson_moskowitz"`` accepted and kept as given).
    gamma : JONSWAP peak enhancement; ``None`` = DNV default from Tp/√Hs.
    label : free text, e.g. ``"swell"`` or ``"wind sea"``.
    """

    hs: float
    tp: float
    direction_from: float
    spreading_kind: str = "cos2s"
    spreading: float | None = None
    spectrum: str = "jonswap"
    gamma: float | None = None
    label: str = ""

    def __post_init__(self) -> None:
        _hs_tp(self.hs, self.tp)
        if not math.isfinite(float(self.direction_from)):
            raise SpectrumParameterError(
                f"direction_from must be finite [rad], got {self.direction_from!r}"
            )
        canonical_spectrum(self.spectrum)
        object.__setattr__(self, "spreading_kind", _spreading_kind(self.spreading_kind))
        if self.spreading is not None and not float(self.spreading) >= 0:
            raise SpectrumParameterError(
                f"spreading must be >= 0 or inf, got {self.spreading!r}"
            )
        if self.spreading_kind == "spread" and self.spreading is not None and math.isinf(
            float(self.spreading)
        ):
            raise SpectrumParameterError(
                f"spreading: a circular spread must be finite [rad] (0 = long-crested), "
                f"got {self.spreading!r}"
            )
        if self.gamma is not None and canonical_spectrum(self.spectrum) != "jonswap":
            raise SpectrumParameterError(
                f"gamma is a JONSWAP parameter; partition spectrum is {self.spectrum!r}"
            )

    @property
    def spreading_value(self) -> float:
        """The spreading parameter actually used (default filled in)."""
        if self.spreading is None:
            return DEFAULT_SPREADING[self.spreading_kind]
        return float(self.spreading)

    @property
    def spreading_function(self) -> tuple[str, float]:
        """The spreading function used: ``("cos2s", s)`` or ``("cosn", n)``.

        A ``"spread"`` partition is the cos-2s function of the same circular spread,
        ``s = 2/σ² − 1`` (Kuik et al. 1988): σ = 0 gives ``s = inf`` (long-crested),
        σ >= √2 rad (81°) the isotropic ``s = 0``.
        """
        if self.spreading_kind == "spread":
            return "cos2s", float(cos2s_s_from_spread(self.spreading_value))
        return self.spreading_kind, self.spreading_value

    @property
    def r1(self) -> float:
        """First circular moment ``|c1|`` [-] of the spreading (1 for a long-crested sea)."""
        if self.spreading_kind == "spread":
            # σ² = 2 (1 − r1) exactly; σ beyond √2 rad is the isotropic r1 = 0
            return max(1.0 - 0.5 * self.spreading_value**2, 0.0)
        return float(first_circular_moment(self.spreading_kind, self.spreading_value))

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any]) -> Partition:
        """Build from a mapping; accepts ``hs``/``hs_m``, ``tp``/``tp_s``,
        ``direction_from``/``direction_from_rad`` [rad] or ``direction_from_deg`` [deg], and
        the other fields by name (a ``"spread"`` spreading is in rad here too)."""
        kwargs: dict[str, Any] = {}
        for key, value in data.items():
            if key == "direction_from_deg":
                kwargs["direction_from"] = math.radians(float(value))
            elif key in _MAPPING_KEYS:
                kwargs[_MAPPING_KEYS[key]] = value
            else:
                names = sorted({*_MAPPING_KEYS, "direction_from_deg"})
                raise SpectrumParameterError(
                    f"unknown partition field {key!r}; expected some of {names}"
                )
        missing = [f.name for f in fields(cls)[:3] if f.name not in kwargs]
        if missing:
            raise SpectrumParameterError(f"partition is missing field(s) {missing}")
        return cls(**kwargs)


def _as_partition(p: Partition | Mapping[str, Any]) -> Partition:
    if isinstance(p, Partition):
        return p
    if isinstance(p, Mapping):
        return Partition.from_mapping(p)
    raise SpectrumParameterError(f"a partition must be a Partition or a mapping, got {type(p)}")


def directional_spectrum(
    omega: npt.ArrayLike,
    direction: npt.ArrayLike,
    partitions: Partition | Mapping[str, Any] | Iterable[Partition | Mapping[str, Any]],
) -> DirectionalSpectrum:
    """Directional spectrum ``S(ω, θ) = Σ_p S_p(ω) D_p(θ)`` of a set of partitions.

    Parameters
    ----------
    omega : (nω,) [rad/s] strictly increasing, >= 0.
    direction : (nθ,) [rad] nautical coming-from grid, strictly increasing in [0, 2π).
    partitions : one or several :class:`Partition` (or mappings with its fields).

    Returns
    -------
    DirectionalSpectrum with density (nω, nθ) [m² s/rad²]. The spreading is integrated
    over each direction bin, so ``hs()`` of the result equals that of the 1-D spectra
    whatever the direction grid.
    """
    if isinstance(partitions, (Partition, Mapping)):
        parts = [_as_partition(partitions)]
    else:
        parts = [_as_partition(p) for p in partitions]
    if not parts:
        raise SpectrumParameterError("partitions must hold at least one partition")
    functions = [p.spreading_function for p in parts]
    spec = directional_spectrum_series(
        omega,
        direction,
        hs=[[p.hs for p in parts]],
        tp=[[p.tp for p in parts]],
        direction_from=[[p.direction_from for p in parts]],
        spreading=[[param for _, param in functions]],
        spreading_kind=[kind for kind, _ in functions],
        spectrum=[p.spectrum for p in parts],
        gamma=[[np.nan if p.gamma is None else p.gamma for p in parts]],
    )
    return spec.with_density(spec.density[0])


def _per_partition(value: str | Sequence[str], n: int, name: str) -> list[str]:
    if isinstance(value, str):
        return [value] * n
    out = [str(v) for v in value]
    if len(out) != n:
        raise SpectrumParameterError(f"{name} has {len(out)} entries for {n} partitions")
    return out


def directional_spectrum_series(
    omega: npt.ArrayLike,
    direction: npt.ArrayLike,
    *,
    hs: npt.ArrayLike,
    tp: npt.ArrayLike,
    direction_from: npt.ArrayLike,
    spreading: npt.ArrayLike | None = None,
    spreading_kind: str | Sequence[str] = "cos2s",
    spectrum: str | Sequence[str] = "jonswap",
    gamma: npt.ArrayLike | None = None,
) -> DirectionalSpectrum:
    """Batch of directional spectra for a time series of partitioned sea states.

    Parameters
    ----------
    omega : (nω,) [rad/s]; direction : (nθ,) [rad] nautical coming-from grid.
    hs, tp, direction_from : (nt,) for one partition per step, or (nt, np) for ``np``
        partitions [m, s, rad nautical coming-from]; broadcast against each other.
    spreading : s or n per step/partition (``inf`` long-crested); ``None`` or NaN entries
        use :data:`DEFAULT_SPREADING` of the partition's kind.
    spreading_kind, spectrum : one name for all partitions, or one per partition.
    gamma : JONSWAP γ per step/partition; ``None``/NaN use the DNV default.

    Returns
    -------
    DirectionalSpectrum with density (nt, nω, nθ) [m² s/rad²]. A partition with
    ``hs = 0`` contributes nothing (e.g. a forecast step without swell).
    """
    w = _omega(omega)
    th = np.asarray(direction, dtype=float)
    h = np.asarray(hs, dtype=float)
    if h.ndim == 0:
        h = h.reshape(1, 1)
    elif h.ndim == 1:
        h = h[:, None]
    elif h.ndim > 2:
        raise SpectrumParameterError(f"hs must have shape (nt,) or (nt, np), got {h.shape}")

    def _aligned(value: npt.ArrayLike | None, fill: float) -> FloatArray:
        if value is None:
            return np.full(h.shape, fill)
        a = np.asarray(value, dtype=float)
        if a.ndim == 1 and np.asarray(hs).ndim == 1:
            a = a[:, None]
        try:
            return np.broadcast_to(a, h.shape).astype(float)
        except ValueError:
            raise SpectrumParameterError(
                f"partition arrays do not broadcast: shape {a.shape} against hs {h.shape}"
            ) from None

    t = _aligned(tp, np.nan)
    d = _aligned(direction_from, np.nan)
    spr = _aligned(spreading, np.nan)
    gam = _aligned(gamma, np.nan)
    if tp is None or np.any(np.isnan(t)):
        raise SpectrumParameterError("tp must be given (finite, > 0 s) for every partition")
    if np.any(~np.isfinite(d)):
        raise SpectrumParameterError("direction_from must be finite [rad] for every partition")
    nt, npart = h.shape
    kinds = _per_partition(spreading_kind, npart, "spreading_kind")
    specs = _per_partition(spectrum, npart, "spectrum")

    density = np.zeros((nt, w.size, th.size))
    for j in range(npart):  # partitions are few; every step and frequency is vectorised
        kind_j = canonical_kind(kinds[j])
        s_j = np.where(np.isnan(spr[:, j]), DEFAULT_SPREADING[kind_j], spr[:, j])
        g_j = gam[:, j, None]
        one_d = spectrum_1d(
            specs[j],
            w[None, :],
            hs=h[:, j, None],
            tp=t[:, j, None],
            gamma=None if np.all(np.isnan(g_j)) else g_j,
        )
        dirw = spreading_weights(th, mean=d[:, j], kind=kind_j, param=s_j)
        density += one_d[:, :, None] * dirw[:, None, :]
    return DirectionalSpectrum(omega=w, direction=th, density=density)

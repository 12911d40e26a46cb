"""WAMIT numeric output files: ``.1``, ``.2``/``.3``, ``.3fk``/``.3sc``, ``.4`` and ``.hst``.

Specification followed: the WAMIT User Manual, version 7 (numeric output files, chapter
4 of v7.0 and chapter 5 from v7.2; definitions of the quantities in chapter 3; zero and
infinite periods in section 3.9). One line per value, whitespace separated:

- ``.1``: ``PER I J Ā(I,J) B̄(I,J)``; for ``PER = -1`` (infinite period, ω = 0) and
  ``PER = 0`` (zero period, ω = ∞) only ``PER I J Ā``. ``Ā(I,J)`` is the force in mode I
  due to motion in mode J. Entries WAMIT found negligible are omitted (read as 0).
- ``.2`` (Haskind) and ``.3`` (diffraction): ``PER BETA I Mod Pha Re Im``, BETA the wave
  heading [deg] (propagation direction, counter-clockwise from x), phase [deg];
  ``.3fk`` and ``.3sc`` hold the Froude-Krylov and scattering parts in the same layout.
- ``.4`` (motions): ``PER BETA I Mod Pha Re Im`` as ``.3``; the body's displacement
  RAOs about its body-coordinate origin.
- ``.hst``: ``I J C̄(I,J)``.
- Modes are numbered ``1 .. 6N`` for N bodies (surge, sway, heave, roll, pitch, yaw of
  each body about its body-coordinate origin, axes parallel to the global ones).

Non-dimensionalisation (ρ, g, ULEN = L, unit wave amplitude), with ``r`` the number of
rotational indices among I, J: ``A = ρ L^(3+r) Ā``, ``B = ρ ω L^(3+r) B̄``,
``X = ρ g L^(2+r) X̄`` and ``C = ρ g L^(2+r) C̄``; motions ``ξ = ξ̄ / L^r`` (per metre of
wave amplitude, r = 1 for rotations). The first column is the period [s]
unless the run set IPEROUT: 2 = ω [rad/s], 3 = ω²L/g, 4 = finite-depth kL (pass
``iperout``); the special values -1 and 0 keep their meaning in every case.

WAMIT uses ``exp(+iωt)``, phase referred to the incident crest at the global origin and
headings as directions of propagation: Liftcast's conventions, so no conversion is
needed beyond the scaling. WAMIT's ``.hst`` holds the *hydrostatic and gravitational*
restoring coefficients: with a centre of gravity given, ``C(4,4)`` and ``C(5,5)`` contain
``-m g z_G``, ``C(4,6)`` ``+m g x_G`` and ``C(5,6)`` ``+m g y_G`` (coordinates relative to
the body origin). Liftcast stores buoyancy only, so :func:`read_wamit` removes those
terms from the ``mass`` and ``cog`` you pass (or trusts ``hst_buoyancy_only=True``).

Capytaine's WAMIT exporter (``cpt.export_dataset(..., format="wamit")``, Capytaine 3.0)
writes the ``.1`` indices transposed (its line ``I J`` holds the force in J due to motion
in I); read its files with ``capytaine_transposed=True``.
"""

from __future__ import annotations

import logging
import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from liftcast.core.constants import RHO_SEAWATER, G
from liftcast.core.conventions import wavenumber
from liftcast.core.hydro import HydroDatabase, HydroDataError
from liftcast.core.hydro_checks import CheckMode, apply_checks, check_hydro_database, check_rao
from liftcast.core.rao import DisplacementRAO

LOG = logging.getLogger(__name__)

FloatArray = npt.NDArray[np.float64]
ComplexArray = npt.NDArray[np.complex128]
PathLike = str | Path

#: Suffixes of the files a WAMIT run writes that this module reads.
SUFFIXES = (".1", ".2", ".3", ".3fk", ".3sc", ".4", ".hst")
_IPEROUT = {
    1: "period [s]",
    2: "angular frequency [rad/s]",
    3: "omega^2 L/g",
    4: "finite-depth wavenumber kL",
}


class WamitFormatError(HydroDataError):
    """A WAMIT file does not follow the format; the message names the file and line."""


@dataclass(frozen=True)
class Wamit1:
    """Non-dimensional content of a ``.1`` file (frequencies already in rad/s)."""

    omega: FloatArray  # (nω,) increasing
    a_bar: FloatArray  # (nω, n, n)
    b_bar: FloatArray  # (nω, n, n)
    a_bar_zero: FloatArray | None  # ω = 0 (PER = -1)
    a_bar_inf: FloatArray | None  # ω = ∞ (PER = 0)


@dataclass(frozen=True)
class Wamit3:
    """Non-dimensional content of a ``.2/.3/.3fk/.3sc`` file."""

    omega: FloatArray  # (nω,) increasing
    beta_deg: FloatArray  # (nβ,) increasing in [0, 360)
    x_bar: ComplexArray  # (nω, nβ, n)


# -- low-level parsing ------------------------------------------------------------------
_FORTRAN_EXP = re.compile(r"^([+-]?[0-9.]+)([+-][0-9]{3})$")


def _number(token: str) -> float:
    """Parse a Fortran-style number (``1.0E+00``, ``1.0D+00``, ``1.0-100``)."""
    t = token.replace("D", "E").replace("d", "e")
    m = _FORTRAN_EXP.match(t)
    if m:
        t = f"{m.group(1)}E{m.group(2)}"
    return float(t)


def _is_number(token: str) -> bool:
    try:
        _number(token)
    except ValueError:
        return False
    return True


def _rows(path: Path, ncols: Sequence[int], layout: str) -> list[tuple[int, list[float]]]:
    """Numeric rows ``(line number, values)``; leading non-numeric lines are a header."""
    try:
        text = path.read_text(encoding="utf-8", errors="replace")
    except OSError as exc:
        raise WamitFormatError(f"{path}: cannot read ({exc})") from exc
    rows: list[tuple[int, list[float]]] = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        tokens = line.split()
        if not tokens:
            continue
        try:
            values = [_number(t) for t in tokens]
        except ValueError:
            if not rows and not any(_is_number(t) for t in tokens):
                LOG.debug("%s:%d: header line skipped", path, lineno)  # text only
                continue
            raise WamitFormatError(
                f"{path}:{lineno}: not a number in {line.strip()!r} (expected {layout})"
            ) from None
        if len(values) not in ncols:
            raise WamitFormatError(
                f"{path}:{lineno}: {len(values)} columns in {line.strip()!r}, expected {layout}"
            )
        if not all(math.isfinite(v) for v in values):
            raise WamitFormatError(f"{path}:{lineno}: non-finite value in {line.strip()!r}")
        rows.append((lineno, values))
    if not rows:
        raise WamitFormatError(f"{path}: no data lines (expected {layout})")
    return rows


def _mode(path: Path, lineno: int, value: float, n_max: int | None) -> int:
    i = round(value)
    if i != value or i < 1:
        raise WamitFormatError(f"{path}:{lineno}: mode index {value!r} is not a positive integer")
    if n_max is not None and i > n_max:
        raise WamitFormatError(
            f"{path}:{lineno}: mode {i} exceeds the {n_max} rigid-body modes of the bodies "
            "(generalised modes are not supported)"
        )
    return i - 1


def _to_omega(
    per: FloatArray, iperout: int, ulen: float, g: float, water_depth: float
) -> FloatArray:
    if iperout == 1:
        return 2.0 * np.pi / per
    if iperout == 2:
        return per.copy()
    if iperout == 3:
        return np.sqrt(per * g / ulen)
    if iperout == 4:
        k = per / ulen
        t = np.tanh(k * water_depth) if np.isfinite(water_depth) else 1.0
        return np.sqrt(g * k * t)
    raise ValueError(f"iperout must be one of {sorted(_IPEROUT)}, got {iperout!r}")


def _from_omega(
    omega: FloatArray, iperout: int, ulen: float, g: float, water_depth: float
) -> FloatArray:
    if iperout == 1:
        return 2.0 * np.pi / omega
    if iperout == 2:
        return omega.copy()
    if iperout == 3:
        return omega**2 * ulen / g
    if iperout == 4:
        return wavenumber(omega, water_depth, g) * ulen
    raise ValueError(f"iperout must be one of {sorted(_IPEROUT)}, got {iperout!r}")


def _frequency_index(
    path: Path, per_values: list[float], iperout: int, ulen: float, g: float, water_depth: float
) -> tuple[FloatArray, dict[float, int]]:
    """Sorted ω of the distinct positive first-column values and a lookup per value."""
    distinct = np.array(sorted(set(per_values)), dtype=float)
    omega = _to_omega(distinct, iperout, ulen, g, water_depth)
    if np.any(~np.isfinite(omega)) or np.any(omega <= 0):
        raise WamitFormatError(
            f"{path}: frequency column gives non-positive ω with "
            f"iperout={iperout} ({_IPEROUT.get(iperout)})"
        )
    order = np.argsort(omega)
    omega = omega[order]
    if np.any(np.diff(omega) <= 0):
        raise WamitFormatError(f"{path}: two frequency values give the same ω")
    index = {float(distinct[k]): int(np.flatnonzero(order == k)[0]) for k in range(distinct.size)}
    return omega, index


def read_wamit_1(
    path: PathLike,
    *,
    iperout: int = 1,
    ulen: float = 1.0,
    g: float = G,
    water_depth: float = np.inf,
    n_dof: int | None = None,
    capytaine_transposed: bool = False,
) -> Wamit1:
    """Parse a ``.1`` file (non-dimensional added mass and damping).

    ``n_dof`` fixes the matrix size (6 × bodies); by default ``6 ceil(max index / 6)``.
    """
    path = Path(path)
    layout = "PER I J A [B] (B omitted only for PER = -1 and 0)"
    rows = _rows(path, (4, 5), layout)
    regular: list[tuple[int, float, int, int, float, float]] = []
    special: dict[float, list[tuple[int, int, float]]] = {-1.0: [], 0.0: []}
    max_index = 0
    for lineno, v in rows:
        i = _mode(path, lineno, v[1], n_dof)
        j = _mode(path, lineno, v[2], n_dof)
        if capytaine_transposed:
            i, j = j, i
        max_index = max(max_index, i + 1, j + 1)
        per = v[0]
        if per in special:
            special[per].append((i, j, v[3]))
        elif per < 0:
            raise WamitFormatError(f"{path}:{lineno}: negative period {per!r} other than -1")
        else:
            if len(v) != 5:
                raise WamitFormatError(f"{path}:{lineno}: damping column missing ({layout})")
            regular.append((lineno, per, i, j, v[3], v[4]))
    n = n_dof or 6 * math.ceil(max_index / 6)
    if not regular:
        raise WamitFormatError(f"{path}: no finite, non-zero frequency in the file")
    omega, index = _frequency_index(path, [r[1] for r in regular], iperout, ulen, g, water_depth)
    a = np.zeros((omega.size, n, n))
    b = np.zeros((omega.size, n, n))
    seen = np.zeros((omega.size, n, n), dtype=bool)
    for lineno, per, i, j, av, bv in regular:
        k = index[per]
        if seen[k, i, j]:
            raise WamitFormatError(
                f"{path}:{lineno}: duplicate entry PER={per} I={i + 1} J={j + 1}"
            )
        seen[k, i, j] = True
        a[k, i, j], b[k, i, j] = av, bv

    def matrix(entries: list[tuple[int, int, float]]) -> FloatArray | None:
        if not entries:
            return None
        m = np.zeros((n, n))
        for i, j, v in entries:
            m[i, j] = v
        return m

    return Wamit1(omega, a, b, matrix(special[-1.0]), matrix(special[0.0]))


def read_wamit_3(
    path: PathLike,
    *,
    iperout: int = 1,
    ulen: float = 1.0,
    g: float = G,
    water_depth: float = np.inf,
    n_dof: int | None = None,
) -> Wamit3:
    """Parse a ``.2``, ``.3``, ``.3fk`` or ``.3sc`` file (non-dimensional excitation).

    Complex values come from the Re and Im columns; Mod and Pha are checked against them.
    """
    path = Path(path)
    layout = "PER BETA I Mod Pha Re Im"
    rows = _rows(path, (7,), layout)
    kept = []
    for lineno, v in rows:
        if v[0] <= 0:
            LOG.info(
                "%s:%d: excitation at PER=%g (zero or infinite period) skipped", path, lineno, v[0]
            )
            continue
        i = _mode(path, lineno, v[2], n_dof)
        x = complex(v[5], v[6])
        mod, pha = v[3], math.radians(v[4])
        # Every column is printed with relative precision (E format), so Re/Im and
        # Mod/Pha must agree closely; a swapped or shifted column does not.
        if abs(x - mod * complex(math.cos(pha), math.sin(pha))) > 2e-3 * max(abs(x), abs(mod)):
            raise WamitFormatError(
                f"{path}:{lineno}: Mod/Pha ({v[3]:g}, {v[4]:g} deg) disagree with Re/Im "
                f"({v[5]:g}, {v[6]:g})"
            )
        kept.append((lineno, v[0], v[1], i, x))
    if not kept:
        raise WamitFormatError(f"{path}: no finite, non-zero frequency in the file")
    n = n_dof or 6 * math.ceil(max(r[3] + 1 for r in kept) / 6)
    omega, index = _frequency_index(path, [r[1] for r in kept], iperout, ulen, g, water_depth)
    beta_raw = sorted({r[2] for r in kept})
    beta_wrapped = np.mod(np.array(beta_raw), 360.0)
    beta_deg = np.array(sorted(set(np.round(beta_wrapped, 9))))
    beta_index = {
        b: int(np.argmin(np.abs(beta_deg - np.round(np.mod(b, 360.0), 9)))) for b in beta_raw
    }
    x_bar = np.zeros((omega.size, beta_deg.size, n), dtype=complex)
    seen = np.zeros(x_bar.shape, dtype=bool)
    for lineno, per, beta, i, x in kept:
        k, m = index[per], beta_index[beta]
        if seen[k, m, i]:
            if np.isclose(x_bar[k, m, i], x, rtol=1e-5, atol=1e-12):
                continue  # the same heading written as e.g. 0 and 360 deg
            raise WamitFormatError(
                f"{path}:{lineno}: duplicate entry PER={per} BETA={beta} I={i + 1}"
            )
        seen[k, m, i] = True
        x_bar[k, m, i] = x
    return Wamit3(omega, beta_deg, x_bar)


def read_wamit_hst(path: PathLike, *, n_dof: int | None = None) -> FloatArray:
    """Parse a ``.hst`` file: the non-dimensional matrix ``C̄`` (n, n)."""
    path = Path(path)
    rows = _rows(path, (3,), "I J C")
    entries = []
    for lineno, v in rows:
        entries.append(
            (lineno, _mode(path, lineno, v[0], n_dof), _mode(path, lineno, v[1], n_dof), v[2])
        )
    n = n_dof or 6 * math.ceil(max(max(e[1], e[2]) + 1 for e in entries) / 6)
    c = np.zeros((n, n))
    seen = np.zeros((n, n), dtype=bool)
    for lineno, i, j, value in entries:
        if seen[i, j]:
            raise WamitFormatError(f"{path}:{lineno}: duplicate entry I={i + 1} J={j + 1}")
        seen[i, j] = True
        c[i, j] = value
    return c


# -- scaling ----------------------------------------------------------------------------
def _rotational(n: int) -> FloatArray:
    return (np.arange(n) % 6 >= 3).astype(float)


def _radiation_scale(n: int, rho: float, ulen: float) -> FloatArray:
    r = _rotational(n)
    return rho * ulen ** (3.0 + r[:, None] + r[None, :])


def _excitation_scale(n: int, rho: float, g: float, ulen: float) -> FloatArray:
    return rho * g * ulen ** (2.0 + _rotational(n))


def _stiffness_scale(n: int, rho: float, g: float, ulen: float) -> FloatArray:
    r = _rotational(n)
    return rho * g * ulen ** (2.0 + r[:, None] + r[None, :])


def weight_stiffness(
    mass: FloatArray, cog: FloatArray, reference_points: FloatArray, g: float
) -> FloatArray:
    """The gravitational (weight) part of WAMIT's/Capytaine's restoring matrix (n, n).

    For each body: ``-m g (z_G - z_r)`` at (roll, roll) and (pitch, pitch),
    ``+m g (x_G - x_r)`` at (roll, yaw) and ``+m g (y_G - y_r)`` at (pitch, yaw).
    """
    nb = mass.size
    w = np.zeros((6 * nb, 6 * nb))
    rel = cog - reference_points
    for b in range(nb):
        mg = mass[b] * g
        o = 6 * b
        w[o + 3, o + 3] = w[o + 4, o + 4] = -mg * rel[b, 2]
        w[o + 3, o + 5] = mg * rel[b, 0]
        w[o + 4, o + 5] = mg * rel[b, 1]
    return w


def _body_arrays(mass: npt.ArrayLike, cog: npt.ArrayLike, nb: int) -> tuple[FloatArray, FloatArray]:
    m = np.atleast_1d(np.asarray(mass, dtype=float))
    c = np.atleast_2d(np.asarray(cog, dtype=float))
    if m.shape != (nb,):
        raise ValueError(f"mass must give one value per body ({nb}), got shape {m.shape}")
    if c.shape != (nb, 3):
        raise ValueError(f"cog must have shape ({nb}, 3) [m], got {c.shape}")
    if np.any(m <= 0) or not np.all(np.isfinite(c)):
        raise ValueError("mass must be > 0 kg and cog finite")
    return m, c


def _pad1(w: Wamit1, n: int) -> Wamit1:
    k = n - w.a_bar.shape[-1]
    if k == 0:
        return w
    pad3 = ((0, 0), (0, k), (0, k))
    pad2 = ((0, k), (0, k))
    return Wamit1(
        w.omega,
        np.pad(w.a_bar, pad3),
        np.pad(w.b_bar, pad3),
        None if w.a_bar_zero is None else np.pad(w.a_bar_zero, pad2),
        None if w.a_bar_inf is None else np.pad(w.a_bar_inf, pad2),
    )


def _pad3(w: Wamit3, n: int) -> Wamit3:
    k = n - w.x_bar.shape[-1]
    return w if k == 0 else Wamit3(w.omega, w.beta_deg, np.pad(w.x_bar, ((0, 0), (0, 0), (0, k))))


# -- public API -------------------------------------------------------------------------
def _resolve_paths(
    source: PathLike | Mapping[str, PathLike] | Sequence[PathLike],
) -> dict[str, Path]:
    if isinstance(source, Mapping):
        return {("." + str(k).lstrip(".")).lower(): Path(v) for k, v in source.items()}
    if isinstance(source, str | Path):
        p = Path(source)
        stem = p
        for suffix in sorted(SUFFIXES, key=len, reverse=True):
            if p.name.lower().endswith(suffix):
                stem = p.with_name(p.name[: -len(suffix)])
                break
        found = {}
        for suffix in SUFFIXES:
            for candidate in (
                stem.with_name(stem.name + suffix),
                stem.with_name(stem.name + suffix.upper()),
            ):
                if candidate.exists():
                    found[suffix] = candidate
                    break
        return found
    out: dict[str, Path] = {}
    for item in source:
        p = Path(item)
        matched = next(
            (s for s in sorted(SUFFIXES, key=len, reverse=True) if p.name.lower().endswith(s)), None
        )
        if matched is None:
            raise ValueError(f"{p}: not a WAMIT output file (suffixes {SUFFIXES})")
        out[matched] = p
    return out


def _check_same_grid(path_a: Path, w_a: FloatArray, path_b: Path, w_b: FloatArray) -> None:
    if w_a.shape != w_b.shape or not np.allclose(w_a, w_b, rtol=1e-6, atol=0.0):
        raise WamitFormatError(
            f"frequencies differ between {path_a} ({w_a.size}) and {path_b} ({w_b.size})"
        )


def read_wamit(
    source: PathLike | Mapping[str, PathLike] | Sequence[PathLike],
    *,
    ulen: float = 1.0,
    rho: float = RHO_SEAWATER,
    g: float = G,
    water_depth: float = np.inf,
    body_names: Sequence[str] | None = None,
    reference_points: npt.ArrayLike | None = None,
    iperout: int = 1,
    excitation: str = "diffraction",
    mass: npt.ArrayLike | None = None,
    cog: npt.ArrayLike | None = None,
    hst_buoyancy_only: bool = False,
    hydrostatic_stiffness: npt.ArrayLike | None = None,
    capytaine_transposed: bool = False,
    checks: CheckMode = "raise",
) -> HydroDatabase:
    """Read a WAMIT run into a :class:`HydroDatabase` (SI, Liftcast conventions).

    Parameters
    ----------
    source : the run's stem (``'dir/run'`` or any of its files, e.g. ``'dir/run.1'``), a
        mapping ``{'1': path, '3': path, 'hst': path}`` or a list of file paths.
    ulen : [m] WAMIT's ULEN (length used to non-dimensionalise).
    rho, g : [kg/m^3], [m/s^2] of the run (the files do not record them).
    water_depth : [m] of the run, ``inf`` for deep water.
    body_names : one name per body; default ``body1 .. bodyN``.
    reference_points : (N, 3) [m] origin of each body's coordinates (XBODY) in the global
        frame: the points the coefficients refer to. Default all zero.
    iperout : meaning of the first column (1 period, 2 ω, 3 ω²L/g, 4 finite-depth kL).
    excitation : ``'diffraction'`` reads ``.3``, ``'haskind'`` reads ``.2``.
    mass, cog : (N,) [kg] and (N, 3) [m] (global frame) of the bodies in the WAMIT run,
        used to remove the weight terms from ``.hst``.
    hst_buoyancy_only : the ``.hst`` holds buoyancy only (e.g. written by
        :func:`write_wamit` without mass): take it as is.
    hydrostatic_stiffness : (n, n) [SI] buoyancy-only matrix to use when there is no
        ``.hst`` file.
    capytaine_transposed : the ``.1`` file comes from Capytaine's WAMIT exporter, whose
        indices are transposed.
    checks : ``'raise'`` refuses a database with import-check errors, ``'warn'`` only
        logs them, ``'off'`` skips the checks.

    Raises
    ------
    WamitFormatError : a malformed line (file and line named) or inconsistent files.
    HydroCheckError : the import checks found errors (with ``checks='raise'``).
    """
    paths = _resolve_paths(source)
    if ".1" not in paths:
        raise WamitFormatError(f"no .1 file (added mass and damping) found for {source}")
    exc_suffix = {"diffraction": ".3", "haskind": ".2"}.get(excitation)
    if exc_suffix is None:
        raise ValueError(f"excitation must be 'diffraction' or 'haskind', got {excitation!r}")
    if exc_suffix not in paths:
        other = ".2" if exc_suffix == ".3" else ".3"
        hint = f" (a {other} file exists: choose excitation accordingly)" if other in paths else ""
        raise WamitFormatError(f"no {exc_suffix} file (excitation) found for {source}{hint}")
    if not (ulen > 0 and rho > 0 and g > 0):
        raise ValueError("ulen, rho and g must be positive")
    n_dof = None if body_names is None else 6 * len(body_names)
    rad = read_wamit_1(
        paths[".1"],
        iperout=iperout,
        ulen=ulen,
        g=g,
        water_depth=water_depth,
        n_dof=n_dof,
        capytaine_transposed=capytaine_transposed,
    )

    def read3(p: Path) -> Wamit3:
        return read_wamit_3(
            p, iperout=iperout, ulen=ulen, g=g, water_depth=water_depth, n_dof=n_dof
        )

    exc = read3(paths[exc_suffix])
    parts3 = {
        name: read3(paths[suffix])
        for suffix, name in ((".3fk", "froude_krylov"), (".3sc", "diffraction"))
        if suffix in paths
    }
    c_bar = read_wamit_hst(paths[".hst"], n_dof=n_dof) if ".hst" in paths else None
    if n_dof is None:
        # Files list only the modes they have values for: size by the largest index seen.
        sizes = [rad.a_bar.shape[-1], exc.x_bar.shape[-1]]
        sizes += [p.x_bar.shape[-1] for p in parts3.values()]
        sizes += [] if c_bar is None else [c_bar.shape[0]]
        n_dof = max(sizes)
    rad, exc = _pad1(rad, n_dof), _pad3(exc, n_dof)
    parts3 = {k: _pad3(v, n_dof) for k, v in parts3.items()}
    if c_bar is not None and c_bar.shape[0] < n_dof:
        c_bar = np.pad(c_bar, ((0, n_dof - c_bar.shape[0]),) * 2)
    nb = n_dof // 6
    names = (
        tuple(body_names) if body_names is not None else tuple(f"body{b + 1}" for b in range(nb))
    )
    if len(names) != nb:
        raise ValueError(f"body_names has {len(names)} names for {nb} bodies in the files")
    refs = (
        np.zeros((nb, 3)) if reference_points is None else np.asarray(reference_points, dtype=float)
    )
    if refs.size == 3 and nb == 1:
        refs = refs.reshape(1, 3)
    if refs.shape != (nb, 3):
        raise ValueError(f"reference_points must have shape ({nb}, 3) [m], got {refs.shape}")
    _check_same_grid(paths[".1"], rad.omega, paths[exc_suffix], exc.omega)
    omega = rad.omega
    s_rad = _radiation_scale(n_dof, rho, ulen)
    s_exc = _excitation_scale(n_dof, rho, g, ulen)
    parts = {}
    for name, part in parts3.items():
        suffix = ".3fk" if name == "froude_krylov" else ".3sc"
        _check_same_grid(paths[".1"], omega, paths[suffix], part.omega)
        if part.beta_deg.shape != exc.beta_deg.shape or not np.allclose(
            part.beta_deg, exc.beta_deg
        ):
            raise WamitFormatError(
                f"headings differ between {paths[exc_suffix]} and {paths[suffix]}"
            )
        parts[name] = part.x_bar * s_exc
    if len(parts) == 1:
        LOG.info("%s: only one of .3fk/.3sc present; excitation parts not kept", source)
        parts = {}

    provenance = {
        "format": "wamit",
        "source": ", ".join(str(p) for p in paths.values()),
        "ulen_m": f"{ulen:g}",
        "iperout": str(iperout),
        "excitation": f"{excitation} ({exc_suffix})",
    }
    if c_bar is not None:
        c = c_bar * _stiffness_scale(n_dof, rho, g, ulen)
        if hst_buoyancy_only:
            provenance["hydrostatics"] = ".hst taken as buoyancy-only (hst_buoyancy_only=True)"
        elif mass is not None and cog is not None:
            m, cg = _body_arrays(mass, cog, nb)
            c = c - weight_stiffness(m, cg, refs, g)
            provenance["hydrostatics"] = (
                "weight terms removed from .hst with mass "
                + ", ".join(f"{x:.6g}" for x in m)
                + " kg and cog "
                + "; ".join(" ".join(f"{v:.6g}" for v in row) for row in cg)
                + " m"
            )
        else:
            raise ValueError(
                f"{paths['.hst']}: WAMIT's .hst includes the weight terms (-m g z_G in "
                "C(4,4), C(5,5); m g x_G, m g y_G in C(4,6), C(5,6)) of the run's mass and "
                "centre of gravity. Pass mass= and cog= to remove them, or "
                "hst_buoyancy_only=True if the file holds buoyancy only."
            )
    elif hydrostatic_stiffness is not None:
        c = np.asarray(hydrostatic_stiffness, dtype=float)
        provenance["hydrostatics"] = "buoyancy-only matrix given by the caller"
    else:
        raise WamitFormatError(f"no .hst file found for {source}; pass hydrostatic_stiffness=")

    a_inf = None if rad.a_bar_inf is None else rad.a_bar_inf * s_rad
    if rad.a_bar_zero is not None:
        LOG.info("%s: zero-frequency added mass (PER=-1) read but not kept", paths[".1"])
    db = HydroDatabase(
        omega=omega,
        beta=np.deg2rad(exc.beta_deg),
        body_names=names,
        added_mass=rad.a_bar * s_rad[None],
        radiation_damping=rad.b_bar * s_rad[None] * omega[:, None, None],
        excitation=exc.x_bar * s_exc,
        hydrostatic_stiffness=c,
        reference_points=refs,
        water_depth=float(water_depth),
        rho=float(rho),
        g=float(g),
        froude_krylov=parts.get("froude_krylov"),
        diffraction=parts.get("diffraction"),
        added_mass_infinite=a_inf,
        provenance=provenance,
    )
    apply_checks(check_hydro_database(db), source=str(paths[".1"].with_suffix("")), mode=checks)
    return db


def _fmt(x: float, precision: int) -> str:
    # Below 1e-99 Python prints a 3-digit exponent that fills the column and runs into
    # its neighbour; such values are zero at any print precision.
    return f"{x if abs(x) >= 1e-99 else 0.0:{precision + 8}.{precision}E}"


def _complex_lines(per: FloatArray, order: npt.NDArray[np.intp], beta_deg: FloatArray,
                   x_bar: ComplexArray, precision: int) -> list[str]:
    """Lines ``PER BETA I Mod Pha Re Im`` of a ``.2/.3/.4`` file, frequencies in ``order``."""
    lines = []
    for k in order:
        for m, b in enumerate(beta_deg):
            for i in range(x_bar.shape[2]):
                x = complex(x_bar[k, m, i])
                pha = math.degrees(math.atan2(x.imag, x.real))
                lines.append(
                    f"{_fmt(per[k], precision)}{_fmt(b, precision)}{i + 1:6d}"
                    f"{_fmt(abs(x), precision)}{_fmt(pha, precision)}"
                    f"{_fmt(x.real, precision)}{_fmt(x.imag, precision)}"
                )
    return lines


def write_wamit(
    db: HydroDatabase,
    stem: PathLike,
    *,
    ulen: float = 1.0,
    iperout: int = 1,
    mass: npt.ArrayLike | None = None,
    cog: npt.ArrayLike | None = None,
    precision: int = 6,
    excitation: str = "diffraction",
) -> dict[str, Path]:
    """Write ``db`` as WAMIT numeric output files ``stem.1``, ``stem.3`` (or ``.2``), ``.hst``.

    Values are non-dimensionalised with ``db.rho``, ``db.g`` and ``ulen`` and printed in
    WAMIT's layout with ``precision`` digits after the point (WAMIT prints 6). ``.3fk``
    and ``.3sc`` are written when the database holds the excitation parts, and the
    ``PER = 0`` rows of ``.1`` when it holds the infinite-frequency added mass.
    With ``mass`` and ``cog`` the ``.hst`` includes the weight terms, as WAMIT's does;
    without them it holds buoyancy only (read it back with ``hst_buoyancy_only=True``).
    Returns the written paths by suffix.
    """
    stem = Path(stem)
    n = db.n_dof
    per = _from_omega(db.omega, iperout, ulen, db.g, db.water_depth)
    s_rad = _radiation_scale(n, db.rho, ulen)
    s_exc = _excitation_scale(n, db.rho, db.g, ulen)
    ii, jj = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    out: dict[str, Path] = {}

    lines = []
    if db.added_mass_infinite is not None:
        a = db.added_mass_infinite / s_rad
        lines += [
            f"{_fmt(0.0, precision)}{i + 1:6d}{j + 1:6d}{_fmt(a[i, j], precision)}"
            for i, j in zip(ii.ravel(), jj.ravel(), strict=True)
        ]
    a_bar = db.added_mass / s_rad[None]
    b_bar = db.radiation_damping / (s_rad[None] * db.omega[:, None, None])
    order = np.argsort(per) if iperout == 1 else np.arange(per.size)
    for k in order:
        lines += [
            f"{_fmt(per[k], precision)}{i + 1:6d}{j + 1:6d}"
            f"{_fmt(a_bar[k, i, j], precision)}{_fmt(b_bar[k, i, j], precision)}"
            for i, j in zip(ii.ravel(), jj.ravel(), strict=True)
        ]
    out[".1"] = stem.with_name(stem.name + ".1")
    out[".1"].write_text("\n".join(lines) + "\n", encoding="utf-8")

    exc_suffix = {"diffraction": ".3", "haskind": ".2"}[excitation]
    beta_deg = np.rad2deg(db.beta)
    for suffix, values in (
        (exc_suffix, db.excitation),
        (".3fk", db.froude_krylov),
        (".3sc", db.diffraction),
    ):
        if values is None:
            continue
        lines = _complex_lines(per, order, beta_deg, values / s_exc, precision)
        out[suffix] = stem.with_name(stem.name + suffix)
        out[suffix].write_text("\n".join(lines) + "\n", encoding="utf-8")

    c = db.hydrostatic_stiffness.copy()
    if mass is not None or cog is not None:
        if mass is None or cog is None:
            raise ValueError("give both mass and cog to write the weight terms")
        masses, cg = _body_arrays(mass, cog, db.n_bodies)
        c = c + weight_stiffness(masses, cg, db.reference_points, db.g)
    c_bar = c / _stiffness_scale(n, db.rho, db.g, ulen)
    out[".hst"] = stem.with_name(stem.name + ".hst")
    out[".hst"].write_text(
        "\n".join(
            f"{i + 1:6d}{j + 1:6d}{_fmt(c_bar[i, j], precision)}"
            for i, j in zip(ii.ravel(), jj.ravel(), strict=True)
        )
        + "\n",
        encoding="utf-8",
    )
    return out


# -- motions (.4) ---------------------------------------------------------------------------
def read_wamit_4(
    path: PathLike,
    *,
    ulen: float = 1.0,
    g: float = G,
    water_depth: float = np.inf,
    iperout: int = 1,
    body: int = 0,
    origin: npt.ArrayLike = (0.0, 0.0, 0.0),
    checks: CheckMode = "raise",
) -> DisplacementRAO:
    """Read the motion RAOs of one body from a WAMIT ``.4`` file.

    Parameters
    ----------
    path : the ``.4`` file (``PER BETA I Mod Pha Re Im``, as ``.3``).
    ulen : [m] WAMIT's ULEN; rotations are ``ξ̄ / ULEN`` [rad/m].
    g, water_depth : [m/s²], [m] of the run, for ``iperout`` 3 and 4.
    iperout : meaning of the first column (1 period, 2 ω, 3 ω²L/g, 4 finite-depth kL).
    body : 0-based index of the body in a multi-body run (modes ``6 body + 1 ..``).
    origin : (3,) [m] the body's coordinate origin (XBODY) in the global frame: the point
        whose motion the RAOs give.
    checks : ``'raise'``, ``'warn'`` or ``'off'`` for the RAO import checks
        (frequencies, headings, long-wave limits).

    Returns
    -------
    DisplacementRAO [m/m, rad/m], exp(+iωt), phase relative to the crest at the global
    origin, headings the propagation direction: WAMIT's conventions are Liftcast's.
    """
    if not ulen > 0:
        raise ValueError("ulen must be positive")
    src = Path(path)
    w4 = read_wamit_3(src, iperout=iperout, ulen=ulen, g=g, water_depth=water_depth)
    n_bodies = w4.x_bar.shape[2] // 6
    if not 0 <= body < n_bodies:
        raise WamitFormatError(f"{src}: body {body} out of range 0..{n_bodies - 1}")
    values = w4.x_bar[:, :, 6 * body:6 * body + 6] / _motion_scale(ulen)
    rao = DisplacementRAO(omega=w4.omega, beta=np.deg2rad(w4.beta_deg), values=values,
                          origin=np.asarray(origin, dtype=float),
                          provenance={"source": str(src), "format": "wamit-4",
                                      "ulen_m": f"{ulen:g}", "body": str(body)})
    apply_checks(check_rao(rao, water_depth=water_depth, g=g), source=str(src), mode=checks)
    return rao


def write_wamit_4(
    rao: DisplacementRAO,
    path: PathLike,
    *,
    ulen: float = 1.0,
    iperout: int = 1,
    g: float = G,
    water_depth: float = np.inf,
    precision: int = 6,
) -> Path:
    """Write one body's displacement RAOs as a WAMIT ``.4`` file (modes 1-6).

    The RAOs must be about the body's coordinate origin (``rao.origin``) with phases
    relative to the crest at the global origin, as WAMIT's are. Returns the path.
    """
    path = Path(path)
    per = _from_omega(rao.omega, iperout, ulen, g, water_depth)
    x_bar = rao.values * _motion_scale(ulen)
    beta_deg = np.rad2deg(rao.beta)
    order = np.argsort(per) if iperout == 1 else np.arange(per.size)
    lines = _complex_lines(per, order, beta_deg, x_bar, precision)
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def _motion_scale(ulen: float) -> FloatArray:
    """Factor from dimensional RAOs to WAMIT's ``ξ̄``: 1 for translations, L for rotations."""
    return np.array([1.0, 1.0, 1.0, ulen, ulen, ulen])

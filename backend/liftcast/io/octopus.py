"""Octopus spectral CSV (as wavespectra's ``to_octopus`` writes it) reader.

One block per site, each a header and ``nrecs`` records::

    Forecast valid for 01-Mar-2024 00:00:00
    nfreqs,32
    ndir,24
    nrecs,3
    Latitude,-6.000000
    Longitude,11.500000
    Depth,-99999.00                       water depth [m] (-99999 = unknown)

    CCYYMM,DDHHmm,LPoint,WD,WS,ETot,TZ,VMD,...,HSig,DomDr,AngSpr,Tau
    202403,'010000,spec_20240301_00z,...    time (UTC), site id, integrated parameters
    freq,0.0350000,...,0.6718000,anspec   frequencies [Hz]
    0,e(f1,θ1),...,e(fn,θ1),Σ_f e,        one row per direction [deg, integer]:
    ...                                   variance per (f, θ) bin [m²], then its sum
    fSpec,...                             variance per frequency bin [m²]
    den,...                               1-D density [m²/Hz]

The bins hold **variance** [m²], not a density: wavespectra writes ``E(f, θ) Δf Δθ``
with ``Δf = numpy.gradient(f)`` and ``Δθ`` the first direction step. Directions are
nautical **coming-from** (wavespectra's convention; ``VMD``/``DomDr`` in the same
frame). Missing values are -99999.

The reader keeps each bin's variance: ``S(ω_i, θ_j) = e_ij / (Δω_i Δθ_j)`` with
Liftcast's own bin widths (trapezoidal in ω = 2πf, circular in θ,
:class:`~liftcast.core.spectrum2d.DirectionalSpectrum`), so ``energy_per_bin`` returns
the file's numbers and ``m0 = Σ e`` exactly. wavespectra's ``read_octopus`` divides by
its ``Δf Δθ`` instead; densities differ at the first and last frequency (Δf one step
there, half a step here) and agree elsewhere on a uniform direction grid.
"""

from __future__ import annotations

import logging
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from liftcast.core.seastate import Location, SeaStateSeries
from liftcast.core.spectrum2d import DirectionalSpectrum, circular_bin_widths, trapezoid_weights
from liftcast.errors import InputError
from liftcast.io.text_lines import TokenLines, read_text

LOG = logging.getLogger(__name__)

TWO_PI = 2.0 * np.pi
MISSING: float = -99999.0
#: A header HSig further than this (relative) from 4√m0 of the bins is logged.
HS_MISMATCH: float = 0.1
_HEADER_KEYS = ("nfreqs", "ndir", "nrecs", "Latitude", "Longitude", "Depth")
_LPOINT_TIME = re.compile(r"_\d{8}_\d{2}z$", re.IGNORECASE)


@dataclass(frozen=True, eq=False)
class _Site:
    """One site block as in the file: bins [m²] per record (NaN = missing)."""

    latitude: float
    longitude: float
    depth: float
    times: npt.NDArray[np.datetime64]
    lpoint: str
    hsig: npt.NDArray[np.float64]  # header HSig [m] per record
    freq_hz: npt.NDArray[np.float64]
    dir_deg: npt.NDArray[np.float64]
    energy: npt.NDArray[np.float64]  # (nrecs, nf, nd) [m²]


class _Lines(TokenLines):
    """Non-blank lines split on commas (trailing empty cells dropped), with numbers."""

    strip = "'"

    def __init__(self, text: str, src: str) -> None:
        items: list[tuple[int, list[str]]] = []
        for i, ln in enumerate(text.splitlines()):
            if not ln.strip():
                continue
            cells = [c.strip() for c in ln.split(",")]
            while cells and not cells[-1]:
                cells.pop()
            items.append((i + 1, cells))
        super().__init__(items, src)


def _header_value(lines: _Lines, key: str) -> tuple[int, float]:
    n, cells = lines.next(key, key)
    if cells[0].lower() != key.lower() or len(cells) < 2:
        raise lines.error(key, n, f"expected '{key},value', got {','.join(cells)!r}")
    return n, lines.number(cells[1], key, n)


def _count(lines: _Lines, key: str) -> int:
    n, value = _header_value(lines, key)
    if value != int(value) or value < 1:
        raise lines.error(key, n, f"must be a positive integer, got {value:g}")
    return int(value)


def _record_time(cells: list[str], columns: dict[str, int], lines: _Lines, n: int) -> np.datetime64:
    try:
        ym = cells[columns["CCYYMM"]].lstrip("'")
        dhm = cells[columns["DDHHmm"]].lstrip("'")
    except (KeyError, IndexError):
        raise lines.error("CCYYMM", n, "record has no CCYYMM, DDHHmm columns") from None
    if not (re.fullmatch(r"\d{6}", ym) and re.fullmatch(r"\d{6}", dhm)):
        raise lines.error("CCYYMM", n, f"expected CCYYMM and DDHHmm digits, got {ym!r}, {dhm!r}")
    stamp = f"{ym[:4]}-{ym[4:]}-{dhm[:2]}T{dhm[2:4]}:{dhm[4:]}"
    try:
        return np.datetime64(stamp, "ns")
    except ValueError:
        raise lines.error("CCYYMM", n, f"invalid date {ym} {dhm}") from None


def _read_site(lines: _Lines) -> _Site:
    n0, cells = lines.next("Forecast valid for", "a site header")
    if cells[0] == "CCYYMM":
        raise lines.error("nrecs", n0, "more records than the header's nrecs")
    if not cells[0].lower().startswith("forecast valid for"):
        raise lines.error(
            "Forecast valid for", n0, f"expected 'Forecast valid for ...', got {cells[0]!r}"
        )
    nf, nd, nrecs = (_count(lines, k) for k in _HEADER_KEYS[:3])
    (_, lat), (_, lon), (_, depth) = (_header_value(lines, k) for k in _HEADER_KEYS[3:])

    times: list[np.datetime64] = []
    hsig: list[float] = []
    energy = np.empty((nrecs, nf, nd))
    freq: npt.NDArray[np.float64] | None = None
    dirs: npt.NDArray[np.float64] | None = None
    lpoint = ""
    for r in range(nrecs):
        what = f"record {r + 1} of {nrecs}"
        if lines.peek() is None:
            raise InputError("nrecs", f"file ends after {r} of {nrecs} records", source=lines.src)
        n, names = lines.next("CCYYMM", f"the column names of {what}")
        if names[0] != "CCYYMM":
            raise lines.error("CCYYMM", n, f"expected the CCYYMM,DDHHmm,... header of {what}")
        columns = {c: i for i, c in enumerate(names)}
        n, cells = lines.next("CCYYMM", f"the parameters of {what}")
        times.append(_record_time(cells, columns, lines, n))
        if r == 0 and "LPoint" in columns and columns["LPoint"] < len(cells):
            lpoint = cells[columns["LPoint"]]
        i_hs = columns.get("HSig")
        hsig.append(
            lines.number(cells[i_hs], "HSig", n)
            if i_hs is not None and i_hs < len(cells)
            else np.nan
        )

        n_f, cells = lines.next("freq", f"the frequencies of {what}")
        if cells[0] != "freq":
            raise lines.error("freq", n_f, f"expected the 'freq,...' row of {what}")
        anspec = cells[-1].lower() == "anspec"  # rows then end with their sum
        values = cells[1:-1] if anspec else cells[1:]
        if len(values) != nf:
            raise lines.error("freq", n_f, f"{len(values)} frequencies, nfreqs says {nf}")
        f_rec = np.array([lines.number(v, "freq", n_f) for v in values])
        if freq is None:
            if not np.all(np.isfinite(f_rec)) or np.any(f_rec <= 0) or np.any(np.diff(f_rec) <= 0):
                raise lines.error(
                    "freq", n_f, "frequencies must be finite, > 0 Hz and strictly increasing"
                )
            freq = f_rec
        elif not np.allclose(f_rec, freq, rtol=0.0, atol=1e-7):
            raise lines.error("freq", n_f, "frequencies differ from the first record")

        d_rec = np.empty(nd)
        for j in range(nd):
            n_e, cells = lines.next("energy", f"direction row {j + 1} of {nd} of {what}")
            # direction, nf bin values, then (as wavespectra writes) their sum 'anspec'
            if len(cells) != 1 + nf + anspec:
                raise lines.error(
                    "energy",
                    n_e,
                    f"{len(cells) - 1} values in direction row {j + 1}, expected "
                    f"{nf + anspec} ({nf} bins{' and their anspec sum' if anspec else ''})",
                )
            d_rec[j] = lines.number(cells[0], "energy", n_e)
            row = np.array([lines.number(c, "energy", n_e) for c in cells[1 : nf + 1]])
            missing = row == MISSING
            if np.any(row[~missing] < 0):
                raise lines.error("energy", n_e, "negative variance in a spectral bin")
            energy[r, :, j] = np.where(missing, np.nan, row)
        if dirs is None:
            dirs = d_rec
        elif not np.array_equal(d_rec, dirs):
            raise InputError(
                "energy", f"directions of {what} differ from the first record", source=lines.src
            )
        # fSpec and den rows are derived from the bins: skipped.
        while (nxt := lines.peek()) is not None and nxt[0] in ("fSpec", "den"):
            lines.next("fSpec", "fSpec")
    assert freq is not None and dirs is not None
    return _Site(
        latitude=lat,
        longitude=lon,
        depth=depth,
        times=np.array(times, dtype="datetime64[ns]"),
        lpoint=lpoint,
        hsig=np.array(hsig),
        freq_hz=freq,
        dir_deg=dirs,
        energy=energy,
    )


def read_octopus(
    path: str | Path, *, site: int | None = None, name: str | None = None
) -> SeaStateSeries:
    """Read one site of an Octopus spectral file (``.gz`` too).

    Parameters
    ----------
    path : the Octopus CSV file.
    site : 0-based index of the site block; required when the file holds several.
    name : name of the series (default: the ``LPoint`` id without its time suffix,
        else the file name).

    Returns
    -------
    SeaStateSeries of spectral steps: ω [rad/s], nautical coming-from directions [rad]
    sorted in [0, 2π), density [m² s/rad²] whose ``energy_per_bin`` is the file's bin
    variance [m²]; location from ``Latitude``/``Longitude``/``Depth``. Records with a
    missing (-99999) bin are dropped (logged); a header ``HSig`` more than 10 % off
    ``4√m0`` is logged.

    Raises
    ------
    liftcast.errors.InputError
        Naming the row label (``nfreqs``, ``freq``, ``energy``, ``CCYYMM``, ...) and
        the line: truncated file (fewer records than ``nrecs``), wrong number of values
        in a row, non-increasing frequencies, duplicate directions, negative variance,
        bad or non-increasing times, ambiguous site.
    """
    p = Path(path)
    src = str(p)
    lines = _Lines(read_text(p), src)
    if lines.peek() is None:
        raise InputError("$", "empty file", source=src)
    sites: list[_Site] = []
    while lines.peek() is not None:
        sites.append(_read_site(lines))
    if site is None:
        if len(sites) != 1:
            raise InputError(
                "site", f"the file holds {len(sites)} sites; choose one (0-based)", source=src
            )
        site = 0
    if not 0 <= site < len(sites):
        raise InputError("site", f"index {site} out of range 0..{len(sites) - 1}", source=src)
    s = sites[site]

    if not np.all(np.isfinite(s.dir_deg)):
        raise InputError("energy", "directions must be finite", source=src)
    order = np.argsort(np.mod(s.dir_deg, 360.0), kind="stable")
    from_deg = np.mod(s.dir_deg, 360.0)[order]
    if np.any(np.diff(from_deg) <= 0):
        raise InputError("energy", "duplicate directions", source=src)
    energy = s.energy[..., order]
    ok = np.all(np.isfinite(energy), axis=(1, 2))
    if not np.all(ok):
        LOG.warning(
            "%s: %d record(s) with missing bins dropped, first %s",
            src,
            int(np.sum(~ok)),
            s.times[~ok][0],
        )
    if not np.any(ok):
        raise InputError("energy", "every record has missing bins", source=src)
    omega = TWO_PI * s.freq_hz
    theta = np.deg2rad(from_deg)
    widths = trapezoid_weights(omega)[:, None] * circular_bin_widths(theta)[None, :]
    spectra = DirectionalSpectrum(omega, theta, energy[ok] / widths)

    hs = spectra.hs()
    header_hs = s.hsig[ok]
    off = np.isfinite(header_hs) & (np.abs(header_hs - hs) > HS_MISMATCH * np.maximum(hs, 1e-6))
    if np.any(off):
        LOG.warning(
            "%s: header HSig differs by more than %.0f %% from 4√m0 of the bins at %d record(s)",
            src,
            100 * HS_MISMATCH,
            int(np.sum(off)),
        )
    label = _LPOINT_TIME.sub("", s.lpoint) or p.name.removesuffix(".gz").rsplit(".", 1)[0]
    loc = Location(
        name=label,
        latitude_deg=s.latitude if -90.0 <= s.latitude <= 90.0 else None,
        longitude_deg=s.longitude if -180.0 <= s.longitude <= 360.0 else None,
        water_depth_m=s.depth if s.depth > 0 else None,  # -99999: unknown
    )
    try:
        return SeaStateSeries.from_spectra(
            s.times[ok],
            spectra,
            name=name if name is not None else label,
            source=f"Octopus spectral file {p.name}",
            location=loc,
        )
    except ValueError as exc:
        raise InputError("CCYYMM", str(exc), source=src) from None

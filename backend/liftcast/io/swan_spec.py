"""SWAN spectral ASCII files (``SWAN   1``, ``SPECOUT``/``NESTOUT`` output): reader and writer.

The layout is that of the SWAN user manual, appendix "Spectrum files, input and
output", as SWAN itself writes it (``SWSPEC``/``WRSPEC``/``SWCMSP`` in its source) and
as wavespectra's ``to_swan`` writes it. Keyword lines carry a free description after
the keyword; ``$`` lines are comments::

    SWAN   1                    file version (only 1 exists)
    TIME / 1                    optional: time-dependent, time coding option 1
    LONLAT or LOCATIONS / n     n lines "x y [name]": lon/lat [deg] or x/y [m]
    AFREQ or RFREQ / nf         nf lines: absolute or relative frequency [Hz]
    NDIR or CDIR / nd           2-D only, nd lines [deg]: nautical coming-from, or
                                Cartesian going-to (counter-clockwise from the x axis)
    QUANT / nq                  per quantity three lines: name, unit, exception value
    per time step: "yyyymmdd.hhmmss" (if TIME), then per location
      2-D: FACTOR / f / nf rows of nd integers (density = f × integer), or ZERO, or NODATA
      1-D: LOCATION i / nf rows "density direction spread", or NODATA

2-D files hold one quantity: ``VaDens`` (variance density, m²/Hz/degr) or ``EnDens``
(energy density, J/m²/Hz/degr, i.e. ρ g × variance; converted with SWAN's default
ρ = 1025 kg/m³ and g = 9.81 m/s², ``rho=`` to override ρ). 1-D files hold three per
frequency: ``VaDens``/``EnDens`` [m²/Hz or J/m²/Hz], the mean direction ``CDIR``
(Cartesian going-to) or ``NDIR`` (nautical coming-from) [degr], and ``DSPRDEGR``, the
circular spread ``σ = √(2 − 2 r1)`` [degr] (Kuik et al., 1988, as ``SWCMSP`` computes
it). SWAN writes the exception values in a 1-D row where the energy is below 1e-12,
so there they mean *no energy*; it never writes them into a 2-D table (``ZERO`` or
``NODATA`` instead), so there an exception value means *unknown*.

The reader turns this into Liftcast's conventions (``docs/conventions.md``): ω = 2πf
[rad/s], nautical coming-from directions [rad] sorted in [0, 2π) (``θ_from = 270° −
θ_cart``, the x axis pointing East as SWAN assumes), density per rad/s per rad
``S(ω, θ) = E(f, θ_deg) (180/π) / 2π``. A 1-D file is spread out over directions by the
cos-2s distribution of its mean direction and spread (:mod:`liftcast.core.directional`),
keeping the energy of each frequency exactly.
"""

from __future__ import annotations

import logging
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from liftcast.core.conventions import cartesian_to_nautical_deg, going_to_from_coming_from_deg
from liftcast.core.directional import (
    Method,
    directional_spectrum_from_moments,
    moments_from_kuik,
)
from liftcast.core.seastate import Location, SeaStateSeries, as_utc_datetime64
from liftcast.core.spectrum2d import DirectionalSpectrum
from liftcast.errors import InputError
from liftcast.io.text_lines import TokenLines, read_text

LOG = logging.getLogger(__name__)

TWO_PI = 2.0 * np.pi
#: [kg/m³] and [m/s²]: SWAN's defaults (command SET), by which EnDens = ρ g VaDens.
SWAN_RHO: float = 1025.0
SWAN_GRAV: float = 9.81
#: Significant digits of the scaled integers (SWAN's DEC_SPEC): the largest is ~9901.
SCALED_DIGITS: int = 4
#: [rad] direction grid of a spectrum rebuilt from a 1-D file (every 5°).
DEFAULT_DIRECTIONS = np.deg2rad(np.arange(0.0, 360.0, 5.0))
#: Locations given as "x,y" match a file location within this distance [deg or m].
LOCATION_TOLERANCE: float = 1e-4

_TIME = re.compile(r"^(\d{4})(\d{2})(\d{2})\.(\d{2})(\d{2})(\d{2})$")
_DENSITY_UNITS = {  # quantity -> (unit of a 2-D file, unit of a 1-D file)
    "VADENS": ("m2/hz/degr", "m2/hz"),
    "ENDENS": ("j/m2/hz/degr", "j/m2/hz"),
}


@dataclass(frozen=True)
class SwanQuantity:
    """One ``QUANT`` entry: name as written, unit, exception value."""

    name: str
    unit: str
    exception: float


@dataclass(frozen=True, eq=False)
class SwanHeader:
    """What the header of a SWAN spectral file declares (units as in the file)."""

    time_coded: bool
    spherical: bool  # LONLAT (lon/lat, degrees) rather than LOCATIONS (x/y, metres)
    locations: tuple[tuple[float, float, str], ...]  # (x, y, name or "")
    relative_frequency: bool  # RFREQ
    frequency_hz: npt.NDArray[np.float64]
    direction_keyword: str | None  # "NDIR", "CDIR", or None for a 1-D file
    direction_deg: npt.NDArray[np.float64] | None
    quantities: tuple[SwanQuantity, ...]

    @property
    def two_d(self) -> bool:
        return self.direction_keyword is not None

    @property
    def cartesian(self) -> bool:
        """Directions (the grid, or a 1-D file's mean direction) are Cartesian going-to."""
        if self.two_d:
            return self.direction_keyword == "CDIR"
        return any(q.name.upper() == "CDIR" for q in self.quantities)


class _Lines(TokenLines):
    """Non-blank, non-comment lines with their 1-based numbers, read in order."""

    def __init__(self, text: str, src: str) -> None:
        super().__init__([
            (i + 1, ln.split())
            for i, ln in enumerate(text.splitlines())
            if ln.strip() and not ln.lstrip().startswith("$")
        ], src)

    def peek_keyword(self) -> str | None:
        tokens = self.peek()
        return None if tokens is None else tokens[0].upper()

    def skip(self, n_lines: int, field: str, what: str) -> None:
        if self.pos + n_lines > len(self.items):
            raise InputError(field, f"file ends inside {what}", source=self.src)
        self.pos += n_lines

    def count(self, field: str) -> int:
        n, tok = self.next(field, f"the number of {field} entries")
        try:
            value = int(tok[0])
        except ValueError:
            raise self.error(field, n, f"expected a count, got {tok[0]!r}") from None
        if value < 0:
            raise self.error(field, n, f"negative count {value}")
        return value

    def column(self, field: str, n_values: int, what: str) -> npt.NDArray[np.float64]:
        """``n_values`` lines, one number each (the first token)."""
        out = np.empty(n_values)
        for i in range(n_values):
            n, tok = self.next(field, f"{what} {i + 1} of {n_values}")
            out[i] = self.number(tok[0], field, n)
        return out

    def rows(self, field: str, n_rows: int, n_cols: int, what: str) -> npt.NDArray[np.float64]:
        """``n_rows`` lines of exactly ``n_cols`` numbers."""
        out = np.empty((n_rows, n_cols))
        for i in range(n_rows):
            n, tok = self.next(field, f"row {i + 1} of {n_rows} of {what}")
            if len(tok) != n_cols:
                raise self.error(
                    field, n, f"{len(tok)} values in row {i + 1} of {what}, expected {n_cols}"
                )
            out[i] = [self.number(t, field, n) for t in tok]
        return out


def _expect(lines: _Lines, keywords: tuple[str, ...], what: str) -> tuple[int, str]:
    n, tok = lines.next(keywords[0], what)
    key = tok[0].upper()
    if key not in keywords:
        raise lines.error(keywords[0], n, f"expected {' or '.join(keywords)}, got {tok[0]!r}")
    return n, key


def _read_header(lines: _Lines) -> SwanHeader:
    n, tok = lines.next("SWAN", "the 'SWAN   1' first line")
    if tok[0].upper() != "SWAN":
        raise lines.error("SWAN", n, "not a SWAN spectral file (must start with 'SWAN   1')")
    if len(tok) < 2 or tok[1] != "1":
        raise lines.error("SWAN", n, f"unsupported version {' '.join(tok[1:2])!r}; only 1")

    time_coded = lines.peek_keyword() == "TIME"
    if time_coded:
        lines.next("TIME", "TIME")
        n, tok = lines.next("TIME", "the time coding option")
        if tok[0] != "1":
            raise lines.error(
                "TIME", n, f"time coding option {tok[0]!r}; only 1 (yyyymmdd.hhmmss) is read"
            )

    _, loc_key = _expect(lines, ("LONLAT", "LOCATIONS"), "LONLAT or LOCATIONS")
    locations = []
    for i in range(lines.count(loc_key)):
        n, tok = lines.next(loc_key, f"location {i + 1}")
        if len(tok) < 2:
            raise lines.error(loc_key, n, "expected two coordinates")
        x, y = (lines.number(t, loc_key, n) for t in tok[:2])
        # SWAN allows a name after the coordinates (and ignores it).
        locations.append((x, y, " ".join(tok[2:])))
    if not locations:
        raise InputError(loc_key, "no locations", source=lines.src)

    n_f, freq_key = _expect(lines, ("AFREQ", "RFREQ"), "AFREQ or RFREQ")
    freq = lines.column(freq_key, lines.count(freq_key), "frequency")
    if freq.size < 2:
        raise lines.error(freq_key, n_f, f"{freq.size} frequencies; at least 2 are needed")
    if not np.all(np.isfinite(freq)) or np.any(freq <= 0):
        raise lines.error(freq_key, n_f, "frequencies must be finite and > 0 Hz")
    bad = np.flatnonzero(np.diff(freq) <= 0)
    if bad.size:
        i = int(bad[0]) + 1
        raise lines.error(
            freq_key,
            n_f,
            f"frequencies must be strictly increasing: {freq[i]:g} Hz follows {freq[i - 1]:g} Hz",
        )

    dir_key: str | None = None
    dirs: npt.NDArray[np.float64] | None = None
    if lines.peek_keyword() in ("NDIR", "CDIR"):
        n_d, tok = lines.next("NDIR", "NDIR or CDIR")
        dir_key = tok[0].upper()
        dirs = lines.column(dir_key, lines.count(dir_key), "direction")
        if dirs.size < 2:
            raise lines.error(
                dir_key, n_d, f"{dirs.size} direction(s): a bin width needs at least 2"
            )
        if not np.all(np.isfinite(dirs)):
            raise lines.error(dir_key, n_d, "directions must be finite")

    _expect(lines, ("QUANT",), "QUANT")
    quantities = []
    for i in range(lines.count("QUANT")):
        _, name = lines.next("QUANT", f"the name of quantity {i + 1}")
        _, unit = lines.next("QUANT", f"the unit of quantity {i + 1}")
        n, exc = lines.next("QUANT", f"the exception value of quantity {i + 1}")
        quantities.append(SwanQuantity(name[0], unit[0], lines.number(exc[0], "QUANT", n)))
    return SwanHeader(
        time_coded=time_coded,
        spherical=loc_key == "LONLAT",
        locations=tuple(locations),
        relative_frequency=freq_key == "RFREQ",
        frequency_hz=freq,
        direction_keyword=dir_key,
        direction_deg=dirs,
        quantities=tuple(quantities),
    )


def _check_quantities(header: SwanHeader, src: str) -> tuple[int, int | None, int | None]:
    """Column of the density, of the mean direction and of the spread (1-D) in a row."""
    names = [q.name.upper() for q in header.quantities]
    dens = [i for i, nm in enumerate(names) if nm in _DENSITY_UNITS]
    unknown = [
        q.name
        for q in header.quantities
        if q.name.upper() not in (*_DENSITY_UNITS, "CDIR", "NDIR", "DSPRDEGR")
    ]
    if unknown or len(dens) != 1:
        raise InputError(
            "QUANT",
            f"unknown quantity {unknown[0]!r}; expected VaDens or EnDens"
            if unknown
            else f"expected one density quantity (VaDens or EnDens), got {names}",
            source=src,
        )
    i_dens = dens[0]
    unit = header.quantities[i_dens].unit.lower()
    expected = _DENSITY_UNITS[names[i_dens]][0 if header.two_d else 1]
    if unit != expected:
        raise InputError(
            "QUANT",
            f"unit {header.quantities[i_dens].unit!r} of {header.quantities[i_dens].name} "
            f"in a {'2' if header.two_d else '1'}-D file; expected {expected!r}",
            source=src,
        )
    if header.two_d:
        if len(names) != 1:
            raise InputError("QUANT", f"a 2-D file holds one quantity, got {names}", source=src)
        return i_dens, None, None
    dirs = [i for i, nm in enumerate(names) if nm in ("CDIR", "NDIR")]
    spread = [i for i, nm in enumerate(names) if nm == "DSPRDEGR"]
    if len(dirs) != 1 or len(spread) != 1:
        raise InputError(
            "QUANT",
            f"a 1-D file needs a density, CDIR or NDIR, and DSPRDEGR; got {names}",
            source=src,
        )
    for i in (dirs[0], spread[0]):
        if header.quantities[i].unit.lower() != "degr":
            raise InputError(
                "QUANT",
                f"unit {header.quantities[i].unit!r} of {header.quantities[i].name}; "
                "expected 'degr'",
                source=src,
            )
    return i_dens, dirs[0], spread[0]


def _parse_time(tok: str, lines: _Lines, lineno: int) -> np.datetime64:
    m = _TIME.match(tok)
    if not m:
        raise lines.error("date and time", lineno, f"expected yyyymmdd.hhmmss, got {tok!r}")
    y, mo, d, h, mi, s = m.groups()
    try:
        return np.datetime64(f"{y}-{mo}-{d}T{h}:{mi}:{s}", "ns")
    except ValueError:
        raise lines.error("date and time", lineno, f"invalid date {tok!r}") from None


def _read_block(
    lines: _Lines, header: SwanHeader, k: int, keep: bool, n_cols: int, excv: float
) -> npt.NDArray[np.float64] | None:
    """The table of location ``k`` at one time: raw numbers as in the file, scaled by
    the FACTOR (2-D); NaN for unknown values; ``None`` for NODATA. ``keep=False``
    only skips it."""
    nf = header.frequency_hz.size
    field = "FACTOR" if header.two_d else "LOCATION"
    n, tok = lines.next(field, f"the spectrum of location {k + 1}")
    key = tok[0].upper()
    if key == "NODATA":
        return None
    if key == "ZERO":
        return np.zeros((nf, n_cols))
    if header.two_d and key == "FACTOR":
        n_fac, ftok = lines.next("FACTOR", "the FACTOR value")
        factor = lines.number(ftok[0], "FACTOR", n_fac)
        if not (np.isfinite(factor) and factor > 0):
            raise lines.error("FACTOR", n_fac, f"factor must be finite and > 0, got {factor!r}")
        if not keep:  # rows are checked only where they are used
            lines.skip(nf, "FACTOR", f"the table of location {k + 1}")
            return None
        raw = lines.rows("FACTOR", nf, n_cols, f"the table of location {k + 1}")
        # An exception value marks an unknown entry, written scaled or unscaled.
        unknown = (raw == excv) | np.isclose(raw * factor, excv, rtol=1e-6, atol=0.0)
        if np.any(raw[~unknown] < 0):
            i = int(np.argwhere((raw < 0) & ~unknown)[0, 0])
            raise lines.error("FACTOR", n_fac + 1 + i, "negative spectral density")
        return np.where(unknown, np.nan, raw * factor)
    if not header.two_d and key == "LOCATION":
        if len(tok) > 1 and tok[1] != str(k + 1):
            raise lines.error("LOCATION", n, f"expected LOCATION {k + 1}, got {' '.join(tok)}")
        if not keep:
            lines.skip(nf, "LOCATION", f"the table of location {k + 1}")
            return None
        return lines.rows("LOCATION", nf, n_cols, f"the table of location {k + 1}")
    expected = "FACTOR, ZERO or NODATA" if header.two_d else "LOCATION or NODATA"
    raise lines.error(field, n, f"expected {expected}, got {tok[0]!r}")


def _read_tables(
    lines: _Lines, header: SwanHeader, k_sel: int, time_utc: object | None, i_dens: int
) -> tuple[npt.NDArray[np.datetime64], list[npt.NDArray[np.float64] | None]]:
    """Times (UTC) and the tables of location ``k_sel`` (``None`` where NODATA)."""
    src = lines.src
    n_cols = (
        header.direction_deg.size if header.direction_deg is not None else len(header.quantities)
    )
    excv = header.quantities[i_dens].exception
    times: list[np.datetime64] = []
    time_lines: list[int] = []
    tables: list[npt.NDArray[np.float64] | None] = []
    while lines.peek_keyword() is not None:
        if header.time_coded:
            n, tok = lines.next("date and time", "a time")
            times.append(_parse_time(tok[0], lines, n))
            time_lines.append(n)
        elif tables:
            n, tok = lines.next("TIME", "the end of the file")
            raise lines.error(
                "TIME", n, f"a stationary file (no TIME) holds one spectrum; found {tok[0]!r}"
            )
        for k in range(len(header.locations)):
            block = _read_block(lines, header, k, k == k_sel, n_cols, excv)
            if k == k_sel:
                tables.append(block)
    if not tables:
        raise InputError(
            "date and time" if header.time_coded else "FACTOR", "no spectra", source=src
        )
    if not header.time_coded:
        if time_utc is None:
            raise InputError(
                "time_utc", "a stationary file (no TIME) carries no time; pass time_utc", source=src
            )
        try:
            return as_utc_datetime64([time_utc]), tables
        except ValueError as exc:
            raise InputError("time_utc", str(exc)) from None
    if time_utc is not None:
        raise InputError("time_utc", "the file carries its own times (TIME)", source=src)
    t_arr = np.array(times, dtype="datetime64[ns]")
    bad = np.flatnonzero(np.diff(t_arr) <= np.timedelta64(0, "ns"))
    if bad.size:
        i = int(bad[0]) + 1
        raise lines.error("date and time", time_lines[i], f"{t_arr[i]} is not after {t_arr[i - 1]}")
    return t_arr, tables


def _select_location(
    header: SwanHeader, location: int | str | Sequence[float] | None, src: str
) -> int:
    locs = header.locations
    listed = ", ".join(f"{i}: {x:g},{y:g}" for i, (x, y, _) in enumerate(locs[:10]))
    listed += ", ..." if len(locs) > 10 else ""
    if location is None:
        if len(locs) != 1:
            raise InputError(
                "location",
                f"the file holds {len(locs)} locations ({listed}); choose one by index or as 'x,y'",
                source=src,
            )
        return 0
    if isinstance(location, int | np.integer) and not isinstance(location, bool):
        if not 0 <= int(location) < len(locs):
            raise InputError(
                "location", f"index {location} out of range 0..{len(locs) - 1}", source=src
            )
        return int(location)
    try:
        if isinstance(location, bool) or not isinstance(location, str | Sequence):
            raise TypeError
        parts = location.split(",") if isinstance(location, str) else list(location)
        x, y = (float(p) for p in parts)
    except (TypeError, ValueError):
        raise InputError(
            "location", f"expected an index or 'x,y', got {location!r}", source=src
        ) from None
    gaps = [np.hypot(x - lx, y - ly) for lx, ly, _ in locs]
    best = int(np.argmin(gaps))
    if gaps[best] > LOCATION_TOLERANCE:
        raise InputError("location", f"no location at {x:g},{y:g} ({listed})", source=src)
    return best


def _location(header: SwanHeader, k: int, label: str, src: str) -> Location:
    x, y, _ = header.locations[k]
    if not header.spherical:
        return Location(name=label)  # x/y in metres: no geographic position
    lon: float | None = x
    lat: float | None = y
    if not -90.0 <= y <= 90.0:
        LOG.warning("%s: latitude %r out of range; ignored", src, y)
        lat = None
    if not -180.0 <= x <= 360.0:
        LOG.warning("%s: longitude %r out of range; ignored", src, x)
        lon = None
    return Location(name=label, latitude_deg=lat, longitude_deg=lon)


def _nautical_from_deg(header: SwanHeader, values: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """File directions [deg] to nautical coming-from [deg] in [0, 360)."""
    d = np.asarray(values, dtype=float)
    if header.cartesian:
        return np.asarray(going_to_from_coming_from_deg(cartesian_to_nautical_deg(d)))
    return np.mod(d, 360.0)


def read_swan_spec(
    path: str | Path,
    *,
    location: int | str | Sequence[float] | None = None,
    name: str | None = None,
    time_utc: object | None = None,
    rho: float = SWAN_RHO,
    direction: npt.ArrayLike | None = None,
    method: Method = "cos2s",
) -> SeaStateSeries:
    """Read one location of a SWAN spectral ASCII file (2-D or 1-D; ``.gz`` too).

    Parameters
    ----------
    path : the ``.spec``/``.sp2``/``.sp1`` file.
    location : 0-based index, or ``"x,y"`` (lon,lat in degrees for LONLAT, metres for
        LOCATIONS; matched within 1e-4); required when the file holds several.
    name : name of the series (default: the location's name in the file, else the
        file name).
    time_utc : the time of a stationary file (no ``TIME`` keyword); aware datetime or
        datetime64 UTC.
    rho : [kg/m³] water density by which SWAN multiplied ``EnDens`` (with g = 9.81
        m/s²); SWAN's default 1025.
    direction, method : 1-D files only: [rad] nautical coming-from grid of the rebuilt
        spectrum (default every 5°) and the spreading estimate
        (:func:`liftcast.core.directional.spreading_from_moments`; default cos-2s of
        the file's mean direction and spread).

    Returns
    -------
    SeaStateSeries of spectral steps: ω [rad/s], nautical coming-from directions [rad]
    sorted in [0, 2π), density [m² s/rad²]; each step's energy is the file's. Time
    steps where the location is ``NODATA`` or has unknown (exception) values are
    dropped (logged); ``ZERO`` is a flat calm. Relative frequencies (``RFREQ``) are
    taken as absolute, which holds without currents (logged).

    Raises
    ------
    liftcast.errors.InputError
        Naming the keyword (``AFREQ``, ``QUANT``, ``FACTOR``, ...) and the line:
        truncated file, wrong number of values in a row, unknown quantity or unit,
        non-increasing frequencies, duplicate directions, negative density, bad times,
        ambiguous location.
    """
    p = Path(path)
    src = str(p)
    lines = _Lines(read_text(p), src)
    header = _read_header(lines)
    i_dens, i_dir, i_spr = _check_quantities(header, src)
    k_sel = _select_location(header, location, src)
    if not (np.isfinite(rho) and rho > 0):
        raise InputError("rho", f"must be > 0 kg/m³, got {rho!r}")
    if header.relative_frequency:
        LOG.warning(
            "%s: RFREQ (relative frequencies) read as absolute: exact without currents", src
        )

    times, tables = _read_tables(lines, header, k_sel, time_utc, i_dens)
    # NODATA, or unknown (exception, NaN) values in a 2-D table: the step is dropped.
    usable = [t is not None and bool(np.all(np.isfinite(t))) for t in tables]
    if not all(usable):
        dropped = [str(t)[:19] for t, ok in zip(times, usable, strict=True) if not ok]
        LOG.warning(
            "%s: location %d has no data (NODATA or exception values) at %d time(s), dropped: %s",
            src,
            k_sel + 1,
            len(dropped),
            ", ".join(dropped[:5]) + (", ..." if len(dropped) > 5 else ""),
        )
    if not any(usable):
        raise InputError("NODATA", f"location {k_sel + 1} has no data at any time", source=src)
    scale = 1.0 / (rho * SWAN_GRAV) if header.quantities[i_dens].name.upper() == "ENDENS" else 1.0
    data = np.stack([t for t, ok in zip(tables, usable, strict=True) if ok and t is not None])
    t_arr = times[np.asarray(usable)]

    if header.two_d:
        assert header.direction_deg is not None
        from_deg = _nautical_from_deg(header, header.direction_deg)
        if np.unique(np.round(from_deg, 9)).size != from_deg.size:
            raise InputError(header.direction_keyword or "NDIR", "duplicate directions", source=src)
        spectra = DirectionalSpectrum.from_per_hz_per_degree(
            header.frequency_hz, from_deg, data * scale
        )
    else:
        assert i_dir is not None and i_spr is not None
        spectra = _spectra_1d(header, data, (i_dens, i_dir, i_spr), scale, direction, method, src)

    stem = p.name.removesuffix(".gz").rsplit(".", 1)[0]
    multi = len(header.locations) > 1
    label = header.locations[k_sel][2] or (f"{stem} location {k_sel + 1}" if multi else stem)
    quantity = header.quantities[i_dens].name
    return SeaStateSeries.from_spectra(
        t_arr,
        spectra,
        name=name if name is not None else label,
        source=f"SWAN spectral file {p.name} ({quantity}, {'2' if header.two_d else '1'}-D)",
        location=_location(header, k_sel, label, src),
    )


def _spectra_1d(
    header: SwanHeader,
    data: npt.NDArray[np.float64],
    columns: tuple[int, int, int],
    scale: float,
    direction: npt.ArrayLike | None,
    method: Method,
    src: str,
) -> DirectionalSpectrum:
    """(nt, nf, 3) rows of density, mean direction, spread to 2-D spectra."""
    i_dens, i_dir, i_spr = columns
    q = header.quantities
    dens, mean_dir, spread = data[..., i_dens], data[..., i_dir], data[..., i_spr]
    no_energy = dens == q[i_dens].exception
    if np.any(dens[~no_energy] < 0):
        raise InputError(q[i_dens].name, "negative spectral density", source=src)
    dens = np.where(no_energy, 0.0, dens) * scale
    unknown = (mean_dir == q[i_dir].exception) | (spread == q[i_spr].exception)
    if np.any(spread[~unknown] < 0):
        raise InputError("DSPRDEGR", "negative directional spread", source=src)
    if np.any(unknown & (dens > 0)):
        LOG.warning(
            "%s: %d frequencies with energy but no direction: isotropic",
            src,
            int(np.sum(unknown & (dens > 0))),
        )
    th0 = np.deg2rad(_nautical_from_deg(header, np.where(unknown, 0.0, mean_dir)))
    # A zero spread (long-crested) has no cos-2s exponent: the narrowest grids hold is
    # 0.8° anyway (liftcast.core.directional.MAX_R1). Unknown rows get NaN moments.
    sigma = np.deg2rad(np.where(unknown, 30.0, np.maximum(spread, 0.1)))
    c1, c2 = moments_from_kuik(th0, sigma)
    c1 = np.where(unknown, np.nan, c1)
    c2 = np.where(unknown, np.nan, c2)
    th = DEFAULT_DIRECTIONS if direction is None else np.asarray(direction, dtype=float)
    return directional_spectrum_from_moments(
        TWO_PI * header.frequency_hz, th, dens / TWO_PI, c1, c2, method=method
    )


def _format_time(t: np.datetime64) -> str:
    whole = t.astype("datetime64[s]")
    if whole != t:
        raise ValueError(f"time {t}: SWAN files hold whole seconds")
    return str(whole).replace("-", "").replace(":", "").replace("T", ".")


def write_swan_spec(
    series: SeaStateSeries,
    path: str | Path,
    *,
    omega: npt.ArrayLike | None = None,
    direction: npt.ArrayLike | None = None,
) -> None:
    """Write a series as a time-dependent, one-location 2-D SWAN spectral file.

    ``VaDens`` [m²/Hz/degr] on ``AFREQ`` [Hz] and ``NDIR`` (nautical coming-from, deg),
    time coding option 1. Each step is written as SWAN does: ``FACTOR`` f = 1.01 ×
    max / 10⁴ and the densities as integers ``round(E / f)``, so an entry is exact to
    ``f / 2`` (about 5e-5 of the step's peak); ``ZERO`` for a flat calm. The location is
    ``LONLAT`` when the series has latitude and longitude, else ``LOCATIONS 0 0``; its
    name follows the coordinates (SWAN ignores it).

    Parameters
    ----------
    series : spectral steps on one grid; parametric steps need ``omega`` and
        ``direction`` (see ``SeaStateSeries.to_spectra``). Times must be whole seconds.
    omega, direction : [rad/s], [rad coming-from] grid; default the first spectral
        step's grid.
    """
    spec = series.to_spectra(omega, direction)
    if spec.direction.size < 2:
        raise ValueError("a SWAN 2-D file needs at least 2 directions")
    f_hz, d_deg, dens = spec.per_hz_per_degree()
    loc = series.location
    spherical = loc.latitude_deg is not None and loc.longitude_deg is not None
    x, y = (loc.longitude_deg, loc.latitude_deg) if spherical else (0.0, 0.0)
    out = [
        f"{'SWAN   1':40}Swan standard spectral file, version",
        f"$   Data produced by Liftcast: {series.name}",
        f"$   Source: {series.source}",
        f"{'TIME':40}time-dependent data",
        f"{1:6d}{'':34}time coding option",
        f"{'LONLAT':40}locations in spherical coordinates"
        if spherical
        else f"{'LOCATIONS':40}locations in x-y-space",
        f"{1:6d}{'':34}number of locations",
        f"{x:14.6f}{y:14.6f}  {loc.name}".rstrip(),
        f"{'AFREQ':40}absolute frequencies in Hz",
        f"{f_hz.size:6d}{'':34}number of frequencies",
        *(f"{v:14.8f}" for v in f_hz),
        f"{'NDIR':40}spectral nautical directions in degr",
        f"{d_deg.size:6d}{'':34}number of directions",
        *(f"{v:11.4f}" for v in d_deg),
        "QUANT",
        f"{1:6d}{'':34}number of quantities in table",
        f"{'VaDens':40}variance densities in m2/Hz/degr",
        f"{'m2/Hz/degr':40}unit",
        f"{'-0.9900E+02':>14}{'':26}exception value",
    ]
    for t, e in zip(series.times, dens, strict=True):
        out.append(f"{_format_time(t):40}date and time")
        peak = float(e.max())
        if peak == 0.0:
            out.append("ZERO")
            continue
        factor_text = f"{1.01 * peak * 10.0**-SCALED_DIGITS:18.8E}"
        # Scale by the factor as printed, so the file is exact to half a unit.
        ints = np.rint(e / float(factor_text)).astype(np.int64)
        out += ["FACTOR", factor_text]
        out += ["".join(f"{v:5d}" for v in row) for row in ints]
    Path(path).write_text("\n".join(out) + "\n", encoding="ascii")

"""Liftcast forecast CSV: one row per time step and wave partition.

Layout (``docs/formats.md``, *Sea-state files*)::

    # format: liftcast-forecast-csv
    # version: 1
    # name: Demo site
    # issued_utc: 2024-03-01T00:00:00Z
    # location: name=Block 17; latitude_deg=-6.1; longitude_deg=11.9; water_depth_m=76
    # units: hs_m [m]; tp_s [s]; direction_from_deg [deg, nautical, coming-from]; ...
    time_utc,partition,hs_m,tp_s,direction_from_deg,spreading_s,spread_deg,spectrum,gamma
    2024-03-01T00:00:00Z,swell,1.2,14,200,8,,jonswap,2.0
    2024-03-01T00:00:00Z,wind sea,0.6,6,250,,30,jonswap,

Rows of one time step are consecutive; steps increase in time. Each row has either a
cos-2s exponent (``spreading_s``) or a circular spread in degrees (``spread_deg``);
a file may use only one of the two columns. A row whose wave fields are all empty is
a flat calm (a step without partitions). ``partition`` is a free label, ``spectrum``
defaults to ``jonswap`` and an empty ``gamma`` lets the spectrum choose. Lines
starting with ``#`` before the header carry ``key: value`` metadata; other comment
lines are ignored.

Errors are :class:`liftcast.errors.InputError` with ``field`` = ``line N, column``.
"""

from __future__ import annotations

import csv
import io
import logging
from collections.abc import Callable
from pathlib import Path

import numpy as np

from liftcast.core.seastate import SPECTRUM_TYPES, Location, SeaStateError, SeaStateSeries
from liftcast.core.spectra import Partition
from liftcast.core.spectrum2d import DirectionalSpectrum
from liftcast.errors import InputError
from liftcast.io.forecast_json import (
    check_period,
    direction_deg_out,
    file_spectrum_name,
    file_spreading,
    format_utc_time,
    parse_utc_time,
    partition_from_fields,
)

LOG = logging.getLogger(__name__)

FORMAT_NAME = "liftcast-forecast-csv"
FORMAT_VERSION = 1
COLUMNS = (
    "time_utc",
    "partition",
    "hs_m",
    "tp_s",
    "direction_from_deg",
    "spreading_s",
    "spread_deg",
    "spectrum",
    "gamma",
)
REQUIRED = ("time_utc", "hs_m", "tp_s", "direction_from_deg")
_WAVE_FIELDS = ("hs_m", "tp_s", "direction_from_deg", "spreading_s", "spread_deg")
UNITS_LINE = (
    "hs_m [m]; tp_s [s]; direction_from_deg [deg, nautical, coming-from]; "
    "spreading_s [-] cos-2s exponent; spread_deg [deg] circular spread; gamma [-]"
)


def _float(text: str, field: str, src: str | None) -> float:
    try:
        x = float(text)
    except ValueError:
        raise InputError(field, f"not a number: {text!r}", source=src) from None
    if not np.isfinite(x):
        raise InputError(field, f"must be finite, got {text!r}", source=src)
    return x


def _parse_meta(lines: list[tuple[int, str]], src: str | None) -> dict[str, str]:
    meta: dict[str, str] = {}
    for lineno, line in lines:
        body = line.lstrip("#").strip()
        key, sep, value = body.partition(":")
        key = key.strip().lower()
        if sep and key in {"format", "version", "name", "source", "issued_utc", "location"}:
            if key in meta:
                raise InputError(f"line {lineno}", f"duplicate header {key!r}", source=src)
            meta[key] = value.strip()
    return meta


def _parse_location(text: str, src: str | None) -> Location:
    kw: dict[str, object] = {}
    for item in filter(None, (x.strip() for x in text.split(";"))):
        key, sep, value = item.partition("=")
        key = key.strip()
        if not sep or key not in {"name", "latitude_deg", "longitude_deg", "water_depth_m"}:
            raise InputError(
                "location",
                f"expected key=value with name/latitude_deg/longitude_deg/"
                f"water_depth_m, got {item!r}",
                source=src,
            )
        kw[key] = value.strip() if key == "name" else _float(value.strip(), f"location.{key}", src)
    try:
        return Location(**kw)  # type: ignore[arg-type]
    except SeaStateError as exc:
        raise InputError("location", str(exc), source=src) from None


def read_forecast_csv(path: str | Path) -> SeaStateSeries:
    """Read a Liftcast forecast CSV file into a parametric :class:`SeaStateSeries`.

    Raises
    ------
    liftcast.errors.InputError
        Naming the line and column of the first problem (and the file).
    """
    src = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError("$", f"cannot read file: {exc}", source=src) from None
    return _read_text(text, src)


def read_forecast_csv_text(text: str, *, source: str | None = None) -> SeaStateSeries:
    """As :func:`read_forecast_csv`, from the file's text."""
    return _read_text(text, source)


def _read_text(text: str, src: str | None) -> SeaStateSeries:
    lines = text.splitlines()
    comments: list[tuple[int, str]] = []
    start = None
    for i, line in enumerate(lines):
        if line.lstrip().startswith("#"):
            comments.append((i + 1, line))
        elif line.strip():
            start = i
            break
    if start is None:
        raise InputError("header", "no header line (time_utc,hs_m,...) found", source=src)
    meta = _parse_meta(comments, src)
    if "format" in meta and meta["format"] != FORMAT_NAME:
        raise InputError("format", f"must be {FORMAT_NAME!r}, got {meta['format']!r}", source=src)
    if "version" in meta and meta["version"] != str(FORMAT_VERSION):
        raise InputError(
            "version", f"unsupported version {meta['version']!r}; this reader takes 1", source=src
        )

    try:
        rows = list(csv.reader(io.StringIO("\n".join(lines[start:]))))
    except csv.Error as exc:
        raise InputError("$", f"malformed CSV: {exc}", source=src) from None
    header = [h.strip() for h in rows[0]]
    unknown = [h for h in header if h not in COLUMNS]
    if unknown:
        raise InputError(
            f"line {start + 1}",
            f"unknown column {unknown[0]!r} (allowed: {', '.join(COLUMNS)})",
            source=src,
        )
    if len(set(header)) != len(header):
        raise InputError(f"line {start + 1}", "duplicate column name", source=src)
    missing = [c for c in REQUIRED if c not in header]
    if missing:
        raise InputError(f"line {start + 1}", f"missing column {missing[0]!r}", source=src)
    if "spreading_s" not in header and "spread_deg" not in header:
        raise InputError(
            f"line {start + 1}", "needs a 'spreading_s' or a 'spread_deg' column", source=src
        )
    col = {h: k for k, h in enumerate(header)}

    times: list[np.datetime64] = []
    steps: list[list[Partition]] = []
    for r, row in enumerate(rows[1:]):
        lineno = start + 2 + r
        if not row or all(not c.strip() for c in row):
            continue
        if row[0].lstrip().startswith("#"):
            continue
        if len(row) != len(header):
            raise InputError(
                f"line {lineno}", f"has {len(row)} fields, header has {len(header)}", source=src
            )
        cell = {h: row[k].strip() for h, k in col.items()}

        def where(name: str, _lineno: int = lineno) -> str:
            return f"line {_lineno}, {name}"

        t = parse_utc_time(cell["time_utc"], where("time_utc"), src)
        new_step = not times or t != times[-1]
        if new_step:
            if times and t < times[-1]:
                raise InputError(
                    where("time_utc"),
                    f"{cell['time_utc']} is before the previous step; rows must be in time order",
                    source=src,
                )
            times.append(t)
            steps.append([])
        if all(not cell.get(k, "") for k in _WAVE_FIELDS):
            if not new_step or steps[-1]:
                raise InputError(
                    where("hs_m"),
                    "empty wave fields (calm) must be the only row of its time step",
                    source=src,
                )
            continue  # flat calm: a step without partitions
        if not new_step and not steps[-1]:
            raise InputError(
                where("hs_m"), "a calm row must be the only row of its time step", source=src
            )
        steps[-1].append(_row_partition(cell, where, src))

    if not times:
        raise InputError("rows", "no data rows", source=src)
    issued = (
        parse_utc_time(meta["issued_utc"], "issued_utc", src) if meta.get("issued_utc") else None
    )
    location = _parse_location(meta["location"], src) if meta.get("location") else Location()
    return SeaStateSeries(
        times=np.asarray(times, dtype="datetime64[ns]"),
        steps=tuple(tuple(s) for s in steps),
        name=meta.get("name", ""),
        source=meta.get("source", ""),
        location=location,
        issued=issued,
    )


def _row_partition(
    cell: dict[str, str], where: Callable[[str], str], src: str | None
) -> Partition:
    for key in ("hs_m", "tp_s", "direction_from_deg"):
        if not cell[key]:
            raise InputError(where(key), "required", source=src)
    hs = _float(cell["hs_m"], where("hs_m"), src)
    if hs < 0:
        raise InputError(where("hs_m"), f"must be >= 0 m, got {hs!r}", source=src)
    tp = _float(cell["tp_s"], where("tp_s"), src)
    if tp <= 0:
        raise InputError(where("tp_s"), f"must be > 0 s, got {tp!r}", source=src)
    check_period(tp, where("tp_s"), src)
    d = _float(cell["direction_from_deg"], where("direction_from_deg"), src)
    if not 0.0 <= d < 360.0:
        raise InputError(
            where("direction_from_deg"), f"must be in [0, 360) deg, got {d!r}", source=src
        )
    s_txt, sp_txt = cell.get("spreading_s", ""), cell.get("spread_deg", "")
    if bool(s_txt) == bool(sp_txt):
        raise InputError(
            where("spreading_s"), "give exactly one of spreading_s and spread_deg", source=src
        )
    if s_txt:
        kind, value = "cos2s", _float(s_txt, where("spreading_s"), src)
        if value < 0:
            raise InputError(where("spreading_s"), f"must be >= 0, got {value!r}", source=src)
    else:
        kind, value = "spread_deg", _float(sp_txt, where("spread_deg"), src)
        if not 0 <= value <= 90:
            raise InputError(
                where("spread_deg"), f"must be in [0, 90] deg, got {value!r}", source=src
            )
    spectrum = cell.get("spectrum", "") or "jonswap"
    if spectrum not in SPECTRUM_TYPES:
        raise InputError(
            where("spectrum"),
            f"must be one of {', '.join(SPECTRUM_TYPES)}, got {spectrum!r}",
            source=src,
        )
    gamma = None
    if cell.get("gamma", ""):
        gamma = _float(cell["gamma"], where("gamma"), src)
        if gamma < 1:
            raise InputError(where("gamma"), f"must be >= 1, got {gamma!r}", source=src)
        if spectrum != "jonswap":
            raise InputError(
                where("gamma"), f"a JONSWAP parameter; the spectrum is {spectrum!r}", source=src
            )
    return partition_from_fields(
        hs_m=hs,
        tp_s=tp,
        direction_from_deg=d,
        spreading_kind=kind,
        spreading_value=value,
        spectrum=spectrum,
        gamma=gamma,
        label=cell.get("partition", ""),
    )


def _one_line(text: str) -> str:
    """Line breaks (any kind ``str.splitlines`` knows) become spaces: one field, one line."""
    return " ".join(text.splitlines()).strip()


def _fmt(x: float) -> str:
    return repr(float(x))


def forecast_csv_text(series: SeaStateSeries) -> str:
    """The CSV text of a parametric series (see module docstring)."""
    for i, s in enumerate(series.steps):
        if isinstance(s, DirectionalSpectrum):
            raise ValueError(
                f"steps[{i}]: a 2-D spectrum cannot be written to forecast CSV (use JSON)"
            )
    parts = [p for s in series.steps for p in s]  # type: ignore[union-attr]
    kinds = [file_spreading(p)[0] for p in parts]
    use_s = "cos2s" in kinds or not parts
    use_sp = "spread_deg" in kinds
    header = ["time_utc", "partition", "hs_m", "tp_s", "direction_from_deg"]
    header += (["spreading_s"] if use_s else []) + (["spread_deg"] if use_sp else [])
    header += ["spectrum", "gamma"]
    out = io.StringIO()
    out.write(f"# format: {FORMAT_NAME}\n# version: {FORMAT_VERSION}\n")
    for key, value in (("name", series.name), ("source", series.source)):
        if value:
            out.write(f"# {key}: {_one_line(value)}\n")
    if series.issued is not None:
        out.write(f"# issued_utc: {format_utc_time(series.issued)}\n")
    loc = series.location
    items = [f"name={_one_line(loc.name.replace(';', ','))}"] if loc.name else []
    for key in ("latitude_deg", "longitude_deg", "water_depth_m"):
        if getattr(loc, key) is not None:
            items.append(f"{key}={_fmt(getattr(loc, key))}")
    if items:
        out.write(f"# location: {'; '.join(items)}\n")
    out.write(f"# units: {UNITS_LINE}\n")
    w = csv.writer(out, lineterminator="\n")
    w.writerow(header)
    for t, step in zip(series.times, series.steps, strict=True):
        ts = format_utc_time(t)
        if not step:
            w.writerow([ts] + [""] * (len(header) - 1))
            continue
        for p in step:  # type: ignore[union-attr]
            kind, spreading = file_spreading(p)
            row = {
                "time_utc": ts,
                "partition": _one_line(p.label),
                "hs_m": _fmt(p.hs),
                "tp_s": _fmt(p.tp),
                "direction_from_deg": _fmt(direction_deg_out(p.direction_from)),
                "spreading_s": _fmt(spreading) if kind == "cos2s" else "",
                "spread_deg": _fmt(round(np.rad2deg(spreading), 10))
                if kind == "spread_deg"
                else "",
                "spectrum": file_spectrum_name(p.spectrum),
                "gamma": "" if p.gamma is None else _fmt(p.gamma),
            }
            w.writerow([row[h] for h in header])
    return out.getvalue()


def write_forecast_csv(series: SeaStateSeries, path: str | Path) -> None:
    """Write a parametric series as Liftcast forecast CSV (UTF-8)."""
    Path(path).write_text(forecast_csv_text(series), encoding="utf-8")

"""Liftcast forecast JSON (``"format": "liftcast-forecast"``, version 1).

The format is documented in ``docs/formats.md`` (section *Sea-state files*) and by the
JSON Schema ``liftcast/data/schemas/forecast.schema.json``. In short::

    {"format": "liftcast-forecast", "version": 1, "name": "...",
     "issued_utc": "2024-03-01T00:00:00Z", "source": "...",
     "location": {"name": "...", "latitude_deg": -6.1, "longitude_deg": 11.9,
                  "water_depth_m": 76},
     "units": {"hs": "m", "tp": "s", "direction": "deg, nautical, coming-from"},
     "steps": [
       {"time_utc": "2024-03-01T00:00:00Z",
        "partitions": [{"label": "swell", "hs_m": 1.2, "tp_s": 14.0,
                        "direction_from_deg": 200.0,
                        "spreading": {"kind": "cos2s", "s": 8},
                        "spectrum": "jonswap", "gamma": 2.0}]},
       {"time_utc": "2024-03-01T03:00:00Z",
        "spectrum_2d": {"frequency_hz": [...], "direction_deg": [...],
                        "density_m2_per_hz_per_deg": [[...], ...]}}]}

Units are carried in the key names and declared once in ``units``; inside Liftcast
everything becomes SI (rad, rad/s, m² s/rad²). Every problem is reported as an
:class:`liftcast.errors.InputError` whose ``field`` is the JSON path of the offending
value, e.g. ``steps[3].partitions[0].tp_s: must be > 0 s``.
"""

from __future__ import annotations

import json
import logging
import math
import re
from collections.abc import Mapping, Sequence
from datetime import datetime
from pathlib import Path
from typing import Any

import numpy as np

from liftcast.core.seastate import SPECTRUM_TYPES, Location, SeaStateSeries, Step
from liftcast.core.spectra import Partition, canonical_spectrum
from liftcast.core.spectrum2d import DirectionalSpectrum, circular_bin_widths
from liftcast.errors import InputError

LOG = logging.getLogger(__name__)

FORMAT_NAME = "liftcast-forecast"
FORMAT_VERSION = 1
UNITS = {"hs": "m", "tp": "s", "direction": "deg, nautical, coming-from"}
OPTIONAL_UNITS = {"frequency": "Hz", "density": "m2/(Hz deg)"}
#: [Hz] a spectral peak above this is not a sea wave: frequencies were not in Hz.
MAX_PEAK_FREQUENCY_HZ = 2.0
#: [s] a peak period below this is not a sea wave: a frequency was given as a period.
MIN_PEAK_PERIOD_S = 1.0

_TOP_KEYS = {"format", "version", "name", "issued_utc", "source", "location", "units", "steps"}
_LOCATION_KEYS = {"name", "latitude_deg", "longitude_deg", "water_depth_m"}
_PARTITION_KEYS = {
    "label",
    "hs_m",
    "tp_s",
    "direction_from_deg",
    "spreading",
    "spectrum",
    "gamma",
}
_SPECTRUM_KEYS = {"frequency_hz", "direction_deg", "density_m2_per_hz_per_deg"}
# a Partition may spell its spectrum "pm" or "JONSWAP"; files use the SPECTRUM_TYPES names
_FILE_SPECTRUM = {canonical_spectrum(name): name for name in SPECTRUM_TYPES}

_TIME_RE = re.compile(
    r"^(\d{4})-(\d{2})-(\d{2})[T ](\d{2}):(\d{2})(?::(\d{2})(?:\.(\d{1,9}))?)?"
    r"(Z|z|[+-]\d{2}:?\d{2})?$"
)


# -- shared validation helpers (also used by the CSV reader) ----------------------------
def show(value: object, limit: int = 40) -> str:
    """``repr`` of a bad value for an error message, shortened."""
    r = repr(value)
    return r if len(r) <= limit else r[: limit - 3] + "..."


def parse_utc_time(text: object, field: str, source: str | None = None) -> np.datetime64:
    """ISO 8601 time with an explicit UTC designator to ``datetime64[ns]``.

    'Z' or a zero offset (+00:00, +0000, -00:00) is required; naive times and other
    offsets are refused, because a sea-state time in an unknown zone is an error of
    hours that nothing downstream can detect.
    """
    if not isinstance(text, str):
        raise InputError(
            field, f"must be an ISO 8601 UTC time string, got {show(text)}", source=source
        )
    m = _TIME_RE.match(text.strip())
    if not m:
        raise InputError(
            field, f"not an ISO 8601 time (YYYY-MM-DDThh:mm[:ss]Z): {show(text)}", source=source
        )
    year, month, day, hour, minute, sec, frac, zone = m.groups()
    if zone is None:
        raise InputError(
            field, f"time {show(text)} has no time zone; append 'Z' for UTC", source=source
        )
    if zone not in ("Z", "z") and zone.replace(":", "")[1:] != "0000":
        raise InputError(
            field, f"time {show(text)} is not UTC; give it in UTC with 'Z'", source=source
        )
    try:
        base = datetime(int(year), int(month), int(day), int(hour), int(minute), int(sec or 0))
    except ValueError as exc:
        raise InputError(field, f"invalid date/time {show(text)}: {exc}", source=source) from None
    ns = int((frac or "0").ljust(9, "0"))
    return np.datetime64(base, "ns") + np.timedelta64(ns, "ns")


def format_utc_time(t: np.datetime64) -> str:
    """``datetime64`` (UTC) to ISO 8601 with 'Z'; fractional seconds only if present."""
    s = str(np.asarray(t).astype("datetime64[ns]"))  # 'YYYY-MM-DDThh:mm:ss.fffffffff'
    head, _, frac = s.partition(".")
    frac = frac.rstrip("0")
    return f"{head}.{frac}Z" if frac else f"{head}Z"


def number(
    value: object,
    field: str,
    source: str | None = None,
    *,
    minimum: float | None = None,
    exclusive_minimum: float | None = None,
    below: float | None = None,
    unit: str = "",
) -> float:
    """A finite JSON number (bools refused) within bounds, else an InputError."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise InputError(field, f"must be a number, got {show(value)}", source=source)
    try:
        x = float(value)
    except OverflowError:
        raise InputError(field, f"number out of range: {show(value)}", source=source) from None
    u = f" {unit}" if unit else ""
    if not math.isfinite(x):
        raise InputError(field, f"must be finite, got {show(value)}", source=source)
    if minimum is not None and x < minimum:
        raise InputError(field, f"must be >= {minimum:g}{u}, got {x!r}", source=source)
    if exclusive_minimum is not None and x <= exclusive_minimum:
        raise InputError(field, f"must be > {exclusive_minimum:g}{u}, got {x!r}", source=source)
    if below is not None and x >= below:
        raise InputError(field, f"must be < {below:g}{u}, got {x!r}", source=source)
    return x


def check_period(tp: float, field: str, source: str | None) -> None:
    """Plausibility: a peak period under 1 s is a frequency, not a sea-wave period."""
    if tp < MIN_PEAK_PERIOD_S:
        raise InputError(
            field,
            f"{tp:g} s is implausible for a sea-wave peak period (< {MIN_PEAK_PERIOD_S:g} s); "
            "was a frequency given instead of a period?",
            source=source,
        )


def partition_from_fields(
    *,
    hs_m: float,
    tp_s: float,
    direction_from_deg: float,
    spreading_kind: str,
    spreading_value: float,
    spectrum: str,
    gamma: float | None,
    label: str,
) -> Partition:
    """File units (m, s, deg) to a core :class:`~liftcast.core.spectra.Partition` (rad
    inside); ``spreading_kind`` is the file's ``"cos2s"`` or ``"spread_deg"``."""
    if spreading_kind == "cos2s":
        kind, value = "cos2s", spreading_value
    else:
        kind, value = "spread", math.radians(spreading_value)
    return Partition(
        hs=hs_m,
        tp=tp_s,
        direction_from=math.radians(direction_from_deg) % (2 * math.pi),
        spreading_kind=kind,
        spreading=value,
        spectrum=spectrum,
        gamma=gamma,
        label=label,
    )


def file_spectrum_name(spectrum: str) -> str:
    """A partition's spectrum name as the files spell it (one of ``SPECTRUM_TYPES``)."""
    return _FILE_SPECTRUM[canonical_spectrum(spectrum)]


def file_spreading(p: Partition) -> tuple[str, float]:
    """A partition's spreading in file terms: ``("cos2s", s)`` or ``("spread_deg", σ)``
    with σ still in rad (each writer formats it); cos-n has no file form."""
    if p.spreading_kind == "cos2s":
        return "cos2s", p.spreading_value
    if p.spreading_kind == "spread":
        return "spread_deg", p.spreading_value
    raise ValueError(
        f"a {p.spreading_kind!r} partition cannot be written to a forecast file "
        "(cos2s or spread spreading only)"
    )


def direction_deg_out(rad: float) -> float:
    """Radians to degrees in [0, 360) for writing (guards 359.99999 → 360.0)."""
    # Rounded to 1e-10 deg so that 250° comes back as 250.0, not 250.00000000000003.
    d = round(math.degrees(rad) % 360.0, 10)
    return 0.0 if d >= 360.0 else d


# -- reading ----------------------------------------------------------------------------
def _reject_constant(name: str) -> None:
    raise ValueError(f"{name} is not a JSON number")


def _no_duplicates(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in pairs:
        if k in out:
            raise ValueError(f"duplicate key {k!r}")
        out[k] = v
    return out


def _load(path_or_dict: str | Path | Mapping[str, Any]) -> tuple[Any, str | None]:
    if isinstance(path_or_dict, Mapping):
        return path_or_dict, None
    path = Path(path_or_dict)
    src = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError("$", f"cannot read file: {exc}", source=src) from None
    return _parse(text, src), src


def _parse(text: str, src: str | None) -> Any:
    try:
        doc = json.loads(text, parse_constant=_reject_constant, object_pairs_hook=_no_duplicates)
    except json.JSONDecodeError as exc:
        raise InputError(
            "$", f"not valid JSON: {exc.msg} (line {exc.lineno}, column {exc.colno})", source=src
        ) from None
    except (ValueError, RecursionError) as exc:
        raise InputError("$", f"not valid JSON: {exc}", source=src) from None
    return doc


def _obj(value: object, field: str, src: str | None, allowed: set[str]) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise InputError(field, f"must be an object, got {type(value).__name__}", source=src)
    unknown = sorted(str(k) for k in value if k not in allowed and not str(k).startswith("x_"))
    if unknown:
        key = unknown[0] if unknown[0].isidentifier() else repr(unknown[0])
        raise InputError(
            f"{field}.{key}" if field != "$" else key,
            f"unknown key (allowed: {', '.join(sorted(allowed))}; extensions start with 'x_')",
            source=src,
        )
    return value


def _string(value: object, field: str, src: str | None) -> str:
    if not isinstance(value, str):
        raise InputError(field, f"must be a string, got {show(value)}", source=src)
    return value


def _array(value: object, field: str, src: str | None) -> Sequence[Any]:
    if not isinstance(value, list | tuple):
        raise InputError(field, f"must be an array, got {type(value).__name__}", source=src)
    return value


def _norm_unit(u: str) -> str:
    return " ".join(u.lower().replace("_", " ").split())


def _read_units(value: object, src: str | None) -> None:
    units = _obj(value, "units", src, set(UNITS) | set(OPTIONAL_UNITS))
    for key, expected in UNITS.items():
        if key not in units:
            raise InputError(f"units.{key}", f"required; must be {expected!r}", source=src)
    for key, expected in {**UNITS, **OPTIONAL_UNITS}.items():
        if key in units:
            got = _string(units[key], f"units.{key}", src)
            if _norm_unit(got) != _norm_unit(expected):
                hint = ""
                if key == "direction":
                    hint = " (going-to directions: add 180°; cartesian: 90° − angle)"
                elif key == "frequency":
                    hint = " (rad/s: divide by 2π)"
                raise InputError(
                    f"units.{key}",
                    f"version 1 takes {expected!r} only, got {got!r}{hint}",
                    source=src,
                )


def _read_location(value: object, src: str | None) -> Location:
    loc = _obj(value, "location", src, _LOCATION_KEYS)
    kw: dict[str, Any] = {}
    if "name" in loc:
        kw["name"] = _string(loc["name"], "location.name", src)
    bounds = {
        "latitude_deg": {"minimum": -90.0},
        "longitude_deg": {"minimum": -180.0},
        "water_depth_m": {"exclusive_minimum": 0.0},
    }
    for key, b in bounds.items():
        if key in loc and loc[key] is not None:
            kw[key] = number(loc[key], f"location.{key}", src, **b)  # type: ignore[arg-type]
    if kw.get("latitude_deg", 0.0) > 90.0:
        raise InputError("location.latitude_deg", "must be <= 90", source=src)
    if kw.get("longitude_deg", 0.0) > 360.0:
        raise InputError("location.longitude_deg", "must be <= 360", source=src)
    return Location(**kw)


def _read_spreading(value: object, field: str, src: str | None) -> tuple[str, float]:
    if not isinstance(value, Mapping):
        raise InputError(
            field,
            'must be {"kind": "cos2s", "s": ...} or {"kind": "spread_deg", "value": ...}',
            source=src,
        )
    kind = value.get("kind")
    if kind == "cos2s":
        _obj(value, field, src, {"kind", "s"})
        if "s" not in value:
            raise InputError(f"{field}.s", "required for kind 'cos2s'", source=src)
        return "cos2s", number(value["s"], f"{field}.s", src, minimum=0.0)
    if kind == "spread_deg":
        _obj(value, field, src, {"kind", "value"})
        if "value" not in value:
            raise InputError(f"{field}.value", "required for kind 'spread_deg'", source=src)
        v = number(value["value"], f"{field}.value", src, minimum=0.0, unit="deg")
        if v > 90.0:
            raise InputError(
                f"{field}.value", f"{v:g}° exceeds 90°; a circular spread is <= 81°", source=src
            )
        return "spread_deg", v
    raise InputError(f"{field}.kind", f"must be 'cos2s' or 'spread_deg', got {kind!r}", source=src)


def _read_partition(value: object, field: str, src: str | None) -> Partition:
    p = _obj(value, field, src, _PARTITION_KEYS)
    for key in ("hs_m", "tp_s", "direction_from_deg", "spreading"):
        if key not in p:
            raise InputError(f"{field}.{key}", "required", source=src)
    hs = number(p["hs_m"], f"{field}.hs_m", src, minimum=0.0, unit="m")
    tp = number(p["tp_s"], f"{field}.tp_s", src, exclusive_minimum=0.0, unit="s")
    check_period(tp, f"{field}.tp_s", src)
    direction = number(
        p["direction_from_deg"],
        f"{field}.direction_from_deg",
        src,
        minimum=0.0,
        below=360.0,
        unit="deg",
    )
    kind, spread = _read_spreading(p["spreading"], f"{field}.spreading", src)
    spectrum = _string(p.get("spectrum", "jonswap"), f"{field}.spectrum", src)
    if spectrum not in SPECTRUM_TYPES:
        raise InputError(
            f"{field}.spectrum",
            f"must be one of {', '.join(SPECTRUM_TYPES)}, got {spectrum!r}",
            source=src,
        )
    gamma = None
    if p.get("gamma") is not None:
        gamma = number(p["gamma"], f"{field}.gamma", src, minimum=1.0)
        if spectrum != "jonswap":
            raise InputError(
                f"{field}.gamma", f"a JONSWAP parameter; the spectrum is {spectrum!r}", source=src
            )
    label = _string(p.get("label", ""), f"{field}.label", src)
    try:
        return partition_from_fields(
            hs_m=hs,
            tp_s=tp,
            direction_from_deg=direction,
            spreading_kind=kind,
            spreading_value=spread,
            spectrum=spectrum,
            gamma=gamma,
            label=label,
        )
    except ValueError as exc:  # pragma: no cover - every field was checked above
        raise InputError(field, str(exc), source=src) from None


def _float_vector(value: object, field: str, src: str | None) -> np.ndarray:
    arr = _array(value, field, src)
    for i, x in enumerate(arr):
        number(x, f"{field}[{i}]", src)
    return np.asarray(arr, dtype=float)


def _read_spectrum(value: object, field: str, src: str | None) -> DirectionalSpectrum:
    sp = _obj(value, field, src, _SPECTRUM_KEYS)
    for key in sorted(_SPECTRUM_KEYS):
        if key not in sp:
            raise InputError(f"{field}.{key}", "required", source=src)
    f = _float_vector(sp["frequency_hz"], f"{field}.frequency_hz", src)
    d = _float_vector(sp["direction_deg"], f"{field}.direction_deg", src)
    if f.size < 2:
        raise InputError(f"{field}.frequency_hz", "needs at least 2 frequencies", source=src)
    if np.any(f < 0):
        raise InputError(f"{field}.frequency_hz", "must be >= 0 Hz", source=src)
    if np.any(np.diff(f) <= 0):
        k = int(np.flatnonzero(np.diff(f) <= 0)[0]) + 1
        raise InputError(
            f"{field}.frequency_hz[{k}]", "frequencies must be strictly increasing", source=src
        )
    if d.size < 1:
        raise InputError(f"{field}.direction_deg", "needs at least 1 direction", source=src)
    if np.any(d < 0) or np.any(d >= 360):
        raise InputError(f"{field}.direction_deg", "directions must be in [0, 360) deg", source=src)
    if np.any(np.diff(d) <= 0):
        k = int(np.flatnonzero(np.diff(d) <= 0)[0]) + 1
        raise InputError(
            f"{field}.direction_deg[{k}]", "directions must be strictly increasing", source=src
        )
    rows = _array(sp["density_m2_per_hz_per_deg"], f"{field}.density_m2_per_hz_per_deg", src)
    if len(rows) != f.size:
        raise InputError(
            f"{field}.density_m2_per_hz_per_deg",
            f"has {len(rows)} rows, expected one per frequency ({f.size})",
            source=src,
        )
    dens = np.empty((f.size, d.size))
    for i, row in enumerate(rows):
        rf = f"{field}.density_m2_per_hz_per_deg[{i}]"
        r = _float_vector(row, rf, src)
        if r.size != d.size:
            raise InputError(rf, f"has {r.size} values, expected {d.size} (directions)", source=src)
        if np.any(r < 0):
            j = int(np.flatnonzero(r < 0)[0])
            raise InputError(f"{rf}[{j}]", "spectral density must be >= 0", source=src)
        dens[i] = r
    s1 = dens.sum(axis=1) if d.size == 1 else dens @ _deg_widths(d)
    if np.any(s1 > 0):
        fp = f[int(np.argmax(s1))]
        if fp > MAX_PEAK_FREQUENCY_HZ:
            raise InputError(
                f"{field}.frequency_hz",
                f"spectral peak at {fp:g} Hz (period {1 / fp:.2g} s) is implausible for sea "
                "waves; frequencies must be in Hz (rad/s: divide by 2π)",
                source=src,
            )
    return DirectionalSpectrum.from_per_hz_per_degree(f, d, dens)


def _deg_widths(d: np.ndarray) -> np.ndarray:
    return np.rad2deg(circular_bin_widths(np.deg2rad(d)))


def read_forecast_json(
    path_or_dict: str | Path | Mapping[str, Any], *, source: str | None = None
) -> SeaStateSeries:
    """Read and validate a Liftcast forecast JSON file (or an already-parsed dict).

    Parameters
    ----------
    path_or_dict : file path, or the parsed document.
    source : name reported in errors (default: the path).

    Returns
    -------
    SeaStateSeries with directions in rad (nautical coming-from), spectra per rad/s
    per rad, times ``datetime64[ns]`` UTC.

    Raises
    ------
    liftcast.errors.InputError
        For any problem, with ``field`` the JSON path (``steps[3].partitions[0].tp_s``)
        and ``source`` the file name.
    """
    doc, src = _load(path_or_dict)
    src = source if source is not None else src
    top = _obj(doc, "$", src, _TOP_KEYS)
    if top.get("format") != FORMAT_NAME:
        raise InputError(
            "format", f"must be {FORMAT_NAME!r}, got {top.get('format')!r}", source=src
        )
    version = top.get("version")
    if isinstance(version, bool) or version != FORMAT_VERSION:
        raise InputError(
            "version",
            f"unsupported version {version!r}; this reader takes {FORMAT_VERSION}",
            source=src,
        )
    for key in ("name", "units", "steps"):
        if key not in top:
            raise InputError(key, "required", source=src)
    name = _string(top["name"], "name", src)
    source = _string(top.get("source", ""), "source", src)
    issued = None
    if top.get("issued_utc") is not None:
        issued = parse_utc_time(top["issued_utc"], "issued_utc", src)
    location = _read_location(top["location"], src) if "location" in top else Location()
    _read_units(top["units"], src)

    steps_in = _array(top["steps"], "steps", src)
    if not steps_in:
        raise InputError("steps", "must hold at least one time step", source=src)
    times: list[np.datetime64] = []
    steps: list[Step] = []
    for i, raw in enumerate(steps_in):
        field = f"steps[{i}]"
        st = _obj(raw, field, src, {"time_utc", "partitions", "spectrum_2d"})
        if "time_utc" not in st:
            raise InputError(f"{field}.time_utc", "required", source=src)
        t = parse_utc_time(st["time_utc"], f"{field}.time_utc", src)
        if times and t <= times[-1]:
            raise InputError(
                f"{field}.time_utc",
                f"{st['time_utc']} is not after the previous step; times must increase",
                source=src,
            )
        has_p, has_s = "partitions" in st, "spectrum_2d" in st
        if has_p == has_s:
            raise InputError(
                field, "needs exactly one of 'partitions' or 'spectrum_2d'", source=src
            )
        if has_p:
            parts = _array(st["partitions"], f"{field}.partitions", src)
            steps.append(
                tuple(
                    _read_partition(p, f"{field}.partitions[{j}]", src) for j, p in enumerate(parts)
                )
            )
        else:
            steps.append(_read_spectrum(st["spectrum_2d"], f"{field}.spectrum_2d", src))
        times.append(t)
    if issued is not None and issued > times[0] + np.timedelta64(366, "D"):
        LOG.warning("%s: issued_utc is long after the first step", src or "forecast")
    return SeaStateSeries(
        times=np.asarray(times, dtype="datetime64[ns]"),
        steps=tuple(steps),
        name=name,
        source=source,
        location=location,
        issued=issued,
    )


def loads_forecast_json(text: str | bytes, *, source: str | None = None) -> SeaStateSeries:
    """As :func:`read_forecast_json`, from the JSON text (e.g. an upload's body)."""
    if isinstance(text, bytes):
        try:
            text = text.decode("utf-8-sig")
        except UnicodeDecodeError as exc:
            raise InputError("$", f"not UTF-8 text: {exc}", source=source) from None
    return read_forecast_json(_parse(text, source), source=source)


# -- writing ----------------------------------------------------------------------------
def _partition_dict(p: Partition) -> dict[str, Any]:
    kind, value = file_spreading(p)
    if kind == "cos2s":
        spreading: dict[str, Any] = {"kind": "cos2s", "s": float(value)}
    else:
        spreading = {"kind": "spread_deg", "value": round(math.degrees(value), 10)}
    out: dict[str, Any] = {}
    if p.label:
        out["label"] = p.label
    out.update(
        hs_m=float(p.hs),
        tp_s=float(p.tp),
        direction_from_deg=direction_deg_out(p.direction_from),
        spreading=spreading,
        spectrum=file_spectrum_name(p.spectrum),
    )
    if p.gamma is not None:
        out["gamma"] = float(p.gamma)
    return out


def _spectrum_dict(s: DirectionalSpectrum) -> dict[str, Any]:
    f, d, dens = s.per_hz_per_degree()
    d = np.where(d >= 360.0, 0.0, d)
    return {
        "frequency_hz": [float(x) for x in f],
        "direction_deg": [float(x) for x in d],
        "density_m2_per_hz_per_deg": [[float(x) for x in row] for row in dens],
    }


def forecast_to_dict(series: SeaStateSeries) -> dict[str, Any]:
    """The JSON document of a series (see :func:`write_forecast_json`)."""
    doc: dict[str, Any] = {"format": FORMAT_NAME, "version": FORMAT_VERSION, "name": series.name}
    if series.issued is not None:
        doc["issued_utc"] = format_utc_time(series.issued)
    if series.source:
        doc["source"] = series.source
    loc = series.location
    loc_d: dict[str, Any] = {}
    if loc.name:
        loc_d["name"] = loc.name
    for key in ("latitude_deg", "longitude_deg", "water_depth_m"):
        if getattr(loc, key) is not None:
            loc_d[key] = float(getattr(loc, key))
    if loc_d:
        doc["location"] = loc_d
    units = dict(UNITS)
    if not all(series.is_parametric):
        units.update(OPTIONAL_UNITS)
    doc["units"] = units
    steps = []
    for t, s in zip(series.times, series.steps, strict=True):
        step: dict[str, Any] = {"time_utc": format_utc_time(t)}
        if isinstance(s, DirectionalSpectrum):
            step["spectrum_2d"] = _spectrum_dict(s)
        else:
            step["partitions"] = [_partition_dict(p) for p in s]
        steps.append(step)
    doc["steps"] = steps
    return doc


def write_forecast_json(
    series: SeaStateSeries, path: str | Path, *, indent: int | None = 1
) -> None:
    """Write a series as Liftcast forecast JSON (UTF-8, deterministic).

    Floats are written with Python's shortest round-trip repr, so reading the file
    back gives the same numbers; directions are converted rad → deg and back, exact
    to a few ulps.
    """
    doc = forecast_to_dict(series)
    text = json.dumps(doc, indent=indent, ensure_ascii=False, allow_nan=False)
    Path(path).write_text(text + "\n", encoding="utf-8")


def summary(series: SeaStateSeries) -> dict[str, Any]:
    """Small JSON-able summary (first/last time, Hs range) for listings."""
    hs = series.hs()
    return {
        "steps": len(series),
        "first_utc": format_utc_time(series.times[0]) if len(series) else None,
        "last_utc": format_utc_time(series.times[-1]) if len(series) else None,
        "hs_min_m": float(np.min(hs)) if hs.size else None,
        "hs_max_m": float(np.max(hs)) if hs.size else None,
        "issued_utc": None if series.issued is None else format_utc_time(series.issued),
    }


__all__ = [
    "FORMAT_NAME",
    "FORMAT_VERSION",
    "forecast_to_dict",
    "loads_forecast_json",
    "read_forecast_json",
    "summary",
    "write_forecast_json",
]

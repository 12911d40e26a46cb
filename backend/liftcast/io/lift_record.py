"""Lift records on disk: a folder or zip with ``record.json``, time series CSV and a wave
spectrum. The format is specified in ``docs/formats.md`` ("Lift records") with a JSON
Schema in ``liftcast/data/schemas/lift-record.schema.json``.

The reader converts every channel to SI (kN → N, deg → rad, deg/s → rad/s, g → m/s²),
keeps each channel's own time base, and collects findings per channel (monotonic time,
gaps, NaNs, sample-rate jitter, unknown units, unknown bodies/connectors when a model is
given). Errors are refused with the file, channel and field named; warnings are kept in
``LiftRecord.findings``.
"""

from __future__ import annotations

import csv
import io
import json
import zipfile
from collections.abc import Mapping, Sequence
from datetime import datetime
from pathlib import Path
from typing import Any

import numpy as np

from liftcast.core.records import (
    CHANNEL_KINDS,
    Channel,
    Finding,
    LiftRecord,
    check_time_base,
    check_values,
)
from liftcast.core.spectrum2d import DirectionalSpectrum
from liftcast.errors import InputError

FORMAT = "liftcast-lift-record"
VERSION = 1

#: unit name -> (kind, factor to SI)
UNITS: dict[str, tuple[str, float]] = {
    "m/s^2": ("acceleration", 1.0), "m/s2": ("acceleration", 1.0),
    "g": ("acceleration", 9.80665),
    "m/s": ("velocity", 1.0), "cm/s": ("velocity", 1e-2), "mm/s": ("velocity", 1e-3),
    "m": ("displacement", 1.0), "mm": ("displacement", 1e-3), "cm": ("displacement", 1e-2),
    "rad/s": ("angular_rate", 1.0), "deg/s": ("angular_rate", np.pi / 180.0),
    "rad": ("angle", 1.0), "deg": ("angle", np.pi / 180.0),
    "N": ("tension", 1.0), "kN": ("tension", 1e3), "MN": ("tension", 1e6),
    "t": ("tension", 9.80665e3), "tonne-force": ("tension", 9.80665e3),
}
_AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}


class _Source:
    """Files of a record folder or zip archive."""

    def __init__(self, path: str | Path | bytes) -> None:
        self.zip: zipfile.ZipFile | None = None
        self.root: Path | None = None
        self.prefix = ""
        if isinstance(path, bytes):
            self.zip = zipfile.ZipFile(io.BytesIO(path))
            self.label = "upload.zip"
        else:
            p = Path(path)
            self.label = p.name
            if p.is_dir():
                self.root = p
            elif p.is_file() and zipfile.is_zipfile(p):
                self.zip = zipfile.ZipFile(p)
            elif p.is_file() and p.name == "record.json":
                self.root = p.parent
            else:
                raise InputError("path", f"{p}: not a record folder, record.json or zip archive")
        if self.zip is not None:
            names = [n for n in self.zip.namelist() if n.endswith("record.json")]
            if not names:
                raise InputError("record.json", f"{self.label}: archive holds no record.json")
            self.prefix = min(names, key=len)[: -len("record.json")]

    def read_text(self, name: str) -> str:
        if Path(name).is_absolute() or ".." in Path(name).parts:
            raise InputError("file", f"{name!r}: files must be inside the record")
        try:
            if self.zip is not None:
                return self.zip.read(self.prefix + name).decode("utf-8-sig")
            assert self.root is not None
            return (self.root / name).read_text(encoding="utf-8-sig")
        except (KeyError, FileNotFoundError) as exc:
            raise InputError("file", f"{self.label}: missing file {name!r}") from exc


def _parse_time(value: object, field: str) -> datetime:
    if not isinstance(value, str):
        raise InputError(field, "must be an ISO 8601 string with a UTC offset")
    try:
        t = datetime.fromisoformat(value.replace("Z", "+00:00"))
    except ValueError as exc:
        raise InputError(field, f"not an ISO 8601 time: {value!r}") from exc
    if t.tzinfo is None or t.utcoffset() is None:
        raise InputError(field, "time zone missing: give UTC explicitly ('Z' or +00:00)")
    if t.utcoffset().total_seconds() != 0:  # type: ignore[union-attr]
        raise InputError(field, "must be in UTC ('Z' or +00:00)")
    return t


def read_csv_columns(text: str, label: str) -> dict[str, np.ndarray]:
    """Numeric columns of a CSV with a header row; '#' lines are comments.

    Returns each column as floats plus a boolean ``"<column>/present"`` mask. An empty cell
    means *no sample at this row* (a slower channel sharing the file): present is False. A
    literal ``nan`` is a sample that was taken but lost: NaN with present True.
    """
    rows = [r for r in csv.reader(line for line in text.splitlines()
                                  if line.strip() and not line.lstrip().startswith("#"))]
    if not rows:
        raise InputError("file", f"{label}: empty CSV")
    header = [h.strip() for h in rows[0]]
    if len(set(header)) != len(header) or any(not h for h in header):
        raise InputError("file", f"{label}: empty or duplicate column names in header {header}")
    n = len(rows) - 1
    values = np.full((n, len(header)), np.nan)
    present = np.ones((n, len(header)), dtype=bool)
    for r, row in enumerate(rows[1:]):
        if len(row) != len(header):
            raise InputError("file", f"{label}: line {r + 2} has {len(row)} fields, "
                             f"header has {len(header)}")
        for c, v in enumerate(row):
            v = v.strip()
            if not v:
                present[r, c] = False
                continue
            try:
                values[r, c] = float(v)
            except ValueError as exc:
                raise InputError(header[c], f"{label}: line {r + 2}: not a number: {v!r}") from exc
    out = {h: values[:, c] for c, h in enumerate(header)}
    out.update({f"{h}/present": present[:, c] for c, h in enumerate(header)})
    return out


def _vector(value: object, field: str) -> np.ndarray:
    if isinstance(value, str) and value in _AXES:
        return np.array(_AXES[value])
    arr = np.asarray(value, dtype=float) if isinstance(value, list | tuple) else None
    if arr is None or arr.shape != (3,) or not np.all(np.isfinite(arr)):
        raise InputError(field, f"must be 'x', 'y', 'z' or a list of 3 numbers, got {value!r}")
    return arr


def _unit_vector(value: object, field: str) -> np.ndarray:
    v = _vector(value, field)
    n = float(np.linalg.norm(v))
    if n == 0:
        raise InputError(field, "axis must not be the zero vector")
    return v / n


def _channel(spec: Mapping[str, Any], i: int, series: dict[str, dict[str, np.ndarray]],
             default_file: str, model_names: Mapping[str, set[str]] | None,
             nominal_rate: float | None) -> tuple[Channel | None, list[Finding]]:
    f = f"channels[{i}]"
    name = spec.get("name")
    if not isinstance(name, str) or not name:
        raise InputError(f"{f}.name", "required, a non-empty string")
    kind = spec.get("kind")
    if kind not in CHANNEL_KINDS:
        raise InputError(f"{f}.kind", f"must be one of {sorted(CHANNEL_KINDS)}, got {kind!r}")
    unit = spec.get("units", CHANNEL_KINDS[kind])
    if unit not in UNITS or UNITS[unit][0] != kind:
        ok = sorted(u for u, (k, _) in UNITS.items() if k == kind)
        raise InputError(f"{f}.units", f"{unit!r} is not a unit of {kind}; use one of {ok}")
    file = spec.get("file", default_file)
    cols = series[file]
    column = spec.get("column", name)
    if column not in cols:
        raise InputError(f"{f}.column", f"column {column!r} not in {file}")
    time_col = spec.get("time_column", "time_s")
    if time_col not in cols:
        raise InputError(f"{f}.time_column", f"column {time_col!r} not in {file}")
    # Channels sharing a CSV with faster ones have empty cells between their own samples.
    keep = cols[f"{column}/present"]
    t, v = cols[time_col][keep], cols[column][keep] * UNITS[unit][1]
    findings = check_time_base(name, t, nominal_rate_hz=spec.get("sample_rate_hz", nominal_rate))
    findings += check_values(name, v)
    body = spec.get("body")
    connectors = tuple(spec.get("connectors", ()))
    if kind == "tension":
        if not connectors:
            raise InputError(f"{f}.connectors", "a tension channel names its connector(s)")
    elif not isinstance(body, str):
        raise InputError(f"{f}.body", f"a {kind} channel names the body it is on")
    if model_names is not None:
        if body is not None and body not in model_names["bodies"]:
            findings.append(Finding("error", name, f"{f}.body",
                                    f"unknown body {body!r} (model has "
                                    f"{sorted(model_names['bodies'])})"))
        for c in connectors:
            if c not in model_names["connectors"]:
                findings.append(Finding("error", name, f"{f}.connectors",
                                        f"unknown connector {c!r}"))
    point = spec.get("point_m")
    axis = spec.get("axis")
    if kind != "tension" and axis is None:
        raise InputError(f"{f}.axis", "motion channels need an axis ('x','y','z' or a vector)")
    noise = spec.get("noise_std")
    orientation = spec.get("orientation_deg")
    if any(x.severity == "error" for x in findings):
        return None, findings
    return Channel(
        name=name, kind=kind, time=t, values=v, body=body,
        point=None if point is None else _vector(point, f"{f}.point_m"),
        point_frame=spec.get("point_frame", "local"),
        axis=None if axis is None else _unit_vector(axis, f"{f}.axis"),
        axis_frame=spec.get("axis_frame", "global"), connectors=connectors,
        includes_static=bool(spec.get("includes_static", False)),
        noise_std=None if noise is None else float(noise) * UNITS[unit][1],
        orientation=None if orientation is None else np.deg2rad(
            _vector(orientation, f"{f}.orientation_deg")),
    ), findings


def _wave_spectrum(spec: Mapping[str, Any] | None, src: _Source) -> DirectionalSpectrum | None:
    if spec is None:
        return None
    kind = spec.get("kind")
    f = "wave_spectrum"
    if kind in ("1d", "2d"):
        file = spec.get("file")
        if not isinstance(file, str):
            raise InputError(f"{f}.file", "required")
        cols = read_csv_columns(src.read_text(file), file)
    if kind == "1d":
        if "frequency_hz" in cols and "density_m2_per_hz" in cols:
            omega = 2 * np.pi * cols["frequency_hz"]
            s1 = cols["density_m2_per_hz"] / (2 * np.pi)
        elif "omega_rad_s" in cols and "density_m2_s_per_rad" in cols:
            omega, s1 = cols["omega_rad_s"], cols["density_m2_s_per_rad"]
        else:
            raise InputError(f"{f}.file", f"{file}: needs columns frequency_hz + "
                             "density_m2_per_hz, or omega_rad_s + density_m2_s_per_rad")
        if omega[0] == 0:
            omega, s1 = omega[1:], s1[1:]
        mean = spec.get("mean_direction_from_deg")
        if not isinstance(mean, int | float) or not np.isfinite(mean):
            raise InputError(f"{f}.mean_direction_from_deg", "required, degrees nautical")
        spreading = spec.get("spreading", {"kind": "long-crested"})
        from liftcast.core import spreading as spr

        n_dir = int(spec.get("n_directions", 72))
        direction = np.linspace(0, 2 * np.pi, n_dir, endpoint=False)
        sk = spreading.get("kind")
        if sk == "long-crested":
            w = spr.spreading_weights(direction, mean=np.deg2rad(mean), param=np.inf)
        elif sk == "cos2s":
            w = spr.spreading_weights(direction, mean=np.deg2rad(mean), kind="cos2s",
                                      param=float(spreading["s"]))
        elif sk == "spread_deg":
            s = spr.s_from_spread(np.deg2rad(float(spreading["value"])))
            w = spr.spreading_weights(direction, mean=np.deg2rad(mean), kind="cos2s", param=s)
        else:
            raise InputError(f"{f}.spreading.kind",
                             "one of 'long-crested', 'cos2s' (with s), 'spread_deg' (with value)")
        try:
            return DirectionalSpectrum(omega, direction, s1[:, None] * w[None, :])
        except ValueError as exc:
            raise InputError(f"{f}.file", f"{file}: {exc}") from exc
    if kind == "2d":
        need = ("frequency_hz", "direction_from_deg", "density_m2_per_hz_per_deg")
        if not all(c in cols for c in need):
            raise InputError(f"{f}.file", f"{file}: a 2-D spectrum needs columns {need} "
                             "(one row per frequency-direction pair)")
        fr, d = np.unique(cols[need[0]]), np.unique(np.mod(cols[need[1]], 360))
        dens = np.full((fr.size, d.size), np.nan)
        dens[np.searchsorted(fr, cols[need[0]]),
             np.searchsorted(d, np.mod(cols[need[1]], 360))] = cols[need[2]]
        if np.isnan(dens).any():
            raise InputError(f"{f}.file", f"{file}: the frequency × direction grid is incomplete")
        try:
            return DirectionalSpectrum.from_per_hz_per_degree(fr, d, dens)
        except ValueError as exc:
            raise InputError(f"{f}.file", f"{file}: {exc}") from exc
    raise InputError(f"{f}.kind", f"must be '1d' or '2d', got {kind!r}")


def read_lift_record(
    path: str | Path | bytes, *, model_names: Mapping[str, set[str]] | None = None,
    strict: bool = True,
) -> LiftRecord:
    """Read a lift record (folder, ``record.json`` path, zip path or zip bytes).

    ``model_names`` (``{"bodies": {...}, "connectors": {...}}``) enables the check of the
    channels' bodies and connectors against the stage model. With ``strict`` any finding
    of severity 'error' raises :class:`InputError` naming the channel and field.
    """
    src = _Source(path)
    try:
        meta = json.loads(src.read_text("record.json"))
    except json.JSONDecodeError as exc:
        raise InputError("record.json", f"not valid JSON (line {exc.lineno}): {exc.msg}") from exc
    if not isinstance(meta, dict):
        raise InputError("record.json", "must hold a JSON object")
    if meta.get("format") != FORMAT:
        raise InputError("format", f"must be {FORMAT!r}, got {meta.get('format')!r}")
    if meta.get("version") != VERSION:
        raise InputError("version", f"unsupported version {meta.get('version')!r} "
                         f"(this reader knows {VERSION})")
    name = meta.get("name")
    if not isinstance(name, str) or not name:
        raise InputError("name", "required, a non-empty string")
    start = _parse_time(meta.get("start_time_utc"), "start_time_utc")
    channels_spec = meta.get("channels")
    if not isinstance(channels_spec, list) or not channels_spec:
        raise InputError("channels", "required, a non-empty list")
    default_file = meta.get("timeseries", "timeseries.csv")
    files = {c.get("file", default_file) if isinstance(c, dict) else default_file
             for c in channels_spec}
    series = {f: read_csv_columns(src.read_text(f), f) for f in files if f}
    rate = meta.get("sample_rate_hz")
    channels, findings = [], []
    seen: set[str] = set()
    for i, spec in enumerate(channels_spec):
        if not isinstance(spec, dict):
            raise InputError(f"channels[{i}]", "must be an object")
        ch, found = _channel(spec, i, series, default_file, model_names, rate)
        findings += found
        if ch is not None:
            if ch.name in seen:
                raise InputError(f"channels[{i}].name", f"duplicate channel name {ch.name!r}")
            seen.add(ch.name)
            channels.append(ch)
    errors = [x for x in findings if x.severity == "error"]
    if strict and errors:
        e = errors[0]
        raise InputError(e.field, f"channel {e.channel!r}: {e.message}", source=src.label)
    heading = meta.get("vessel_heading_deg")
    return LiftRecord(
        name=name, stage=str(meta.get("stage", "")), start_time=start,
        channels=tuple(channels), wave_spectrum=_wave_spectrum(meta.get("wave_spectrum"), src),
        vessel_heading_deg=None if heading is None else float(heading),
        stage_model=meta.get("stage_model", {}), findings=tuple(findings),
        metadata={k: v for k, v in meta.items() if k in ("description", "location", "source")},
    )


def write_lift_record(
    record: LiftRecord, folder: str | Path, *, spectrum_1d: bool = False,
    channel_units: Mapping[str, str] | None = None,
) -> Path:
    """Write ``record`` as a folder (one CSV per channel time base). Returns record.json."""
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    units = dict(channel_units or {})
    specs: list[dict[str, Any]] = []
    for ch in record.channels:
        unit = units.get(ch.name, CHANNEL_KINDS[ch.kind])
        factor = UNITS[unit][1]
        fname = f"ts_{ch.name}.csv"
        with (out / fname).open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["time_s", ch.name])
            w.writerows(zip((repr(float(t)) for t in ch.time),
                            (repr(float(v) / factor) for v in ch.values), strict=True))
        spec: dict[str, Any] = {"name": ch.name, "kind": ch.kind, "units": unit, "file": fname}
        if ch.body is not None:
            spec["body"] = ch.body
        if ch.point is not None:
            spec["point_m"] = [float(x) for x in ch.point]
            spec["point_frame"] = ch.point_frame
        if ch.axis is not None:
            spec["axis"] = [float(x) for x in ch.axis]
            spec["axis_frame"] = ch.axis_frame
        if ch.connectors:
            spec["connectors"] = list(ch.connectors)
            spec["includes_static"] = ch.includes_static
        if ch.noise_std is not None:
            spec["noise_std"] = ch.noise_std / factor
        if ch.orientation is not None:
            spec["orientation_deg"] = [float(x) for x in np.rad2deg(ch.orientation)]
        specs.append(spec)
    meta: dict[str, Any] = {
        "format": FORMAT, "version": VERSION, "name": record.name, "stage": record.stage,
        "start_time_utc": record.start_time.isoformat().replace("+00:00", "Z"),
        "stage_model": dict(record.stage_model), "channels": specs,
    }
    if record.vessel_heading_deg is not None:
        meta["vessel_heading_deg"] = record.vessel_heading_deg
    if record.wave_spectrum is not None:
        f, d, dens = record.wave_spectrum.per_hz_per_degree()
        rows = [(repr(float(fi)), repr(float(di)), repr(float(dens[i, j])))
                for i, fi in enumerate(f) for j, di in enumerate(d)]
        with (out / "wave_spectrum.csv").open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["frequency_hz", "direction_from_deg", "density_m2_per_hz_per_deg"])
            w.writerows(rows)
        meta["wave_spectrum"] = {"kind": "2d", "file": "wave_spectrum.csv"}
    meta.update({k: v for k, v in record.metadata.items()})
    path = out / "record.json"
    path.write_text(json.dumps(meta, indent=2))
    return path


def model_names_of(model: Any) -> dict[str, set[str]]:
    """Body and connector names of a stage model object (duck-typed)."""
    bodies: Sequence[Any] = getattr(model, "bodies", ())
    connectors: Sequence[Any] = getattr(model, "connectors", ())
    return {"bodies": {b.name for b in bodies}, "connectors": {c.name for c in connectors}}

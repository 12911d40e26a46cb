"""Import of forecasts and buoy spectra: read any supported format, store, load back.

The normalised form stored is Liftcast's forecast JSON (``docs/formats.md``, "Sea-state
files"), which holds parametric partitions and full 2-D spectra alike; the original
upload is kept beside it. A failed import leaves nothing behind.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
from sqlalchemy.orm import Session

from liftcast.core.seastate import SeaStateSeries, to_datetime_utc
from liftcast.db.blobs import get_blob, put_blob
from liftcast.db.lookup import get_by_id_or_name, name_taken
from liftcast.db.models import SeaStateSet
from liftcast.errors import Conflict, InputError
from liftcast.services.uploads import Reader, read_uploaded


def _forecast_json(folder: Path, files: list[str], o: dict[str, Any]) -> SeaStateSeries:
    from liftcast.io.forecast_json import read_forecast_json

    return read_forecast_json(folder / files[0])


def _forecast_csv(folder: Path, files: list[str], o: dict[str, Any]) -> SeaStateSeries:
    from liftcast.io.forecast_csv import read_forecast_csv

    return read_forecast_csv(folder / files[0])


def _ww3(folder: Path, files: list[str], o: dict[str, Any]) -> SeaStateSeries:
    from liftcast.io.ww3 import read_ww3

    return read_ww3(folder / files[0], station=o.get("station"))


def _ndbc(folder: Path, files: list[str], o: dict[str, Any]) -> SeaStateSeries:
    from liftcast.io.ndbc import read_ndbc

    by_kind: dict[str, Path] = {}
    for f in files:
        low = f.lower()
        for kind in ("swdir2", "swdir", "swr1", "swr2", "swden", "data_spec"):
            if kind in low:
                by_kind.setdefault(kind, folder / f)
                break
    spectral = by_kind.get("swden") or by_kind.get("data_spec")
    if spectral is None:
        raise InputError("files", "NDBC upload needs the spectral density file (.swden or "
                         ".data_spec) and optionally .swdir/.swdir2/.swr1/.swr2")
    return read_ndbc(spectral, swdir=by_kind.get("swdir"), swdir2=by_kind.get("swdir2"),
                     swr1=by_kind.get("swr1"), swr2=by_kind.get("swr2"),
                     method=o.get("method", "mem"))


def _spt(folder: Path, files: list[str], o: dict[str, Any]) -> SeaStateSeries:
    from liftcast.io.datawell_spt import read_spt

    paths = sorted(folder / f for f in files if f.lower().endswith(".spt")) or [
        folder / files[0]]
    return read_spt(paths, time_utc=o.get("time_utc"), method=o.get("method", "cos2s"))


def _option(o: dict[str, Any], key: str, kinds: tuple[type, ...], what: str) -> Any:
    """``o[key]`` if it is one of ``kinds`` (bool excluded), else an error naming it."""
    value = o[key]
    if isinstance(value, bool) or not isinstance(value, kinds):
        raise InputError(f"options.{key}", f"must be {what}, got {value!r}")
    return value


def _swan(folder: Path, files: list[str], o: dict[str, Any]) -> SeaStateSeries:
    from liftcast.io.swan_spec import read_swan_spec

    kw: dict[str, Any] = {}
    if "location" in o:
        kw["location"] = _option(o, "location", (int, str, list), "an index, 'x,y' or [x, y]")
    if "time_utc" in o:
        kw["time_utc"] = _option(o, "time_utc", (str,), "an ISO 8601 UTC time")
    if "rho" in o:
        kw["rho"] = float(_option(o, "rho", (int, float), "a density in kg/m^3"))
    if "method" in o:
        kw["method"] = _option(o, "method", (str,), "'cos2s' or another spreading method")
    return read_swan_spec(folder / files[0], **kw)


def _octopus(folder: Path, files: list[str], o: dict[str, Any]) -> SeaStateSeries:
    from liftcast.io.octopus import read_octopus

    site = _option(o, "site", (int,), "a 0-based site index") if "site" in o else None
    return read_octopus(folder / files[0], site=site)


READERS: dict[str, Reader[SeaStateSeries]] = {
    "forecast-json": _forecast_json,
    "forecast-csv": _forecast_csv,
    "ww3-nc": _ww3,
    "ndbc": _ndbc,
    "datawell-spt": _spt,
    "swan-spec": _swan,
    "octopus": _octopus,
}
SEA_STATE_FORMATS = tuple(READERS)


def series_to_bytes(series: SeaStateSeries) -> bytes:
    from liftcast.io.forecast_json import forecast_to_dict

    return json.dumps(forecast_to_dict(series), separators=(",", ":")).encode()


def series_from_bytes(data: bytes) -> SeaStateSeries:
    from liftcast.io.forecast_json import read_forecast_json

    return read_forecast_json(json.loads(data))


def summarise(series: SeaStateSeries) -> dict[str, Any]:
    hs = series.hs()
    times = series.times_utc()
    return {
        "n_steps": len(series),
        "start_utc": times[0].isoformat().replace("+00:00", "Z"),
        "end_utc": times[-1].isoformat().replace("+00:00", "Z"),
        "hs_min_m": float(np.min(hs)), "hs_max_m": float(np.max(hs)),
        "parametric_steps": int(np.sum(series.is_parametric)),
        "location": series.location.name,
    }


def import_sea_states(
    session: Session, *, name: str, kind: str, fmt: str, uploads: list[tuple[str, bytes]],
    options: dict[str, Any] | None = None, created_by: str = "system",
) -> SeaStateSet:
    """Read and store a forecast or buoy series. Caller owns the transaction."""
    if kind not in ("forecast", "buoy"):
        raise InputError("kind", f"must be 'forecast' or 'buoy', got {kind!r}")
    if fmt not in READERS:
        raise InputError("format", f"unknown sea-state format {fmt!r}; one of "
                         f"{', '.join(SEA_STATE_FORMATS)}")
    if name_taken(session, SeaStateSet, name):
        raise Conflict(f"sea-state set {name!r} exists")
    series = read_uploaded(uploads, READERS[fmt], options, (ValueError, KeyError, OSError))
    blob = put_blob(session, series_to_bytes(series), "application/json")
    original = put_blob(session, uploads[0][1], "application/octet-stream") if len(
        uploads) == 1 else None
    row = SeaStateSet(
        name=name, kind=kind, format=fmt, source_filename=", ".join(f for f, _ in uploads),
        issued_utc=None if series.issued is None else to_datetime_utc(series.issued),
        sha256=blob.sha256, data_blob_id=blob.id,
        original_blob_id=original.id if original else None,
        summary=summarise(series), created_by=created_by)
    session.add(row)
    session.flush()
    return row


def get_sea_state_set(session: Session, key: str | int) -> SeaStateSet:
    return get_by_id_or_name(session, SeaStateSet, key, "sea-state set")


def load_series(session: Session, key: str | int) -> SeaStateSeries:
    row = get_sea_state_set(session, key)
    return series_from_bytes(get_blob(session, row.data_blob_id).data)

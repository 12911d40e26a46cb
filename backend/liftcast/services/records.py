"""Measured lift records: import (validated, stored losslessly), look-up, comparison.

An upload is one zip archive or the files of a record folder (``record.json``, the time
series CSVs, the wave spectrum, optionally an embedded stage-model file). The files are
stored as one zip blob exactly as uploaded (a single zip is kept byte for byte) in the
same transaction as the :class:`~liftcast.db.models.LiftRecordRow`, so a refused upload
leaves nothing behind. Records are validated by :func:`liftcast.io.lift_record.
read_lift_record` against the body and connector names of their stage model: the model
named at upload, else the one ``record.json`` refers to (``stage_model.name``/
``version`` of a stored model, or ``stage_model.file`` inside the record).
"""

from __future__ import annotations

import io
import json
import logging
import zipfile
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath
from typing import Any

import numpy as np
from sqlalchemy import select
from sqlalchemy.orm import Session

from liftcast.core.model import StageModel
from liftcast.core.records import LiftRecord
from liftcast.db.blobs import get_blob, put_blob
from liftcast.db.lookup import get_by_id_or_name, name_taken
from liftcast.db.models import LiftRecordRow
from liftcast.errors import Conflict, InputError, NotFound

LOG = logging.getLogger(__name__)

ZIP_MEDIA_TYPE = "application/zip"


# -- packing uploads -------------------------------------------------------------------------
def _safe_name(name: str) -> str:
    p = PurePosixPath(name.replace("\\", "/"))
    if p.is_absolute() or ".." in p.parts or not p.name:
        raise InputError("file", f"{name!r}: file names must be relative, inside the record")
    return str(p)


def pack_uploads(uploads: list[tuple[str, bytes]]) -> bytes:
    """One zip archive of the upload: a single ``.zip`` as is, else the files zipped.

    Folder uploads may carry relative paths (``rec/record.json``); the common folder is
    kept, so ``record.json`` may sit in a sub-folder as the reader allows.
    """
    if not uploads:
        raise InputError("file", "no file uploaded")
    if len(uploads) == 1 and uploads[0][0].lower().endswith(".zip"):
        data = uploads[0][1]
        if not zipfile.is_zipfile(io.BytesIO(data)):
            raise InputError("file", f"{uploads[0][0]}: not a valid zip archive")
        return data
    names = [_safe_name(n or "upload") for n, _ in uploads]
    if len(set(names)) != len(names):
        raise InputError("file", f"duplicate file names in the upload: {sorted(names)}")
    if any(n.lower().endswith(".zip") for n in names):
        raise InputError("file", "upload one zip archive, or the record's files, not both")
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as z:
        for n, (_, data) in zip(names, uploads, strict=True):
            z.writestr(n, data)
    return buf.getvalue()


def pack_folder(folder: str | Path) -> bytes:
    """A record folder as a zip (files relative to the folder)."""
    root = Path(folder)
    files = [(str(p.relative_to(root)), p.read_bytes()) for p in sorted(root.rglob("*"))
             if p.is_file()]
    return pack_uploads(files)


def _record_json(archive: bytes) -> dict[str, Any]:
    with zipfile.ZipFile(io.BytesIO(archive)) as z:
        names = [n for n in z.namelist() if n.endswith("record.json")]
        if not names:
            raise InputError("record.json", "the upload holds no record.json")
        try:
            meta = json.loads(z.read(min(names, key=len)).decode("utf-8-sig"))
        except (json.JSONDecodeError, UnicodeDecodeError) as exc:
            raise InputError("record.json", f"not valid JSON: {exc}") from exc
    if not isinstance(meta, dict):
        raise InputError("record.json", "must hold a JSON object")
    return meta


def _archive_file(archive: bytes, name: str) -> bytes:
    with zipfile.ZipFile(io.BytesIO(archive)) as z:
        rj = min((n for n in z.namelist() if n.endswith("record.json")), key=len)
        prefix = rj[: -len("record.json")]
        try:
            return z.read(prefix + _safe_name(name))
        except KeyError as exc:
            raise InputError("stage_model.file", f"the record has no file {name!r}") from exc


def specific_force_flags(meta: Mapping[str, Any]) -> dict[str, bool]:
    """Per-channel ``includes_gravity`` flags of ``record.json`` (default True).

    Local-axis acceleration channels of raw accelerometers include the gravity component
    of the sensor's tilt; processed ones declare ``"includes_gravity": false``.
    """
    out: dict[str, bool] = {}
    for i, ch in enumerate(meta.get("channels") or []):
        if isinstance(ch, dict) and isinstance(ch.get("name"), str):
            flag = ch.get("includes_gravity", True)
            if not isinstance(flag, bool):
                raise InputError(f"channels[{i}].includes_gravity", "must be true or false")
            out[ch["name"]] = flag
    return out


# -- stage models of records --------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class ModelInputs:
    """A stage model ready to solve: the model, its hydrodynamic databases, its source."""

    model: StageModel
    hydro: dict[str, Any]
    source: dict[str, Any]
    row_id: int | None = None
    motions: dict[str, Any] = field(default_factory=dict)


def _parse_model(doc: Any, where: str) -> StageModel:
    from liftcast.io.model_json import read_model_json

    try:
        return read_model_json(doc)
    except InputError:
        raise
    except (ValueError, KeyError, TypeError) as exc:
        raise InputError(where, str(exc)) from exc


def stored_model_inputs(session: Session, name: str, version: int | None = None) -> ModelInputs:
    """A stored stage model with its hydro datasets loaded."""
    from liftcast.services.hydro_datasets import load_database
    from liftcast.services.stage_models import get_stage_model

    row = get_stage_model(session, name, version)
    hydro = {ref: load_database(session, int(v["id"])) for ref, v in (row.hydro_refs or {}).items()}
    return ModelInputs(_parse_model(row.model, "stage_model"), hydro,
                       {"name": row.name, "version": row.version, "id": row.id}, row.id)


def record_model_inputs(session: Session | None, meta: Mapping[str, Any], archive: bytes | None,
                        *, model_name: str | None = None, model_version: int | None = None
                        ) -> ModelInputs | None:
    """The stage model a record is compared with (None if it names none).

    Order: the explicit ``model_name``; the record's ``stage_model.file`` (embedded);
    the record's ``stage_model.name``/``version`` (stored, needs ``session``).
    """
    ref = meta.get("stage_model") or {}
    if not isinstance(ref, dict):
        raise InputError("stage_model", "must be an object {name, version} or {file}")
    if model_name:
        if session is None:
            raise InputError("stage_model", "a stored model needs the database")
        return stored_model_inputs(session, model_name, model_version)
    if ref.get("file") and archive is not None:
        raw = _archive_file(archive, str(ref["file"]))
        try:
            doc = json.loads(raw.decode("utf-8-sig"))
        except (json.JSONDecodeError, UnicodeDecodeError) as exc:
            raise InputError("stage_model.file", f"not valid JSON: {exc}") from exc
        return ModelInputs(_parse_model(doc, "stage_model.file"), {},
                           {"file": str(ref["file"])})
    if ref.get("name"):
        if session is None:
            raise InputError("stage_model.name", f"stored model {ref['name']!r} needs the "
                             "database (or pass a model file)")
        version = ref.get("version")
        if version is not None and not isinstance(version, int):
            raise InputError("stage_model.version", "must be an integer")
        try:
            return stored_model_inputs(session, str(ref["name"]), version)
        except NotFound as exc:
            raise InputError("stage_model.name", f"no stored stage model {ref['name']!r}"
                             + (f" version {version}" if version else "")) from exc
    return None


# -- import ---------------------------------------------------------------------------------
def summarise(record: LiftRecord) -> dict[str, Any]:
    chans = []
    for c in record.channels:
        chans.append({
            "name": c.name, "kind": c.kind, "unit": c.unit, "body": c.body,
            "connectors": list(c.connectors), "n_samples": int(c.time.size),
            "sample_rate_hz": round(c.sample_rate, 6),
            "duration_s": float(c.time[-1] - c.time[0]),
            "noise_std": c.noise_std,
        })
    out: dict[str, Any] = {
        "name": record.name, "stage": record.stage,
        "start_time_utc": record.start_time.isoformat().replace("+00:00", "Z"),
        "duration_s": record.duration, "vessel_heading_deg": record.vessel_heading_deg,
        "channels": chans, "stage_model": dict(record.stage_model),
    }
    spec = record.wave_spectrum
    if spec is not None and not spec.batch_shape:
        s1 = spec.frequency_spectrum()
        out["wave_spectrum"] = {
            "hs_m": float(spec.hs()), "tp_s": float(2 * np.pi / spec.omega[int(np.argmax(s1))]),
            "mean_direction_from_deg": float(np.rad2deg(spec.mean_direction())),
            "n_directions": int(spec.direction.size), "n_frequencies": int(spec.omega.size),
        }
    out.update({k: v for k, v in record.metadata.items() if isinstance(v, str)})
    return out


def read_archive(archive: bytes, *, model: ModelInputs | None = None,
                 strict: bool = True) -> LiftRecord:
    """Read a record archive, checking channel bodies/connectors against ``model``."""
    from liftcast.io.lift_record import model_names_of, read_lift_record

    names = None if model is None else model_names_of(model.model)
    try:
        return read_lift_record(archive, model_names=names, strict=strict)
    except InputError:
        raise
    except (ValueError, KeyError, zipfile.BadZipFile) as exc:
        raise InputError("file", str(exc)) from exc


def import_record(
    session: Session,
    *,
    uploads: list[tuple[str, bytes]],
    name: str | None = None,
    stage_model: str | None = None,
    stage_model_version: int | None = None,
    created_by: str = "system",
) -> LiftRecordRow:
    """Validate and store a lift record. Caller owns the transaction (commit/rollback).

    Parameters
    ----------
    uploads : ``(filename, bytes)``: one zip, or the record's files.
    name : stored name (default the record's ``name``); must be unused.
    stage_model, stage_model_version : a stored stage model to validate and compare
        against (default: the one ``record.json`` refers to).

    Raises
    ------
    InputError
        Unreadable record, channels naming unknown bodies/connectors, unknown model.
    Conflict
        The name is taken.
    """
    archive = pack_uploads(uploads)
    meta = _record_json(archive)
    specific_force_flags(meta)
    inputs = record_model_inputs(session, meta, archive, model_name=stage_model,
                                 model_version=stage_model_version)
    record = read_archive(archive, model=inputs)
    key = name or record.name
    if not key or len(key) > 200:
        raise InputError("name", "must be 1–200 characters")
    if name_taken(session, LiftRecordRow, key):
        raise Conflict(f"lift record {key!r} exists")
    if record.wave_spectrum is None:
        LOG.info("record %r has no wave spectrum: it can be stored but not compared", key)
    blob = put_blob(session, archive, ZIP_MEDIA_TYPE)
    summary = summarise(record)
    summary["stage_model_ref"] = None if inputs is None else inputs.source
    row = LiftRecordRow(
        name=key, stage=record.stage[:50], stage_model_id=None if inputs is None else inputs.row_id,
        sha256=blob.sha256, blob_id=blob.id, summary=summary,
        findings=[{"severity": f.severity, "channel": f.channel, "field": f.field,
                   "message": f.message} for f in record.findings],
        created_by=created_by)
    session.add(row)
    session.flush()
    return row


def get_record(session: Session, key: str | int) -> LiftRecordRow:
    """A stored record by id or name."""
    return get_by_id_or_name(session, LiftRecordRow, key, "lift record")


def list_records(session: Session) -> list[LiftRecordRow]:
    return list(session.scalars(select(LiftRecordRow).order_by(LiftRecordRow.id)))


def record_archive(session: Session, row: LiftRecordRow) -> bytes:
    return get_blob(session, row.blob_id).data


# -- comparison -------------------------------------------------------------------------------
def compare_archive(
    archive: bytes,
    *,
    session: Session | None = None,
    model: ModelInputs | None = None,
    model_name: str | None = None,
    model_version: int | None = None,
    band: tuple[float, float] | None = None,
    nperseg: int | None = None,
    figures: bool = True,
    arrays: bool = True,
) -> dict[str, Any]:
    """Compare a record archive with its (or the given) stage model.

    Returns the report (``ComparisonReport.to_dict``), plus ``"figures"`` (Plotly JSON)
    and ``"model_source"``.
    """
    from liftcast.core.comparison import ComparisonError, compare

    meta = _record_json(archive)
    flags = specific_force_flags(meta)
    inputs = model or record_model_inputs(session, meta, archive, model_name=model_name,
                                          model_version=model_version)
    if inputs is None:
        raise InputError("stage_model", "the record names no stage model; pass one")
    record = read_archive(archive, model=inputs)
    try:
        report = compare(record, inputs.model, inputs.hydro, band=band, nperseg=nperseg,
                         motions=inputs.motions, specific_force=flags)
    except ComparisonError as exc:
        raise InputError(_field_of(str(exc)), str(exc)) from exc
    out = report.to_dict(arrays=arrays or figures)
    if figures:
        from liftcast.services.figures import comparison_figures

        out["figures"] = comparison_figures(out)
    if not arrays:
        out.pop("spectra", None)
        out.pop("transfer_functions", None)
    out["model_source"] = inputs.source
    return out


def _field_of(message: str) -> str:
    head = message.split(":", 1)[0].strip()
    return head if head and " " not in head else "record"


def compare_record(session: Session, key: str | int, **kwargs: Any) -> dict[str, Any]:
    """Compare a stored record (by id or name); keyword arguments as :func:`compare_archive`."""
    row = get_record(session, key)
    out = compare_archive(record_archive(session, row), session=session, **kwargs)
    out["record_id"] = row.id
    return out


__all__ = [
    "ModelInputs", "compare_archive", "compare_record", "get_record", "import_record",
    "list_records", "pack_folder", "pack_uploads", "read_archive", "record_archive",
    "record_model_inputs", "specific_force_flags", "stored_model_inputs", "summarise",
]

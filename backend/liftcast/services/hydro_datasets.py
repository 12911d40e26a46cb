"""Import of hydrodynamic datasets: read any supported format, check, store immutably.

The original upload and the normalised archive are stored as blobs in the same
transaction as the row, so a failed import leaves nothing behind.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from sqlalchemy.orm import Session

from liftcast.core.hydro import HydroDatabase, HydroDataError
from liftcast.db.blobs import get_blob, put_blob
from liftcast.db.lookup import get_by_id_or_name, name_taken
from liftcast.db.models import HydroDataset
from liftcast.errors import Conflict, InputError
from liftcast.io.hydro_npz import hydro_from_bytes, hydro_to_bytes
from liftcast.services.uploads import Reader, read_uploaded

# Re-exported: the upload helpers lived here before services/uploads.py.
from liftcast.services.uploads import unpack_uploads as unpack_uploads
from liftcast.services.uploads import without_folder as without_folder

HYDRO_FORMATS = ("capytaine-nc", "wamit", "liftcast-npz")


def _read_capytaine(folder: Path, files: list[str], options: dict[str, Any]) -> HydroDatabase:
    from liftcast.io.capytaine_nc import read_capytaine_nc

    nc = [f for f in files if f.lower().endswith((".nc", ".nc4", ".netcdf"))] or files
    # The service runs the import checks itself (run_checks) and stores their findings.
    return read_capytaine_nc(folder / nc[0], **{"checks": "off", **options})


def _read_wamit(folder: Path, files: list[str], options: dict[str, Any]) -> HydroDatabase:
    from liftcast.io.wamit import read_wamit

    stems = {Path(f).stem for f in files if Path(f).suffix.lower() in (".1", ".3", ".hst")}
    if len(stems) != 1:
        raise InputError("files", f"expected one WAMIT run (.1, .3, .hst of one stem), got "
                         f"{sorted(files)}")
    return read_wamit(folder / stems.pop(), **{"checks": "off", **options})


def _read_npz(folder: Path, files: list[str], _options: dict[str, Any]) -> HydroDatabase:
    return hydro_from_bytes((folder / files[0]).read_bytes())


READERS: dict[str, Reader[HydroDatabase]] = {
    "capytaine-nc": _read_capytaine,
    "wamit": _read_wamit,
    "liftcast-npz": _read_npz,
}


def summarise(db: HydroDatabase) -> dict[str, Any]:
    return {
        "bodies": list(db.body_names),
        "n_omega": int(db.omega.size),
        "omega_min_rad_s": float(db.omega.min()),
        "omega_max_rad_s": float(db.omega.max()),
        "headings_deg": [round(float(b), 6) for b in np.rad2deg(db.beta)],
        "water_depth_m": None if not np.isfinite(db.water_depth) else float(db.water_depth),
        "rho_kg_m3": db.rho,
    }


def run_checks(db: HydroDatabase) -> list[dict[str, Any]]:
    """Import checks as JSON-able findings; errors refuse the import (InputError)."""
    from dataclasses import asdict

    from liftcast.core.hydro_checks import check_hydro_database

    report = check_hydro_database(db)
    out = []
    for f in report.findings:
        row = {k: (v if isinstance(v, str | int | float | bool | type(None)) else
                   np.asarray(v, dtype=float).tolist()) for k, v in asdict(f).items()}
        out.append(row)
    if report.errors:
        e = report.errors[0]
        raise InputError(e.field, f"import check failed ({e.code}): {e.message}")
    return out


def import_hydro_dataset(
    session: Session,
    *,
    name: str,
    fmt: str,
    uploads: list[tuple[str, bytes]],
    options: dict[str, Any] | None = None,
    created_by: str = "system",
    vessel_id: int | None = None,
) -> HydroDataset:
    """Read, check and store a dataset. Caller owns the transaction (commit/rollback)."""
    if fmt not in READERS:
        raise InputError("format", f"unknown hydro format {fmt!r}; one of {HYDRO_FORMATS}")
    if name_taken(session, HydroDataset, name):
        raise Conflict(f"hydro dataset {name!r} exists (datasets are immutable)")
    db = read_uploaded(uploads, READERS[fmt], options,
                       (HydroDataError, ValueError, KeyError, OSError))
    checks = run_checks(db)
    archive = hydro_to_bytes(db)
    data_blob = put_blob(session, archive, "application/x-liftcast-hydro-npz")
    original = uploads[0][1] if len(uploads) == 1 else None
    original_blob = put_blob(session, original, "application/octet-stream") if original else None
    row = HydroDataset(name=name, format=fmt, source_filename=", ".join(f for f, _ in uploads),
                       sha256=data_blob.sha256, data_blob_id=data_blob.id,
                       original_blob_id=original_blob.id if original_blob else None,
                       summary=summarise(db), checks=checks, created_by=created_by,
                       vessel_id=vessel_id)
    session.add(row)
    session.flush()
    return row


def get_dataset(session: Session, key: str | int) -> HydroDataset:
    return get_by_id_or_name(session, HydroDataset, key, "hydro dataset")


def load_database(session: Session, key: str | int) -> HydroDatabase:
    """The stored dataset as a HydroDatabase."""
    row = get_dataset(session, key)
    return hydro_from_bytes(get_blob(session, row.data_blob_id).data)

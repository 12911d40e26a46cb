"""``liftcast calibrate``: find the effect behind a record's model-vs-measurement gap.

::

    liftcast calibrate RECORD [--model stage.json] [--hydro NAME=FILE] [--motion NAME=FILE]
                              [--band 0.3:1.6] [--nperseg 512] [--effect NAME ...] [--json]

``RECORD`` is a record folder, ``record.json`` or zip (``docs/formats.md``, "Lift
records"), the name of a record shipped with Liftcast (``demo``), or the name or id of a
record stored in the database. The stage model is ``--model`` if given, else the one the
record names: embedded (``stage_model.file``), shipped (``liftcast/data/models``, with
the shipped hydrodynamic data) or stored in the database. Prints the calibration report
(``docs/formats.md``, "Calibration report") as JSON with ``--json``, else a summary.
Nothing is stored (the API stores calibrated model versions).
"""

from __future__ import annotations

import io
import json
import logging
import zipfile
from pathlib import Path
from typing import Annotated, Any, NoReturn

import typer

LOG = logging.getLogger(__name__)


def _fail(message: str, *, code: int = 1) -> NoReturn:
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(code)


def _shipped(kind: str, name: str) -> Path | None:
    from liftcast.services.seed import data_dir

    base = data_dir() / kind
    for cand in (base / name, base / f"{name}.json"):
        if cand.exists() and cand.resolve().is_relative_to(base.resolve()):
            return cand
    return None


def _archive_of(record: str) -> tuple[bytes, str]:
    """The record as zip bytes and where it came from."""
    from liftcast.services.records import pack_folder

    path = Path(record)
    if not path.exists():
        shipped = _shipped("records", record)
        if shipped is not None and (shipped / "record.json").exists():
            return pack_folder(shipped), f"shipped record {record!r}"
        return _stored_archive(record), f"stored record {record!r}"
    if path.is_dir():
        return pack_folder(path), str(path)
    if path.name == "record.json":
        return pack_folder(path.parent), str(path.parent)
    return path.read_bytes(), str(path)


def _stored_archive(key: str) -> bytes:
    from liftcast.db.session import transaction
    from liftcast.services import records as svc
    from liftcast.settings import get_settings

    try:
        with transaction(get_settings().database_url) as session:
            return svc.record_archive(session, svc.get_record(session, key))
    except LookupError:
        raise
    except Exception as exc:  # no database, or not migrated: say what was looked for
        first = (str(exc).splitlines() or [type(exc).__name__])[0]
        raise FileNotFoundError(f"{key!r} is not a record folder, zip or shipped record, and "
                                f"the database could not be searched ({first})") from exc


def _meta(archive: bytes) -> dict[str, Any]:
    with zipfile.ZipFile(io.BytesIO(archive)) as z:
        name = min((n for n in z.namelist() if n.endswith("record.json")), key=len)
        meta = json.loads(z.read(name).decode("utf-8-sig"))
    return meta if isinstance(meta, dict) else {}


def _shipped_model(name: str) -> tuple[Any, dict[str, Any]] | None:
    """A shipped stage model and its shipped hydrodynamic databases."""
    from liftcast.io.capytaine_nc import read_capytaine_nc
    from liftcast.io.model_json import read_model_json
    from liftcast.services.seed import DEMO_DATASETS, data_dir

    path = _shipped("models", name)
    if path is None or path.is_dir():
        return None
    model = read_model_json(path)
    files = {ds.reference: ds.filename for ds in DEMO_DATASETS}
    hydro = {}
    for b in model.bodies:
        if b.hydro is not None and b.hydro.database in files:
            hydro[b.hydro.database] = read_capytaine_nc(
                data_dir() / "hydro" / files[b.hydro.database])
    return model, hydro


def _model_inputs(meta: dict[str, Any], archive: bytes, model_path: Path | None,
                  hydro: list[str], motion: list[str]) -> tuple[Any, dict, dict]:
    from liftcast.cli.solver import _inputs
    from liftcast.services.records import record_model_inputs

    if model_path is not None:
        return _inputs(model_path, hydro, motion)
    from liftcast.cli.solver import _pairs, load_hydro, load_motion

    extra_h = {n: load_hydro(p) for n, p in _pairs(hydro, "--hydro").items()}
    extra_m = {n: load_motion(p) for n, p in _pairs(motion, "--motion").items()}
    ref = meta.get("stage_model") or {}
    if isinstance(ref, dict) and ref.get("file"):
        inputs = record_model_inputs(None, meta, archive)
        assert inputs is not None
        return inputs.model, {**inputs.hydro, **extra_h}, {**inputs.motions, **extra_m}
    name = ref.get("name") if isinstance(ref, dict) else None
    if name:
        shipped = _shipped_model(str(name))
        if shipped is not None:
            return shipped[0], {**shipped[1], **extra_h}, extra_m
        from liftcast.db.session import transaction
        from liftcast.settings import get_settings

        with transaction(get_settings().database_url) as session:
            inputs = record_model_inputs(session, meta, archive)
        assert inputs is not None
        return inputs.model, {**inputs.hydro, **extra_h}, {**inputs.motions, **extra_m}
    raise ValueError("--model: the record names no stage model; give one")


def calibrate(
    record: Annotated[str, typer.Argument(help="Record folder, zip or record.json; a shipped "
                                          "record name (demo); or a stored record name/id.")],
    model: Annotated[Path | None, typer.Option("--model", help="Stage-model JSON file "
                                               "(default: the record's model).")] = None,
    hydro: Annotated[list[str], typer.Option(
        "--hydro", help="Hydrodynamic database NAME=FILE (.nc, .npz); repeatable.")] = [],  # noqa: B006
    motion: Annotated[list[str], typer.Option(
        "--motion", help="Motion RAO of a prescribed body NAME=FILE; repeatable.")] = [],  # noqa: B006
    band: Annotated[str | None, typer.Option(
        "--band", help="Analysis band LOW:HIGH [rad/s] (default: the wave band).")] = None,
    nperseg: Annotated[int | None, typer.Option("--nperseg", min=16,
                                                help="Welch segment length.")] = None,
    effect: Annotated[list[str], typer.Option(
        "--effect", help="Only try this effect (repeatable).")] = [],  # noqa: B006
    as_json: Annotated[bool, typer.Option("--json", help="Print the report as JSON.")] = False,
) -> None:
    """Diagnose the discrepancy between a record and its stage model: which effect
    (connector damping or stiffness, body damping or lost roll/pitch restoring, sensor
    clock offset or heave filter, load-cell transfer, tugger restraint) explains it, or
    none, or that the data cannot decide."""
    from liftcast.core.calibration import EFFECT_NAMES, CalibrationSettings
    from liftcast.core.calibration import calibrate as run
    from liftcast.services.records import read_archive, specific_force_flags

    if model is None and not hydro and not motion and not Path(record).exists():
        stored = _calibrate_stored(record, band, nperseg, effect)
        if stored is not None:
            if as_json:
                typer.echo(json.dumps(stored, indent=2, allow_nan=False))
            else:
                mv = stored.get("model_version") or {}
                typer.echo(f"stored record {record!r}: {stored['decision']} — "
                           f"{stored['named_effect']}; {stored['reason']}")
                if mv:
                    typer.echo(f"calibrated model stored as {mv.get('name')} "
                               f"v{mv.get('version')}")
            return
    try:
        bad = [e for e in effect if e not in EFFECT_NAMES]
        if bad:
            raise ValueError(f"--effect: unknown effect(s) {bad}; known: {list(EFFECT_NAMES)}")
        band_t = None
        if band is not None:
            parts = band.split(":")
            if len(parts) != 2:
                raise ValueError(f"--band: expected LOW:HIGH in rad/s, got {band!r}")
            band_t = (float(parts[0]), float(parts[1]))
        archive, source = _archive_of(record)
        meta = _meta(archive)
        stage_model, dbs, raos = _model_inputs(meta, archive, model, hydro, motion)
        rec = read_archive(archive)
        settings = CalibrationSettings(
            band_rad_s=band_t, nperseg=nperseg,
            effects=tuple(e for e in effect if e != "none") or None,
            specific_force=specific_force_flags(meta))
        result = run(rec, stage_model, hydro=dbs, motions=raos, settings=settings)
    except (ValueError, OSError, KeyError, LookupError, zipfile.BadZipFile) as exc:
        _fail(str(exc))
    report = result.report
    if as_json:
        doc = report.to_dict()
        doc["record"] = {"name": rec.name, "source": source}
        doc["model"] = stage_model.name
        typer.echo(json.dumps(doc, indent=2, allow_nan=False))
        return
    typer.echo(f"record {rec.name!r} ({source}) against model {stage_model.name!r}")
    typer.echo(f"decision: {report.decision} — {report.named_effect}")
    typer.echo(report.reason)
    if report.fitted_parameters:
        shown = {k: v for k, v in report.fitted_parameters.items()
                 if isinstance(v, int | float | str)}
        typer.echo(f"fitted: {shown}")
    typer.echo(f"gap: {report.gap_before:.3f} -> {report.gap_after:.3f}; phase gap "
               f"{report.phase_gap_before:.3f} -> {report.phase_gap_after:.3f} rad")
    typer.echo(f"{'effect':24} {'variant':16} {'ΔBIC':>10} {'confidence':>10}  why not")
    for c in report.candidates:
        typer.echo(f"{c.effect:24} {c.variant:16} {c.delta_bic:10.1f} {c.confidence:10.3f}  "
                   f"{c.rejected_because or ''}")


def _calibrate_stored(record: str, band: str | None, nperseg: int | None,
                      effect: list[str]) -> dict[str, Any] | None:
    """Calibrate a record stored in the database and store the calibrated model version
    (parent, effect, fitted values, record) — the same as POST /records/{id}/calibrations.
    None when the database holds no such record (the shipped/file paths then apply)."""
    from liftcast.db.session import transaction
    from liftcast.errors import LiftcastError, NotFound
    from liftcast.services.calibration import calibrate_stored_record
    from liftcast.settings import get_settings

    options: dict[str, Any] = {}
    if band is not None:
        parts = band.split(":")
        if len(parts) != 2:
            _fail(f"--band: expected LOW:HIGH in rad/s, got {band!r}")
        options["band_rad_s"] = [float(parts[0]), float(parts[1])]
    if nperseg is not None:
        options["nperseg"] = nperseg
    if effect:
        options["effects"] = list(effect)
    try:
        with transaction(get_settings().database_url) as session:
            row = calibrate_stored_record(session, record, options=options, created_by="cli")
            doc = dict(row.report)
            doc["calibration_id"] = row.id
            return doc
    except NotFound:
        return None
    except (LiftcastError, ValueError, KeyError) as exc:
        _fail(str(exc))
    except Exception as exc:  # no database, or not migrated: fall back to files
        LOG.debug("stored-record calibration unavailable: %s", exc)
        return None
    return None


def register(app: typer.Typer) -> None:
    app.command("calibrate")(calibrate)


__all__ = ["calibrate", "register"]

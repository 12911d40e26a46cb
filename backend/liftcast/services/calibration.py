"""Calibrations of stored lift records: diagnose, store the calibrated model version.

:func:`calibrate_stored_record` runs :func:`liftcast.core.calibration.calibrate` on a
stored record against its stage model (or one named), and when an effect is *named*
stores the calibrated model as a new version of that stage model: its parent is the
model calibrated, ``reason`` says which record and effect, and ``calibration`` holds the
effect, its fitted parameters, the record and the measurement-chain correction (clock
offsets, load-pin transfer) that goes with the model. A
:class:`~liftcast.db.models.Calibration` row keeps the full report either way (``none``
and ``undecidable`` answers are results too).

A record whose model is embedded in the record (``stage_model.file``) has no stored
version to be the parent: the embedded model is stored first (reason "embedded in
record …").
"""

from __future__ import annotations

import io
import json
import logging
import zipfile
from collections.abc import Mapping, Sequence
from typing import Any

from sqlalchemy import select
from sqlalchemy.orm import Session

from liftcast.db.lookup import get_by_id
from liftcast.db.models import Calibration, LiftRecordRow, StageModel
from liftcast.errors import InputError, NotFound

LOG = logging.getLogger(__name__)


def _record_meta(archive: bytes) -> dict[str, Any]:
    with zipfile.ZipFile(io.BytesIO(archive)) as z:
        names = [n for n in z.namelist() if n.endswith("record.json")]
        if not names:
            raise InputError("record.json", "the stored record holds no record.json")
        meta = json.loads(z.read(min(names, key=len)).decode("utf-8-sig"))
    if not isinstance(meta, dict):
        raise InputError("record.json", "must hold a JSON object")
    return meta


def settings_from(options: Mapping[str, Any] | None, *,
                  specific_force: bool | Mapping[str, bool] = True) -> Any:
    """:class:`~liftcast.core.calibration.CalibrationSettings` from request options.

    Keys: ``band_rad_s`` ([low, high]), ``nperseg``, ``channels``, ``effects``,
    ``bic_threshold``, ``wave_scale_sigma``, ``options`` (per-effect settings).
    """
    from liftcast.core.calibration import EFFECT_NAMES, CalibrationSettings

    opts = dict(options or {})
    known = {"band_rad_s", "nperseg", "channels", "effects", "bic_threshold",
             "wave_scale_sigma", "options", "try_pairs"}
    unknown = sorted(set(opts) - known)
    if unknown:
        raise InputError(unknown[0], f"unknown calibration option (known: {sorted(known)})")
    band = opts.get("band_rad_s")
    if band is not None:
        try:
            lo, hi = (float(x) for x in band)
        except (TypeError, ValueError):
            raise InputError("band_rad_s", "must be [low, high] in rad/s") from None
        if not 0 < lo < hi:
            raise InputError("band_rad_s", f"need 0 < low < high, got [{lo}, {hi}]")
        band = (lo, hi)
    effects = opts.get("effects")
    if effects is not None:
        bad = [e for e in effects if e not in EFFECT_NAMES]
        if bad:
            raise InputError("effects", f"unknown effect(s) {bad}; known are "
                             f"{list(EFFECT_NAMES)}")
        effects = tuple(e for e in effects if e != "none")
    threshold = float(opts.get("bic_threshold", 10.0))
    if not threshold > 0:
        raise InputError("bic_threshold", "must be > 0")
    channels = opts.get("channels")
    return CalibrationSettings(
        band_rad_s=band, nperseg=opts.get("nperseg"),
        channels=None if channels is None else tuple(channels), effects=effects,
        options=dict(opts.get("options") or {}), bic_threshold=threshold,
        wave_scale_sigma=float(opts.get("wave_scale_sigma", 0.15)),
        try_pairs=bool(opts.get("try_pairs", True)), specific_force=specific_force)


def _hydro_names(row: StageModel) -> dict[str, str]:
    return {ref: str(v["dataset"]) for ref, v in (row.hydro_refs or {}).items()}


def calibration_reason(record_name: str, report: Mapping[str, Any]) -> str:
    """One line for the new model version's ``reason``."""
    params = report.get("fitted_parameters") or {}
    shown = ", ".join(f"{k}={v:.4g}" for k, v in params.items() if isinstance(v, float))
    return (f"calibration from record {record_name!r}: {report['named_effect']}"
            + (f" ({shown})" if shown else ""))


def calibrate_stored_record(
    session: Session,
    key: str | int,
    *,
    model_name: str | None = None,
    model_version: int | None = None,
    options: Mapping[str, Any] | None = None,
    store_model: bool = True,
    created_by: str = "system",
) -> Calibration:
    """Diagnose a stored record's discrepancy and store the result.

    Parameters
    ----------
    key : record id or name.
    model_name, model_version : the stored stage model to calibrate (default: the
        record's).
    options : see :func:`settings_from`.
    store_model : store the calibrated model as a new version when an effect is named.

    Returns
    -------
    The flushed :class:`~liftcast.db.models.Calibration` row (caller commits).

    Raises
    ------
    NotFound : no such record or model.
    InputError : the record cannot be calibrated (no model, no wave spectrum, band, …).
    """
    from liftcast.core.calibration import CalibrationError, calibrate, chain_from_dict
    from liftcast.core.calibration.effects import embed_motions
    from liftcast.core.comparison import ComparisonError
    from liftcast.core.model import ModelError
    from liftcast.io.model_json import model_to_dict
    from liftcast.services import records as rec_svc
    from liftcast.services.stage_models import store_stage_model

    row = rec_svc.get_record(session, key)
    archive = rec_svc.record_archive(session, row)
    meta = _record_meta(archive)
    flags = rec_svc.specific_force_flags(meta)
    if model_name is None and row.stage_model_id is not None:
        stored = session.get(StageModel, row.stage_model_id)
        if stored is not None:
            model_name, model_version = stored.name, stored.version
    inputs = rec_svc.record_model_inputs(session, meta, archive, model_name=model_name,
                                         model_version=model_version)
    if inputs is None:
        raise InputError("stage_model", f"record {row.name!r} names no stage model; give one "
                         "(model)")
    record = rec_svc.read_archive(archive, model=inputs)
    if inputs.row_id is None:
        base_row = store_stage_model(session, name=inputs.model.name or f"{row.name} model",
                                     model=model_to_dict(inputs.model), stage=row.stage,
                                     reason=f"embedded in record {row.name!r}",
                                     created_by=created_by)
    else:
        base_row = get_by_id(session, StageModel, inputs.row_id, "stage model")
    chain = chain_from_dict((base_row.calibration or {}).get("measurement_chain"))
    settings = settings_from(options, specific_force=flags)
    try:
        result = calibrate(record, inputs.model, hydro=inputs.hydro, motions=inputs.motions,
                           chain=chain, settings=settings)
    except (CalibrationError, ComparisonError, ModelError) as exc:
        raise InputError(_field_of(str(exc)), str(exc)) from exc
    report = result.report.to_dict()
    new_id = None
    if result.report.decision == "named" and store_model:
        parent = {"name": base_row.name, "version": base_row.version, "id": base_row.id}
        winner = result.report.candidates[0]
        calib = {
            "record": {"id": row.id, "name": row.name, "sha256": row.sha256},
            "parent": parent,
            "effect": result.report.named_effect,
            "variant": winner.variant,
            "parameters": report["fitted_parameters"],
            "measurement_chain": report["measurement_chain"],
            "gap_before": report["gap_before"], "gap_after": report["gap_after"],
            "phase_gap_before_rad": report["phase_gap_before_rad"],
            "phase_gap_after_rad": report["phase_gap_after_rad"],
        }
        new_row = store_stage_model(
            session, name=base_row.name,
            model=model_to_dict(embed_motions(result.state, inputs.motions)),
            stage=base_row.stage, hydro=_hydro_names(base_row),
            reason=calibration_reason(row.name, report), created_by=created_by,
            calibration=calib)
        new_id = new_row.id
        report["model_version"] = {"name": new_row.name, "version": new_row.version,
                                   "id": new_row.id, "parent": parent}
    cal = Calibration(record_id=row.id, base_model_id=base_row.id, new_model_id=new_id,
                      decision=result.report.decision,
                      named_effect=result.report.named_effect[:50], report=report,
                      created_by=created_by)
    session.add(cal)
    session.flush()
    return cal


def _field_of(message: str) -> str:
    head = message.split(":", 1)[0].strip()
    return head if head and " " not in head else "record"


def get_calibration(session: Session, key: str | int, calibration_id: int) -> Calibration:
    """A calibration of a stored record (404 if it belongs to another record)."""
    from liftcast.services.records import get_record

    rec = get_record(session, key)
    cal = session.get(Calibration, calibration_id)
    if cal is None or cal.record_id != rec.id:
        raise NotFound("calibration", f"{calibration_id} of record {rec.name!r}")
    return cal


def list_calibrations(session: Session, key: str | int) -> Sequence[Calibration]:
    from liftcast.services.records import get_record

    rec: LiftRecordRow = get_record(session, key)
    return list(session.scalars(select(Calibration).where(Calibration.record_id == rec.id)
                                .order_by(Calibration.id)))


__all__ = ["calibrate_stored_record", "calibration_reason", "get_calibration",
           "list_calibrations", "settings_from"]

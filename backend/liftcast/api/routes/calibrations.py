"""Calibrations of stored lift records: ``POST /records/{key}/calibrations`` runs the
discrepancy diagnosis and, when an effect is named, stores the calibrated model as a new
version; ``GET /records/{key}/calibrations/{cid}`` reads one back (the report format is
``docs/formats.md``, "Calibration report")."""

from __future__ import annotations

from datetime import datetime
from typing import Annotated, Any

from fastapi import APIRouter, Body
from pydantic import BaseModel, ConfigDict, Field

from liftcast.api.deps import Engineer, SessionDep, Viewer
from liftcast.db.models import Calibration
from liftcast.services import calibration as svc

router = APIRouter(prefix="/records", tags=["calibrations"])


class CalibrationRequest(BaseModel):
    """What to calibrate against and how (every field optional)."""

    model_config = ConfigDict(extra="forbid")

    model: str | None = Field(default=None, description="stored stage model to calibrate "
                              "(default: the record's)")
    model_version: int | None = Field(default=None, ge=1)
    band_low_rad_s: float | None = Field(default=None, gt=0)
    band_high_rad_s: float | None = Field(default=None, gt=0)
    nperseg: int | None = Field(default=None, ge=16, le=2**20)
    effects: list[str] | None = Field(default=None, description="effects to try (default "
                                      "all): connector_damping, connector_stiffness, "
                                      "body_viscous_damping, body_restoring, "
                                      "sensor_time_offset, sensor_highpass, "
                                      "load_cell_transfer, lift_object_restraint")
    channels: list[str] | None = Field(default=None, description="channels to use")
    bic_threshold: float = Field(default=10.0, gt=0, le=1e4,
                                 description="ΔBIC that counts as evidence")
    store_model: bool = Field(default=True, description="store the calibrated model as a "
                              "new version when an effect is named")


class CalibrationPublic(BaseModel):
    id: int
    record_id: int
    base_model_id: int = Field(description="stage-model version calibrated")
    new_model_id: int | None = Field(description="the calibrated version (named effects)")
    decision: str = Field(description="'named', 'none' or 'undecidable'")
    named_effect: str
    report: dict[str, Any] = Field(description="docs/formats.md, 'Calibration report'")
    created_at: datetime
    created_by: str


def _public(row: Calibration) -> CalibrationPublic:
    return CalibrationPublic.model_validate(row, from_attributes=True)


@router.post("/{key}/calibrations", response_model=CalibrationPublic, status_code=201)
def create_calibration(
    key: str, session: SessionDep, who: Engineer,
    body: Annotated[CalibrationRequest | None, Body()] = None,
) -> CalibrationPublic:
    """Find the effect behind the record's model-vs-measurement gap (or none, or
    "undecidable" naming the competitors), with the evidence; store the calibrated model
    version (parent: the model calibrated) when an effect is named."""
    req = body or CalibrationRequest()
    options: dict[str, Any] = {"bic_threshold": req.bic_threshold}
    if (req.band_low_rad_s is None) != (req.band_high_rad_s is None):
        from liftcast.errors import InputError

        raise InputError("band_low_rad_s", "give both band edges or neither")
    if req.band_low_rad_s is not None:
        options["band_rad_s"] = [req.band_low_rad_s, req.band_high_rad_s]
    for name in ("nperseg", "effects", "channels"):
        if getattr(req, name) is not None:
            options[name] = getattr(req, name)
    row = svc.calibrate_stored_record(session, key, model_name=req.model,
                                      model_version=req.model_version, options=options,
                                      store_model=req.store_model, created_by=who.name)
    session.commit()
    return _public(row)


@router.get("/{key}/calibrations", response_model=list[CalibrationPublic])
def list_calibrations(key: str, session: SessionDep, _: Viewer) -> list[CalibrationPublic]:
    """Every calibration of the record, oldest first."""
    return [_public(r) for r in svc.list_calibrations(session, key)]


@router.get("/{key}/calibrations/{cid}", response_model=CalibrationPublic)
def read_calibration(key: str, cid: int, session: SessionDep, _: Viewer) -> CalibrationPublic:
    """One calibration of the record."""
    return _public(svc.get_calibration(session, key, cid))

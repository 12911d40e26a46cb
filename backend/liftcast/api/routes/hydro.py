"""Hydrodynamic datasets: upload in any supported format, list, inspect."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, File, Form, UploadFile
from sqlalchemy import select

from liftcast.api.deps import Admin, Engineer, SessionDep, SettingsDep, Viewer
from liftcast.api.schemas import HydroDatasetPublic
from liftcast.api.uploads import read_import_form
from liftcast.db.models import HydroDataset, StageModel
from liftcast.errors import Conflict
from liftcast.services import hydro_datasets as svc

router = APIRouter(prefix="/hydro-datasets", tags=["hydrodynamics"])


def _public(row: HydroDataset) -> HydroDatasetPublic:
    return HydroDatasetPublic.model_validate(row, from_attributes=True)


@router.get("", response_model=list[HydroDatasetPublic])
def list_datasets(session: SessionDep, _: Viewer) -> list[HydroDatasetPublic]:
    return [_public(r) for r in session.scalars(select(HydroDataset).order_by(HydroDataset.id))]


@router.post("", response_model=HydroDatasetPublic, status_code=201)
async def upload_dataset(
    session: SessionDep,
    settings: SettingsDep,
    who: Engineer,
    name: Annotated[str, Form(min_length=1, max_length=200)],
    format: Annotated[str, Form(description=f"one of {', '.join(svc.HYDRO_FORMATS)}")],
    files: Annotated[list[UploadFile], File(description="dataset file(s), or one .zip")],
    options: Annotated[str, Form(description="reader options as a JSON object")] = "{}",
) -> HydroDatasetPublic:
    """Upload a dataset (Capytaine NetCDF; WAMIT .1/.3/.hst as several files or a zip)."""
    uploads, opts = await read_import_form(files, options, settings.max_upload_bytes)
    row = svc.import_hydro_dataset(session, name=name, fmt=format, uploads=uploads,
                                   options=opts, created_by=who.name)
    session.commit()
    return _public(row)


@router.get("/{key}", response_model=HydroDatasetPublic)
def read_dataset(key: str, session: SessionDep, _: Viewer) -> HydroDatasetPublic:
    return _public(svc.get_dataset(session, key))


@router.delete("/{key}", status_code=204)
def delete_dataset(key: str, session: SessionDep, _: Admin) -> None:
    """Delete a hydro dataset (admin). Refused (409) while a stage model refers to it."""
    row = svc.get_dataset(session, key)
    for model in session.scalars(select(StageModel)):
        if any(ref.get("id") == row.id for ref in (model.hydro_refs or {}).values()):
            raise Conflict(f"hydro dataset {row.name!r} is used by stage model "
                           f"{model.name!r} v{model.version}")
    session.delete(row)
    session.commit()

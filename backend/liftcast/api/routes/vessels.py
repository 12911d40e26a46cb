"""Vessels."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Path
from sqlalchemy import select

from liftcast.api.deps import Admin, Engineer, SessionDep, Viewer
from liftcast.api.schemas import VesselCreate, VesselPublic
from liftcast.db.lookup import get_by_id, name_taken
from liftcast.db.models import Vessel
from liftcast.errors import Conflict

RowId = Annotated[int, Path(ge=1, le=2**53, description="row id")]

router = APIRouter(prefix="/vessels", tags=["vessels"])


def _public(v: Vessel) -> VesselPublic:
    return VesselPublic.model_validate(v, from_attributes=True)


@router.get("", response_model=list[VesselPublic])
def list_vessels(session: SessionDep, _: Viewer) -> list[VesselPublic]:
    return [_public(v) for v in session.scalars(select(Vessel).order_by(Vessel.id))]


@router.post("", response_model=VesselPublic, status_code=201)
def create_vessel(body: VesselCreate, session: SessionDep, who: Engineer) -> VesselPublic:
    if name_taken(session, Vessel, body.name):
        raise Conflict(f"vessel {body.name!r} exists")
    v = Vessel(name=body.name, description=body.description, created_by=who.name)
    session.add(v)
    session.commit()
    return _public(v)


@router.get("/{vessel_id}", response_model=VesselPublic)
def get_vessel(vessel_id: RowId, session: SessionDep, _: Viewer) -> VesselPublic:
    return _public(get_by_id(session, Vessel, vessel_id, "vessel"))


@router.delete("/{vessel_id}", status_code=204)
def delete_vessel(vessel_id: RowId, session: SessionDep, _: Admin) -> None:
    session.delete(get_by_id(session, Vessel, vessel_id, "vessel"))
    session.commit()

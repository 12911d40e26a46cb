"""Planned operations: ordered stages with durations, headings and limits."""

from __future__ import annotations

from fastapi import APIRouter
from sqlalchemy import select

from liftcast.api.deps import Admin, Engineer, SessionDep, Viewer
from liftcast.api.schemas import OperationCreate, OperationPublic
from liftcast.db.lookup import get_by_id_or_name, name_taken
from liftcast.db.models import Operation
from liftcast.errors import Conflict
from liftcast.services.hashing import json_sha256

router = APIRouter(prefix="/operations", tags=["operations"])


def _public(o: Operation) -> OperationPublic:
    return OperationPublic.model_validate(o, from_attributes=True)


def get_operation(session: SessionDep, key: str) -> Operation:
    """By id (digits) or by name."""
    return get_by_id_or_name(session, Operation, key, "operation")


@router.get("", response_model=list[OperationPublic])
def list_operations(session: SessionDep, _: Viewer) -> list[OperationPublic]:
    return [_public(o) for o in session.scalars(select(Operation).order_by(Operation.id))]


@router.post("", response_model=OperationPublic, status_code=201)
def create_operation(body: OperationCreate, session: SessionDep, who: Engineer) -> OperationPublic:
    definition = body.model_dump(mode="json", exclude={"name", "description"})
    if name_taken(session, Operation, body.name):
        raise Conflict(f"operation {body.name!r} exists")
    row = Operation(name=body.name, description=body.description, definition=definition,
                    sha256=json_sha256(definition), created_by=who.name)
    session.add(row)
    session.commit()
    return _public(row)


@router.get("/{key}", response_model=OperationPublic)
def read_operation(key: str, session: SessionDep, _: Viewer) -> OperationPublic:
    return _public(get_operation(session, key))


@router.delete("/{key}", status_code=204)
def delete_operation(key: str, session: SessionDep, _: Admin) -> None:
    session.delete(get_operation(session, key))
    session.commit()

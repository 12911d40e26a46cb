"""Analyses: weather windows (go/no-go) and limiting sea-state tables; decision records."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from fastapi import APIRouter, Path, Query
from pydantic import BaseModel, ConfigDict, Field
from sqlalchemy import select

from liftcast.api.deps import Engineer, SessionDep, Viewer
from liftcast.api.routes.operations import get_operation
from liftcast.db.lookup import get_by_id
from liftcast.db.models import Analysis, Decision
from liftcast.errors import InputError
from liftcast.services import operability as svc
from liftcast.services.sea_states import get_sea_state_set, load_series

router = APIRouter(tags=["analyses"])


class AnalysisRequest(BaseModel):
    model_config = ConfigDict(extra="forbid")
    kind: Literal["weather-windows", "limiting-sea-states", "response-statistics",
                  "long-term"] = Field(examples=["weather-windows"])
    operation: str = Field(min_length=1, max_length=200, examples=["demo"])
    sea_state: str | None = Field(default=None, max_length=200, examples=["demo"],
                                  description="stored forecast (weather-windows)")
    stage: str | None = Field(default=None, max_length=200,
                              description="stage name (limiting-sea-states)")
    step: int = Field(default=0, ge=0, le=100_000,
                      description="forecast step (response-statistics)")
    heading_deg: float = Field(default=180.0, ge=0, lt=360, allow_inf_nan=False,
                               description="vessel heading, nautical (response-statistics)")
    spreading_s: float | None = Field(default=None, gt=0, le=1000, allow_inf_nan=False,
                                      description="cos-2s spreading; None: long-crested")


@router.post("/analyses", status_code=201)
def run_analysis(body: AnalysisRequest, session: SessionDep, who: Engineer) -> dict[str, Any]:
    """Run an analysis. Weather windows are persisted with a decision record holding the
    hashes of every input (operation, forecast, stage-model versions, α table, code)."""
    op = get_operation(session, body.operation)
    if body.kind == "weather-windows":
        if body.sea_state is None:
            raise InputError("sea_state", "required for weather-windows")
        row = get_sea_state_set(session, body.sea_state)
        result = svc.weather_windows(session, operation_row=op, series=load_series(session, row.id),
                                     sea_state_row=row, created_by=who.name)
        session.commit()
        return result
    if body.kind == "long-term":
        if body.sea_state is None:
            raise InputError("sea_state", "required for long-term (a stored hindcast)")
        row = get_sea_state_set(session, body.sea_state)
        result = svc.long_term(session, operation_row=op, series=load_series(session, row.id))
        session.commit()  # RAO cache
        return result
    if body.kind == "response-statistics":
        if body.sea_state is None:
            raise InputError("sea_state", "required for response-statistics")
        row = get_sea_state_set(session, body.sea_state)
        result = svc.response_statistics(session, operation_row=op,
                                         series=load_series(session, row.id), step=body.step,
                                         heading_deg=body.heading_deg)
        session.commit()  # RAO cache
        return result
    if body.stage is None:
        raise InputError("stage", "required for limiting-sea-states")
    result = svc.limiting_table(session, operation_row=op, stage_name=body.stage,
                                spreading_s=body.spreading_s or float("inf"))
    session.commit()  # RAO cache
    return result


@router.get("/analyses/{analysis_id}")
def read_analysis(analysis_id: Annotated[int, Path(ge=1, le=2**53)], session: SessionDep,
                  _: Viewer) -> dict[str, Any]:
    row = get_by_id(session, Analysis, analysis_id, "analysis")
    return {"id": row.id, "kind": row.kind, "parameters": row.parameters, "result": row.result,
            "created_at": row.created_at.isoformat(), "created_by": row.created_by}


@router.get("/decisions")
def list_decisions(session: SessionDep, _: Viewer) -> list[dict[str, Any]]:
    rows = session.scalars(select(Decision).order_by(Decision.id.desc()).limit(200))
    return [{"id": d.id, "analysis_id": d.analysis_id, "decision": d.decision,
             "input_hashes": d.input_hashes, "code_version": d.code_version,
             "created_at": d.created_at.isoformat(), "created_by": d.created_by} for d in rows]


@router.get("/operations/{key}/windows")
def preview_windows(
    key: str, session: SessionDep, _: Viewer,
    sea_state: str = Query(min_length=1, max_length=200),
    heading_deg: float | None = Query(default=None, ge=0, lt=360,
                                      description="fixed vessel heading, nautical "
                                      "(default: the best heading per start)"),
) -> dict[str, Any]:
    """Go/no-go timeline for viewers (computed, not persisted; POST /analyses records a
    decision)."""
    op = get_operation(session, key)
    row = get_sea_state_set(session, sea_state)
    result = svc.weather_windows(session, operation_row=op, series=load_series(session, row.id),
                                 sea_state_row=row, persist=False, heading_deg=heading_deg)
    session.commit()  # RAO cache only
    return result


@router.get("/operations/{key}/limits")
def preview_limits(key: str, session: SessionDep, _: Viewer,
                   stage: str = Query(min_length=1, max_length=200),
                   spreading_s: float | None = Query(default=None, gt=0, le=1000)
                   ) -> dict[str, Any]:
    """Limiting Hs per Tp × wave heading of one stage of an operation."""
    op = get_operation(session, key)
    result = svc.limiting_table(session, operation_row=op, stage_name=stage,
                                spreading_s=spreading_s or float("inf"))
    session.commit()
    return result


@router.get("/operations/{key}/response-statistics")
def preview_response_statistics(
    key: str, session: SessionDep, _: Viewer,
    sea_state: str = Query(min_length=1, max_length=200),
    step: int = Query(default=0, ge=0, le=100_000),
    heading_deg: float = Query(default=180.0, ge=0, lt=360),
) -> dict[str, Any]:
    """Response spectra and statistics of every stage at one forecast step and vessel
    heading, for viewers (not persisted)."""
    op = get_operation(session, key)
    row = get_sea_state_set(session, sea_state)
    result = svc.response_statistics(session, operation_row=op,
                                     series=load_series(session, row.id), step=step,
                                     heading_deg=heading_deg)
    session.commit()  # RAO cache only
    return result

"""Forecasts and buoy spectra: upload in any supported format, list, read back."""

from __future__ import annotations

from typing import Annotated, Any, Literal

import numpy as np
from fastapi import APIRouter, File, Form, Query, UploadFile
from sqlalchemy import select

from liftcast.api.deps import Admin, Engineer, SessionDep, SettingsDep, Viewer
from liftcast.api.schemas import SeaStatePublic
from liftcast.api.uploads import read_import_form
from liftcast.db.models import Analysis, SeaStateSet
from liftcast.errors import Conflict, InputError
from liftcast.services import sea_states as svc

router = APIRouter(prefix="/sea-states", tags=["sea states"])


def _public(row: SeaStateSet) -> SeaStatePublic:
    return SeaStatePublic.model_validate(row, from_attributes=True)


@router.get("", response_model=list[SeaStatePublic])
def list_sea_states(session: SessionDep, _: Viewer,
                    kind: Literal["forecast", "buoy"] | None = None) -> list[SeaStatePublic]:
    q = select(SeaStateSet).order_by(SeaStateSet.id)
    if kind:
        q = q.where(SeaStateSet.kind == kind)
    return [_public(r) for r in session.scalars(q)]


@router.post("", response_model=SeaStatePublic, status_code=201)
async def upload_sea_states(
    session: SessionDep,
    settings: SettingsDep,
    who: Engineer,
    name: Annotated[str, Form(min_length=1, max_length=200)],
    format: Annotated[str, Form(description=f"one of {', '.join(svc.SEA_STATE_FORMATS)}")],
    files: Annotated[list[UploadFile], File(description="file(s), or one .zip")],
    kind: Annotated[Literal["forecast", "buoy"], Form()] = "forecast",
    options: Annotated[str, Form(description="reader options as a JSON object")] = "{}",
) -> SeaStatePublic:
    """Upload a forecast (JSON, CSV, WAVEWATCH III NetCDF) or buoy spectra (NDBC, SPT)."""
    uploads, opts = await read_import_form(files, options, settings.max_upload_bytes)
    row = svc.import_sea_states(session, name=name, kind=kind, fmt=format, uploads=uploads,
                                options=opts, created_by=who.name)
    session.commit()
    return _public(row)


@router.get("/{key}", response_model=SeaStatePublic)
def read_sea_states(key: str, session: SessionDep, _: Viewer) -> SeaStatePublic:
    return _public(svc.get_sea_state_set(session, key))


@router.get("/{key}/series")
def sea_state_series(key: str, session: SessionDep, _: Viewer) -> dict[str, Any]:
    """Hs [m], Tp [s], mean coming-from direction [deg] per time step, and per partition
    for parametric steps."""
    series = svc.load_series(session, key)
    times = [t.isoformat().replace("+00:00", "Z") for t in series.times_utc()]
    parts: list[list[dict[str, float | str]]] = []
    for step in series.steps:
        if isinstance(step, tuple):
            parts.append([{"label": p.label, "hs_m": p.hs, "tp_s": p.tp,
                           "direction_from_deg": float(np.rad2deg(p.direction_from) % 360)}
                          for p in step])
        else:
            parts.append([])
    return {"name": key, "time_utc": times, "hs_m": series.hs().tolist(),
            "tp_s": series.tp().tolist(),
            "mean_direction_from_deg": np.rad2deg(series.mean_direction()).tolist(),
            "partitions": parts}


@router.get("/{key}/spectrum")
def sea_state_spectrum(
    key: str, session: SessionDep, _: Viewer,
    step: Annotated[int, Query(ge=0, description="time-step index")] = 0,
) -> dict[str, Any]:
    """The 2-D spectrum of one step, per Hz per degree, nautical coming-from."""
    series = svc.load_series(session, key)
    if step >= len(series):
        raise InputError("step", f"must be < {len(series)} (number of time steps)")
    omega = np.linspace(0.1, 2.5, 64)
    direction = np.deg2rad(np.arange(0.0, 360.0, 10.0))
    spec = series.subset([step]).to_spectra(omega, direction)
    f, d, dens = spec.per_hz_per_degree()
    return {"time_utc": series.times_utc()[step].isoformat().replace("+00:00", "Z"),
            "frequency_hz": f.tolist(), "direction_from_deg": d.tolist(),
            "density_m2_per_hz_per_deg": dens[0].tolist(), "hs_m": float(spec.hs()[0])}


@router.delete("/{key}", status_code=204)
def delete_sea_states(key: str, session: SessionDep, _: Admin) -> None:
    """Delete a stored forecast or buoy set (admin). Refused (409) while analyses or
    decision records refer to it: they must stay reproducible."""
    row = svc.get_sea_state_set(session, key)
    used = session.scalars(select(Analysis.id).where(Analysis.sea_state_id == row.id)).first()
    if used is not None:
        raise Conflict(f"sea-state set {row.name!r} is used by analysis {used}; "
                       "decision records must stay reproducible")
    session.delete(row)
    session.commit()

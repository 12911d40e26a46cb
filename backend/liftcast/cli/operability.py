"""``liftcast window`` and ``liftcast limits``: the operability analyses for scripts."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import typer

from liftcast.db.session import transaction
from liftcast.errors import LiftcastError
from liftcast.settings import get_settings


def _emit(result: dict[str, Any], as_json: bool, summary: str) -> None:
    if as_json:
        typer.echo(json.dumps({k: v for k, v in result.items() if k != "figure"}, indent=2))
    else:
        typer.echo(summary)


def _fail(exc: Exception) -> None:
    typer.echo(f"error: {exc}", err=True)
    raise typer.Exit(1)


#: SWAN spectral file suffixes (``.gz`` of them too).
_SWAN_SUFFIXES = (".spec", ".spc", ".sp1", ".sp2", ".swn")


def _is_octopus(path: Path) -> bool:
    """An Octopus file opens with "Forecast valid for …" (a forecast CSV with a header row)."""
    try:
        with path.open("rb") as fh:
            head = fh.read(256)
    except OSError:
        return False  # the reader names the file
    return head.decode("ascii", "replace").lstrip().lower().startswith("forecast valid for")


def _read_forecast_file(path: Path) -> Any:
    from liftcast.io.forecast_csv import read_forecast_csv
    from liftcast.io.forecast_json import read_forecast_json
    from liftcast.io.octopus import read_octopus
    from liftcast.io.swan_spec import read_swan_spec
    from liftcast.io.ww3 import read_ww3

    suffixes = [x.lower() for x in path.suffixes]
    suffix = suffixes[-2] if len(suffixes) > 1 and suffixes[-1] == ".gz" else path.suffix.lower()
    if suffix == ".json":
        return read_forecast_json(path)
    if suffix in (".nc", ".nc4"):
        return read_ww3(path)
    if suffix in _SWAN_SUFFIXES:
        return read_swan_spec(path)
    if suffix in (".oct", ".octopus") or (suffix == ".csv" and _is_octopus(path)):
        return read_octopus(path)
    if suffix == ".csv":
        return read_forecast_csv(path)
    raise LiftcastError(f"--forecast {path}: unknown file type (use .json, .csv, .nc, "
                        f"SWAN {', '.join(_SWAN_SUFFIXES)} or Octopus .oct)")


def window(
    operation: str = typer.Option(..., help="Stored operation name (e.g. demo)."),
    forecast: str = typer.Option(..., help="Stored forecast name, or a forecast file "
                                 "(.json, .csv, WAVEWATCH III .nc, SWAN .spec/.sp2, Octopus "
                                 ".oct or .csv)."),
    as_json: bool = typer.Option(False, "--json", help="Print the full result as JSON."),
) -> None:
    """Go/no-go per start time and the earliest weather window of an operation."""
    from liftcast.api.routes.operations import get_operation
    from liftcast.services import operability
    from liftcast.services.sea_states import get_sea_state_set, load_series

    try:
        with transaction(get_settings().database_url) as session:
            op = get_operation(session, operation)
            path = Path(forecast)
            if path.is_file():
                result = operability.weather_windows(session, operation_row=op,
                                                     series=_read_forecast_file(path),
                                                     persist=False)
            else:
                row = get_sea_state_set(session, forecast)
                result = operability.weather_windows(session, operation_row=op,
                                                     series=load_series(session, row.id),
                                                     sea_state_row=row, created_by="cli")
    except (LiftcastError, ValueError, LookupError) as exc:
        _fail(exc)
    n_go = sum(result["go"])
    _emit(result, as_json, f"{operation} on {forecast}: earliest start "
          f"{result['earliest_start_utc'] or 'none'}; {n_go}/{len(result['go'])} starts go")


def limits(
    stage: str = typer.Option(..., help="Stage name within the operation."),
    operation: str = typer.Option("demo", help="Stored operation holding the stage."),
    spreading_s: float = typer.Option(float("inf"), help="cos-2s spreading (inf: "
                                      "long-crested)."),
    as_json: bool = typer.Option(False, "--json", help="Print the table as JSON."),
) -> None:
    """Limiting Hs per Tp × wave heading for one stage, with the governing criterion."""
    from liftcast.api.routes.operations import get_operation
    from liftcast.services import operability

    try:
        with transaction(get_settings().database_url) as session:
            op = get_operation(session, operation)
            result = operability.limiting_table(session, operation_row=op, stage_name=stage,
                                                spreading_s=spreading_s)
    except (LiftcastError, ValueError, LookupError) as exc:
        _fail(exc)
    flat = [h for row in result["hs_limit_m"] for h in row if h is not None]
    _emit(result, as_json, f"{operation}/{stage}: limiting Hs from {min(flat):.2f} to "
          f"{max(flat):.2f} m over {len(result['tp_s'])} Tp x "
          f"{len(result['wave_heading_deg'])} headings")


def register(app: typer.Typer) -> None:
    app.command()(window)
    app.command()(limits)

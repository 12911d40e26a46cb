"""`liftcast window` and `liftcast limits` on a stored operation and forecast."""

from __future__ import annotations

import json

from typer.testing import CliRunner

from liftcast.cli import app
from liftcast.db.models import Operation
from liftcast.db.session import transaction
from liftcast.services.hashing import json_sha256
from liftcast.services.sea_states import import_sea_states
from liftcast.services.stage_models import store_stage_model
from tests.api.test_analyses import _forecast
from tests.services.stage_fixtures import hanging_load_model, hanging_operation

runner = CliRunner()


def _seed(url: str) -> None:
    with transaction(url) as s:
        store_stage_model(s, name="test-hanging", model=hanging_load_model())
        op = hanging_operation()
        definition = {k: v for k, v in op.items() if k != "name"}
        s.add(Operation(name="test-op", definition=definition, sha256=json_sha256(definition)))
        hs = [3.0] * 4 + [0.5] * 12 + [3.0] * 4
        import_sea_states(s, name="gap", kind="forecast", fmt="forecast-json",
                          uploads=[("gap.json", json.dumps(_forecast(hs)).encode())])


def test_window_json_from_stored_and_from_file(database_url, tmp_path) -> None:
    _seed(database_url)
    r = runner.invoke(app, ["window", "--operation", "test-op", "--forecast", "gap", "--json"])
    assert r.exit_code == 0, r.output
    out = json.loads(r.stdout)
    assert out["earliest_start_utc"] is not None and "decision_id" in out
    f = tmp_path / "gap.json"
    f.write_text(json.dumps(_forecast([3.0] * 4 + [0.5] * 12 + [3.0] * 4)))
    r2 = runner.invoke(app, ["window", "--operation", "test-op", "--forecast", str(f), "--json"])
    assert r2.exit_code == 0, r2.output
    assert json.loads(r2.stdout)["go"] == out["go"]


def test_limits_json(database_url) -> None:
    _seed(database_url)
    r = runner.invoke(app, ["limits", "--operation", "test-op", "--stage", "free-hanging",
                            "--json"])
    assert r.exit_code == 0, r.output
    assert len(json.loads(r.stdout)["hs_limit_m"]) == 17


def test_bad_names_exit_non_zero(database_url) -> None:
    r = runner.invoke(app, ["window", "--operation", "nope", "--forecast", "gap"])
    assert r.exit_code == 1 and "operation 'nope' not found" in r.stderr
    _seed(database_url)
    r = runner.invoke(app, ["limits", "--operation", "test-op", "--stage", "nope"])
    assert r.exit_code == 1 and "no stage 'nope'" in r.stderr


def test_window_from_a_swan_file_agrees_with_the_same_forecast_as_json(database_url,
                                                                      tmp_path) -> None:
    """A forecast tool's SWAN spectral file (here the test forecast written as one, 2-D
    spectra on a 36 × 80 grid) gives the same go/no-go as the parametric forecast; a file
    of unknown type is a one-line error."""
    import numpy as np

    from liftcast.io.forecast_json import read_forecast_json
    from liftcast.io.swan_spec import write_swan_spec

    _seed(database_url)
    doc = _forecast([3.0] * 4 + [0.5] * 12 + [3.0] * 4)
    (tmp_path / "gap.json").write_text(json.dumps(doc))
    write_swan_spec(read_forecast_json(doc), tmp_path / "gap.spec",
                    omega=np.linspace(0.1, 3.0, 80),
                    direction=np.deg2rad(np.arange(0.0, 360.0, 10.0)))
    go = {}
    for name in ("gap.json", "gap.spec"):
        r = runner.invoke(app, ["window", "--operation", "test-op", "--forecast",
                                str(tmp_path / name), "--json"])
        assert r.exit_code == 0, r.output
        go[name] = json.loads(r.stdout)["go"]
    assert go["gap.spec"] == go["gap.json"] and any(go["gap.json"])
    (tmp_path / "gap.grib").write_bytes(b"GRIB")
    r = runner.invoke(app, ["window", "--operation", "test-op", "--forecast",
                            str(tmp_path / "gap.grib")])
    assert r.exit_code == 1 and "unknown file type" in r.stderr

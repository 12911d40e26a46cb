"""Forecast and buoy uploads: stored losslessly, read back, bad input named."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from tests.api.conftest import auth

ROOT = Path(__file__).resolve().parents[2]
DEMO = ROOT / "backend" / "liftcast" / "data" / "forecasts" / "demo.json"


def _forecast(n: int = 4) -> dict:
    return {
        "format": "liftcast-forecast", "version": 1, "name": "t",
        "issued_utc": "2016-01-19T00:00:00Z",
        "units": {"hs": "m", "tp": "s", "direction": "deg, nautical, coming-from"},
        "steps": [{"time_utc": f"2016-01-20T{3 * i:02d}:00:00Z",
                   "partitions": [{"hs_m": 1.0 + 0.1 * i, "tp_s": 12.0,
                                   "direction_from_deg": 200.0,
                                   "spreading": {"kind": "cos2s", "s": 8},
                                   "spectrum": "jonswap", "gamma": 3.3}]}
                  for i in range(n)],
    }


def _upload(client, key, name, payload: bytes, fmt="forecast-json", filename="f.json"):
    return client.post("/api/v1/sea-states", headers=auth(key),
                       data={"name": name, "format": fmt, "kind": "forecast"},
                       files={"files": (filename, payload, "application/json")})


def test_upload_and_read_back_forecast(client, keys) -> None:
    r = _upload(client, keys["engineer"], "f1", json.dumps(_forecast()).encode())
    assert r.status_code == 201, r.text
    assert r.json()["summary"]["n_steps"] == 4
    s = client.get("/api/v1/sea-states/f1/series").json()
    np.testing.assert_allclose(s["hs_m"], [1.0, 1.1, 1.2, 1.3], rtol=2e-3)
    assert s["time_utc"][1] == "2016-01-20T03:00:00Z"
    sp = client.get("/api/v1/sea-states/f1/spectrum", params={"step": 2}).json()
    assert sp["hs_m"] == pytest.approx(1.2, rel=0.02)


def test_bad_forecast_names_the_field_and_stores_nothing(client, keys) -> None:
    bad = _forecast()
    bad["steps"][1]["partitions"][0]["tp_s"] = -3
    r = _upload(client, keys["engineer"], "bad", json.dumps(bad).encode())
    assert r.status_code == 422
    assert "steps[1].partitions[0].tp_s" in r.json()["detail"]
    assert client.get("/api/v1/sea-states/bad").status_code == 404
    naive = _forecast()
    naive["steps"][0]["time_utc"] = "2016-01-20T00:00:00"
    r = _upload(client, keys["engineer"], "naive", json.dumps(naive).encode())
    assert r.status_code == 422 and "time_utc" in r.json()["detail"]


def test_step_out_of_range_is_422(client, keys) -> None:
    _upload(client, keys["engineer"], "f2", json.dumps(_forecast(2)).encode())
    r = client.get("/api/v1/sea-states/f2/spectrum", params={"step": 5})
    assert r.status_code == 422 and r.json()["errors"][0]["field"] == "step"


def test_shipped_demo_forecast_uploads(client, keys) -> None:
    r = _upload(client, keys["engineer"], "demo", DEMO.read_bytes())
    assert r.status_code == 201, r.text
    assert r.json()["summary"]["n_steps"] == 81


def test_swan_spectral_file_uploads_and_bad_options_are_named(client, keys, tmp_path) -> None:
    """A SWAN ASCII file (here written by Liftcast's writer from the demo forecast's first
    steps) uploads as 2-D spectra with the forecast's Hs; an option of the wrong type is a
    422 naming it, and nothing is stored."""
    from liftcast.io.forecast_json import read_forecast_json
    from liftcast.io.swan_spec import write_swan_spec

    series = read_forecast_json(DEMO)
    path = tmp_path / "demo.spec"
    write_swan_spec(series, path, omega=np.linspace(0.2, 2.5, 60),
                    direction=np.deg2rad(np.arange(0.0, 360.0, 10.0)))
    r = _upload(client, keys["engineer"], "swan", path.read_bytes(), fmt="swan-spec",
                filename="demo.spec")
    assert r.status_code == 201, r.text
    hs = np.array(client.get("/api/v1/sea-states/swan/series").json()["hs_m"])
    np.testing.assert_allclose(hs, series.hs(), rtol=0.03)
    r = client.post("/api/v1/sea-states", headers=auth(keys["engineer"]),
                    data={"name": "swan2", "format": "swan-spec", "kind": "forecast",
                          "options": json.dumps({"rho": "heavy"})},
                    files={"files": ("demo.spec", path.read_bytes(), "text/plain")})
    assert r.status_code == 422 and r.json()["errors"][0]["field"] == "options.rho"
    assert client.get("/api/v1/sea-states/swan2").status_code == 404

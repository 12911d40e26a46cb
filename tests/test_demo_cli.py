"""On a freshly seeded database the demo operation has a workable window in the demo
forecast, and every demo stage has a limiting sea-state table (issue: operability)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from liftcast.cli import app
from liftcast.services.seed import seed_demo

runner = CliRunner()


@pytest.fixture
def seeded(database_url: str) -> str:
    seed_demo(database_url)
    return database_url


def test_demo_window_answers_on_a_fresh_database(seeded: str) -> None:
    r = runner.invoke(app, ["window", "--operation", "demo", "--forecast", "demo", "--json"])
    assert r.exit_code == 0, r.output
    out = json.loads(r.stdout)
    assert len(out["go"]) == 81
    assert out["earliest_start_utc"] is not None, "the demo forecast has a calm window"
    go = np.array(out["go"])
    assert 0 < go.sum() < go.size
    assert [s["stage"] for s in out["stages"]] == ["free-floating", "lift-off",
                                                   "free-hanging", "set-down"]
    assert out["input_hashes"]["stage_models"]["demo-lift-off"]["version"] == 1


@pytest.mark.parametrize("stage", ["free-hanging", "set-down"])
def test_demo_limits(seeded: str, stage: str) -> None:
    r = runner.invoke(app, ["limits", "--stage", stage, "--json"])
    assert r.exit_code == 0, r.output
    hs = np.array(json.loads(r.stdout)["hs_limit_m"], dtype=float)
    assert np.nanmin(hs) > 0


def test_demo_compare_answers_and_locates_the_hidden_effect(seeded: str) -> None:
    r = runner.invoke(app, ["compare", "demo", "--json"])
    assert r.exit_code == 0, r.output
    out = json.loads(r.stdout)
    assert out["significant"] is True, "the demo record hides an effect"
    assert out["channels"], "per-channel comparison"
    # The hidden effect is a clock offset of the topsides sensor (s1): every significant gap
    # involves it, and in the wave band they are phase errors only. Above the simulated sea
    # (components up to 1.4 rad/s) the simulator's geometric nonlinearity drives the block's
    # fore-aft swing (1.49 rad/s, 0.04 % damping) at twice the wave frequencies; it shows
    # in the topsides' angles, and a linear model cannot have it (docs/formats.md).
    gaps = out["significant_gaps"]
    assert gaps and all("s1_" in g["what"] for g in gaps)
    in_waves = [g for g in gaps if g["band"].startswith("wave")]
    assert in_waves and {g["metric"] for g in in_waves} == {"phase_error_rad"}
    assert all(g["band"] == "high" and g["what"].startswith("s1_rot")
               for g in gaps if g["metric"] != "phase_error_rad")


def test_demo_calibrate_names_the_hidden_effect_and_stores_a_version(seeded: str) -> None:
    r = runner.invoke(app, ["calibrate", "demo", "--json"])
    assert r.exit_code == 0, r.output
    out = json.loads(r.stdout)
    assert out["decision"] == "named"
    assert out["named_effect"] == "sensor_time_offset"
    assert out["fitted_parameters"]["time_offset_s"] == pytest.approx(1.0, abs=0.05)
    mv = out["model_version"]
    assert mv["version"] == mv["parent"]["version"] + 1
    damping = next(c for c in out["candidates"] if c["effect"] == "connector_damping")
    assert "cannot come from connector damping" in damping["rejected_because"]

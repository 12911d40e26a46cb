"""The shipped demo operation: schema, consistency with the stage models, and a weather-
window search on the shipped demo forecast with the shipped hydrodynamic data."""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import pytest
from scripts.make_demo_models import documents_close

from liftcast.api.schemas import OperationCreate
from liftcast.core.assembly import StaticSolution
from liftcast.core.constants import TONNE, G
from liftcast.core.hydro import HydroDatabase
from liftcast.core.model import StageModel
from liftcast.core.operability.alpha import AlphaSpec, default_alpha_table
from liftcast.core.operability.criteria import Criterion
from liftcast.core.operability.response import response_statistics
from liftcast.core.operability.windows import Operation, Stage, assess_windows
from liftcast.core.solver import solve_rao
from liftcast.demo import thesis_lift as tl
from liftcast.io.forecast_json import read_forecast_json
from tests.demo.conftest import DATA


@pytest.fixture(scope="module")
def shipped() -> dict[str, Any]:
    return json.loads((DATA / "operations" / "demo.json").read_text(encoding="utf-8"))


def test_file_is_the_build_and_an_operation_create_document(
        shipped: dict[str, Any], models: dict[str, StageModel]) -> None:
    assert documents_close(shipped, tl.demo_operation(models)) is None
    doc = dict(shipped)
    rationale = doc.pop("rationale")
    op = OperationCreate.model_validate(doc)
    assert [s.name for s in op.stages] == list(tl.STAGES)
    assert [s.stage_model for s in op.stages] == [tl.model_name(s) for s in tl.STAGES]
    assert [(s.duration_h, s.contingency_h) for s in op.stages] == [
        tl.STAGE_DURATIONS_H[s] for s in tl.STAGES]
    # re-heading is allowed once: after lift-off, for the transit and the set-down
    assert [s.heading_per_stage for s in op.stages] == [False, False, True, False]
    for s in op.stages:
        for c in s.criteria:
            assert f"{s.name}: {c.response} {c.kind}" in rationale


def test_criteria_refer_to_model_responses_and_carry_the_statics(
        shipped: dict[str, Any], models: dict[str, StageModel],
        statics: dict[str, StaticSolution]) -> None:
    fh = statics["free-hanging"].tensions
    for spec in shipped["stages"]:
        model = models[spec["name"]]
        responses = {r.name: r for r in model.responses}
        st = statics[spec["name"]].tensions
        for c in spec["criteria"]:
            r = responses[c["response"]]
            if r.kind in ("hook_load", "connector_tension"):
                assert r.include_static
                assert c["static"] == pytest.approx(sum(st[n] for n in r.connectors),
                                                    rel=1e-12)
            else:
                assert c["static"] == 0.0
            if c["kind"] == "min":  # slack-sling margin: 10 % of the static tension
                assert c["limit"] == pytest.approx(0.1 * c["static"], rel=1e-12)
            if c["response"].startswith("hook_load") and spec["name"] != "lift-off":
                hoist = r.connectors[0]
                assert c["limit"] == pytest.approx(1.10 * fh[hoist], rel=1e-12)
                assert c["limit"] < tl.CRANE_CAPACITY_T * TONNE * G
            if c["response"].endswith("bearing_total"):
                assert c["kind"] == "max" and c["limit"] == 0.0 and c["static"] < 0.0


def _core_operation(doc: dict[str, Any]) -> Operation:
    stages = []
    for s in doc["stages"]:
        crit = tuple(Criterion(c["response"], c["kind"], c["limit"], static=c["static"],
                               exceedance=c["exceedance_probability"]) for c in s["criteria"])
        stages.append(Stage(s["name"], s["duration_h"], crit, s["contingency_h"],
                            heading_deg=s["heading_deg"],
                            heading_range_deg=tuple(s["heading_range_deg"]),
                            new_heading=s["heading_per_stage"]))
    # The schema's "dnv-os-h101-2011" names the shipped DNV-OS-H101 file; a single
    # forecast source, as the demo's, is its base case, Table 4-1.
    assert doc["alpha_table"] == "dnv-os-h101-2011"
    return Operation(tuple(stages), alpha=AlphaSpec(table=default_alpha_table("4-1")),
                     name=doc["name"])


def test_weather_windows_of_the_demo_forecast(
        shipped: dict[str, Any], models: dict[str, StageModel],
        hydro: dict[str, HydroDatabase]) -> None:
    """End to end: RAOs of the four stages, the demo forecast's directional spectra, the
    DNV α, go/no-go per start. The stages with the barge alongside govern: a start is go
    only if they fall in the forecast's calm spell (Hs below 0.85 m from day 3.6), while
    free-hanging and set-down use under 70 % of their limits."""
    op = _core_operation(shipped)
    assert op.t_pop_h == 8.0 and op.t_r_h == 12.0
    forecast = read_forecast_json(DATA / "forecasts" / "demo.json")
    spectra = forecast.to_spectra(np.linspace(0.1, 2.0, 96),
                                  np.deg2rad(np.arange(0.0, 360.0, 7.5)))
    headings = np.arange(0.0, 360.0, 15.0)
    stats = {s: response_statistics(solve_rao(models[s], hydro), spectra, headings,
                                    outside="zero") for s in tl.STAGES}
    result = assess_windows(op, stats, forecast.times, hs_m=forecast.hs())
    hs = forecast.hs()
    go = np.flatnonzero(result.go)
    assert go.size >= 3
    hours = result.start_h
    barge_alongside = sum(st.duration_h + st.contingency_h for st in op.stages[:2])
    for k in go:  # the stages with the barge alongside see only the calm spell
        exposed = (hours >= hours[k] - 1e-9) & (hours <= hours[k] + barge_alongside + 1e-9)
        assert hs[exposed].max() <= 0.85
    assert not np.any(result.go & (hs > 1.0))
    for k in go:
        use = {s["stage"]: s["max_utilisation"] for s in result.report(int(k))["stages"]}
        assert max(use, key=use.__getitem__) in ("free-floating", "lift-off")
        assert use["free-hanging"] < 0.7 and use["set-down"] < 0.7
    report = result.report(int(go[0]))
    # the set-down heading honours the jacket's heading range
    fh = report["stages"][2]
    assert 165.0 <= fh["heading_deg"] <= 255.0

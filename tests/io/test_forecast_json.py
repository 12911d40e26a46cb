"""Liftcast forecast JSON: round trips, validation messages, the shipped demo forecast."""

from __future__ import annotations

import copy
import importlib.util
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import liftcast
from liftcast.core.seastate import SeaStateSeries
from liftcast.core.spectra import Partition
from liftcast.core.spectrum2d import DirectionalSpectrum
from liftcast.errors import InputError
from liftcast.io import forecast_json as fj

PACKAGE = Path(liftcast.__file__).resolve().parent
DEMO = PACKAGE / "data" / "forecasts" / "demo.json"
SCHEMA = PACKAGE / "data" / "schemas" / "forecast.schema.json"
SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "make_demo_forecast.py"


def minimal_doc() -> dict[str, Any]:
    return {
        "format": "liftcast-forecast",
        "version": 1,
        "name": "test",
        "issued_utc": "2024-03-01T00:00:00Z",
        "location": {"name": "site", "latitude_deg": -6.0, "longitude_deg": 11.5},
        "units": {"hs": "m", "tp": "s", "direction": "deg, nautical, coming-from"},
        "steps": [
            {
                "time_utc": f"2024-03-01T{3 * k:02d}:00:00Z",
                "partitions": [
                    {
                        "label": "swell",
                        "hs_m": 1.0 + 0.1 * k,
                        "tp_s": 13.0,
                        "direction_from_deg": 200.0,
                        "spreading": {"kind": "cos2s", "s": 12},
                        "spectrum": "jonswap",
                        "gamma": 3.0,
                    },
                    {
                        "hs_m": 0.5,
                        "tp_s": 6.0,
                        "direction_from_deg": 250.0,
                        "spreading": {"kind": "spread_deg", "value": 30},
                    },
                ],
            }
            for k in range(5)
        ],
    }


def read_error(doc: dict[str, Any]) -> InputError:
    with pytest.raises(InputError) as info:
        fj.read_forecast_json(doc)
    return info.value


# -- reading ----------------------------------------------------------------------------
def test_minimal_document_converts_to_si() -> None:
    s = fj.read_forecast_json(minimal_doc())
    assert len(s) == 5
    p = s.steps[0][0]
    assert (p.hs, p.tp, p.label, p.gamma) == (1.0, 13.0, "swell", 3.0)
    assert p.direction_from == pytest.approx(np.deg2rad(200.0))
    w = s.steps[0][1]
    assert w.spreading_kind == "spread" and w.spreading == pytest.approx(np.deg2rad(30.0))
    assert w.spectrum == "jonswap" and w.gamma is None
    assert s.times[1] - s.times[0] == np.timedelta64(3, "h")
    assert s.issued == np.datetime64("2024-03-01T00:00", "ns")
    assert s.location.latitude_deg == -6.0


def test_spectrum_2d_step_in_hz_and_degrees() -> None:
    """A per-Hz-per-degree table: energy and coming-from direction survive conversion."""
    f = np.linspace(0.04, 0.5, 47)
    d = np.arange(0.0, 360.0, 10.0)
    sf = np.exp(-0.5 * ((f - 0.08) / 0.01) ** 2)  # m²/Hz, narrow swell at 12.5 s
    dd = np.cos(np.deg2rad(d - 200.0) / 2) ** 20
    dd /= dd.sum() * 10.0  # per degree
    doc = minimal_doc()
    doc["units"].update(frequency="Hz", density="m2/(Hz deg)")
    doc["steps"][2] = {
        "time_utc": "2024-03-01T06:00:00Z",
        "spectrum_2d": {
            "frequency_hz": f.tolist(),
            "direction_deg": d.tolist(),
            "density_m2_per_hz_per_deg": (sf[:, None] * dd).tolist(),
        },
    }
    s = fj.read_forecast_json(doc)
    spec = s.steps[2]
    assert isinstance(spec, DirectionalSpectrum)
    m0_file = np.trapezoid(sf, f)
    assert float(spec.moment(0)) == pytest.approx(m0_file, rel=1e-12)
    assert np.rad2deg(float(spec.mean_direction())) == pytest.approx(200.0, abs=1e-6)
    assert s.tp()[2] == pytest.approx(12.5, rel=0.01)


def test_offsets_equal_to_utc_are_accepted() -> None:
    doc = minimal_doc()
    doc["steps"][0]["time_utc"] = "2024-03-01T00:00:00+00:00"
    doc["steps"][1]["time_utc"] = "2024-03-01T03:00:00.250-0000"
    s = fj.read_forecast_json(doc)
    assert s.times[1] == np.datetime64("2024-03-01T03:00:00.250", "ns")


# -- validation -------------------------------------------------------------------------
def _set(doc: dict[str, Any], path: str, value: Any) -> dict[str, Any]:
    target: Any = doc
    keys = path.replace("[", ".").replace("]", "").split(".")
    for k in keys[:-1]:
        target = target[int(k)] if k.isdigit() else target[k]
    last = keys[-1]
    if value is DELETE:
        del target[int(last) if last.isdigit() else last]
    elif last.isdigit():
        target[int(last)] = value
    else:
        target[last] = value
    return doc


DELETE = object()


@pytest.mark.parametrize(
    ("path", "value", "field", "message"),
    [
        ("steps[3].partitions[0].tp_s", 0.0, "steps[3].partitions[0].tp_s", "must be > 0"),
        ("steps[3].partitions[0].tp_s", -4, "steps[3].partitions[0].tp_s", "must be > 0"),
        ("steps[1].partitions[1].tp_s", 0.12, "steps[1].partitions[1].tp_s", "frequency"),
        ("steps[0].partitions[0].hs_m", -1.0, "steps[0].partitions[0].hs_m", ">= 0"),
        ("steps[0].partitions[0].hs_m", "1.2", "steps[0].partitions[0].hs_m", "number"),
        ("steps[0].partitions[0].hs_m", True, "steps[0].partitions[0].hs_m", "number"),
        (
            "steps[2].partitions[0].direction_from_deg",
            360.0,
            "steps[2].partitions[0].direction_from_deg",
            "< 360",
        ),
        (
            "steps[2].partitions[0].direction_from_deg",
            -5,
            "steps[2].partitions[0].direction_from_deg",
            ">= 0",
        ),
        ("steps[1].time_utc", "2024-03-01T03:00:00", "steps[1].time_utc", "time zone"),
        ("steps[1].time_utc", "2024-03-01T05:00:00+02:00", "steps[1].time_utc", "not UTC"),
        ("steps[1].time_utc", "2024-03-01T00:00:00Z", "steps[1].time_utc", "increase"),
        ("steps[1].time_utc", "2024-02-30T00:00:00Z", "steps[1].time_utc", "invalid"),
        ("steps[1].time_utc", 1709251200, "steps[1].time_utc", "string"),
        ("issued_utc", "yesterday", "issued_utc", "ISO 8601"),
        (
            "steps[0].partitions[0].spreading",
            {"kind": "cos2s"},
            "steps[0].partitions[0].spreading.s",
            "required",
        ),
        (
            "steps[0].partitions[0].spreading",
            {"kind": "cosn", "n": 2},
            "steps[0].partitions[0].spreading.kind",
            "cos2s",
        ),
        (
            "steps[0].partitions[1].spreading",
            {"kind": "spread_deg", "value": 120},
            "steps[0].partitions[1].spreading.value",
            "90",
        ),
        (
            "steps[0].partitions[0].spectrum",
            "bretschneider",
            "steps[0].partitions[0].spectrum",
            "one of",
        ),
        ("steps[0].partitions[0].gamma", 0.5, "steps[0].partitions[0].gamma", ">= 1"),
        (
            "steps[0].partitions[0].spectrum",
            "torsethaugen",
            "steps[0].partitions[0].gamma",
            "JONSWAP",
        ),
        ("steps[0].partitions[0].hs", 1.0, "steps[0].partitions[0].hs", "unknown key"),
        ("steps[4].partitions[0].tp_s", DELETE, "steps[4].partitions[0].tp_s", "required"),
        ("units.direction", "deg, nautical, going-to", "units.direction", "180"),
        ("units.frequency", "rad/s", "units.frequency", "2π"),
        ("units", DELETE, "units", "required"),
        ("units.tp", DELETE, "units.tp", "required"),
        ("format", "orcaflex", "format", "liftcast-forecast"),
        ("version", 2, "version", "unsupported"),
        ("steps", [], "steps", "at least one"),
        ("location.latitude_deg", 123.0, "location.latitude_deg", "90"),
    ],
)
def test_errors_name_the_field(path: str, value: Any, field: str, message: str) -> None:
    err = read_error(_set(minimal_doc(), path, value))
    assert err.field == field
    assert message in err.message
    assert str(err).startswith(field)


def test_step_needs_exactly_one_kind() -> None:
    doc = minimal_doc()
    doc["steps"][1]["spectrum_2d"] = {}
    assert read_error(doc).field == "steps[1]"
    del doc["steps"][1]["spectrum_2d"], doc["steps"][1]["partitions"]
    assert read_error(doc).field == "steps[1]"


def spectrum_doc(freq: list[float], density: list[list[float]]) -> dict[str, Any]:
    doc = minimal_doc()
    doc["steps"] = [
        {
            "time_utc": "2024-03-01T00:00:00Z",
            "spectrum_2d": {
                "frequency_hz": freq,
                "direction_deg": [0.0, 90.0, 180.0, 270.0],
                "density_m2_per_hz_per_deg": density,
            },
        }
    ]
    return doc


def test_spectrum_validation() -> None:
    good = [[0.0, 0.1, 0.0, 0.0], [0.0, 0.3, 0.0, 0.0], [0.0, 0.1, 0.0, 0.0]]
    assert len(fj.read_forecast_json(spectrum_doc([0.05, 0.1, 0.2], good))) == 1
    err = read_error(spectrum_doc([0.05, 0.2, 0.1], good))
    assert err.field == "steps[0].spectrum_2d.frequency_hz[2]"
    # rad/s mislabelled as Hz, peak at 2.5 "Hz": implausible
    err = read_error(spectrum_doc([1.5, 2.5, 3.5], good))
    assert err.field == "steps[0].spectrum_2d.frequency_hz" and "implausible" in err.message
    bad = copy.deepcopy(good)
    bad[1][2] = -0.01
    assert read_error(spectrum_doc([0.05, 0.1, 0.2], bad)).field == (
        "steps[0].spectrum_2d.density_m2_per_hz_per_deg[1][2]"
    )
    assert read_error(spectrum_doc([0.05, 0.1, 0.2], good[:2])).field == (
        "steps[0].spectrum_2d.density_m2_per_hz_per_deg"
    )
    short = [row[:3] for row in good]
    assert read_error(spectrum_doc([0.05, 0.1, 0.2], short)).field == (
        "steps[0].spectrum_2d.density_m2_per_hz_per_deg[0]"
    )


def test_file_level_errors(tmp_path: Path) -> None:
    p = tmp_path / "f.json"
    p.write_text('{"format": "liftcast-forecast", "version": 1, "version": 1}')
    with pytest.raises(InputError, match="duplicate key") as info:
        fj.read_forecast_json(p)
    assert info.value.source == str(p)
    p.write_text('{"a": NaN}')
    with pytest.raises(InputError, match="not valid JSON"):
        fj.read_forecast_json(p)
    p.write_text("{")
    with pytest.raises(InputError, match="line 1"):
        fj.read_forecast_json(p)
    with pytest.raises(InputError, match="cannot read"):
        fj.read_forecast_json(tmp_path / "missing.json")


def test_extension_keys_are_allowed() -> None:
    doc = minimal_doc()
    doc["x_provider_run"] = "00z"
    doc["steps"][0]["partitions"][0]["x_note"] = "from hindcast"
    assert len(fj.read_forecast_json(doc)) == 5


# -- round trips ------------------------------------------------------------------------
finite = {"allow_nan": False, "allow_infinity": False}
partitions = st.builds(
    Partition,
    hs=st.floats(0.0, 15.0, **finite),
    tp=st.floats(1.0, 25.0, **finite),
    direction_from=st.floats(0.0, 2 * math.pi, exclude_max=True, **finite),
    spreading_kind=st.sampled_from(["cos2s", "spread"]),
    spreading=st.floats(0.0, 1.4, **finite),
    spectrum=st.just("jonswap"),
    gamma=st.one_of(st.none(), st.floats(1.0, 7.0, **finite)),
    label=st.text(st.characters(codec="utf-8"), max_size=12),
)


@st.composite
def series(draw: st.DrawFn) -> SeaStateSeries:
    n = draw(st.integers(1, 6))
    gaps = draw(st.lists(st.integers(1, 10**6), min_size=n, max_size=n))
    times = np.datetime64("2023-12-31T21:00", "s") + np.cumsum(gaps).astype("timedelta64[s]")
    steps = [tuple(draw(st.lists(partitions, max_size=3))) for _ in range(n)]
    if draw(st.booleans()):
        omega = np.array([0.3, 0.6, 0.9, 1.5])
        theta = np.deg2rad([10.0, 100.0, 190.0, 280.0])
        values = draw(st.lists(st.floats(0.0, 5.0, **finite), min_size=16, max_size=16))
        steps[0] = DirectionalSpectrum(omega, theta, np.reshape(values, (4, 4)))
    return SeaStateSeries(times=times, steps=tuple(steps), name=draw(st.text(max_size=20)))


def assert_same_series(a: SeaStateSeries, b: SeaStateSeries) -> None:
    np.testing.assert_array_equal(a.times, b.times)
    assert a.name == b.name
    for sa, sb in zip(a.steps, b.steps, strict=True):
        if isinstance(sa, DirectionalSpectrum):
            assert isinstance(sb, DirectionalSpectrum)
            np.testing.assert_allclose(sb.omega, sa.omega, rtol=1e-12)
            np.testing.assert_allclose(sb.direction, sa.direction, rtol=1e-12, atol=1e-12)
            np.testing.assert_allclose(sb.density, sa.density, rtol=1e-12, atol=1e-300)
            continue
        assert len(sa) == len(sb)
        for pa, pb in zip(sa, sb, strict=True):
            assert (pa.hs, pa.tp, pa.spectrum, pa.gamma) == (pb.hs, pb.tp, pb.spectrum, pb.gamma)
            assert (pa.label, pa.spreading_kind) == (pb.label, pb.spreading_kind)
            assert math.isclose(pa.spreading, pb.spreading, rel_tol=1e-9, abs_tol=1e-12)
            d = abs(pa.direction_from - pb.direction_from)
            assert min(d, 2 * math.pi - d) < 1e-9


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(series())
def test_write_read_round_trip(tmp_path_factory: pytest.TempPathFactory, s: SeaStateSeries) -> None:
    path = tmp_path_factory.mktemp("rt") / "f.json"
    fj.write_forecast_json(s, path)
    assert_same_series(s, fj.read_forecast_json(path))


def test_writer_spells_spectra_as_the_files_do_and_refuses_cosn() -> None:
    """Partition accepts spectrum aliases ("PM") and cos-n spreading; the file takes neither."""
    t0 = [np.datetime64("2024-01-01T00:00")]
    pm = Partition(1.0, 9.0, math.radians(200.0), "cos2s", 10.0, spectrum="PM", label="swell")
    doc = fj.forecast_to_dict(SeaStateSeries(t0, [(pm,)]))
    assert doc["steps"][0]["partitions"][0]["spectrum"] == "pierson_moskowitz"
    back = fj.read_forecast_json(doc).steps[0][0]
    assert (back.spectrum, back.label, back.spreading_kind, back.spreading) == (
        "pierson_moskowitz", "swell", "cos2s", 10.0)
    cosn = Partition(1.0, 7.0, 0.5, spreading_kind="cosn", spreading=4.0)
    with pytest.raises(ValueError, match="'cosn' partition cannot be written"):
        fj.forecast_to_dict(SeaStateSeries(t0, [(cosn,)]))


def test_written_file_is_deterministic(tmp_path: Path) -> None:
    s = fj.read_forecast_json(minimal_doc())
    fj.write_forecast_json(s, tmp_path / "a.json")
    fj.write_forecast_json(fj.read_forecast_json(tmp_path / "a.json"), tmp_path / "b.json")
    assert (tmp_path / "a.json").read_bytes() == (tmp_path / "b.json").read_bytes()


json_values = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=8),
    lambda inner: (
        st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner, max_size=4)
    ),
    max_leaves=12,
)


@st.composite
def mutated_docs(draw: st.DrawFn) -> dict[str, Any]:
    """A valid document with one value somewhere replaced, deleted or added."""
    doc = minimal_doc()
    paths: list[list[Any]] = []

    def walk(node: Any, path: list[Any]) -> None:
        paths.append(path)
        if isinstance(node, dict):
            for k, v in node.items():
                walk(v, [*path, k])
        elif isinstance(node, list):
            for i, v in enumerate(node):
                walk(v, [*path, i])

    walk(doc, [])
    path = draw(st.sampled_from(paths[1:]))
    parent: Any = doc
    for k in path[:-1]:
        parent = parent[k]
    action = draw(st.sampled_from(["replace", "delete", "add"]))
    if action == "replace":
        parent[path[-1]] = draw(json_values)
    elif action == "delete":
        del parent[path[-1]]
    elif isinstance(parent, dict):
        parent[draw(st.text(max_size=6))] = draw(json_values)
    else:
        parent.append(draw(json_values))
    return doc


@settings(max_examples=300, deadline=None)
@given(mutated_docs())
def test_malformed_documents_raise_input_error_only(doc: dict[str, Any]) -> None:
    try:
        fj.read_forecast_json(doc)
    except InputError as err:
        assert err.field and err.message
    # any other exception type fails the test


@settings(max_examples=200, deadline=None)
@given(json_values)
def test_arbitrary_json_raises_input_error_only(value: Any) -> None:
    try:
        fj.read_forecast_json(
            {
                "format": "liftcast-forecast",
                "version": 1,
                "steps": value,
                "name": "x",
                "units": fj.UNITS,
            }
        )
    except InputError:
        pass


@settings(max_examples=100, deadline=None)
@given(st.text(max_size=60))
def test_arbitrary_time_strings(text: str) -> None:
    try:
        t = fj.parse_utc_time(text, "t")
    except InputError as err:
        assert err.field == "t"
    else:
        assert fj.parse_utc_time(fj.format_utc_time(t), "t") == t


# -- schema -----------------------------------------------------------------------------
def test_schema_matches_the_reader() -> None:
    schema = json.loads(SCHEMA.read_text())
    assert set(schema["properties"]) == fj._TOP_KEYS
    assert set(schema["required"]) == {"format", "version", "name", "units", "steps"}
    part = schema["$defs"]["partition"]
    assert set(part["properties"]) == fj._PARTITION_KEYS
    assert tuple(part["properties"]["spectrum"]["enum"]) == fj.SPECTRUM_TYPES
    units = schema["properties"]["units"]["properties"]
    assert {k: v["const"] for k, v in units.items()} == {**fj.UNITS, **fj.OPTIONAL_UNITS}
    assert set(schema["$defs"]["spectrum_2d"]["properties"]) == fj._SPECTRUM_KEYS
    assert set(schema["properties"]["location"]["properties"]) == fj._LOCATION_KEYS


# -- the shipped demo forecast ----------------------------------------------------------
def test_demo_forecast_is_a_ten_day_three_hourly_west_african_swell_forecast() -> None:
    s = fj.read_forecast_json(DEMO)
    assert len(s) == 81
    assert np.all(np.diff(s.times) == np.timedelta64(3, "h"))
    assert s.times[-1] - s.times[0] == np.timedelta64(10, "D")
    assert s.issued == s.times[0]
    hs = s.hs()
    assert np.mean((hs >= 1.0) & (hs <= 2.6)) > 0.6  # mostly 1.0-2.5 m
    assert hs.max() > 2.0
    for step in s.steps:
        swell = next(p for p in step if p.label == "swell")
        assert 180.0 < np.rad2deg(swell.direction_from) < 225.0  # SSW
        assert swell.tp >= 10.0
    # Tp of the sea state is the swell's: long-period swell dominates the spectrum
    assert np.median(s.tp()) > 10.0


def test_demo_forecast_has_one_clear_calm_window_in_days_3_to_6() -> None:
    s = fj.read_forecast_json(DEMO)
    calm = s.hs() <= 0.8
    day = (s.times - s.times[0]) / np.timedelta64(1, "D")
    runs, start = [], None
    for i, c in enumerate([*calm, False]):
        if c and start is None:
            start = i
        elif not c and start is not None:
            runs.append((start, i - 1))
            start = None
    assert len(runs) == 1
    first, last = runs[0]
    assert 3.0 <= day[first] and day[last] <= 6.0
    assert (last - first + 1) * 3 >= 36
    # and rougher before and after the window
    assert s.hs()[: first - 8].min() > 1.2 and s.hs()[last + 8 :].min() > 1.2


def test_demo_forecast_is_reproducible_from_its_script() -> None:
    spec = importlib.util.spec_from_file_location("make_demo_forecast", SCRIPT)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    built = module.build_demo()
    assert fj.forecast_to_dict(built) == json.loads(DEMO.read_text(encoding="utf-8"))


def test_the_documented_example_is_valid() -> None:
    docs = (Path(__file__).resolve().parents[2] / "docs" / "formats.md").read_text()
    section = docs[docs.index("## Sea-state files") :]
    block = section[
        section.index("```json") + len("```json") : section.index(
            "```", section.index("```json") + 7
        )
    ]
    s = fj.read_forecast_json(json.loads(block))
    assert len(s) == 2 and list(s.is_parametric) == [True, False]
    assert np.rad2deg(s.mean_direction()[1]) == pytest.approx(180.0)


def test_loads_from_text_and_bytes() -> None:
    text = json.dumps(minimal_doc())
    assert len(fj.loads_forecast_json(text)) == 5
    assert len(fj.loads_forecast_json(text.encode("utf-8"), source="upload.json")) == 5
    with pytest.raises(InputError) as info:
        fj.loads_forecast_json(b"\xff\xfe{", source="upload.json")
    assert info.value.source == "upload.json"
    bad = minimal_doc()
    bad["steps"][0]["partitions"][0]["tp_s"] = -1
    with pytest.raises(InputError) as info:
        fj.loads_forecast_json(json.dumps(bad), source="upload.json")
    assert info.value.source == "upload.json" and info.value.field.endswith("tp_s")

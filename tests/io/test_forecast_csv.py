"""Liftcast forecast CSV: example file, round trips, error locations, malformed input."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import liftcast
from liftcast.core.seastate import SeaStateSeries
from liftcast.core.spectra import Partition
from liftcast.errors import InputError
from liftcast.io import forecast_csv as fc
from liftcast.io import forecast_json as fj

DATA = Path(__file__).parent / "data" / "metocean"
DEMO = Path(liftcast.__file__).resolve().parent / "data" / "forecasts" / "demo.json"

HEADER = "time_utc,partition,hs_m,tp_s,direction_from_deg,spreading_s,spread_deg,spectrum,gamma"


def csv_error(body: str, header: str = HEADER) -> InputError:
    with pytest.raises(InputError) as info:
        fc.read_forecast_csv_text(f"{header}\n{body}\n", source="t.csv")
    assert info.value.source == "t.csv"
    return info.value


def test_example_file() -> None:
    s = fc.read_forecast_csv(DATA / "forecast_example.csv")
    assert s.name == "Example provider export"
    assert s.location.water_depth_m == 76.0 and s.location.name == "Block 17 demo"
    assert s.issued == np.datetime64("2024-03-01T00:00", "ns")
    assert [len(step) for step in s.steps] == [2, 2, 1, 0, 1]
    sw, ws = s.steps[0]
    assert (sw.label, sw.hs, sw.tp, sw.spreading_kind, sw.spreading, sw.gamma) == (
        "swell",
        1.4,
        13.5,
        "cos2s",
        15.0,
        3.0,
    )
    assert sw.direction_from == pytest.approx(np.deg2rad(200.0))
    assert ws.spreading_kind == "spread" and ws.spreading == pytest.approx(np.deg2rad(30.0))
    assert ws.gamma is None
    last = s.steps[4][0]
    assert last.label == "swell, secondary" and last.spectrum == "pierson_moskowitz"
    assert s.hs()[3] == 0.0  # the empty row is a flat calm
    assert s.hs()[0] == pytest.approx(math.hypot(1.4, 0.6))


def test_csv_and_json_carry_the_same_forecast(tmp_path: Path) -> None:
    demo = fj.read_forecast_json(DEMO)
    fc.write_forecast_csv(demo, tmp_path / "demo.csv")
    back = fc.read_forecast_csv(tmp_path / "demo.csv")
    np.testing.assert_array_equal(back.times, demo.times)
    assert back.steps == demo.steps
    assert (back.name, back.source, back.location, back.issued) == (
        demo.name,
        demo.source,
        demo.location,
        demo.issued,
    )


@pytest.mark.parametrize(
    ("body", "field", "message"),
    [
        ("2024-03-01T00:00:00Z,sw,1.0,0,200,8,,jonswap,", "line 2, tp_s", "> 0"),
        ("2024-03-01T00:00:00Z,sw,1.0,0.1,200,8,,jonswap,", "line 2, tp_s", "frequency"),
        ("2024-03-01T00:00:00Z,sw,-1,10,200,8,,jonswap,", "line 2, hs_m", ">= 0"),
        ("2024-03-01T00:00:00Z,sw,abc,10,200,8,,jonswap,", "line 2, hs_m", "not a number"),
        ("2024-03-01T00:00:00Z,sw,1,10,360,8,,jonswap,", "line 2, direction_from_deg", "360"),
        ("2024-03-01T00:00:00Z,sw,1,10,200,8,30,jonswap,", "line 2, spreading_s", "exactly one"),
        ("2024-03-01T00:00:00Z,sw,1,10,200,,,jonswap,", "line 2, spreading_s", "exactly one"),
        ("2024-03-01T00:00:00Z,sw,1,10,200,8,,ochi,", "line 2, spectrum", "one of"),
        ("2024-03-01T00:00:00Z,sw,1,10,200,8,,torsethaugen,2", "line 2, gamma", "JONSWAP"),
        ("2024-03-01T00:00:00,sw,1,10,200,8,,jonswap,", "line 2, time_utc", "time zone"),
        ("2024-03-01T01:00:00+01:00,sw,1,10,200,8,,jonswap,", "line 2, time_utc", "not UTC"),
        ("2024-03-01T00:00:00Z,sw,1,10,200,8,,jonswap", "line 2", "fields"),
        (
            "2024-03-01T03:00:00Z,sw,1,10,200,8,,jonswap,\n"
            "2024-03-01T00:00:00Z,sw,1,10,200,8,,jonswap,",
            "line 3, time_utc",
            "time order",
        ),
        (
            "2024-03-01T00:00:00Z,,,,,,,,\n2024-03-01T00:00:00Z,sw,1,10,200,8,,jonswap,",
            "line 3, hs_m",
            "calm",
        ),
    ],
)
def test_errors_name_line_and_column(body: str, field: str, message: str) -> None:
    err = csv_error(body)
    assert err.field == field
    assert message in err.message


def test_header_errors() -> None:
    assert "unknown column" in csv_error("", header=HEADER + ",wind_speed").message
    assert "missing column" in csv_error("", header="time_utc,hs_m,tp_s,spreading_s").message
    assert "spread_deg" in csv_error("", header="time_utc,hs_m,tp_s,direction_from_deg").message
    with pytest.raises(InputError, match="no data rows"):
        fc.read_forecast_csv_text(HEADER + "\n")
    with pytest.raises(InputError, match="no header"):
        fc.read_forecast_csv_text("# only comments\n")
    with pytest.raises(InputError, match="version"):
        fc.read_forecast_csv_text("# version: 2\n" + HEADER + "\n")


def test_columns_in_any_order_and_optional_ones() -> None:
    text = "direction_from_deg,time_utc,tp_s,hs_m,spread_deg\n200,2024-03-01T00:00:00Z,12,1.5,20\n"
    s = fc.read_forecast_csv_text(text)
    p = s.steps[0][0]
    assert (p.hs, p.tp, p.spectrum, p.label) == (1.5, 12.0, "jonswap", "")
    assert p.spreading == pytest.approx(np.deg2rad(20.0))


finite = {"allow_nan": False, "allow_infinity": False}
label = st.text(
    st.characters(codec="utf-8", exclude_categories=("Cc", "Cs", "Zl", "Zp")), max_size=10
).map(str.strip)
partitions = st.builds(
    Partition,
    hs=st.floats(0.0, 15.0, **finite),
    tp=st.floats(1.0, 25.0, **finite),
    direction_from=st.floats(0.0, 2 * math.pi, exclude_max=True, **finite),
    spreading_kind=st.sampled_from(["cos2s", "spread"]),
    spreading=st.floats(0.0, 1.4, **finite),
    spectrum=st.just("jonswap"),
    gamma=st.one_of(st.none(), st.floats(1.0, 7.0, **finite)),
    label=label,
)


@st.composite
def series(draw: st.DrawFn) -> SeaStateSeries:
    n = draw(st.integers(1, 6))
    gaps = draw(st.lists(st.integers(1, 10**7), min_size=n, max_size=n))
    times = np.datetime64("2024-01-01T00:00", "s") + np.cumsum(gaps).astype("timedelta64[s]")
    steps = tuple(tuple(draw(st.lists(partitions, max_size=3))) for _ in range(n))
    return SeaStateSeries(times=times, steps=steps, name=draw(label))


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(series())
def test_round_trip(s: SeaStateSeries) -> None:
    back = fc.read_forecast_csv_text(fc.forecast_csv_text(s))
    np.testing.assert_array_equal(back.times, s.times)
    assert back.name == s.name
    for sa, sb in zip(s.steps, back.steps, strict=True):
        assert len(sa) == len(sb)
        for pa, pb in zip(sa, sb, strict=True):  # type: ignore[arg-type]
            assert (pa.hs, pa.tp, pa.gamma, pa.label) == (pb.hs, pb.tp, pb.gamma, pb.label)
            assert pa.spreading_kind == pb.spreading_kind
            assert math.isclose(pa.spreading, pb.spreading, rel_tol=1e-9, abs_tol=1e-12)
            d = abs(pa.direction_from - pb.direction_from)
            assert min(d, 2 * math.pi - d) < 1e-9


cells = st.one_of(
    st.text(max_size=8),
    st.sampled_from(["", "nan", "inf", "-1", "1e400", "0", "12", "200", "jonswap", "#"]),
)


@settings(max_examples=300, deadline=None)
@given(st.lists(st.lists(cells, min_size=0, max_size=10), max_size=4), st.booleans())
def test_malformed_rows_raise_input_error_only(rows: list[list[str]], quote: bool) -> None:
    body = "\n".join(",".join(f'"{c}"' if quote else c for c in r) for r in rows)
    try:
        fc.read_forecast_csv_text(f"{HEADER}\n{body}\n")
    except InputError as err:
        assert err.field and err.message


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=200))
def test_arbitrary_text_raises_input_error_only(text: str) -> None:
    try:
        fc.read_forecast_csv_text(text)
    except InputError:
        pass


def test_spectral_steps_cannot_be_written_to_csv() -> None:
    from liftcast.core.seastate import partitions_to_spectrum

    spec = partitions_to_spectrum(
        np.linspace(0.2, 2, 20), np.deg2rad([0.0, 90, 180, 270]), [Partition(1, 10, 0.0)]
    )
    s = SeaStateSeries([np.datetime64("2024-01-01T00:00")], [spec])
    with pytest.raises(ValueError, match="JSON"):
        fc.forecast_csv_text(s)


def test_writer_spells_spectra_as_the_files_do_and_refuses_cosn() -> None:
    t0 = [np.datetime64("2024-01-01T00:00")]
    spread = Partition(0.6, 6.0, math.radians(250.0), "spread", math.radians(30.0),
                       spectrum="PM", label="wind sea")
    back = fc.read_forecast_csv_text(fc.forecast_csv_text(SeaStateSeries(t0, [(spread,)])))
    p = back.steps[0][0]
    assert (p.spectrum, p.label, p.spreading_kind) == ("pierson_moskowitz", "wind sea", "spread")
    assert p.spreading == pytest.approx(math.radians(30.0), rel=1e-12)
    cosn = Partition(1.0, 7.0, 0.5, spreading_kind="cosn", spreading=4.0)
    with pytest.raises(ValueError, match="'cosn' partition cannot be written"):
        fc.forecast_csv_text(SeaStateSeries(t0, [(cosn,)]))

"""Lift-record folder/zip format: SI conversion, per-channel time bases, validation."""

from __future__ import annotations

import json
import shutil
import zipfile
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from liftcast.core.records import Channel, LiftRecord
from liftcast.errors import InputError
from liftcast.io.lift_record import read_lift_record, write_lift_record

T0 = datetime(2016, 1, 20, 10, 0, tzinfo=UTC)


def _write(folder: Path, meta: dict, csv_text: str, extra: dict[str, str] | None = None) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "record.json").write_text(json.dumps(meta))
    (folder / "timeseries.csv").write_text(csv_text)
    for name, text in (extra or {}).items():
        (folder / name).write_text(text)
    return folder


def _meta(**over) -> dict:
    meta = {
        "format": "liftcast-lift-record", "version": 1, "name": "r1", "stage": "free-hanging",
        "start_time_utc": "2016-01-20T10:00:00Z", "sample_rate_hz": 2.0,
        "channels": [
            {"name": "tip_z", "kind": "displacement", "units": "mm", "body": "boom",
             "point_m": [85.0, 0, -3.55], "axis": "z"},
            {"name": "hook", "kind": "tension", "units": "kN", "connectors": ["hoist_sb"],
             "includes_static": True},
            {"name": "roll_rate", "kind": "angular_rate", "units": "deg/s", "body": "vessel",
             "axis": "x"},
        ],
        "wave_spectrum": {"kind": "1d", "file": "wave.csv", "mean_direction_from_deg": 200,
                          "spreading": {"kind": "cos2s", "s": 8}},
    }
    meta.update(over)
    return meta


CSV = "time_s,tip_z,hook,roll_rate\n" + "\n".join(
    f"{0.5 * i},{10.0 * i},{29000 + i},{0.1}" if i % 2 == 0 else f"{0.5 * i},{10.0 * i},,0.1"
    for i in range(20))
WAVE = "# 1-D wave spectrum\nfrequency_hz,density_m2_per_hz\n" + "\n".join(
    f"{f:.3f},{np.exp(-((f - 0.08) / 0.02) ** 2):.6f}" for f in np.arange(0.02, 0.4, 0.005))


def test_read_converts_units_and_keeps_time_bases(tmp_path: Path) -> None:
    rec = read_lift_record(_write(tmp_path / "r", _meta(), CSV, {"wave.csv": WAVE}))
    tip, hook, rate = (rec.channel(n) for n in ("tip_z", "hook", "roll_rate"))
    np.testing.assert_allclose(tip.values[:3], [0.0, 0.01, 0.02])  # mm -> m
    assert hook.time.size == 10 and hook.values[0] == pytest.approx(29e6)  # kN -> N, 1 Hz
    assert rate.values[0] == pytest.approx(np.deg2rad(0.1))
    np.testing.assert_allclose(tip.axis, [0, 0, 1])
    assert rec.start_time == T0
    # 1-D spectrum + cos-2s spreading keeps the energy
    f = np.arange(0.02, 0.4, 0.005)
    m0 = np.trapezoid(np.exp(-((f - 0.08) / 0.02) ** 2), f)
    assert rec.wave_spectrum.moment(0) == pytest.approx(m0, rel=1e-3)
    assert np.rad2deg(rec.wave_spectrum.mean_direction()) == pytest.approx(200, abs=0.5)


def test_velocity_channel_in_cm_per_s(tmp_path: Path) -> None:
    """An MRU's heave velocity: kind ``velocity``, read in m/s; a unit of another kind is
    refused naming the field."""
    meta = _meta()
    meta["channels"].append({"name": "heave_vel", "kind": "velocity", "units": "cm/s",
                             "body": "vessel", "axis": "z", "column": "roll_rate"})
    rec = read_lift_record(_write(tmp_path / "r", meta, CSV, {"wave.csv": WAVE}))
    vel = rec.channel("heave_vel")
    assert vel.kind == "velocity" and vel.unit == "m/s"
    assert vel.values[0] == pytest.approx(0.1e-2)
    meta["channels"][-1]["units"] = "deg/s"
    with pytest.raises(InputError) as err:
        read_lift_record(_write(tmp_path / "bad", meta, CSV, {"wave.csv": WAVE}))
    assert err.value.field == "channels[3].units" and "cm/s" in err.value.message


def test_zip_reads_like_folder(tmp_path: Path) -> None:
    folder = _write(tmp_path / "r", _meta(), CSV, {"wave.csv": WAVE})
    zpath = tmp_path / "r.zip"
    with zipfile.ZipFile(zpath, "w") as z:
        for p in folder.iterdir():
            z.write(p, f"record/{p.name}")
    a, b = read_lift_record(folder), read_lift_record(zpath)
    np.testing.assert_array_equal(a.channel("hook").values, b.channel("hook").values)
    c = read_lift_record(zpath.read_bytes())
    assert c.name == "r1"


@pytest.mark.parametrize(("change", "field"), [
    ({"start_time_utc": "2016-01-20T10:00:00"}, "start_time_utc"),
    ({"format": "other"}, "format"),
    ({"channels": []}, "channels"),
])
def test_bad_metadata_names_the_field(tmp_path, change, field) -> None:
    with pytest.raises(InputError) as e:
        read_lift_record(_write(tmp_path / "r", _meta(**change), CSV, {"wave.csv": WAVE}))
    assert e.value.field == field


def test_bad_channel_unit_and_time(tmp_path) -> None:
    meta = _meta()
    meta["channels"][0]["units"] = "kN"
    with pytest.raises(InputError) as e:
        read_lift_record(_write(tmp_path / "a", meta, CSV, {"wave.csv": WAVE}))
    assert e.value.field == "channels[0].units"
    bad_csv = CSV.replace("\n1.0,", "\n0.2,")
    with pytest.raises(InputError, match="not strictly increasing"):
        read_lift_record(_write(tmp_path / "b", _meta(), bad_csv, {"wave.csv": WAVE}))


def test_unknown_body_or_connector_against_model(tmp_path) -> None:
    folder = _write(tmp_path / "r", _meta(), CSV, {"wave.csv": WAVE})
    names = {"bodies": {"vessel", "boom"}, "connectors": {"hoist_ps"}}
    with pytest.raises(InputError, match="unknown connector 'hoist_sb'"):
        read_lift_record(folder, model_names=names)
    rec = read_lift_record(folder, model_names=names, strict=False)
    assert [f.channel for f in rec.findings if f.severity == "error"] == ["hook"]


def test_gaps_and_nans_are_reported_as_warnings(tmp_path) -> None:
    rows = ["time_s,tip_z,hook,roll_rate"]
    for i in range(40):
        if 20 <= i < 26:
            continue  # a gap of 3 s
        rows.append(f"{0.5 * i},{'nan' if i == 5 else i},{i},{i}")
    rec = read_lift_record(_write(tmp_path / "r", _meta(), "\n".join(rows), {"wave.csv": WAVE}))
    msgs = [(f.channel, f.field, f.message) for f in rec.findings if f.severity == "warning"]
    assert any(c == "tip_z" and fld == "time_s" and "gap" in m for c, fld, m in msgs)
    assert any(c == "tip_z" and fld == "values" and "1 missing" in m for c, fld, m in msgs)


@settings(max_examples=15, deadline=None)
@given(st.integers(0, 2**31), st.integers(5, 60), st.sampled_from(["N", "kN", "t"]))
def test_write_read_round_trip(seed: int, n: int, unit: str) -> None:
    rng = np.random.default_rng(seed)
    t = np.cumsum(rng.uniform(0.05, 0.15, n))
    ch = Channel(name="hook", kind="tension", time=t, values=rng.normal(3e7, 1e5, n),
                 connectors=("hoist_sb", "hoist_ps"), includes_static=True, noise_std=1e4)
    acc = Channel(name="acc", kind="acceleration", time=t[::2], values=rng.normal(size=t[::2].size),
                  body="topsides", point=np.array([0, -20.88, -15.29]), axis=np.array([0, 0, 1.0]),
                  axis_frame="local")
    rec = LiftRecord(name="rt", stage="lift-off", start_time=T0, channels=(ch, acc))
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        path = write_lift_record(rec, tmp, channel_units={"hook": unit})
        back = read_lift_record(path)
        shutil.rmtree(tmp)
    for a, b in zip(rec.channels, back.channels, strict=True):
        np.testing.assert_array_equal(a.time, b.time)
        np.testing.assert_allclose(a.values, b.values, rtol=1e-14)
        assert (a.connectors, a.body, a.axis_frame) == (b.connectors, b.body, b.axis_frame)
    assert back.channel("hook").noise_std == pytest.approx(1e4)

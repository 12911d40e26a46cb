"""Octopus spectral CSV: wavespectra's ``to_octopus`` layout in, Liftcast conventions out.

The sea state is a JONSWAP (Hs 2 m, then 2.5 m; Tp 12 s, γ 3.3) with Cartwright
spreading of 25° **coming from 200°**, built by wavespectra's ``construct_partition``
and written by its ``to_octopus``: variance per (f, θ) bin [m²], coming-from
directions, integrated parameters in each record's header line.
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import wavespectra
import xarray as xr
from wavespectra.construct import construct_partition

from liftcast.core.spectrum2d import DirectionalSpectrum
from liftcast.errors import InputError
from liftcast.io.octopus import read_octopus

HS, TP, FROM_DEG, SPREAD = (2.0, 2.5), 12.0, 200.0, 25.0
FREQ = 0.035 * 1.1 ** np.arange(32)  # [Hz]
DIRS = np.arange(0.0, 360.0, 15.0)  # nautical coming-from [deg]
TIMES = pd.date_range("2024-03-01", periods=len(HS), freq="3h")


def jonswap_dataset(lats: tuple[float, ...] = (-6.0,)) -> xr.Dataset:
    """wavespectra dataset (time, site, freq, dir) [m²/Hz/deg] with depth 76 m."""
    das = [
        construct_partition(
            "jonswap",
            "cartwright",
            {"freq": FREQ, "fp": 1.0 / TP, "gamma": 3.3, "hs": hs},
            {"dir": DIRS, "dm": FROM_DEG, "dspr": SPREAD},
        )
        for hs in HS
    ]
    da = xr.concat(das, dim="time").assign_coords(time=TIMES)
    ds = da.rename("efth").to_dataset().expand_dims(site=np.arange(len(lats)))
    ds["lon"] = ("site", np.full(len(lats), 11.5))
    ds["lat"] = ("site", list(lats))
    ds["dpt"] = (("time", "site"), np.full((len(HS), len(lats)), 76.0))
    return ds


@pytest.fixture(scope="module")
def oct_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Written once (to_octopus computes its statistics slowly); tests only read it."""
    path = tmp_path_factory.mktemp("octopus") / "forecast.oct"
    jonswap_dataset().spec.to_octopus(str(path), site_id="BLOCK17")
    return path


def header_values(path: Path, column: str) -> np.ndarray:
    """A column of the records' parameter lines, as written."""
    lines = path.read_text().splitlines()
    out = []
    for k, ln in enumerate(lines):
        if ln.startswith("CCYYMM"):
            names = ln.split(",")
            out.append(float(lines[k + 1].split(",")[names.index(column)]))
    return np.array(out)


def test_reads_jonswap_physics(oct_file: Path) -> None:
    s = read_octopus(oct_file)
    assert len(s) == 2
    np.testing.assert_array_equal(s.times, TIMES.values.astype("datetime64[ns]"))
    spec = s.steps[0]
    assert isinstance(spec, DirectionalSpectrum)
    np.testing.assert_allclose(spec.omega, 2 * np.pi * np.round(FREQ, 7))
    np.testing.assert_allclose(np.rad2deg(spec.direction), DIRS)
    # Hs within the 7-decimal print precision of the bins; Tp; coming-from direction
    assert s.hs() == pytest.approx(HS, rel=1e-3)
    assert s.tp() == pytest.approx(TP, rel=0.01)
    assert np.rad2deg(s.mean_direction()) == pytest.approx(FROM_DEG, abs=0.05)
    assert np.rad2deg(spec.directional_spread()) == pytest.approx(SPREAD, abs=0.5)
    assert s.name == s.location.name == "BLOCK17"
    assert (s.location.latitude_deg, s.location.longitude_deg) == (-6.0, 11.5)
    assert s.location.water_depth_m == 76.0


def test_directions_are_coming_from(oct_file: Path) -> None:
    """The energy of a sea from 200° sits in the rows labelled 195 and 210 (from), not
    around 20° (to); the header's VMD (vector mean direction) agrees with ours."""
    lines = oct_file.read_text().splitlines()
    k = next(i for i, ln in enumerate(lines) if ln.startswith("freq,"))
    rows = [ln.split(",") for ln in lines[k + 1 : k + 1 + DIRS.size]]
    anspec = {float(r[0]): float(r[-2]) for r in rows}  # per-direction sums
    assert max(anspec, key=anspec.__getitem__) in (195.0, 210.0)
    s = read_octopus(oct_file)
    vmd = header_values(oct_file, "VMD")
    assert np.rad2deg(s.mean_direction()) == pytest.approx(vmd, abs=0.05)
    assert s.hs() == pytest.approx(header_values(oct_file, "HSig"), rel=1e-3)


def test_agrees_with_wavespectra(oct_file: Path) -> None:
    """Independent reader: wavespectra's read_octopus. The file's variance per bin is
    kept exactly; wavespectra's density is that variance over its own Δf Δθ."""
    ours = read_octopus(oct_file)
    ws = wavespectra.read_octopus(str(oct_file)).isel(site=0)
    e_ws = (ws.efth * ws.spec.df * ws.spec.dd).values  # variance per bin [m²]
    for i, step in enumerate(ours.steps):
        assert isinstance(step, DirectionalSpectrum)
        np.testing.assert_allclose(step.energy_per_bin(), e_ws[i], rtol=1e-12, atol=1e-18)
        assert float(step.moment(0)) == pytest.approx(e_ws[i].sum(), rel=1e-12)
        # densities agree away from the first and last frequency (bin widths differ there)
        f, d, dens = step.per_hz_per_degree()
        np.testing.assert_allclose(f, ws.freq.values, rtol=1e-12)
        np.testing.assert_allclose(d, ws.dir.values)
        np.testing.assert_allclose(dens[1:-1], ws.efth.values[i, 1:-1], rtol=1e-10, atol=1e-15)
    assert np.rad2deg(ours.mean_direction()) == pytest.approx(ws.spec.dm().values, abs=1e-6)
    # wavespectra adds a high-frequency tail to its Hs; the bins alone give ours
    assert ours.hs() == pytest.approx(ws.spec.hs().values, rel=2e-4)
    assert ours.hs() == pytest.approx(ws.spec.hs(tail=False).values, rel=1e-9)


def test_several_sites(tmp_path: Path) -> None:
    path = tmp_path / "two.oct"
    jonswap_dataset(lats=(-6.0, -6.5)).spec.to_octopus(str(path))
    with pytest.raises(InputError, match="2 sites") as info:
        read_octopus(path)
    assert info.value.field == "site"
    s = read_octopus(path, site=1, name="second")
    assert s.name == "second" and s.location.latitude_deg == -6.5
    assert s.hs() == pytest.approx(HS, rel=1e-3)
    with pytest.raises(InputError, match="out of range"):
        read_octopus(path, site=2)


def test_gzip(oct_file: Path, tmp_path: Path) -> None:
    gz = tmp_path / "forecast.oct.gz"
    jonswap_dataset().spec.to_octopus(str(gz), site_id="BLOCK17")
    np.testing.assert_array_equal(read_octopus(gz).hs(), read_octopus(oct_file).hs())


def test_missing_values_drop_the_record(
    oct_file: Path, tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    lines = oct_file.read_text().splitlines()
    second = [k for k, ln in enumerate(lines) if ln.startswith("freq,")][1]
    cells = lines[second + 14].split(",")
    cells[5] = "-99999"
    lines[second + 14] = ",".join(cells)
    path = tmp_path / "gap.oct"
    path.write_text("\n".join(lines) + "\n")
    with caplog.at_level(logging.WARNING, logger="liftcast.io.octopus"):
        s = read_octopus(path)
    assert "missing bins dropped" in caplog.text
    np.testing.assert_array_equal(s.times, TIMES.values[:1].astype("datetime64[ns]"))


def test_header_hs_mismatch_is_logged(
    oct_file: Path, tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    path = tmp_path / "hs.oct"
    path.write_text(oct_file.read_text().replace(",2.0000,200,25,0", ",3.0000,200,25,0"))
    with caplog.at_level(logging.WARNING, logger="liftcast.io.octopus"):
        read_octopus(path)
    assert "HSig differs" in caplog.text


# -- errors -----------------------------------------------------------------------------
def _lines(path: Path) -> list[str]:
    return path.read_text().splitlines()


def _write(path: Path, lines: list[str]) -> Path:
    path.write_text("\n".join(lines) + "\n")
    return path


def test_truncated_file(oct_file: Path, tmp_path: Path) -> None:
    lines = _lines(oct_file)
    second = [k for k, ln in enumerate(lines) if ln.startswith("freq,")][1]
    path = _write(tmp_path / "cut.oct", lines[: second + 5])
    with pytest.raises(InputError, match="file ends where direction row 5 of 24") as info:
        read_octopus(path)
    assert info.value.field == "energy" and info.value.source == str(path)
    header = [k for k, ln in enumerate(lines) if ln.startswith("CCYYMM")][1]
    path = _write(tmp_path / "cut2.oct", lines[:header])
    with pytest.raises(InputError, match="file ends after 1 of 2 records") as info:
        read_octopus(path)
    assert info.value.field == "nrecs"


def test_wrong_number_of_values_in_a_row(oct_file: Path, tmp_path: Path) -> None:
    lines = _lines(oct_file)
    k = next(i for i, ln in enumerate(lines) if ln.startswith("freq,")) + 3
    lines[k] = lines[k].split(",", 2)[0] + "," + lines[k].split(",", 2)[2]  # one bin lost
    path = _write(tmp_path / "row.oct", lines)
    with pytest.raises(
        InputError, match=f"line {k + 1}: 32 values in direction row 3, expected 33"
    ) as info:
        read_octopus(path)
    assert info.value.field == "energy"
    lines = _lines(oct_file)
    k = next(i for i, ln in enumerate(lines) if ln.startswith("freq,"))
    lines[k] = lines[k].replace("0.0350000,", "")
    path = _write(tmp_path / "freq.oct", lines)
    with pytest.raises(InputError, match="31 frequencies, nfreqs says 32") as info:
        read_octopus(path)
    assert info.value.field == "freq"


def test_non_increasing_frequencies(oct_file: Path, tmp_path: Path) -> None:
    path = tmp_path / "f.oct"
    path.write_text(oct_file.read_text().replace(",0.0423500,", ",0.0380000,"))
    with pytest.raises(InputError, match="strictly increasing") as info:
        read_octopus(path)
    assert info.value.field == "freq"


def test_negative_variance(oct_file: Path, tmp_path: Path) -> None:
    lines = _lines(oct_file)
    k = next(i for i, ln in enumerate(lines) if ln.startswith("freq,")) + 2
    cells = lines[k].split(",")
    cells[3] = "-0.0000100"
    lines[k] = ",".join(cells)
    path = _write(tmp_path / "neg.oct", lines)
    with pytest.raises(InputError, match=f"line {k + 1}: negative variance") as info:
        read_octopus(path)
    assert info.value.field == "energy"


def test_other_errors(oct_file: Path, tmp_path: Path) -> None:
    text = oct_file.read_text()
    path = tmp_path / "t.oct"
    path.write_text(text.replace("'010300", "'010000"))
    with pytest.raises(InputError, match="strictly increasing") as info:
        read_octopus(path)
    assert info.value.field == "CCYYMM"
    path.write_text(text.replace("'010300", "'01030x"))
    with pytest.raises(InputError, match="DDHHmm digits"):
        read_octopus(path)
    path.write_text(text.replace("nrecs,2", "nrecs,1"))
    with pytest.raises(InputError, match="more records than") as info:
        read_octopus(path)
    assert info.value.field == "nrecs"
    path.write_text(text.replace("nfreqs,32", "nfreqs,x"))
    with pytest.raises(InputError, match="not a number") as info:
        read_octopus(path)
    assert info.value.field == "nfreqs"
    path.write_text(text.replace("\n15,", "\n0,"))
    with pytest.raises(InputError, match="duplicate directions"):
        read_octopus(path)
    path.write_text("")
    with pytest.raises(InputError, match="empty"):
        read_octopus(path)

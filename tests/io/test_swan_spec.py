"""SWAN spectral ASCII files: SWAN's and wavespectra's layouts in, Liftcast conventions out.

The sea state is a JONSWAP (Hs 2 m, Tp 12 s, γ 3.3) with Cartwright spreading of 25°
**coming from 200°**, built by wavespectra's ``construct_partition`` and written by
its ``to_swan`` (VaDens, NDIR). Files in SWAN's own layout (Cartesian CDIR, EnDens,
x-y LOCATIONS, the 1-D table) are written here with the Fortran formats of SWAN's
``SWSPEC``/``WRSPEC``/``SWCMSP`` (E12.4, E18.8 mantissas 0.dddd, F10.4, scaled
integers), since no SWAN binary runs in the tests.
"""

from __future__ import annotations

import logging
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import wavespectra
import xarray as xr
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from wavespectra.construct import construct_partition
from wavespectra.construct.frequency import jonswap

from liftcast.core.seastate import Location, SeaStateSeries
from liftcast.core.spectrum2d import DirectionalSpectrum, trapezoid_weights
from liftcast.errors import InputError
from liftcast.io.swan_spec import SWAN_GRAV, SWAN_RHO, read_swan_spec, write_swan_spec

HS, TP, FROM_DEG, SPREAD = (2.0, 2.5), 12.0, 200.0, 25.0
FREQ = 0.035 * 1.1 ** np.arange(32)  # [Hz]
DIRS = np.arange(0.0, 360.0, 15.0)  # nautical coming-from [deg]
TIMES = pd.date_range("2024-03-01", periods=len(HS), freq="3h")
RHO_G = SWAN_RHO * SWAN_GRAV


def jonswap_dataset(dirs: np.ndarray = DIRS) -> xr.Dataset:
    """wavespectra dataset (time, site, freq, dir) in m²/Hz/deg, one site at 11.5E 6S."""
    das = [
        construct_partition(
            "jonswap",
            "cartwright",
            {"freq": FREQ, "fp": 1.0 / TP, "gamma": 3.3, "hs": hs},
            {"dir": dirs, "dm": FROM_DEG, "dspr": SPREAD},
        )
        for hs in HS
    ]
    da = xr.concat(das, dim="time").assign_coords(time=TIMES)
    ds = da.rename("efth").to_dataset().expand_dims(site=[0])
    ds["lon"] = ("site", [11.5])
    ds["lat"] = ("site", [-6.0])
    return ds


@pytest.fixture
def ws_file(tmp_path: Path) -> Path:
    path = tmp_path / "block17.spec"
    jonswap_dataset().spec.to_swan(str(path))
    return path


def fortran_e(x: float, width: int, digits: int) -> str:
    """Fortran ``Ew.d`` (mantissa 0.ddd), as SWAN writes its reals."""
    if x == 0:
        text = f"0.{'0' * digits}E+00"
    else:
        exp = int(np.floor(np.log10(abs(x)))) + 1
        mant = round(abs(x) / 10.0**exp, digits)
        if mant >= 1.0:
            mant, exp = mant / 10.0, exp + 1
        text = f"{'-' if x < 0 else ''}0.{round(mant * 10**digits):0{digits}d}E{exp:+03d}"
    return text.rjust(width)


def swan_header(
    *,
    locations: list[str],
    freq: np.ndarray,
    dirs: np.ndarray | None,
    quant: list[tuple[str, str, str, float]],
    spherical: bool = False,
    time: bool = True,
    freq_key: str = "AFREQ",
    dir_key: str = "CDIR",
) -> list[str]:
    """Header lines in SWAN's own formats (``SWSPEC``)."""
    out = [
        f"{'SWAN   1':40}Swan standard spectral file, version",
        "$   Data produced by SWAN version 41.45A",
        "$   Project: liftcast ;  run number: 1",
    ]
    if time:
        out += [f"{'TIME':40}time-dependent data", f"{1:6d}{'':34}time coding option"]
    out.append(
        f"{'LONLAT':40}locations in spherical coordinates"
        if spherical
        else f"{'LOCATIONS':40}locations in x-y-space"
    )
    out += [f"{len(locations):6d}{'':34}number of locations", *locations]
    out += [f"{freq_key:40}frequencies in Hz", f"{freq.size:6d}{'':34}number of frequencies"]
    out += [f"{v:10.4f}" for v in freq]
    if dirs is not None:
        out += [f"{dir_key:40}spectral directions in degr"]
        out += [f"{dirs.size:6d}{'':34}number of directions", *(f"{v:10.4f}" for v in dirs)]
    out += ["QUANT", f"{len(quant):6d}{'':34}number of quantities in table"]
    for name, long, unit, excv in quant:
        out += [f"{name:40}{long}", f"{unit:40}unit", f"{fortran_e(excv, 14, 4):40}exception value"]
    return out


def swan_table(e: np.ndarray) -> list[str]:
    """One 2-D spectrum as ``WRSPEC`` writes it (ZERO, or FACTOR and NINT(e / EFAC))."""
    efac = 1.01 * float(e.max()) * 1e-4
    if efac <= 1e-10:
        return ["ZERO"]
    ints = np.rint(e / efac).astype(int)
    return ["FACTOR", fortran_e(efac, 18, 8), *("".join(f" {v:4d}" for v in row) for row in ints)]


# -- wavespectra's layout ---------------------------------------------------------------
def test_reads_jonswap_physics(ws_file: Path) -> None:
    s = read_swan_spec(ws_file)
    assert len(s) == 2
    np.testing.assert_array_equal(s.times, TIMES.values.astype("datetime64[ns]"))
    spec = s.steps[0]
    assert isinstance(spec, DirectionalSpectrum)
    assert np.all(np.diff(spec.direction) > 0) and 0.0 <= spec.direction[0]
    np.testing.assert_allclose(spec.omega, 2 * np.pi * np.round(FREQ, 5))
    # Hs = 4√m0 within the scaled integers' print precision; Tp and coming-from direction
    assert s.hs() == pytest.approx(HS, rel=2e-3)
    assert s.tp() == pytest.approx(TP, rel=0.01)
    assert np.rad2deg(s.mean_direction()) == pytest.approx(FROM_DEG, abs=0.05)
    assert np.rad2deg(spec.directional_spread()) == pytest.approx(SPREAD, abs=0.5)
    assert (s.location.latitude_deg, s.location.longitude_deg) == (-6.0, 11.5)
    assert s.name == s.location.name == "block17"


def test_agrees_with_wavespectra(ws_file: Path) -> None:
    """Independent reader: wavespectra's read_swan (m²/Hz/deg, coming-from)."""
    ours = read_swan_spec(ws_file)
    ws = wavespectra.read_swan(str(ws_file), as_site=True).isel(site=0)
    assert ours.hs() == pytest.approx(ws.spec.hs().values, rel=1e-3)
    assert np.rad2deg(ours.mean_direction()) == pytest.approx(ws.spec.dm().values, abs=0.01)
    for i, step in enumerate(ours.steps):
        assert isinstance(step, DirectionalSpectrum)
        f, d, dens = step.per_hz_per_degree()
        np.testing.assert_allclose(f, ws.freq.values, rtol=1e-12)
        np.testing.assert_allclose(d, ws.dir.values, atol=1e-9)
        np.testing.assert_allclose(dens, ws.efth.isel(time=i).values, rtol=1e-12, atol=0)
        # energy per bin [m²]: ours on (ω, θ [rad]) is the file's E Δf Δθ [Hz, deg]
        e_bin = ws.efth.isel(time=i).values * trapezoid_weights(f)[:, None] * 15.0
        np.testing.assert_allclose(step.energy_per_bin(), e_bin, rtol=1e-12)


def test_gzip(ws_file: Path, tmp_path: Path) -> None:
    gz = tmp_path / "block17.spec.gz"
    jonswap_dataset().spec.to_swan(str(gz))
    a, b = read_swan_spec(ws_file), read_swan_spec(gz)
    assert b.name == "block17"
    np.testing.assert_array_equal(a.hs(), b.hs())


def _to_cartesian(text: str) -> str:
    """NDIR (nautical coming-from) block rewritten as CDIR (Cartesian going-to)."""
    lines = text.splitlines()
    i = next(k for k, ln in enumerate(lines) if ln.startswith("NDIR"))
    n = int(lines[i + 1].split()[0])
    naut = np.array([float(v) for v in lines[i + 2 : i + 2 + n]])
    cart = np.mod(270.0 - naut, 360.0)
    lines[i] = f"{'CDIR':40}spectral Cartesian directions in degr"
    lines[i + 2 : i + 2 + n] = [f"{v:11.4f}" for v in cart]
    return "\n".join(lines) + "\n"


def test_cartesian_and_nautical_headers_give_the_same_sea(ws_file: Path, tmp_path: Path) -> None:
    cart_file = tmp_path / "cart.spec"
    cart_file.write_text(_to_cartesian(ws_file.read_text()))
    naut, cart = read_swan_spec(ws_file), read_swan_spec(cart_file)
    for a, b in zip(naut.steps, cart.steps, strict=True):
        assert isinstance(a, DirectionalSpectrum) and isinstance(b, DirectionalSpectrum)
        np.testing.assert_allclose(b.direction, a.direction, atol=1e-12)
        np.testing.assert_array_equal(b.density, a.density)
    assert np.rad2deg(cart.mean_direction()) == pytest.approx(FROM_DEG, abs=0.05)
    ws = wavespectra.read_swan(str(cart_file), as_site=True)
    assert float(ws.isel(site=0, time=0).spec.dm()) == pytest.approx(FROM_DEG, abs=0.05)
    # the physics: a sea from 200° travels to 20° nautical, 70° counter-clockwise from
    # East: the energy-weighted mean of the file's Cartesian columns
    lines = cart_file.read_text().splitlines()
    i = next(k for k, ln in enumerate(lines) if ln.startswith("CDIR"))
    cart_dirs = np.deg2rad([float(v) for v in lines[i + 2 : i + 2 + DIRS.size]])
    e_dir = jonswap_dataset().efth.isel(time=0, site=0).sum("freq").values
    mean_cart = np.rad2deg(np.angle(np.sum(e_dir * np.exp(1j * cart_dirs))))
    assert mean_cart == pytest.approx(70.0, abs=0.05)


def _to_endens(text: str, rho_g: float) -> str:
    lines = text.splitlines()
    for k, ln in enumerate(lines):
        if ln.startswith("VaDens"):
            lines[k] = f"{'EnDens':40}energy densities in J/m2/Hz/degr"
        elif ln.startswith("m2/Hz/degr"):
            lines[k] = f"{'J/m2/Hz/degr':40}unit"
        elif ln == "FACTOR":
            lines[k + 1] = f"{float(lines[k + 1]) * rho_g:18.8E}"
    return "\n".join(lines) + "\n"


def test_energy_density_is_variance_density_times_rho_g(ws_file: Path, tmp_path: Path) -> None:
    en = tmp_path / "endens.spec"
    en.write_text(_to_endens(ws_file.read_text(), RHO_G))
    va, e = read_swan_spec(ws_file), read_swan_spec(en)
    for a, b in zip(va.steps, e.steps, strict=True):
        assert isinstance(a, DirectionalSpectrum) and isinstance(b, DirectionalSpectrum)
        np.testing.assert_allclose(b.density, a.density, rtol=1e-8)
    assert "EnDens" in e.source
    # wavespectra divides EnDens by the same ρ g = 1025 × 9.81
    ws = wavespectra.read_swan(str(en), as_site=True).isel(site=0)
    assert e.hs() == pytest.approx(ws.spec.hs().values, rel=1e-3)
    # another ρ scales the variance by 1025/ρ
    fresh = read_swan_spec(en, rho=1000.0)
    assert fresh.hs() == pytest.approx(e.hs() * np.sqrt(SWAN_RHO / 1000.0), rel=1e-12)


# -- SWAN's own layout ------------------------------------------------------------------
CART = np.arange(0.0, 360.0, 10.0)  # Cartesian going-to grid as SWAN lists it
FREQ_SWAN = np.round(0.0418 * 1.1 ** np.arange(28), 4)  # F10.4, as SWAN prints them


def swan_native_energy(hs: float) -> np.ndarray:
    """(nf, nd) J/m²/Hz/degr on the Cartesian columns: a sea from 200° nautical."""
    naut = np.mod(270.0 - CART, 360.0)
    e = construct_partition(
        "jonswap",
        "cartwright",
        {"freq": FREQ_SWAN, "fp": 1.0 / TP, "gamma": 3.3, "hs": hs},
        {"dir": np.sort(naut), "dm": FROM_DEG, "dspr": SPREAD},
    )
    return RHO_G * e.sel(dir=naut).values


def write_swan_native(path: Path, hs: float = 1.5) -> np.ndarray:
    """Two x-y locations, three times; location 2 is NODATA at the second time and
    ZERO at the third. Returns location 1's energy density as written (J/m²/Hz/degr)."""
    e = swan_native_energy(hs)
    out = swan_header(
        locations=["   206767.0000   622696.0000", "   206900.0000   622700.0000  Pier end"],
        freq=FREQ_SWAN,
        dirs=CART,
        quant=[("EnDens", "energy densities in J/m2/Hz/degr", "J/m2/Hz/degr", -99.0)],
    )
    for k, stamp in enumerate(("20240301.000000", "20240301.030000", "20240301.060000")):
        out.append(f"{stamp:40}date and time")
        out += swan_table(e * (1 + 0.1 * k))
        out += swan_table(e) if k == 0 else (["NODATA"] if k == 1 else ["ZERO"])
    path.write_text("\n".join(out) + "\n")
    return e


def test_swan_native_layout(tmp_path: Path, caplog: pytest.LogCaptureFixture) -> None:
    path = tmp_path / "f32harb.sp2"
    e = write_swan_native(path)
    with pytest.raises(InputError, match="2 locations") as info:
        read_swan_spec(path)
    assert info.value.field == "location"
    s = read_swan_spec(path, location=0)
    assert len(s) == 3
    assert s.location.latitude_deg is None and s.location.longitude_deg is None  # x-y [m]
    assert s.name == "f32harb location 1"
    # energy density / ρg, per Hz per degree on SWAN's own F10.4 frequencies
    m0_file = np.trapezoid((e / RHO_G).sum(axis=1) * 10.0, FREQ_SWAN)
    assert s.hs()[0] == pytest.approx(4 * np.sqrt(m0_file), rel=2e-4)
    assert s.hs() == pytest.approx(s.hs()[0] * np.sqrt([1.0, 1.1, 1.2]), rel=2e-4)
    assert np.rad2deg(s.mean_direction()) == pytest.approx(FROM_DEG, abs=0.05)
    assert s.tp()[0] == pytest.approx(TP, rel=0.02)

    with caplog.at_level(logging.WARNING, logger="liftcast.io.swan_spec"):
        pier = read_swan_spec(path, location="206900,622700")
    assert "NODATA" in caplog.text
    assert pier.name == pier.location.name == "Pier end"
    np.testing.assert_array_equal(pier.times, s.times[[0, 2]])  # NODATA step dropped
    assert pier.hs()[1] == 0.0  # ZERO: flat calm
    assert pier.hs()[0] == pytest.approx(s.hs()[0], rel=1e-12)
    with pytest.raises(InputError, match="no location at"):
        read_swan_spec(path, location=(0.0, 0.0))
    with pytest.raises(InputError, match="out of range"):
        read_swan_spec(path, location=2)


def test_exception_values_in_a_2d_table_mark_unknown_steps(
    ws_file: Path, tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    lines = ws_file.read_text().splitlines()
    second = [k for k, ln in enumerate(lines) if ln == "FACTOR"][1]
    lines[second + 5] = "  -99" + lines[second + 5][5:]  # one unknown bin at 03:00
    path = tmp_path / "excv.spec"
    path.write_text("\n".join(lines) + "\n")
    with caplog.at_level(logging.WARNING, logger="liftcast.io.swan_spec"):
        s = read_swan_spec(path)
    assert "exception values" in caplog.text
    np.testing.assert_array_equal(s.times, TIMES.values[:1].astype("datetime64[ns]"))


def test_stationary_file_needs_a_time(tmp_path: Path) -> None:
    e = swan_native_energy(1.0)
    path = tmp_path / "stat.spc"
    out = swan_header(
        locations=["  11.500000  -6.000000"],
        spherical=True,
        time=False,
        freq=FREQ_SWAN,
        dirs=CART,
        quant=[("EnDens", "energy densities in J/m2/Hz/degr", "J/m2/Hz/degr", -99.0)],
    )
    path.write_text("\n".join(out + swan_table(e)) + "\n")
    with pytest.raises(InputError, match="pass time_utc") as info:
        read_swan_spec(path)
    assert info.value.field == "time_utc"
    s = read_swan_spec(path, time_utc=np.datetime64("2024-03-01T12:00"))
    assert s.times[0] == np.datetime64("2024-03-01T12:00", "ns")
    assert s.hs()[0] == pytest.approx(1.0, rel=2e-3)
    assert (s.location.latitude_deg, s.location.longitude_deg) == (-6.0, 11.5)


# -- 1-D files --------------------------------------------------------------------------
FREQ_1D = np.round(0.0418 * 1.1 ** np.arange(25), 4)
HS_1D, TP_1D, SPREAD_1D = 1.8, 10.0, 28.0


def write_swan_1d(path: Path, cart_mean: float = 270.0 - FROM_DEG) -> np.ndarray:
    """The manual's 1-D nonstationary spherical example layout (RFREQ, two locations,
    VaDens/CDIR/DSPRDEGR, rows E12.4 2F7.1). Rows below 1e-12 m²/Hz carry the
    exception values, as SWCMSP writes them. Returns VaDens as written."""
    f = xr.DataArray(FREQ_1D, dims="freq", coords={"freq": FREQ_1D})
    s_f = jonswap(freq=f, fp=1.0 / TP_1D, gamma=3.3, hs=HS_1D).values
    excv = (-99.0, -999.0, -9.0)
    out = swan_header(
        locations=["        1.00        1.00", "        1.20        1.00"],
        spherical=True,
        freq=FREQ_1D,
        dirs=None,
        freq_key="RFREQ",
        quant=[
            ("VaDens", "variance densities in m2/Hz", "m2/Hz", excv[0]),
            ("CDIR", "average Cartesian direction in degr", "degr", excv[1]),
            ("DSPRDEGR", "directional spreading", "degr", excv[2]),
        ],
    )
    written = np.zeros(FREQ_1D.size)
    for stamp in ("19680606.030000", "19680606.040000"):
        out.append(f"{stamp:40}date and time")
        for loc in (1, 2):
            out.append(f"LOCATION{loc:6d}")
            for i, v in enumerate(s_f):
                if v <= 1e-12:
                    out.append(f"{fortran_e(excv[0], 12, 4)}{excv[1]:7.1f}{excv[2]:7.1f}")
                    written[i] = 0.0
                else:
                    out.append(f"{fortran_e(v, 12, 4)}{cart_mean:7.1f}{SPREAD_1D:7.1f}")
                    written[i] = float(fortran_e(v, 12, 4))
    path.write_text("\n".join(out) + "\n")
    return written


def test_1d_file(tmp_path: Path, caplog: pytest.LogCaptureFixture) -> None:
    path = tmp_path / "points.sp1"
    s_f = write_swan_1d(path)
    assert s_f[0] == 0.0  # the low-frequency rows are exception values
    with caplog.at_level(logging.WARNING, logger="liftcast.io.swan_spec"):
        s = read_swan_spec(path, location="1.2,1.0")
    assert "RFREQ" in caplog.text
    assert s.location.longitude_deg == 1.2 and s.times[1] == np.datetime64("1968-06-06T04:00")
    spec = s.steps[0]
    assert isinstance(spec, DirectionalSpectrum)
    # the energy of each frequency is the file's, exactly: m0 as written
    np.testing.assert_allclose(spec.frequency_spectrum() * 2 * np.pi, s_f, rtol=1e-12)
    assert s.hs()[0] == pytest.approx(4 * np.sqrt(np.trapezoid(s_f, FREQ_1D)), rel=1e-12)
    assert s.hs()[0] == pytest.approx(HS_1D, rel=5e-3)
    assert s.tp()[0] == pytest.approx(TP_1D, rel=0.02)
    # Cartesian mean direction 70° is a sea from 200°; the spread is kept (cos-2s, 5° grid)
    assert np.rad2deg(s.mean_direction()[0]) == pytest.approx(FROM_DEG, abs=0.01)
    assert np.rad2deg(spec.directional_spread()) == pytest.approx(SPREAD_1D, abs=0.5)


def test_1d_nautical_direction_column(tmp_path: Path) -> None:
    path = tmp_path / "naut.sp1"
    write_swan_1d(path, cart_mean=FROM_DEG)
    text = path.read_text().replace("CDIR      ", "NDIR      ")
    path.write_text(text.replace("average Cartesian", "average nautical"))
    s = read_swan_spec(path, location=0)
    assert np.rad2deg(s.mean_direction()[0]) == pytest.approx(FROM_DEG, abs=0.01)


# -- writer -----------------------------------------------------------------------------
def test_write_is_read_by_wavespectra(ws_file: Path, tmp_path: Path) -> None:
    s = read_swan_spec(ws_file)
    out = tmp_path / "out.spec"
    write_swan_spec(s, out)
    ws = wavespectra.read_swan(str(out), as_site=True).isel(site=0)
    assert ws.spec.hs().values == pytest.approx(s.hs(), rel=1e-3)
    assert ws.spec.dm().values == pytest.approx(np.rad2deg(s.mean_direction()), abs=0.01)
    back = read_swan_spec(out)
    assert back.location == Location("block17", -6.0, 11.5)
    # re-scaled integers: each bin moves by up to half the new FACTOR
    assert back.hs() == pytest.approx(s.hs(), rel=5e-4)


names = st.text(alphabet="abcdefghijklmnopqrstuvwxyz_0123456789", max_size=10)


@st.composite
def spectral_series(draw: st.DrawFn) -> SeaStateSeries:
    nt = draw(st.integers(1, 3))
    nf = draw(st.integers(2, 8))
    nd = draw(st.integers(2, 10))
    f0 = draw(st.floats(0.02, 0.2))
    steps = draw(hnp.arrays(np.float64, nf - 1, elements=st.floats(1e-3, 0.1)))
    freq = f0 + np.concatenate([[0.0], np.cumsum(steps)])
    half_deg = draw(st.lists(st.integers(0, 719), min_size=nd, max_size=nd, unique=True))
    direction = np.deg2rad(np.sort(half_deg) * 0.5)
    unit = draw(hnp.arrays(np.float64, (nt, nf, nd), elements=st.floats(0.0, 1.0)))
    scale = 10.0 ** draw(hnp.arrays(np.int64, (nt, 1, 1), elements=st.integers(-6, 3)))
    gaps = draw(st.lists(st.integers(1, 10**7), min_size=nt, max_size=nt))
    times = np.datetime64("2024-01-01T00:00:00", "ns") + np.cumsum(gaps).astype("timedelta64[s]")
    geo = draw(st.booleans())
    loc = Location(
        name=draw(names),
        latitude_deg=draw(st.floats(-90, 90)) if geo else None,
        longitude_deg=draw(st.floats(-180, 360)) if geo else None,
    )
    spectra = DirectionalSpectrum(2 * np.pi * freq, direction, unit * scale)
    return SeaStateSeries.from_spectra(times, spectra, name="random", location=loc)


@settings(max_examples=60, deadline=None)
@given(series=spectral_series())
def test_round_trip_within_print_precision(
    series: SeaStateSeries, tmp_path_factory: pytest.TempPathFactory
) -> None:
    path = tmp_path_factory.mktemp("rt") / "rt.spec"
    write_swan_spec(series, path)
    back = read_swan_spec(path)
    np.testing.assert_array_equal(back.times, series.times)
    assert back.location.name == (series.location.name or "rt")
    for attr in ("latitude_deg", "longitude_deg"):
        a, b = getattr(series.location, attr), getattr(back.location, attr)
        assert (a is None and b is None) or b == pytest.approx(a, abs=1e-6)
    for a, b in zip(series.steps, back.steps, strict=True):
        assert isinstance(a, DirectionalSpectrum) and isinstance(b, DirectionalSpectrum)
        np.testing.assert_allclose(b.omega, a.omega, rtol=0, atol=2 * np.pi * 5e-9)
        np.testing.assert_allclose(b.direction, a.direction, rtol=0, atol=1e-6)
        # each entry is exact to half the FACTOR (1.01e-4 of the step's peak)
        ea, eb = a.per_hz_per_degree()[2], b.per_hz_per_degree()[2]
        tol = 0.5 * 1.01e-4 * ea.max() * (1 + 1e-7)
        assert np.all(np.abs(eb - ea) <= tol)


# -- errors -----------------------------------------------------------------------------
def _edit(src: Path, dst: Path, old: str, new: str, count: int = 1) -> Path:
    text = src.read_text()
    assert old in text
    dst.write_text(text.replace(old, new, count))
    return dst


def test_truncated_file(ws_file: Path, tmp_path: Path) -> None:
    lines = ws_file.read_text().splitlines()
    path = tmp_path / "cut.spec"
    path.write_text("\n".join(lines[:-5]) + "\n")
    with pytest.raises(InputError, match="file ends") as info:
        read_swan_spec(path)
    assert info.value.field == "FACTOR" and info.value.source == str(path)
    path.write_text("\n".join(lines[:20]) + "\n")  # inside the frequency list
    with pytest.raises(InputError, match="file ends") as info:
        read_swan_spec(path)
    assert info.value.field == "AFREQ"


def test_wrong_number_of_values_in_a_row(ws_file: Path, tmp_path: Path) -> None:
    lines = ws_file.read_text().splitlines()
    k = lines.index("FACTOR") + 4
    lines[k] = lines[k] + "    0"
    path = tmp_path / "row.spec"
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(InputError, match=f"line {k + 1}: 25 values in row 3") as info:
        read_swan_spec(path)
    assert info.value.field == "FACTOR"


def test_wrong_number_of_values_in_a_1d_row(tmp_path: Path) -> None:
    path = tmp_path / "one.sp1"
    write_swan_1d(path)
    lines = path.read_text().splitlines()
    k = lines.index("LOCATION     1") + 10
    lines[k] = lines[k][:12]
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(InputError, match="1 values in row 10") as info:
        read_swan_spec(path, location=0)
    assert info.value.field == "LOCATION"


def test_unknown_quantity(ws_file: Path, tmp_path: Path) -> None:
    path = _edit(ws_file, tmp_path / "q.spec", "VaDens  ", "AcDens  ")
    with pytest.raises(InputError, match="unknown quantity 'AcDens'") as info:
        read_swan_spec(path)
    assert info.value.field == "QUANT"
    path = _edit(ws_file, tmp_path / "u.spec", "m2/Hz/degr   ", "m2/Hz/rad    ")
    with pytest.raises(InputError, match="unit 'm2/Hz/rad'") as info:
        read_swan_spec(path)
    assert info.value.field == "QUANT"


def test_non_increasing_frequencies(ws_file: Path, tmp_path: Path) -> None:
    path = _edit(ws_file, tmp_path / "f.spec", "    0.04235\n", "    0.03700\n")
    with pytest.raises(
        InputError, match=re.escape("increasing: 0.037 Hz follows 0.0385 Hz")
    ) as info:
        read_swan_spec(path)
    assert info.value.field == "AFREQ"


def test_negative_density(ws_file: Path, tmp_path: Path) -> None:
    lines = ws_file.read_text().splitlines()
    k = lines.index("FACTOR") + 3
    lines[k] = "   -1" + lines[k][5:]
    path = tmp_path / "neg.spec"
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(InputError, match=f"line {k + 1}: negative") as info:
        read_swan_spec(path)
    assert info.value.field == "FACTOR"


def test_other_errors(ws_file: Path, tmp_path: Path) -> None:
    path = _edit(ws_file, tmp_path / "v.spec", "SWAN   1", "SWAN   2")
    with pytest.raises(InputError, match="version") as info:
        read_swan_spec(path)
    assert info.value.field == "SWAN"
    path = _edit(ws_file, tmp_path / "t.spec", "20240301.030000", "20240301.000000")
    with pytest.raises(InputError, match="is not after") as info:
        read_swan_spec(path)
    assert info.value.field == "date and time"
    path = _edit(ws_file, tmp_path / "d.spec", "    15.0000\n", "   360.0000\n")
    with pytest.raises(InputError, match="duplicate directions") as info:
        read_swan_spec(path)
    assert info.value.field == "NDIR"
    path = _edit(ws_file, tmp_path / "k.spec", "FACTOR", "FACTRO")
    with pytest.raises(InputError, match="expected FACTOR, ZERO or NODATA") as info:
        read_swan_spec(path)
    assert info.value.field == "FACTOR"
    (tmp_path / "x.spec").write_text("hello\n")
    with pytest.raises(InputError, match="not a SWAN spectral file"):
        read_swan_spec(tmp_path / "x.spec")
    with pytest.raises(InputError, match="cannot read"):
        read_swan_spec(tmp_path / "missing.spec")

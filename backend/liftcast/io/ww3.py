"""WAVEWATCH III point-spectrum NetCDF (``ww3_ounp`` output) reader and writer.

WW3 writes, per output point (``station``) and time, the variance density
``efth(time, station, frequency, direction)`` in **m² s rad⁻¹** — per Hz of
``frequency`` [s⁻¹] and per radian of ``direction`` — with ``direction`` in degrees,
nautical, the direction the waves travel **to** (``standard_name =
sea_surface_wave_to_direction``); the direction axis usually starts at 90° and runs
backwards. ``longitude``/``latitude`` are (time, station), ``station_name`` is a
character array (station, string16) and ``time`` is in days since 1990-01-01.

The reader turns this into Liftcast's conventions (``docs/conventions.md``): ω
[rad/s], coming-from direction [rad] in [0, 2π) increasing, density per rad/s per rad:
``S(ω, θ_from) = E(f, θ_to) / 2π`` with ``θ_from = θ_to + 180°``. It reads the
convention from the variables' attributes rather than assuming it, so files of tools
that keep the WW3 names but store coming-from directions or per-degree densities
(e.g. wavespectra's own NetCDF, ``freq``/``dir``/``site``/``lon``/``lat``) are read
correctly too; missing attributes fall back to the WW3 convention, with a warning.

wavespectra's ``read_ww3`` does the same conversion (to per degree) but assumes the
convention instead of reading it; the tests use it as an independent check.
"""

from __future__ import annotations

import logging
from collections.abc import Hashable
from pathlib import Path
from typing import Any, Literal

import numpy as np
import xarray as xr

from liftcast.core.seastate import Location, SeaStateSeries
from liftcast.core.spectrum2d import DirectionalSpectrum
from liftcast.errors import InputError

LOG = logging.getLogger(__name__)

TWO_PI = 2.0 * np.pi
_ALIASES = {
    "frequency": ("frequency", "freq"),
    "direction": ("direction", "dir"),
    "station": ("station", "site"),
    "longitude": ("longitude", "lon"),
    "latitude": ("latitude", "lat"),
    "efth": ("efth",),
    "time": ("time",),
}
_WW3_REFERENCE = "days since 1990-01-01 00:00:00"


def _find(ds: xr.Dataset, key: str) -> Hashable | None:
    for name in _ALIASES[key]:
        if name in ds.variables or name in ds.dims:
            return name
    return None


def _attr_text(var: xr.DataArray) -> str:
    parts = [str(var.attrs.get(k, "")) for k in ("standard_name", "long_name", "units")]
    return " ".join(" ".join(parts).lower().replace("_", " ").replace("-", " ").split())


def _direction_is_going_to(var: xr.DataArray, src: str, *, per_radian: bool) -> bool:
    text = _attr_text(var)
    if "from direction" in text or "coming from" in text:
        return False
    if "to direction" in text or "going to" in text or "towards" in text:
        return True
    # Undeclared: WW3 (per radian) is going-to; a per-degree density is wavespectra's
    # own NetCDF layout, which is coming-from.
    LOG.warning(
        "%s: direction convention not declared; assuming %s",
        src,
        "WW3's going-to" if per_radian else "coming-from (per-degree density, wavespectra)",
    )
    return per_radian


def _density_per_radian(var: xr.DataArray, src: str) -> bool:
    units = str(var.attrs.get("units", "")).lower().replace("^", "").replace(".", " ")
    if "rad" in units:
        return True
    if "deg" in units:
        return False
    LOG.warning("%s: efth units %r not recognised; assuming WW3's m2 s rad-1", src, units)
    return True


def _frequency_factor(var: xr.DataArray, src: str) -> float:
    """Multiplier that turns the frequency coordinate into rad/s."""
    units = str(var.attrs.get("units", "")).lower().replace(" ", "")
    if units in ("", "s-1", "s^-1", "1/s", "hz", "s**-1"):
        if not units:
            LOG.warning("%s: frequency units missing; assuming Hz", src)
        return TWO_PI
    if "rad" in units:
        return 1.0
    raise InputError("frequency", f"unknown frequency units {units!r}", source=src)


def _direction_in_degrees(var: xr.DataArray, src: str) -> bool:
    units = str(var.attrs.get("units", "degree")).lower()
    if "rad" in units:
        return False
    if "deg" in units or units == "":
        return True
    raise InputError("direction", f"unknown direction units {units!r}", source=src)


def _station_names(ds: xr.Dataset, n: int) -> list[str]:
    if "station_name" not in ds.variables:
        return [str(i) for i in range(n)]
    raw = np.asarray(ds["station_name"].values)
    if raw.dtype.kind == "S" and raw.ndim == 2:
        raw = np.array([b"".join(r) for r in raw])
    names = [
        (r.decode("utf-8", "replace") if isinstance(r, bytes) else str(r)).strip("\x00 ").strip()
        for r in np.ravel(raw)
    ]
    return names if len(names) == n else [str(i) for i in range(n)]


def list_stations(path: str | Path) -> list[str]:
    """Names of the output points in a WW3 spectral file (index as text if unnamed)."""
    with _open(path) as ds:
        st = _find(ds, "station")
        n = ds.sizes[st] if st is not None and st in ds.dims else 1
        return _station_names(ds, n)


def _open(path: str | Path) -> xr.Dataset:
    src = str(path)
    try:
        return xr.open_dataset(path, decode_times=True)
    except (OSError, ValueError) as exc:
        raise InputError("$", f"cannot open as NetCDF: {exc}", source=src) from None


def read_ww3(
    path: str | Path,
    *,
    station: int | str | None = None,
    name: str | None = None,
    direction_convention: Literal["auto", "going_to", "coming_from"] = "auto",
) -> SeaStateSeries:
    """Read one output point of a WAVEWATCH III spectral NetCDF file.

    Parameters
    ----------
    path : the ``ww3.*_spec.nc`` file.
    station : index (0-based) or name of the output point; required when the file
        holds more than one.
    name : name of the series (default: the station name).
    direction_convention : ``"auto"`` reads it from the ``direction`` attributes
        (``sea_surface_wave_to_direction`` / ``..._from_direction``); if they say
        nothing, going-to for a per-radian density (WW3) and coming-from for a
        per-degree one (wavespectra). ``"going_to"``/``"coming_from"`` override.

    Returns
    -------
    SeaStateSeries of spectral steps: ω [rad/s], nautical coming-from directions [rad]
    sorted in [0, 2π), density [m² s/rad²]; location from longitude/latitude (first
    time) and ``dpt`` (depth), if present.

    Raises
    ------
    liftcast.errors.InputError
        Missing variables, non-monotonic or duplicate grids, negative or non-finite
        densities, unknown units, ambiguous station.
    """
    src = str(path)
    if direction_convention not in ("auto", "going_to", "coming_from"):
        raise InputError(
            "direction_convention",
            f"must be 'auto', 'going_to' or 'coming_from', got {direction_convention!r}",
        )
    with _open(path) as ds:
        return _read(ds, src, station, name, direction_convention)


def _read(
    ds: xr.Dataset,
    src: str,
    station: int | str | None,
    name: str | None,
    direction_convention: str,
) -> SeaStateSeries:
    keys = {k: _find(ds, k) for k in _ALIASES}
    for k in ("efth", "frequency", "direction", "time"):
        if keys[k] is None:
            raise InputError(k, "variable not found (not a WW3 spectral file?)", source=src)
    efth = ds[keys["efth"]]
    f_name, d_name, t_name, s_name = (
        keys["frequency"],
        keys["direction"],
        keys["time"],
        keys["station"],
    )
    if s_name is not None and s_name in efth.dims:
        n_st = ds.sizes[s_name]
        names = _station_names(ds, n_st)
        if station is None:
            if n_st != 1:
                raise InputError(
                    "station",
                    f"the file holds {n_st} stations ({', '.join(names[:10])}"
                    f"{', ...' if n_st > 10 else ''}); choose one",
                    source=src,
                )
            idx = 0
        elif isinstance(station, str):
            if station not in names:
                raise InputError("station", f"no station named {station!r}", source=src)
            idx = names.index(station)
        else:
            if not 0 <= int(station) < n_st:
                raise InputError(
                    "station", f"index {station} out of range 0..{n_st - 1}", source=src
                )
            idx = int(station)
        efth = efth.isel({s_name: idx})
        station_label = names[idx]
    else:
        idx, station_label = 0, ""
    extra = [d for d in efth.dims if d not in (t_name, f_name, d_name)]
    if extra:
        raise InputError("efth", f"unexpected dimensions {extra}", source=src)
    if t_name not in efth.dims:
        efth = efth.expand_dims({t_name: ds[t_name].values})
    efth = efth.transpose(t_name, f_name, d_name)

    times = np.asarray(ds[t_name].values)
    if times.dtype.kind != "M":
        raise InputError(
            "time",
            f"could not decode times to UTC dates (calendar {ds[t_name].attrs!r})",
            source=src,
        )
    times = times.astype("datetime64[ns]").reshape(-1)
    if np.any(np.diff(times) <= np.timedelta64(0, "ns")):
        raise InputError("time", "times must be strictly increasing", source=src)

    to_omega = _frequency_factor(ds[f_name], src)
    freq = np.asarray(ds[f_name].values, dtype=float) * to_omega
    if freq.ndim != 1 or freq.size < 2 or not np.all(np.isfinite(freq)) or np.any(freq < 0):
        raise InputError("frequency", "must be a 1-D grid of >= 2 finite frequencies", source=src)
    if np.any(np.diff(freq) <= 0):
        raise InputError("frequency", "must be strictly increasing", source=src)

    dvar = ds[d_name]
    dirs = np.asarray(dvar.values, dtype=float)
    if not np.all(np.isfinite(dirs)):
        raise InputError("direction", "contains non-finite values", source=src)
    dirs_deg = dirs if _direction_in_degrees(dvar, src) else np.rad2deg(dirs)
    per_rad = _density_per_radian(efth, src)
    if direction_convention == "auto":
        going_to = _direction_is_going_to(dvar, src, per_radian=per_rad)
    else:
        going_to = direction_convention == "going_to"
    from_deg = np.mod(dirs_deg + (180.0 if going_to else 0.0), 360.0)
    order = np.argsort(from_deg, kind="stable")
    from_sorted = from_deg[order]
    if np.any(np.diff(from_sorted) <= 1e-9):
        raise InputError("direction", "duplicate directions", source=src)

    dens = np.asarray(efth.values, dtype=float)[..., order]
    if not np.all(np.isfinite(dens)):
        bad = np.flatnonzero(~np.all(np.isfinite(dens), axis=(1, 2)))
        raise InputError(
            "efth",
            f"missing or non-finite values at {bad.size} time(s), first {times[bad[0]]}"
            + (f" (station {station_label})" if station_label else ""),
            source=src,
        )
    scale = np.max(np.abs(dens)) if dens.size else 0.0
    if np.any(dens < -1e-6 * scale):
        raise InputError("efth", "negative spectral density", source=src)
    dens = np.maximum(dens, 0.0)
    # E(f, θ) per Hz -> per rad/s: / 2π (when the axis was Hz); per degree -> per rad.
    if to_omega != 1.0:
        dens = dens / TWO_PI
    if not per_rad:
        dens = dens * (180.0 / np.pi)
    spectra = DirectionalSpectrum(freq, np.deg2rad(from_sorted), dens)

    loc = _location(ds, keys, idx, station_label, src)
    return SeaStateSeries.from_spectra(
        times,
        spectra,
        name=name if name is not None else station_label,
        source=f"WAVEWATCH III spectral NetCDF {Path(src).name}",
        location=loc,
    )


def _first_value(
    ds: xr.Dataset, var: Hashable | None, s_name: Hashable | None, idx: int
) -> float | None:
    if var is None or var not in ds.variables:
        return None
    v = ds[var]
    if s_name is not None and s_name in v.dims:
        v = v.isel({s_name: idx})
    vals = np.asarray(v.values, dtype=float).reshape(-1)
    vals = vals[np.isfinite(vals)]
    # Coordinates are float32 in WW3 files: drop the float32 noise (-6.0999999 -> -6.1).
    return float(f"{vals[0]:.7g}") if vals.size else None


def _location(ds: xr.Dataset, keys: dict[str, Any], idx: int, label: str, src: str) -> Location:
    s_name = keys["station"]
    lon = _first_value(ds, keys["longitude"], s_name, idx)
    lat = _first_value(ds, keys["latitude"], s_name, idx)
    depth = _first_value(ds, "dpt", s_name, idx)
    if lat is not None and not -90 <= lat <= 90:
        LOG.warning("%s: latitude %r out of range; ignored", src, lat)
        lat = None
    if lon is not None and not -180 <= lon <= 360:
        LOG.warning("%s: longitude %r out of range; ignored", src, lon)
        lon = None
    if depth is not None and not depth > 0:
        depth = None
    return Location(name=label, latitude_deg=lat, longitude_deg=lon, water_depth_m=depth)


def write_ww3(
    series: SeaStateSeries,
    path: str | Path,
    *,
    station_name: str | None = None,
    omega: np.ndarray | None = None,
    direction: np.ndarray | None = None,
) -> None:
    """Write a series as a one-station WAVEWATCH III spectral NetCDF file.

    The layout, names and attributes are those of ``ww3_ounp``: ``efth`` (time,
    station, frequency, direction) float32 in m² s rad⁻¹ per Hz, going-to directions
    in degrees, time in days since 1990-01-01, ``longitude``/``latitude`` (time,
    station), ``station_name`` (station, string16).

    Parameters
    ----------
    series : spectral steps on one grid; parametric steps need ``omega`` and
        ``direction`` (the grid to build them on, see ``SeaStateSeries.to_spectra``).
    station_name : default the location's name (max 16 characters are kept).
    omega, direction : [rad/s], [rad coming-from] grid; default the first spectral
        step's grid.
    """
    spec = series.to_spectra(omega, direction)
    f = spec.omega / TWO_PI
    # Going-to directions, per Hz and per radian.
    to_deg = np.mod(np.rad2deg(spec.direction) + 180.0, 360.0)
    efth = spec.density * TWO_PI
    name = (station_name if station_name is not None else series.location.name) or "liftcast"
    chars = np.array([list(name[:16].ljust(16, "\x00").encode("ascii", "replace"))], "u1")
    nt = len(series)
    loc = series.location
    lon = np.full((nt, 1), np.nan if loc.longitude_deg is None else loc.longitude_deg, "f4")
    lat = np.full((nt, 1), np.nan if loc.latitude_deg is None else loc.latitude_deg, "f4")
    f_lo = f - np.concatenate([[0.0], np.diff(f) / 2])
    f_hi = f + np.concatenate([np.diff(f) / 2, [0.0]])
    ds = xr.Dataset(
        {
            "station_name": (("station", "string16"), chars.view("S1")),
            "longitude": (("time", "station"), lon, {"units": "degree_east"}),
            "latitude": (("time", "station"), lat, {"units": "degree_north"}),
            "frequency1": (("frequency",), f_lo.astype("f4"), {"units": "s-1"}),
            "frequency2": (("frequency",), f_hi.astype("f4"), {"units": "s-1"}),
            "efth": (
                ("time", "station", "frequency", "direction"),
                efth[:, None].astype("f4"),
                {
                    "long_name": "sea surface wave directional variance spectral density",
                    "standard_name": "sea_surface_wave_directional_variance_spectral_density",
                    "globwave_name": "directional_variance_spectral_density",
                    "units": "m2 s rad-1",
                },
            ),
        },
        coords={
            "time": ("time", series.times, {"long_name": "julian day (UT)", "axis": "T"}),
            "station": ("station", np.array([1], "i4"), {"long_name": "station id"}),
            "frequency": (
                "frequency",
                f.astype("f4"),
                {
                    "long_name": "frequency of center band",
                    "units": "s-1",
                    "axis": "Y",
                    "standard_name": "sea_surface_wave_frequency",
                },
            ),
            "direction": (
                "direction",
                to_deg.astype("f4"),
                {
                    "long_name": "sea surface wave to direction",
                    "units": "degree",
                    "axis": "Z",
                    "standard_name": "sea_surface_wave_to_direction",
                },
            ),
        },
        attrs={
            "product_name": Path(path).name,
            "source": series.source or "Liftcast",
            "Conventions": "CF-1.6",
            "title": f"WAVEWATCH III point spectra written by Liftcast: {series.name}",
        },
    )
    if loc.water_depth_m is not None:
        ds["dpt"] = (
            ("time", "station"),
            np.full((nt, 1), loc.water_depth_m, "f4"),
            {"units": "m", "long_name": "depth"},
        )
    encoding: dict[str, dict[str, Any]] = {
        "time": {"units": _WW3_REFERENCE, "calendar": "standard", "dtype": "f8"},
        "efth": {"_FillValue": np.float32(9.96921e36)},
    }
    ds.to_netcdf(path, encoding=encoding)

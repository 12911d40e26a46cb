"""Build the shipped demo forecast ``backend/liftcast/data/forecasts/demo.json``.

A synthetic 10-day, 3-hourly (81 steps) forecast for a swell site offshore West Africa,
the setting of the thesis' project (T. Hartmans, TU Delft 2016: long-period swell, 76 m
water depth). Two partitions per step:

- **swell** from the south-south-west (~200°), Tp 12–17 s, narrow cos-2s spreading
  (s = 15) and a peaked JONSWAP (γ = 3): a decaying swell, a lull, then a new, longer
  swell arriving on day 6 whose period falls as it develops (dispersion);
- **wind sea** from the south-west to west (230–260°), Tp 4–7 s, spread 30°: the
  afternoon sea breeze plus two wind events (days 1–2 and 7–8).

Total Hs is mostly 1.0–2.5 m, with one calm window (Hs <= 0.8 m for 39 h, from day 3.75
to day 5.4) and rougher periods either side, so a weather-window search on it has an
answer. The numbers are a smooth
deterministic pattern plus a little seeded noise: running the script again gives the
same file byte for byte.

Usage::

    .venv/bin/python scripts/make_demo_forecast.py [--output PATH] [--check]
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

from liftcast.core.seastate import Location, SeaStateSeries
from liftcast.core.spectra import Partition
from liftcast.io.forecast_json import read_forecast_json, write_forecast_json

ROOT = Path(__file__).resolve().parents[1]
OUTPUT = ROOT / "backend" / "liftcast" / "data" / "forecasts" / "demo.json"
ISSUED = np.datetime64("2024-03-01T00:00", "ns")
N_STEPS = 81  # 10 days, every 3 h, both ends included
STEP = np.timedelta64(3, "h")
SEED = 20160512  # fixed: the file must be reproducible


def _bump(t: np.ndarray, centre: float, width: float) -> np.ndarray:
    """Smooth bump of height 1 centred on ``centre`` [days], half-width ~``width``."""
    return np.exp(-0.5 * ((t - centre) / width) ** 2)


def _ramp(t: np.ndarray, centre: float, width: float) -> np.ndarray:
    """Smooth step from 0 to 1 around ``centre`` [days]."""
    return 0.5 * (1.0 + np.tanh((t - centre) / width))


def build_demo() -> SeaStateSeries:
    """The demo forecast as a :class:`SeaStateSeries`."""
    rng = np.random.default_rng(SEED)
    times = ISSUED + STEP * np.arange(N_STEPS)
    day = np.arange(N_STEPS) * 3.0 / 24.0  # [days] since issue
    hour = (np.arange(N_STEPS) * 3) % 24  # UTC, ~local time in West Africa

    # Swell: old swell decaying to a lull on days 3-5, new swell from day 5.5.
    old = 1.45 * (1.0 - _ramp(day, 3.3, 0.4)) + 0.5
    new = 1.35 * _ramp(day, 5.6, 0.45) * (1.0 - 0.25 * _ramp(day, 8.8, 0.7))
    hs_sw = (old + new) * (1.0 + 0.03 * rng.standard_normal(N_STEPS))
    # Longer periods arrive first: 17 s at the front of the new swell falling to 13 s.
    tp_new = 17.0 - 3.5 * _ramp(day, 7.5, 1.0)
    w_new = new / (old + new)
    tp_sw = (1.0 - w_new) * (13.0 - 0.6 * day / 10.0) + w_new * tp_new
    dir_sw = 200.0 - 6.0 * w_new + 2.0 * rng.standard_normal(N_STEPS)

    # Wind sea: afternoon sea breeze (peaks ~15 h) plus two wind events.
    breeze = np.clip(np.sin(2.0 * np.pi * (hour - 9.0) / 24.0), 0.0, None)
    events = 1.0 * _bump(day, 1.5, 0.35) + 1.25 * _bump(day, 7.6, 0.4)
    hs_ws = 0.22 + 0.18 * breeze * (1.0 - 0.5 * _bump(day, 4.0, 0.9)) + events
    hs_ws = hs_ws * (1.0 + 0.04 * rng.standard_normal(N_STEPS))
    tp_ws = 3.2 + 2.6 * np.sqrt(hs_ws)  # fetch-limited: period grows with height
    dir_ws = 245.0 - 12.0 * breeze + 10.0 * (events > 0.3) + 3.0 * rng.standard_normal(N_STEPS)

    steps = []
    for k in range(N_STEPS):
        swell = Partition(
            hs=round(float(hs_sw[k]), 3),
            tp=round(float(tp_sw[k]), 2),
            direction_from=math.radians(round(float(dir_sw[k]) % 360.0, 1)),
            spreading_kind="cos2s",
            spreading=15.0,
            spectrum="jonswap",
            gamma=3.0,
            label="swell",
        )
        wind = Partition(
            hs=round(float(hs_ws[k]), 3),
            tp=round(float(tp_ws[k]), 2),
            direction_from=math.radians(round(float(dir_ws[k]) % 360.0, 1)),
            spreading_kind="spread",
            spreading=math.radians(30.0),
            spectrum="jonswap",
            gamma=None,
            label="wind sea",
        )
        steps.append((swell, wind))
    return SeaStateSeries(
        times=times,
        steps=tuple(steps),
        name="Demo West Africa swell site",
        source="synthetic demo forecast (scripts/make_demo_forecast.py)",
        location=Location(
            name="Demo field, offshore West Africa",
            latitude_deg=-6.0,
            longitude_deg=11.5,
            water_depth_m=76.0,
        ),
        issued=ISSUED,
    )


def calm_windows(series: SeaStateSeries, hs_max: float) -> list[tuple[int, int]]:
    """Runs of consecutive steps ``(first, last)`` with total Hs <= ``hs_max``."""
    ok = series.hs() <= hs_max
    runs, start = [], None
    for i, flag in enumerate(ok):
        if flag and start is None:
            start = i
        if not flag and start is not None:
            runs.append((start, i - 1))
            start = None
    if start is not None:
        runs.append((start, len(ok) - 1))
    return runs


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", type=Path, default=OUTPUT)
    parser.add_argument("--check", action="store_true", help="only compare with the existing file")
    args = parser.parse_args(argv)
    series = build_demo()
    if args.check:
        shipped = read_forecast_json(args.output)
        same = np.array_equal(shipped.hs(), series.hs()) and shipped.steps == series.steps
        print("demo forecast is up to date" if same else "demo forecast differs: rebuild it")
        return 0 if same else 1
    args.output.parent.mkdir(parents=True, exist_ok=True)
    write_forecast_json(series, args.output)
    hs = series.hs()
    print(f"wrote {args.output}: {len(series)} steps, Hs {hs.min():.2f}-{hs.max():.2f} m")
    for first, last in calm_windows(series, 0.8):
        hours = (last - first + 1) * 3
        print(f"  Hs <= 0.8 m from {series.times[first]} for {hours} h")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""``liftcast rao`` and ``liftcast modes``: solve a stage model from the command line.

::

    liftcast rao stage.json --hydro thialf=thialf.nc --response topsides.heave \\
        --omega 0.1:2.0:0.05 --beta-deg 150,180 [--json]
    liftcast modes stage.json --hydro thialf=thialf.nc [--json]

Hydrodynamic files: Capytaine NetCDF (``.nc``) or Liftcast's archive (``.npz``).
Motion RAOs of prescribed bodies (``--motion NAME=FILE``): Liftcast RAO CSV (``.csv``),
OrcaFlex YAML (``.yml``/``.yaml``) or a JSON table as in the stage-model format.
Readers are imported only when needed.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Annotated, Any, NoReturn

import numpy as np
import typer


class CliInputError(ValueError):
    """A malformed command-line value; the message starts with the option."""


def _fail(message: str, *, code: int = 1) -> NoReturn:
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(code)


def parse_values(text: str, option: str) -> np.ndarray:
    """Numbers from ``"0.2,0.5,1"`` and/or inclusive ranges ``"0.1:2.0:0.05"``."""
    out: list[float] = []
    for part in (p.strip() for p in text.split(",")):
        if not part:
            continue
        bits = part.split(":")
        try:
            nums = [float(b) for b in bits]
        except ValueError:
            raise CliInputError(f"{option}: {part!r} is not a number or start:stop:step") from None
        if len(nums) == 1:
            out.append(nums[0])
        elif len(nums) == 3 and nums[2] > 0 and nums[1] >= nums[0]:
            count = math.floor((nums[1] - nums[0]) / nums[2] + 1e-9) + 1
            out.extend(nums[0] + nums[2] * np.arange(count))
        else:
            raise CliInputError(f"{option}: range {part!r} must be start:stop:step with "
                                "step > 0 and stop >= start")
    if not out or not all(math.isfinite(v) for v in out):
        raise CliInputError(f"{option}: needs at least one finite value")
    return np.array(out)


def _pairs(items: list[str], option: str) -> dict[str, Path]:
    out: dict[str, Path] = {}
    for item in items:
        name, sep, path = item.partition("=")
        if not sep or not name or not path:
            raise CliInputError(f"{option}: expected NAME=FILE, got {item!r}")
        out[name] = Path(path)
    return out


def load_hydro(path: Path) -> Any:
    """A HydroDatabase from a Capytaine NetCDF (``.nc``) or Liftcast ``.npz`` file."""
    suffix = path.suffix.lower()
    if suffix == ".nc":
        from liftcast.io.capytaine_nc import read_capytaine_nc

        return read_capytaine_nc(path)
    if suffix == ".npz":
        from liftcast.io.hydro_npz import read_hydro_npz

        return read_hydro_npz(path)
    raise CliInputError(f"--hydro: unsupported file type {path.name!r} (use .nc or .npz)")


def load_motion(path: Path, *, wamit_ulen: float = 1.0) -> Any:
    """A DisplacementRAO from ``.csv`` (Liftcast RAO CSV), ``.yml`` (OrcaFlex), ``.json``
    or ``.4`` (WAMIT motions, non-dimensionalised with ``wamit_ulen`` [m])."""
    suffix = path.suffix.lower()
    if suffix == ".4":
        from liftcast.io.wamit import read_wamit_4

        return read_wamit_4(path, ulen=wamit_ulen)
    if suffix == ".csv":
        from liftcast.io.rao_csv import read_rao_csv

        return read_rao_csv(path)
    if suffix in (".yml", ".yaml"):
        from liftcast.io.orcaflex_yaml import read_orcaflex_yaml

        return read_orcaflex_yaml(path)
    if suffix == ".json":
        from liftcast.io.model_json import rao_from_table

        return rao_from_table(json.loads(path.read_text(encoding="utf-8")), path.name)
    raise CliInputError(
        f"--motion: unsupported file type {path.name!r} (use .csv, .yml, .json, .4)")


def _inputs(model_path: Path, hydro: list[str], motion: list[str], *,
            wamit_ulen: float = 1.0) -> tuple[Any, dict, dict]:
    from liftcast.io.model_json import read_model_json

    if not wamit_ulen > 0:
        raise CliInputError(f"--wamit-ulen: must be > 0 m, got {wamit_ulen!r}")
    model = read_model_json(model_path)
    dbs = {name: load_hydro(p) for name, p in _pairs(hydro, "--hydro").items()}
    raos = {name: load_motion(p, wamit_ulen=wamit_ulen)
            for name, p in _pairs(motion, "--motion").items()}
    return model, dbs, raos


_ModelArg = Annotated[Path, typer.Argument(help="Stage model JSON file.", exists=False)]
_HydroOpt = Annotated[list[str], typer.Option(
    "--hydro", help="Hydrodynamic database NAME=FILE (.nc Capytaine, .npz); repeatable.")]
_MotionOpt = Annotated[list[str], typer.Option(
    "--motion", help="Motion RAO of a prescribed body NAME=FILE (.csv Liftcast RAO CSV, "
    ".yml OrcaFlex vessel type, .json, .4 WAMIT motions); repeatable.")]


def rao(
    model_path: _ModelArg,
    hydro: _HydroOpt = [],  # noqa: B006 - typer reads the default, never mutates it
    motion: _MotionOpt = [],  # noqa: B006
    response: Annotated[list[str], typer.Option(
        "--response", help="Response name (repeatable); default all the model's.")] = [],  # noqa: B006
    omega: Annotated[str | None, typer.Option(
        "--omega", help="Frequencies [rad/s]: '0.2,0.5' or '0.1:2.0:0.05'.")] = None,
    beta_deg: Annotated[str | None, typer.Option(
        "--beta-deg", help="Wave directions [deg], travelling-to, counter-clockwise from "
        "the bow (180 = head seas).")] = None,
    wamit_ulen: Annotated[float, typer.Option(
        "--wamit-ulen", help="WAMIT ULEN [m] of .4 motion files (rotations are ξ̄/ULEN).")] = 1.0,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON.")] = False,
) -> None:
    """Complex RAOs of a stage model: amplitude and phase (deg, lead on the crest at the
    global origin) per frequency and heading."""
    from liftcast.core.solver import solve_rao

    try:
        w = None if omega is None else parse_values(omega, "--omega")
        b = None if beta_deg is None else np.deg2rad(parse_values(beta_deg, "--beta-deg"))
        model, dbs, raos = _inputs(model_path, hydro, motion, wamit_ulen=wamit_ulen)
        result = solve_rao(model, dbs, omega=w, beta=b, motions=raos,
                           responses=response or None)
    except (ValueError, OSError, KeyError) as exc:
        _fail(str(exc))
    amp, ph = result.amplitude(), np.rad2deg(result.phase())
    beta_out = np.rad2deg(result.beta)
    if as_json:
        doc = {
            "model": model.name,
            "omega_rad_s": result.omega.tolist(),
            "beta_deg": beta_out.tolist(),
            "phase_convention": "exp(+i omega t), lead on the wave crest at the global origin",
            "responses": [
                {"name": name, "unit": f"{unit} per m wave amplitude",
                 "static": float(result.static[j]),
                 "amplitude": amp[:, :, j].tolist(), "phase_deg": ph[:, :, j].tolist()}
                for j, (name, unit) in enumerate(zip(result.names, result.units, strict=True))
            ],
        }
        typer.echo(json.dumps(doc, indent=2))
        return
    typer.echo(f"stage {model.name!r}: {len(result.names)} responses, {result.omega.size} "
               f"frequencies, {result.beta.size} headings (phase: lead on the crest at the "
               "global origin, exp(+iωt))")
    for j, (name, unit) in enumerate(zip(result.names, result.units, strict=True)):
        for k, bd in enumerate(beta_out):
            typer.echo(f"\n{name} [{unit}/m]  beta = {bd:.1f} deg")
            typer.echo(f"{'omega_rad_s':>12} {'period_s':>10} {'amplitude':>14} {'phase_deg':>10}")
            for i, wi in enumerate(result.omega):
                typer.echo(f"{wi:12.4f} {2 * np.pi / wi:10.3f} {amp[i, k, j]:14.6g} "
                           f"{ph[i, k, j]:10.2f}")


def modes(
    model_path: _ModelArg,
    hydro: _HydroOpt = [],  # noqa: B006
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON.")] = False,
) -> None:
    """Natural frequencies, periods, damping ratios and mode shapes (prescribed bodies
    held still; added mass iterated to each mode's frequency)."""
    from liftcast.core.modes import natural_modes

    try:
        model, dbs, _raos = _inputs(model_path, hydro, [])
        result = natural_modes(model, dbs)
    except (ValueError, OSError, KeyError) as exc:
        _fail(str(exc))
    period = result.period
    if as_json:
        doc = {
            "model": model.name,
            "dofs": list(result.dof_labels),
            "modes": [
                {"omega_rad_s": float(result.omega[i]),
                 "period_s": None if not np.isfinite(period[i]) else float(period[i]),
                 "damping_ratio": (None if not np.isfinite(result.damping_ratio[i])
                                   else float(result.damping_ratio[i])),
                 "converged": bool(result.converged[i]),
                 "dominant_dof": result.dominant_dof()[i],
                 "shape": result.shapes[i].tolist()}
                for i in range(result.omega.size)
            ],
        }
        typer.echo(json.dumps(doc, indent=2))
        return
    typer.echo(f"stage {model.name!r}: {result.omega.size} modes")
    typer.echo(f"{'mode':>4} {'omega_rad_s':>12} {'period_s':>10} {'damping':>9}  dominant dof")
    for i, dom in enumerate(result.dominant_dof()):
        zeta = result.damping_ratio[i]
        typer.echo(f"{i + 1:4d} {result.omega[i]:12.5f} {period[i]:10.3f} "
                   f"{'-' if not np.isfinite(zeta) else f'{zeta:.4f}':>9}  {dom}")


def register(app: typer.Typer) -> None:
    app.command("rao")(rao)
    app.command("modes")(modes)

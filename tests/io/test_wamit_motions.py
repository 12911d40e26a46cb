"""WAMIT ``.4`` motion RAOs (WAMIT User Manual v7, numeric output: ξ̄ = ξ / (A / L^r)).

Translations are per metre of wave amplitude, rotations ``ξ̄ / ULEN`` per metre; phases,
``exp(+iωt)`` and headings (propagation, counter-clockwise from x) are Liftcast's.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from liftcast.core.conventions import wavenumber
from liftcast.core.hydro_checks import HydroCheckError
from liftcast.core.rao import DisplacementRAO
from liftcast.io.wamit import WamitFormatError, read_wamit_4, write_wamit_4

G = 9.80665


def write(path: Path, lines: list[str]) -> Path:
    path.write_text("\n".join(lines) + "\n")
    return path


def long_wave_lines(per: float, ulen: float, beta: float, *, heave: float = 1.0) -> list[str]:
    """A free-floating body in waves much longer than itself: heave follows the surface,
    pitch the wave slope ``k A`` (head seas: the bow rises on the front face, so pitch
    is -i k in exp(+iωt) for β = 180°, +i k for following seas)."""
    k = (2 * np.pi / per) ** 2 / G
    pitch = -1j * k * ulen if beta == 180.0 else 1j * k * ulen
    rows = [(3, complex(heave, 0.0)), (5, pitch)]
    return [f"{per} {beta} {i} {abs(x)} {np.degrees(np.angle(x))} {x.real} {x.imag}"
            for i, x in rows]


def test_hand_written_file_scales_rotations_by_ulen(tmp_path: Path) -> None:
    ulen, per = 4.0, 60.0
    path = write(tmp_path / "run.4", long_wave_lines(per, ulen, 180.0)
                 + long_wave_lines(per, ulen, 0.0) + long_wave_lines(per, ulen, 360.0))
    rao = read_wamit_4(path, ulen=ulen, origin=(1.0, 0.0, -2.0))
    k = wavenumber(2 * np.pi / per, np.inf, G)
    np.testing.assert_allclose(rao.omega, [2 * np.pi / per])
    np.testing.assert_allclose(np.rad2deg(rao.beta), [0.0, 180.0])  # 360 = 0 merged
    assert rao.values[0, 1, 2] == pytest.approx(1.0)
    assert rao.values[0, 1, 4] == pytest.approx(-1j * k)   # [rad/m]: ξ̄ / ULEN
    assert rao.values[0, 0, 4] == pytest.approx(1j * k)
    assert rao.values[0, 0, 0] == 0.0                      # omitted entries are zero
    np.testing.assert_allclose(rao.origin, [1.0, 0.0, -2.0])
    assert rao.provenance["format"] == "wamit-4"


def test_second_body_of_a_multibody_run(tmp_path: Path) -> None:
    lines = long_wave_lines(80.0, 1.0, 180.0)
    second = [" ".join([ln.split()[0], ln.split()[1], str(int(ln.split()[2]) + 6),
                        *ln.split()[3:]]) for ln in lines]
    path = write(tmp_path / "two.4", lines + [ln.replace(" 1.0 0.0 1.0 0.0", " 0.5 0.0 0.5 0.0")
                                              for ln in second])
    assert read_wamit_4(path, body=1).values[0, 0, 2] == pytest.approx(0.5)
    with pytest.raises(WamitFormatError, match=r"body 2 out of range 0\.\.1"):
        read_wamit_4(path, body=2)


def test_upside_down_long_wave_heave_is_refused(tmp_path: Path) -> None:
    """Heave -1 m/m in 60 s waves: the body sinks as the crest passes (a z axis pointing
    down, or a conjugated phase); the import checks refuse it, naming the field."""
    path = write(tmp_path / "bad.4", long_wave_lines(60.0, 1.0, 180.0, heave=-1.0))
    with pytest.raises(HydroCheckError, match=r"values\[heave\]"):
        read_wamit_4(path)
    assert read_wamit_4(path, checks="off").values[0, 0, 2] == pytest.approx(-1.0)


def test_malformed_line_is_named(tmp_path: Path) -> None:
    path = write(tmp_path / "m.4", [*long_wave_lines(60.0, 1.0, 180.0), "60.0 180.0 3 1.0"])
    with pytest.raises(WamitFormatError, match=r"m\.4:3: 4 columns"):
        read_wamit_4(path)


@settings(max_examples=30, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    re=arrays(np.float64, (4, 3, 6), elements=st.floats(-3.0, 3.0)),
    im=arrays(np.float64, (4, 3, 6), elements=st.floats(-3.0, 3.0)),
    ulen=st.floats(0.5, 50.0),
    iperout=st.sampled_from([1, 2, 3]),
)
def test_round_trip_within_print_precision(tmp_path: Path, re: np.ndarray, im: np.ndarray,
                                           ulen: float, iperout: int) -> None:
    rao = DisplacementRAO(omega=np.array([0.3, 0.6, 0.9, 1.4]),
                          beta=np.deg2rad([0.0, 90.0, 225.0]), values=re + 1j * im)
    path = write_wamit_4(rao, tmp_path / "rt.4", ulen=ulen, iperout=iperout)
    back = read_wamit_4(path, ulen=ulen, iperout=iperout, checks="off")
    np.testing.assert_allclose(back.omega, rao.omega, rtol=1e-6)
    np.testing.assert_allclose(back.beta, rao.beta, atol=1e-8)
    # 6 decimals in E format: each of Re, Im to 5e-7 of its own magnitude.
    np.testing.assert_allclose(back.values, rao.values, rtol=1e-6, atol=1e-12)


def test_cli_reads_a_4_file_with_its_ulen(tmp_path: Path) -> None:
    from liftcast.cli.solver import CliInputError, _inputs, load_motion

    path = write(tmp_path / "ship.4", long_wave_lines(60.0, 3.0, 180.0))
    rao = load_motion(path, wamit_ulen=3.0)
    np.testing.assert_allclose(rao.values, read_wamit_4(path, ulen=3.0).values)
    with pytest.raises(CliInputError, match="--wamit-ulen: must be > 0 m"):
        _inputs(tmp_path / "model.json", [], [f"ship={path}"], wamit_ulen=0.0)

"""Plausibility: values no real aircraft has are refused or warned about, naming the unit slip.

Expected numbers are worked out here by hand from the documented unit of a bare number
(density slug/ft^3, gravity ft/s^2, angles rad) and the notes' sea-level density
2.377e-3 slug/ft^3 (3.4): e.g. 1.225 / 2.377e-3 = 515.4, 2 rad = 114.6 deg.
"""

from __future__ import annotations

import doctest
from pathlib import Path

import pytest
from typer.testing import CliRunner

from aerotool.cli.app import app
from aerotool.model import plausibility, quoting
from aerotool.model.bundled import bundled_names
from aerotool.model.errors import AircraftFileError
from aerotool.model.loader import load_aircraft
from aerotool.model.plausibility import plausibility_warnings

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures"
VALID = (FIXTURES / "bad" / "duplicate_key.yaml").read_text(encoding="utf-8").replace("  CL0: 0.3   # <- error\n", "")


@pytest.mark.parametrize("name", ["cessna182", "transport"])
def test_bundled_aircraft_are_plausible(name: str) -> None:
    assert name in bundled_names()
    assert plausibility_warnings(load_aircraft(name)) == []


def test_si_fixture_is_plausible() -> None:
    assert plausibility_warnings(load_aircraft(str(FIXTURES / "cessna182_si.yaml"))) == []


def test_bare_si_density_is_refused_with_the_likely_unit() -> None:
    with pytest.raises(AircraftFileError) as info:
        load_aircraft("cessna182", ["environment.density=1.225"])
    message = str(info.value)
    assert "environment.density" in message
    assert "515x sea-level air" in message  # 1.225 / 2.377e-3 = 515.4
    assert "did you mean '1.225 kg/m^3'?" in message


def test_density_with_unit_that_is_too_dense() -> None:
    with pytest.raises(AircraftFileError, match=r"1225 kg/m\^3'? is 1000x sea-level air; nothing flies"):
        load_aircraft("cessna182", ["environment.density=1225 kg/m^3"])  # 1225 x 1.94032e-3 / 2.377e-3 = 1000


def test_the_same_density_in_kg_m3_loads_without_warning() -> None:
    ac = load_aircraft("cessna182", ["environment.density=1.225 kg/m^3"])
    assert ac.atmosphere.density_slug_ft3 == pytest.approx(1.225 * 1.940320e-3, rel=1e-6)  # NIST SP 811
    assert plausibility_warnings(ac) == []


@pytest.mark.parametrize(("assignment", "words"), [
    ("environment.gravity=9.81", ("environment.gravity", "0.3 g", "did you mean '9.81 m/s^2'?")),  # 9.81/32.174
    ("environment.gravity=320", ("environment.gravity", "9.9 g", "32.2 ft/s^2")),
    ("propulsion.thrust_angle=2", ("propulsion.thrust_angle", "115 deg", "did you mean 2 deg")),  # 2 x 57.296
    ("limits.alpha=[-0.1, 2.5]", ("limits.alpha", "143 deg")),  # 2.5 x 57.296 = 143.2
    ("aero.CL_alpha=0.085", ("aero.CL_alpha", "/deg", "4.87 /rad")),  # 0.085 x 57.296 = 4.870
    ("mass.weight=50", ("wing loading", "0.287 lb/ft^2")),  # 50 / 174
    ("geometry.chord=59", ("geometry.chord", "aspect ratio", "0.05")),  # 174 / 59^2 = 0.0500
    ("environment.density=1e-6", ("environment.density", "0.042 % of sea-level air")),  # 1e-6 / 2.377e-3
    ("environment.density=0.005", ("environment.density", "2.1x sea-level air")),  # 0.005 / 2.377e-3 = 2.10
])
def test_warnings(assignment: str, words: tuple[str, ...]) -> None:
    warnings = plausibility_warnings(load_aircraft("cessna182", [assignment]))
    assert len(warnings) == 1, warnings
    for word in words:
        assert word in warnings[0], (word, warnings[0])


@pytest.mark.parametrize(("assignment", "words"), [
    ("propulsion.thrust_angle=4", ("229 deg", "more than half a turn", "did you mean 4 deg")),  # 4 x 57.296
    ("limits.alpha=[-5, 16]", ("-286 deg", "did you mean -5 deg")),
    ("limits.elevator=[-25, 25 deg]", ("-1432 deg",)),  # -25 x 57.296
    ("propulsion.thrust_angle=200 deg", ("'200 deg' is 200 deg",)),
])
def test_angles_beyond_half_a_turn_are_refused(assignment: str, words: tuple[str, ...]) -> None:
    with pytest.raises(AircraftFileError) as info:
        load_aircraft("cessna182", [assignment])
    for word in words:
        assert word in str(info.value), (word, str(info.value))


def test_validate_prints_warnings_and_exits_0(tmp_path: Path) -> None:
    path = tmp_path / "slips.yaml"
    path.write_text(VALID + "environment:\n  gravity: 9.81\n", encoding="utf-8")
    result = CliRunner().invoke(app, ["aircraft", "validate", str(path)])
    assert result.exit_code == 0, result.stderr
    lines = result.stderr.splitlines()
    assert lines[0] == f"aerotool: {path}: valid (Minimal test aircraft)"
    assert lines[1].startswith(f"aerotool: warning: {path}: environment.gravity: '9.81' (read as 9.81 ft/s^2)")
    assert len(lines) == 2


def test_show_prints_warnings_on_stderr_only() -> None:
    result = CliRunner().invoke(app, ["aircraft", "show", "cessna182", "--set", "geometry.chord=59", "--json"])
    assert result.exit_code == 0, result.stderr
    assert result.stderr.startswith("aerotool: warning: geometry.chord: ")
    assert result.stdout.lstrip().startswith("{")


def test_docstring_examples() -> None:
    """The examples in the docstrings of these modules are true."""
    for module in (plausibility, quoting):
        failed, tried = doctest.testmod(module)
        assert tried > 0 and failed == 0, module.__name__

"""``aircraft validate`` lists every problem of a file, one line each; loading stops at the first.

The fixture is written here with one problem planted per marked line (``# <- problem``);
the test reads the expected lines from the markers, so it does not depend on what the
loader prints.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from aerotool.cli.app import app
from aerotool.model.loader import check_aircraft

MARK = "# <- problem"

# (file text line, the key its problem names)
PLANTED = """\
name: Several problems
mass:
  weight: -2650 lb                 # <- problem mass.weight
  pitch_inertia: 1346 slug*ft^2
  x_cmm: 0.1                       # <- problem mass.x_cmm
geometry:
  wing_area: 174 ft                # <- problem geometry.wing_area
  chord: 4.9 ft
aero:
  CL0: 0.307
  CL_alpha: 4.41 /rad
  CD_min: abc                      # <- problem aero.CD_min
  k: -0.05                         # <- problem aero.k
  CM0: 0.04
  CM_alpha: -0.613 /rad
propulsion:
  model: power
  efficiency: 1.5                  # <- problem propulsion.efficiency
  thrust_angle: 4                  # <- problem propulsion.thrust_angle
environment:
  density: 1.225                   # <- problem environment.density
limits:
  alpha: [-5, 16]                  # <- problem limits.alpha
  elevator: [-25 deg, 25 deg]
"""


def planted() -> list[tuple[int, str]]:
    """(line number, key) of every marked line, in file order."""
    out = []
    for number, line in enumerate(PLANTED.splitlines(), start=1):
        if MARK in line:
            out.append((number, line.split(MARK, 1)[1].strip()))
    return out


def test_validate_lists_every_problem_in_file_order(tmp_path: Path) -> None:
    path = tmp_path / "several.yaml"
    path.write_text(PLANTED, encoding="utf-8")
    result = CliRunner().invoke(app, ["aircraft", "validate", str(path)])
    assert result.exit_code == 2
    assert result.stdout == ""
    lines = result.stderr.splitlines()
    expected = planted()
    assert len(expected) == 9
    assert len(lines) == len(expected), result.stderr
    for line, (number, key) in zip(lines, expected, strict=True):
        assert line.startswith(f"aerotool: error: {path}:{number}: {key}: "), (line, number, key)


def test_the_messages_say_what_was_expected(tmp_path: Path) -> None:
    path = tmp_path / "several.yaml"
    path.write_text(PLANTED, encoding="utf-8")
    text = CliRunner().invoke(app, ["aircraft", "validate", str(path)]).stderr
    for words in ("must be positive", "did you mean 'x_cm'", "'ft' is not an area", "expected a plain number",
                  "must not be negative", "must be at most 1", "229 deg", "did you mean '1.225 kg/m^3'",
                  "-286 deg"):
        assert words in text, words


def test_loading_stops_at_the_first(tmp_path: Path) -> None:
    path = tmp_path / "several.yaml"
    path.write_text(PLANTED, encoding="utf-8")
    result = CliRunner().invoke(app, ["neutral-point", str(path)])
    assert result.exit_code == 2
    assert result.stderr.count("\n") == 1
    number, key = planted()[0]
    assert result.stderr.startswith(f"aerotool: error: {path}:{number}: {key}: must be positive")


def test_fixing_every_marked_line_gives_a_valid_file(tmp_path: Path) -> None:
    """Each problem above is caused by its own line alone (the test can fail: fixing one is not enough)."""
    fixes = {"weight: -2650 lb": "weight: 2650 lb", "x_cmm: 0.1": "x_cm: 0.1",
             "wing_area: 174 ft ": "wing_area: 174 ft^2", "CD_min: abc": "CD_min: 0.0223", "k: -0.05": "k: 0.0554",
             "efficiency: 1.5": "efficiency: 0.7",
             "thrust_angle: 4 ": "thrust_angle: 4 deg", "density: 1.225 ": "density: 1.225 kg/m^3",
             "alpha: [-5, 16]": "alpha: [-5 deg, 16 deg]"}
    text = PLANTED
    for bad, good in fixes.items():
        assert text.count(bad) == 1, bad
        path = tmp_path / "partly.yaml"
        path.write_text(text, encoding="utf-8")
        assert check_aircraft(str(path)).aircraft is None
        text = text.replace(bad, good)
    path = tmp_path / "fixed.yaml"
    path.write_text(text, encoding="utf-8")
    checked = check_aircraft(str(path))
    assert checked.problems == () and checked.aircraft is not None
    # 1.225 kg/m^3 is sea-level air: 1.225 x 0.06852177 slug/kg / 3.2808399^3 ft^3/m^3 (NIST SP 811 factors)
    assert checked.aircraft.atmosphere.density_slug_ft3 == pytest.approx(2.37689e-3, rel=1e-5)


def test_problem_count_falls_one_at_a_time(tmp_path: Path) -> None:
    """Fixing one planted problem removes exactly one line (no problem hides or causes another)."""
    path = tmp_path / "several.yaml"
    path.write_text(PLANTED.replace("efficiency: 1.5", "efficiency: 0.7"), encoding="utf-8")
    assert len(check_aircraft(str(path)).problems) == len(planted()) - 1


def test_a_misspelt_required_key_is_one_problem_not_two(tmp_path: Path) -> None:
    """``CL_alpa`` is an unknown key with a suggestion; CL_alpha is not also reported missing."""
    path = tmp_path / "misspelt.yaml"
    path.write_text(PLANTED.replace("  CL_alpha: 4.41 /rad", "  CL_alpa: 4.41 /rad"), encoding="utf-8")
    problems = check_aircraft(str(path)).problems
    assert len(problems) == len(planted()) + 1
    assert sum("CL_alpha" in str(p) for p in problems) == 1  # the suggestion only

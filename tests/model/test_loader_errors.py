"""Bad aircraft files: exit code 2 and one clear line on stderr, through the real CLI.

Every case has its own small fixture in ``tests/fixtures/bad/``. Where the problem has a
line in the file, the fixture marks that line with the comment ``# <- error``; the test
reads the expected line number from the marker, so it does not depend on what the
loader prints.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner, Result

from aerotool.cli.app import app

BAD = Path(__file__).resolve().parents[1] / "fixtures" / "bad"
MARKER = "# <- error"


def marked_line(path: Path) -> int | None:
    """1-based number of the line carrying the ``# <- error`` marker, or None."""
    if not path.is_file():
        return None
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except UnicodeDecodeError:
        return None
    hits = [i + 1 for i, line in enumerate(lines) if MARKER in line]
    assert len(hits) <= 1, f"{path.name}: more than one error marker"
    return hits[0] if hits else None


# fixture stem, dotted key the message must name (or None), words the message must contain
CASES: list[tuple[str, str | None, tuple[str, ...]]] = [
    ("not_yaml", None, ("not valid YAML",)),
    ("unclosed_bracket", None, ("not valid YAML",)),
    ("not_mapping", None, ("mapping",)),
    ("scalar_document", None, ("mapping",)),
    ("empty", None, ("empty",)),
    ("only_comments", None, ("empty",)),
    ("not_text", None, ("not a text file",)),
    ("missing_key", "aero.CL_alpha", ("missing", "per-angle")),
    ("missing_section", "geometry", ("missing", "wing_area", "chord")),
    ("missing_name", "name", ("missing",)),
    ("missing_model_key", "propulsion.efficiency", ("missing", "power")),
    ("unknown_key", "aero.CL_alpa", ("unknown key", "did you mean 'CL_alpha'")),
    ("unknown_section", "geometri", ("unknown key", "did you mean 'geometry'")),
    ("non_numeric", "aero.CL0", ("expected a plain number", "'high'")),
    ("empty_value", "aero.CM0", ("no value",)),
    ("list_for_number", "aero.CL0", ("got a list",)),
    ("section_for_number", "geometry.chord", ("expected a length", "section")),
    ("non_finite_inf", "aero.CD_min", ("finite", ".inf")),
    ("non_finite_nan", "aero.k", ("finite", "nan")),
    ("non_finite_overflow", "mass.weight", ("finite", "1e999")),
    ("unknown_unit", "geometry.wing_area", ("unknown unit 'furlong^2'", "area")),
    ("wrong_dimension", "geometry.wing_area", ("'ft' is not an area",)),
    ("wrong_dimension_angle", "aero.CL_alpha", ("'deg' is not a per-angle derivative",)),
    ("zero_area", "geometry.wing_area", ("must be positive",)),
    ("negative_chord", "geometry.chord", ("must be positive",)),
    ("zero_weight", "mass.weight", ("must be positive",)),
    ("negative_inertia", "mass.pitch_inertia", ("must be positive",)),
    ("duplicate_key", "aero.CL0", ("duplicate key", "line 9")),
    ("bad_propulsion_model", "propulsion.model", ("'power' or 'thrust'", "'jet'")),
    ("other_model_key", "propulsion.static_thrust", ("not used by the 'power'",)),
    ("bad_range", "limits.alpha", ("low < high",)),
]


def one_error_line(result: Result, path_text: str) -> str:
    """Assert the shape every bad-input answer has; return the stderr line."""
    assert result.exit_code == 2, (result.exit_code, result.stdout, result.stderr)
    assert isinstance(result.exception, SystemExit), repr(result.exception)
    assert result.stdout == ""
    stderr = result.stderr
    assert stderr.endswith("\n") and stderr.count("\n") == 1, repr(stderr)
    line = stderr.rstrip("\n")
    assert "Traceback" not in line
    assert line.startswith("aerotool: error: ")
    assert path_text in line
    return line


def check_message(line: str, path_text: str, lineno: int | None, key: str | None, words: tuple[str, ...]) -> None:
    """The line names the file, the line (``FILE:N:``), the key and what was expected."""
    after_file = line.split(path_text, 1)[1]
    if lineno is None:
        assert after_file.startswith(": "), line
    else:
        assert after_file.startswith(f":{lineno}: "), line
    if key is not None:
        assert f" {key}: " in line, line
    for word in words:
        assert word in line, (word, line)


@pytest.mark.parametrize(("stem", "key", "words"), CASES, ids=[c[0] for c in CASES])
@pytest.mark.parametrize("command", [["aircraft", "validate"], ["neutral-point"]], ids=["validate", "neutral-point"])
def test_bad_file_one_line(stem: str, key: str | None, words: tuple[str, ...], command: list[str]) -> None:
    path = BAD / f"{stem}.yaml"
    assert path.is_file(), f"missing fixture {path}"
    result = CliRunner().invoke(app, [*command, str(path)])
    line = one_error_line(result, str(path))
    check_message(line, str(path), marked_line(path), key, words)


def test_every_fixture_has_a_case() -> None:
    """No fixture is left untested (and no case points to a missing one)."""
    assert {p.stem for p in BAD.glob("*.yaml")} == {c[0] for c in CASES}


def test_stderr_is_separate_from_stdout() -> None:
    """This typer's CliRunner keeps stderr apart, which the tests above rely on."""
    result = CliRunner().invoke(app, ["aircraft", "validate", str(BAD / "empty.yaml")])
    assert result.stdout == ""
    assert "empty" in result.stderr


def test_directory(tmp_path: Path) -> None:
    folder = tmp_path / "plane.yaml"
    folder.mkdir()
    for command in (["aircraft", "validate"], ["neutral-point"], ["coeffs"]):
        line = one_error_line(CliRunner().invoke(app, [*command, str(folder)]), str(folder))
        check_message(line, str(folder), None, None, ("is a directory",))


def test_missing_file(tmp_path: Path) -> None:
    missing = tmp_path / "nowhere.yaml"
    for command in (["aircraft", "validate"], ["neutral-point"]):
        line = one_error_line(CliRunner().invoke(app, [*command, str(missing)]), str(missing))
        check_message(line, str(missing), None, None, ("no such file",))


def test_unknown_name_lists_the_bundled_ones() -> None:
    line = one_error_line(CliRunner().invoke(app, ["neutral-point", "cesna182"]), "cesna182")
    assert "no such file" in line and "cessna182" in line and "transport" in line


def test_validate_several_files_one_line_per_bad_file(tmp_path: Path) -> None:
    """``validate`` checks every file: the good one is reported valid, each bad one gets its line."""
    good = Path(__file__).resolve().parents[1] / "fixtures" / "cessna182_si.yaml"
    bad = [BAD / "unknown_key.yaml", BAD / "zero_area.yaml"]
    result = CliRunner().invoke(app, ["aircraft", "validate", str(bad[0]), str(good), str(bad[1])])
    assert result.exit_code == 2
    lines = result.stderr.splitlines()
    assert len(lines) == 3
    assert str(bad[0]) in lines[0] and "error" in lines[0]
    assert str(good) in lines[1] and "valid" in lines[1] and "error" not in lines[1]
    assert str(bad[1]) in lines[2] and "error" in lines[2]


@pytest.mark.parametrize(
    ("stem", "bad", "good"),
    [
        ("unknown_key", "CL_alpa:", "CL_alpha:"),
        ("zero_area", "wing_area: 0 ft^2", "wing_area: 174 ft^2"),
        ("wrong_dimension", "wing_area: 174 ft", "wing_area: 174 ft^2"),
        ("non_finite_nan", "k: nan", "k: 0.0554"),
        ("bad_propulsion_model", "model: jet", "model: power"),
    ],
)
def test_fixture_is_bad_only_where_marked(tmp_path: Path, stem: str, bad: str, good: str) -> None:
    """Undoing the one planted problem gives a valid file.

    So each failure above is caused by that problem alone, not by something else
    wrong in the fixture.
    """
    text = (BAD / f"{stem}.yaml").read_text(encoding="utf-8")
    assert text.count(bad) == 1
    fixed = tmp_path / "fixed.yaml"
    fixed.write_text(text.replace(bad, good), encoding="utf-8")
    result = CliRunner().invoke(app, ["aircraft", "validate", str(fixed)])
    assert result.exit_code == 0, result.stderr
    assert "valid" in result.stderr

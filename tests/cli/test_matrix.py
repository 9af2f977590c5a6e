"""``aerotool matrix`` end to end: both input forms, expressions, --theta, errors (exit 2).

Expected values are by hand (see tests/core/test_matrix.py for the exercises' matrices).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from typer.testing import CliRunner, Result

from aerotool.cli.app import app

CONTRACT = {"matrix", "rows", "columns", "square", "rank", "determinant", "invertible", "inverse", "eigenvalues"}


def run(*args: str) -> Result:
    return CliRunner(env={"COLUMNS": "100"}).invoke(app, ["matrix", *args])


def json_object(result: Result) -> dict:
    assert result.exit_code == 0, result.stderr
    obj = json.loads(result.stdout)
    assert isinstance(obj, dict)
    return obj


@pytest.mark.parametrize("text", ["[[1,1],[0,1]]", "1 1; 0 1", "[1 1; 0 1]", "1,1;0,1", " [[1, 1], [0, 1]] ",
                                  "1 1; 0 1;"])
def test_both_forms_give_exercise_21a(text: str) -> None:
    obj = json_object(run(text, "--json"))
    assert CONTRACT <= set(obj)
    assert obj["matrix"] == [[1, 1], [0, 1]]
    assert obj["determinant"] == 1 and obj["invertible"] is True and obj["rank"] == 2
    assert obj["inverse"] == [[1, -1], [0, 1]]
    assert obj["eigenvalues"] == [[1, 0], [1, 0]]


def test_singular_21b() -> None:
    obj = json_object(run("1 1; 1 1", "--json"))
    assert obj["determinant"] == 0 and obj["invertible"] is False and obj["rank"] == 1 and obj["inverse"] is None


def test_22a_inverse_table() -> None:
    result = run("1 1 0; 0 0 1; 1 0 0")
    assert result.exit_code == 0, result.stderr
    assert "yes: det != 0" in result.stdout and "inverse" in result.stdout
    obj = json_object(run("1 1 0; 0 0 1; 1 0 0", "--json"))
    assert obj["inverse"] == [[0, 0, 1], [1, 0, -1], [0, 1, 0]]


def test_22c_singular_table_says_why() -> None:
    result = run("0 1 0; 1 0 1; 0 1 0")
    assert result.exit_code == 0
    assert "no: det = 0 (rank 2 < 3), singular" in result.stdout
    assert "inverse" not in result.stdout.split("properties")[1].split("eigenvalues")[0].replace("invertible", "")


def test_rotation_with_theta() -> None:
    obj = json_object(run("cos(theta) sin(theta); -sin(theta) cos(theta)", "--theta", "30", "--json"))
    h = math.sqrt(3) / 2
    assert np.allclose(obj["matrix"], [[h, 0.5], [-0.5, h]], rtol=0, atol=1e-15)
    assert obj["determinant"] == pytest.approx(1.0)
    assert np.allclose(obj["inverse"], [[h, -0.5], [0.5, h]], rtol=0, atol=1e-15)
    assert np.allclose(sorted(obj["eigenvalues"]), [[h, -0.5], [h, 0.5]], rtol=0, atol=1e-15)
    same = json_object(run("[[cos(30deg), sin(pi/6)], [-sin(30 deg), sqrt(3)/2]]", "--json"))
    assert np.allclose(same["matrix"], obj["matrix"], rtol=0, atol=1e-15)
    rad = json_object(run("cos(theta) 0; 0 1", "--theta", f"{math.pi / 3}rad", "--json"))
    assert rad["matrix"][0][0] == pytest.approx(0.5)


def test_expressions() -> None:
    obj = json_object(run("2^3 1/4; -(1+1) 1e-3", "--json"))
    assert obj["matrix"] == [[8.0, 0.25], [-2.0, 0.001]]


def test_leading_minus_sign_is_the_matrix() -> None:
    obj = json_object(run("-1 0; 0 2", "--json"))
    assert obj["matrix"] == [[-1, 0], [0, 2]] and obj["determinant"] == -2
    assert obj["inverse"] == [[-1, 0], [0, 0.5]]


def test_non_square_reports_rank() -> None:
    result = run("1 2 3; 2 4 6")
    assert result.exit_code == 0
    assert "not square" in result.stdout
    obj = json_object(run("1 2 3; 2 4 6", "--json"))
    assert obj["rank"] == 1 and obj["determinant"] is None and obj["eigenvalues"] is None and not obj["square"]


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["1 1; 0"], "row 2 has 1 entries but row 1 has 2"),
        (["[[1,1],[0]]"], "row 2 has 1 entries but row 1 has 2"),
        (["1 a; 0 1"], "entry 'a'"),
        (["1 x; 0 1"], "unknown name"),
        (["1 __import__('os'); 0 1"], "not a number"),
        (["cos(theta) 0; 0 1"], "--theta is not given"),
        ([""], "empty"),
        (["[[]]"], "empty"),
        (["1 1;; 0 1"], "row 2 is empty"),
        (["[[1,1],[0,1]"], "unbalanced"),
        (["1/0 1; 0 1"], "not a number"),
        (["9^9^9 1; 0 1"], "not a number"),
        (["1 1; 0 1", "--theta", "north"], "--theta"),
    ],
)
def test_bad_matrix_text_exit_2(args: list[str], needle: str) -> None:
    result = run(*args)
    assert result.exit_code == 2
    assert result.stdout == ""
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], result.stderr
    if "entry" in needle or "row" in needle or "empty" in needle:
        assert "expected" in lines[0]


def test_overflowing_entries_exit_2_without_a_warning() -> None:
    from typer.testing import CliRunner

    from aerotool.cli.app import app

    r = CliRunner().invoke(app, ["matrix", "1e308 1e308; 1e308 -1e308"])
    assert r.exit_code == 2
    assert r.stderr.count("\n") == 1 and "RuntimeWarning" not in r.stderr and "overflows" in r.stderr

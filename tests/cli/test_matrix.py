"""``aerotool matrix`` end to end: both input forms, expressions, --theta, errors (exit 2).

Expected values are by hand (see tests/core/test_matrix.py for the exercises' matrices).
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys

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

    r = CliRunner().invoke(app, ["matrix", "5e-324 0; 0 5e-324"])  # its inverse, 2e323, is beyond floats
    assert r.exit_code == 2
    assert r.stderr.count("\n") == 1 and "RuntimeWarning" not in r.stderr and "floating-point range" in r.stderr


def test_entries_near_the_float_limit_are_answered_by_scaling() -> None:
    """det [[a, a], [a, -a]] = -2 a^2 with a = 1e308: log10 |det| = log10 2 + 616; inverse = A / (2 a^2)."""
    import json
    import math

    from typer.testing import CliRunner

    from aerotool.cli.app import app

    r = CliRunner().invoke(app, ["matrix", "1e308 1e308; 1e308 -1e308", "--json"])
    assert r.exit_code == 0 and "Warning" not in r.stderr
    d = json.loads(r.stdout)
    assert d["determinant"] is None and math.isclose(d["log10_abs_determinant"], math.log10(2) + 616, rel_tol=1e-12)
    assert [[math.isclose(v, w, rel_tol=1e-12) for v, w in zip(row, ref)]
            for row, ref in zip(d["inverse"], [[5e-309, 5e-309], [5e-309, -5e-309]])] == [[True, True], [True, True]]


# --- reading the matrix from a file or standard input (issue 8) ---------------------------


def test_file_with_rows_on_lines(tmp_path) -> None:
    path = tmp_path / "M.txt"
    path.write_text("1 1 0\n0 0 1;\r\n\n1 0 0\n")  # line breaks end rows; a ';' at a line end is allowed
    obj = json_object(run("--file", str(path), "--json"))
    assert obj["matrix"] == [[1, 1, 0], [0, 0, 1], [1, 0, 0]]
    assert obj["inverse"] == [[0, 0, 1], [1, 0, -1], [0, 1, 0]]  # exercise 22 (a), by hand


def test_nested_form_over_several_lines(tmp_path) -> None:
    path = tmp_path / "M.txt"
    path.write_text("[[1, 2],\n [3, 4]]\n")
    obj = json_object(run("--file", str(path), "--json"))
    assert obj["matrix"] == [[1, 2], [3, 4]] and obj["determinant"] == -2  # 1*4 - 2*3


def test_dash_reads_standard_input() -> None:
    result = CliRunner().invoke(app, ["matrix", "-", "--json"], input="2 0\n0 4\n")
    obj = json_object(result)
    assert obj["determinant"] == 8 and obj["inverse_exact"] == [["1/2", "0"], ["0", "1/4"]]
    same = json_object(CliRunner().invoke(app, ["matrix", "--file", "-", "--json"], input="2 0; 0 4"))
    assert same["matrix"] == obj["matrix"]


def one_error_line(result: Result, needle: str) -> None:
    assert result.exit_code == 2, result.output
    assert result.stdout == ""
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], result.stderr


@pytest.mark.parametrize(
    ("make", "needle"),
    [
        (lambda p: p, "is a directory"),
        (lambda p: p / "none.txt", "no such file"),
        (lambda p: (p / "big.txt").write_text("1 " * 600_000) and p / "big.txt", "is more than 1048576"),
        (lambda p: (p / "bin.txt").write_bytes(b"1 2\x00; 3 4") and p / "bin.txt", "binary data"),
        (lambda p: (p / "latin.txt").write_bytes("1 \xe9".encode("latin-1")) and p / "latin.txt", "not UTF-8"),
    ],
)
def test_bad_files_exit_2(tmp_path, make, needle) -> None:
    one_error_line(run("--file", str(make(tmp_path))), needle)


def test_fifo_and_devices_are_refused_without_blocking(tmp_path) -> None:
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)  # nobody writes: reading it would wait forever
    for path in (str(fifo), "/dev/zero"):
        proc = subprocess.run([sys.executable, "-m", "aerotool", "matrix", "--file", path], capture_output=True,
                              text=True, timeout=60)
        assert proc.returncode == 2 and "not a regular file" in proc.stderr and proc.stdout == ""
        assert len(proc.stderr.strip().splitlines()) == 1


def test_endless_standard_input_is_cut_at_the_bound() -> None:
    proc = subprocess.run([sys.executable, "-m", "aerotool", "matrix", "-"], stdin=open("/dev/zero", "rb"),
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2 and "1 MiB" in proc.stderr


@pytest.mark.parametrize(("args", "needle"), [
    (["1 1; 0 1", "--file", "M.txt"], "not both"),
    ([], "--file PATH"),
])
def test_argument_or_file_exactly_one(args, needle) -> None:
    one_error_line(run(*args), needle)


# --- large matrices: floating point above 12 x 12, and tables that fit -------------------


def triangular_text(n: int) -> tuple[str, int]:
    """Upper-triangular integer rows; det = the product of the diagonal (2, 3, 2, 3, ...)."""
    rows = [[(2 if i % 2 == 0 else 3) if i == j else ((i + 2 * j) % 7 - 3 if j > i else 0) for j in range(n)]
            for i in range(n)]
    return "\n".join(" ".join(str(v) for v in r) for r in rows), math.prod(r[i] for i, r in enumerate(rows))


def test_21x21_integer_matrix_in_floating_point_says_so() -> None:
    text, det = triangular_text(21)  # exact arithmetic overflowed here (issue 8)
    table = run(text)
    assert table.exit_code == 0, table.output
    assert "floating point (integer entries, but larger than 12 x 12" in table.stdout
    obj = json_object(run(text, "--json"))
    assert obj["exact"] is False and obj["arithmetic"].startswith("floating point")
    assert obj["determinant"] == pytest.approx(det, rel=1e-12)
    twelve = json_object(run(triangular_text(12)[0], "--json"))
    assert twelve["exact"] is True and twelve["determinant"] == triangular_text(12)[1]


def test_200x200_from_a_file(tmp_path) -> None:
    # the rows of diag(2, 3, 2, 3, ...) in the order 0, 7, 14, ... (mod 200): |det| = 2^100 3^100 ~ 10^77.8
    rows = [[0] * 200 for _ in range(200)]
    for i in range(200):
        k = (7 * i) % 200
        rows[i][k] = 2 if k % 2 == 0 else 3
    text = "\n".join(" ".join(str(v) for v in r) for r in rows)
    path = tmp_path / "M.txt"
    path.write_text(text)
    table = run("--file", str(path))
    assert table.exit_code == 0, table.output
    assert "not drawn at 200 x 200" in table.stdout and "--json has every entry" in table.stdout
    obj = json_object(run("--file", str(path), "--json"))
    assert obj["rows"] == obj["columns"] == 200 and obj["rank"] == 200
    assert obj["log10_abs_determinant"] == pytest.approx(100 * math.log10(6), rel=1e-12)


@pytest.mark.parametrize("columns", ["80", "120"])
def test_tables_never_cut_a_number(columns: str) -> None:
    big = "; ".join(" ".join(str((i * 7919 + j * 104729) % 2_000_003 - 1_000_001) for j in range(12))
                    for i in range(12))
    for text in (big, "1 1 0; 0 0 1; 1 0 0", triangular_text(30)[0]):
        result = CliRunner(env={"COLUMNS": columns}).invoke(app, ["matrix", text])
        assert result.exit_code == 0, result.output
        assert "…" not in result.stdout
        assert max(len(line) for line in result.stdout.splitlines()) <= int(columns)


@pytest.mark.parametrize("args", [["1 1; 0 1"], ["cos(theta) sin(theta); -sin(theta) cos(theta)", "--theta", "30"],
                                  ["[[2.5, 1e-3], [3, 4]]"], ["1 2 3; 4 5 6"]])
def test_units_si_changes_nothing(args: list[str]) -> None:
    """A matrix has no unit: --units si gives the same table, JSON and stderr byte for byte."""
    from aerotool.output import units

    try:
        for extra in ([], ["--json"]):
            imperial, si = run(*args, *extra), run(*args, *extra, "--units", "si")
            assert imperial.exit_code == si.exit_code == 0
            assert (si.stdout, si.stderr) == (imperial.stdout, imperial.stderr)
    finally:
        units.use("imperial")

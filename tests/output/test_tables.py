"""Tables read at a glance (issue 14): one number format per column, every row up to a screenful
with the note only when rows are hidden, no float residue in the CSV, 80 and 120 columns."""

from __future__ import annotations

import csv
import io
import math
import re

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from typer.testing import CliRunner

from aerotool.cli.app import app
from aerotool.core.constants import DEG_PER_RAD
from aerotool.output.records import degrees_as_written
from aerotool.output.tables import column_format, shown_rows, span_format


def decimals(text: str) -> int:
    return len(text.split(".")[1]) if "." in text else 0


def test_one_format_per_column():
    """The issue's mixed column 1.05 / 0.8800 / 8.348e-04 becomes one fixed format."""
    f = column_format([1.05, 0.88, 8.348e-4])
    assert [f(v) for v in (1.05, 0.88, 8.348e-4)] == ["1.0500", "0.8800", "0.0008"]
    assert [column_format([182.92, 182.95], 5)(v) for v in (182.92, 182.95)] == ["182.92", "182.95"]
    assert [column_format([12.58, 14.2, 7.8])(v) for v in (12.58, 14.2)] == ["12.58", "14.20"]
    assert [column_format([-4.0, 0.0, 16.0])(v) for v in (-4.0, 0.0)] == ["-4", "0"]  # integers
    assert column_format([0.3, -1e-17])(-1e-17) == "0.0000"  # rounding noise, and no '-0.0000'
    assert column_format([1e-9, 3e-9])(2e-9) == "2.000e-09"  # tiny: scientific for the whole column
    assert column_format([1e9, 2e9])(1.5e9) == "1.500e+09"
    assert column_format([0.1, 0.2, 1e6])(0.1) == "1.000e-01"  # huge values among ordinary ones
    assert column_format([float("nan"), 1.0, 2.5])(float("nan")) == "—"
    assert column_format([])(0.0) == "0"


def test_a_span_tells_its_ends_apart():
    f = span_format(182.923, 182.952)
    assert (f(182.923), f(182.952)) == ("182.923", "182.952")
    assert span_format(0.2452, 0.2452)(0.2452) == "0.2452"


def test_degrees_as_written():
    rad = np.radians(np.arange(-4.0, 17.0))
    assert any(r * DEG_PER_RAD != d for r, d in zip(rad, np.arange(-4.0, 17.0)))  # the residue this removes
    assert degrees_as_written(rad).tolist() == list(np.arange(-4.0, 17.0))
    assert degrees_as_written(math.radians(0.1234567)) == 0.1234567
    assert math.isnan(degrees_as_written(float("nan")))


def test_shown_rows():
    assert shown_rows(np.arange(40.0), 15).size == 40
    assert shown_rows(np.linspace(-5, 20, 51), 15).size == 13


def run(columns: str, *args: str):
    r = CliRunner(env={"COLUMNS": columns}).invoke(app, list(args))
    assert r.exit_code == 0, r.stderr
    assert "…" not in r.stdout
    assert max(len(line) for line in r.stdout.splitlines()) <= int(columns)
    return r.stdout


def body_rows(out: str, first: str) -> list[list[str]]:
    """The rows of the first table whose first cell parses as a number."""
    rows, started = [], False
    for line in out.splitlines():
        cells = line.split()
        if cells and re.fullmatch(r"-?\d+(\.\d+)?", cells[0]):
            rows.append(cells)
            started = True
        elif started:
            break
    return rows


@pytest.mark.parametrize("columns", ["80", "120"])
def test_coeffs_shows_every_row_up_to_a_screenful(columns):
    out = run(columns, "coeffs", "cessna182", "--alpha", "-4:16:1", "--x-cm", "-0.139")
    rows = body_rows(out, "alpha")
    assert [r[0] for r in rows] == [str(a) for a in range(-4, 17)]  # all 21, as written
    assert "alphas shown" not in out  # nothing hidden, no note
    for j in range(1, len(rows[0])):  # one number format per column
        assert len({decimals(r[j]) for r in rows if r[j] != "—"}) == 1, j
    out = run(columns, "coeffs", "cessna182")
    assert "13 of 51 alphas shown" in out


@pytest.mark.parametrize("columns", ["80", "120"])
def test_sweep_table_one_format_per_column(columns):
    out = run(columns, "sweep-cm", "cessna182", "--x-cm", "-0.2:0.1:0.01", "--throttle", "100")
    rows = body_rows(out, "x_cm")
    assert len(rows) == 31 and "rows shown" not in out  # 31 rows: all of them
    for j in range(len(rows[0])):
        assert len({decimals(r[j].rstrip("!")) for r in rows}) == 1, j
    for unit in ("[cbar]", "[deg]", "[ft/s]", "[-]"):  # the unit in every header
        assert unit in out
    out = run(columns, "sweep-cm", "cessna182", "--x-cm", "-0.3:0.3:0.01")
    assert "31 of 61 rows shown" in out


def test_csv_has_no_float_residue():
    r = CliRunner().invoke(app, ["coeffs", "cessna182", "--alpha", "-4:16:1", "--csv", "-"])
    assert r.exit_code == 0, r.stderr
    alphas = [row["alpha_deg"] for row in csv.DictReader(io.StringIO(r.stdout))]
    assert alphas == [f"{a:.1f}" for a in range(-4, 17)]  # not 6.000000000000001
    r = CliRunner().invoke(app, ["sweep-cm", "cessna182", "--x-cm", "-0.3:0.3:0.1", "--speed", "200", "--gamma", "3",
                                 "--csv", "-"])
    rows = list(csv.DictReader(io.StringIO(r.stdout)))
    assert {row["gamma_deg"] for row in rows} == {"3.0"}
    assert all(len(row["elevator_deg"]) > 12 for row in rows)  # a solved angle keeps its digits


@given(st.lists(st.floats(0.0, 1e9), min_size=1, max_size=60))
def test_median_is_numpys(values):
    from aerotool.output.tables import _median

    assert _median(values) == float(np.median(values))

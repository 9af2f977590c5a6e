"""``coeffs --set KEY=LIST|RANGE``: one whole alpha table per aircraft variant, every row against the single command.

Each variant's JSON record and CSV lines are compared with ``coeffs`` run once with
``--set KEY=VALUE`` for that variant (the single-variant code path), and a few values
with the notes' formulas written out here.
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from si_support import LBF
from typer.testing import CliRunner, Result

from aerotool.cli.app import app
from aerotool.output import units


@pytest.fixture(autouse=True)
def _imperial_after() -> Iterator[None]:
    """An ``--units si`` run leaves the display units set in this process: back to imperial after each test."""
    yield
    units.use("imperial")


def run(*args: str, columns: int = 250) -> Result:
    return CliRunner(env={"COLUMNS": str(columns)}).invoke(app, ["coeffs", *args])


def json_of(*args: str) -> dict[str, Any]:
    result = run(*args, "--json")
    assert result.exit_code == 0, result.stderr
    obj = json.loads(result.stdout)
    assert isinstance(obj, dict)
    return obj


def csv_of(*args: str) -> list[dict[str, str]]:
    result = run(*args, "--csv", "-")
    assert result.exit_code == 0, result.stderr
    return list(csv.DictReader(io.StringIO(result.stdout)))


def test_json_rows_equal_single_runs() -> None:
    args = ("cessna182", "--alpha", "-4:12:4", "--x-cm", "0.25,-0.1")
    obj = json_of(*args, "--set", "aero.k=0.04,0.06", "--set", "mass.weight=2000:2600:600")
    assert obj["aircraft"] == "Cessna 182"
    assert obj["swept"] == obj["set"] == ["aero.k", "mass.weight"]
    assert obj["n_rows"] == len(obj["rows"]) == 4
    assert [(r["aero.k"], r["mass.weight"]) for r in obj["rows"]] == [(0.04, 2000.0), (0.04, 2600.0), (0.06, 2000.0),
                                                                      (0.06, 2600.0)]  # the first key slowest
    for row in obj["rows"]:
        one = json_of(*args, "--set", f"aero.k={row['aero.k']}", "--set", f"mass.weight={row['mass.weight']}")
        assert {k: v for k, v in row.items() if k not in ("aero.k", "mass.weight")} == one


def test_the_swept_value_changes_the_curves_as_the_notes_say() -> None:
    """CD = CDM + k CL^2 (3.14): at alpha = 4 deg each k gives its own CD, CL does not change."""
    obj = json_of("cessna182", "--alpha", "4", "--set", "aero.k=0.04:0.07:0.01")
    CL = 0.307 + 4.41 * math.radians(4)
    assert [r["aero.k"] for r in obj["rows"]] == pytest.approx([0.04, 0.05, 0.06, 0.07])
    for row in obj["rows"]:
        (point,) = row["rows"]
        assert point["CL"] == pytest.approx(CL, rel=1e-12)
        assert point["CD"] == pytest.approx(0.0223 + row["aero.k"] * CL**2, rel=1e-12)


def test_csv_rows_equal_single_runs() -> None:
    args = ("transport", "--alpha", "-2:6:2", "--x-cm", "0.25,0,-0.5")
    rows = csv_of(*args, "--set", "aero.CM_alpha=-0.02,-0.025")
    assert next(iter(rows[0])) == "aero.CM_alpha"
    assert len(rows) == 2 * 5
    for value in ("-0.02", "-0.025"):
        one = csv_of(*args, "--set", f"aero.CM_alpha={value}")
        mine = [r for r in rows if float(r["aero.CM_alpha"]) == float(value)]
        assert [{k: v for k, v in r.items() if k != "aero.CM_alpha"} for r in mine] == one


def test_swept_mass_centre_gives_each_variant_its_own_moment_point() -> None:
    """Without --x-cm each variant's CM is about its own x_cm: CM_approx@cm = CM_R - CL x_cm (3.20)."""
    rows = csv_of("cessna182", "--alpha", "0:10:5", "--set", "mass.x_cm=-0.1,0.1")
    assert list(rows[0])[-2:] == ["CM_exact@cm", "CM_approx@cm"]
    for r in rows:
        x = float(r["mass.x_cm"])
        assert float(r["CM_approx@cm"]) == pytest.approx(float(r["CM_R"]) - float(r["CL"]) * x, rel=1e-12)
        one = csv_of("cessna182", "--alpha", r["alpha_deg"], "--set", f"mass.x_cm={x}")
        assert float(r["CM_exact@cm"]) == pytest.approx(float(one[0][f"CM_exact@x={x:g}"]), rel=1e-15)
    obj = json_of("cessna182", "--alpha", "0", "--set", "mass.x_cm=-0.1,0.1")
    assert [r["x"] for r in obj["rows"]] == [[-0.1], [0.1]]  # each row is its variant's usual record


def test_table_aircraft_rows_carry_cl_max() -> None:
    obj = json_of("cessna182-stall", "--alpha", "0:20:2", "--set", "aero.CL_elevator=0.2,0.6", "--elevator", "-5")
    for row in obj["rows"]:
        one = json_of("cessna182-stall", "--alpha", "0:20:2", "--set", f"aero.CL_elevator={row['aero.CL_elevator']}",
                      "--elevator", "-5")
        assert row["CL_max"] == one["CL_max"] and row["alpha_CL_max_deg"] == one["alpha_CL_max_deg"]
    low, high = (r["CL_max"] for r in obj["rows"])
    # elevator -5 deg: CL_el el lowers every CL by the same amount, so CL_max by the difference
    assert low - high == pytest.approx((0.6 - 0.2) * math.radians(5), rel=1e-9)


def test_table_is_a_readable_subset_with_the_swept_values() -> None:
    result = run("transport", "--set", "mass.x_cm=-0.5:0.25:0.025", columns=100)
    assert result.exit_code == 0, result.stderr
    out = result.stdout
    assert "31 variants" in out and "of 31 variants x" in out and "of 51 alphas shown" in out
    body = [line for line in out.splitlines() if line.strip()[:1] in "-0123456789" and len(line.split()) == 7]
    assert 20 <= len(body) <= 40
    assert max(len(line) for line in out.splitlines()) <= 100
    assert "mass.x_cm" in out and "[cbar]" in out and "best L/D" in out
    # the transport's best L/D, sqrt(CDM/k) = CL*: L/D = CL*/(2 CDM), the same for every x_cm
    best = math.sqrt(0.016 / 0.042) / (2 * 0.016)
    summary = [line.split() for line in out.splitlines() if line.strip().startswith("-0.475 ")]
    assert summary and float(summary[-1][1]) == pytest.approx(best, rel=1e-3)


def test_wide_table_repeats_the_swept_columns() -> None:
    result = run("cessna182", "--alpha", "0:4:2", "--x-cm", "0.25,0,-0.2,-0.3", "--set", "aero.CL_elevator=0.3,0.6",
                 "--set", "mass.x_cm=-0.1,0.1", columns=100)
    assert result.exit_code == 0, result.stderr
    parts = result.stdout.split("(continued, 2 of 2)")
    assert len(parts) == 2
    assert "aero.CL_elevator" in parts[1] and "mass.x_cm" in parts[1] and "alpha" in parts[1]


def test_png_overlays_every_variant_with_a_legend(tmp_path: Path) -> None:
    out = tmp_path / "sheet.svg"
    result = run("cessna182", "--alpha", "-4:16:2", "--set", "mass.weight=2000,2600", "--png", str(out))
    assert result.exit_code == 0, result.stderr
    text = out.read_text()
    for words in ("mass.weight = 2000 lb", "mass.weight = 2600 lb", "of 2 aircraft variants", "CL vs alpha"):
        assert words in text, words
    png = tmp_path / "sheet.png"
    assert run("cessna182-stall", "--set", "mass.x_cm=-0.5:0.5:0.05", "--png", str(png), "--json").exit_code == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_many_variants_are_thinned_in_the_sheet(tmp_path: Path) -> None:
    out = tmp_path / "sheet.svg"
    assert run("transport", "--alpha", "0:10:5", "--set", "aero.k=0.03:0.05:0.001", "--png", str(out)).exit_code == 0
    text = out.read_text()
    assert "21 aircraft variants (12 drawn" in text
    assert "aero.k = 0.03" in text and "aero.k = 0.05" in text  # the first and the last are drawn


def test_a_failing_run_writes_nothing(tmp_path: Path) -> None:
    csv_out, png_out = tmp_path / "c.csv", tmp_path / "c.png"
    result = run("cessna182", "--set", "mass.weight=2000,-5", "--csv", str(csv_out), "--png", str(png_out))
    assert result.exit_code == 2 and result.stdout == ""
    assert result.stderr.count("\n") == 1 and "mass.weight" in result.stderr
    assert list(tmp_path.iterdir()) == []


def test_standard_input_cannot_be_swept() -> None:
    result = CliRunner().invoke(app, ["coeffs", "-", "--set", "aero.k=0.04,0.05"], input="name: x\n")
    assert result.exit_code == 2 and "standard input" in result.stderr


def test_si_converts_the_swept_weight_and_nothing_else() -> None:
    """The coefficients are dimensionless; a swept weight is shown in N (JSON, CSV, table, legend)."""
    args = ("cessna182", "--alpha", "0:4:2", "--set", "mass.weight=2000,2600")
    imperial, si = json_of(*args), json_of(*args, "--units", "si")
    assert [r["mass.weight"] for r in si["rows"]] == pytest.approx([2000 * LBF, 2600 * LBF], rel=1e-14)
    for a, b in zip(imperial["rows"], si["rows"]):
        assert {k: v for k, v in a.items() if k != "mass.weight"} == {k: v for k, v in b.items() if k != "mass.weight"}
    rows = csv_of(*args, "--units", "si")
    assert float(rows[0]["mass.weight"]) == pytest.approx(2000 * LBF, rel=1e-14)
    table = run(*args, "--units", "si").stdout
    assert "[N]" in table and "[lb]" not in table and f"{2000 * LBF:.6g}" in table
    assert "[lb]" in run(*args).stdout


def test_si_legend(tmp_path: Path) -> None:
    out = tmp_path / "sheet.svg"
    assert run("cessna182", "--alpha", "0:4:2", "--set", "mass.weight=2000,2600", "--png", str(out), "--units",
               "si").exit_code == 0
    assert f"mass.weight = {2000 * LBF:.6g} N" in out.read_text()

"""``linearize`` with lists and ranges: every row against the single-point command, the rows' outputs, failures.

Each row must hold what ``aerotool linearize`` prints for that one condition (eigenvalues,
modes, largest real part, stability, the trim; to 1e-10 relative), rows without a trim carry
the single command's reason, and the CSV holds the modes' numbers of the JSON rows. The
eigenvalues are also checked against the single command's A (their sum is its trace, their
product its determinant), which the rows never see.
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner, Result

from aerotool.cli.app import app

CESSNA = ["cessna182", "--throttle", "100"]
ROW_KEYS = ("states", "eigenvalues", "modes", "max_real_rad_s", "stability", "trim")


def run(*args: str, columns: int = 200) -> Result:
    return CliRunner(env={"COLUMNS": str(columns)}).invoke(app, ["linearize", *args])


def rows_of(*args: str) -> tuple[dict, list[dict]]:
    r = run(*args, "--json")
    assert r.exit_code == 0, r.stderr
    data = json.loads(r.stdout)
    return data, data["rows"]


def assert_close(a: Any, b: Any, path: str = "") -> None:
    """Equal structures; floats to 1e-10 relative."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and set(a) == set(b), path
        for k in a:
            assert_close(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), path
        for x, y in zip(a, b):
            assert_close(x, y, path)
    elif isinstance(a, float):
        # a trim's residuals are rounding noise (1e-13 lb of a 2650 lb weight): equal as noise, not digit by digit
        noise = 1e-9 if ".residual." in path else 1e-13
        assert b == pytest.approx(a, rel=1e-10, abs=noise), path
    else:
        assert a == b, path


def assert_row_is_single(row: dict, args: list[str]) -> None:
    """The row holds `linearize ARGS --json`'s eigenvalues, modes and trim, or its reason (no trim)."""
    one = run(*args, "--json")
    if one.exit_code == 1:
        assert row["solved"] is False and row["eigenvalues"] is None and row["modes"] == []
        assert row["reason"] and row["reason"] in one.stderr
        return
    assert one.exit_code == 0, one.stderr
    ref = json.loads(one.stdout)
    assert row["solved"] is True and row["reason"] is None
    assert_close({k: ref[k] for k in ROW_KEYS}, {k: row[k] for k in ROW_KEYS})
    A = np.array(ref["A"])
    w = np.array([complex(re, im) for re, im in row["eigenvalues"]])
    assert w.sum().real == pytest.approx(np.trace(A), rel=1e-9, abs=1e-12)
    assert w.prod().real == pytest.approx(np.linalg.det(A), rel=1e-8, abs=1e-12)


def test_x_cm_range_every_row_is_the_single_model() -> None:
    head, rows = rows_of(*CESSNA, "--set", "mass.x_cm=-0.3:0.2:0.05")
    assert head["swept"] == ["mass.x_cm"] and head["states"] == ["V", "alpha", "theta", "q"]
    assert len(rows) == 11 and head["n_solved"] == 11
    names = set()
    for r in rows:
        names |= {m["name"] for m in r["modes"]}
        assert_row_is_single(r, [*CESSNA, "--set", f"mass.x_cm={r['mass.x_cm']}"])
    assert {"short period", "phugoid", "pitch divergence"} <= names  # both sides of the neutral point


def test_trim_ranges_and_a_set_product_row_by_row() -> None:
    head, rows = rows_of("transport", "--x-cm", "-0.26,-0.24", "--throttle", "0.2,0.3", "--set",
                         "mass.weight=150000,170000")
    assert head["swept"] == ["mass.weight", "throttle", "x_cm"] and len(rows) == 8
    for r in rows:
        assert_row_is_single(r, ["transport", "--x-cm", repr(r["x_cm"]), "--throttle", repr(r["throttle"]),
                                 "--set", f"mass.weight={r['mass.weight']}"])


def test_rows_without_trim_say_why_and_do_not_stop_the_others() -> None:
    r = run("cessna182", "--speed", "50,150,200", "--json")
    assert r.exit_code == 0, r.stderr
    rows = json.loads(r.stdout)["rows"]
    assert [x["solved"] for x in rows] == [False, True, True]
    assert "no trim at 1 of 3 points (V_ft_s=50)" in r.stderr
    for x in rows:
        assert_row_is_single(x, ["cessna182", "--speed", repr(x["V_ft_s"])])
    none = run("cessna182", "--speed", "40,50")
    assert none.exit_code == 1 and "no trim at any of the 2 points" in none.stderr


def test_csv_one_row_per_point_with_the_modes() -> None:
    args = [*CESSNA, "--x-cm", "-0.2,0,0.2"]
    r = run(*args, "--csv", "-")
    assert r.exit_code == 0, r.stderr
    table = list(csv.DictReader(io.StringIO(r.stdout)))
    _, rows = rows_of(*args)
    assert len(table) == 3
    for t, row in zip(table, rows):
        assert float(t["max_real_rad_s"]) == row["max_real_rad_s"] and t["stability"] == row["stability"]
        for k, mode in enumerate(row["modes"], start=1):
            assert t[f"mode{k}_name"] == mode["name"]
            assert float(t[f"mode{k}_wn_rad_s"]) == mode["wn_rad_s"]
            assert float(t[f"mode{k}_re_rad_s"]) == mode["eigenvalue"][0]
        sp = [m for m in row["modes"] if m["name"] == "short period"]
        assert t["short_period_wn_rad_s"] == (repr(sp[0]["wn_rad_s"]) if sp else "")
        assert float(t["x_cm"]) == row["x_cm"]


def test_jsonl_and_root_locus(tmp_path: Path) -> None:
    lines, png = tmp_path / "rows.jsonl", tmp_path / "locus.png"
    args = [*CESSNA, "--set", "mass.x_cm=-0.3:0.2:0.01"]
    r = run(*args, "--jsonl", str(lines), "--png", str(png))
    assert r.exit_code == 0, r.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    records = [json.loads(line) for line in lines.read_text().splitlines()]
    assert len(records) == 51 and records == rows_of(*args)[1]


def test_table_fits_80_columns() -> None:
    r = run(*CESSNA, "--x-cm", "-0.3:0.2:0.01", columns=80)
    assert r.exit_code == 0, r.stderr
    assert max(len(line) for line in r.stdout.splitlines()) <= 80
    assert "40 of 51 rows shown" in r.stdout and "continued" not in r.stdout
    assert "pitch div." in r.stdout and "SP wn" in r.stdout


@pytest.mark.parametrize(("args", "needle"), [
    (["--mat", "m.mat"], "--mat"), (["--gust-inputs"], "--gust-inputs"), (["--states", "V,alpha,theta,q,h"],
                                                                          "--states"),
    (["--csv", "-", "--json"], "standard output"), (["--x-cm", "0:0.1:-0.1"], "--x-cm"),
])
def test_what_a_range_cannot_do_is_exit_2(args: list[str], needle: str, tmp_path: Path,
                                          monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    r = run(*CESSNA, "--set", "mass.x_cm=0,0.1", *args, "--png", "l.png")
    assert r.exit_code == 2
    assert needle in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert list(tmp_path.iterdir()) == []


def test_jsonl_of_a_single_model_is_exit_2(tmp_path: Path) -> None:
    r = run(*CESSNA, "--jsonl", str(tmp_path / "x.jsonl"))
    assert r.exit_code == 2 and "--jsonl" in r.stderr
    assert list(tmp_path.iterdir()) == []


def test_a_range_is_linearized_in_batches(monkeypatch: pytest.MonkeyPatch) -> None:
    import aerotool.cli.linearize as cli_linearize
    import aerotool.core.linear as core_linear

    def refuse(*args: object, **kwargs: object) -> None:
        raise AssertionError("a single-point call")

    monkeypatch.setattr(core_linear, "linearize", refuse)
    monkeypatch.setattr(core_linear, "linearize_trim", refuse)
    monkeypatch.setattr(cli_linearize, "linear_model", refuse)
    _, rows = rows_of(*CESSNA, "--x-cm", "-0.1:0.1:0.05")
    assert len(rows) == 5 and all(r["stability"] == "stable" for r in rows)

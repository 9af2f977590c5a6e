"""``trim`` with lists and ranges: every row against the single-point command, the rows' outputs, failures.

Each row of a range must be what ``aerotool trim`` prints for that one condition (the
single-point command is run for every row), rows without a trim carry the single
command's reason, and the outputs (--json rows, --csv, --jsonl, the table, --png)
hold one row per combination of the swept values.
"""

from __future__ import annotations

import csv
import io
import json
import os
from pathlib import Path

import pytest
from typer.testing import CliRunner, Result

from aerotool.cli.app import app

POINT_KEYS = ("V_ft_s", "V_kt", "alpha_deg", "gamma_deg", "theta_deg", "elevator_deg", "throttle", "thrust_lb", "CL",
              "CD", "L_over_D", "x_cm", "static_margin", "h_ft", "density_slug_ft3", "kind")


def run(*args: str, columns: int = 200) -> Result:
    return CliRunner(env={"COLUMNS": str(columns)}).invoke(app, ["trim", *args])


def rows_of(*args: str) -> tuple[dict, list[dict]]:
    r = run(*args, "--json")
    assert r.exit_code == 0, r.stderr
    data = json.loads(r.stdout)
    return data, data["rows"]


def single(*args: str) -> Result:
    return run(*args, "--json")


def assert_row_is_single(row: dict, args: list[str]) -> None:
    """The row equals `trim ARGS --json` (a trim), or carries its reason (no trim)."""
    one = single(*args)
    if one.exit_code == 1:
        assert row["solved"] is False and row["alpha_deg"] is None
        assert row["reason"] and row["reason"] in one.stderr
        return
    assert one.exit_code == 0, one.stderr
    ref = json.loads(one.stdout)
    assert row["solved"] is True and row["reason"] is None
    for key in POINT_KEYS:
        if isinstance(ref[key], str):
            assert row[key] == ref[key], key
        else:
            assert row[key] == pytest.approx(ref[key], rel=1e-9, abs=1e-12), key
    assert row["residual"] == pytest.approx(ref["residual"], abs=1e-9)
    assert row["warnings"] == ref["warnings"]
    assert len(row["other_solutions"]) == len(ref["other_solutions"])


def test_speed_range_every_row_is_the_single_trim() -> None:
    head, rows = rows_of("cessna182", "--speed", "100:250:25")
    assert [r["V_ft_s"] for r in rows] == pytest.approx([100, 125, 150, 175, 200, 225, 250])
    assert head["swept"] == ["V_ft_s"] and head["fixed"] == ["V", "gamma"] and head["n_solved"] == 7
    for r in rows:
        assert_row_is_single(r, ["cessna182", "--speed", repr(r["V_ft_s"])])


def test_speed_with_units_equals_ft_s() -> None:
    _, kt = rows_of("cessna182", "--speed", "100kt,120kt")
    for r, v in zip(kt, (100, 120)):
        assert r["V_kt"] == pytest.approx(v, rel=1e-12)
        assert_row_is_single(r, ["cessna182", "--speed", f"{v}kt"])


def test_throttle_range_rows_without_trim_say_why_and_do_not_stop_the_others() -> None:
    r = run("cessna182", "--throttle", "20,50,100,150", "--json")
    assert r.exit_code == 0, r.stderr
    rows = json.loads(r.stdout)["rows"]
    assert [x["solved"] for x in rows] == [False, False, True, True]
    assert "no trim at 2 of 4 points (throttle=20; throttle=50)" in r.stderr
    for x, t in zip(rows, ("20", "50", "100", "150")):
        assert_row_is_single(x, ["cessna182", "--throttle", t])


@pytest.mark.parametrize(("ranged", "other", "key"), [
    (["--gamma", "-3:3:1.5"], ["--speed", "150"], "gamma_deg"),
    (["--elevator", "-4,-2,0"], ["--throttle", "90"], "elevator_deg"),
    (["--x-cm", "-0.1:0.1:0.05"], ["--throttle", "100"], "x_cm"),
    (["--altitude", "0:12000:4000"], ["--speed", "200"], "h_ft"),
], ids=["gamma", "elevator", "x-cm", "altitude"])
def test_each_ranged_option_row_by_row(ranged: list[str], other: list[str], key: str) -> None:
    head, rows = rows_of("cessna182", *ranged, *other)
    assert head["swept"] == [key]
    option = ranged[0]
    values = [r[key] for r in rows]
    assert len(set(values)) == len(values) > 2
    for r in rows:
        assert_row_is_single(r, ["cessna182", option, repr(r[key]), *other])


def test_set_ranges_cartesian_product_each_row_carries_its_values() -> None:
    head, rows = rows_of("cessna182", "--speed", "150", "--set", "mass.weight=2000:2600:200",
                         "--set", "mass.x_cm=-0.05,0,0.05")
    assert head["set"] == ["mass.weight", "mass.x_cm"] and head["swept"] == ["mass.weight", "mass.x_cm"]
    combos = [(r["mass.weight"], r["mass.x_cm"]) for r in rows]
    assert combos == [(w, x) for w in (2000.0, 2200.0, 2400.0, 2600.0) for x in (-0.05, 0.0, 0.05)]
    for r in rows:
        assert r["x_cm"] == r["mass.x_cm"]
        assert_row_is_single(r, ["cessna182", "--speed", "150", "--set", f"mass.weight={r['mass.weight']}",
                                 "--set", f"mass.x_cm={r['mass.x_cm']}"])


def test_set_range_with_units_and_a_trim_range() -> None:
    _, rows = rows_of("cessna182", "--speed", "140,180", "--set", "mass.weight=10000 N:11000 N:1000 N")
    assert len(rows) == 4
    assert rows[0]["mass.weight"] == pytest.approx(10000 / 4.4482216152605, rel=1e-9)  # lb, a bare number's unit
    assert [r["V_ft_s"] for r in rows] == [140.0, 180.0, 140.0, 180.0]  # the --set values vary slowest
    assert_row_is_single(rows[3], ["cessna182", "--speed", "180", "--set", "mass.weight=11000 N"])


def test_csv_one_row_per_point_and_nothing_else_on_stdout() -> None:
    r = run("cessna182", "--throttle", "20,100", "--set", "mass.weight=2400,2600", "--csv", "-")
    assert r.exit_code == 0, r.stderr
    table = list(csv.DictReader(io.StringIO(r.stdout)))
    assert len(table) == 4
    assert list(table[0])[:4] == ["mass.weight", "solved", "kind", "V_ft_s"]
    assert [t["solved"] for t in table] == ["False", "True", "False", "True"]
    assert table[0]["alpha_deg"] == "" and "at least" in table[0]["reason"]
    assert float(table[1]["residual_along_lb"]) == pytest.approx(0.0, abs=1e-9)
    _, rows = rows_of("cessna182", "--throttle", "20,100", "--set", "mass.weight=2400,2600")
    assert float(table[3]["elevator_deg"]) == rows[3]["elevator_deg"]  # full precision


def test_jsonl_to_a_file_and_to_stdout(tmp_path: Path) -> None:
    target = tmp_path / "rows.jsonl"
    target.write_text("old\n")
    os.chmod(target, 0o640)
    r = run("cessna182", "--speed", "120:200:20", "--jsonl", str(target))
    assert r.exit_code == 0, r.stderr
    lines = target.read_text().splitlines()
    assert len(lines) == 5 and all(json.loads(line)["solved"] for line in lines)
    assert os.stat(target).st_mode & 0o777 == 0o640  # replaced, mode kept
    assert "alpha" in r.stdout  # the table still on stdout
    out = run("cessna182", "--speed", "120:200:20", "--jsonl", "-")
    assert [json.loads(line) for line in out.stdout.splitlines()] == [json.loads(line) for line in lines]
    assert list(tmp_path.iterdir()) == [target]  # no temporary file left


def test_table_fits_80_columns() -> None:
    r = run("cessna182", "--speed", "60:300:10", "--set", "mass.weight=2000,2650", columns=80)
    assert r.exit_code == 0, r.stderr
    assert max(len(line) for line in r.stdout.splitlines()) <= 80
    assert "mass.weight" in r.stdout and "no trim" not in r.stdout and "of 50 rows shown" in r.stdout


def test_png_curves(tmp_path: Path) -> None:
    target = tmp_path / "curves.png"
    r = run("cessna182", "--speed", "80:280:10", "--set", "mass.weight=2200,2650", "--png", str(target))
    assert r.exit_code == 0, r.stderr
    assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_none_solved_exits_1_after_the_rows() -> None:
    r = run("cessna182", "--throttle", "10,20", "--json")
    assert r.exit_code == 1
    assert [x["solved"] for x in json.loads(r.stdout)["rows"]] == [False, False]
    assert "no trim at any of the 2 points" in r.stderr and "Traceback" not in r.stderr


def test_single_value_with_csv_is_one_row() -> None:
    r = run("cessna182", "--throttle", "100", "--csv", "-")
    assert r.exit_code == 0
    rows = list(csv.DictReader(io.StringIO(r.stdout)))
    ref = json.loads(single("cessna182", "--throttle", "100").stdout)
    # full precision: the single trim (solved in floats) and the batch (in arrays) agree to rounding
    assert len(rows) == 1 and float(rows[0]["alpha_deg"]) == pytest.approx(ref["alpha_deg"], rel=1e-12, abs=0)


@pytest.mark.parametrize("args", [
    ["--speed", "100:-5:10"],
    ["--speed", "-10,100"],
    ["--gamma", "0:100:10", "--speed", "150"],
    ["--elevator", "0,90", "--throttle", "100"],
    ["--throttle", "-5,100"],
    ["--altitude", "0:70000:10000", "--speed", "150"],
    ["--altitude", "0,1000", "--density", "0.002", "--speed", "150"],
    ["--x-cm", "0,5", "--throttle", "100"],
    ["--speed", "150", "--set", "mass.weight=2000:abc:1"],
    ["--speed", "150", "--set", "mass.weight=-5,100"],
    ["--speed", "150", "--set", "mass.weight=2000,2100", "--set", "mass.weight=1,2"],
    ["--speed", "150", "--png", "x.png"],
    ["--speed", "150,160", "--csv", "-", "--jsonl", "-"],
    ["--speed", "150,160", "--glide", "--throttle", "1,2"],
], ids=lambda a: " ".join(a))
def test_bad_ranges_exit_2_with_one_line(args: list[str], tmp_path: Path) -> None:
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        r = run("cessna182", *args)
    finally:
        os.chdir(cwd)
    assert r.exit_code == 2, r.stdout + r.stderr
    assert r.stderr.count("\n") == 1 and "Traceback" not in r.stderr
    assert list(tmp_path.iterdir()) == []


def test_a_bad_set_value_names_its_set() -> None:
    r = run("cessna182", "--speed", "150", "--set", "mass.weight=2000,-5")
    assert r.exit_code == 2 and "--set mass.weight=-5" in r.stderr and "positive" in r.stderr


def test_streamed_bytes_are_the_json_rows_written_one_by_one() -> None:
    """--csv and --jsonl (written from columns) are the --json rows put through the row-at-a-time writers."""
    from aerotool.output.rows import csv_lines, jsonl_lines
    from aerotool.output.trim_view import csv_columns, csv_record

    args = ["transport", "--throttle", "0.1:0.5:0.1", "--x-cm", "-0.25,0", "--set", "aero.CM_q=-10,-20"]
    _, rows = rows_of(*args)
    assert {r["solved"] for r in rows} == {True, False} and any(r["other_solutions"] for r in rows)
    assert any(r["warnings"] for r in rows)
    out = run(*args, "--csv", "-")
    assert out.exit_code == 0, out.stderr
    assert out.stdout_bytes == csv_lines(csv_columns(["aero.CM_q"]), [], header=True) + csv_lines(
        csv_columns(["aero.CM_q"]), [csv_record(r) for r in rows])
    assert run(*args, "--jsonl", "-").stdout_bytes == jsonl_lines(rows)

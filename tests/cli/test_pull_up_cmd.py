"""`trim --load-factor`: the pull-up's keys, its table, its one-line errors; pull-up rows of ranges."""

from __future__ import annotations

import csv
import io
import json
import math

import pytest
from typer.testing import CliRunner

from aerotool.cli.app import app


def test_pull_up_json_has_n_q_and_elevator_per_g() -> None:
    r = CliRunner().invoke(app, ["trim", "cessna182", "--speed", "200", "--load-factor", "2", "--json"])
    assert r.exit_code == 0, r.stderr
    d = json.loads(r.stdout)
    assert d["kind"] == "pull-up" and d["load_factor"] == 2.0
    assert abs(d["q_deg_s"] - 57.29577951308232 * 32.2 / 200.0) < 1e-9   # (n - 1) g / V in deg/s
    level = json.loads(CliRunner().invoke(app, ["trim", "cessna182", "--speed", "200", "--json"]).stdout)
    assert abs(d["elevator_per_g_deg"] - (d["elevator_deg"] - level["elevator_deg"])) < 1e-9  # n - 1 = 1
    assert "load_factor" not in level


def test_pull_up_table_and_errors() -> None:
    r = CliRunner().invoke(app, ["trim", "cessna182", "--speed", "200", "--load-factor", "2"], env={"COLUMNS": "80"})
    assert r.exit_code == 0 and "elevator per g [deg/g]" in r.stdout and "pull-up trim" in r.stdout
    for args, words in ((["--gamma", "3"], "gamma = 0"), ([], "above 0")):
        bad = CliRunner().invoke(app, ["trim", "cessna182", "--speed", "200", *args, "--load-factor",
                                       "2" if args else "0"])
        assert bad.exit_code == 2 and bad.stderr.count("\n") == 1 and bad.stderr.startswith("aerotool: error: --load")
        assert words in bad.stderr


# --- pull-up rows (issue 12): ranges with --load-factor, and --load-factor itself as a list or range -----------

PULL_UP_KEYS = ("load_factor", "q_deg_s", "elevator_per_g_deg")


def _trim(*args: str):  # type: ignore[no-untyped-def]
    return CliRunner().invoke(app, ["trim", *args])


def _rows(*args: str) -> tuple[dict, list[dict]]:
    r = _trim(*args, "--json")
    assert r.exit_code == 0, r.stderr
    data = json.loads(r.stdout)
    return data, data["rows"]


def _assert_row_is_single(row: dict, args: list[str]) -> None:
    """The row's pull-up keys and flight quantities equal `trim ARGS --json` (no pull-up keys at n = 1)."""
    one = _trim(*args, "--json")
    assert one.exit_code == 0, one.stderr
    ref = json.loads(one.stdout)
    for key in ("V_ft_s", "alpha_deg", "elevator_deg", "throttle", "thrust_lb", "CL", "kind"):
        assert row[key] == (ref[key] if isinstance(ref[key], str) else pytest.approx(ref[key], rel=1e-9)), key
    if row["load_factor"] == 1.0:
        assert not set(PULL_UP_KEYS) & set(ref)
        assert row["q_deg_s"] == 0.0 and row["elevator_per_g_deg"] is None
        return
    for key in PULL_UP_KEYS:
        assert row[key] == pytest.approx(ref[key], rel=1e-9, abs=1e-12), key


def test_speed_range_of_pull_ups_every_row_is_the_single_trim() -> None:
    head, rows = _rows("cessna182", "--load-factor", "2", "--speed", "150:250:10")
    assert len(rows) == 11 and head["swept"] == ["V_ft_s"]
    for r in rows:
        assert r["kind"] == "pull-up" and list(r)[-3:] == list(PULL_UP_KEYS)
        assert r["q_deg_s"] == pytest.approx(math.degrees(32.2 / r["V_ft_s"]), rel=1e-12)  # (n - 1) g / V
        _assert_row_is_single(r, ["cessna182", "--load-factor", "2", "--speed", repr(r["V_ft_s"])])


def test_load_factor_range_with_speeds_every_row_is_the_single_trim() -> None:
    head, rows = _rows("cessna182", "--load-factor", "1:3:0.5", "--speed", "180,220")
    assert head["swept"] == ["load_factor", "V_ft_s"]
    assert [(r["load_factor"], r["V_ft_s"]) for r in rows] == [(n, v) for n in (1, 1.5, 2, 2.5, 3) for v in (180, 220)]
    for r in rows:
        _assert_row_is_single(r, ["cessna182", "--load-factor", repr(r["load_factor"]), "--speed", repr(r["V_ft_s"])])
    # the elevator per g at one speed hardly depends on n (the model is linear but for the drag and thrust)
    per_g = [r["elevator_per_g_deg"] for r in rows if r["V_ft_s"] == 180 and r["load_factor"] > 1]
    assert max(per_g) - min(per_g) < 0.05 * abs(per_g[0])


def test_pull_up_rows_in_csv_and_jsonl_equal_the_json_rows() -> None:
    args = ["cessna182", "--load-factor", "1.5,2.5", "--throttle", "150:250:50"]
    _, rows = _rows(*args)
    table = list(csv.DictReader(io.StringIO(_trim(*args, "--csv", "-").stdout)))
    lines = [json.loads(x) for x in _trim(*args, "--jsonl", "-").stdout.splitlines()]
    assert len(table) == len(lines) == len(rows) == 6
    assert list(table[0])[-3:] == list(PULL_UP_KEYS)
    for r, c, j in zip(rows, table, lines):
        assert j == r
        for key in PULL_UP_KEYS:
            assert (c[key] == "") if r[key] is None else (float(c[key]) == r[key]), key
    solved = [r for r in rows if r["solved"]]
    assert solved and all(r["elevator_per_g_deg"] < 0 for r in solved)
    for r in solved:
        _assert_row_is_single(r, ["cessna182", "--load-factor", repr(r["load_factor"]),
                                  "--throttle", repr(r["throttle"])])


def test_pull_up_table_of_rows_shows_the_elevator_per_g() -> None:
    r = CliRunner().invoke(app, ["trim", "cessna182", "--load-factor", "1:3:1", "--speed", "200"],
                           env={"COLUMNS": "80"})
    assert r.exit_code == 0, r.stderr
    assert "pull-up trims" in r.stdout and "elevator/g" in r.stdout and "[deg/g]" in r.stdout
    assert max(len(line) for line in r.stdout.splitlines()) <= 80


@pytest.mark.parametrize(("args", "words"), [
    (["--load-factor", "0,2", "--speed", "200"], "load factors above 0"),
    (["--load-factor", "2:30:4", "--speed", "200"], "at most 20"),
    (["--load-factor", "2", "--gamma", "0,3", "--speed", "150"], "gamma = 0"),
    (["--load-factor", "1,2", "--elevator", "0", "--throttle", "100"], "gamma = 0"),
    (["--load-factor", "1:2:x", "--speed", "200"], "--load-factor"),
], ids=lambda a: " ".join(a) if isinstance(a, list) else a)
def test_bad_pull_up_ranges_exit_2_with_one_line(args: list[str], words: str) -> None:
    r = _trim("cessna182", *args)
    assert r.exit_code == 2, r.stdout + r.stderr
    assert r.stderr.count("\n") == 1 and r.stderr.startswith("aerotool: error: --load-factor") and words in r.stderr
    assert r.stdout == ""

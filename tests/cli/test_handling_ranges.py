"""``handling`` with lists and ranges: every row against the single-point command, the envelope gate, the outputs.

Each row of a range must be what ``aerotool handling`` prints for that one condition (the
single-point command is run for every row, all keys compared to 1e-10 relative), rows
without a trim carry the single command's reason, and ``--require-level`` fails (exit 3)
exactly when some row is worse than the level asked for or has no trim. The CAP's n/alpha
and the levels are also checked against the aircraft file's numbers and MIL-F-8785C's
Category B limits written out here.
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner, Result

from aerotool.cli.app import app

CESSNA = ["cessna182", "--throttle", "100"]
ENVELOPE = [*CESSNA, "--set", "mass.x_cm=-0.1:0.1:0.05", "--set", "mass.weight=2000,2650"]
GATE = [*CESSNA, "--set", "mass.x_cm=-0.1:0.3:0.1", "--set", "mass.weight=2000,2650"]


def run(*args: str, columns: int = 200) -> Result:
    return CliRunner(env={"COLUMNS": str(columns)}).invoke(app, ["handling", *args])


def rows_of(*args: str) -> tuple[dict, list[dict]]:
    r = run(*args, "--json")
    assert r.exit_code == 0, r.stderr
    data = json.loads(r.stdout)
    return data, data["rows"]


def assert_close(a: Any, b: Any, path: str = "") -> None:
    """Equal structures; floats to 1e-10 relative."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and set(a) <= set(b), path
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
    """The row holds every key of `handling ARGS --json` with the same numbers, or its reason (no trim)."""
    one = run(*args, "--json")
    if one.exit_code == 1:
        assert row["solved"] is False and row["level"] is None and row["trim"] is None
        assert row["reason"] and row["reason"] in one.stderr
        return
    assert one.exit_code == 0, one.stderr
    ref = json.loads(one.stdout)
    assert row["solved"] is True and row["reason"] is None
    assert_close(ref, row)


def test_set_envelope_every_row_is_the_single_rating() -> None:
    head, rows = rows_of(*ENVELOPE)
    assert head["swept"] == ["mass.x_cm", "mass.weight"] and head["category"] == "B"
    assert head["n_rows"] == head["n_solved"] == 10
    assert [(r["mass.x_cm"], r["mass.weight"]) for r in rows] == [
        (x, w) for x in (-0.1, -0.05, 0.0, 0.05, 0.1) for w in (2000.0, 2650.0)]
    for r in rows:
        assert r["trim"]["x_cm"] == r["mass.x_cm"]
        assert_row_is_single(r, [*CESSNA, "--set", f"mass.x_cm={r['mass.x_cm']}",
                                 "--set", f"mass.weight={r['mass.weight']}"])


@pytest.mark.parametrize(("ranged", "other", "key"), [
    (["--speed", "150:250:50"], ["--gamma", "0"], "V_ft_s"),
    (["--x-cm", "-0.2,0,0.2"], ["--throttle", "100"], "x_cm"),
    (["--altitude", "0,8000"], ["--throttle", "100"], "h_ft"),
    (["--gamma", "-3,0,3"], ["--speed", "160"], "gamma_deg"),
], ids=["speed", "x-cm", "altitude", "gamma"])
def test_each_ranged_trim_option_row_by_row(ranged: list[str], other: list[str], key: str) -> None:
    head, rows = rows_of("cessna182", *ranged, *other, "--category", "C")
    assert head["swept"] == [key] and len(rows) >= 2
    for r in rows:
        assert_row_is_single(r, ["cessna182", ranged[0], repr(r[key]), *other, "--category", "C"])


def test_rows_without_trim_say_why_and_do_not_stop_the_others() -> None:
    r = run("cessna182", "--throttle", "20,100,150", "--json")
    assert r.exit_code == 0, r.stderr
    rows = json.loads(r.stdout)["rows"]
    assert [x["solved"] for x in rows] == [False, True, True]
    assert "no trim at 1 of 3 points (throttle=20)" in r.stderr
    for x in rows:
        assert_row_is_single(x, ["cessna182", "--throttle", f"{x['throttle']:g}"])


def test_n_alpha_cap_and_levels_from_the_file_and_the_specification() -> None:
    """n/alpha = qbar S CL_alpha / W with the Cessna file's S = 174 ft^2, CL_alpha = 4.41 /rad and
    rho = 0.002377 slug/ft^3; the levels from the Category B limits (zeta_sp 0.30..2.0 / 0.20..2.0 /
    >= 0.15, CAP 0.085..3.6 / 0.038..10)."""
    _, rows = rows_of(*CESSNA, "--set", "mass.weight=1800:2800:500", "--x-cm", "-0.1,0.1")
    rho, S, CLa = 0.002377, 174.0, 4.41
    for r in rows:
        V, W = r["trim"]["V_ft_s"], r["mass.weight"]
        sp = r["short_period"]
        assert sp["n_alpha_g_per_rad"] == pytest.approx(0.5 * rho * V**2 * S * CLa / W, rel=1e-12)
        assert sp["CAP"] == pytest.approx(sp["wn_rad_s"] ** 2 / sp["n_alpha_g_per_rad"], rel=1e-12)
        zeta, cap = sp["zeta"], sp["CAP"]
        damping = 1 if 0.30 <= zeta <= 2.0 else (2 if 0.20 <= zeta <= 2.0 else (3 if zeta >= 0.15 else 4))
        cap_level = 1 if 0.085 <= cap <= 3.6 else (2 if 0.038 <= cap <= 10.0 else 3)
        assert (sp["level_damping"], sp["level_CAP"]) == (damping, cap_level)
        assert r["level"] == max(damping, cap_level, r["phugoid"]["level"])


def test_gate_exit_codes_over_the_envelope() -> None:
    _, rows = rows_of(*GATE)
    assert max(r["level"] for r in rows) == 2  # the aft cg corners: CAP above Category B's Level 1 band
    assert run(*GATE, "--require-level", "2").exit_code == 0
    assert run(*ENVELOPE, "--require-level", "1").exit_code == 0  # every point Level 1
    gate = run(*GATE, "--require-level", "1")
    assert gate.exit_code == 3
    failing = [r for r in rows if r["level"] > 1]
    assert len(failing) == 3
    last = gate.stderr.strip().splitlines()[-1]
    assert last.startswith("aerotool: criterion not met: Category B: 3 of 10 points are worse than the required "
                           "Level 1 (")
    for r in failing:
        assert f"mass.x_cm={r['mass.x_cm']:.6g} mass.weight={r['mass.weight']:.6g}: Level 2 (CAP)" in last
    assert "Traceback" not in gate.stderr
    assert "mass.x_cm" in gate.stdout  # the table is still printed
    strict = run(*GATE, "--category", "A", "--require-level", "1")
    assert strict.exit_code == 3 and "Category A:" in strict.stderr


def test_gate_fails_on_a_point_without_trim_and_names_at_most_eight() -> None:
    r = run("cessna182", "--throttle", "20,100", "--require-level", "3")
    assert r.exit_code == 3
    assert "1 of 2 points is worse than the required Level 3 or without a trim (throttle=20: no trim)" in r.stderr
    many = run("cessna182", "--throttle", "100", "--x-cm", "-0.3:-0.21:0.01", "--require-level", "1")
    assert many.exit_code == 3
    last = many.stderr.strip().splitlines()[-1]
    assert "10 of 10 points" in last and last.count("x_cm=") == 8 and last.endswith("; ...)")


def test_no_trim_anywhere_is_exit_1_even_with_the_gate() -> None:
    r = run("cessna182", "--throttle", "10,20", "--require-level", "1")
    assert r.exit_code == 1
    assert "no trim at any of the 2 points" in r.stderr


def test_csv_one_row_per_point_full_precision() -> None:
    r = run("cessna182", "--throttle", "20,100", "--set", "mass.weight=2000,2650", "--csv", "-")
    assert r.exit_code == 0, r.stderr
    table = list(csv.DictReader(io.StringIO(r.stdout)))
    assert len(table) == 4
    assert list(table[0])[:4] == ["mass.weight", "solved", "level", "level_damping"]
    assert [t["solved"] for t in table] == ["False", "True", "False", "True"]
    assert table[0]["level"] == "" and table[0]["reason"] and table[0]["throttle"] == "20.0"
    _, rows = rows_of("cessna182", "--throttle", "20,100", "--set", "mass.weight=2000,2650")
    for t, row in zip(table[1::2], rows[1::2]):
        assert float(t["short_period_wn_rad_s"]) == row["short_period"]["wn_rad_s"]
        assert float(t["CAP"]) == row["short_period"]["CAP"]
        assert float(t["phugoid_zeta"]) == row["phugoid"]["zeta"]
        assert float(t["V_ft_s"]) == row["trim"]["V_ft_s"]
        assert int(t["level"]) == row["level"] and int(t["level_CAP"]) == row["short_period"]["level_CAP"]


def test_jsonl_rows_are_the_json_rows(tmp_path: Path) -> None:
    target = tmp_path / "rows.jsonl"
    r = run(*ENVELOPE, "--jsonl", str(target))
    assert r.exit_code == 0, r.stderr
    lines = [json.loads(line) for line in target.read_text().splitlines()]
    _, rows = rows_of(*ENVELOPE)
    assert lines == rows
    assert list(tmp_path.iterdir()) == [target]


def test_single_value_csv_is_one_row_of_the_single_rating(tmp_path: Path) -> None:
    out = tmp_path / "one.csv"
    r = run(*CESSNA, "--csv", str(out))
    assert r.exit_code == 0 and "overall: Level 1" in r.stdout  # the single-point tables as before
    (row,) = list(csv.DictReader(io.StringIO(out.read_text())))
    ref = json.loads(run(*CESSNA, "--json").stdout)
    assert float(row["short_period_zeta"]) == ref["short_period"]["zeta"] and row["level"] == "1"


def test_table_fits_80_columns_and_shows_at_most_40_rows() -> None:
    r = run(*CESSNA, "--set", "mass.x_cm=-0.2:0.2:0.01", "--set", "mass.weight=2000,2650", columns=80)
    assert r.exit_code == 0, r.stderr
    lines = r.stdout.splitlines()
    assert max(len(line) for line in lines) <= 80
    assert "40 of 82 rows shown" in r.stdout and "continued" not in r.stdout
    assert sum(1 for line in lines if line.strip().startswith(("-0.", "0."))) == 40


def test_level_maps_are_written(tmp_path: Path) -> None:
    two, one = tmp_path / "map.png", tmp_path / "line.svg"
    assert run(*ENVELOPE, "--png", str(two)).exit_code == 0
    assert two.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert run(*CESSNA, "--x-cm", "-0.2:0.2:0.05", "--png", str(one)).exit_code == 0
    assert b"<svg" in one.read_bytes()[:400]


def test_bad_range_and_two_stdout_outputs_exit_2_before_any_work(tmp_path: Path,
                                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    for args in (["--x-cm", "0.1:0.2:0"], ["--set", "mass.weight=2000,-5"], ["--json", "--csv", "-"]):
        r = run(*CESSNA, *args, "--set", "mass.x_cm=0,0.1", "--png", "m.png")
        assert r.exit_code == 2, args
        assert len(r.stderr.strip().splitlines()) == 1 and "Traceback" not in r.stderr
    assert list(tmp_path.iterdir()) == []


def test_a_range_is_rated_in_batches_not_by_single_ratings(monkeypatch: pytest.MonkeyPatch) -> None:
    import aerotool.core.handling as core_handling
    import aerotool.core.linear as core_linear

    def refuse(*args: object, **kwargs: object) -> None:
        raise AssertionError("a single-point call")

    monkeypatch.setattr(core_handling, "handling_qualities", refuse)
    monkeypatch.setattr(core_handling, "linearize", refuse)
    monkeypatch.setattr(core_linear, "linearize", refuse)
    _, rows = rows_of(*ENVELOPE)
    assert len(rows) == 10 and all(r["level"] == 1 for r in rows)

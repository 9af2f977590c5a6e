"""``simulate`` with lists and ranges: every combination flown, one summary row per flight.

Each row is checked against the single-flight command with that row's values.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest
from typer.testing import CliRunner, Result

from aerotool.cli.app import app


def run(*args: str) -> Result:
    return CliRunner().invoke(app, list(args))


def ok(result: Result) -> Result:
    assert result.exit_code == 0, result.output
    return result


def single(*args: str) -> dict:
    return json.loads(ok(run("simulate", "cessna182", *args, "--json")).stdout)


def test_a_cg_range_flies_every_position_and_each_row_is_the_single_flight() -> None:
    out = json.loads(ok(run("simulate", "cessna182", "--throttle", "100", "--perturb", "alpha=1", "--set",
                            "mass.x_cm=0:0.1:0.05", "--duration", "20", "--json")).stdout)
    assert out["mode"] == "batch" and out["swept"] == ["x_cm"] and out["flights"] == 3
    assert [r["x_cm"] for r in out["rows"]] == [0.0, 0.05, 0.1]
    for row in out["rows"]:
        ref = single("--throttle", "100", "--perturb", "alpha=1", "--x-cm", repr(row["x_cm"]), "--duration", "20")
        assert row["completed"] and row["t_end_s"] == ref["t_end_s"]
        for key, value in ref["final"].items():
            if key in row["final"]:
                assert row["final"][key] == pytest.approx(value, rel=1e-8, abs=1e-9)
        assert row["min"]["alpha_deg"] == pytest.approx(ref["min"]["alpha_deg"], rel=1e-8)
        assert row["trim"]["elevator_deg"] == pytest.approx(ref["trim"]["elevator_deg"], rel=1e-10)


def test_the_product_of_ranges_and_csv_outputs(tmp_path: Path) -> None:
    summary, folder, png = tmp_path / "rows.csv", tmp_path / "flights", tmp_path / "png"
    ok(run("simulate", "cessna182", "--throttle", "100,150", "--elevator-input", "step:-1:1:1@2s", "--duration", "10",
           "--csv", str(summary), "--png", str(png)))
    with summary.open() as fh:
        rows = list(csv.DictReader(fh))
    assert [(r["throttle"], r["elevator_step_deg"]) for r in rows] == [
        ("100.0", "-1.0"), ("100.0", "0.0"), ("100.0", "1.0"), ("150.0", "-1.0"), ("150.0", "0.0"), ("150.0", "1.0")]
    ref = single("--throttle", "150", "--elevator-input", "step:1@2s", "--duration", "10")
    assert float(rows[-1]["final_V_ft_s"]) == pytest.approx(ref["final"]["V_ft_s"], rel=1e-8)
    assert (png / "flights.png").read_bytes()[:4] == b"\x89PNG"
    ok(run("simulate", "cessna182", "--throttle", "100", "--perturb", "alpha=0,2", "--duration", "5",
           "--csv", f"{folder}/"))
    assert sorted(p.name for p in folder.iterdir()) == ["perturb_alpha_deg=0.csv", "perturb_alpha_deg=2.csv"]


def test_a_flight_that_hits_the_ground_is_reported_in_its_row() -> None:
    out = json.loads(ok(run("simulate", "cessna182", "--glide", "--perturb", "h=-4700,0", "--duration", "60",
                            "--json")).stdout)
    low, high = out["rows"]
    assert low["stopped_by"] == "ground" and low["t_end_s"] < 60 and low["events"][0]["kind"] == "ground"
    assert low["solved"] and low["reason"] is None  # ground contact is an event, not a failure
    assert high["completed"] and high["t_end_s"] == 60


"""``simulate`` batches with --x-cm ranges, wind, gusts, turbulence and schedules, and batches where flights fail.

Every batched flight is checked against the single-flight command with that flight's values
(a different code path: the scalar derivative stepped in pure Python): each column of its
time history within 1e-9 of that column's range over the flight.
"""

from __future__ import annotations

import csv
import io
import json
import re
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner, Result

from aerotool.cli.app import app

FLOORS = {"V_ft_s": 1.0, "p_ft": 1.0, "h_ft": 1.0, "alpha_deg": 0.0573, "theta_deg": 0.0573, "gamma_deg": 0.0573,
          "q_deg_s": 0.0573}
"""Smallest scale of a column (1 ft/s, 1 ft, 1e-3 rad, 1e-3 rad/s), as the core tests use."""


def run(*args: str) -> Result:
    return CliRunner().invoke(app, list(args))


def ok(result: Result) -> Result:
    assert result.exit_code == 0, (result.stdout, result.stderr)
    return result


def columns(text: str) -> dict[str, np.ndarray]:
    rows = list(csv.DictReader(io.StringIO(text)))
    return {k: np.array([float(r[k]) if r[k] != "" else np.nan for r in rows]) for k in rows[0]}


def same_flight(batch: dict[str, np.ndarray], single: dict[str, np.ndarray], rel: float = 1e-9) -> None:
    """The same columns and samples, every value within `rel` of its column's scale."""
    assert list(batch) == list(single)
    np.testing.assert_array_equal(batch["t_s"], single["t_s"])
    for key, ref in single.items():
        scale = max(float(np.nanmax(np.abs(ref))), FLOORS.get(key, 1e-3))
        err = float(np.nanmax(np.abs(batch[key] - ref))) / scale
        assert err < rel, (key, err)


def single_csv(*args: str) -> dict[str, np.ndarray]:
    return columns(ok(run("simulate", *args, "--csv", "-")).stdout)


def batch_csvs(tmp_path: Path, *args: str) -> tuple[Result, dict[str, dict[str, np.ndarray]]]:
    folder = tmp_path / "flights"
    result = ok(run("simulate", *args, "--csv", f"{folder}/"))
    return result, {p.name: columns(p.read_text()) for p in sorted(folder.iterdir())}


def test_an_x_cm_range_flies_one_flight_per_position_each_the_single_flight(tmp_path: Path) -> None:
    common = ("cessna182", "--throttle", "100", "--elevator-input", "doublet:2deg@2s,1s", "--duration", "20")
    _, flights = batch_csvs(tmp_path, *common, "--x-cm", "-0.1:0.1:0.1")
    assert sorted(flights) == ["x_cm=-0.1.csv", "x_cm=0.1.csv", "x_cm=0.csv"]
    for x in ("-0.1", "0", "0.1"):
        same_flight(flights[f"x_cm={x}.csv"], single_csv(*common, "--x-cm", x))
    out = json.loads(ok(run("simulate", *common, "--x-cm", "0,0.1", "--json")).stdout)
    assert out["swept"] == ["x_cm"] and [r["x_cm"] for r in out["rows"]] == [0.0, 0.1]
    assert out["n_solved"] == 2 and all(r["solved"] and r["reason"] is None for r in out["rows"])


def test_a_batch_flies_wind_shear_and_gusts_as_the_single_flights(tmp_path: Path) -> None:
    air = ("--wind", "20kt,-2ft/s", "--wind-shear", "2kt/1000ft", "--gust", "1-cos:15ft/s@3s,400ft",
           "--gust-u", "1-cos:-10ft/s@8s,2.5s", "--duration", "20")
    _, flights = batch_csvs(tmp_path, "cessna182", "--throttle", "90,170", "--x-cm", "0.05", *air)
    assert sorted(flights) == ["throttle=170.csv", "throttle=90.csv"]
    for th in ("90", "170"):
        single = single_csv("cessna182", "--throttle", th, "--x-cm", "0.05", *air)
        assert "w_gust_ft_s" in single and np.max(single["w_gust_ft_s"]) > 14.0
        same_flight(flights[f"throttle={th}.csv"], single)
    out = json.loads(ok(run("simulate", "cessna182", "--throttle", "90,170", *air, "--json")).stdout)
    durations = [r["wind"]["gusts"][0]["duration_s"] for r in out["rows"]]
    speeds = [r["trim"]["V_ft_s"] for r in out["rows"]]
    assert durations == pytest.approx([400.0 / v for v in speeds])  # each flight flies the gust at its own speed
    assert all(r["load_factor"]["max_g"] > 1.1 for r in out["rows"])


def test_a_turbulent_batch_prints_one_seed_and_each_flight_is_the_single_flight_with_it(tmp_path: Path) -> None:
    common = ("cessna182", "--turbulence", "moderate", "--duration", "15")
    result, flights = batch_csvs(tmp_path, *common, "--throttle", "100,150")
    seeds = re.findall(r"turbulence seed (\d+)", result.stderr)
    assert len(seeds) == 1 and "the same for every flight" in result.stderr
    for th in ("100", "150"):
        same_flight(flights[f"throttle={th}.csv"], single_csv(*common, "--throttle", th, "--seed", seeds[0]))
    seeded = ok(run("simulate", *common, "--throttle", "100,150", "--seed", "5", "--json"))
    assert "turbulence seed" not in seeded.stderr
    assert {r["wind"]["turbulence"]["seed"] for r in json.loads(seeded.stdout)["rows"]} == {5}


def test_a_batch_flies_a_schedule_read_once_from_standard_input(tmp_path: Path) -> None:
    schedule = "t,elevator_deg,throttle\n0,1.6,100\n3,1.6,100\n3,0.6,100\n8,2,140\n20,2,140\n"
    (tmp_path / "s.csv").write_text(schedule)
    folder = tmp_path / "flights"
    result = CliRunner().invoke(app, ["simulate", "cessna182", "--throttle", "100", "--perturb", "alpha=0,1",
                                      "--schedule", "-", "--duration", "20", "--csv", f"{folder}/"], input=schedule)
    assert result.exit_code == 0, result.stderr
    for a in ("0", "1"):
        batch = columns((folder / f"perturb_alpha_deg={a}.csv").read_text())
        same_flight(batch, single_csv("cessna182", "--throttle", "100", "--perturb", f"alpha={a}", "--schedule",
                                      str(tmp_path / "s.csv"), "--duration", "20"))
        assert batch["throttle"][-1] == 140.0 and batch["elevator_deg"][-1] == 2.0


def test_flights_without_a_trim_say_why_in_their_rows_and_the_others_fly(tmp_path: Path) -> None:
    args = ("cessna182", "--elevator", "0", "--set", "mass.x_cm=-0.4:0.4:0.2", "--duration", "10")
    result = ok(run("simulate", *args, "--json"))
    out = json.loads(result.stdout)
    rows = {r["mass.x_cm"] if "mass.x_cm" in r else r["x_cm"]: r for r in out["rows"]}
    failed = [x for x, r in rows.items() if not r["solved"]]
    assert failed and len(failed) < len(rows) and out["n_solved"] == len(rows) - len(failed)
    assert f"{len(failed)} of {len(rows)} flights have no result" in result.stderr
    for x in failed:
        assert f"x_cm={x:g}: no trim" in result.stderr
        single = run("simulate", "cessna182", "--elevator", "0", "--x-cm", repr(x), "--duration", "10", "--json")
        assert single.exit_code == 1
        assert rows[x]["reason"] in single.stderr and rows[x]["final"] is None
    for x in set(rows) - set(failed):
        ref = json.loads(ok(run("simulate", "cessna182", "--elevator", "0", "--x-cm", repr(x), "--duration", "10",
                                "--json")).stdout)
        assert rows[x]["trim"]["V_ft_s"] == pytest.approx(ref["trim"]["V_ft_s"], rel=1e-10)
        assert rows[x]["final"]["h_ft"] == pytest.approx(ref["final"]["h_ft"], rel=1e-9)
    summary = tmp_path / "rows.csv"
    ok(run("simulate", *args, "--csv", str(summary)))
    with summary.open() as fh:
        table = list(csv.DictReader(fh))
    assert [r["solved"] for r in table] == [str(rows[x]["solved"]) for x in sorted(rows)]
    assert all(r["reason"].startswith("no ") for r in table if r["solved"] == "False")


def test_an_integration_failure_of_one_variant_is_its_row(tmp_path: Path) -> None:
    result = ok(run("simulate", "cessna182", "--throttle", "100", "--perturb", "alpha=1", "--set",
                    "mass.pitch_inertia=0.001,1346", "--duration", "10", "--json"))
    tiny, real = json.loads(result.stdout)["rows"]
    assert not tiny["solved"] and tiny["reason"].startswith("stiff: the step size fell below 1e-05 s")
    assert real["solved"] and real["completed"] and real["t_end_s"] == 10.0
    assert "mass.pitch_inertia=0.001: failed" in result.stderr


def test_a_flight_that_leaves_the_model_has_no_result_but_keeps_its_record() -> None:
    result = ok(run("simulate", "cessna182", "--throttle", "100", "--perturb", "alpha=1", "--x-cm", "-0.3,0",
                    "--duration", "30", "--json"))
    diverged, fine = json.loads(result.stdout)["rows"]
    assert not diverged["solved"] and diverged["left_model"] and diverged["stopped_by"] == "alpha"
    assert diverged["reason"].startswith("|alpha| reached 60 deg") and diverged["t_end_s"] < 30
    assert diverged["max"]["alpha_deg"] == pytest.approx(60.0)
    assert fine["solved"] and fine["completed"]
    assert "x_cm=-0.3: left model (alpha)" in result.stderr


def test_no_flight_with_a_result_is_exit_1_with_the_first_reason() -> None:
    result = run("simulate", "cessna182", "--throttle", "30,40", "--duration", "5")
    assert result.exit_code == 1
    last = result.stderr.strip().splitlines()[-1]
    assert last.startswith("aerotool: no solution: none of the 2 flights has a result; the first (throttle=30): "
                           "no level flight trim")
    assert "Traceback" not in result.stderr

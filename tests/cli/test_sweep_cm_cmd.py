"""`aerotool sweep-cm`: static trim per x_cm (exercise 16 (l)-(o)) and full trim (19 (b))."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
from typer.testing import CliRunner

from aerotool.cli.app import app

runner = CliRunner()


def test_static_sweep_matches_closed_form(cessna):
    r = runner.invoke(app, ["sweep-cm", "cessna182", "--x-cm", "-0.1:0.3:0.05", "--json"])
    assert r.exit_code == 0, r.stderr
    data = json.loads(r.stdout)
    a = cessna.aero
    for row in data["rows"]:
        x = row["x_cm"]
        alpha = -(a.CM0 - a.CL0 * x) / (a.CM_alpha - a.CL_alpha * x)       # CM0 + CMa a - CL x = 0
        CL = a.CL0 + a.CL_alpha * alpha
        assert row["alpha_deg"] == pytest.approx(np.degrees(alpha), abs=1e-10)
        assert row["CL"] == pytest.approx(CL, abs=1e-12)
        assert row["CD"] == pytest.approx(a.CD_min + a.k * CL**2, abs=1e-12)
        assert row["static_margin"] == pytest.approx(x + 0.613 / 4.41, abs=1e-12)


def test_no_trim_at_the_neutral_point_is_a_gap_not_a_spike(tmp_path):
    out = tmp_path / "s.csv"
    r = runner.invoke(app, ["sweep-cm", "cessna182", "--x-cm", "-0.3:0.3:0.01", "--csv", str(out),
                            "--png", str(tmp_path / "s.png")])
    assert r.exit_code == 0
    assert "no trim" in r.stderr
    rows = list(csv.DictReader(out.open()))
    assert list(rows[0])[:6] == ["x_cm", "alpha_deg", "CL", "CD", "L_over_D", "static_margin"]
    near = [row for row in rows if abs(float(row["x_cm"]) + 0.139) < 0.005]
    assert near and all(row["trim"] == "False" and row["alpha_deg"] == "" for row in near)
    assert (tmp_path / "s.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_full_sweep_rows_equal_single_trims(transport, steady_equations):
    r = runner.invoke(app, ["sweep-cm", "transport", "--x-cm", "-0.3,-0.25,0", "--throttle", "0.3", "--json"])
    assert r.exit_code == 0
    rows = json.loads(r.stdout)["rows"]
    for row in rows:
        # each row solves (4.17), written independently in conftest, at its own cg
        res = steady_equations(transport.with_cm(row["x_cm"]), row["V_ft_s"], np.radians(row["alpha_deg"]),
                               np.radians(row["gamma_deg"]), np.radians(row["elevator_deg"]), row["throttle"])
        assert max(abs(v) for v in res) < 1e-6  # degrees in JSON round-trip: ~1e-13 relative
        t = json.loads(runner.invoke(app, ["trim", "transport", "--x-cm", str(row["x_cm"]), "--throttle", "0.3",
                                           "--json"]).stdout)
        assert row["V_ft_s"] == pytest.approx(t["V_ft_s"], rel=1e-12)
        assert row["elevator_deg"] == pytest.approx(t["elevator_deg"], abs=1e-10)
        assert row["n_solutions"] == 1 + len(t["other_solutions"])


def test_bad_range_leaves_no_file(tmp_path):
    out = tmp_path / "s.csv"
    r = runner.invoke(app, ["sweep-cm", "cessna182", "--x-cm", "0.3:-0.3:0.01", "--csv", str(out)])
    assert r.exit_code == 2 and not out.exists()


def test_stability_columns_and_boundary(tmp_path):
    out = tmp_path / "s.csv"
    png = tmp_path / "s.png"
    r = runner.invoke(app, ["sweep-cm", "transport", "--x-cm", "-0.3:-0.2:0.01", "--throttle", "0.3",
                            "--stability", "--json", "--csv", str(out), "--png", str(png)])
    assert r.exit_code == 0, r.stderr
    data = json.loads(r.stdout)
    stab = data["stability"]
    boundary = stab["boundary_x_cm"]
    rows = stab["rows"]
    # the boundary separates the unstable rows (aft) from the stable ones (forward)
    assert all(not row["stable"] for row in rows if row["x_cm"] < boundary)
    assert all(row["stable"] for row in rows if row["x_cm"] > boundary)
    assert all((row["max_real_rad_s"] > 0) != row["stable"] for row in rows)
    assert "dynamic stability boundary" in r.stderr
    header = next(csv.reader(out.open()))
    assert header[-2:] == ["max_real_rad_s", "dynamically_stable"]
    assert (tmp_path / "s-stability.png").read_bytes()[:4] == b"\x89PNG"


def test_stability_needs_a_flight_condition():
    r = runner.invoke(app, ["sweep-cm", "cessna182", "--x-cm", "-0.2:0.2:0.1", "--stability"])
    assert r.exit_code == 2 and "--throttle" in r.stderr

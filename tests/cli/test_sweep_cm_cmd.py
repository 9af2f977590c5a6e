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


# --- compute, render, then write (issue 9); output paths and tables (issue 8) ------------


def test_a_failing_stability_plot_writes_nothing(tmp_path, monkeypatch):
    from aerotool.output import stability_figure

    def broken(*args, **kwargs):
        raise RuntimeError("the plot failed")

    monkeypatch.setattr(stability_figure, "stability_figure", broken)
    out = tmp_path / "s.csv"
    out.write_text("old")
    r = runner.invoke(app, ["sweep-cm", "transport", "--x-cm", "-0.3:-0.2:0.05", "--throttle", "0.3", "--stability",
                            "--csv", str(out), "--png", str(tmp_path / "s.png")])
    assert r.exit_code == 1 and "aerotool: internal error: RuntimeError" in r.stderr
    assert out.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.csv"]


def test_the_stability_sheet_path_is_checked_before_computing(tmp_path):
    # --csv q-stability.png beside --png q.png: both would write q-stability.png
    csv_path, png_path = tmp_path / "q-stability.png", tmp_path / "q.png"
    r = runner.invoke(app, ["sweep-cm", "transport", "--x-cm", "-0.3:-0.2:0.05", "--throttle", "0.3", "--stability",
                            "--csv", str(csv_path), "--png", str(png_path)])
    assert r.exit_code == 2 and "writes there too" in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert list(tmp_path.iterdir()) == []
    (tmp_path / "d-stability.png").mkdir()  # a folder where the sheet must go
    r = runner.invoke(app, ["sweep-cm", "transport", "--x-cm", "-0.3:-0.2:0.05", "--throttle", "0.3", "--stability",
                            "--png", str(tmp_path / "d.png")])
    assert r.exit_code == 2 and "is a directory" in r.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["d-stability.png"]


def test_png_to_stdout_with_stability_is_refused():
    r = runner.invoke(app, ["sweep-cm", "transport", "--x-cm", "-0.3:-0.2:0.05", "--throttle", "0.3", "--stability",
                            "--png", "-"])
    assert r.exit_code == 2 and "two figures" in r.stderr


def test_svg_sheets_by_extension(tmp_path):
    r = runner.invoke(app, ["sweep-cm", "transport", "--x-cm", "-0.3:-0.2:0.05", "--throttle", "0.3", "--stability",
                            "--png", str(tmp_path / "s.svg")])
    assert r.exit_code == 0, r.stderr
    for name in ("s.svg", "s-stability.svg"):
        assert (tmp_path / name).read_bytes().startswith(b"<?xml")


def test_csv_dash_is_stdout_without_a_table():
    r = runner.invoke(app, ["sweep-cm", "transport", "--x-cm", "-0.3,-0.25,0", "--throttle", "0.3", "--stability",
                            "--csv", "-"])
    assert r.exit_code == 0, r.stderr
    rows = list(csv.DictReader(r.stdout.splitlines()))
    assert [float(row["x_cm"]) for row in rows] == [-0.3, -0.25, 0.0]
    assert [row["dynamically_stable"] for row in rows] == ["False", "False", "True"]  # boundary -0.2481
    assert "cg sweep" not in r.stdout
    both = runner.invoke(app, ["sweep-cm", "transport", "--x-cm", "-0.3,0", "--throttle", "0.3", "--csv", "-",
                               "--json"])
    assert both.exit_code == 2 and "standard output" in both.stderr


@pytest.mark.parametrize("x_cm", ["-1e308:1e308:1e300", "0:1e308:1e-308", "-0.3:0.3:1e-300", "1e400", "0,0,0"])
def test_odd_ranges_end_cleanly(x_cm):
    r = runner.invoke(app, ["sweep-cm", "transport", "--x-cm", x_cm, "--throttle", "0.3", "--stability"])
    assert r.exception is None or isinstance(r.exception, SystemExit), r.exception
    assert r.exit_code in (0, 2)
    if r.exit_code == 2:
        assert len(r.stderr.strip().splitlines()) == 1 and "--x-cm" in r.stderr


@pytest.mark.parametrize("columns", ["80", "120"])
@pytest.mark.parametrize("args", [
    ["transport", "--x-cm", "-0.4:0.1:0.05", "--throttle", "0.3", "--stability"],  # exercise 19 (b)
    ["cessna182", "--x-cm", "-0.3:0.3:0.05", "--speed", "200", "--gamma", "3", "--stability"],
    ["cessna182", "--x-cm", "-0.3:0.3:0.01"],
])
def test_tables_never_cut_a_number(columns, args):
    r = CliRunner(env={"COLUMNS": columns}).invoke(app, ["sweep-cm", *args])
    assert r.exit_code == 0, r.stderr
    assert "…" not in r.stdout
    assert max(len(line) for line in r.stdout.splitlines()) <= int(columns)
    if args[0] == "transport":
        assert "+0.0076" in r.stdout  # the answer of exercise 19 (b) at x_cm = -0.25


# --- --set KEY=LIST|RANGE: one x_cm sweep per aircraft variant (issue 11) ----------------------------------------


def sweep_json(*args: str) -> dict:
    r = runner.invoke(app, ["sweep-cm", *args, "--json"])
    assert r.exit_code == 0, r.stderr
    return json.loads(r.stdout)


@pytest.mark.parametrize("base", [
    ["transport", "--x-cm", "-0.3:-0.2:0.02", "--throttle", "0.3", "--stability"],
    ["cessna182", "--x-cm", "-0.2:0.2:0.1"],  # static: no trim at the neutral point
])
def test_every_row_of_a_set_range_is_the_single_variant_sweep(base):
    data = sweep_json(*base, "--set", "mass.weight=150000,170000" if base[0] == "transport" else
                      "aero.CM_alpha=-0.5:-0.7:-0.1")
    key = data["set"][0]
    values = sorted({row[key] for row in data["rows"]}, key=[row[key] for row in data["rows"]].index)
    assert len(values) in (2, 3) and data["n_rows"] == len(data["rows"])
    n = len(data["rows"]) // len(values)
    for k, value in enumerate(values):  # the --set values vary slowest
        single = sweep_json(*base, "--set", f"{key}={value!r}")
        rows = data["rows"][k * n:(k + 1) * n]
        assert all(row[key] == value for row in rows)
        assert [{c: v for c, v in row.items() if c != key} for row in rows] == single["rows"]
        variant = data["variants"][k]
        assert variant[key] == value and variant["x_np"] == single["x_np"]
        assert variant["no_trim_reason"] == single["no_trim_reason"]
        if "stability" in single:
            assert variant["stability"] == single["stability"]


def test_the_variants_neutral_points_are_their_own():
    data = sweep_json("cessna182", "--x-cm", "-0.3:0.3:0.1", "--set", "aero.CM_alpha=-0.5,-0.7")
    assert [v["x_np"] for v in data["variants"]] == pytest.approx([-0.5 / 4.41, -0.7 / 4.41], rel=1e-12)  # (3.25)
    assert list(data) == ["aircraft", "kind", "moment", "fixed", "set", "n_rows", "variants", "rows"]


def test_set_range_csv_rows_carry_the_values(tmp_path):
    out = tmp_path / "s.csv"
    r = runner.invoke(app, ["sweep-cm", "cessna182", "--x-cm", "0,0.1", "--throttle", "100", "--set",
                            "mass.weight=2000:2600:300", "--set", "aero.CM_q=-10,-12", "--csv", str(out)])
    assert r.exit_code == 0, r.stderr
    rows = list(csv.DictReader(out.open()))
    assert list(rows[0])[:3] == ["mass.weight", "aero.CM_q", "x_cm"]
    assert [(float(r["mass.weight"]), float(r["aero.CM_q"]), float(r["x_cm"])) for r in rows] == [
        (w, q, x) for w in (2000.0, 2300.0, 2600.0) for q in (-10.0, -12.0) for x in (0.0, 0.1)]


def test_the_table_shows_the_set_values_of_each_row():
    r = CliRunner(env={"COLUMNS": "100"}).invoke(app, ["sweep-cm", "cessna182", "--x-cm", "-0.1:0.3:0.01",
                                                       "--throttle", "100", "--set", "mass.weight=2000,2600"])
    assert r.exit_code == 0, r.stderr
    lines = r.stdout.splitlines()
    assert "mass.weight" in lines[2] and "[lb]" in lines[3]
    body = [line.split() for line in lines if line.strip().startswith(("2000", "2600"))]
    half = len(body) // 2
    assert 20 <= len(body) <= 40 and [b[0] for b in body] == ["2000"] * half + ["2600"] * half
    assert [b[1] for b in body[:half]] == [b[1] for b in body[half:]]  # each variant at the same x_cm
    assert "0.0000" in [b[1] for b in body]  # the subset keeps the position nearest 0
    assert f"{len(body)} of 82 rows shown" in " ".join(r.stdout.split())
    assert max(len(line) for line in lines) <= 100


@pytest.mark.parametrize("value", ["0,0.1", "0.05", " 0.05"])
def test_the_mass_centre_is_swept_by_x_cm_not_by_set(value):
    """A list, and a single value too (the sweep would overwrite it in every row without a word)."""
    r = runner.invoke(app, ["sweep-cm", "cessna182", "--x-cm", "0,0.1", "--set", f"mass.x_cm={value}"])
    assert r.exit_code == 2 and "--x-cm" in r.stderr and len(r.stderr.strip().splitlines()) == 1


def test_the_sheets_draw_one_curve_per_variant(tmp_path, monkeypatch):
    from aerotool.output import stability_figure, sweep_view

    figures = []

    def keep(fig, fmt="png"):
        fig.canvas.draw()
        figures.append(fig)
        return b"\x89PNG"

    monkeypatch.setattr(sweep_view, "figure_bytes", keep)
    monkeypatch.setattr(stability_figure, "figure_bytes", keep)
    r = runner.invoke(app, ["sweep-cm", "transport", "--x-cm", "-0.4:0.1:0.02", "--throttle", "0.3", "--stability",
                            "--set", "propulsion.thrust_moment_arm=0,2,4", "--png", str(tmp_path / "s.png")])
    assert r.exit_code == 0, r.stderr
    sheet, stab = figures
    legend = [t.get_text() for t in sheet.legends[0].get_texts()]
    assert [t for t in legend if t.startswith("propulsion.")] == [
        "propulsion.thrust_moment_arm=0 ft", "propulsion.thrust_moment_arm=2 ft", "propulsion.thrust_moment_arm=4 ft"]
    (elevator,) = [ax for ax in sheet.axes if ax.get_ylabel() == "trim elevator [deg]"]
    curves = [line for line in elevator.lines if line.get_linestyle() == "-" and len(line.get_xdata()) == 26]
    assert len(curves) == 3 and len({line.get_color() for line in curves}) == 3
    data = sweep_json("transport", "--x-cm", "-0.4:0.1:0.02", "--throttle", "0.3", "--set",
                      "propulsion.thrust_moment_arm=0,2,4")
    for k, line in enumerate(sorted(curves, key=lambda c: c.get_ydata()[0])):  # more arm, more elevator aft
        rows = data["rows"][k * 26:(k + 1) * 26]
        assert line.get_ydata() == pytest.approx([row["elevator_deg"] for row in rows], rel=1e-12)
    stab_legend = [t.get_text() for t in stab.legends[0].get_texts()]
    assert any("=2 ft: dynamic boundary x_cm = -0.24811" in t for t in stab_legend)  # exercise 19 (b)

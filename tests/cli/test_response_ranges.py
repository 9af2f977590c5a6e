"""``response`` with lists and ranges: every row against the single-point command, the rows' outputs, failures.

Each row must hold what ``aerotool response`` prints for that one condition (the transfer
function, the Bode points, the step information, the trim), a row without a trim the single
command's reason; the CSV and JSON Lines hold the JSON rows' numbers; the figure draws one
curve per row (at most ten) labelled by the row's values.
"""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from si_support import FT, TOKEN, keys
from typer.testing import CliRunner, Result

from aerotool.cli.app import app

QUESTION = ["--output", "theta", "--step", "-1", "--duration", "30", "--dt", "0.1", "--frequencies", "0.1,1,10"]
RANGED = ["cessna182", "--throttle", "100", "--speed", "40,150,200", "--set", "mass.x_cm=-0.05,0.05", *QUESTION]
SAME = ("input", "output", "units", "num", "den", "poles", "zeros", "gain", "dc_gain", "states", "frequency_rad_s",
        "magnitude_db", "phase_deg", "kind", "amplitude", "step_info")








def run(*args: str, columns: int = 120) -> Result:
    return CliRunner(env={"COLUMNS": str(columns)}).invoke(app, ["response", *args])


def json_of(*args: str) -> Any:
    r = run(*args, "--json")
    assert r.exit_code == 0, r.stderr
    return json.loads(r.stdout)


def close(a: Any, b: Any, rel: float = 1e-8) -> bool:
    """Nested numbers equal to `rel` (absolute 1e-10 near zero); texts and nulls exactly."""
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(close(a[k], b[k], rel) for k in a)
    if isinstance(a, list):
        return len(a) == len(b) and all(close(x, y, rel) for x, y in zip(a, b))
    if isinstance(a, float) and isinstance(b, float):
        return math.isclose(a, b, rel_tol=rel, abs_tol=1e-10)
    return bool(a == b)


@pytest.fixture(scope="module")
def rows() -> Any:
    return json_of(*RANGED)


def test_every_row_is_the_single_point_command(rows: Any) -> None:
    assert rows["n_rows"] == 6 and rows["n_solved"] == 4
    assert rows["swept"] == ["mass.x_cm", "V_ft_s"] and rows["set"] == ["mass.x_cm"]
    assert (rows["input"], rows["output"]) == ("elevator", "theta")
    for row in rows["rows"]:
        one = run("cessna182", "--throttle", "100", "--speed", repr(row["V_ft_s"]), "--set",
                  f"mass.x_cm={row['mass.x_cm']}", *QUESTION, "--json")
        if not row["solved"]:
            assert one.exit_code == 1 and row["reason"] in one.stderr
            assert row["trim"] is None and row["num"] is None
            continue
        single = json.loads(one.stdout)
        for k in SAME:
            assert close(row[k], single[k]), k
        assert row["trim"]["V_ft_s"] == pytest.approx(single["trim"]["V_ft_s"], rel=1e-12)
        assert row["trim"]["x_cm"] == row["mass.x_cm"]
        assert "t_s" not in row and "y" not in row  # the series: the single command or the figure


def test_rows_order_and_values(rows: Any) -> None:
    got = [(r["mass.x_cm"], r["V_ft_s"]) for r in rows["rows"]]
    assert got == [(x, v) for x in (-0.05, 0.05) for v in (40.0, 150.0, 200.0)]
    assert [r["solved"] for r in rows["rows"]] == [False, True, True] * 2


def test_csv_and_jsonl_hold_the_json_rows(tmp_path: Path, rows: Any) -> None:
    out_csv, out_jsonl = tmp_path / "r.csv", tmp_path / "r.jsonl"
    r = run(*RANGED, "--csv", str(out_csv), "--jsonl", str(out_jsonl))
    assert r.exit_code == 0, r.stderr
    lines = [json.loads(line) for line in out_jsonl.read_text().splitlines()]
    assert close(lines, rows["rows"], rel=1e-15)
    table = list(csv.DictReader(io.StringIO(out_csv.read_text())))
    assert len(table) == 6 and next(iter(table[0])) == "mass.x_cm"
    for flat, row in zip(table, rows["rows"]):
        assert flat["solved"] == str(row["solved"])
        if not row["solved"]:
            assert flat["reason"] == row["reason"] and flat["dc_gain"] == "" and flat["V_ft_s"] == "40.0"
            continue
        assert float(flat["dc_gain"]) == row["dc_gain"] and float(flat["gain"]) == row["gain"]
        for k, (real, imag) in enumerate(row["poles"], start=1):
            assert float(flat[f"pole{k}_re_rad_s"]) == real and float(flat[f"pole{k}_im_rad_s"]) == imag
        assert flat[f"zero{len(row['zeros']) + 1}_re_rad_s"] == ""
        for k in ("peak", "peak_time_s", "steady_state"):
            assert float(flat[k]) == row["step_info"][k]
        assert flat["kind"] == "step" and flat["trim_kind"] == row["trim"]["kind"]
        assert float(flat["V_ft_s"]) == row["trim"]["V_ft_s"] and flat["output_unit"] == "deg"


def test_table() -> None:
    r = run(*RANGED)
    assert r.exit_code == 0, r.stderr
    assert "theta/elevator" in r.stdout and "no result" in r.stdout and "[deg per deg]" in r.stdout
    assert "no result at 2 of 6 points" in " ".join(r.stderr.split())


def test_figure_overlays_the_rows(close_figures: None, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                  rows: Any) -> None:
    import aerotool.output.response_figure as fig_module

    figures: list[Any] = []
    monkeypatch.setattr(fig_module, "figure_bytes", lambda fig, fmt="png": figures.append(fig) or b"\x89PNG")
    r = run(*RANGED, "--png", str(tmp_path / "r.png"))
    assert r.exit_code == 0, r.stderr
    mag, _, time = figures[-1].axes
    labels = [t.get_text() for t in mag.get_legend().get_texts()]
    assert labels == ["mass.x_cm -0.05 cbar, V 150 ft/s", "mass.x_cm -0.05 cbar, V 200 ft/s",
                      "mass.x_cm 0.05 cbar, V 150 ft/s", "mass.x_cm 0.05 cbar, V 200 ft/s"]
    solved = [row for row in rows["rows"] if row["solved"]]
    for line, row in zip(mag.get_lines(), solved):
        assert np.allclose(line.get_ydata(), row["magnitude_db"], rtol=1e-12)
    for line, row in zip(time.get_lines(), solved):
        assert row["step_info"]["steady_state"] > 0  # the peak is then the largest value
        assert np.max(line.get_ydata()) == pytest.approx(row["step_info"]["peak"], rel=1e-12)
    assert time.get_ylabel() == "theta [deg]"


def test_at_most_ten_curves(close_figures: None, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import aerotool.output.response_figure as fig_module

    figures: list[Any] = []
    monkeypatch.setattr(fig_module, "figure_bytes", lambda fig, fmt="png": figures.append(fig) or b"\x89PNG")
    r = run("cessna182", "--throttle", "100", "--x-cm", "-0.2:0.2:0.02", "--output", "q", "--png",
            str(tmp_path / "r.png"), "--units", "si")
    assert r.exit_code == 0, r.stderr
    fig = figures[-1]
    mag = fig.axes[0]  # no step asked: a Bode plot
    assert len(mag.get_lines()) == 10 and "10 of 21 rows" in fig._suptitle.get_text()
    assert mag.get_ylabel() == "magnitude [dB re 1 deg/s per deg]"


def test_si_rows() -> None:
    args = ["cessna182", "--throttle", "100", "--speed", "150,200", "--output", "V", "--step", "1", "--duration", "20"]
    imp, si = json_of(*args), json_of(*args, "--units", "si")
    assert si["throttle_unit"] == "kW" and not [k for k in keys(si) if TOKEN.search(k)]
    for a, b in zip(imp["rows"], si["rows"]):
        assert b["V_m_s"] == pytest.approx(a["V_ft_s"] * FT, rel=1e-14)
        assert b["dc_gain"] == pytest.approx(a["dc_gain"] * FT, rel=1e-12)
        assert b["step_info"]["peak"] == pytest.approx(a["step_info"]["peak"] * FT, rel=1e-12)
        assert b["units"]["output"] == "m/s" and b["poles"] == a["poles"]
    table = run(*args, "--units", "si", columns=100).stdout
    assert "[m/s per deg]" in table and "[m/s]" in table and f"{150 * FT:.2f}" in table
    assert "ft" not in table.replace("left", "")


@pytest.mark.parametrize(("args", "words"), [
    (["--speed", "150,200", "--step", "1", "--compare-nonlinear"], "--compare-nonlinear"),
    (["--jsonl", "-"], "--jsonl"),
    (["--speed", "150,200", "--step", "1", "--impulse", "1"], "not both"),
])
def test_refused(args: list[str], words: str) -> None:
    r = run("cessna182", "--throttle", "100", *args)
    assert r.exit_code == 2 and words in r.stderr and "Traceback" not in r.stderr


def test_no_row_trims() -> None:
    r = run("cessna182", "--throttle", "100", "--speed", "20,30")
    assert r.exit_code == 1 and "no result at any of the 2 points" in r.stderr


def test_a_failing_plot_changes_no_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import aerotool.output.response_figure as fig_module

    def broken(*args: object, **kwargs: object) -> bytes:
        raise RuntimeError("the plot failed")

    monkeypatch.setattr(fig_module, "overlay_figure_bytes", broken)
    old = tmp_path / "old.csv"
    old.write_text("previous results\n", encoding="utf-8")
    r = run("cessna182", "--throttle", "100", "--x-cm", "-0.1,0.1", "--csv", str(old), "--jsonl",
            str(tmp_path / "new.jsonl"), "--png", str(tmp_path / "new.png"))
    assert r.exit_code == 1 and "internal error: RuntimeError" in r.stderr
    assert old.read_text(encoding="utf-8") == "previous results\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["old.csv"]

"""`sweep-cm --units si` (issue 11): the same sweep as the imperial run, every dimensional number times the
exact factor (ft = 0.3048 m, lbf = 4.4482216152605 N, hp = 0.7456998715822702 kW) and labelled so."""

from __future__ import annotations

import csv
import json
import re
from typing import Any

import pytest
from typer.testing import CliRunner

from aerotool.cli.app import app

M_PER_FT = 0.3048
N_PER_LB = 4.4482216152605
KW_PER_HP = 550 * 0.3048 * 4.4482216152605 / 1000  # 745.7 W

runner = CliRunner(env={"COLUMNS": "200"})


@pytest.fixture(autouse=True)
def _imperial_after():
    """Leave imperial units on for the tests that follow (a run with --units si keeps SI in this process)."""
    yield
    from aerotool.output import units

    units.use("imperial")
    units.use_throttle(None)
CLIMB = ["cessna182", "--x-cm", "-0.3:0.3:0.1", "--speed", "200", "--gamma", "3", "--stability"]  # throttle solved
FREE = ["cessna182", "--x-cm", "-0.1:0.3:0.05", "--elevator", "2", "--throttle", "100"]          # V solved


def invoke(args: list[str], system: str) -> Any:
    r = runner.invoke(app, ["sweep-cm", *args, "--units", system])
    assert r.exit_code == 0, r.stderr
    return r


def test_json_rows_are_the_imperial_ones_converted():
    imperial = json.loads(invoke([*CLIMB, "--json"], "imperial").stdout)
    si = json.loads(invoke([*CLIMB, "--json"], "si").stdout)
    assert si["x_np"] == imperial["x_np"] and si["stability"] == imperial["stability"]  # cbar and rad/s
    for a, b in zip(imperial["rows"], si["rows"]):
        assert set(b) == {*a} - {"V_ft_s"} | {"V_m_s"}
        assert b["V_m_s"] == pytest.approx(a["V_ft_s"] * M_PER_FT, rel=1e-15)
        assert b["throttle"] == pytest.approx(a["throttle"] * KW_PER_HP, rel=1e-15)  # engine power, hp -> kW
        assert all(b[k] == a[k] for k in a if k not in ("V_ft_s", "throttle"))


def test_csv_and_jsonl_are_converted_by_column(tmp_path):
    files = {}
    for system in ("imperial", "si"):
        c, j = tmp_path / f"{system}.csv", tmp_path / f"{system}.jsonl"
        invoke([*FREE, "--csv", str(c), "--jsonl", str(j)], system)
        files[system] = (list(csv.DictReader(c.open())), [json.loads(line) for line in j.open()])
    (imp_csv, imp_jsonl), (si_csv, si_jsonl) = files["imperial"], files["si"]
    assert "V_m_s" in si_csv[0] and "V_ft_s" not in si_csv[0]
    for a, b in zip(imp_csv, si_csv):
        assert float(b["V_m_s"]) == pytest.approx(float(a["V_ft_s"]) * M_PER_FT, rel=1e-15)
        assert float(b["throttle"]) == pytest.approx(100 * KW_PER_HP, rel=1e-14)  # the fixed 100 hp
        assert b["alpha_deg"] == a["alpha_deg"] and b["x_cm"] == a["x_cm"]
    for a, b in zip(imp_jsonl, si_jsonl):
        assert b["V_m_s"] == pytest.approx(a["V_ft_s"] * M_PER_FT, rel=1e-15)


def numbers(table: str, header: str) -> list[float]:
    """The numbers of a column of the table, found by the header's position in the first header line."""
    lines = table.splitlines()
    head = next(i for i, line in enumerate(lines) if re.search(rf"\b{re.escape(header)}\b", line))
    end = re.search(rf"\b{re.escape(header)}\b", lines[head]).end()
    out = []
    for line in lines[head + 3:]:
        m = re.match(r"\s*(-?\d+\.\d+)$", line[:end].split("  ")[-1]) if len(line) >= end else None
        if m:
            out.append(float(m.group(1)))
    return out


def test_the_table_shows_m_s_and_kw():
    imperial = invoke(FREE, "imperial").stdout
    si = invoke(FREE, "si").stdout
    assert "[ft/s]" in imperial and "[m/s]" in si and "[ft/s]" not in si
    flat = " ".join(imperial.split()), " ".join(si.split())  # the title may wrap
    assert "throttle 100 hp" in flat[0] and "throttle 74.57 kW" in flat[1]  # the fixed throttle in the title
    v_ft, v_m = numbers(imperial, "V"), numbers(si, "V")
    assert len(v_ft) == 9 and v_m == pytest.approx([v * M_PER_FT for v in v_ft], abs=0.006)  # 5 digits shown
    climb = " ".join(invoke(CLIMB, "si").stdout.split())
    assert "throttle" in climb and "[kW]" in climb and "V 60.96 m/s" in climb  # the power required; 200 ft/s fixed


def captured(monkeypatch: pytest.MonkeyPatch) -> list[Any]:
    """The matplotlib Figures the run draws (rendering replaced by a stub)."""
    from aerotool.output import stability_figure, sweep_view

    figures: list[Any] = []

    def keep(fig: Any, fmt: str = "png") -> bytes:
        fig.canvas.draw()
        figures.append(fig)
        return b"\x89PNG"

    monkeypatch.setattr(sweep_view, "figure_bytes", keep)
    monkeypatch.setattr(stability_figure, "figure_bytes", keep)
    return figures


def words(fig: Any) -> str:
    out = [fig._suptitle.get_text() if fig._suptitle else ""]
    for ax in fig.axes:
        out += [ax.get_xlabel(), ax.get_ylabel(), ax.get_title(), *(t.get_text() for t in ax.texts)]
    for legend in fig.legends:
        out += [t.get_text() for t in legend.get_texts()]
    return "\n".join(out)


def test_the_figures_label_si_units(tmp_path, monkeypatch):
    figures = captured(monkeypatch)
    invoke([*FREE, "--png", str(tmp_path / "f.png")], "si")
    invoke([*CLIMB, "--png", str(tmp_path / "c.png")], "si")
    sheet, climb, stability = figures
    assert "airspeed V [m/s]" in words(sheet) and "ft/s" not in words(sheet) and "throttle 74.57 kW" in words(sheet)
    v_panel = next(ax for ax in sheet.axes if ax.get_ylabel() == "airspeed V [m/s]")
    imperial = captured(monkeypatch)
    invoke([*FREE, "--png", str(tmp_path / "f.png")], "imperial")
    v_ft = next(ax for ax in imperial[0].axes if ax.get_ylabel() == "airspeed V [ft/s]")
    assert v_panel.lines[0].get_ydata() == pytest.approx(v_ft.lines[0].get_ydata() * M_PER_FT, rel=1e-14)
    assert re.search(r"throttle = [\d.]+ to [\d.]+ kW", words(climb))  # the nearly constant power required, noted
    assert "V 60.96 m/s" in words(climb) and "V 60.96 m/s" in words(stability) and "hp" not in words(stability)


def test_set_values_are_converted_in_the_table_and_the_rows():
    args = ["cessna182", "--x-cm", "0,0.1", "--throttle", "100", "--set", "mass.weight=2000,2600"]
    table = invoke(args, "si").stdout
    assert "mass.weight" in table and "[N]" in table
    assert f"{2000 * N_PER_LB:.0f}" in table and f"{2600 * N_PER_LB:.0f}" in table  # 8896 N, 11565 N
    rows = json.loads(invoke([*args, "--json"], "si").stdout)["rows"]
    assert [r["mass.weight"] for r in rows] == pytest.approx([w * N_PER_LB for w in (2000, 2000, 2600, 2600)],
                                                             rel=1e-15)  # the key keeps its name, values in N
    assert "mass.weight=8896.44 N" in invoke([*args, "--stability"], "si").stderr

"""``handling --units si``: the criteria do not change (dimensionless, s, g), the trim and the swept values do.

CAP is per g and s^2 and n/alpha in g/rad in either system; the trim's speed and power, the
swept speeds, heights and ``--set`` values are converted by the exact factors written here.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import pytest
from si_support import FT, HP_KW, LBF, TOKEN, keys
from typer.testing import CliRunner, Result

from aerotool.cli.app import app

IMPERIAL = re.compile(r"\b(ft|ft/s|hp|lb|slug)\b")




def run(*args: str, columns: int = 100) -> Result:
    return CliRunner(env={"COLUMNS": str(columns)}).invoke(app, ["handling", *args])


def json_of(*args: str) -> Any:
    r = run(*args, "--json")
    assert r.exit_code == 0, r.stderr
    return json.loads(r.stdout)




def test_criteria_are_the_same_in_si() -> None:
    imp, si = json_of("cessna182", "--throttle", "100"), json_of("cessna182", "--throttle", "100", "--units", "si")
    assert not [k for k in keys(si) if TOKEN.search(k)]
    for k in ("n_alpha_g_per_rad", "CAP", "CAP_unit", "wn_rad_s", "zeta", "level_damping", "level_CAP"):
        assert si["short_period"][k] == imp["short_period"][k]
    assert si["phugoid"] == imp["phugoid"] and si["criteria"] == imp["criteria"] and si["level"] == imp["level"]
    assert si["trim"]["V_m_s"] == pytest.approx(imp["trim"]["V_ft_s"] * FT, rel=1e-14)
    assert si["trim"]["throttle"] == pytest.approx(imp["trim"]["throttle"] * HP_KW, rel=1e-14)


def test_si_table() -> None:
    r = run("cessna182", "--throttle", "100", "--units", "si")
    assert r.exit_code == 0, r.stderr
    v = json_of("cessna182", "--throttle", "100")["trim"]["V_ft_s"]
    assert f"V = {v * FT:.5g} m/s" in r.stdout and "throttle = 74.57 kW" in r.stdout
    assert "g/rad" in r.stdout and "1/(g s^2)" in r.stdout
    assert not IMPERIAL.search(r.stdout)


def test_si_rows_json_table_and_csv(tmp_path: Path) -> None:
    args = ["cessna182", "--throttle", "100", "--speed", "150,200", "--set", "mass.weight=2000,2600"]
    imp, si = json_of(*args), json_of(*args, "--units", "si")
    assert not [k for k in keys(si) if TOKEN.search(k)]
    assert si["throttle_unit"] == "kW"
    for a, b in zip(imp["rows"], si["rows"]):
        assert b["V_m_s"] == pytest.approx(a["V_ft_s"] * FT, rel=1e-14)
        assert b["mass.weight"] == pytest.approx(a["mass.weight"] * LBF, rel=1e-14)
        assert b["level"] == a["level"] and b["short_period"]["CAP"] == a["short_period"]["CAP"]
    table = run(*args, "--units", "si").stdout
    assert "[m/s]" in table and "[N]" in table and re.search(r"74\.57? kW", table)
    for v in (150, 200):
        assert f"{v * FT:.2f}" in table
    for w in (2000, 2600):
        assert f"{w * LBF:.0f}" in table
    assert not IMPERIAL.search(table)
    out = tmp_path / "rows.csv"
    assert run(*args, "--csv", str(out), "--units", "si").exit_code == 0
    header = out.read_text().splitlines()[0].split(",")
    assert "V_m_s" in header and "h_m" in header and not [c for c in header if TOKEN.search(c)]


def test_si_level_map_axes(close_figures: None, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import aerotool.output.handling_figure as fig_module

    figures: list[Any] = []
    monkeypatch.setattr(fig_module, "figure_bytes", lambda fig, fmt="png": figures.append(fig) or b"\x89PNG")
    r = run("cessna182", "--throttle", "100", "--speed", "150:250:50", "--altitude", "0,3000", "--png",
            str(tmp_path / "m.png"), "--units", "si")
    assert r.exit_code == 0, r.stderr
    ax = figures[-1].axes[0]
    assert ax.get_xlabel() == "airspeed V [m/s]" and ax.get_ylabel() == "height h [m]"
    x0, x1 = ax.get_xlim()
    assert x0 < 150 * FT and 250 * FT < x1 < 150  # the cells in m/s, not ft/s
    y0, y1 = ax.get_ylim()
    assert y0 < 0 < 3000 * FT < y1 < 3000
    assert re.search(r"74\.57? kW", ax.get_title())


def test_tables_share_one_style() -> None:
    out = run("cessna182", "--throttle", "100").stdout
    assert "┏" not in out and "│" not in out  # every table compact, the pilot's notes too
    notes = out[out.index("what it means for the pilot"):]
    assert "\n  short-period damping  the nose" in notes  # the criteria left-aligned beside their notes

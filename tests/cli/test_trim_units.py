"""``trim --units si``: every dimensional number of the table, the rows, the figure and the words, against imperial.

Each SI run is compared with the same run in imperial units: values times the exact factor
(ft = 0.3048 m, lbf = 4.4482216152605 N, hp = 550 ft lbf/s = 0.74569987158227 kW), labels
in SI units, no imperial unit left. The factors are written out here, not taken from the code.
"""

from __future__ import annotations

import csv
import io
import json
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner, Result

from aerotool.cli.app import app
from aerotool.core.trim import trim
from aerotool.core.trim_spec import TrimSpec
from aerotool.output import units

M = 0.3048
N = 4.4482216152605
KW = 550 * M * N / 1000  # 0.74569987158227 kW per hp
KG_M3 = N / M / M**3     # slug/ft^3 -> kg/m^3


def run(*args: str, system: str = "imperial", columns: int = 100) -> Result:
    return CliRunner(env={"COLUMNS": str(columns)}).invoke(app, ["trim", *args, "--units", system])


def both(*args: str) -> tuple[Any, Any]:
    """The JSON of `args` in imperial and in SI units."""
    out = []
    for system in ("imperial", "si"):
        r = run(*args, "--json", system=system)
        assert r.exit_code == 0, r.stderr
        out.append(json.loads(r.stdout))
    return out[0], out[1]


def numbers(text: str) -> list[float]:
    return [float(x) for x in re.findall(r"-?\d+\.\d+|-?\d+", text)]


@pytest.fixture
def si():  # type: ignore[no-untyped-def]
    units.use("si")  # tests/conftest.py puts the display back in imperial units


def test_single_trim_json_in_si() -> None:
    imp, si_ = both("cessna182", "--throttle", "100", "--altitude", "3000")
    assert si_["V_m_s"] == pytest.approx(imp["V_ft_s"] * M, rel=1e-14) and si_["V_kt"] == imp["V_kt"]
    assert si_["thrust_N"] == pytest.approx(imp["thrust_lb"] * N, rel=1e-14)
    assert si_["throttle"] == pytest.approx(100 * KW, rel=1e-14) and si_["throttle_unit"] == "kW"
    assert si_["h_m"] == pytest.approx(3000 * M)
    assert si_["density_kg_m3"] == pytest.approx(imp["density_slug_ft3"] * KG_M3, rel=1e-14)
    assert si_["residual"]["moment_N_m"] == pytest.approx(imp["residual"]["moment_lb_ft"] * N * M, abs=1e-9)
    assert si_["alpha_deg"] == imp["alpha_deg"] and si_["elevator_deg"] == imp["elevator_deg"]
    assert not [k for k in _keys(si_) if re.search(r"_(ft|lb|slug|hp)(_|$)", k)]


def _keys(obj: Any) -> list[str]:
    if isinstance(obj, dict):
        return [k for k, v in obj.items() for k in [k, *_keys(v)]]
    if isinstance(obj, list):
        return [k for v in obj for k in _keys(v)]
    return []


def test_single_trim_table_in_si() -> None:
    imp = run("cessna182", "--throttle", "100").stdout
    si_ = run("cessna182", "--throttle", "100", system="si").stdout
    for label in ("airspeed V [m/s]", "throttle [kW]", "thrust T [N]", "residual pitch [N*m]", "kg/m^3"):
        assert label in si_
    for label in ("ft/s", "[hp]", "[lb]", "lb*ft", "slug"):
        assert label not in si_ and label.strip("[]") in imp
    line = next(x for x in si_.splitlines() if "airspeed V [m/s]" in x)
    v_imp = numbers(next(x for x in imp.splitlines() if "airspeed V [ft/s]" in x))[-1]
    assert numbers(line)[-1] == pytest.approx(v_imp * M, rel=1e-3)  # 182.94 ft/s -> 55.76 m/s
    thrust = numbers(next(x for x in si_.splitlines() if "thrust T [N]" in x))[-1]
    assert thrust == pytest.approx(numbers(next(x for x in imp.splitlines() if "thrust T [lb]" in x))[-1] * N, rel=1e-3)
    kw = numbers(next(x for x in si_.splitlines() if "throttle [kW]" in x))[-1]
    assert kw == pytest.approx(74.57, abs=0.01)


def test_pull_up_in_si() -> None:
    imp, si_ = both("cessna182", "--speed", "200", "--load-factor", "2")
    assert si_["V_m_s"] == pytest.approx(200 * M) and si_["q_deg_s"] == imp["q_deg_s"]
    assert si_["elevator_per_g_deg"] == imp["elevator_per_g_deg"] and si_["load_factor"] == 2.0
    table = run("cessna182", "--speed", "200", "--load-factor", "2", system="si").stdout
    assert "pull-up trim" in table and "[deg/g]" in table and "[m/s]" in table and "ft/s" not in table


def test_ranged_rows_json_csv_and_table_in_si() -> None:
    args = ("cessna182", "--speed", "150:250:50", "--set", "mass.weight=2400,2650", "--load-factor", "1.5")
    imp, si_ = both(*args)
    assert si_["throttle_unit"] == "kW" and len(si_["rows"]) == len(imp["rows"]) == 6
    assert imp["swept"] == ["mass.weight", "V_ft_s"] and si_["swept"] == ["mass.weight", "V_m_s"]  # the rows' keys
    assert all(k in row for row in si_["rows"] for k in si_["swept"])
    for a, b in zip(imp["rows"], si_["rows"]):
        assert b["V_m_s"] == pytest.approx(a["V_ft_s"] * M, rel=1e-14)
        assert b["thrust_N"] == pytest.approx(a["thrust_lb"] * N, rel=1e-14)
        assert b["throttle"] == pytest.approx(a["throttle"] * KW, rel=1e-14)
        assert b["mass.weight"] == pytest.approx(a["mass.weight"] * N, rel=1e-14)
        assert (b["q_deg_s"], b["elevator_per_g_deg"]) == (a["q_deg_s"], a["elevator_per_g_deg"])
    csv_imp = list(csv.DictReader(io.StringIO(run(*args, "--csv", "-").stdout)))
    csv_si = list(csv.DictReader(io.StringIO(run(*args, "--csv", "-", system="si").stdout)))
    assert {"V_m_s", "thrust_N", "h_m", "density_kg_m3", "residual_moment_N_m", "q_deg_s"} <= set(csv_si[0])
    assert not {"V_ft_s", "thrust_lb", "h_ft"} & set(csv_si[0])
    for a, b in zip(csv_imp, csv_si):
        assert float(b["V_m_s"]) == pytest.approx(float(a["V_ft_s"]) * M, rel=1e-14)
        assert float(b["throttle"]) == pytest.approx(float(a["throttle"]) * KW, rel=1e-14)
    jsonl = [json.loads(x) for x in run(*args, "--jsonl", "-", system="si").stdout.splitlines()]
    assert jsonl == si_["rows"]


def test_rows_table_in_si() -> None:
    args = ("cessna182", "--speed", "150:250:50", "--altitude", "0,3000")
    imp = run(*args).stdout.splitlines()
    si_ = run(*args, system="si").stdout.splitlines()
    assert any("[m/s]" in x and "[kW]" in x for x in si_) and any("[m]" in x for x in si_)
    assert not any("ft/s" in x or "[hp]" in x or "[ft]" in x for x in si_)
    data = [(numbers(a), numbers(b)) for a, b in zip(imp, si_) if numbers(a) and "[" not in a and ":" not in a]
    assert len(data) == 6
    for a, b in data:  # h, V, alpha, elevator, throttle, L/D
        h_imp, V_imp, alpha, el, th, ld = a
        assert b == pytest.approx([h_imp * M, V_imp * M, alpha, el, th * KW, ld], rel=2e-3, abs=0.5)
        assert b[2:4] == [alpha, el]


def test_figure_axes_in_si(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The trim curves drawn in SI: the speed axis in m/s (its data x 0.3048), power required in kW."""
    from aerotool.output import trim_figure

    drawn: dict[str, Any] = {}

    def keep(fig: Any, fmt: str = "png") -> bytes:
        drawn[units.current().system] = fig
        return b"figure"

    monkeypatch.setattr(trim_figure, "figure_bytes", keep)
    for system in ("imperial", "si"):
        r = run("cessna182", "--speed", "120:240:20", "--set", "mass.weight=2400,2650", "--png",
                str(tmp_path / f"{system}.png"), system=system)
        assert r.exit_code == 0, r.stderr
    imp, si_ = drawn["imperial"], drawn["si"]
    labels = {ax.get_ylabel(): ax for ax in si_.axes if ax.get_visible()}
    assert {ax.get_xlabel() for ax in si_.axes if ax.get_visible()} == {"airspeed V [m/s]"}
    assert "power required [kW]" in labels and not any(re.search(r"\b(hp|ft|lb)\b", k) for k in labels)
    imp_axes = {ax.get_ylabel(): ax for ax in imp.axes if ax.get_visible()}
    assert "power required [hp]" in imp_axes
    def curves(ax: Any) -> list[Any]:  # the data lines (a limit line spans the axes: x data [0, 1])
        return [line for line in ax.get_lines() if len(line.get_xdata()) > 2]

    lines = list(zip(curves(labels["power required [kW]"]), curves(imp_axes["power required [hp]"]), strict=True))
    assert len(lines) == 2  # one per weight
    for line_si, line_imp in lines:
        assert np.asarray(line_si.get_xdata()) == pytest.approx(np.asarray(line_imp.get_xdata()) * M, rel=1e-12)
        assert np.asarray(line_si.get_ydata()) == pytest.approx(np.asarray(line_imp.get_ydata()) * KW, rel=1e-12,
                                                               nan_ok=True)
    legend = [t.get_text() for t in si_.legends[0].get_texts()]
    assert legend and not any(re.search(r"\b(hp|ft|lb)\b", t) for t in legend)
    title = si_._suptitle.get_text()
    assert not re.search(r"\b(hp|ft|lb)\b", title)


def test_trim_words_in_si(cessna, si) -> None:  # type: ignore[no-untyped-def]
    from aerotool.output.trim_words import fixed_words, point_words, quantity_words

    assert quantity_words("V", 150.0) == "V 45.72 m/s"
    assert quantity_words("throttle", 100.0, "hp") == "throttle 74.57 kW"
    assert quantity_words("throttle", 100.0, "hp", "plain") == "throttle 74.57 kW"
    assert quantity_words("throttle", 0.3, "fraction") == "throttle 0.3000"
    assert fixed_words(TrimSpec.level(throttle=100.0), "hp", "plain") == "gamma 0 deg, throttle 74.57 kW"
    first, second = point_words(trim(cessna, TrimSpec.level(throttle=100.0))).split("\n")
    assert first.startswith("V = 55.761 m/s, alpha = ")  # 182.94 ft/s
    assert second.endswith("throttle = 74.57 kW, x_cm = 0 cbar")


def test_row_names_in_messages_follow_the_display() -> None:
    """Issue 12, item 4: the row named in a range's warning in the units shown (V_ft_s=50 or V_m_s=15.24)."""
    imp = run("cessna182", "--speed", "50,150", "--json")
    si_ = run("cessna182", "--speed", "50,150", "--json", system="si")
    assert imp.exit_code == si_.exit_code == 0
    assert "no trim at 1 of 2 points (V_ft_s=50)" in imp.stderr
    assert "no trim at 1 of 2 points (V_m_s=15.24)" in si_.stderr
    pull = run("cessna182", "--throttle", "100,300", "--load-factor", "2", "--json", system="si")
    assert "the first at throttle=223.71: " in pull.stderr  # 300 hp = 223.71 kW

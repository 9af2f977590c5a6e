"""``response --units si``: G(s) scaled by (output factor)/(input factor), its poles and zeros unchanged.

V/elevator in m/s per deg, h/throttle in m per kW, nz/w_gust in g per m/s; the Bode magnitude
moves by 20 log10 of the factor; the step's amplitude and values, the CSV's column names and the
figure's labels follow. Factors are written out here (1 ft = 0.3048 m, 1 hp = 0.745699871582 kW).
"""

from __future__ import annotations

import csv
import io
import json
import math
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from si_support import FT, HP_KW, TOKEN, keys
from typer.testing import CliRunner, Result

from aerotool.cli.app import app

BASE = ["response", "cessna182", "--throttle", "100"]




def run(*args: str, columns: int = 100) -> Result:
    return CliRunner(env={"COLUMNS": str(columns)}).invoke(app, list(args))


def json_of(*args: str) -> Any:
    r = run(*args, "--json")
    assert r.exit_code == 0, r.stderr
    return json.loads(r.stdout)




CASES = [
    # options, output factor, input factor, SI output unit, SI input unit
    (["--output", "V", "--step", "1"], FT, 1.0, "m/s", "deg"),
    (["--output", "h", "--input", "throttle", "--step", "10"], FT, HP_KW, "m", "kW"),
    (["--output", "nz", "--input", "w_gust", "--step", "10ft/s"], 1.0, FT, "g", "m/s"),
    (["--output", "q", "--input", "throttle", "--impulse", "5"], 1.0, HP_KW, "deg/s", "kW"),
]


@pytest.mark.parametrize(("extra", "f_out", "f_in", "out_unit", "in_unit"), CASES, ids=[c[0][1] for c in CASES])
def test_si_json_is_the_imperial_one_scaled(extra: list[str], f_out: float, f_in: float, out_unit: str,
                                            in_unit: str) -> None:
    args = [*BASE, *extra, "--bode", "--duration", "20", "--dt", "0.1"]
    imp, si = json_of(*args), json_of(*args, "--units", "si")
    assert not [k for k in keys(si) if TOKEN.search(k)]
    k = f_out / f_in
    assert si["units"]["output"] == out_unit and si["units"]["input"] == in_unit
    assert si["units"]["gain"] == f"{out_unit} per {in_unit}"
    assert np.allclose(si["num"], np.array(imp["num"]) * k, rtol=1e-12, atol=0)
    assert si["den"] == imp["den"] and si["poles"] == imp["poles"] and si["zeros"] == imp["zeros"]
    assert si["gain"] == pytest.approx(imp["gain"] * k, rel=1e-12)
    if imp["dc_gain"] is not None:
        assert si["dc_gain"] == pytest.approx(imp["dc_gain"] * k, rel=1e-12)
    assert np.allclose(si["magnitude_db"], np.array(imp["magnitude_db"]) + 20 * math.log10(k), rtol=0, atol=1e-10)
    assert si["phase_deg"] == imp["phase_deg"]
    assert si["amplitude"] == pytest.approx(imp["amplitude"] * f_in, rel=1e-14)
    assert np.allclose(si["y"], np.array(imp["y"]) * f_out, rtol=1e-13, atol=0)
    assert si["step_info"]["peak"] == pytest.approx(imp["step_info"]["peak"] * f_out, rel=1e-13)
    assert si["step_info"]["peak_time_s"] == imp["step_info"]["peak_time_s"]
    assert si["trim"]["V_m_s"] == pytest.approx(imp["trim"]["V_ft_s"] * FT, rel=1e-14)


def test_si_csv_series(tmp_path: Path) -> None:
    rows = {}
    for system in ("imperial", "si"):
        path = tmp_path / f"{system}.csv"
        r = run(*BASE, "--output", "V", "--step", "1", "--duration", "10", "--compare-nonlinear", "--csv", str(path),
                "--units", system)
        assert r.exit_code == 0, r.stderr
        rows[system] = list(csv.DictReader(io.StringIO(path.read_text())))
    assert list(rows["si"][0]) == ["t_s", "V_m_s", "V_m_s_nonlinear"]
    for a, b in zip(rows["imperial"], rows["si"]):
        assert float(b["V_m_s"]) == pytest.approx(float(a["V_ft_s"]) * FT, rel=1e-13, abs=1e-300)
        assert float(b["V_m_s_nonlinear"]) == pytest.approx(float(a["V_ft_s_nonlinear"]) * FT, rel=1e-13,
                                                            abs=1e-300)


def test_si_tables() -> None:
    r = run(*BASE, "--output", "h", "--input", "throttle", "--bode", "--step", "10", "--units", "si")
    assert r.exit_code == 0, r.stderr
    out = " ".join(r.stdout.split())  # titles may wrap
    assert "h/throttle [m per kW]" in out and "DC gain [m per kW]" in out
    assert "step response of h to 7.457 kW of throttle" in out and re.search(r"throttle = 74\.57 kW", out)
    assert "m/s" in out and not re.search(r"\b(ft|ft/s|hp)\b", out)


def test_frequency_table_has_one_format_per_column() -> None:
    out = run(*BASE, "--output", "q", "--bode").stdout
    start = out.index("frequency response")
    rows = [line.strip(" │┃").split("│") for line in out[start:].splitlines() if line.count("│") == 4]
    assert len(rows) >= 9
    for col in (1, 2):  # magnitude, phase: the same decimals in every row
        decimals = {len(c.strip().partition(".")[2]) for c in (r[col] for r in rows)}
        assert len(decimals) == 1, decimals
    freqs = [r[0].strip() for r in rows]
    assert "0.01000" in freqs and "1.000" in freqs and "100.0" in freqs  # four significant digits each


def test_missing_step_values_have_no_unit() -> None:
    out = run(*BASE, "--output", "V", "--step", "1", "--duration", "20").stdout
    assert "— s" not in out and "— ft/s" not in out
    assert re.search(r"settling time \(2 %\)\s*│\s*—\s*│", out)


def test_si_figure_labels(close_figures: None, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import aerotool.output.response_figure as fig_module

    figures: list[Any] = []
    monkeypatch.setattr(fig_module, "figure_bytes", lambda fig, fmt="png": figures.append(fig) or b"\x89PNG")
    r = run(*BASE, "--output", "V", "--bode", "--step", "1", "--duration", "20", "--png", str(tmp_path / "r.png"),
            "--units", "si")
    assert r.exit_code == 0, r.stderr
    mag, _, time = figures[-1].axes
    assert mag.get_ylabel() == "magnitude [dB re 1 m/s per deg]" and time.get_ylabel() == "V [m/s]"
    imp = json_of(*BASE, "--output", "V", "--bode", "--step", "1", "--duration", "20")
    _, y = mag.get_lines()[0].get_data()
    assert y[0] == pytest.approx(imp["magnitude_db"][0] + 20 * math.log10(FT), abs=1e-10)
    _, y = time.get_lines()[0].get_data()
    assert np.allclose(y, np.array(imp["y"]) * FT, rtol=1e-13, atol=0)

"""``linearize --units si``: the SI state-space model in JSON, CSV and MAT, the tables and the figures.

The SI model must be the imperial one converted here entry by entry (A_si[i][j] = A[i][j] t_i / t_j,
B_si[i][k] = B[i][k] t_i / s_k with 1 ft = 0.3048 m and 1 hp = 0.745699871582 kW written out),
with the same eigenvalues, and every label must say m/s, m, kW.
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
from si_support import FT, HP_KW, LBF, TOKEN, keys
from typer.testing import CliRunner, Result

from aerotool.cli.app import app

STATE_FACTOR = {"V": FT, "h": FT, "alpha": 1.0, "theta": 1.0, "q": 1.0}
INPUT_FACTOR = {"elevator": 1.0, "throttle": HP_KW, "u_gust": FT, "w_gust": FT, "u_gust_rate": FT, "w_gust_rate": FT}
SI_UNITS = {"ft/s": "m/s", "ft": "m", "hp": "kW", "ft/s^2": "m/s^2"}
BASE = ["linearize", "cessna182", "--throttle", "100"]








def run(*args: str, columns: int = 100) -> Result:
    return CliRunner(env={"COLUMNS": str(columns)}).invoke(app, list(args))


def json_of(*args: str) -> Any:
    r = run(*args, "--json")
    assert r.exit_code == 0, r.stderr
    return json.loads(r.stdout)


@pytest.mark.parametrize("extra", [[], ["--states", "V,alpha,theta,q,h", "--gust-inputs"], ["--angles", "deg"]])
def test_si_json_model_is_the_imperial_model_converted(extra: list[str]) -> None:
    imp, si = json_of(*BASE, *extra), json_of(*BASE, *extra, "--units", "si")
    assert not [k for k in keys(si) if TOKEN.search(k)]
    A, B, A_si, B_si = (np.array(x) for x in (imp["A"], imp["B"], si["A"], si["B"]))
    t = [STATE_FACTOR[s] for s in imp["states"]]
    s = [INPUT_FACTOR[k] for k in imp["inputs"]]
    for i in range(len(t)):
        for j in range(len(t)):
            assert A_si[i, j] == pytest.approx(A[i, j] * t[i] / t[j], rel=1e-13, abs=1e-300)
        for k in range(len(s)):
            assert B_si[i, k] == pytest.approx(B[i, k] * t[i] / s[k], rel=1e-13, abs=1e-300)
    assert np.allclose(si["eigenvalues"], imp["eigenvalues"], rtol=1e-12, atol=0)
    assert np.allclose(np.sort_complex(np.linalg.eigvals(A_si)), np.sort_complex(np.linalg.eigvals(A)), rtol=1e-9)
    assert si["state_units"] == [SI_UNITS.get(u, u) for u in imp["state_units"]]
    assert si["input_units"] == [SI_UNITS.get(u, u) for u in imp["input_units"]]
    assert "m/s" in si["state_units"] and "kW" in si["input_units"]
    assert si["trim"]["V_m_s"] == pytest.approx(imp["trim"]["V_ft_s"] * FT, rel=1e-14)


def test_si_csv_files(tmp_path: Path) -> None:
    for system in ("imperial", "si"):
        r = run(*BASE, "--states", "V,alpha,theta,q,h", "--csv", str(tmp_path / system), "--units", system)
        assert r.exit_code == 0, r.stderr

    def read(system: str, name: str) -> list[dict[str, str]]:
        return list(csv.DictReader(io.StringIO((tmp_path / system / name).read_text())))

    a_imp, a_si = read("imperial", "A.csv"), read("si", "A.csv")
    assert list(a_si[0]) == ["state", "V_m_s", "alpha_rad", "theta_rad", "q_rad_s", "h_m"]
    assert [r["state"] for r in a_si] == ["V_m_s", "alpha_rad", "theta_rad", "q_rad_s", "h_m"]
    names = dict(zip(list(a_si[0])[1:], list(a_imp[0])[1:]))
    factor = {"V_m_s": FT, "h_m": FT}
    for row_imp, row_si in zip(a_imp, a_si):
        for col_si, col_imp in names.items():
            expected = float(row_imp[col_imp]) * factor.get(row_si["state"], 1.0) / factor.get(col_si, 1.0)
            assert float(row_si[col_si]) == pytest.approx(expected, rel=1e-13, abs=1e-300)
    b_imp, b_si = read("imperial", "B.csv"), read("si", "B.csv")
    assert list(b_si[0]) == ["state", "elevator_rad", "throttle_kW"]
    assert float(b_si[0]["throttle_kW"]) == pytest.approx(float(b_imp[0]["throttle_hp"]) * FT / HP_KW, rel=1e-13)
    assert float(b_si[1]["elevator_rad"]) == pytest.approx(float(b_imp[1]["elevator_rad"]), rel=1e-15)
    e_imp, e_si = read("imperial", "eigenvalues.csv"), read("si", "eigenvalues.csv")
    assert e_si == e_imp  # rad/s in either system


def test_si_mat_file(tmp_path: Path) -> None:
    from scipy.io import loadmat

    for system in ("imperial", "si"):
        r = run(*BASE, "--mat", str(tmp_path / f"{system}.mat"), "--units", system)
        assert r.exit_code == 0, r.stderr
    imp, si = loadmat(str(tmp_path / "imperial.mat")), loadmat(str(tmp_path / "si.mat"))
    assert "V_m_s" in si and "h_m" in si and "V_ft_s" not in si and "h_ft" not in si
    assert si["V_m_s"].item() == pytest.approx(imp["V_ft_s"].item() * FT, rel=1e-14)
    assert si["h_m"].item() == imp["h_ft"].item() == 0.0
    assert si["throttle"].item() == pytest.approx(100 * HP_KW, rel=1e-12)
    t = np.array([FT, 1, 1, 1])
    assert np.allclose(si["A"], imp["A"] * t[:, None] / t[None, :], rtol=1e-13, atol=0)
    assert np.allclose(si["B"], imp["B"] * t[:, None] / np.array([1.0, HP_KW])[None, :], rtol=1e-13, atol=0)
    assert [str(np.ravel(u)[0]) for u in si["state_units"].ravel()] == ["m/s", "rad", "rad", "rad/s"]
    assert [str(np.ravel(u)[0]) for u in si["input_units"].ravel()] == ["rad", "kW"]
    assert np.allclose(si["eigenvalues"], imp["eigenvalues"], rtol=1e-13)


def test_si_tables_at_100_columns() -> None:
    r = run(*BASE, "--units", "si")
    assert r.exit_code == 0, r.stderr
    out = r.stdout
    assert "V [m/s]" in out and "V' [m/s^2]" in out and "throttle [kW]" in out
    v_ft_s = json_of(*BASE)["trim"]["V_ft_s"]
    assert f"V = {v_ft_s * FT:.4g}" in out and " m/s, alpha" in out
    assert re.search(r"throttle = 74\.57? kW", out)
    assert not re.search(r"\b(ft|hp|lb|slug)\b", out)
    assert max(len(line) for line in out.splitlines()) <= 100


def test_si_rows_table_and_json() -> None:
    args = ["linearize", "cessna182", "--throttle", "100:150:50", "--set", "mass.weight=2000,2600"]
    imp, si = json_of(*args), json_of(*args, "--units", "si")
    assert not [k for k in keys(si) if TOKEN.search(k)] and si["throttle_unit"] == "kW"
    for a, b in zip(imp["rows"], si["rows"]):
        assert b["mass.weight"] == pytest.approx(a["mass.weight"] * LBF, rel=1e-14)
        assert b["throttle"] == pytest.approx(a["throttle"] * HP_KW, rel=1e-14)
        assert b["eigenvalues"] == a["eigenvalues"]
    table = run(*args, "--units", "si").stdout
    assert "[N]" in table and "[kW]" in table and f"{2600 * LBF:.0f}" in table and f"{150 * HP_KW:.2f}" in table
    assert not re.search(r"\b(ft|hp|lb|slug)\b", table)


def captured_figures(monkeypatch: pytest.MonkeyPatch, module: str) -> list[Any]:
    """The figures `module` renders, kept instead of written (their texts checked)."""
    import importlib

    mod = importlib.import_module(module)
    figures: list[Any] = []

    def keep(fig: Any, fmt: str = "png") -> bytes:
        figures.append(fig)
        return b"\x89PNG"

    monkeypatch.setattr(mod, "figure_bytes", keep)
    return figures


def texts(fig: Any) -> str:
    """Every text of a figure: titles, axis labels, colour-bar labels, annotations."""
    parts = [fig._suptitle.get_text() if fig._suptitle is not None else ""]
    for ax in fig.axes:
        parts += [ax.get_title(), ax.get_xlabel(), ax.get_ylabel(), *(t.get_text() for t in ax.texts)]
        legend = ax.get_legend()
        if legend is not None:
            parts += [t.get_text() for t in legend.get_texts()]
    return "\n".join(parts)


def test_si_eigenvalue_figure_and_root_locus(close_figures: None, tmp_path: Path,
                                             monkeypatch: pytest.MonkeyPatch) -> None:
    figures = captured_figures(monkeypatch, "aerotool.output.linear_figure")
    assert run(*BASE, "--png", str(tmp_path / "e.png"), "--units", "si").exit_code == 0
    title = texts(figures[-1])
    v_ft_s = json_of(*BASE)["trim"]["V_ft_s"]
    assert f"V = {v_ft_s * FT:.4g} m/s" in title and "throttle = 74.57 kW" in title
    assert not re.search(r"\b(ft|hp)\b", title)
    r = run("linearize", "cessna182", "--speed", "150:250:50", "--throttle", "100", "--png", str(tmp_path / "l.png"),
            "--units", "si")
    assert r.exit_code == 0, r.stderr
    fig = figures[-1]
    bar = fig.axes[-1]  # the colour bar
    assert bar.get_ylabel() == "airspeed V [m/s]"
    lo, hi = bar.get_ylim()
    assert lo == pytest.approx(150 * FT) and hi == pytest.approx(250 * FT)
    assert "74.57 kW" in texts(fig) or "74.6 kW" in texts(fig)

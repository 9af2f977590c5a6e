"""``aerotool handling`` end to end: JSON contract, levels, exit 3, the chart, lean start-up."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from aerotool.cli.app import app

RUN = CliRunner()

WRAPPER = """
import json, sys
out, args = sys.argv[1], sys.argv[2:]
sys.argv = ["aerotool", *args]
from aerotool.cli.app import run
code = run()
with open(out, "w", encoding="utf-8") as fh:
    json.dump({"code": code, "modules": sorted(sys.modules)}, fh)
"""


def run(*args: str) -> object:
    return RUN.invoke(app, list(args))


def test_json_contract_for_the_cessna() -> None:
    r = run("handling", "cessna182", "--throttle", "100", "--json")
    assert r.exit_code == 0, r.stderr
    d = json.loads(r.stdout)
    assert d["category"] == "B" and d["level"] == 1
    sp, ph = d["short_period"], d["phugoid"]
    assert set(sp) >= {"wn_rad_s", "zeta", "n_alpha_g_per_rad", "CAP", "level_damping", "level_CAP"}
    assert set(ph) >= {"wn_rad_s", "zeta", "period_s", "t_double_s", "level"}
    assert sp["wn_rad_s"] == pytest.approx(4.836, abs=1e-3) and sp["zeta"] == pytest.approx(0.8868, abs=1e-4)
    assert sp["n_alpha_g_per_rad"] == pytest.approx(11.518, abs=1e-3)
    assert sp["CAP"] == pytest.approx(sp["wn_rad_s"] ** 2 / sp["n_alpha_g_per_rad"], rel=1e-12)
    assert ph["period_s"] == pytest.approx(31.40, abs=0.01) and ph["t_double_s"] is None
    assert [c["name"] for c in d["criteria"]] == ["short-period damping", "CAP", "phugoid"]
    for c in d["criteria"]:
        assert {"name", "value", "limits", "level", "source"} <= set(c)
        assert [b["level"] for b in c["limits"]] == [1, 2, 3]
    assert d["criteria"][0]["limits"][0] == {"level": 1, "quantity": "zeta", "min": 0.3, "max": 2.0}
    assert d["trim"]["V_ft_s"] == pytest.approx(182.94, abs=0.01)


def test_transport_aft_cg_real_roots_and_require_level() -> None:
    args = ("handling", "transport", "--x-cm", "-0.25", "--throttle", "0.3")
    r = run(*args, "--json")
    assert r.exit_code == 0
    d = json.loads(r.stdout)
    assert (d["short_period"]["level_damping"], d["short_period"]["level_CAP"], d["phugoid"]["level"]) == (1, 2, 3)
    assert d["phugoid"]["kind"] == "real" and d["phugoid"]["t_double_s"] == pytest.approx(91.41, abs=0.01)
    assert "real roots" in r.stderr  # said on stderr
    gate = run(*args, "--require-level", "2")
    assert gate.exit_code == 3
    last = gate.stderr.strip().splitlines()[-1]
    assert last.startswith("aerotool: criterion not met: ") and "Level 3" in last and "phugoid" in last
    assert "Traceback" not in gate.stderr
    assert run(*args, "--require-level", "3").exit_code == 0
    assert run("handling", "cessna182", "--throttle", "100", "--require-level", "1").exit_code == 0


def test_category_changes_the_limits() -> None:
    r = run("handling", "transport", "--throttle", "0.3", "--category", "A", "--json")
    d = json.loads(r.stdout)
    assert d["category"] == "A" and d["short_period"]["level_CAP"] == 2  # CAP 0.229 < 0.28
    c = run("handling", "transport", "--throttle", "0.3", "--category", "c", "--json")
    assert json.loads(c.stdout)["criteria"][1]["limits"][1]["min"] == 0.096


@pytest.mark.parametrize("args, text", [
    (["--category", "D"], "--category"), (["--require-level", "0"], "--require-level"),
    (["--png", "chart.txt"], "--png"),
])
def test_bad_options_exit_2_with_one_line(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, args: list[str],
                                          text: str) -> None:
    monkeypatch.chdir(tmp_path)
    r = run("handling", "cessna182", "--throttle", "100", *args)
    assert r.exit_code == 2
    assert text in r.stderr and "Traceback" not in r.stderr
    assert list(tmp_path.iterdir()) == []


def test_tables_and_png(tmp_path: Path) -> None:
    png = tmp_path / "h.png"
    r = RUN.invoke(app, ["handling", "cessna182", "--throttle", "100", "--png", str(png)], env={"COLUMNS": "80"})
    assert r.exit_code == 0, r.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    for text in ("short period", "CAP", "0.085..3.6", "Level 1", "what it means for the pilot"):
        assert text in r.stdout
    assert "continued" not in r.stdout  # the tables fit 80 columns


def _imported(tmp_path: Path, *args: str) -> tuple[set[str], str]:
    out = tmp_path / "modules.json"
    proc = subprocess.run([sys.executable, "-c", WRAPPER, str(out), *args], capture_output=True, text=True,
                          cwd=tmp_path, timeout=120)
    record = json.loads(out.read_text(encoding="utf-8"))
    assert record["code"] == 0, proc.stderr
    return {m.split(".")[0] for m in record["modules"]}, proc.stdout


def test_handling_json_imports_no_matplotlib(tmp_path: Path) -> None:
    top, stdout = _imported(tmp_path, "handling", "cessna182", "--throttle", "100", "--json")
    assert json.loads(stdout)["level"] == 1  # the command really ran
    assert "matplotlib" not in top and "rich" not in top
    top_png, _ = _imported(tmp_path, "handling", "cessna182", "--throttle", "100", "--json", "--png", "c.png")
    assert "matplotlib" in top_png  # the check can fail

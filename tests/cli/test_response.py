"""``aerotool response`` end to end: JSON contract, CSV, PNG, bad options."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from aerotool.cli.app import app

RUN = CliRunner()
BASE = ["response", "cessna182", "--throttle", "100"]


def test_transfer_function_json() -> None:
    r = RUN.invoke(app, [*BASE, "--output", "theta", "--json"])
    assert r.exit_code == 0, r.stderr
    d = json.loads(r.stdout)
    assert {"input", "output", "units", "num", "den", "poles", "zeros", "dc_gain"} <= set(d)
    assert d["input"] == "elevator" and d["output"] == "theta"
    assert d["units"]["output"] == "deg" and d["units"]["input"] == "deg"
    assert len(d["den"]) == 5 and d["den"][0] == 1.0
    assert "frequency_rad_s" not in d and "t_s" not in d


def test_bode_and_step_json() -> None:
    r = RUN.invoke(app, [*BASE, "--output", "q", "--bode", "--step", "-0.5", "--duration", "10", "--dt", "0.1",
                         "--json"])
    assert r.exit_code == 0, r.stderr
    d = json.loads(r.stdout)
    assert len(d["frequency_rad_s"]) == len(d["magnitude_db"]) == len(d["phase_deg"]) == 201
    assert d["frequency_rad_s"][0] == pytest.approx(0.01) and d["frequency_rad_s"][-1] == pytest.approx(100.0)
    assert len(d["t_s"]) == len(d["y"]) == 101 and d["t_s"][-1] == 10.0
    info = d["step_info"]
    assert info["steady_state"] == 0.0 and info["peak"] > 0 and info["rise_time_s"] is None


def test_frequencies_list_and_units() -> None:
    r = RUN.invoke(app, [*BASE, "--output", "nz", "--frequencies", "0.1,1,10", "--json"])
    d = json.loads(r.stdout)
    assert d["frequency_rad_s"] == [0.1, 1.0, 10.0] and d["units"]["output"] == "g"


def test_compare_nonlinear_csv_and_png(tmp_path: Path) -> None:
    out_csv, out_png = tmp_path / "r.csv", tmp_path / "r.png"
    r = RUN.invoke(app, [*BASE, "--output", "theta", "--step", "-0.2", "--duration", "20", "--compare-nonlinear",
                         "--csv", str(out_csv), "--png", str(out_png)], env={"COLUMNS": "80"})
    assert r.exit_code == 0, r.stderr
    assert "linear against nonlinear" in r.stdout and "largest |nonlinear - linear|" in r.stdout
    rows = list(csv.reader(out_csv.read_text().splitlines()))
    assert rows[0] == ["t_s", "theta_deg", "theta_deg_nonlinear"]
    assert len(rows) == 1 + 1001
    lin = [float(row[1]) for row in rows[1:]]
    nonlin = [float(row[2]) for row in rows[1:]]
    assert lin[0] == nonlin[0] == 0.0
    assert max(abs(a - b) for a, b in zip(lin, nonlin)) < 0.1 * max(abs(a) for a in lin)
    assert out_png.read_bytes()[:4] == b"\x89PNG"


def test_throttle_input_on_the_transport() -> None:
    r = RUN.invoke(app, ["response", "transport", "--throttle", "0.3", "--input", "throttle", "--output", "V",
                         "--json"])
    d = json.loads(r.stdout)
    assert d["units"]["input"] == "0..1" and d["units"]["gain"] == "ft/s per 0..1"


@pytest.mark.parametrize("args, text", [
    (["--step", "1", "--impulse", "1"], "--impulse"),
    (["--compare-nonlinear"], "--step"),
    (["--frequencies", "1,-1"], "--frequencies"),
    (["--output", "p"], "--output"),
    (["--step", "1", "--dt", "0"], "--dt"),
    (["--step", "abc"], "--step"),
    (["--csv", "-", "--json"], "standard output"),
])
def test_bad_options_exit_2(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, args: list[str], text: str) -> None:
    monkeypatch.chdir(tmp_path)
    r = RUN.invoke(app, [*BASE, *args])
    assert r.exit_code == 2, r.stdout
    assert text in r.stderr and "Traceback" not in r.stderr
    assert list(tmp_path.iterdir()) == []


def test_help_has_examples() -> None:
    for command in ("response", "handling"):
        r = RUN.invoke(app, [command, "--help"], env={"COLUMNS": "120"})
        assert r.exit_code == 0 and "Examples" in r.stdout and f"aerotool {command} cessna182" in r.stdout


@pytest.mark.parametrize("output", ["V", "alpha", "theta", "q", "gamma", "h"])
def test_gust_input_to_every_output(output: str) -> None:
    """A gust to any output (not only nz) is a transfer function, with a step response."""
    result = RUN.invoke(app, [*BASE, "--input", "w_gust", "--output", output, "--step", "10ft/s", "--json"])
    assert result.exit_code == 0, result.stderr
    obj = json.loads(result.stdout)
    assert obj["input"] == "w_gust" and obj["output"] == output

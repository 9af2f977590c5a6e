"""Absurd option values are bad input (exit 2, one line), found by a hostile-input campaign (issue 8).

Each case is the campaign's reproducing command; before the fix it was a traceback, an
internal error, stray numpy warnings, an over-long line, a minutes-long run or exit 1.
"""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest
from typer.testing import CliRunner

from aerotool.cli.app import app


def one_error_line(args: list[str]) -> str:
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 2, (result.exit_code, result.stdout[-500:], result.stderr)
    lines = result.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("aerotool: error: "), result.stderr
    # the line may quote paths under pytest's temporary folder: measure it without them
    assert len(re.sub(re.escape(tempfile.gettempdir()) + r"\S*", "", lines[0])) < 300 and "Warning" not in result.stderr
    return lines[0]


@pytest.mark.parametrize(("args", "words"), [
    (["response", "cessna182", "--throttle", "100", "--step", "1", "--duration", "1e308"], "at most 1e+06 s"),
    (["response", "cessna182", "--throttle", "100", "--step", "1", "--duration", "1e308", "--dt", "1e-10"],
     "at most 1e+06 s"),
    (["response", "cessna182", "--throttle", "100", "--step", "1", "--duration", "10", "--dt", "1e-300"],
     "1e+301 samples"),
    (["response", "cessna182", "--throttle", "100", "--impulse", "1e308", "--compare-nonlinear"], "--impulse"),
    (["response", "cessna182", "--throttle", "100", "--step", "1e300", "--compare-nonlinear"], "within +-60 deg"),
    (["simulate", "transport", "--pivot", "--speed", "400", "--x-cm", "1e308,-1e308", "--duration", "3"],
     "--x-cm"),
    (["simulate", "transport", "--pivot", "--speed", "400", "--rate0", "1e308"], "--rate0"),
    (["trim", "cessna182", "--throttle", "100", "--density", "1e6"], "nothing flies in air that dense"),
    (["trim", "cessna182", "--throttle", "100", "--density", "1.225"], "did you mean '1.225 kg/m^3'"),
    (["coeffs", "cessna182", "--alpha", "1e308", "--json"], "within +-180 deg"),
    (["coeffs", "cessna182", "--alpha", "0:1e6:1"], "within +-180 deg"),
])
def test_absurd_values_are_one_line_exit_2(args: list[str], words: str) -> None:
    assert words in one_error_line(args)


def test_thousands_of_inputs_are_refused_at_once() -> None:
    inputs = [w for i in range(2000) for w in ("--elevator-input", f"pulse:0.1@{i / 1000},0.0005")]
    assert "more than 100" in one_error_line(["simulate", "cessna182", "--throttle", "100", "--duration", "10",
                                              *inputs])


def test_a_huge_name_is_quoted_short_by_validate(tmp_path: Path) -> None:
    text = (Path(__file__).resolve().parents[2] / "aircraft" / "cessna182.yaml").read_text(encoding="utf-8")
    plane = tmp_path / "plane.yaml"
    plane.write_text("name: " + "N" * 300_000 + "\n" + text.split("\n", 1)[1], encoding="utf-8")
    result = CliRunner().invoke(app, ["aircraft", "validate", str(plane)])
    assert result.exit_code == 0
    valid = next(line for line in result.stderr.splitlines() if ": valid (" in line)
    assert len(valid) - len(str(plane)) < 300, valid[:200]  # the name is cut, whatever the folder's length


def test_pivot_events_follow_the_outputs_so_a_failed_write_is_the_only_line() -> None:
    exe = Path(sys.executable).with_name("aerotool")
    done = subprocess.run([str(exe), "simulate", "transport", "--pivot", "--speed", "400", "--x-cm", "0.25,-0.5",
                           "--duration", "3", "--csv", "/dev/full"], capture_output=True, text=True, timeout=60)
    assert done.returncode == 1
    assert [line for line in done.stderr.splitlines() if not line.startswith("aerotool: warning:")] == [
        "aerotool: error: cannot write /dev/full: No space left on device"]


def test_absurd_input_amplitudes_are_one_line_exit_2() -> None:
    assert "below 60 deg in size" in one_error_line(["simulate", "cessna182", "--throttle", "100", "--elevator-input",
                                                 "step:1e308@5"])
    assert "throttle amplitude" in one_error_line(["simulate", "cessna182", "--throttle", "100", "--throttle-input",
                                                    "step:1e300@5"])


def test_simulate_refuses_to_write_over_its_schedule(tmp_path: Path) -> None:
    schedule = tmp_path / "s.csv"
    schedule.write_text("t,elevator_deg\n0,0\n10,1\n", encoding="utf-8")
    words = one_error_line(["simulate", "cessna182", "--throttle", "100", "--duration", "10", "--schedule",
                            str(schedule), "--csv", str(schedule)])
    assert "is read by this run" in words and schedule.read_text(encoding="utf-8").startswith("t,elevator_deg")

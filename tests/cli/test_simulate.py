"""``aerotool simulate`` end to end through typer's CliRunner: files, JSON, exit codes, messages.

Expected values come from other commands (``trim --json``), from the input files the test
writes itself, or from the flight equations (gamma = theta - alpha, p = V t in level flight).
"""

from __future__ import annotations

import csv
import json
import math
import os
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner, Result

import aerotool.core.simulate as sim
from aerotool.cli.app import app

FLIGHT_HEADER = ["t_s", "V_ft_s", "alpha_deg", "theta_deg", "q_deg_s", "gamma_deg", "p_ft", "h_ft",
                 "elevator_deg", "throttle", "thrust_lb", "CL", "CD"]


def run(*args: str) -> Result:
    return CliRunner().invoke(app, list(args))


def ok(result: Result) -> Result:
    assert result.exit_code == 0, (result.exit_code, result.stdout, result.stderr, result.exception)
    return result


def read_csv(path: Path) -> tuple[list[str], np.ndarray]:
    with path.open(newline="") as fh:
        rows = list(csv.reader(fh))
    data = np.array([[float(v) if v != "" else np.nan for v in r] for r in rows[1:]])
    return rows[0], data


def trim_json(*args: str) -> dict:
    return json.loads(ok(run("trim", *args, "--json")).stdout)


def png_size(path: Path) -> tuple[int, int]:
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    assert data[12:16] == b"IHDR"
    assert data.rstrip(b"\x00").endswith(b"IEND\xaeB`\x82")
    width, height = struct.unpack(">II", data[16:24])
    return width, height


@pytest.fixture(autouse=True)
def _in_tmp(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)


# --------------------------------------------------------------------------- free flight outputs


def test_csv_header_and_contents_from_a_level_trim(tmp_path: Path) -> None:
    ok(run("simulate", "cessna182", "--throttle", "100", "--duration", "20", "--dt", "0.5", "--csv", "out.csv"))
    header, data = read_csv(tmp_path / "out.csv")
    assert header == FLIGHT_HEADER
    col = {name: data[:, i] for i, name in enumerate(header)}
    assert col["t_s"] == pytest.approx(np.arange(41) * 0.5)
    t = trim_json("cessna182", "--throttle", "100")
    first = {k: float(v[0]) for k, v in col.items()}
    for key in ("V_ft_s", "alpha_deg", "theta_deg", "gamma_deg", "elevator_deg", "throttle", "thrust_lb", "CL", "CD"):
        assert first[key] == pytest.approx(t[key], rel=1e-9, abs=1e-12), key
    assert col["gamma_deg"] == pytest.approx(col["theta_deg"] - col["alpha_deg"], abs=1e-12)
    assert col["p_ft"] == pytest.approx(t["V_ft_s"] * col["t_s"], rel=1e-9, abs=1e-9)  # level: p = V t
    assert col["h_ft"] == pytest.approx(5000.0, abs=1e-6)  # the default starting height


def test_json_is_one_object_with_the_summary() -> None:
    result = ok(run("simulate", "cessna182", "--glide", "--elevator", "0", "--perturb", "alpha=2",
                    "--duration", "60", "--json"))
    text = result.stdout
    obj = json.loads(text)  # the whole of stdout is one JSON document
    assert isinstance(obj, dict) and text.strip().startswith("{") and text.strip().endswith("}")
    t = trim_json("cessna182", "--glide", "--elevator", "0")
    assert obj["initial"]["V_ft_s"] == pytest.approx(t["V_ft_s"])
    assert obj["initial"]["alpha_deg"] == pytest.approx(t["alpha_deg"] + 2.0)
    assert obj["initial"]["theta_deg"] == pytest.approx(t["theta_deg"])  # alpha alone: theta kept
    assert obj["perturbation"] == {"alpha_deg": pytest.approx(2.0)}
    assert obj["completed"] is True and obj["events"] == [] and obj["t_end_s"] == 60.0
    for key in FLIGHT_HEADER[1:]:
        assert obj["min"][key] <= obj["final"][key] <= obj["max"][key], key
    assert obj["max"]["alpha_deg"] == pytest.approx(t["alpha_deg"] + 2.0)


def test_explicit_initial_state_and_controls() -> None:
    obj = json.loads(ok(run("simulate", "cessna182", "--initial", "V=90kt,alpha=2,gamma=-1,h=3000ft",
                            "--throttle", "50", "--elevator", "0.01rad", "--duration", "5", "--json")).stdout)
    first = obj["initial"]
    assert first["V_ft_s"] == pytest.approx(90 * 1852 / 0.3048 / 3600)
    assert first["alpha_deg"] == pytest.approx(2.0)
    assert first["theta_deg"] == pytest.approx(1.0)  # theta = alpha + gamma
    assert first["h_ft"] == 3000.0
    assert first["elevator_deg"] == pytest.approx(math.degrees(0.01))
    assert first["throttle"] == 50.0
    assert obj["start"] == "state" and obj["trim"] is None


def test_png_directory_is_created_and_both_plots_are_valid(tmp_path: Path) -> None:
    ok(run("simulate", "cessna182", "--throttle", "100", "--elevator-input", "doublet:1deg@2s,1s",
           "--duration", "30", "--png", "figs/flight"))
    for name in ("time_histories.png", "trajectory.png"):
        w, h = png_size(tmp_path / "figs" / "flight" / name)
        assert w >= 800 and h >= 400


def test_pivot_png_csv_json_and_table(tmp_path: Path) -> None:
    args = ["simulate", "transport", "--pivot", "--speed", "400", "--x-cm", "0.25,0,-0.2588,-0.5",
            "--set", "aero.CM_alphadot=-22"]
    table = ok(run(*args, "--png", "p.png", "--csv", "p.csv")).stdout
    for word in ("oscillates", "diverges", "neutral"):
        assert word in table
    assert png_size(tmp_path / "p.png")[0] >= 800
    header, data = read_csv(tmp_path / "p.csv")
    assert header == ["t_s", "alpha_deg@x=0.25", "alpha_deg@x=0", "alpha_deg@x=-0.2588", "alpha_deg@x=-0.5"]
    assert data[0, 1:] == pytest.approx(5.0)  # the default alpha0
    assert data[-1, 0] == 20.0 and np.all(np.isfinite(data[:, 1:3]))
    assert np.isnan(data[-1, 4]) and np.nanmax(np.abs(data[:, 4])) <= 90.0  # stopped at 90 deg
    obj = json.loads(ok(run(*args, "--json")).stdout)
    assert [c["verdict"] for c in obj["cases"]] == ["oscillates", "oscillates", "neutral", "diverges"]
    assert obj["CM_alphadot_per_rad"] == -22.0
    # the --set override really reaches the dynamics: the file's -6 /rad damps much less
    plain = json.loads(ok(run("simulate", "transport", "--pivot", "--speed", "400", "--x-cm", "0.25",
                              "--json")).stdout)
    ratio = obj["cases"][0]["measured"]["zeta"] / plain["cases"][0]["measured"]["zeta"]
    assert ratio == pytest.approx(22.0 / 6.0, rel=1e-6)


def test_pivot_directory_png(tmp_path: Path) -> None:
    ok(run("simulate", "transport", "--pivot", "--speed", "400", "--x-cm", "0", "--png", "out"))
    assert png_size(tmp_path / "out" / "pivot.png")[0] > 0


def test_schedule_file_drives_the_controls(tmp_path: Path) -> None:
    (tmp_path / "s.csv").write_text("# a ramp and a jump\nt, elevator_deg, throttle\n0, 1.6, 100\n"
                                    "4, 1.6, 100\n6, 0.6, 140\n6, 2.0, 140\n10, 2.0, 100\n")
    ok(run("simulate", "cessna182", "--throttle", "100", "--schedule", "s.csv", "--duration", "12",
           "--dt", "0.25", "--csv", "o.csv"))
    header, data = read_csv(tmp_path / "o.csv")
    t, el, th = data[:, 0], data[:, header.index("elevator_deg")], data[:, header.index("throttle")]
    before = t < 6.0
    assert el[before] == pytest.approx(np.interp(t[before], [0, 4, 6], [1.6, 1.6, 0.6]))
    after = t >= 6.0
    assert el[after] == pytest.approx(np.interp(t[after], [6, 10], [2.0, 2.0]))
    assert th == pytest.approx(np.interp(t, [0, 4, 6, 10], [100, 100, 140, 100]))


def test_inputs_add_up_on_the_trim_value(tmp_path: Path) -> None:
    ok(run("simulate", "cessna182", "--throttle", "100", "--elevator-input", "step:1deg@2s",
           "--elevator-input", "pulse:-0.5deg@3s,1s", "--throttle-input", "step:10hp@1s", "--duration", "6",
           "--dt", "0.5", "--csv", "o.csv"))
    header, data = read_csv(tmp_path / "o.csv")
    el0 = trim_json("cessna182", "--throttle", "100")["elevator_deg"]
    t = data[:, 0]
    want = el0 + np.where(t >= 2, 1.0, 0.0) + np.where((t >= 3) & (t < 4), -0.5, 0.0)
    assert data[:, header.index("elevator_deg")] == pytest.approx(want)
    assert data[:, header.index("throttle")] == pytest.approx(np.where(t >= 1, 110.0, 100.0))


# --------------------------------------------------------------------------- events and exit codes


def test_ground_contact_is_exit_0_with_the_event() -> None:
    result = ok(run("simulate", "cessna182", "--glide", "--elevator", "0", "--height", "300", "--json"))
    obj = json.loads(result.stdout)
    t = trim_json("cessna182", "--glide", "--elevator", "0")
    sink = -t["V_ft_s"] * math.sin(math.radians(t["gamma_deg"]))
    assert obj["stopped_by"] == "ground" and obj["left_model"] is False and obj["completed"] is False
    (event,) = obj["events"]
    assert event["t_s"] == pytest.approx(300.0 / sink, rel=1e-8)
    assert event["state"]["h_ft"] == 0.0 and obj["final"]["h_ft"] == 0.0
    assert obj["t_end_s"] == event["t_s"]
    assert "ground contact" in result.stderr
    table = ok(run("simulate", "cessna182", "--glide", "--elevator", "0", "--height", "300")).stdout
    assert "ground" in table


def test_leaving_the_model_is_exit_0_with_a_warning() -> None:
    result = ok(run("simulate", "transport", "--x-cm", "-0.3", "--initial",
                    "V=505.98,alpha=0.5316,theta=0.5316,h=10000", "--throttle", "0.3", "--elevator", "6.357",
                    "--duration", "300", "--json"))
    obj = json.loads(result.stdout)
    assert obj["left_model"] is True and obj["stopped_by"] in ("alpha", "speed")
    assert obj["t_end_s"] < 300.0
    assert "aerotool: warning:" in result.stderr and "left the model" in result.stderr


def test_numerical_failure_is_exit_1_one_line_no_files(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    real = sim.scalar_state_derivative

    def broken(ac, exact=False):  # type: ignore[no-untyped-def]
        f = real(ac, exact)
        return lambda *a: tuple(v * math.nan for v in f(*a))

    monkeypatch.setattr(sim, "scalar_state_derivative", broken)
    result = run("simulate", "cessna182", "--throttle", "100", "--csv", "o.csv", "--png", "figs")
    assert result.exit_code == 1, (result.stdout, result.stderr)
    assert result.stderr.count("\n") == 1 and result.stderr.startswith("aerotool: simulation failed: ")
    assert list(tmp_path.iterdir()) == []


BAD_SCHEDULES = [
    ("t, elevator_deg\n0, 1\n5, abc\n", 3, "expected a number"),
    ("t, elevator_deg\n0, 1\n5, 2\n4, 2\n", 4, "earlier"),
    ("t, elevator, throttle\n0, 1, 2\n", 1, "unknown column"),
    ("# header next\nt, throttle\n0, 100\n1\n", 4, "expected 2 values"),
    ("t, throttle\n0, 100\n1, nan\n", 3, "finite"),
]


@pytest.mark.parametrize(("text", "line", "words"), BAD_SCHEDULES)
def test_bad_schedule_names_file_and_line(tmp_path: Path, text: str, line: int, words: str) -> None:
    (tmp_path / "bad.csv").write_text(text)
    result = run("simulate", "cessna182", "--throttle", "100", "--schedule", "bad.csv", "--csv", "o.csv")
    message = one_error_line(result, tmp_path, {"bad.csv"})
    assert f"bad.csv:{line}: " in message and words in message


BAD_ARGS = [
    ["cessna182", "--throttle", "100", "--elevator-input", "bogus"],
    ["cessna182", "--throttle", "100", "--elevator-input", "pulse:1deg@2s"],
    ["cessna182", "--throttle", "100", "--throttle-input", "step:abc@1s"],
    ["cessna182", "--initial", "V=abc"],
    ["cessna182", "--initial", "alpha=2"],
    ["cessna182", "--initial", "V=150,h=-10"],
    ["cessna182", "--initial", "V=150", "--speed", "150"],
    ["transport", "--pivot", "--x-cm", "0.25,0"],
    ["transport", "--pivot", "--speed", "400", "--throttle", "0.3"],
    ["cessna182"],
    ["cessna182", "--throttle", "100", "--x-cm", "0,0.1", "--set", "mass.x_cm=0,0.1"],
    ["cessna182", "--throttle", "100", "--x-cm", "0,5"],
    ["cessna182", "--throttle", "100", "--duration", "-5"],
    ["cessna182", "--throttle", "100", "--schedule", "missing.csv"],
]


@pytest.mark.parametrize("args", BAD_ARGS, ids=[" ".join(a) for a in BAD_ARGS])
def test_bad_input_is_exit_2_one_line_and_no_files(tmp_path: Path, args: list[str]) -> None:
    result = run("simulate", *args, "--csv", "o.csv", "--png", "figs")
    one_error_line(result, tmp_path, set())


def one_error_line(result: Result, folder: Path, keep: set[str]) -> str:
    assert result.exit_code == 2, (result.exit_code, result.stdout, result.stderr)
    assert result.stdout == ""
    assert result.stderr.count("\n") == 1 and result.stderr.startswith("aerotool: error: "), result.stderr
    assert "Traceback" not in result.stderr
    assert {p.name for p in folder.iterdir()} == keep  # nothing written
    return result.stderr.strip()


def test_help_documents_the_input_syntax() -> None:
    text = ok(run("simulate", "--help")).stdout
    for fragment in ("step:AMP@T", "pulse:AMP@T,WIDTH", "doublet:AMP@T,WIDTH", "--schedule", "--pivot"):
        assert fragment in text


def test_singular_alphadot_equation_and_absurd_start_exit_2() -> None:
    """m + rho S cbar CL_alphadot / 4 <= 0 makes (4.16)'s alpha-dot equation singular:
    for the Cessna m = 2650/32.2 = 82.3 slug, rho S cbar / 4 = 0.5067 slug, so CL_alphadot = -200 is."""
    assert 2650 / 32.2 + 2.377e-3 * 174 * 4.9 * -200 / 4 < 0
    r = run("simulate", "cessna182", "--throttle", "100", "--set", "aero.CL_alphadot=-200")
    assert r.exit_code == 2 and "CL_alphadot" in r.stderr and r.stderr.count("\n") == 1
    r = run("simulate", "cessna182", "--throttle", "100", "--perturb", "V=1e300")
    assert r.exit_code == 2 and r.stderr.count("\n") == 1


def test_undisturbed_unstable_trim_is_pointed_out() -> None:
    r = run("simulate", "transport", "--x-cm", "-0.3", "--throttle", "0.3", "--duration", "5")
    assert r.exit_code == 0 and "--perturb" in r.stderr


# --------------------------------------------------------------------------- hostile input, work bounds, outputs


def run_process(folder: Path, *args: str, stdin: str | None = None,
                timeout: float = 60.0) -> subprocess.CompletedProcess:
    """``aerotool simulate ARGS`` in a fresh interpreter, with a timeout: a hang fails instead of blocking."""
    return subprocess.run([sys.executable, "-m", "aerotool", "simulate", *args], capture_output=True, text=True,
                          cwd=folder, timeout=timeout, input=stdin)


def one_line(proc: subprocess.CompletedProcess, code: int, start: str) -> str:
    """The one error line (after any warnings about the aircraft file), nothing on stdout."""
    assert proc.returncode == code, (proc.returncode, proc.stdout, proc.stderr)
    assert proc.stdout == ""
    *warnings, last = proc.stderr.splitlines()
    assert proc.stderr.endswith("\n") and last.startswith(start), proc.stderr
    assert all(w.startswith("aerotool: warning: ") for w in warnings), proc.stderr
    assert "Traceback" not in proc.stderr
    return last


@pytest.mark.parametrize(("times", "words"), [
    (["--duration", "1e308", "--dt", "1e-10"], "aerotool: error: --duration: 1e+308 s is longer than the longest run"),
    (["--duration", "1e7", "--dt", "10"], "aerotool: error: --duration: 1e+07 s is longer than the longest run"),
    (["--duration", "1e6", "--dt", "0.1"], "aerotool: error: --dt: 10000001 samples is more than 5000000"),
    (["--duration", "-5"], "aerotool: error: --duration: expected a positive time, got -5 s"),
    (["--dt", "0"], "aerotool: error: --dt: expected a positive time, got 0 s"),
])
def test_absurd_times_are_refused_up_front(tmp_path: Path, times: list[str], words: str) -> None:
    proc = run_process(tmp_path, "cessna182", "--throttle", "100", *times, "--csv", "o.csv", "--png", "figs",
                       timeout=30)
    assert one_line(proc, 2, words)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(("args", "words"), [
    (["cessna182", "--throttle", "100", "--set", "mass.pitch_inertia=1e-9"], "stiff: the step size fell below 1e-05 s"),
    (["cessna182", "--throttle", "100", "--set", "mass.pitch_inertia=1"], "work bound: "),
    (["transport", "--pivot", "--speed", "400", "--set", "geometry.wing_area=1e8"], "work bound: "),
], ids=["tiny inertia", "small inertia", "huge wing pivot"])
def test_runaway_integration_work_stops_with_exit_1(tmp_path: Path, args: list[str], words: str) -> None:
    proc = run_process(tmp_path, *args, "--csv", "o.csv", "--png", "figs" if "--pivot" not in args else "p.png")
    message = one_line(proc, 1, "aerotool: simulation failed: ")
    assert words in message
    assert list(tmp_path.iterdir()) == []


def test_an_anti_damped_pivot_is_flown_and_said_so() -> None:
    """CM_alphadot = +1000 /rad: zeta = -d / (2 sqrt(k J)) far below -1 ahead of the ac: no oscillation."""
    result = ok(run("simulate", "transport", "--pivot", "--speed", "400", "--x-cm", "0.25,0,-0.2588,-0.5",
                    "--set", "aero.CM_alphadot=1000", "--json"))
    qS = 0.5 * 2.377e-3 * 400.0**2 * 2170.0
    J, chord = 4.1e6, 17.5
    d = qS * chord**2 / (2 * 400.0) * 1000.0
    for x in (0.25, 0.0):
        k = -qS * chord * (-0.022 * 180 / math.pi - 0.085 * 180 / math.pi * x)  # CM_alpha - CL_alpha x, per rad
        assert -d / (2 * math.sqrt(k * J)) < -1
    obj = json.loads(result.stdout)
    assert [c["verdict"] for c in obj["cases"]] == ["diverges", "diverges", "neutral", "diverges"]
    assert len(obj["events"]) == 4 and all(c["stopped_t_s"] is not None for c in obj["cases"])
    assert "aerotool: warning: CM_alphadot = 1000 /rad is positive" in result.stderr


@pytest.mark.parametrize("args", [["--initial", "V=150,V=160"], ["--initial", "V=150,v=160"],
                                  ["--throttle", "100", "--perturb", "alpha=1,alpha=2"]])
def test_a_key_given_twice_is_refused(tmp_path: Path, args: list[str]) -> None:
    result = run("simulate", "cessna182", *args, "--csv", "o.csv")
    assert "given twice" in one_error_line(result, tmp_path, set())


SCHEDULE = "t, elevator_deg, throttle\n0, 1.6, 100\n4, 1.6, 100\n6, 0.6, 140\n"


def test_schedule_from_standard_input_flies_as_the_file(tmp_path: Path) -> None:
    (tmp_path / "s.csv").write_text(SCHEDULE)
    common = ["simulate", "cessna182", "--throttle", "100", "--duration", "8", "--dt", "0.5"]
    ok(run(*common, "--schedule", "s.csv", "--csv", "file.csv"))
    result = CliRunner().invoke(app, [*common, "--schedule", "-", "--csv", "stdin.csv"], input=SCHEDULE)
    ok(result)
    assert (tmp_path / "stdin.csv").read_bytes() == (tmp_path / "file.csv").read_bytes()
    header, data = read_csv(tmp_path / "stdin.csv")
    assert data[:, header.index("throttle")] == pytest.approx(np.interp(data[:, 0], [0, 4, 6], [100, 100, 140]))


@pytest.mark.parametrize("kind", ["fifo", "dev-zero", "directory"])
def test_special_files_as_schedule_are_refused_at_once(tmp_path: Path, kind: str) -> None:
    if kind == "fifo":
        os.mkfifo(tmp_path / "pipe")
        name = "pipe"
    elif kind == "dev-zero":
        if not os.path.exists("/dev/zero"):
            pytest.skip("no /dev/zero on this system")
        name = "/dev/zero"
    else:
        (tmp_path / "folder").mkdir()
        name = "folder"
    before = {p.name for p in tmp_path.iterdir()}
    proc = run_process(tmp_path, "cessna182", "--throttle", "100", "--schedule", name, "--csv", "o.csv", timeout=30)
    assert f"--schedule {name}: " in one_line(proc, 2, "aerotool: error: ")
    assert {p.name for p in tmp_path.iterdir()} == before


def test_csv_dash_writes_the_csv_to_stdout_and_no_table(tmp_path: Path) -> None:
    common = ["simulate", "cessna182", "--throttle", "100", "--duration", "5", "--dt", "0.5"]
    result = ok(run(*common, "--csv", "-"))
    ok(run(*common, "--csv", "o.csv"))
    assert result.stdout == (tmp_path / "o.csv").read_text()
    assert result.stdout.splitlines()[0] == ",".join(FLIGHT_HEADER)
    pivot = ["simulate", "transport", "--pivot", "--speed", "400", "--x-cm", "0.25,0"]
    out = ok(run(*pivot, "--csv", "-")).stdout
    assert out.splitlines()[0] == "t_s,alpha_deg@x=0.25,alpha_deg@x=0" and "verdict" not in out


@pytest.mark.parametrize("args", [
    ["--csv", "-", "--json"],
    ["--csv", "same", "--png", "same"],
    ["--csv", "figs/time_histories.png", "--png", "figs"],
    ["--csv", "out/"],
])
def test_output_clashes_are_refused_before_the_run(tmp_path: Path, args: list[str]) -> None:
    (tmp_path / "figs").mkdir()
    result = run("simulate", "cessna182", "--throttle", "100", *args)
    one_error_line(result, tmp_path, {"figs"})
    assert list((tmp_path / "figs").iterdir()) == []


def test_a_folder_in_the_way_of_a_figure_is_refused_and_nothing_changes(tmp_path: Path) -> None:
    (tmp_path / "figs" / "time_histories.png").mkdir(parents=True)
    (tmp_path / "o.csv").write_text("old\n")
    result = run("simulate", "cessna182", "--throttle", "100", "--csv", "o.csv", "--png", "figs")
    assert "time_histories.png" in one_error_line(result, tmp_path, {"figs", "o.csv"})
    assert (tmp_path / "o.csv").read_text() == "old\n"
    assert not (tmp_path / "figs" / "trajectory.png").exists()


@pytest.mark.parametrize(("target", "args", "png"), [
    ("flight_figures", ["cessna182", "--throttle", "100", "--duration", "5"], "figs"),
    ("pivot_figure", ["transport", "--pivot", "--speed", "400", "--x-cm", "0.25"], "p.png"),
])
def test_a_failing_plot_leaves_no_file_and_an_existing_csv_untouched(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, target: str, args: list[str], png: str) -> None:
    import aerotool.output.simulate_figures as figures

    def broken(*_: object) -> None:
        raise RuntimeError("the plot failed")

    monkeypatch.setattr(figures, target, broken)
    (tmp_path / "o.csv").write_text("old\n")
    result = run("simulate", *args, "--csv", "o.csv", "--png", png)
    assert result.exit_code == 1 and result.stderr.startswith("aerotool: internal error: RuntimeError")
    assert {p.name for p in tmp_path.iterdir()} == {"o.csv"}
    assert (tmp_path / "o.csv").read_text() == "old\n"


def test_pivot_figure_as_svg(tmp_path: Path) -> None:
    ok(run("simulate", "transport", "--pivot", "--speed", "400", "--x-cm", "0.25,0", "--png", "p.svg"))
    text = (tmp_path / "p.svg").read_text()
    assert text.startswith("<?xml") and "<svg" in text


def test_a_height_perturbation_is_reported_as_one() -> None:
    obj = json.loads(ok(run("simulate", "cessna182", "--throttle", "100", "--perturb", "h=100", "--duration", "5",
                            "--json")).stdout)
    assert obj["perturbation"] == {"h_ft": 100.0}
    assert obj["initial"]["h_ft"] == 5100.0 and obj["condition"].endswith("+ perturbation")


@pytest.mark.parametrize("value", ["0.1,0.2", "0:0.2:0.1"])
def test_the_pivot_takes_one_value_per_set_key(value: str) -> None:
    r = run("simulate", "transport", "--pivot", "--speed", "400", "--set", f"mass.x_cm={value}", "--duration", "1")
    assert r.exit_code == 2
    assert r.stderr.strip() == (f"aerotool: error: --set mass.x_cm={value}: --pivot swings one aircraft, so --set "
                                "takes one value here; the pivot positions are a list in --x-cm")

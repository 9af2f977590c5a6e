"""``aerotool linearize`` end to end: --json contract, --csv DIR, --mat FILE, --png, errors.

Reference values are written here from the equations (4.16, 4.15) and unit definitions,
not taken from the program: theta' = q gives A[theta, q] = 1; h' = V sin(theta - alpha)
gives A[h, theta] = V and A[h, alpha] = -V in level flight; V' = ... - g sin(gamma) gives
A[V, theta] = -g; angles in degrees scale A[i, j] by (row unit)/(column unit).
"""

from __future__ import annotations

import csv
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner, Result

from aerotool.cli.app import app

G = 32.2
R2D = 180.0 / math.pi
CONTRACT = {"states", "inputs", "A", "B", "eigenvalues", "modes", "trim", "state_units", "input_units"}


def run(*args: str) -> Result:
    return CliRunner(env={"COLUMNS": "100"}).invoke(app, ["linearize", *args])


def json_object(result: Result) -> dict:
    assert result.exit_code == 0, result.stderr
    obj = json.loads(result.stdout)
    assert isinstance(obj, dict)
    return obj


def test_json_contract_cessna() -> None:
    result = run("cessna182", "--throttle", "100", "--json")
    obj = json_object(result)
    assert result.stderr == ""
    assert CONTRACT <= set(obj)
    assert obj["states"] == ["V", "alpha", "theta", "q"]
    assert obj["state_units"] == ["ft/s", "rad", "rad", "rad/s"]
    assert obj["inputs"] == ["elevator", "throttle"] and obj["input_units"] == ["rad", "hp"]
    A, B = np.array(obj["A"]), np.array(obj["B"])
    assert A.shape == (4, 4) and B.shape == (4, 2)
    assert A[2].tolist() == [0.0, 0.0, 0.0, 1.0]
    assert A[0, 2] == pytest.approx(-G, rel=1e-12)
    trim = obj["trim"]
    assert trim["throttle"] == 100.0 and trim["gamma_deg"] == 0.0
    w = np.array(obj["eigenvalues"])
    assert w.shape == (4, 2)
    eig = np.sort_complex(w[:, 0] + 1j * w[:, 1])
    assert np.allclose(eig, np.sort_complex(np.linalg.eigvals(A)), rtol=1e-10)
    names = [m["name"] for m in obj["modes"]]
    assert names == ["short period", "phugoid"]
    for m in obj["modes"]:
        assert {"name", "wn_rad_s", "zeta", "period_s", "t_half_s", "t_double_s"} <= set(m)
        re, im = m["eigenvalue"]
        assert m["wn_rad_s"] == pytest.approx(math.hypot(re, im))
        assert m["period_s"] == pytest.approx(2 * math.pi / im)
        assert m["t_half_s"] == pytest.approx(math.log(2) / -re) and m["t_double_s"] is None
    assert obj["stability"] == "stable"


def test_height_state_and_degrees() -> None:
    rad = json_object(run("transport", "--x-cm", "-0.25", "--throttle", "0.3", "--states", "V,alpha,theta,q,h",
                          "--json"))
    deg = json_object(run("transport", "--x-cm", "-0.25", "--throttle", "0.3", "--states", "V,alpha,theta,q,h",
                          "--angles", "deg", "--json"))
    V = rad["trim"]["V_ft_s"]
    i = {s: k for k, s in enumerate(rad["states"])}
    A, Ad = np.array(rad["A"]), np.array(deg["A"])
    assert A[i["h"], i["theta"]] == pytest.approx(V, rel=1e-12)
    assert A[i["h"], i["alpha"]] == pytest.approx(-V, rel=1e-12)
    assert deg["state_units"] == ["ft/s", "deg", "deg", "deg/s", "ft"] and deg["input_units"] == ["deg", "fraction"]
    assert Ad[i["h"], i["theta"]] == pytest.approx(V / R2D, rel=1e-12)  # ft/s per deg
    assert Ad[i["alpha"], i["V"]] == pytest.approx(A[i["alpha"], i["V"]] * R2D, rel=1e-12)
    assert np.array(deg["B"])[i["q"], 1] == pytest.approx(np.array(rad["B"])[i["q"], 1] * R2D, rel=1e-12)
    assert np.allclose(np.array(deg["eigenvalues"]), np.array(rad["eigenvalues"]), rtol=1e-12, atol=1e-15)
    assert rad["modes"][-1]["name"] == "height mode"
    # the transport at x_cm = -0.25 is statically stable but has a slow divergent root
    assert rad["trim"]["static_margin"] > 0
    assert any(m["t_double_s"] is not None for m in rad["modes"])
    assert rad["stability"] == "unstable"


def test_behind_the_neutral_point_names_the_divergence() -> None:
    result = run("cessna182", "--throttle", "100", "--x-cm", "-0.3", "--json")
    obj = json_object(result)
    assert "pitch divergence" in [m["name"] for m in obj["modes"]]
    assert "statically unstable" in result.stderr  # the trim's warning, on stderr


def test_table_names_states_units_and_modes() -> None:
    result = run("cessna182", "--throttle", "100")
    assert result.exit_code == 0, result.stderr
    out = result.stdout
    for text in ("alpha [rad]", "q [rad/s]", "V' [ft/s^2]", "elevator [rad]", "throttle [hp]", "short period",
                 "phugoid", "eigenvalue [rad/s]"):
        assert text in out, text
    assert max(len(line) for line in out.splitlines()) <= 100


def read_csv(path: Path) -> list[list[str]]:
    with path.open(newline="") as fh:
        return list(csv.reader(fh))


def test_csv_folder(tmp_path: Path) -> None:
    folder = tmp_path / "model"
    result = run("cessna182", "--throttle", "100", "--csv", str(folder), "--json")
    obj = json_object(result)
    a = read_csv(folder / "A.csv")
    assert a[0] == ["state", "V_ft_s", "alpha_rad", "theta_rad", "q_rad_s"]
    assert [r[0] for r in a[1:]] == ["V_ft_s", "alpha_rad", "theta_rad", "q_rad_s"]
    assert np.allclose([[float(v) for v in r[1:]] for r in a[1:]], obj["A"], rtol=1e-15)
    b = read_csv(folder / "B.csv")
    assert b[0] == ["state", "elevator_rad", "throttle_hp"]
    assert np.allclose([[float(v) for v in r[1:]] for r in b[1:]], obj["B"], rtol=1e-15)
    e = read_csv(folder / "eigenvalues.csv")
    assert e[0][:3] == ["re_rad_s", "im_rad_s", "mode"] and "period_s" in e[0]
    assert len(e) == 1 + 4
    got = np.sort_complex([complex(float(r[0]), float(r[1])) for r in e[1:]])
    want = np.sort_complex([complex(*w) for w in obj["eigenvalues"]])
    assert np.allclose(got, want, rtol=1e-15)
    assert {r[2] for r in e[1:]} == {"short period", "phugoid"}


def test_mat_file_loads_back(tmp_path: Path) -> None:
    from scipy.io import loadmat

    path = tmp_path / "model.mat"
    obj = json_object(run("cessna182", "--throttle", "100", "--states", "V,alpha,theta,q,h", "--mat", str(path),
                          "--json"))
    m = loadmat(path)
    assert np.array_equal(m["A"], np.array(obj["A"]))
    assert np.array_equal(m["B"], np.array(obj["B"]))
    assert np.array_equal(m["C"], np.eye(5))
    assert np.array_equal(m["D"], np.zeros((5, 2)))
    assert [str(s[0]) for s in m["state_names"].ravel()] == ["V", "alpha", "theta", "q", "h"]
    assert [str(s[0]) for s in m["input_names"].ravel()] == ["elevator", "throttle"]
    assert float(m["V_ft_s"].ravel()[0]) == pytest.approx(obj["trim"]["V_ft_s"])


def test_png(tmp_path: Path) -> None:
    path = tmp_path / "eig.png"
    result = run("transport", "--x-cm", "-0.25", "--throttle", "0.3", "--png", str(path))
    assert result.exit_code == 0, result.stderr
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20_000


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--throttle", "100", "--states", "V,alpha,p"], "p (range)"),
        (["--throttle", "100", "--states", "V,beta"], "unknown state"),
        (["--throttle", "100", "--states", "V,V"], "more than once"),
        (["--throttle", "100", "--states", ""], "--states"),
        (["--throttle", "100", "--png", "no/such/folder/e.png"], "does not exist"),
        (["--throttle", "100", "--speed", "150", "--elevator", "0"], "trim fixes two"),
        (["--throttle", "lots"], "--throttle"),
    ],
)
def test_bad_input_exit_2_one_line(args: list[str], needle: str, tmp_path: Path,
                                   monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    result = run("cessna182", *args)
    assert result.exit_code == 2
    assert result.stdout == ""
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], result.stderr
    assert list(tmp_path.iterdir()) == []


def test_csv_onto_a_file_is_exit_2(tmp_path: Path) -> None:
    target = tmp_path / "A.csv"
    target.write_text("x")
    result = run("cessna182", "--throttle", "100", "--csv", str(target))
    assert result.exit_code == 2 and "expected a folder" in result.stderr


def test_no_trim_exit_1_and_no_files(tmp_path: Path) -> None:
    # gliding with elevator 0 and the cg at the neutral point: CM about the cg is
    # CM0 - CL0 x_np != 0 at every alpha (4.18), no equilibrium
    folder = tmp_path / "out"
    result = run("cessna182", "--glide", "--x-cm", repr(-0.613 / 4.41), "--csv", str(folder), "--json")
    assert result.exit_code == 1
    assert result.stdout == ""
    assert len(result.stderr.strip().splitlines()) == 1 and "no solution" in result.stderr
    assert not folder.exists()


def test_linearize_json_does_not_import_matplotlib(tmp_path: Path) -> None:
    code = ("import sys; sys.argv = ['aerotool', 'linearize', 'cessna182', '--throttle', '100', '--json'];\n"
            "from aerotool.cli.app import run\n"
            "run()\n"
            "print('MATPLOTLIB' if 'matplotlib' in sys.modules else 'LEAN', file=sys.stderr)")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path, timeout=120)
    assert json.loads(proc.stdout)["states"] == ["V", "alpha", "theta", "q"]
    assert proc.stderr.strip().endswith("LEAN"), proc.stderr


# --- compute, render, then write (issue 9); tables at 80 and 120 columns (issue 8) -------


def test_a_failing_plot_writes_nothing(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from aerotool.output import linear_figure

    def broken(*args: object, **kwargs: object) -> bytes:
        raise RuntimeError("the plot failed")

    monkeypatch.setattr(linear_figure, "eigenvalue_figure", broken)
    mat = tmp_path / "model.mat"
    mat.write_bytes(b"old")
    folder = tmp_path / "model"
    result = run("cessna182", "--throttle", "100", "--csv", str(folder), "--mat", str(mat), "--png",
                 str(tmp_path / "eig.png"))
    assert result.exit_code == 1 and result.stderr.startswith("aerotool: internal error: RuntimeError")
    assert mat.read_bytes() == b"old"  # an existing output is left untouched
    assert not folder.exists() and not (tmp_path / "eig.png").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["model.mat"]


@pytest.mark.parametrize("second", ["--png", "--mat"])
def test_two_outputs_on_one_path_are_refused_before_computing(tmp_path: Path, second: str) -> None:
    target = tmp_path / "x.png"
    first = "--mat" if second == "--png" else "--png"
    result = run("cessna182", "--throttle", "100", first, str(target), second, str(target))
    assert result.exit_code == 2 and "writes there too" in result.stderr
    assert not target.exists()


def test_a_folder_named_like_an_output_file_is_refused(tmp_path: Path) -> None:
    folder = tmp_path / "model"
    (folder / "A.csv").mkdir(parents=True)  # a folder where A.csv must go
    result = run("cessna182", "--throttle", "100", "--csv", str(folder))
    assert result.exit_code == 2 and "A.csv" in result.stderr
    assert sorted(p.name for p in folder.iterdir()) == ["A.csv"]


def test_png_svg_pdf_by_extension(tmp_path: Path) -> None:
    for name, magic in (("eig.svg", b"<?xml"), ("eig.pdf", b"%PDF")):
        result = run("cessna182", "--throttle", "100", "--png", str(tmp_path / name))
        assert result.exit_code == 0, result.stderr
        assert (tmp_path / name).read_bytes()[:5].startswith(magic)


def test_mat_to_stdout_prints_no_table(tmp_path: Path) -> None:
    result = run("cessna182", "--throttle", "100", "--mat", "-")
    assert result.exit_code == 0, result.stderr
    assert result.stdout_bytes.startswith(b"MATLAB 5.0 MAT-file")
    assert b"eigenvalues and modes" not in result.stdout_bytes


@pytest.mark.parametrize("columns", ["80", "120"])
@pytest.mark.parametrize("args", [
    ["transport", "--x-cm", "-0.25", "--throttle", "0.3", "--states", "V,alpha,theta,q,h", "--angles", "deg"],
    ["cessna182", "--throttle", "100", "--altitude", "5000", "--states", "V,alpha,theta,q,h"],
    ["transport", "--x-cm", "-0.3", "--throttle", "0.3"],
])
def test_tables_never_cut_a_number(columns: str, args: list[str]) -> None:
    result = CliRunner(env={"COLUMNS": columns}).invoke(app, ["linearize", *args])
    assert result.exit_code == 0, result.stderr
    assert "…" not in result.stdout
    assert max(len(line) for line in result.stdout.splitlines()) <= int(columns)
    obj = json_object(CliRunner().invoke(app, ["linearize", *args, "--json"]))
    for mode in obj["modes"]:  # every mode's numbers are printed whole
        assert mode["name"].split(" (")[0] in result.stdout
        assert f"{mode['wn_rad_s']:.4g}" in result.stdout or f"{mode['wn_rad_s']:.3e}" in result.stdout

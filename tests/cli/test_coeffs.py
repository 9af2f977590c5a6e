"""``aerotool coeffs`` end to end: CSV, JSON, PNG and the terminal table (exercises 14, 16).

Values are checked against the notes' formulas written out here on the notes' data
(section 4.5 transport, 4.4 Cessna), not against the program's own output.
"""

from __future__ import annotations

import csv
import io
import itertools
import json
import math
import os
import struct
import subprocess
import sys
import zlib
from pathlib import Path

import pytest
from typer.testing import CliRunner, Result

from aerotool.cli.app import app

BASE_COLUMNS = ["alpha_deg", "CL", "CD", "L_over_D", "CX", "CZ", "CM_R", "x_cp", "CMalpha_cp"]
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
DEG = math.pi / 180

# The notes' data, derivatives per degree as printed for the transport (4.5).
TRANSPORT = {"CL0": 0.2, "CLa": 0.085, "CLel": 0.0, "CDM": 0.016, "k": 0.042, "CM0": 0.05, "CMa": -0.022,
             "CMel": -0.016, "per": "deg"}
CESSNA = {"CL0": 0.307, "CLa": 4.41, "CLel": 0.43, "CDM": 0.0223, "k": 0.0554, "CM0": 0.04, "CMa": -0.613,
          "CMel": -1.122, "per": "rad"}


def run(*args: str) -> Result:
    return CliRunner(env={"COLUMNS": "250"}).invoke(app, ["coeffs", *args])


def expected_row(d: dict, alpha_deg: float, el_deg: float, points: list[tuple[float, float]]) -> dict[str, float]:
    """One CSV row by hand from (3.12), (3.14), (3.17), (3.20), (3.22), (3.24), (3.30), (3.31)."""
    per_deg = d["per"] == "deg"
    a, el = (alpha_deg, el_deg) if per_deg else (alpha_deg * DEG, el_deg * DEG)  # in the data's angle unit
    ar = alpha_deg * DEG
    CL = d["CL0"] + d["CLa"] * a + d["CLel"] * el
    CD = d["CDM"] + d["k"] * CL**2
    CMR = d["CM0"] + d["CMa"] * a + d["CMel"] * el
    CX = CL * math.sin(ar) - CD * math.cos(ar)
    CZ = -CL * math.cos(ar) - CD * math.sin(ar)
    x_cp = CMR / CL
    to_per_rad = 180 / math.pi if per_deg else 1.0
    row = {"alpha_deg": alpha_deg, "CL": CL, "CD": CD, "L_over_D": CL / CD, "CX": CX, "CZ": CZ, "CM_R": CMR,
           "x_cp": x_cp, "CMalpha_cp": (d["CMa"] - d["CLa"] * x_cp) * to_per_rad}
    for x, z in points:
        tag = f"x={x:g}" + (f",z={z:g}" if z else "")
        row[f"CM_exact@{tag}"] = CMR + CZ * x - CX * z
        row[f"CM_approx@{tag}"] = CMR - CL * x
    return row


def read_csv(path: Path) -> tuple[list[str], list[dict[str, str]]]:
    with path.open(newline="", encoding="utf-8") as fh:
        reader = csv.DictReader(fh)
        rows = list(reader)
        return list(reader.fieldnames or []), rows


def test_csv_header(tmp_path: Path) -> None:
    out = tmp_path / "coeffs.csv"
    result = run("transport", "--x-cm", "0.25,0,-0.2588,-0.5", "--csv", str(out))
    assert result.exit_code == 0, result.stderr
    header, _ = read_csv(out)
    points = ["0.25", "0", "-0.2588", "-0.5"]
    assert header == BASE_COLUMNS + [f"CM_{kind}@x={p}" for p in points for kind in ("exact", "approx")]


def test_csv_header_with_z(tmp_path: Path) -> None:
    out = tmp_path / "coeffs.csv"
    assert run("cessna182", "--x-cm", "0.25", "--z-cm", "0.1", "--csv", str(out)).exit_code == 0
    header, _ = read_csv(out)
    assert header[-2:] == ["CM_exact@x=0.25,z=0.1", "CM_approx@x=0.25,z=0.1"]


@pytest.mark.parametrize(
    ("name", "data", "xs"),
    [("transport", TRANSPORT, [0.25, 0.0, -0.2588, -0.5]), ("cessna182", CESSNA, [0.25, 0.0, -0.139, -0.25])],
)
@pytest.mark.parametrize("el_deg", [0.0, -2.0])
def test_csv_values(tmp_path: Path, name: str, data: dict, xs: list[float], el_deg: float) -> None:
    out = tmp_path / "coeffs.csv"
    result = run(name, "--alpha", "-5:16:0.5", "--x-cm", ",".join(f"{x:g}" for x in xs),
                 "--elevator", f"{el_deg:g}", "--csv", str(out))
    assert result.exit_code == 0, result.stderr
    header, rows = read_csv(out)
    assert len(rows) == 43  # -5, -4.5, ..., 16
    clipped = 0
    for i, row in enumerate(rows):
        alpha = -5.0 + 0.5 * i
        assert float(row["alpha_deg"]) == pytest.approx(alpha, abs=1e-9)
        ref = expected_row(data, alpha, el_deg, [(x, 0.0) for x in xs])
        assert set(ref) == set(header)
        for key, value in ref.items():
            if key in ("x_cp", "CMalpha_cp") and abs(ref["x_cp"]) > 5:
                assert row[key] == "", (key, alpha)  # clipped near CL = 0: empty field
                clipped += 1
                continue
            assert float(row[key]) == pytest.approx(value, rel=1e-8, abs=1e-11), (key, alpha)
    if el_deg == 0.0:
        assert clipped > 0  # both grids cross CL = 0 (-2.35 deg transport, -3.99 deg Cessna)


def test_default_alpha_range(tmp_path: Path) -> None:
    out = tmp_path / "c.csv"
    assert run("cessna182", "--csv", str(out)).exit_code == 0
    _, rows = read_csv(out)
    alphas = [float(r["alpha_deg"]) for r in rows]
    assert alphas[0] == pytest.approx(-5.0) and alphas[-1] == pytest.approx(20.0)
    assert len(alphas) == 51
    assert all(b > a for a, b in itertools.pairwise(alphas))


def test_default_point_is_the_files_x_cm(tmp_path: Path) -> None:
    out = tmp_path / "c.csv"
    assert run("cessna182", "--set", "mass.x_cm=0.1", "--csv", str(out)).exit_code == 0
    header, _ = read_csv(out)
    assert header[len(BASE_COLUMNS):] == ["CM_exact@x=0.1", "CM_approx@x=0.1"]


def test_json(tmp_path: Path) -> None:
    result = run("transport", "--alpha", "-3:3:1", "--x-cm", "0.25,-0.5", "--json")
    assert result.exit_code == 0, result.stderr
    obj = json.loads(result.stdout)  # exactly one JSON object
    assert isinstance(obj, dict)
    assert obj["aircraft"] == "Transport"
    assert obj["x"] == [0.25, -0.5]
    assert len(obj["rows"]) == 7
    for row in obj["rows"]:
        ref = expected_row(TRANSPORT, row["alpha_deg"], 0.0, [(0.25, 0.0), (-0.5, 0.0)])
        assert set(row) == set(ref)
        for key, value in ref.items():
            if abs(ref["x_cp"]) > 5 and key in ("x_cp", "CMalpha_cp"):
                assert row[key] is None  # NaN is null in JSON, never the invalid NaN token
            else:
                assert row[key] == pytest.approx(value, rel=1e-8, abs=1e-11), key
    assert "NaN" not in result.stdout


def _png_size(data: bytes) -> tuple[int, int]:
    assert data[:8] == PNG_SIGNATURE
    length, kind = struct.unpack(">I4s", data[8:16])
    assert kind == b"IHDR" and length == 13
    width, height = struct.unpack(">II", data[16:24])
    crc = struct.unpack(">I", data[16 + length:20 + length])[0]
    assert crc == zlib.crc32(data[12:16 + length]) & 0xFFFFFFFF
    return width, height


def _png_chunks(data: bytes) -> list[bytes]:
    kinds, pos = [], 8
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        kinds.append(kind)
        pos += 12 + length
    return kinds


@pytest.mark.parametrize(("name", "xs"), [("transport", "0.25,0,-0.2588,-0.5"), ("cessna182", "0.25,0,-0.139,-0.25")])
def test_png_written_and_valid(tmp_path: Path, name: str, xs: str) -> None:
    out = tmp_path / "sheet.png"
    result = run(name, "--x-cm", xs, "--png", str(out))
    assert result.exit_code == 0, result.stderr
    data = out.read_bytes()
    width, height = _png_size(data)
    assert width >= 1200 and height >= 1000 and width > height  # one big landscape sheet
    kinds = _png_chunks(data)
    assert kinds[0] == b"IHDR" and kinds[-1] == b"IEND" and b"IDAT" in kinds
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sheet.png"]  # no temporary left behind


def test_png_coarse_grid_and_json_together(tmp_path: Path) -> None:
    """A grid whose two points straddle CL = 0, one alpha only, and --json with --png."""
    for alpha in ("-5:20:5", "3"):
        out = tmp_path / f"s{len(alpha)}.png"
        result = run("transport", "--alpha", alpha, "--png", str(out), "--json")
        assert result.exit_code == 0, result.stderr
        assert json.loads(result.stdout)["aircraft"] == "Transport"
        _png_size(out.read_bytes())


def test_png_does_not_need_pyplot(tmp_path: Path) -> None:
    """The sheet is drawn with the Figure API and the Agg canvas: pyplot is never imported.

    Run in a fresh interpreter, with a GUI backend requested, so nothing imported by other
    tests can hide an import and a display backend would be noticed.
    """
    out = tmp_path / "a.png"
    code = (
        "import sys\n"
        "from aerotool.cli.app import run\n"
        f"sys.argv = ['aerotool', 'coeffs', 'cessna182', '--png', {str(out)!r}, '--json']\n"
        "assert run() == 0\n"
        "sys.stderr.write(repr(sorted(m for m in sys.modules if m.startswith('matplotlib.pyplot'))))\n"
    )
    env = {**os.environ, "MPLBACKEND": "TkAgg", "DISPLAY": ""}
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr.strip().endswith("[]"), proc.stderr
    _png_size(out.read_bytes())


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--alpha", "1:2"], ("--alpha", "START:STOP:STEP")),
        (["--alpha", "0:10:-1"], ("--alpha", "STEP")),
        (["--alpha", "0:10:0"], ("--alpha", "STEP")),
        (["--x-cm", "abc"], ("--x-cm", "'abc'")),
        (["--elevator", "3parsecs"], ("--elevator", "unknown unit 'parsecs'")),
        (["--z-cm", "deep"], ("--z-cm", "'deep'")),
        (["--set", "aero.CL_alpa=4"], ("did you mean 'CL_alpha'",)),
    ],
)
def test_bad_option_exits_2_and_writes_nothing(tmp_path: Path, args: list[str], words: tuple[str, ...]) -> None:
    csv_out, png_out = tmp_path / "c.csv", tmp_path / "c.png"
    result = run("cessna182", *args, "--csv", str(csv_out), "--png", str(png_out))
    assert result.exit_code == 2
    assert result.stdout == ""
    assert result.stderr.count("\n") == 1 and result.stderr.startswith("aerotool: error: ")
    for word in words:
        assert word in result.stderr, (word, result.stderr)
    assert list(tmp_path.iterdir()) == []


def test_failing_run_leaves_an_existing_file_alone(tmp_path: Path) -> None:
    out = tmp_path / "c.csv"
    out.write_text("previous results\n", encoding="utf-8")
    result = run("cessna182", "--alpha", "1:2", "--csv", str(out))
    assert result.exit_code == 2
    assert out.read_text(encoding="utf-8") == "previous results\n"


def test_bad_aircraft_file_writes_nothing(tmp_path: Path) -> None:
    bad = Path(__file__).resolve().parents[1] / "fixtures" / "bad" / "unknown_key.yaml"
    out = tmp_path / "c.csv"
    result = run(str(bad), "--csv", str(out))
    assert result.exit_code == 2
    assert not out.exists()


@pytest.mark.parametrize("option", ["--csv", "--png"])
def test_output_into_missing_folder(tmp_path: Path, option: str) -> None:
    target = tmp_path / "no" / "such" / "dir" / "out"
    result = run("cessna182", option, str(target))
    assert result.exit_code == 2
    assert result.stderr.count("\n") == 1 and option in result.stderr and "does not exist" in result.stderr
    assert not (tmp_path / "no").exists()


def test_terminal_table() -> None:
    result = run("transport", "--x-cm", "0.25,-0.5")
    assert result.exit_code == 0, result.stderr
    out = result.stdout
    assert "Transport" in out
    for word in ("alpha [deg]", "CL", "CD", "x_cp [cbar]", "CMalpha_cp [1/rad]", "CM exact", "CM approx"):
        assert word in out, word
    assert "13 of 51 alphas shown" in out  # a readable subset of the default grid, every 2 deg
    assert result.stderr == ""


def test_terminal_table_values() -> None:
    """The alpha = 0 row of the transport: CL = CL0 = 0.2, x_cp = CM0/CL0 = 0.25."""
    result = run("transport", "--alpha", "-2:2:1", "--x-cm", "0.25")
    assert result.exit_code == 0, result.stderr
    rows = [line.split() for line in result.stdout.splitlines()]
    zero = [r for r in rows if r and r[0] == "0"]
    assert zero, result.stdout
    assert zero[0][1] == "0.2000" and "0.2500" in zero[0]


def test_csv_is_plain_text_readable_by_csv_module(tmp_path: Path) -> None:
    """No index column, no quoting of names, a newline-terminated last line."""
    out = tmp_path / "c.csv"
    assert run("cessna182", "--alpha", "0", "--csv", str(out)).exit_code == 0
    text = out.read_text(encoding="utf-8")
    assert text.endswith("\n") and text.count("\n") == 2
    assert next(csv.reader(io.StringIO(text)))[0] == "alpha_deg"


def test_csv_on_stdout_is_exactly_the_csv(tmp_path: Path) -> None:
    """``--csv -``: the CSV and nothing else on stdout (no table after it), the same bytes as a file gets."""
    args = ("transport", "--alpha", "-2:2:1", "--x-cm", "0.25,-0.5")
    to_file = tmp_path / "c.csv"
    assert run(*args, "--csv", str(to_file)).exit_code == 0
    result = run(*args, "--csv", "-")
    assert result.exit_code == 0, result.stderr
    assert result.stdout == to_file.read_text(encoding="utf-8")
    rows = list(csv.DictReader(io.StringIO(result.stdout)))
    assert [float(r["alpha_deg"]) for r in rows] == [-2.0, -1.0, 0.0, 1.0, 2.0]
    ref = expected_row(TRANSPORT, 0.0, 0.0, [(0.25, 0.0), (-0.5, 0.0)])
    assert float(rows[2]["CL"]) == pytest.approx(ref["CL"], rel=1e-12)
    assert float(rows[2]["CM_approx@x=-0.5"]) == pytest.approx(ref["CM_approx@x=-0.5"], rel=1e-12)
    assert result.stderr == ""
    assert list(tmp_path.iterdir()) == [to_file]  # no file named '-'


def test_csv_on_stdout_and_json_is_refused(tmp_path: Path) -> None:
    result = run("cessna182", "--csv", "-", "--json")
    assert result.exit_code == 2 and result.stdout == ""
    assert result.stderr.count("\n") == 1 and "standard output" in result.stderr


@pytest.mark.parametrize(("suffix", "magic"), [(".svg", b"<svg"), (".pdf", b"%PDF-")])
def test_vector_formats_by_extension(tmp_path: Path, suffix: str, magic: bytes) -> None:
    """``--png sheet.svg`` writes an SVG, ``.pdf`` a PDF (not a PNG under that name)."""
    out = tmp_path / f"sheet{suffix}"
    result = run("cessna182", "--alpha", "-4:12:4", "--png", str(out), "--json")
    assert result.exit_code == 0, result.stderr
    data = out.read_bytes()
    assert not data.startswith(PNG_SIGNATURE)
    assert magic in data[:400]
    if suffix == ".svg":
        assert b"CL vs alpha" in data  # a panel title, as text in the vector file


def test_failing_plot_writes_nothing_and_keeps_existing_files(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Compute, render everything, then write: a plot that fails leaves no CSV and no PNG behind."""
    import aerotool.output.coeffs_figure as sheet

    def broken(*args: object, **kwargs: object) -> bytes:
        raise RuntimeError("the plot failed")

    monkeypatch.setattr(sheet, "render_coefficient_sheet", broken)
    old_csv, new_png = tmp_path / "c.csv", tmp_path / "c.png"
    old_csv.write_text("previous results\n", encoding="utf-8")
    result = run("cessna182", "--csv", str(old_csv), "--png", str(new_png))
    assert result.exit_code != 0
    assert result.exit_code == 1 and result.stderr.startswith("aerotool: internal error: RuntimeError")
    assert old_csv.read_text(encoding="utf-8") == "previous results\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.csv"]


@pytest.mark.parametrize(("option", "value"), [("--x-cm", "0.25,1e300"), ("--x-cm", "-2.5"), ("--z-cm", "1e300")])
def test_far_off_points_exit_2(tmp_path: Path, option: str, value: str) -> None:
    """As for trim and sweep-cm: a point more than 2 chords from R is refused before any output."""
    out = tmp_path / "c.csv"
    result = run("cessna182", option, value, "--csv", str(out))
    assert result.exit_code == 2 and result.stdout == ""
    assert result.stderr.count("\n") == 1 and option in result.stderr and "2 cbar" in result.stderr
    assert not out.exists()


def test_drag_free_polar_gives_null_not_warnings() -> None:
    """k = CD_min = 0: CD is 0, L/D has no finite value (null in JSON), and numpy says nothing on stderr."""
    result = run("cessna182", "--set", "aero.k=0", "--set", "aero.CD_min=0", "--alpha", "0:4:4", "--json")
    assert result.exit_code == 0, result.stderr
    assert "Warning" not in result.stderr
    rows = json.loads(result.stdout)["rows"]
    assert [r["CD"] for r in rows] == [0.0, 0.0]
    assert [r["L_over_D"] for r in rows] == [None, None]
    assert rows[0]["CL"] == pytest.approx(CESSNA["CL0"], rel=1e-12)


@pytest.mark.parametrize("name", ["transport", "cessna182-stall"])
def test_si_changes_nothing_the_coefficients_are_dimensionless(tmp_path: Path, name: str) -> None:
    """CL, CD, CM, x_cp (cbar), alpha (deg), CL_max: the same JSON, CSV, table and sheet in SI units."""
    from aerotool.output import units

    args = (name, "--alpha", "-4:20:2", "--x-cm", "0.25,-0.1")
    try:
        outputs = {}
        for system in ("imperial", "si"):
            csv_out, svg_out = tmp_path / f"{system}.csv", tmp_path / f"{system}.svg"
            json_run = run(*args, "--json", "--csv", str(csv_out), "--png", str(svg_out), "--units", system)
            table_run = run(*args, "--units", system)
            assert json_run.exit_code == table_run.exit_code == 0, json_run.stderr + table_run.stderr
            paths = svg_out.read_text().count("<path")
            outputs[system] = (json_run.stdout, csv_out.read_text(), table_run.stdout, paths)
    finally:
        units.use("imperial")
    assert outputs["si"] == outputs["imperial"]
    assert "CL_max" in outputs["si"][0] or name == "transport"

"""``aircraft import-avl`` end to end: options, errors, the file written, and commands run on it.

The command is run on a small app of its own that has the same error boundary as
``aerotool`` (exit codes from :mod:`aerotool.cli.errors`), and also through
``aerotool.cli.app.app`` once the lead has registered it there as ``aircraft import-avl``.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest
import typer
from si_support import LBF
from typer.core import TyperGroup
from typer.testing import CliRunner, Result

from aerotool.cli import import_avl as command
from aerotool.cli.app import app as aerotool_app
from aerotool.cli.errors import translate
from aerotool.core.errors import AerotoolError
from aerotool.model.loader import load_aircraft
from aerotool.output.console import error

AVL = Path(__file__).resolve().parents[1] / "fixtures" / "avl"
TWO = str(AVL / "two_controls.st")
M_PER_FT = 0.3048
LB_PER_N = 0.2248089430997105
SLUG_PER_KG = 0.06852176585679176


class _Boundary(TyperGroup):
    """The error boundary of ``aerotool.cli.app``: an aerotool error is one line and its exit code."""

    def invoke(self, ctx: Any) -> Any:
        try:
            return super().invoke(ctx)
        except AerotoolError as exc:
            label, message, code = translate(exc)
            error(message, label)
            raise typer.Exit(code) from None


def _own_app() -> typer.Typer:
    app = typer.Typer(cls=_Boundary, pretty_exceptions_enable=False)
    command.register(app)

    @app.callback()
    def _root() -> None:
        """The command alone."""

    return app


def _registered() -> bool:
    from aerotool.cli import aircraft

    group = typer.main.get_command(aircraft.app)
    return "import-avl" in getattr(group, "commands", {})


OWN = _own_app()
RUNNERS: list[str] = ["own", *(["aerotool"] if _registered() else [])]


@pytest.fixture(params=RUNNERS)
def run(request: pytest.FixtureRequest) -> Callable[..., Result]:
    def invoke(*args: str, stdin: str | None = None) -> Result:
        if request.param == "own":
            return CliRunner(env={"COLUMNS": "200"}).invoke(OWN, ["import-avl", *args], input=stdin)
        return CliRunner(env={"COLUMNS": "200"}).invoke(aerotool_app, ["aircraft", "import-avl", *args], input=stdin)

    return invoke


def aerotool(*args: str) -> Result:
    return CliRunner(env={"COLUMNS": "200"}).invoke(aerotool_app, list(args))


BASE = ("--weight", "2400lb", "--pitch-inertia", "1300slug*ft^2", "--length-unit", "m")


def test_writes_a_file_that_validates_and_gives_avl_neutral_point(run: Callable[..., Result], tmp_path: Path) -> None:
    out = tmp_path / "tx2.yaml"
    result = run(TWO, *BASE, "--elevator", "elevator", "--output", str(out))
    assert result.exit_code == 0, result.stderr
    assert result.stdout == ""
    assert "aerotool: warning: AVL gives no alpha-dot derivatives" in result.stderr
    assert f"wrote {out}" in result.stderr
    validated = aerotool("aircraft", "validate", str(out))
    assert validated.exit_code == 0, validated.stderr
    assert "valid (Trainer TX-2 (flaps 10))" in validated.stderr
    np_result = aerotool("neutral-point", str(out), "--json")
    assert np_result.exit_code == 0, np_result.stderr
    # AVL: Xref = 2.1 m, Xnp = 2.459036 m, Cref = 1.49 m -> x_np = (Xref - Xnp) / Cref, + forward of R
    assert json.loads(np_result.stdout)["x_np"] == pytest.approx((2.1 - 2.459036) / 1.49, abs=1e-6)
    ac = load_aircraft(str(out))
    alpha, el = math.radians(3.5), math.radians(-2.5)
    a = ac.aero
    assert a.CL0 + a.CL_alpha * alpha + a.CL_elevator * el == pytest.approx(0.61234, abs=1e-9)  # AVL CLtot
    assert a.CM0 + a.CM_alpha * alpha + a.CM_elevator * el == pytest.approx(-0.04321, abs=1e-9)  # AVL Cmtot


def test_units_of_the_options(run: Callable[..., Result], tmp_path: Path) -> None:
    out = tmp_path / "odd.yml"
    result = run(str(AVL / "odd_spacing.st"), "--weight", "10.5kN", "--pitch-inertia", "1760 kg*m^2",
                 "--length-unit", "ft", "--x-cm", "0.05", "-o", str(out))
    assert result.exit_code == 0, result.stderr
    ac = load_aircraft(str(out))
    assert ac.weight_lb == pytest.approx(10500 * LB_PER_N, rel=1e-9)                     # 2360.49 lb
    assert ac.pitch_inertia_slug_ft2 == pytest.approx(1760 * SLUG_PER_KG / M_PER_FT**2, rel=1e-9)  # 1298.1
    assert ac.wing_area_ft2 == pytest.approx(174.0) and ac.chord_ft == pytest.approx(4.9) and ac.x_cm == 0.05
    text = out.read_text()
    assert "wing_area: 174 ft^2" in text and "chord: 4.9 ft" in text


def test_json_values(run: Callable[..., Result], tmp_path: Path) -> None:
    out = tmp_path / "tx2.yaml"
    result = run(TWO, *BASE, "--elevator", "d02", "--output", str(out), "--json")
    assert result.exit_code == 0, result.stderr
    obj = json.loads(result.stdout)
    assert obj["aircraft"] == "Trainer TX-2 (flaps 10)" and obj["run_case"] == "approach, flaps 10"
    assert obj["elevator"] == {"name": "elevator", "column": "d02", "deflection_deg": -2.5,
                               "CL_per_deg": 0.006789, "CM_per_deg": -0.025432}
    assert obj["other_controls"][0]["name"] == "flap"
    assert obj["aero"]["CL_alpha_per_rad"] == 5.123456
    assert obj["aero"]["CM_elevator_per_rad"] == pytest.approx(-0.025432 * 180 / math.pi, rel=1e-12)
    assert obj["aero"]["CL0"] == pytest.approx(0.61234 - 5.123456 * math.radians(3.5) + 0.006789 * 2.5, rel=1e-12)
    assert obj["aero"]["CL_alphadot_per_rad"] == 0.0
    assert obj["drag"] == {"CD_min_from": "CDvis", "k_from": "e", "aspect_ratio": pytest.approx(10.912**2 / 16.2)}
    assert obj["x_np"] == pytest.approx(-0.2409638, abs=1e-6)
    assert obj["avl"]["Xnp"] == 2.459036
    assert out.is_file()


def test_yaml_on_stdout(run: Callable[..., Result]) -> None:
    result = run(TWO, *BASE, "--output", "-")
    assert result.exit_code == 0, result.stderr
    assert result.stdout.startswith("# Aircraft file written by 'aerotool aircraft import-avl'")
    assert "wrote" not in result.stderr
    assert "CL_alpha: 5.123456 /rad" in result.stdout


def test_st_from_stdin(run: Callable[..., Result], tmp_path: Path) -> None:
    out = tmp_path / "in.yaml"
    result = run("-", *BASE, "-o", str(out), stdin=(AVL / "two_controls.st").read_text())
    assert result.exit_code == 0, result.stderr
    assert load_aircraft(str(out)).aero.CM_q == -15.4321


def test_drag_options_required_where_avl_has_none(run: Callable[..., Result], tmp_path: Path) -> None:
    out = tmp_path / "fw.yaml"
    no_drag = str(AVL / "no_drag.st")
    result = run(no_drag, *BASE, "-o", str(out))
    assert result.exit_code == 2
    assert result.stderr.strip().splitlines() == [
        "aerotool: error: --cd-min: no_drag.st has no CDvis (AVL's profile drag); give the minimum drag coefficient"
        .replace("no_drag.st", no_drag)]
    result = run(no_drag, *BASE, "--cd-min", "0.012", "-o", str(out))
    assert result.exit_code == 2 and "aerotool: error: --k: " in result.stderr and "span efficiency" in result.stderr
    assert not out.exists()
    result = run(no_drag, *BASE, "--cd-min", "0.012", "--k", "0.06", "-o", str(out))
    assert result.exit_code == 0, result.stderr
    ac = load_aircraft(str(out))
    assert (ac.aero.CD_min, ac.aero.k) == (0.012, 0.06)
    assert "drag: CD_min given on the command line, k given on the command line" in ac.source


@pytest.mark.parametrize(("drop", "flag"), [("--weight", "--weight"), ("--pitch-inertia", "--pitch-inertia"),
                                            ("--length-unit", "--length-unit")])
def test_what_avl_does_not_give_is_asked_for(run: Callable[..., Result], tmp_path: Path, drop: str, flag: str) -> None:
    args = list(BASE)
    i = args.index(drop)
    del args[i:i + 2]
    out = tmp_path / "x.yaml"
    result = run(TWO, *args, "-o", str(out))
    assert result.exit_code == 2
    (line,) = result.stderr.strip().splitlines()
    assert line.startswith(f"aerotool: error: {flag}: AVL's ")
    assert not out.exists()


@pytest.mark.parametrize(("args", "message"), [
    (("--weight", "-5lb"), "--weight: expected a positive value"),
    (("--weight", "5 m"), "--weight: 'm' is not a force"),
    (("--pitch-inertia", "1300 kg"), "--pitch-inertia: 'kg' is not a moment of inertia"),
    (("--cd-min", "-0.01"), "--cd-min: expected a value of 0 or more"),
    (("--k", "x"), "--k: expected a plain number"),
    (("--x-cm", "5"), "--x-cm: expected a mass-centre offset within +-2 cbar of R"),
    (("--elevator", "rudder"), "--elevator: 'rudder' is not a control of"),
])
def test_bad_options(run: Callable[..., Result], tmp_path: Path, args: tuple[str, str], message: str) -> None:
    out = tmp_path / "x.yaml"
    result = run(TWO, *BASE, *args, "-o", str(out))
    assert result.exit_code == 2
    (line,) = result.stderr.strip().splitlines()
    assert message in line
    assert not out.exists()


def test_not_an_st_file_leaves_the_old_output(run: Callable[..., Result], tmp_path: Path) -> None:
    out = tmp_path / "keep.yaml"
    out.write_text("old\n")
    result = run(str(AVL / "not_st.st"), *BASE, "-o", str(out))
    assert result.exit_code == 2
    (line,) = result.stderr.strip().splitlines()
    assert line.endswith("not_st.st: not an AVL stability-derivative file: no 'Stability-axis derivatives...' "
                         "block (write one with AVL's OPER command ST and a file name)")
    assert out.read_text() == "old\n"


def test_outputs_checked_before_reading(run: Callable[..., Result], tmp_path: Path) -> None:
    result = run(TWO, *BASE, "-o", str(tmp_path / "plane.txt"))
    assert result.exit_code == 2 and "--output" in result.stderr and ".yaml or .yml" in result.stderr
    result = run(TWO, *BASE, "-o", "-", "--json")
    assert result.exit_code == 2 and "would both write to standard output" in result.stderr
    result = run(str(tmp_path), *BASE, "-o", str(tmp_path / "p.yaml"))
    assert result.exit_code == 2 and "is a directory" in result.stderr
    result = run(TWO, *BASE)
    assert result.exit_code == 2 and "--output" in result.stderr


def test_help_has_examples(run: Callable[..., Result]) -> None:
    result = run("--help")
    assert result.exit_code == 0
    for word in ("Examples", "--weight", "--pitch-inertia", "--length-unit", "--elevator", "--cd-min", "--k",
                 "--x-cm", "--json", "RUN.st"):
        assert word in result.stdout, word



@pytest.fixture()
def imperial_after() -> Iterator[None]:
    """An ``--units si`` run leaves the display units set in this process: back to imperial after the test."""
    from aerotool.output import units

    yield
    units.use("imperial")


@pytest.mark.parametrize("length_unit", ["ft", "m"])
def test_si_writes_the_values_in_si_and_loads_to_the_same_aircraft(tmp_path: Path, length_unit: str,
                                                                    imperial_after: None) -> None:
    args = (TWO, "--weight", "2400lb", "--pitch-inertia", "1300slug*ft^2", "--length-unit", length_unit)
    imperial_out, si_out = tmp_path / "imperial.yaml", tmp_path / "si.yaml"
    assert aerotool("aircraft", "import-avl", *args, "-o", str(imperial_out)).exit_code == 0
    result = aerotool("aircraft", "import-avl", *args, "-o", str(si_out), "--units", "si")
    assert result.exit_code == 0, result.stderr
    text = si_out.read_text()
    cref = 1.49 * (M_PER_FT if length_unit == "ft" else 1.0)
    for line in (f"weight: {2400 * LBF:.15g} N", f"pitch_inertia: {1300 * LBF * M_PER_FT:.15g} kg*m^2",
                 f"chord: {cref:.10g} m", "static_thrust: 0 N", "thrust_slope: 0 N*s/m"):
        assert line in text, line
    assert not [line for line in text.splitlines() if not line.lstrip().startswith("#")
                and re.search(r": [-0-9.e+]+ (lb|ft|slug)", line)]
    imperial, si = load_aircraft(str(imperial_out)), load_aircraft(str(si_out))
    assert si.weight_lb == pytest.approx(imperial.weight_lb, rel=1e-14)
    assert si.pitch_inertia_slug_ft2 == pytest.approx(imperial.pitch_inertia_slug_ft2, rel=1e-14)
    assert si.wing_area_ft2 == pytest.approx(imperial.wing_area_ft2, rel=1e-9)
    assert si.chord_ft == pytest.approx(imperial.chord_ft, rel=1e-9)
    assert si.aero == imperial.aero and si.x_cm == imperial.x_cm and si.propulsion == imperial.propulsion
    assert [line.split("#")[1] for line in text.splitlines() if "#" in line[1:]] == [
        line.split("#")[1] for line in imperial_out.read_text().splitlines() if "#" in line[1:]]  # the same comments


def test_si_json_of_an_import(tmp_path: Path, imperial_after: None) -> None:
    args = (TWO, *BASE, "-o", str(tmp_path / "p.yaml"), "--json")
    imperial = json.loads(aerotool("aircraft", "import-avl", *args).stdout)
    si = json.loads(aerotool("aircraft", "import-avl", *args, "--units", "si").stdout)
    assert si["weight_N"] == pytest.approx(imperial["weight_lb"] * LBF, rel=1e-14)
    assert si["pitch_inertia_kg_m2"] == pytest.approx(imperial["pitch_inertia_slug_ft2"] * LBF * M_PER_FT, rel=1e-14)
    assert si["aero"] == imperial["aero"] and si["x_np"] == imperial["x_np"]
    assert si["avl"] == imperial["avl"] and si["length_unit"] == "m"  # AVL's own values, in its length unit

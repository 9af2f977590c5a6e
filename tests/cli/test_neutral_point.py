"""``aerotool neutral-point`` end to end (exercises 14 (f)-(g), 16 (h)-(i), 17 (d)-(e)).

Expected numbers are the notes' formulas on the notes' data: x_np = CM_alpha/CL_alpha
(3.25), CM_np = CM0 - CL0 x_np (3.20 at x_np), static margin = x_cm - x_np (3.28).
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterator

import pytest
from si_support import FT, LBF
from typer.testing import CliRunner, Result

from aerotool.cli.app import app

CONTRACT = {"aircraft", "x_np", "CM_np", "x_cm", "static_margin"}
X_NP = {"cessna182": -0.613 / 4.41, "transport": -0.022 / 0.085}
CM_NP = {"cessna182": 0.04 - 0.307 * X_NP["cessna182"], "transport": 0.05 - 0.2 * X_NP["transport"]}


def run(*args: str) -> Result:
    return CliRunner(env={"COLUMNS": "200"}).invoke(app, ["neutral-point", *args])


def json_object(result: Result) -> dict:
    """stdout is exactly one JSON object (json.loads rejects anything after it)."""
    assert result.exit_code == 0, result.stderr
    obj = json.loads(result.stdout)
    assert isinstance(obj, dict)
    return obj


@pytest.mark.parametrize("name", ["cessna182", "transport"])
def test_json_contract(name: str) -> None:
    result = run(name, "--json")
    obj = json_object(result)
    assert CONTRACT <= set(obj)
    assert result.stderr == ""
    assert obj["x_np"] == pytest.approx(X_NP[name], rel=1e-12)
    assert obj["CM_np"] == pytest.approx(CM_NP[name], rel=1e-12)
    assert obj["x_cm"] == 0.0  # the file's mass centre
    assert obj["static_margin"] == pytest.approx(0.0 - X_NP[name], rel=1e-12)
    assert obj["verdict"] == "stable"


def test_notes_values_to_four_decimals() -> None:
    """The numbers the notes quote in exercises 14 and 16."""
    assert round(json_object(run("cessna182", "--json"))["x_np"], 4) == -0.1390
    assert round(json_object(run("transport", "--json"))["x_np"], 4) == -0.2588


def test_several_x_cm_and_verdicts() -> None:
    xs = [0.25, 0.0, -0.2588, -0.5]
    obj = json_object(run("transport", "--x-cm", ",".join(map(str, xs)), "--json"))
    assert obj["x_cm"] == pytest.approx(xs)
    assert obj["static_margin"] == pytest.approx([x - X_NP["transport"] for x in xs], rel=1e-12, abs=1e-15)
    assert obj["verdict"] == ["stable", "stable", "neutral", "unstable"]
    # CM_alpha at the cm = -CL_alpha (x_cm - x_np) (3.28), per rad
    cla = 0.085 * 180 / math.pi
    assert obj["CM_alpha_cm_per_rad"] == pytest.approx(
        [-cla * (x - X_NP["transport"]) for x in xs], rel=1e-12, abs=1e-12
    )


def test_x_cm_range() -> None:
    obj = json_object(run("cessna182", "--x-cm", "-0.3:0.3:0.1", "--json"))
    assert obj["x_cm"] == pytest.approx([-0.3, -0.2, -0.1, 0.0, 0.1, 0.2, 0.3], abs=1e-12)
    assert obj["verdict"] == ["unstable"] * 2 + ["stable"] * 5  # x_np = -0.139


def test_elevator_changes_cm_np_not_x_np() -> None:
    """CM_np at el: CM0 + CMel el - (CL0 + CLel el) x_np; 5 deg and 0.0872665 rad agree."""
    el = 5 * math.pi / 180
    x_np = X_NP["cessna182"]
    expected = 0.04 - 1.122 * el - (0.307 + 0.43 * el) * x_np
    for value in ("5", "5deg", f"{el}rad"):
        obj = json_object(run("cessna182", "--elevator", value, "--json"))
        assert obj["CM_np"] == pytest.approx(expected, rel=1e-9)
        assert obj["x_np"] == pytest.approx(x_np, rel=1e-12)
        assert obj["elevator_deg"] == pytest.approx(5.0, rel=1e-9)


def test_terminal_table() -> None:
    result = run("cessna182", "--x-cm", "0.25,-0.25")
    assert result.exit_code == 0, result.stderr
    out = result.stdout
    assert "Cessna 182" in out
    assert "x_np" in out and "-0.139" in out
    assert "stable" in out and "unstable" in out
    assert result.stderr == ""


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--x-cm", "abc"], ("--x-cm", "'abc'")),
        (["--x-cm", "1:2"], ("--x-cm", "START:STOP:STEP")),
        (["--x-cm", "0.1,,0.2"], ("--x-cm", "comma-separated")),
        (["--elevator", "3parsecs"], ("--elevator", "unknown unit 'parsecs'", "an angle")),
        (["--elevator", "2 ft"], ("--elevator", "not an angle")),
        (["--elevator", "inf"], ("--elevator", "finite")),
    ],
)
def test_bad_option_values(args: list[str], words: tuple[str, ...]) -> None:
    for json_flag in ([], ["--json"]):
        result = run("cessna182", *args, *json_flag)
        assert result.exit_code == 2
        assert result.stdout == ""
        assert result.stderr.count("\n") == 1 and result.stderr.startswith("aerotool: error: ")
        assert "Traceback" not in result.stderr
        for word in words:
            assert word in result.stderr, (word, result.stderr)


def test_far_off_mass_centre_exits_2() -> None:
    """As for trim and sweep-cm: a mass centre more than 2 chords from R is refused."""
    r = CliRunner().invoke(app, ["neutral-point", "cessna182", "--x-cm", "0,1e300"])
    assert r.exit_code == 2 and r.stdout == ""
    assert r.stderr.count("\n") == 1 and "--x-cm" in r.stderr and "2 cbar" in r.stderr


# --- the stick-fixed manoeuvre point (pull-up, 4.16) ------------------------------------------------------------


def x_mp_by_hand(rho: float, weight: float = 2650.0) -> float:
    """x_np + rho S cbar / 4m (CM_q - x_np CL_q) on the Cessna's numbers (docs/manoeuvre.md)."""
    x_np = X_NP["cessna182"]
    return x_np + rho * 174 * 4.9 / (4 * weight / 32.2) * (-12.4 - x_np * 3.9)


def test_manoeuvre_point_and_margin() -> None:
    obj = json_object(run("cessna182", "--x-cm", "0,-0.1", "--json"))
    assert obj["x_mp"] == pytest.approx(x_mp_by_hand(2.377e-3), rel=1e-12)
    assert obj["manoeuvre_margin"] == pytest.approx([0.0 - obj["x_mp"], -0.1 - obj["x_mp"]], rel=1e-12)
    assert obj["density_slug_ft3"] == 2.377e-3 and obj["weight_lb"] == 2650.0 and obj["h_ft"] == 0.0
    assert obj["x_mp"] < obj["x_np"]  # behind it: CM_q < 0


def test_manoeuvre_point_depends_on_density_and_weight() -> None:
    high = json_object(run("cessna182", "--altitude", "10000", "--json"))
    assert high["x_mp"] == pytest.approx(x_mp_by_hand(high["density_slug_ft3"]), rel=1e-12)
    assert high["density_slug_ft3"] == pytest.approx(2.3769e-3 * 0.73848, rel=1e-3)
    heavy = json_object(run("cessna182", "--set", "mass.weight=3000", "--json"))
    assert heavy["x_mp"] == pytest.approx(x_mp_by_hand(2.377e-3, 3000.0), rel=1e-12)
    thin = json_object(run("cessna182", "--density", "0.001", "--json"))
    assert thin["x_mp"] == pytest.approx(x_mp_by_hand(0.001), rel=1e-12)
    assert thin["x_np"] == high["x_np"]  # the neutral point does not move


def test_manoeuvre_table() -> None:
    result = run("cessna182")
    assert result.exit_code == 0
    assert "manoeuvre point" in result.stdout and "-0.21200" in result.stdout


def test_set_range_rows_equal_single_runs() -> None:
    obj = json_object(run("cessna182", "--set", "mass.weight=2000:2600:300", "--set", "aero.CM_q=-12.4,-20", "--json"))
    assert obj["swept"] == ["mass.weight", "aero.CM_q"] and len(obj["rows"]) == 6
    for row in obj["rows"]:
        one = json_object(run("cessna182", "--set", f"mass.weight={row['mass.weight']}",
                              "--set", f"aero.CM_q={row['aero.CM_q']}", "--json"))
        assert {k: row[k] for k in one} == pytest.approx(one)
        assert row["weight_lb"] == row["mass.weight"]


KG_M3_PER_SLUG_FT3 = LBF / FT / FT**3


def flat(text: str) -> str:
    """The words of a table, captions unwrapped (rich wraps them at the table's width)."""
    return " ".join(text.split())


@pytest.fixture()
def imperial_after() -> Iterator[None]:
    """An ``--units si`` run leaves the display units set in this process: back to imperial after the test."""
    from aerotool.output import units

    yield
    units.use("imperial")


def test_si_json_converts_density_weight_and_height(imperial_after: None) -> None:
    imperial = json_object(run("cessna182", "--altitude", "3000", "--x-cm", "0,0.1", "--json"))
    si = json_object(run("cessna182", "--altitude", "3000", "--x-cm", "0,0.1", "--json", "--units", "si"))
    assert si["density_kg_m3"] == pytest.approx(imperial["density_slug_ft3"] * KG_M3_PER_SLUG_FT3, rel=1e-12)
    assert si["weight_N"] == pytest.approx(2650 * LBF, rel=1e-14)
    assert si["h_m"] == pytest.approx(3000 * FT, rel=1e-14)
    dimensionless = ("x_np", "CM_np", "x_cm", "static_margin", "CM_alpha_cm_per_rad", "x_mp", "manoeuvre_margin")
    assert {k: si[k] for k in dimensionless} == {k: imperial[k] for k in dimensionless}
    assert not [k for k in si if k.endswith(("_ft", "_lb", "_slug_ft3"))]


def test_si_table_gives_the_manoeuvre_point_air_and_weight_in_si(imperial_after: None) -> None:
    imperial = run("cessna182", "--altitude", "3000")
    si = run("cessna182", "--altitude", "3000", "--units", "si")
    assert imperial.exit_code == si.exit_code == 0
    rho = json_object(run("cessna182", "--altitude", "3000", "--json"))["density_slug_ft3"]
    assert f"{rho:.5g} slug/ft^3 at 3000 ft" in flat(imperial.stdout) and "(2650 lb)" in flat(imperial.stdout)
    assert f"{rho * KG_M3_PER_SLUG_FT3:.5g} kg/m^3 at {3000 * FT:g} m" in flat(si.stdout)
    assert f"({2650 * LBF:.6g} N)" in flat(si.stdout)
    for word in ("slug", "ft", " lb"):
        assert word not in si.stdout, word
    # the neutral-point tables themselves are dimensionless: the same lines before the manoeuvre point
    head = imperial.stdout.split("manoeuvre point")[0]
    assert si.stdout.split("manoeuvre point")[0] == head


def test_si_rows_table_shows_the_swept_weight_in_newtons(imperial_after: None) -> None:
    args = ("cessna182", "--set", "mass.weight=2000,2600", "--x-cm", "0,0.1")
    imperial, si = run(*args), run(*args, "--units", "si")
    assert imperial.exit_code == si.exit_code == 0
    assert "[lb]" in imperial.stdout and "2000 " in imperial.stdout and "0.002377 slug/ft^3" in flat(imperial.stdout)
    assert "[N]" in si.stdout and f"{2000 * LBF:.6g}" in si.stdout and f"{2600 * LBF:.6g}" in si.stdout
    assert f"{2.377e-3 * KG_M3_PER_SLUG_FT3:.5g} kg/m^3" in flat(si.stdout) and "slug" not in si.stdout
    rows = json_object(run(*args, "--json", "--units", "si"))["rows"]
    assert [r["mass.weight"] for r in rows] == pytest.approx([2000 * LBF, 2600 * LBF], rel=1e-14)
    assert [r["weight_N"] for r in rows] == pytest.approx([2000 * LBF, 2600 * LBF], rel=1e-14)


def test_rows_table_with_a_swept_density_says_each_row_has_its_own() -> None:
    result = run("cessna182", "--set", "environment.density=0.002,0.0023")
    assert result.exit_code == 0, result.stderr
    assert "each row's density" in flat(result.stdout) and "[slug/ft^3]" in result.stdout

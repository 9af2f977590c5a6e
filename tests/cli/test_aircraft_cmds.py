"""``aerotool aircraft list|show|validate`` end to end."""

from __future__ import annotations

import json
import math
import re
from collections.abc import Iterator
from pathlib import Path

import pytest
from si_support import FT, HP_KW, LBF, SLUG
from typer.testing import CliRunner, Result

from aerotool.cli.app import app

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures"


def run(*args: str) -> Result:
    return CliRunner(env={"COLUMNS": "200"}).invoke(app, ["aircraft", *args])


def test_list() -> None:
    result = run("list")
    assert result.exit_code == 0, result.stderr
    for word in ("cessna182", "Cessna 182", "transport", "Transport"):
        assert word in result.stdout


def test_list_json() -> None:
    result = run("list", "--json")
    assert result.exit_code == 0, result.stderr
    obj = json.loads(result.stdout)
    names = [a["name"] for a in obj["aircraft"]]
    assert names == ["cessna182", "cessna182-stall", "transport"]
    for entry in obj["aircraft"]:
        assert Path(entry["path"]).is_file()
        assert entry["title"] and entry["description"]


def test_show_table_cessna() -> None:
    result = run("show", "cessna182")
    assert result.exit_code == 0, result.stderr
    out = result.stdout
    for word in ("Cessna 182", "weight W", "lb", "slug*ft^2", "ft^2", "1/rad", "1/deg", "power", "Roskam"):
        assert word in out, word
    # m = W/g = 2650/32.2 slug (notes 4.2.1), shown to 6 significant digits
    mass_rows = [line for line in out.splitlines() if "mass m = W/g" in line]
    assert len(mass_rows) == 1
    assert float(mass_rows[0].split("│")[2]) == pytest.approx(2650 / 32.2, rel=1e-5)


def test_show_transport_per_degree_column() -> None:
    """The per-degree column gives the notes' own printed numbers back (4.5)."""
    result = run("show", "transport")
    assert result.exit_code == 0, result.stderr
    rows = {}
    for line in result.stdout.splitlines():
        cells = [c.strip() for c in line.split("│")[1:-1]]
        if len(cells) == 4:
            rows[cells[0]] = cells
    assert float(rows["CL_alpha"][2]) == pytest.approx(0.085, abs=5e-6)
    assert float(rows["CM_alpha"][2]) == pytest.approx(-0.022, abs=5e-6)
    assert float(rows["CM_elevator"][2]) == pytest.approx(-0.016, abs=5e-6)
    assert float(rows["CL_alpha"][1]) == pytest.approx(0.085 * 180 / math.pi, rel=1e-4)


def test_show_json_in_one_unit_system() -> None:
    result = run("show", "transport", "--json")
    assert result.exit_code == 0, result.stderr
    rec = json.loads(result.stdout)
    assert rec["name"] == "Transport"
    assert rec["weight_lb"] == 162000.0
    assert rec["mass_slug"] == pytest.approx(162000.0 / 32.2)
    assert rec["wing_area_ft2"] == 2170.0 and rec["chord_ft"] == 17.5
    assert rec["pitch_inertia_slug_ft2"] == 4.1e6
    assert rec["aero_per_rad"]["CL_alpha"] == pytest.approx(0.085 * 180 / math.pi, rel=1e-14)
    assert rec["propulsion"]["model"] == "thrust"
    assert rec["propulsion"]["static_thrust_lb"] == 60000.0
    assert rec["propulsion"]["thrust_slope_lb_s_ft"] == -38.0
    assert rec["propulsion"]["thrust_moment_arm_ft"] == 2.0
    assert rec["limits"]["alpha_deg"] == pytest.approx([-5.0, 16.0])
    assert rec["x_np"] == pytest.approx(-0.022 / 0.085, rel=1e-13)


def test_show_si_file_same_numbers_as_bundled() -> None:
    """An SI file is shown in the one internal unit system: the same record as the bundled file."""
    si = json.loads(run("show", str(FIXTURES / "cessna182_si.yaml"), "--json").stdout)
    bundled = json.loads(run("show", "cessna182", "--json").stdout)
    assert si.keys() == bundled.keys()
    for key in ("weight_lb", "pitch_inertia_slug_ft2", "wing_area_ft2", "chord_ft", "gravity_ft_s2",
                "density_slug_ft3", "x_np", "CM_np"):
        assert si[key] == pytest.approx(bundled[key], rel=1e-12), key
    for key, value in bundled["aero_per_rad"].items():
        assert si["aero_per_rad"][key] == pytest.approx(value, rel=1e-12, abs=1e-15), key


def test_show_set_override() -> None:
    rec = json.loads(run("show", "cessna182", "--set", "mass.weight=3000 lb", "--json").stdout)
    assert rec["weight_lb"] == 3000.0
    assert rec["mass_slug"] == pytest.approx(3000.0 / 32.2)


def test_show_unknown_name() -> None:
    result = run("show", "boeing747")
    assert result.exit_code == 2
    assert result.stdout == ""
    assert result.stderr.count("\n") == 1 and "boeing747" in result.stderr and "cessna182" in result.stderr


def test_validate_valid_files() -> None:
    result = run("validate", str(FIXTURES / "cessna182_si.yaml"), "cessna182", "transport")
    assert result.exit_code == 0, result.stderr
    lines = result.stderr.splitlines()
    assert len(lines) == 3 and all("valid" in line for line in lines)
    assert result.stdout == ""  # messages go to stderr


def test_validate_needs_a_file() -> None:
    result = run("validate")
    assert result.exit_code == 2


BUNDLED = Path(__file__).resolve().parents[2] / "aerotool" / "aircraft"


@pytest.fixture()
def imperial_after() -> Iterator[None]:
    """An ``--units si`` run leaves the display units set in this process: back to imperial after the test."""
    from aerotool.output import units

    yield
    units.use("imperial")


def table_rows(text: str) -> dict[str, list[str]]:
    """quantity -> [value, unit] of the tables' rows (the first cell names the row)."""
    rows = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.split("│")[1:-1]]
        if len(cells) >= 3:
            rows[cells[0]] = cells[1:]
    return rows


@pytest.mark.parametrize("name", ["cessna182", "transport"])
def test_show_table_in_si(name: str, imperial_after: None) -> None:
    imperial = table_rows(run("show", name).stdout)
    si_run = run("show", name, "--units", "si")
    assert si_run.exit_code == 0, si_run.stderr
    si = table_rows(si_run.stdout)
    expected = {  # quantity: (factor, imperial unit, SI unit)
        "weight W": (LBF, "lb", "N"), "mass m = W/g": (SLUG, "slug", "kg"),
        "pitch inertia J2": (SLUG * FT**2, "slug*ft^2", "kg*m^2"), "wing area S": (FT**2, "ft^2", "m^2"),
        "chord cbar": (FT, "ft", "m"), "gravity g": (FT, "ft/s^2", "m/s^2"),
        "air density": (SLUG / FT**3, "slug/ft^3", "kg/m^3"), "thrust moment arm e_T": (FT, "ft", "m"),
    }
    if name == "transport":
        expected |= {"static thrust T0": (LBF, "lb", "N"), "thrust slope TV": (LBF / FT, "lb*s/ft", "N*s/m")}
    for quantity, (factor, imperial_unit, si_unit) in expected.items():
        assert imperial[quantity][1] == imperial_unit and si[quantity][1] == si_unit, quantity
        assert float(si[quantity][0]) == pytest.approx(float(imperial[quantity][0]) * factor, rel=1e-5, abs=1e-12)
    if name == "cessna182":
        assert si["throttle limits"] == [f"0 .. {230 * HP_KW:.4g}", "kW"]
        assert si["thrust"][1] == "N" and "kW" in si["thrust"][0]
    for same in ("x_cm (+ fwd of R)", "neutral point x_np", "alpha limits", "CL_alpha", "CM_q"):
        assert si[same] == imperial[same], same
    assert not re.search(r"\b(slug|ft|lb|hp)\b", si_run.stdout)


def test_show_json_in_si_keeps_no_imperial_unit(imperial_after: None) -> None:
    rec = json.loads(run("show", "transport", "--json", "--units", "si").stdout)

    def keys(obj: object) -> set[str]:
        if isinstance(obj, dict):
            return set(obj) | {k for v in obj.values() for k in keys(v)}
        return set()

    assert not [k for k in keys(rec) if any(t in k.split("_") for t in ("ft", "ft2", "ft3", "lb", "slug", "hp"))]
    assert rec["weight_N"] == pytest.approx(162000 * LBF, rel=1e-14)
    assert rec["pitch_inertia_kg_m2"] == pytest.approx(4.1e6 * SLUG * FT**2, rel=1e-14)
    assert rec["propulsion"]["thrust_slope_N_s_m"] == pytest.approx(-38 * LBF / FT, rel=1e-14)
    power = json.loads(run("show", "cessna182", "--json", "--units", "si").stdout)
    assert power["propulsion"]["throttle_unit"] == "kW"
    assert power["limits"]["throttle"] == pytest.approx([0.0, 230 * HP_KW], rel=1e-14)


def test_show_si_file_in_si_gives_the_file_values(imperial_after: None) -> None:
    """The SI fixture shown in SI units gives back its own numbers (11787.8 N, 1.49352 m)."""
    rows = table_rows(run("show", str(FIXTURES / "cessna182_si.yaml"), "--units", "si").stdout)
    assert float(rows["weight W"][0]) == pytest.approx(11787.787280440323, rel=1e-5)  # 6 significant digits
    assert float(rows["chord cbar"][0]) == pytest.approx(1.49352, rel=1e-5)
    assert float(rows["wing area S"][0]) == pytest.approx(16.16512896, rel=1e-5)


def test_show_a_table_aircraft_gives_its_table(imperial_after: None) -> None:
    import yaml

    data = yaml.safe_load((BUNDLED / "cessna182-stall.yaml").read_text())["aero"]["table"]
    rec = json.loads(run("show", "cessna182-stall", "--json").stdout)
    assert rec["aero_table"]["alpha_deg"] == pytest.approx(data["alpha_deg"], rel=1e-12)
    for column in ("CL", "CM", "CD"):
        assert rec["aero_table"][column] == data[column], column
    assert rec["aero_tangent_alpha_deg"] == 0.0
    result = run("show", "cessna182-stall", "--units", "si")
    assert result.exit_code == 0, result.stderr
    lines = [line for line in result.stdout.splitlines() if line.count("│") == 5]
    tabulated = {float(c[0]): [float(v) for v in c[1:]] for c in
                 ([x.strip() for x in line.split("│")[1:-1]] for line in lines) if c[0].lstrip("-").isdigit()}
    assert sorted(tabulated) == data["alpha_deg"]
    for i, alpha in enumerate(data["alpha_deg"]):
        assert tabulated[alpha] == pytest.approx([data["CL"][i], data["CM"][i], data["CD"][i]], rel=1e-9)
    text = " ".join(result.stdout.split())
    assert "tangent at alpha = 0 deg" in text
    assert "stall speed about 95 ft/s" in text  # the file's description, quoted as its author wrote it
    assert json.loads(run("show", "cessna182", "--json").stdout).get("aero_table") is None


def test_validate_messages_in_si(tmp_path: Path, imperial_after: None) -> None:
    """A plausibility warning of a valid file is reworded in SI units; the verdict is the same."""
    text = (BUNDLED / "cessna182.yaml").read_text()
    odd = tmp_path / "odd.yaml"
    odd.write_text(text.replace("chord: 4.9 ft", "chord: 0.2 ft").replace("wing_area: 174 ft^2", "wing_area: 17 ft^2"))
    imperial = run("validate", str(odd))
    si = run("validate", str(odd), "--units", "si")
    assert imperial.exit_code == si.exit_code == 0
    assert "a 0.2 ft chord on a 17 ft^2 wing" in imperial.stderr
    assert f"a {0.2 * FT:.3g} m chord on a {17 * FT**2:.3g} m^2 wing" in si.stderr
    assert imperial.stderr.count("\n") == si.stderr.count("\n") == 2

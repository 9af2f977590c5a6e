"""Display units: names, factors, records, CSV columns and messages, against the exact definitions."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from si_support import FT, HP_KW, LBF, SLUG

from aerotool.output import units


@pytest.fixture(autouse=True)
def _imperial_after() -> object:
    yield
    units.use("imperial")
    units.use_throttle(None)


@pytest.mark.parametrize(("name", "si_name", "factor"), [
    ("V_ft_s", "V_m_s", FT),
    ("h_ft", "h_m", FT),
    ("thrust_lb", "thrust_N", LBF),
    ("moment_lb_ft", "moment_N_m", LBF * FT),
    ("residual_moment_lb_ft", "residual_moment_N_m", LBF * FT),
    ("density_slug_ft3", "density_kg_m3", SLUG / FT**3),
    ("pitch_inertia_slug_ft2", "pitch_inertia_kg_m2", SLUG * FT**2),
    ("mass_slug", "mass_kg", SLUG),
    ("wing_area_ft2", "wing_area_m2", FT**2),
    ("gravity_ft_s2", "gravity_m_s2", FT),
    ("shear_ft_s_per_ft", "shear_m_s_per_m", 1.0),
    ("thrust_slope_lb_s_ft", "thrust_slope_N_s_m", LBF / FT),
    ("wing_loading_lb_ft2", "wing_loading_N_m2", LBF / FT**2),
    ("max_power_hp", "max_power_kW", HP_KW),
    ("alpha_deg", "alpha_deg", 1.0),
    ("x_cm", "x_cm", 1.0),
    ("V_kt", "V_kt", 1.0),
    ("ft", "ft", 1.0),
])
def test_column_names_and_factors(name: str, si_name: str, factor: float) -> None:
    got_name, got_factor = units.column(name)
    assert got_name == si_name
    assert got_factor == pytest.approx(factor, rel=1e-15)


def test_known_values() -> None:
    # sea-level ISA: 0.0023769 slug/ft^3 is 1.225 kg/m^3; 1 hp is 745.7 W
    assert units.UNITS["density"].si_per_imperial * 0.0023769 == pytest.approx(1.225, rel=1e-4)
    assert units.KW_PER_HP == pytest.approx(0.7456998715822702, rel=1e-15)


def test_imperial_leaves_everything_alone() -> None:
    record = {"V_ft_s": 100.0, "throttle": 100.0, "throttle_unit": "hp", "warnings": ["V = 100 ft/s"]}
    assert units.record(record) is record
    assert units.value(100.0, "speed") == 100.0
    assert units.unit("speed") == "ft/s"
    assert units.words("V = 100 ft/s") == "V = 100 ft/s"
    assert units.columns(["V_ft_s", "throttle"]) == (["V_ft_s", "throttle"], [1.0, 1.0])


def test_si_record_nested_and_throttle() -> None:
    units.use("si")
    record = {
        "V_ft_s": 100.0, "throttle": 100.0, "throttle_unit": "hp", "ok": True, "n": 3,
        "residual": {"along_lb": 2.0, "moment_lb_ft": [1.0, None]},
        "rows": [{"h_ft": 1000.0, "throttle": 50.0}],
        "text": "at 100 ft/s",
    }
    got = json.loads(json.dumps(units.record(record)))
    assert got["V_m_s"] == pytest.approx(100 * FT)
    assert got["throttle"] == pytest.approx(100 * HP_KW) and got["throttle_unit"] == "kW"
    assert got["residual"] == {"along_N": pytest.approx(2 * LBF), "moment_N_m": [pytest.approx(LBF * FT), None]}
    assert got["rows"][0] == {"h_m": pytest.approx(1000 * FT), "throttle": pytest.approx(50 * HP_KW)}
    assert got["ok"] is True and got["n"] == 3
    assert got["text"] == "at 30.5 m/s"


def test_si_fraction_throttle_is_not_scaled() -> None:
    units.use("si")
    assert units.record({"throttle": 0.3, "throttle_unit": "fraction"})["throttle"] == 0.3
    units.use_throttle("hp")
    assert units.record({"throttle": 100.0})["throttle"] == pytest.approx(100 * HP_KW)
    assert units.columns(["throttle", "V_ft_s"])[1] == [pytest.approx(HP_KW), pytest.approx(FT)]


def test_si_arrays_and_values() -> None:
    units.use("si")
    np.testing.assert_allclose(units.value(np.array([1.0, 2.0]), "force"), [LBF, 2 * LBF], rtol=1e-15)
    assert units.value(None, "speed") is None
    assert units.unit("density") == "kg/m^3"
    assert units.throttle(100.0, "hp") == pytest.approx(100 * HP_KW)
    assert units.throttle(0.5, "fraction") == 0.5
    assert units.throttle_unit("hp") == "kW" and units.throttle_unit("fraction") == "0..1"


def test_set_keys_are_named_per_run() -> None:
    units.use("si")
    units.use_key("mass.weight", 1, 1, "lb")
    assert units.column("mass.weight") == ("mass.weight", pytest.approx(LBF))
    assert units.key_unit("mass.weight", "lb") == "N"
    units.use("si")  # a new run forgets them
    assert units.column("mass.weight") == ("mass.weight", 1.0)


@pytest.mark.parametrize(("text", "expected"), [
    ("V = 91.2 ft/s (54 kt)", "V = 27.8 m/s (54 kt)"),
    ("limits [0, 230] hp", f"limits [0, {230 * HP_KW:.3g}] kW"),
    ("speed from 60 to 120 ft/s", f"speed from {60 * FT:.3g} to {120 * FT:.3g} m/s"),
    ("weight 2650 lb", f"weight {2650 * LBF:.0f} N"),
    ("J 1346 slug*ft^2", f"J {1346 * SLUG * FT**2:.4g} kg*m^2"),
    ("rho 0.002377 slug/ft^3", f"rho {0.002377 * SLUG / FT**3:.4g} kg/m^3"),
    ("20..150 lb/ft^2", f"{20 * LBF / FT**2:.0f}..{150 * LBF / FT**2:.0f} N/m^2"),
    ("g 32.174 ft/s^2", f"g {32.174 * FT:.5g} m/s^2"),
    ("slope -1.2 lb*s/ft", "slope -1.2 lb*s/ft"),  # not a unit it knows: left as written
    ("cessna182, 3 ft", f"cessna182, {3 * FT:.3g} m"),
    ("alpha = 5, 100 ft", f"alpha = 5, {100 * FT:.3g} m"),
    ("at x1.5 ft", "at x1.5 ft"),
    ("(0.000322 g per ft/s^2 of w_gust rate)", f"({0.000322 / FT:.3g} g per m/s^2 of w_gust rate)"),
    ("3.2 per ft", f"{3.2 / FT:.3g} per m"),
    ("mass.weight: expected a positive weight, got '-5 lb'", "mass.weight: expected a positive weight, got '-5 lb'"),
    ("AVL's run at 100 ft and 'x 3 ft'", f"AVL's run at {100 * FT:.3g} m and 'x 3 ft'"),
    ('--speed: got "-5ft/s" at 10 ft/s', f'--speed: got "-5ft/s" at {10 * FT:.3g} m/s'),
])
def test_words(text: str, expected: str) -> None:
    units.use("si")
    assert units.words(text) == expected


@given(st.floats(min_value=-1e6, max_value=1e6, allow_nan=False).filter(lambda x: abs(x) > 1e-3))
def test_words_keeps_the_value(x: float) -> None:
    units.use("si")
    text = f"{x:.6g} ft/s"
    number, unit = units.words(text).split(" ")
    assert unit == "m/s"
    written = float(f"{x:.6g}")
    digits = len(f"{x:.6g}".lstrip("-").replace(".", "").lstrip("0").split("e")[0])
    assert float(number) == pytest.approx(written * FT, rel=5 * 10.0 ** -max(3, digits))


def test_unknown_system_is_refused() -> None:
    with pytest.raises(ValueError, match="system"):
        units.use("metric")


def test_swept_key_lists_are_renamed_and_throttle_factor() -> None:
    units.use("si")
    units.use_throttle("hp")
    assert units.record({"swept": ["V_ft_s", "throttle", "mass.weight"]})["swept"] == ["V_m_s", "throttle",
                                                                                          "mass.weight"]
    assert units.key_factor("throttle") == pytest.approx(HP_KW)
    assert units.key_factor("h_ft") == pytest.approx(FT)
    units.use("imperial")
    assert units.key_factor("h_ft") == 1.0


def test_file_texts_are_quoted_as_written() -> None:
    units.use("si")
    got = units.record({"description": "stalls at 95 ft/s", "warnings": ["stalls at 95 ft/s"]})
    assert got["description"] == "stalls at 95 ft/s"
    assert got["warnings"] == [f"stalls at {95 * FT:.3g} m/s"]


def test_csv_text_cells_are_reworded() -> None:
    units.use("si")
    assert units.cell("at 100 ft/s", 1.0) == f"at {100 * FT:.3g} m/s"
    assert units.cell(["at 100 ft/s", "ok"], 1.0) == [f"at {100 * FT:.3g} m/s", "ok"]
    assert units.cell(True, FT) is True
    units.use("imperial")
    assert units.cell("at 100 ft/s", 1.0) == "at 100 ft/s"


def test_row_key_values_and_labels() -> None:
    assert units.key_label("V_ft_s", "airspeed V [ft/s]") == "airspeed V [ft/s]"
    units.use("si")
    units.use_throttle("hp")
    units.use_key("mass.weight", 1, 1, "lb")
    assert units.key_label("V_ft_s", "airspeed V [ft/s]") == "airspeed V [m/s]"
    assert units.key_label("throttle", "throttle [hp]") == "throttle [kW]"
    assert units.key_label("mass.weight", "mass.weight [lb]") == "mass.weight [N]"
    assert units.key_label("x_cm", "x_cm [cbar, + fwd of R]") == "x_cm [cbar, + fwd of R]"
    assert units.key_values("h_ft", 1000.0) == pytest.approx(1000 * FT)
    np.testing.assert_allclose(units.key_values("mass.weight", [2000.0, 2600.0]), [2000 * LBF, 2600 * LBF])
    assert units.key_values("throttle", 100.0) == pytest.approx(100 * HP_KW)
    label, values = units.axis_shown("V_ft_s", "V [ft/s]", [100.0])
    assert label == "V [m/s]" and values[0] == pytest.approx(100 * FT)

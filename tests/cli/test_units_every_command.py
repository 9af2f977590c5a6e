"""``--units si`` on every command: no JSON key or CSV column keeps an imperial unit, values are converted.

Each command is run twice, in imperial and in SI units; one dimensional value per command
is compared with the imperial one times the exact factor written here (1 ft = 0.3048 m,
1 lbf = 4.4482216152605 N, 1 hp = 550 ft lbf/s), and every key of the SI output is
checked for imperial unit tokens. The commands' own SI tests check their tables and plots.
"""

from __future__ import annotations

import csv
import io
import json
import re
from pathlib import Path
from typing import Any

import pytest
from si_support import FT, HP_KW, LBF, SLUG, keys
from typer.testing import CliRunner, Result

from aerotool.cli.app import app

IMPERIAL_TOKEN = re.compile(r"(?:^|_)(?:ft|ft2|ft3|lb|lbf|slug|hp)(?:_|$)")


def run(*args: str, env: dict[str, str] | None = None) -> Result:
    return CliRunner(env={"COLUMNS": "120", **(env or {})}).invoke(app, list(args))


def json_of(*args: str, env: dict[str, str] | None = None) -> Any:
    result = run(*args, "--json", env=env)
    assert result.exit_code == 0, result.stderr
    return json.loads(result.stdout)




def get(obj: Any, path: str) -> Any:
    for part in path.split("/"):
        obj = obj[int(part)] if isinstance(obj, list) else obj[part]
    return obj


CASES = [
    # command and options; a path in the imperial JSON; the same in SI; the factor between them
    (["aircraft", "show", "cessna182"], "weight_lb", "weight_N", LBF),
    (["aircraft", "show", "cessna182"], "pitch_inertia_slug_ft2", "pitch_inertia_kg_m2", SLUG * FT**2),
    (["aircraft", "show", "transport"], "wing_area_ft2", "wing_area_m2", FT**2),
    (["neutral-point", "cessna182"], "density_slug_ft3", "density_kg_m3", SLUG / FT**3),
    (["trim", "cessna182", "--throttle", "100"], "V_ft_s", "V_m_s", FT),
    (["trim", "cessna182", "--throttle", "100"], "throttle", "throttle", HP_KW),
    (["trim", "transport", "--throttle", "0.3", "--x-cm", "-0.25"], "thrust_lb", "thrust_N", LBF),
    (["trim", "cessna182", "--speed", "150,200"], "rows/1/thrust_lb", "rows/1/thrust_N", LBF),
    (["sweep-cm", "cessna182", "--x-cm", "-0.1:0.1:0.1", "--throttle", "100"], "rows/0/V_ft_s", "rows/0/V_m_s", FT),
    (["simulate", "cessna182", "--throttle", "100", "--duration", "5"], "trim/h_ft", "trim/h_m", FT),
    (["linearize", "cessna182", "--throttle", "100"], "trim/thrust_lb", "trim/thrust_N", LBF),
    (["handling", "cessna182", "--throttle", "100"], "trim/V_ft_s", "trim/V_m_s", FT),
    (["response", "cessna182", "--throttle", "100"], "trim/V_ft_s", "trim/V_m_s", FT),
]


@pytest.mark.parametrize(("args", "imperial_path", "si_path", "factor"), CASES,
                         ids=[f"{' '.join(c[0][:2])}:{c[2]}" for c in CASES])
def test_json_in_si(args: list[str], imperial_path: str, si_path: str, factor: float) -> None:
    imperial = json_of(*args)
    si = json_of(*args, "--units", "si")
    assert not {k for k in keys(si) if IMPERIAL_TOKEN.search(k)}
    assert get(si, si_path) == pytest.approx(get(imperial, imperial_path) * factor, rel=1e-12)


def test_environment_variable_sets_the_default() -> None:
    by_env = json_of("trim", "cessna182", "--throttle", "100", env={"AEROTOOL_UNITS": "si"})
    by_option = json_of("trim", "cessna182", "--throttle", "100", "--units", "si")
    assert by_env == by_option
    back = json_of("trim", "cessna182", "--throttle", "100", "--units", "imperial", env={"AEROTOOL_UNITS": "si"})
    assert "V_ft_s" in back


def test_inputs_are_read_as_always() -> None:
    imperial = json_of("trim", "cessna182", "--speed", "180")
    si = json_of("trim", "cessna182", "--speed", "180", "--units", "si")
    assert si["V_m_s"] == pytest.approx(180 * FT, rel=1e-14)  # a bare 180 is still ft/s
    assert si["alpha_deg"] == imperial["alpha_deg"]


def test_csv_columns_and_values(tmp_path: Path) -> None:
    out = {}
    for system in ("imperial", "si"):
        path = tmp_path / f"{system}.csv"
        result = run("trim", "cessna182", "--speed", "150:200:25", "--csv", str(path), "--units", system)
        assert result.exit_code == 0, result.stderr
        out[system] = list(csv.DictReader(io.StringIO(path.read_text())))
    header = list(out["si"][0])
    assert not [c for c in header if IMPERIAL_TOKEN.search(c)]
    assert {"V_m_s", "thrust_N", "h_m", "density_kg_m3"} <= set(header)
    for imp, si in zip(out["imperial"], out["si"]):
        assert float(si["V_m_s"]) == pytest.approx(float(imp["V_ft_s"]) * FT, rel=1e-12)
        assert float(si["throttle"]) == pytest.approx(float(imp["throttle"]) * HP_KW, rel=1e-12)


def test_messages_are_reworded() -> None:
    result = run("trim", "cessna182", "--speed", "40", "--units", "si")
    assert result.exit_code == 1
    assert f"{40 * FT:.3g} m/s" in result.stderr and "ft/s" not in result.stderr


def test_unknown_system_is_a_usage_error() -> None:
    result = run("trim", "cessna182", "--units", "metric")
    assert result.exit_code == 2
    assert "--units" in result.stderr
    result = run("trim", "cessna182", env={"AEROTOOL_UNITS": "furlongs"})
    assert result.exit_code == 2


@pytest.mark.parametrize("args", [["aircraft", "list"], ["matrix", "[[1, 2], [3, 4]]"]])
def test_dimensionless_commands_are_unchanged(args: list[str]) -> None:
    imperial, si = run(*args), run(*args, "--units", "si")
    assert imperial.exit_code == si.exit_code == 0
    assert imperial.stdout == si.stdout


def test_every_command_takes_units() -> None:
    from aerotool.cli.app import COMMANDS

    for name in (n for n in COMMANDS if n != "aircraft"):  # a group: its subcommands take it
        result = run(name, "--help")
        assert "--units" in result.stdout, name
    for sub in ("list", "show", "validate", "import-avl"):
        assert "--units" in run("aircraft", sub, "--help").stdout, sub


def test_csv_reasons_are_reworded(tmp_path: Path) -> None:
    path = tmp_path / "rows.csv"
    result = run("linearize", "cessna182", "--throttle", "20,100", "--units", "si", "--csv", str(path))
    assert result.exit_code == 0, result.stderr
    rows = list(csv.DictReader(io.StringIO(path.read_text())))
    reason = next(r["reason"] for r in rows if r["reason"])
    assert "kW" in reason and "hp" not in reason and "ft/s" not in reason


def test_a_unit_slip_hint_quotes_what_was_written() -> None:
    result = run("trim", "cessna182", "--throttle", "100", "--density", "1.225", "--units", "si")
    assert result.exit_code == 2
    assert "'1.225'" in result.stderr and "did you mean '1.225 kg/m^3'?" in result.stderr
    assert f"read as {1.225 * SLUG / FT**3:.4g} kg/m^3" in result.stderr

"""``simulate --units si``: every table, CSV and JSON of a flight, a batch, a pivot and a gusty, turbulent flight.

Each SI run is compared with the imperial run of the same command: the values times the
exact factors (1 ft = 0.3048 m, 1 lbf = 4.4482216152605 N, 1 hp = 0.745699872 kW), the labels
and names in SI units, and no imperial unit left.
"""

from __future__ import annotations

import csv
import io
import json
import re
from collections.abc import Iterator
from pathlib import Path

import pytest
from typer.testing import CliRunner, Result

from aerotool.cli.app import app

M = 0.3048
N = 4.4482216152605
KW = 550 * 0.3048 * 4.4482216152605 / 1000.0
IMPERIAL = re.compile(r"\d (ft/s|ft|lb|hp|slug\S*)\b|\[(ft/s|ft|lb|hp|slug\S*)\]")


@pytest.fixture(autouse=True)
def imperial_after() -> Iterator[None]:
    """An ``--units si`` run leaves the display units set in this process: back to imperial after each test."""
    yield
    from aerotool.output import units

    units.use("imperial")


def run(*args: str) -> Result:
    result = CliRunner().invoke(app, list(args))
    assert result.exit_code == 0, (result.stdout, result.stderr)
    return result


def both(*args: str) -> tuple[Result, Result]:
    return run("simulate", *args, "--units", "imperial"), run("simulate", *args, "--units", "si")


def rows(text: str) -> list[dict[str, str]]:
    return list(csv.DictReader(io.StringIO(text)))


def table_row(text: str, label: str) -> list[float]:
    """The numbers of the table row whose first cell starts with `label`."""
    line = next(ln for ln in text.splitlines() if ln.strip("│ ").startswith(label))
    return [float(c) for c in line.split("│")[2:-1]]


FLIGHT = ("cessna182", "--throttle", "100", "--elevator-input", "doublet:2deg@2s,1s", "--throttle-input",
          "step:10@5s", "--duration", "10")


def test_a_flight_in_si_units_json_table_and_csv() -> None:
    imp, si = (json.loads(r.stdout) for r in both(*FLIGHT, "--json"))
    for w in ("initial", "final", "min", "max"):
        assert si[w]["V_m_s"] == pytest.approx(imp[w]["V_ft_s"] * M, rel=1e-12)
        assert si[w]["h_m"] == pytest.approx(imp[w]["h_ft"] * M, rel=1e-12)
        assert si[w]["p_m"] == pytest.approx(imp[w]["p_ft"] * M, rel=1e-12, abs=1e-12)
        assert si[w]["thrust_N"] == pytest.approx(imp[w]["thrust_lb"] * N, rel=1e-12)
        assert si[w]["throttle"] == pytest.approx(imp[w]["throttle"] * KW, rel=1e-12)
        assert si[w]["alpha_deg"] == imp[w]["alpha_deg"]
    assert si["throttle_unit"] == "kW" and si["trim"]["V_m_s"] == pytest.approx(imp["trim"]["V_ft_s"] * M)
    throttle_in = next(i for i in si["inputs"] if i["control"] == "throttle")
    assert throttle_in["amplitude"] == pytest.approx(10 * KW)
    assert si["condition"] == "level flight trim (gamma 0 deg, throttle 74.6 kW)"
    assert not any(re.search(r"_(ft|lb|slug|hp)(_|$)", k) for k in json.dumps(si).split('"'))

    imp_t, si_t = (r.stdout for r in both(*FLIGHT))
    for label, factor in (("airspeed V", M), ("height h", M), ("range p", M), ("thrust T", N), ("throttle", KW)):
        assert table_row(si_t, label) == pytest.approx([v * factor for v in table_row(imp_t, label)], rel=2e-4,
                                                       abs=1e-9)
    for unit in ("airspeed V [m/s]", "height h [m]", "range p [m]", "thrust T [N]", "throttle [kW]",
                 "throttle step +7.457 kW at 5 s", "throttle 74.6 kW"):
        assert unit in si_t
    assert IMPERIAL.search(si_t) is None, IMPERIAL.search(si_t)

    imp_c, si_c = (rows(r.stdout) for r in both(*FLIGHT, "--csv", "-"))
    assert list(si_c[0]) == ["t_s", "V_m_s", "alpha_deg", "theta_deg", "q_deg_s", "gamma_deg", "p_m", "h_m",
                             "elevator_deg", "throttle", "thrust_N", "CL", "CD"]
    for a, b in zip(imp_c, si_c, strict=True):
        for imperial, si_key, factor in (("V_ft_s", "V_m_s", M), ("h_ft", "h_m", M), ("p_ft", "p_m", M),
                                         ("thrust_lb", "thrust_N", N), ("throttle", "throttle", KW)):
            assert float(b[si_key]) == pytest.approx(float(a[imperial]) * factor, rel=1e-12, abs=1e-12)


AIR = ("cessna182", "--throttle", "100", "--wind", "10kt", "--wind-shear", "5kt/1000ft", "--gust",
       "1-cos:15ft/s@2s,300ft", "--turbulence", "light", "--seed", "3", "--duration", "8")


def test_a_gusty_turbulent_flight_in_si_units() -> None:
    imp, si = (json.loads(r.stdout) for r in both(*AIR, "--json"))
    gust_i, gust_s = imp["wind"]["gusts"][0], si["wind"]["gusts"][0]
    assert gust_s["amplitude_m_s"] == pytest.approx(15 * M) and gust_s["length_m"] == pytest.approx(300 * M)
    assert gust_s["duration_s"] == gust_i["duration_s"]
    assert si["wind"]["headwind_m_s"] == pytest.approx(imp["wind"]["headwind_ft_s"] * M)
    assert si["wind"]["shear_m_s_per_m"] == imp["wind"]["shear_ft_s_per_ft"]  # 1/s in either system
    tu_i, tu_s = imp["wind"]["turbulence"], si["wind"]["turbulence"]
    for key in ("sigma_u", "sigma_w"):
        assert tu_s[f"{key}_m_s"] == pytest.approx(tu_i[f"{key}_ft_s"] * M)
    for key in ("L_u", "L_w", "h"):
        assert tu_s[f"{key}_m"] == pytest.approx(tu_i[f"{key}_ft"] * M)
    assert si["load_factor"] == imp["load_factor"]

    imp_c, si_c = (rows(r.stdout) for r in both(*AIR, "--csv", "-"))
    for name in ("V_ground", "headwind", "updraft", "u_gust", "w_gust"):
        for a, b in zip(imp_c, si_c, strict=True):
            assert float(b[f"{name}_m_s"]) == pytest.approx(float(a[f"{name}_ft_s"]) * M, rel=1e-12, abs=1e-12)
    assert [r["nz_g"] for r in si_c] == [r["nz_g"] for r in imp_c]

    si_t = both(*AIR)[1].stdout
    flat = " ".join(si_t.split())
    for text in ("gust u, headwind + [m/s]", "ground speed [m/s]", "steady headwind 5.145 m/s",
                 "shear 8.439 m/s per 1000 m", "gust 4.57 m/s at 2 s", "L_u 533.4 m"):
        assert text in flat
    assert IMPERIAL.search(flat) is None, IMPERIAL.search(flat)


def test_a_batch_in_si_units(tmp_path: Path) -> None:
    args = ("cessna182", "--speed", "150,180", "--elevator-input", "step:-0.5deg@1s", "--duration", "5")
    imp, si = (json.loads(r.stdout) for r in both(*args, "--json"))
    assert si["swept"] == ["V_m_s"] and [r["V_m_s"] for r in si["rows"]] == pytest.approx([150 * M, 180 * M])
    for a, b in zip(imp["rows"], si["rows"], strict=True):
        for w in ("final", "min", "max"):
            assert b[w]["V_m_s"] == pytest.approx(a[w]["V_ft_s"] * M, rel=1e-12)
            assert b[w]["h_m"] == pytest.approx(a[w]["h_ft"] * M, rel=1e-12)
        assert b["trim"]["throttle"] == pytest.approx(a["trim"]["throttle"] * KW)
    imp_c, si_c = (rows(r.stdout) for r in both(*args, "--csv", "-"))
    assert list(si_c[0])[:1] == ["V_m_s"] and "final_h_m" in si_c[0] and "max_p_m" in si_c[0]
    for a, b in zip(imp_c, si_c, strict=True):
        assert float(b["final_V_m_s"]) == pytest.approx(float(a["final_V_ft_s"]) * M, rel=1e-12)
    folder = tmp_path / "si"
    run("simulate", *args, "--units", "si", "--csv", f"{folder}/")
    assert sorted(p.name for p in folder.iterdir()) == ["V_m_s=45.72.csv", "V_m_s=54.864.csv"]
    assert "V_m_s" in rows((folder / "V_m_s=45.72.csv").read_text())[0]
    si_t = both(*args)[1].stdout
    assert "[m/s]" in si_t and "V final" in si_t and "h final" in si_t and "[m]" in si_t
    assert "45.72" in si_t and "54.86" in si_t
    assert IMPERIAL.search(si_t) is None, IMPERIAL.search(si_t)


def test_a_failed_flight_is_named_in_si_units() -> None:
    result = run("simulate", "cessna182", "--speed", "20,150", "--duration", "5", "--units", "si")
    assert "V_m_s=6.096: no trim" in result.stderr


def test_a_pivot_in_si_units() -> None:
    args = ("transport", "--pivot", "--speed", "400", "--x-cm", "0.25,0", "--duration", "5")
    imp, si = (json.loads(r.stdout) for r in both(*args, "--json"))
    assert si["V_m_s"] == pytest.approx(imp["V_ft_s"] * M)
    assert si["density_kg_m3"] == pytest.approx(imp["density_slug_ft3"] * N / M ** 4)
    assert si["J_kg_m2"] == pytest.approx(imp["J_slug_ft2"] * N * M)
    assert si["cases"] == imp["cases"]
    si_t = " ".join(both(*args)[1].stdout.split())
    assert "V = 121.9 m/s" in si_t and "kg*m^2" in si_t and "kg/m^3" in si_t
    assert IMPERIAL.search(si_t) is None, IMPERIAL.search(si_t)

"""The simulate figures in SI units: every dimensional axis labelled in SI and its curves scaled by the exact factor.

The reference is the trajectory itself (internal units) times 0.3048 (ft -> m) or 0.745699872
(hp -> kW); the imperial figure of the same run is the check that only the units changed.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest

from aerotool.core.batch_flight import simulate_batch
from aerotool.core.inputs import ControlInputs, Signal
from aerotool.core.pivot import pivot
from aerotool.core.simulate import TrimStart, simulate
from aerotool.core.trim_spec import TrimSpec
from aerotool.core.wind import Gust, Wind
from aerotool.model.loader import load_aircraft
from aerotool.output import simulate_figures as sf
from aerotool.output import units

IMPERIAL = re.compile(r"\d ?(ft/s|ft|lb|hp|slug)\b")
M = 0.3048
KW = 550 * 0.3048 * 4.4482216152605 / 1000.0


@pytest.fixture(autouse=True)
def imperial_after() -> Iterator[None]:
    yield
    units.use("imperial")


@pytest.fixture(scope="module")
def flight() -> Any:
    ac = load_aircraft("cessna182")
    units.use_throttle(ac.propulsion.throttle_unit)
    inputs = ControlInputs(elevator=(Signal("doublet", math.radians(2), 1.0, 1.0),),
                           throttle=(Signal("step", 10.0, 2),))
    return simulate(ac, TrimStart(TrimSpec.level(throttle=100.0), 5000.0), inputs, duration_s=6.0,
                    wind=Wind(headwind_ft_s=15.0, gusts=(Gust("w", 15.0, 1.0, length_ft=300.0),)))


def axes_by_label(fig: Any) -> dict[str, Any]:
    return {ax.get_ylabel(): ax for ax in fig.axes if ax.get_ylabel()}


def test_the_time_histories_in_si_units(flight: Any) -> None:
    units.use("si")
    axes = axes_by_label(sf._time_histories(flight))
    assert {"V [m/s]", "h [m]", "throttle [kW]", "alpha [deg]", "q [deg/s]"} <= set(axes)
    assert not any("ft" in label or "hp" in label for label in axes)
    np.testing.assert_allclose(axes["V [m/s]"].lines[0].get_ydata(), flight.V_ft_s * M, rtol=1e-12)
    np.testing.assert_allclose(axes["h [m]"].lines[0].get_ydata(), flight.h_ft * M, rtol=1e-12)
    np.testing.assert_allclose(axes["throttle [kW]"].lines[0].get_ydata(), flight.throttle * KW, rtol=1e-12)
    title = sf._time_histories(flight)._suptitle.get_text()
    assert "74.6 kW" in title and "m/s" in title and IMPERIAL.search(title) is None
    units.use("imperial")
    assert {"V [ft/s]", "h [ft]", "throttle [hp]"} <= set(axes_by_label(sf._time_histories(flight)))


def test_the_gusts_and_trajectory_in_si_units(flight: Any) -> None:
    units.use("si")
    axes = axes_by_label(sf._gusts(flight))
    assert {"wind [m/s]", "gust [m/s]", "speed [m/s]", "nz [g]"} == set(axes)
    np.testing.assert_allclose(axes["gust [m/s]"].lines[1].get_ydata(), flight.w_gust_ft_s * M, rtol=1e-12)
    np.testing.assert_allclose(axes["speed [m/s]"].lines[1].get_ydata(), flight.V_ground_ft_s * M, rtol=1e-12)
    fig = sf._trajectory(flight)
    ax = fig.axes[0]
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("range p [m]", "height h [m]")
    np.testing.assert_allclose(ax.lines[0].get_xdata(), flight.p_ft * M, rtol=1e-12)
    assert "h = 1524 m" in " ".join(t.get_text() for t in ax.get_legend().get_texts())


def test_the_batch_and_pivot_figures_in_si_units() -> None:
    ac = load_aircraft("cessna182")
    units.use_throttle(ac.propulsion.throttle_unit)
    starts = [TrimStart(TrimSpec.level(V_ft_s=v), 5000.0, (0.0, 0.02, 0.0, 0.0, 0.0, 0.0)) for v in (150.0, 180.0)]
    flights = list(zip([{"V_ft_s": 150.0}, {"V_ft_s": 180.0}], simulate_batch(ac, starts, duration_s=3.0)))
    units.use("si")
    pyplot = pytest.importorskip("matplotlib.pyplot")
    captured: dict[str, Any] = {}
    original = sf.figure_bytes

    def keep(fig: Any, fmt: str) -> bytes:
        captured["fig"] = fig
        return original(fig, fmt)

    sf.figure_bytes = keep  # type: ignore[assignment]
    try:
        sf.batch_figure(ac.name, flights, ("V_ft_s",), ("V\n[m/s]",))
        axes = axes_by_label(captured["fig"])
        assert {"airspeed V [m/s]", "height h [m]"} <= set(axes)
        np.testing.assert_allclose(axes["airspeed V [m/s]"].lines[1].get_ydata(), flights[1][1].V_ft_s * M)
        legend = [t.get_text() for t in axes["alpha [deg]"].get_legend().get_texts()]
        assert legend == ["V_m_s = 45.72", "V_m_s = 54.86"]
        run = pivot(load_aircraft("transport"), 400.0, np.array([0.25]), duration_s=2.0)
        sf.pivot_figure(run)
        title = captured["fig"]._suptitle.get_text()
        assert "V = 121.9 m/s" in title and "kg*m^2" in title and IMPERIAL.search(title) is None
    finally:
        sf.figure_bytes = original  # type: ignore[assignment]
        pyplot.close("all")


def test_legend_of_a_swept_file_key_has_its_unit_and_digits() -> None:
    from aerotool.output import units
    from aerotool.output.simulate_figures import _legend

    units.use("si")
    units.use_key("mass.weight", 1, 1, "lb")
    assert _legend({"mass.weight": 2600.0}) == f"mass.weight = {2600 * 4.4482216152605:.6g} N"
    assert _legend({"mass.weight": 2601.0}) != _legend({"mass.weight": 2600.0})
    units.use("imperial")
    units.use_key("mass.weight", 1, 1, "lb")
    assert _legend({"mass.weight": 2600.0, "x_cm": 0.05}) == "mass.weight = 2600 lb, x_cm = 0.05"

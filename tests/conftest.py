"""Shared fixtures: the bundled aircraft and independent reference formulas."""

from __future__ import annotations

import math
from collections.abc import Callable

import pytest

from aerotool.core.aircraft import Aircraft
from aerotool.model.loader import load_aircraft


@pytest.fixture(autouse=True)
def _imperial_display() -> object:
    """Every test starts and ends in imperial display units (``--units si`` sets them for the process)."""
    from aerotool.output import units

    units.use("imperial")
    units.use_throttle(None)
    yield
    units.use("imperial")
    units.use_throttle(None)


@pytest.fixture(scope="session")
def cessna() -> Aircraft:
    """The bundled Cessna 182 (notes 4.4)."""
    return load_aircraft("cessna182")


@pytest.fixture(scope="session")
def transport() -> Aircraft:
    """The bundled transport (notes 4.5)."""
    return load_aircraft("transport")


def _steady_equations(ac: Aircraft, V: float, alpha: float, gamma: float, el: float, th: float,
                      rho: float = 2.377e-3, exact: bool = False) -> tuple[float, float, float]:
    """(4.17) written out again from the notes, scalar, without the package's helpers."""
    a = ac.aero
    qS = 0.5 * rho * V * V * ac.wing_area_ft2
    CL = a.CL0 + a.CL_alpha * alpha + a.CL_elevator * el                       # (3.31)
    CD = a.CD_min + a.k * (CL - a.CL_at_CD_min) ** 2                            # (3.14)
    CMR = a.CM0 + a.CM_alpha * alpha + a.CM_elevator * el                      # (3.30)
    x, z = ac.x_cm, ac.z_cm
    if exact:                                                                  # (3.18)
        CM = CMR - (CL * math.cos(alpha) + CD * math.sin(alpha)) * x + (CD * math.cos(alpha) - CL * math.sin(alpha)) * z
    else:                                                                      # (3.20)
        CM = CMR - CL * x
    p = ac.propulsion
    T = p.efficiency * 550.0 * th / V if p.model == "power" else th * (p.static_thrust_lb + p.thrust_slope_lb_s_ft * V)
    eps = p.thrust_angle_rad
    W = ac.weight_lb
    return (
        -qS * CD - W * math.sin(gamma) + T * math.cos(alpha - eps),
        qS * CL - W * math.cos(gamma) + T * math.sin(alpha - eps),
        qS * ac.chord_ft * CM + p.thrust_moment_arm_ft * T,                    # (4.10, 4.11)
    )


@pytest.fixture(scope="session")
def steady_equations() -> Callable[..., tuple[float, float, float]]:
    """The steady-flight equations (4.17), independently written: f(ac, V, alpha, gamma, el, th, rho, exact)."""
    return _steady_equations

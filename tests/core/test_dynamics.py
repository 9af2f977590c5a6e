"""The state derivative against the notes' equations, written out again here from the raw data.

Every expected value is computed in the test from the coefficients and the equations
(4.6)-(4.10), (4.15), (4.16) and (3.36), not from the functions under test.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from aerotool.core.aircraft import Aircraft
from aerotool.core.atmosphere import Atmosphere, isa_density
from aerotool.core.dynamics import (
    pivot_derivative,
    scalar_state_derivative,
    state_derivative,
    trim_jacobian,
    trim_residuals,
)
from aerotool.core.trim import trim
from aerotool.core.trim_spec import TrimSpec
from aerotool.model.loader import load_aircraft

DEG = math.pi / 180.0


def _aircraft(name: str, x_cm: float = 0.0, z_cm: float = 0.0, isa: bool = False, eps_deg: float = 0.0) -> Aircraft:
    ac = load_aircraft(name).with_cm(x_cm, z_cm)
    if eps_deg:  # both bundled aircraft have epsilon = 0; tilt the thrust line to exercise it
        ac = replace(ac, propulsion=replace(ac.propulsion, thrust_angle_rad=eps_deg * DEG))
    return ac.with_atmosphere(Atmosphere("isa")) if isa else ac


CASES = [
    ("cessna182", 0.0, 0.0, False, False, 0.0),
    ("cessna182", 0.12, 0.05, False, True, 3.0),
    ("cessna182", -0.2, 0.0, True, False, 0.0),
    ("transport", -0.25, 0.0, False, False, 0.0),
    ("transport", 0.1, -0.03, True, True, -2.0),
]


def _random_states(rng: np.random.Generator, n: int, V0: float) -> np.ndarray:
    return np.column_stack([
        rng.uniform(0.5 * V0, 1.5 * V0, n),       # V
        rng.uniform(-5, 15, n) * DEG,              # alpha
        rng.uniform(-20, 20, n) * DEG,             # theta
        rng.uniform(-10, 10, n) * DEG,             # q
        rng.uniform(0, 1e4, n),                    # p
        rng.uniform(100, 30000, n),                # h
    ])


def _by_hand(ac: Aircraft, y: np.ndarray, el: float, th: float, exact: bool) -> np.ndarray:
    """(4.16) with (4.15) from the raw coefficients; alpha' from the implicit equation by fixed point."""
    a = ac.aero
    V, alpha, theta, q, _p, h = y
    rho = float(isa_density(h)) if ac.atmosphere.model == "isa" else ac.atmosphere.density_slug_ft3
    qS = 0.5 * rho * V**2 * ac.wing_area_ft2
    c = ac.chord_ft
    m = ac.weight_lb / ac.gravity_ft_s2
    W = ac.weight_lb
    pr = ac.propulsion
    if pr.model == "power":
        T = pr.efficiency * 550.0 * th / V
    else:
        T = th * (pr.static_thrust_lb + pr.thrust_slope_lb_s_ft * V)
    gamma = theta - alpha
    eps = pr.thrust_angle_rad
    CL_static = a.CL0 + a.CL_alpha * alpha + a.CL_elevator * el

    def lift(alphadot: float) -> float:
        return qS * (CL_static + c / (2 * V) * (a.CL_alphadot * alphadot + a.CL_q * q))

    # The implicit equation m V alpha' = -L(alpha') + W cos(gamma) - T sin(alpha - eps) + m V q,
    # solved by plain fixed-point iteration (a contraction here: qS c CL_alphadot / 2V << m V).
    alphadot = 0.0
    for _ in range(200):
        alphadot = (-lift(alphadot) + W * math.cos(gamma) - T * math.sin(alpha - eps) + m * V * q) / (m * V)
    CL = CL_static + c / (2 * V) * (a.CL_alphadot * alphadot + a.CL_q * q)
    CD = a.CD_min + a.k * (CL_static - a.CL_at_CD_min) ** 2
    CM_R = (a.CM0 + a.CM_alpha * alpha + a.CM_elevator * el
            + c / (2 * V) * (a.CM_alphadot * alphadot + a.CM_q * q))
    if exact:
        CX = CL * math.sin(alpha) - CD * math.cos(alpha)
        CZ = -CL * math.cos(alpha) - CD * math.sin(alpha)
        CM = CM_R + CZ * ac.x_cm - CX * ac.z_cm
    else:
        CM = CM_R - CL * ac.x_cm
    Vdot = (-qS * CD - W * math.sin(gamma) + T * math.cos(alpha - eps)) / m
    qdot = (qS * c * CM + pr.thrust_moment_arm_ft * T) / ac.pitch_inertia_slug_ft2
    return np.array([Vdot, alphadot, q, qdot, V * math.cos(gamma), V * math.sin(gamma)])


@pytest.mark.parametrize(("name", "x", "z", "isa", "exact", "eps"), CASES)
def test_state_derivative_matches_the_equations(name: str, x: float, z: float, isa: bool, exact: bool,
                                                eps: float) -> None:
    ac = _aircraft(name, x, z, isa, eps)
    rng = np.random.default_rng(7)
    V0 = 180.0 if name == "cessna182" else 500.0
    th0 = 120.0 if name == "cessna182" else 0.4
    states = _random_states(rng, 25, V0)
    els = rng.uniform(-10, 10, 25) * DEG
    ths = rng.uniform(0, 1, 25) * th0
    got = state_derivative(ac, states, els, ths, exact_moment=exact)
    for i in range(states.shape[0]):
        want = _by_hand(ac, states[i], float(els[i]), float(ths[i]), exact)
        np.testing.assert_allclose(got[i], want, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize(("name", "x", "z", "isa", "exact", "eps"), CASES)
def test_scalar_fast_path_agrees_with_the_array_version(name: str, x: float, z: float, isa: bool,
                                                        exact: bool, eps: float) -> None:
    ac = _aircraft(name, x, z, isa, eps)
    rng = np.random.default_rng(11)
    V0 = 180.0 if name == "cessna182" else 500.0
    states = _random_states(rng, 40, V0)
    f = scalar_state_derivative(ac, exact)
    for y in states:
        el, th = 0.03, (90.0 if name == "cessna182" else 0.3)
        fast = np.asarray(f(y[0], y[1], y[2], y[3], y[5], el, th), dtype=float)
        np.testing.assert_allclose(fast, state_derivative(ac, y, el, th, exact), rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("exact", [False, True])
def test_state_derivative_takes_the_mass_centre_as_an_array(exact: bool) -> None:
    """x_cm per condition: each row is (4.16) by hand for an aircraft with that mass centre."""
    ac = _aircraft("transport", 0.0, 0.04, isa=True, eps_deg=1.5)
    rng = np.random.default_rng(3)
    states = _random_states(rng, 12, 500.0)
    xs = rng.uniform(-0.4, 0.3, 12)
    got = state_derivative(ac, states, 0.02, 0.4, exact_moment=exact, x_cm=xs)
    for i, x in enumerate(xs):
        want = _by_hand(ac.with_cm(float(x)), states[i], 0.02, 0.4, exact)
        np.testing.assert_allclose(got[i], want, rtol=1e-9, atol=1e-12)
        # and exactly what one call with the aircraft moved there gives
        assert np.array_equal(got[i], state_derivative(ac.with_cm(float(x)), states[i], 0.02, 0.4, exact))


def test_alpha_dot_satisfies_the_implicit_equation() -> None:
    """m V alpha' = -L + W cos(gamma) - T sin(alpha - eps) + m V q, with alpha' inside L (4.8)."""
    ac = _aircraft("cessna182")
    a = ac.aero
    assert a.CL_alphadot != 0  # otherwise this test could not tell
    rng = np.random.default_rng(3)
    states = _random_states(rng, 50, 180.0)
    el, th = 0.02, 100.0
    d = state_derivative(ac, states, el, th)
    m = ac.mass_slug
    for y, dy in zip(states, d, strict=True):
        V, alpha, theta, q, _p, _h = y
        alphadot = dy[1]
        qS = 0.5 * ac.atmosphere.density_slug_ft3 * V**2 * ac.wing_area_ft2
        CL = (a.CL0 + a.CL_alpha * alpha + a.CL_elevator * el
              + ac.chord_ft / (2 * V) * (a.CL_alphadot * alphadot + a.CL_q * q))
        T = ac.propulsion.efficiency * 550 * th / V
        rhs = -qS * CL + ac.weight_lb * math.cos(theta - alpha) - T * math.sin(alpha) + m * V * q
        assert m * V * alphadot == pytest.approx(rhs, rel=1e-10, abs=1e-8)
        # Dropping the alpha' lift term would give a measurably different alpha'.
        dropped = (rhs + qS * ac.chord_ft / (2 * V) * a.CL_alphadot * alphadot) / (m * V)
        assert abs(dropped - alphadot) > 1e-6 * abs(alphadot)


@pytest.mark.parametrize(("name", "spec", "x"), [
    ("cessna182", TrimSpec.level(throttle=100.0), 0.0),
    ("cessna182", TrimSpec.glide(), 0.0),
    ("transport", TrimSpec.level(throttle=0.3), -0.25),
])
def test_a_trim_is_a_rest_point_of_the_dynamics(name: str, spec: TrimSpec, x: float) -> None:
    ac = _aircraft(name, x)
    p = trim(ac, spec).solution
    y = np.array([p.V_ft_s, p.alpha_rad, p.theta_rad, 0.0, 0.0, 5000.0])
    d = state_derivative(ac, y, p.elevator_rad, p.throttle)
    np.testing.assert_allclose(d[:4], 0.0, atol=1e-12)
    assert d[4] == pytest.approx(p.V_ft_s * math.cos(p.gamma_rad), rel=1e-12)
    assert d[5] == pytest.approx(p.V_ft_s * math.sin(p.gamma_rad), rel=1e-9, abs=1e-12)


def test_pivot_derivative_is_3_36_for_every_position_at_once() -> None:
    ac = load_aircraft("transport", ["aero.CM_alphadot=-22"])
    a = ac.aero
    V, rho = 400.0, 2.377e-3
    xs = np.array([0.25, 0.0, -0.2588, -0.5])
    rng = np.random.default_rng(5)
    state = np.column_stack([rng.uniform(-0.5, 0.5, 4), rng.uniform(-1, 1, 4)])
    got = pivot_derivative(ac, state, V, rho, elevator_rad=0.01, x_cm=xs)
    qS = 0.5 * rho * V**2 * ac.wing_area_ft2
    for i, x in enumerate(xs):
        alpha, rate = state[i]
        CL = a.CL0 + a.CL_alpha * alpha + a.CL_elevator * 0.01
        CM = a.CM0 + a.CM_alpha * alpha + a.CM_elevator * 0.01 - CL * x
        accel = (qS * ac.chord_ft**2 / (2 * V) * (-22.0) * rate + qS * ac.chord_ft * CM) / 4.1e6
        np.testing.assert_allclose(got[i], [rate, accel], rtol=1e-12)
        # one position at a time through the aircraft's own x_cm gives the same
        single = pivot_derivative(ac.with_cm(float(x)), state[i], V, rho, elevator_rad=0.01)
        np.testing.assert_allclose(single, got[i], rtol=1e-14)


def test_pivot_rests_at_its_equilibrium() -> None:
    ac = replace(load_aircraft("transport"), x_cm=0.1)
    a = ac.aero
    alpha_e = -(a.CM0 - a.CL0 * 0.1) / (a.CM_alpha - a.CL_alpha * 0.1)
    d = pivot_derivative(ac, [alpha_e, 0.0], 400.0, 2.377e-3)
    assert abs(d[1]) < 1e-12


def _complex_step_trim(ac: Aircraft, point: np.ndarray, rho: float, exact: bool, n: float) -> np.ndarray:
    """d(4.17)/d(alpha, V, gamma, el, th) of trim_residuals by complex step (h = 1e-30), shape (k, 3, 5)."""
    h = 1e-30
    columns = []
    for e in np.eye(5):
        z = point + 1j * h * e
        r = trim_residuals(ac, z[:, 1], z[:, 0], z[:, 2], z[:, 3], z[:, 4], rho, exact, load_factor=n)
        columns.append(np.stack(r, axis=-1).imag / h)
    return np.stack(columns, axis=-1)


@pytest.mark.parametrize("exact", [False, True])
@pytest.mark.parametrize("n", [1.0, 3.0])
@pytest.mark.parametrize(("name", "x_cm", "z_cm", "eps_deg"), [
    ("cessna182", 0.1, 0.05, 0.0), ("transport", -0.25, -0.1, 2.0), ("cessna182-stall", -0.05, 0.03, 1.0),
])
def test_trim_jacobian_is_the_complex_step_derivative_of_trim_residuals(name, x_cm, z_cm, eps_deg, exact, n) -> None:
    """The written-out derivatives of (4.17) (power and thrust models, a table, exact transfer, pull-up q terms)
    against the complex-step derivative of the residuals, and the residuals themselves against trim_residuals."""
    ac = _aircraft(name, x_cm, z_cm, eps_deg=eps_deg)
    power = ac.propulsion.model == "power"
    rng = np.random.default_rng(11)
    k = 40
    point = np.column_stack([
        rng.uniform(-5, 20, k) * DEG,                                           # alpha (inside the table)
        rng.uniform(100, 300, k) if power else rng.uniform(300, 800, k),         # V
        rng.uniform(-10, 10, k) * DEG,                                           # gamma
        rng.uniform(-15, 5, k) * DEG,                                            # elevator
        rng.uniform(10, 200, k) if power else rng.uniform(0.05, 1.0, k),        # throttle
    ])
    rho = 2.1e-3
    r, J = trim_jacobian(ac, point[:, 1], point[:, 0], point[:, 2], point[:, 3], point[:, 4], rho, exact, load_factor=n)
    expected = np.stack(trim_residuals(ac, point[:, 1], point[:, 0], point[:, 2], point[:, 3], point[:, 4], rho,
                                       exact, load_factor=n), axis=-1)
    np.testing.assert_allclose(r, expected, rtol=1e-13, atol=1e-9)
    cs = _complex_step_trim(ac, point, rho, exact, n)
    tol = np.broadcast_to(1e-12 * np.abs(cs).max(axis=0) + 1e-12, J.shape)  # per equation and variable
    np.testing.assert_array_less(np.abs(J - cs), tol)
    # the test can fail: dropping the thrust's speed dependence (dT/dV) from the along-path row is seen
    T_V = (-ac.propulsion.efficiency * 550 * point[:, 4] / point[:, 1] ** 2 if power
           else point[:, 4] * ac.propulsion.thrust_slope_lb_s_ft)
    wrong = J.copy()
    wrong[:, 0, 1] -= T_V * np.cos(point[:, 0] - ac.propulsion.thrust_angle_rad)
    assert not (np.abs(wrong - cs) < tol).all()


def test_trim_jacobian_outside_a_table_is_no_number() -> None:
    ac = load_aircraft("cessna182-stall")
    r, J = trim_jacobian(ac, 150.0, 30 * DEG, 0.0, 0.0, 100.0, 2.377e-3)
    assert np.isnan(r).all() and np.isnan(J[:, 0]).all()

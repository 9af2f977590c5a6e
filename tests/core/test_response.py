"""Transfer functions, Bode, step responses and the nz output against independent calculations."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import signal
from scipy.linalg import expm

from aerotool.core.aircraft import Aircraft
from aerotool.core.constants import DEG_PER_RAD, RAD_PER_DEG
from aerotool.core.errors import ParameterError
from aerotool.core.linear import linearize
from aerotool.core.response import bode, output_row, response, step_info, time_response, transfer_function
from aerotool.core.trim_spec import TrimSpec

LEVEL_100HP = TrimSpec(throttle=100.0, gamma_rad=0.0)


@pytest.fixture(scope="module")
def cessna_model(cessna: Aircraft):  # type: ignore[no-untyped-def]
    return linearize(cessna, LEVEL_100HP, 0.0)


def hand_row(name: str) -> np.ndarray:
    """C rows typed by hand for (V, alpha, theta, q) in rad -> output units."""
    return {"V": np.array([1.0, 0, 0, 0]), "alpha": np.array([0, DEG_PER_RAD, 0, 0]),
            "theta": np.array([0, 0, DEG_PER_RAD, 0]), "q": np.array([0, 0, 0, DEG_PER_RAD]),
            "gamma": np.array([0, -DEG_PER_RAD, DEG_PER_RAD, 0])}[name]


@pytest.mark.parametrize("output", ["V", "alpha", "theta", "q", "gamma"])
def test_bode_points_against_the_state_space_formula(cessna_model, output: str) -> None:  # type: ignore[no-untyped-def]
    tf = transfer_function(cessna_model, "elevator", output, 32.2)
    w = np.array([0.013, 0.2, 0.21, 1.0, 4.8, 37.0])
    fr = bode(tf, w)
    A, b, c = cessna_model.A, cessna_model.B[:, 0] * RAD_PER_DEG, hand_row(output)
    G = np.array([c @ np.linalg.solve(1j * wk * np.eye(4) - A, b) for wk in w])
    assert fr.magnitude_db == pytest.approx(20 * np.log10(np.abs(G)), abs=1e-9)
    wrapped = (fr.phase_deg - np.degrees(np.angle(G)) + 180.0) % 360.0 - 180.0
    assert np.abs(wrapped).max() < 1e-7


def test_phase_is_continuous_on_a_fine_grid(cessna_model) -> None:  # type: ignore[no-untyped-def]
    tf = transfer_function(cessna_model, "elevator", "q", 32.2)
    fr = bode(tf, np.logspace(-3, 3, 5000))
    assert np.abs(np.diff(fr.phase_deg)).max() < 5.0
    assert -180.0 < fr.phase_deg[0] <= 180.0
    # q/elevator: k < 0, zeros at 0, -0.06, -1.9, four stable poles: 180 + 90 at w -> 0 (shown as -90),
    # 180 + 3 * 90 - 4 * 90 at w -> inf: the phase falls by 180 deg overall
    assert fr.phase_deg[0] == pytest.approx(-90.0, abs=5.0)
    assert fr.phase_deg[-1] - fr.phase_deg[0] == pytest.approx(-180.0, abs=3.0)


def test_numerator_and_denominator_against_scipy_ss2tf(cessna_model) -> None:  # type: ignore[no-untyped-def]
    for output in ("V", "theta", "q"):
        tf = transfer_function(cessna_model, "elevator", output, 32.2)
        num, den = signal.ss2tf(cessna_model.A, cessna_model.B[:, :1] * RAD_PER_DEG, hand_row(output)[None, :],
                                np.zeros((1, 1)))
        num = num[0]
        num = num[np.argmax(np.abs(num) > 1e-9 * np.abs(num).max()):]
        assert tf.den == pytest.approx(den, rel=1e-9)
        assert tf.num == pytest.approx(num, rel=1e-7, abs=1e-9 * np.abs(num).max())
        assert np.sort_complex(tf.poles) == pytest.approx(np.sort_complex(np.linalg.eigvals(cessna_model.A)))


def test_dc_gain_and_zeros(cessna_model) -> None:  # type: ignore[no-untyped-def]
    A, B = cessna_model.A, cessna_model.B[:, 0] * RAD_PER_DEG
    for output in ("V", "alpha", "theta"):
        tf = transfer_function(cessna_model, "elevator", output, 32.2)
        assert tf.dc_gain == pytest.approx(-hand_row(output) @ np.linalg.solve(A, B), rel=1e-9)
    q = transfer_function(cessna_model, "elevator", "q", 32.2)
    assert abs(q.dc_gain) < 1e-12 and 0j in list(q.zeros)  # q returns to 0: a zero at the origin
    for z in q.zeros:  # each zero makes G vanish
        assert abs(hand_row("q") @ np.linalg.solve(z * np.eye(4) - A, B)) < 1e-8 * abs(q.gain)


def test_step_and_impulse_against_the_matrix_exponential(cessna_model) -> None:  # type: ignore[no-untyped-def]
    tf = transfer_function(cessna_model, "elevator", "theta", 32.2)
    step = time_response(tf, "step", -1.0, duration_s=30.0, dt_s=0.05)
    imp = time_response(tf, "impulse", 0.5, duration_s=30.0, dt_s=0.05)
    A, b, c = cessna_model.A, cessna_model.B[:, 0] * RAD_PER_DEG, hand_row("theta")
    for t in (0.05, 0.35, 2.0, 11.1, 30.0):
        k = round(t / 0.05)
        x_step = np.linalg.solve(A, (expm(A * t) - np.eye(4)) @ b) * -1.0
        assert step.y[k] == pytest.approx(c @ x_step, rel=1e-9, abs=1e-12)
        assert imp.y[k] == pytest.approx(c @ expm(A * t) @ b * 0.5, rel=1e-9, abs=1e-12)
    assert step.info.steady_state == pytest.approx(-tf.dc_gain, rel=1e-12)


def test_nz_row_against_a_finite_difference_of_the_nonlinear_load_factor(cessna: Aircraft, cessna_model) -> None:  # type: ignore[no-untyped-def]
    """nz = (L + T sin(alpha - eps)) / W with the dynamic lift (4.8), differenced in x and u."""
    ac, p = cessna, cessna_model.trim.solution
    a = ac.aero
    rho, m, W, S, cbar = 2.377e-3, ac.weight_lb / ac.gravity_ft_s2, ac.weight_lb, ac.wing_area_ft2, ac.chord_ft

    def nz(x: np.ndarray, el: float, th: float) -> float:
        V, alpha, theta, q = x
        qS, k, gamma = 0.5 * rho * V * V * S, cbar / (2 * V), theta - alpha
        T = ac.propulsion.efficiency * 550.0 * th / V
        CLs = a.CL0 + a.CL_alpha * alpha + a.CL_elevator * el
        alphadot = (-qS * (CLs + k * a.CL_q * q) + W * math.cos(gamma) - T * math.sin(alpha) + m * V * q) / (
            m * V + qS * k * a.CL_alphadot)
        L = qS * (CLs + k * (a.CL_alphadot * alphadot + a.CL_q * q))
        return (L + T * math.sin(alpha)) / W

    x0 = np.array([p.V_ft_s, p.alpha_rad, p.theta_rad, 0.0])
    assert nz(x0, p.elevator_rad, p.throttle) == pytest.approx(1.0, abs=1e-9)
    c, d = output_row(cessna_model, "nz", ac.gravity_ft_s2)
    for j, h in enumerate((1e-4, 1e-7, 1e-7, 1e-7)):
        e = np.zeros(4)
        e[j] = h
        fd = (nz(x0 + e, p.elevator_rad, p.throttle) - nz(x0 - e, p.elevator_rad, p.throttle)) / (2 * h)
        assert c[j] == pytest.approx(fd, rel=1e-5, abs=1e-9)
    for k, h in enumerate((1e-7, 1e-4)):
        du = np.zeros(2)
        du[k] = h
        fd = (nz(x0, p.elevator_rad + du[0], p.throttle + du[1]) - nz(x0, p.elevator_rad - du[0],
                                                                    p.throttle - du[1])) / (2 * h)
        assert d[k] == pytest.approx(fd, rel=1e-5, abs=1e-11)


def test_step_info_of_a_second_order_system() -> None:
    zeta, wn = 0.3, 2.0
    wd = wn * math.sqrt(1 - zeta**2)
    t = np.linspace(0.0, 20.0, 200001)
    y = 2.0 * (1 - np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta / math.sqrt(1 - zeta**2) * np.sin(wd * t)))
    info = step_info(t, y, 2.0)
    assert info.overshoot_pct == pytest.approx(100 * math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2)), rel=1e-6)
    assert info.peak_time_s == pytest.approx(math.pi / wd, abs=1e-4)
    assert info.peak == pytest.approx(2.0 * (1 + math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2))), rel=1e-8)
    t10 = t[np.argmax(y >= 0.2)]
    t90 = t[np.argmax(y >= 1.8)]
    assert info.rise_time_s == pytest.approx(t90 - t10, abs=2e-4)
    last_out = t[np.nonzero(np.abs(y - 2.0) > 0.04)[0][-1]]
    assert info.settling_time_s == pytest.approx(last_out, abs=2e-4)
    assert info.steady_state == 2.0


@pytest.mark.parametrize("output", ["q", "V", "nz"])
def test_linear_and_nonlinear_differ_less_for_smaller_inputs(cessna: Aircraft, output: str) -> None:
    rel = []
    for amp in (0.05, 0.2, 0.8):
        r = response(cessna, LEVEL_100HP, 0.0, "elevator", output, step_amplitude=-amp, duration_s=20.0, dt_s=0.05,
                     with_nonlinear=True)
        assert r.comparison is not None
        rel.append(r.comparison.relative_difference)
    assert rel[0] < rel[1] < rel[2]
    # the error of a linear model is second order in the input: relative error ~ amplitude
    assert rel[1] / rel[0] == pytest.approx(4.0, rel=0.3)
    assert rel[0] < 0.03  # 0.05 deg: a few per cent at most (V: the phugoid period changes with speed)


def test_impulse_compared_through_a_pulse(cessna: Aircraft) -> None:
    r = response(cessna, LEVEL_100HP, 0.0, "elevator", "theta", impulse_amplitude=0.01, duration_s=10.0, dt_s=0.02,
                 with_nonlinear=True)
    assert r.comparison is not None and "pulse" in r.comparison.input
    assert r.comparison.relative_difference < 0.01
    assert r.time is not None and r.time.info.steady_state == 0.0


def test_height_output_integrates(cessna: Aircraft) -> None:
    r = response(cessna, LEVEL_100HP, 0.0, "elevator", "h", step_amplitude=-0.5, duration_s=20.0)
    assert r.tf.states[-1] == "h" and math.isinf(r.tf.dc_gain)
    assert r.time is not None and math.isnan(r.time.info.steady_state)
    assert any("pole at 0" in s for s in r.time.info.remarks)


def test_throttle_input_units_are_the_files(transport: Aircraft) -> None:
    r = response(transport, TrimSpec(throttle=0.3, gamma_rad=0.0), 0.0, "throttle", "V")
    assert r.tf.input_unit == "0..1" and r.tf.output_unit == "ft/s"
    model = linearize(transport, TrimSpec(throttle=0.3, gamma_rad=0.0), 0.0)
    assert r.tf.dc_gain == pytest.approx(-hand_row("V") @ np.linalg.solve(model.A, model.B[:, 1]), rel=1e-9)


@pytest.mark.parametrize("kwargs, parameter", [
    ({"input_name": "rudder"}, "input_name"), ({"output_name": "p"}, "output_name"),
    ({"step_amplitude": 1.0, "impulse_amplitude": 1.0}, "impulse_amplitude"),
    ({"with_nonlinear": True}, "step_amplitude"), ({"step_amplitude": 0.0}, "step_amplitude"),
    ({"bode_frequencies_rad_s": [1.0, -1.0]}, "frequencies_rad_s"),
    ({"step_amplitude": 1.0, "dt_s": 0.0}, "dt_s"), ({"step_amplitude": 1.0, "duration_s": -1.0}, "duration_s"),
])
def test_bad_arguments_name_the_parameter(cessna: Aircraft, kwargs: dict, parameter: str) -> None:  # type: ignore[type-arg]
    with pytest.raises(ParameterError) as info:
        response(cessna, LEVEL_100HP, 0.0, **kwargs)
    assert info.value.parameter == parameter
    assert "--" not in str(info.value)


def test_the_vertical_gust_step_gives_the_sharp_edged_gust_load_factor() -> None:
    """nz just after a sharp-edged updraft w: the classic Delta n = rho V CL_alpha w / (2 W/S), less the small
    share of the alpha-dot lift and thrust terms (within 8 %); the response returns to trim (DC gain 0)."""
    from aerotool.core.response import response as answer
    from aerotool.core.trim_spec import TrimSpec
    from aerotool.model.loader import load_aircraft

    ac = load_aircraft("cessna182")
    r = answer(ac, TrimSpec.level(throttle=100.0), 0.0, "w_gust", "nz", step_amplitude=10.0, duration_s=5.0)
    V = r.trim.solution.V_ft_s
    classic = ac.atmosphere.density(0.0) * V * ac.aero.CL_alpha * 10.0 / (2 * ac.weight_lb / ac.wing_area_ft2)
    assert r.time is not None
    assert r.time.y[0] == pytest.approx(classic, rel=0.08)
    assert abs(r.tf.dc_gain) < 1e-9
    assert r.tf.input_unit == "ft/s" and any("CL_alphadot" in w for w in r.warnings)


@pytest.mark.parametrize("gust", ["u_gust", "w_gust"])
@pytest.mark.parametrize("output", ["V", "alpha", "theta", "q", "gamma"])
def test_gust_inputs_to_every_output_against_the_state_space_formula(cessna: Aircraft, gust: str,
                                                                      output: str) -> None:
    """G(jw) = c (jw I - A)^-1 (b + jw b_rate), b and b_rate the B columns of the gust and of its rate (the
    alpha-dot terms) in the model linearized with gust inputs."""
    w = np.array([0.05, 0.7, 3.0])
    r = response(cessna, LEVEL_100HP, 0.0, gust, output, bode_frequencies_rad_s=w)
    model = linearize(cessna, LEVEL_100HP, 0.0, gust_inputs=True)
    inputs = list(model.inputs)
    b, b_rate = model.B[:, inputs.index(gust)], model.B[:, inputs.index(f"{gust}_rate")]  # per ft/s, ft/s^2
    G = np.array([hand_row(output) @ np.linalg.solve(1j * wk * np.eye(4) - model.A, b + 1j * wk * b_rate)
                  for wk in w])
    assert r.bode is not None
    assert r.bode.magnitude_db == pytest.approx(20 * np.log10(np.abs(G)), abs=1e-9)

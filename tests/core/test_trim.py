"""Trim against closed forms, hand solutions and the independently written equations (4.17)."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq, minimize_scalar

from aerotool.core.errors import NoSolutionError
from aerotool.core.trim import solve_batch, trim, trim_many
from aerotool.core.trim_spec import TrimSpec

RHO = 2.377e-3
DEG = math.pi / 180


def test_glide_matches_closed_form(cessna):
    """Gliding with el = 0 (exercise 18 (a)): 4.18 and the glide relations of 4.3.3."""
    r = trim(cessna, TrimSpec.glide(elevator_rad=0.0))
    a = cessna.aero
    alpha_e = -a.CM0 / a.CM_alpha                       # CM0 + CM_alpha alpha = 0 at x = 0
    CL = a.CL0 + a.CL_alpha * alpha_e
    CD = a.CD_min + a.k * CL**2
    gamma_e = math.atan(-CD / CL)                        # tan gamma = -CD/CL
    V_e = math.sqrt(-2 * cessna.weight_lb * math.sin(gamma_e) / (RHO * cessna.wing_area_ft2 * CD))
    p = r.solution
    assert p.alpha_rad == pytest.approx(alpha_e, abs=1e-12)
    assert p.gamma_rad == pytest.approx(gamma_e, abs=1e-12)
    assert p.V_ft_s == pytest.approx(V_e, rel=1e-12)
    assert p.theta_rad == pytest.approx(alpha_e + gamma_e, abs=1e-12)
    assert p.thrust_lb == 0.0
    assert r.other_solutions == ()


def _cessna_level_by_hand(ac, P_hp):
    """Level flight, eps = e_T = 0, x = 0 (4.3.3): for a given V, lift L = W - T sin(alpha) and
    CM = 0 are linear in (alpha, el) once alpha in T sin(alpha) is known (fixed point);
    the along-path balance T cos(alpha) = D then fixes V (fast branch bracketed by hand)."""
    a = ac.aero
    W, S = ac.weight_lb, ac.wing_area_ft2
    M = np.array([[a.CL_alpha, a.CL_elevator], [a.CM_alpha, a.CM_elevator]])

    def state(V):
        T = ac.propulsion.efficiency * 550 * P_hp / V
        qS = 0.5 * RHO * V**2 * S
        alpha = 0.0
        for _ in range(60):
            CL = (W - T * math.sin(alpha)) / qS
            alpha, el = np.linalg.solve(M, [CL - a.CL0, -a.CM0])
        D = qS * (a.CD_min + a.k * CL**2)
        return alpha, el, T * math.cos(alpha) - D

    V = brentq(lambda V: state(V)[2], 120.0, 400.0, xtol=1e-13)
    alpha, el, _ = state(V)
    return V, alpha, el


def test_level_flight_cessna_by_hand(cessna):
    """Exercise 18 (b): level flight at 100 hp."""
    V, alpha, el = _cessna_level_by_hand(cessna, 100.0)
    p = trim(cessna, TrimSpec.level(throttle=100.0)).solution
    assert p.V_ft_s == pytest.approx(V, rel=1e-10)
    assert p.alpha_rad == pytest.approx(alpha, abs=1e-11)
    assert p.elevator_rad == pytest.approx(el, abs=1e-11)
    assert p.gamma_rad == 0.0


def test_transport_two_level_solutions_and_residuals(transport, steady_equations):
    """Exercise 19 (a): x = -0.25 cbar, throttle 0.3 and 0.2; thrust moment e_T T enters."""
    ac = transport.with_cm(-0.25)
    for th in (0.3, 0.2):
        r = trim(ac, TrimSpec.level(throttle=th))
        points = [r.solution, *r.other_solutions]
        assert len(points) == 2, "a fast and a slow level-flight speed exist for a given throttle"
        assert r.solution.alpha_rad < r.other_solutions[0].alpha_rad
        assert any("equilibria exist" in w for w in r.warnings)
        for p in points:
            res = steady_equations(ac, p.V_ft_s, p.alpha_rad, p.gamma_rad, p.elevator_rad, p.throttle)
            assert max(abs(v) for v in res) < 1e-9
            assert p.gamma_rad == 0.0 and p.throttle == th


def test_exact_moment_and_climb_residuals(transport, steady_equations):
    ac = transport.with_cm(-0.1, 0.05)
    r = trim(ac, TrimSpec(V_ft_s=400.0, gamma_rad=3 * DEG, exact_moment=True))
    p = r.solution
    assert max(abs(v) for v in steady_equations(ac, p.V_ft_s, p.alpha_rad, p.gamma_rad, p.elevator_rad,
                                                 p.throttle, exact=True)) < 1e-9
    # the approximate transfer gives a (slightly) different elevator: the option is used
    q = trim(ac, TrimSpec(V_ft_s=400.0, gamma_rad=3 * DEG)).solution
    assert abs(q.elevator_rad - p.elevator_rad) > 1e-6


def test_too_little_power_is_explained(cessna):
    """20 hp cannot hold level flight; the message gives the minimum power needed."""
    a = cessna.aero
    W, S = cessna.weight_lb, cessna.wing_area_ft2
    M = np.array([[a.CL_alpha, a.CL_elevator], [a.CM_alpha, a.CM_elevator]])

    def power_hp(V):
        # level flight at V: L + T sin(alpha) = W, CM = 0, T cos(alpha) = D, by fixed point
        qS = 0.5 * RHO * V**2 * S
        T, alpha = 0.0, 0.0
        for _ in range(100):
            CL = (W - T * math.sin(alpha)) / qS
            alpha, _ = np.linalg.solve(M, [CL - a.CL0, -a.CM0])
            T = qS * (a.CD_min + a.k * CL**2) / math.cos(alpha)
        return T * V / (cessna.propulsion.efficiency * 550)

    p_min = minimize_scalar(power_hp, bounds=(60, 300), method="bounded", options={"xatol": 1e-6}).fun
    with pytest.raises(NoSolutionError) as info:
        trim(cessna, TrimSpec.level(throttle=20.0))
    message = str(info.value)
    found = float(re.search(r"at least ([0-9.]+) hp", message).group(1))
    assert found == pytest.approx(p_min, rel=1e-3)
    assert "residuals" in message


def test_glide_at_neutral_point_is_explained(cessna):
    ac = cessna.with_cm(cessna.aero.CM_alpha / cessna.aero.CL_alpha)
    with pytest.raises(NoSolutionError, match="neutral point"):
        trim(ac, TrimSpec.glide())


def test_glide_with_no_lift_is_explained(cessna):
    """el = +5 deg: CM = 0 at alpha = (CM0 + CM_el el)/-CM_alpha, where CL < 0 (4.18)."""
    a = cessna.aero
    el = 5 * DEG
    alpha = -(a.CM0 + a.CM_elevator * el) / a.CM_alpha
    assert a.CL0 + a.CL_alpha * alpha + a.CL_elevator * el < 0
    with pytest.raises(NoSolutionError, match="no lift to glide on"):
        trim(cessna, TrimSpec.glide(elevator_rad=el))


def test_warnings_beyond_limits_and_unstable(cessna):
    ac = cessna.with_cm(-0.2)                                  # behind x_np = -0.139
    r = trim(ac, TrimSpec.level(V_ft_s=80.0))      # slow: high alpha
    text = " ".join(r.warnings)
    assert "behind the neutral point" in text
    assert r.solution.alpha_rad > 16 * DEG and "outside the aircraft's limits" in text


def test_descent_needing_reverse_thrust_is_explained(cessna, steady_equations):
    """Steeper than the glide at that speed: equilibrium only with negative thrust."""
    with pytest.raises(NoSolutionError, match="reverse thrust") as info:
        trim(cessna, TrimSpec(V_ft_s=250.0, gamma_rad=-8 * DEG))
    th = float(re.search(r"throttle of (-[0-9.e+-]+) hp", str(info.value)).group(1))
    # the thrust that speed and path need, by fixed point on (4.17) with x = 0, e_T = 0
    a = cessna.aero
    W, V, gamma = cessna.weight_lb, 250.0, -8 * DEG
    qS = 0.5 * RHO * V**2 * cessna.wing_area_ft2
    M = np.array([[a.CL_alpha, a.CL_elevator], [a.CM_alpha, a.CM_elevator]])
    T, alpha = 0.0, 0.0
    for _ in range(100):
        CL = (W * math.cos(gamma) - T * math.sin(alpha)) / qS
        alpha, _ = np.linalg.solve(M, [CL - a.CL0, -a.CM0])
        T = (qS * (a.CD_min + a.k * CL**2) + W * math.sin(gamma)) / math.cos(alpha)
    assert T < 0
    assert th == pytest.approx(T * V / (0.7 * 550), rel=1e-3)


def test_spec_resolution():
    assert TrimSpec.level(throttle=100.0).unknowns == ("V", "elevator")
    assert TrimSpec.glide().fixed == {"elevator": 0.0, "throttle": 0.0}
    assert TrimSpec.level(V_ft_s=200.0).unknowns == ("elevator", "throttle")
    assert TrimSpec(elevator_rad=0.0, throttle=50.0).unknowns == ("V", "gamma")
    from aerotool.core.errors import InputError

    with pytest.raises(InputError):
        TrimSpec(gamma_rad=0.1)
    with pytest.raises(InputError):
        TrimSpec(V_ft_s=100.0, elevator_rad=0.0, throttle=1.0)
    with pytest.raises(InputError):
        TrimSpec.level(V_ft_s=100.0, throttle=1.0)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(which=st.sampled_from(["cessna", "transport"]), v_frac=st.floats(0.0, 1.0), gamma_deg=st.floats(-2.0, 4.0),
       x_cm=st.floats(-0.1, 0.25))
def test_random_feasible_trims_round_trip(cessna, transport, steady_equations, which, v_frac, gamma_deg, x_cm):
    """Random speed and path angle -> trim; then fix the throttle found and recover the speed."""
    ac = (cessna if which == "cessna" else transport).with_cm(x_cm)
    V = (130.0 + 170.0 * v_frac) if which == "cessna" else (300.0 + 300.0 * v_frac)
    gamma = gamma_deg * DEG
    r = trim(ac, TrimSpec(V_ft_s=V, gamma_rad=gamma))
    p = r.solution
    assert max(abs(v) for v in steady_equations(ac, V, p.alpha_rad, gamma, p.elevator_rad, p.throttle)) < 1e-9
    back = trim(ac, TrimSpec(throttle=p.throttle, gamma_rad=gamma))
    speeds = [q.V_ft_s for q in (back.solution, *back.other_solutions)]
    assert min(abs(s - V) for s in speeds) < 1e-7 * V
    for q in (back.solution, *back.other_solutions):
        assert max(abs(v) for v in steady_equations(ac, q.V_ft_s, q.alpha_rad, gamma, q.elevator_rad,
                                                     q.throttle)) < 1e-9


def test_batch_equals_single_trims(transport):
    xs = np.array([-0.3, -0.25, 0.0, 0.1])
    spec = TrimSpec.level(throttle=0.25)
    batch = solve_batch(transport, spec, x_cm=xs)
    for i, x in enumerate(xs):
        p = trim(transport.with_cm(x), spec).solution
        assert batch.V_ft_s[i] == pytest.approx(p.V_ft_s, rel=1e-12)
        assert batch.elevator_rad[i] == pytest.approx(p.elevator_rad, abs=1e-12)


def test_shallow_glide_is_explained_with_the_best_lift_to_drag(cessna):
    """Best L/D of the polar (3.14) with CL_at_CD_min = 0 is 1 / (2 sqrt(k CD_min))."""
    a = cessna.aero
    best = 1.0 / (2.0 * math.sqrt(a.k * a.CD_min))
    with pytest.raises(NoSolutionError, match="shallowest glide") as info:
        trim(cessna, TrimSpec.glide(gamma_rad=-3 * DEG))
    shallowest = float(re.search(r"shallowest glide is (-[0-9.]+) deg", str(info.value)).group(1))
    assert shallowest == pytest.approx(-math.degrees(math.atan(1 / best)), abs=0.006)


def test_too_slow_and_too_much_lift_are_explained(cessna):
    with pytest.raises(NoSolutionError, match="too low"):
        trim(cessna, TrimSpec.level(V_ft_s=40.0))
    # el = 0: the moment balances at alpha = CM0/-CM_alpha; the lift there at 150 ft/s exceeds W
    a = cessna.aero
    alpha = -a.CM0 / a.CM_alpha
    lift = 0.5 * RHO * 150.0**2 * cessna.wing_area_ft2 * (a.CL0 + a.CL_alpha * alpha)
    assert lift > cessna.weight_lb
    with pytest.raises(NoSolutionError, match="more than the weight"):
        trim(cessna, TrimSpec(V_ft_s=150.0, elevator_rad=0.0))


def test_supersonic_dive_roots_are_outside_the_domain(transport, steady_equations):
    """With the elevator of 19 (a) held and the cg moved forward, the only root of (4.17) is a
    near-vertical dive beyond Mach 1: not reported as a trim of this low-speed model."""
    ac = transport.with_cm(0.0)
    spec = TrimSpec(elevator_rad=6.357 * DEG, throttle=0.3)
    with pytest.raises(NoSolutionError, match=r"about Mach 0\.9"):
        trim(ac, spec)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(which=st.sampled_from(["cessna", "transport"]), el_deg=st.floats(-12.0, 2.0), z=st.floats(-0.2, 0.2),
       x_cm=st.floats(-0.1, 0.2), h_ft=st.floats(0.0, 15000.0), exact=st.booleans())
def test_random_glides_satisfy_the_equations(cessna, transport, steady_equations, which, el_deg, z, x_cm, h_ft,
                                             exact):
    """Glides over elevator, cg (x and z), exact/approximate moment and ISA height."""
    from aerotool.core.atmosphere import Atmosphere

    ac = (cessna if which == "cessna" else transport).with_cm(x_cm, z).with_atmosphere(Atmosphere("isa"))
    rho = 2.3769e-3 * (1 - 6.8756e-6 * h_ft) ** 4.2559          # ISA troposphere, written again
    try:
        r = trim(ac, TrimSpec.glide(elevator_rad=el_deg * DEG, exact_moment=exact), h_ft=h_ft)
    except NoSolutionError as exc:
        assert "lift" in str(exc) or "never reaches zero" in str(exc)
        return
    assert r.rho_slug_ft3 == pytest.approx(rho, rel=2e-4)
    for p in (r.solution, *r.other_solutions):
        res = steady_equations(ac, p.V_ft_s, p.alpha_rad, p.gamma_rad, p.elevator_rad, 0.0, r.rho_slug_ft3, exact)
        assert max(abs(v) for v in res) < 1e-9
        assert p.gamma_rad < 0


def test_ample_thrust_is_explained_truthfully(transport, steady_equations):
    """Issue 8: throttle 5 on the transport has no level-flight trim because the thrust beats the
    drag at every speed up to the searched 1000 ft/s, not because 5 is "not enough"."""
    with pytest.raises(NoSolutionError) as info:
        trim(transport, TrimSpec.level(throttle=5.0))
    message = str(info.value)
    assert "not enough" not in message and "accelerating" in message
    most = re.search(r"at most ([0-9.]+) fraction, at V = ([0-9]+) ft/s", message)
    assert most is not None, message
    th_reported, V = float(most.group(1)), float(most.group(2))
    assert V == 1000.0  # the faster, the more throttle level flight needs: the domain's end
    # level flight at 1000 ft/s by hand: solve (4.17) for alpha, elevator, throttle
    from scipy.optimize import fsolve

    def equations(u):
        alpha, el, th = u
        return steady_equations(transport, V, alpha, 0.0, el, th)

    alpha, el, th = fsolve(equations, [0.0, 0.0, 1.0], xtol=1e-13)
    assert max(abs(v) for v in equations([alpha, el, th])) < 1e-6
    assert th_reported == pytest.approx(th, rel=1e-3)
    assert th < 5.0


def test_drag_free_level_flight_is_explained(cessna):
    """No drag at all (k = CD_min = 0): any positive power accelerates the aircraft at every speed."""
    from dataclasses import replace

    no_drag = replace(cessna, aero=replace(cessna.aero, k=0.0, CD_min=0.0))
    with pytest.raises(NoSolutionError, match=r"at most 0 hp") as info:
        trim(no_drag, TrimSpec.level(throttle=100.0))
    assert "not enough" not in str(info.value)


def test_a_throttle_just_beyond_its_limit_shows_the_digits_that_say_so(cessna, steady_equations):
    """Issue 12: at 260.18 ft/s level flight needs a hair more than the 230 hp maximum. The warning used to
    read "throttle = 230 is outside ... [0, 230] hp"; it now shows digits that differ from the limit, and the
    unit after the value, so that the SI wording (kW) converts the value as well as the limits."""
    from scipy.optimize import fsolve

    from aerotool.output import units

    V = 260.18
    _, _, th = fsolve(lambda u: steady_equations(cessna, V, u[0], 0.0, u[1], u[2]), [0.0, 0.0, 200.0], xtol=1e-13)
    assert 230.0 < th < 230.1  # beyond the limit, by less than the old 4 significant digits could show
    (warning,) = [w for w in trim(cessna, TrimSpec.level(V_ft_s=V)).warnings if w.startswith("throttle")]
    m = re.fullmatch(r"throttle = ([0-9.]+) hp is outside the aircraft's limits \[([0-9.]+), ([0-9.]+)\] hp", warning)
    assert m is not None, warning
    value, hi = m.group(1), m.group(3)
    assert float(value) > float(hi) == 230.0 and value != hi
    assert abs(float(value) - th) <= 0.5 * 10.0 ** -len(value.partition(".")[2])  # th, rounded as shown
    units.use("si")
    try:
        si = units.words(warning)
    finally:
        units.use("imperial")
    m = re.fullmatch(r"throttle = ([0-9.]+) kW is outside the aircraft's limits \[0, ([0-9.]+)\] kW", si)
    assert m is not None, si
    assert float(m.group(1)) > float(m.group(2)), si  # still visibly beyond in kW
    assert float(m.group(2)) == pytest.approx(230.0 * 0.74569987, rel=1e-5)  # 1 hp = 0.74569987 kW


@pytest.mark.parametrize(("value", "limits", "decimals", "expected"), [
    (230.0197, (0.0, 230.0), None, ("230.02", "0", "230.00")),     # 4 significant digits would read 230
    (340.2, (0.0, 230.0), None, ("340.2", "0", "230")),            # far beyond: as before
    (16.0042, (-5.0, 16.0), 2, ("16.004", "-5", "16.000")),        # 2 decimals would read 16.00
    (-5.00004, (-5.0, 16.0), 2, ("-5.00004", "-5.00000", "16")),   # below the lower limit
    (21.82, (-5.0, 16.0), 2, ("21.82", "-5", "16")),
])
def test_a_value_outside_its_limits_is_shown_outside(value, limits, decimals, expected):
    from aerotool.core.trim import _outside

    assert _outside(value, limits, decimals) == expected


def test_a_close_pair_of_roots_is_polished_apart(transport, steady_equations):
    """Near the transport's speed of least thrust, the throttle of a 300 ft/s trim also holds a speed 0.002 ft/s
    away: Newton's method converges only linearly there, and polishing two steps past the tolerance left both
    roots 1e-5 off (300.0025 and 299.9994, found by hypothesis). Polishing on while the steps halve the residual
    resolves the pair: 300 ft/s comes back to 1e-9 and both roots satisfy (4.17) to rounding."""
    gamma = 0.1328125 * DEG
    p = trim(transport, TrimSpec(V_ft_s=300.0, gamma_rad=gamma)).solution
    back = trim(transport, TrimSpec(throttle=p.throttle, gamma_rad=gamma))
    speeds = sorted(q.V_ft_s for q in (back.solution, *back.other_solutions))
    assert len(speeds) == 2 and 0.0 < speeds[1] - speeds[0] < 0.01
    assert min(abs(s - 300.0) for s in speeds) < 1e-9 * 300.0
    for q in (back.solution, *back.other_solutions):
        assert max(abs(v) for v in steady_equations(transport, q.V_ft_s, q.alpha_rad, gamma, q.elevator_rad,
                                                     q.throttle)) < 1e-9
    rows = trim_many(transport, TrimSpec(throttle=p.throttle, gamma_rad=gamma))  # the batched solver alike
    assert min(abs(v - 300.0) for v in [rows.V_ft_s[0], *(q.V_ft_s for q in rows.other_solutions[0])]) < 3e-7

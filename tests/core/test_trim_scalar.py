"""The single-condition fast path of ``trim`` against the batched solver, and its pieces against the arrays.

:func:`aerotool.core.trim.trim` solves one condition in Python floats
(:mod:`aerotool.core.trim_scalar`); :func:`aerotool.core.trim.trim_many` solves the same
condition with the batched numpy solver. They must find the same roots (all of them), the
same preferred one, the same warnings and, without a trim, the same explanation. The
analytic Jacobian of the fast path is checked against the complex-step derivative of the
array equations, a different code path.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from aerotool.core.aero_table import AeroTable
from aerotool.core.aircraft import Aero, Aircraft
from aerotool.core.atmosphere import Atmosphere
from aerotool.core.dynamics import trim_residuals
from aerotool.core.errors import NoSolutionError
from aerotool.core.trim import solve_batch, trim, trim_many
from aerotool.core.trim_scalar import equations, solve_one
from aerotool.core.trim_spec import TrimSpec
from aerotool.model.loader import load_aircraft

DEG = math.pi / 180
NAMES = ("cessna182", "transport", "cessna182-stall")
FIELDS = ("V_ft_s", "alpha_rad", "gamma_rad", "theta_rad", "elevator_rad", "throttle", "thrust_lb", "CL", "CD",
          "L_over_D")


@pytest.fixture(scope="module")
def aircraft() -> dict[str, Aircraft]:
    return {name: load_aircraft(name) for name in NAMES}


def _random_spec(rng: np.random.Generator, power: bool) -> TrimSpec:
    """One question of each kind the trim takes: level flight at a throttle or speed, glides, climbs and
    descents, pull-ups, elevator fixed (with throttle, speed or path), speed with throttle."""
    exact = bool(rng.integers(0, 2))
    th = float(rng.uniform(0.0, 260.0)) if power else float(rng.uniform(0.0, 1.3))
    V = float(rng.uniform(40.0, 330.0)) if power else float(rng.uniform(150.0, 950.0))
    gamma = float(rng.uniform(-12.0, 10.0)) * DEG
    el = float(rng.uniform(-20.0, 8.0)) * DEG
    return [
        TrimSpec.level(throttle=th, exact_moment=exact),
        TrimSpec.level(V_ft_s=V, exact_moment=exact),
        TrimSpec.glide(elevator_rad=el, exact_moment=exact),
        TrimSpec.glide(gamma_rad=gamma, exact_moment=exact),
        TrimSpec(V_ft_s=V, gamma_rad=gamma, exact_moment=exact),
        TrimSpec(throttle=th, gamma_rad=gamma, exact_moment=exact),
        TrimSpec(V_ft_s=V, gamma_rad=0.0, load_factor=float(rng.uniform(0.5, 4.0)), exact_moment=exact),
        TrimSpec(elevator_rad=el, throttle=th, exact_moment=exact),
        TrimSpec(V_ft_s=V, elevator_rad=el, exact_moment=exact),
        TrimSpec(gamma_rad=gamma, elevator_rad=el, exact_moment=exact),
        TrimSpec(V_ft_s=V, throttle=th, exact_moment=exact),
    ][int(rng.integers(0, 11))]


def _same_as_batched(ac: Aircraft, spec: TrimSpec, h_ft: float = 0.0) -> int:
    """trim() of one condition against the batched solver's row for it; the number of roots found."""
    rows = trim_many(ac, spec, h_ft=h_ft)
    try:
        single = trim(ac, spec, h_ft)
    except NoSolutionError as exc:
        assert not rows.solved[0], (spec, str(exc))
        assert str(exc) == rows.reason[0]
        return 0
    assert rows.solved[0], (spec, rows.reason[0])
    fast = [single.solution, *single.other_solutions]
    first = rows.point(0)
    assert first is not None
    batched = [first, *rows.other_solutions[0]]
    assert len(fast) == len(batched) == rows.n_solutions[0], spec
    for p, q in zip(fast, batched):
        for name in FIELDS:
            a, b = getattr(p, name), getattr(q, name)
            assert a == pytest.approx(b, rel=1e-12, abs=1e-12) or (math.isnan(a) and math.isnan(b)), (spec, name)
        assert max(abs(v) for v in p.residual) <= 1e-9 * max(ac.weight_lb, 1.0) * ac.chord_ft
    assert single.warnings == rows.warnings[0]
    assert single.kind == rows.kind[0]
    # a table's local neutral point runs off near CL_max (dCL/dalpha -> 0): relative there
    assert single.static_margin == pytest.approx(float(rows.static_margin[0]), rel=1e-9, abs=1e-12)
    if spec.load_factor != 1.0:  # elevator per g: the batched level trim at the pull-up's speed
        level = solve_batch(ac, TrimSpec.level(V_ft_s=single.solution.V_ft_s, exact_moment=spec.exact_moment),
                            h_ft=h_ft)
        expected = (single.solution.elevator_rad - level.elevator_rad[0]) / (spec.load_factor - 1.0)
        assert single.elevator_per_g_rad == pytest.approx(float(expected), rel=1e-10, abs=1e-13)
    return len(fast)


def test_random_conditions_find_the_batched_roots(aircraft):
    """Many random conditions of every kind on the three bundled aircraft, cg moved, sea level and ISA heights."""
    rng = np.random.default_rng(20240611)
    found = {0: 0, 1: 0, 2: 0}
    for i in range(330):
        name = NAMES[i % 3]
        ac = aircraft[name].with_cm(float(rng.uniform(-0.45, 0.15) if name == "transport" else rng.uniform(-0.3, 0.3)))
        h_ft = 0.0
        if rng.integers(0, 3) == 0:
            ac, h_ft = ac.with_atmosphere(Atmosphere("isa")), float(rng.uniform(0.0, 15000.0))
        n = _same_as_batched(ac, _random_spec(rng, name != "transport"), h_ft)
        found[min(n, 2)] += 1
    # the sample holds failures, single roots and several roots alike
    assert min(found.values()) >= 20, found


def _threshold(roots, lo: float, hi: float) -> float:
    """Where the number of roots of a level-flight question jumps from 0 (at `lo`) to 2 (at `hi`), by bisection."""
    assert roots(lo) == 0 and roots(hi) == 2
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if roots(mid) == 2 else (mid, hi)
    return hi


@pytest.fixture(scope="module")
def merging_speed(aircraft) -> float:
    """The level-flight speed at which the two roots either side of CL_max meet (by bisection on the root count)."""
    stall = aircraft["cessna182-stall"]
    return _threshold(lambda V: solve_one(stall, TrimSpec.level(V_ft_s=V)).n_solutions, 80.0, 95.0)


@pytest.mark.parametrize("relative", [1e-2, 1e-4, 1e-6, 1e-8])
def test_near_double_roots_near_the_stall(aircraft, merging_speed, relative):
    """Just above the speed where the two level-flight roots near CL_max merge: both paths find both."""
    stall = aircraft["cessna182-stall"]
    V = merging_speed * (1.0 + relative)
    assert _same_as_batched(stall, TrimSpec.level(V_ft_s=V)) == 2
    r = trim(stall, TrimSpec.level(V_ft_s=V))
    a, b = r.solution.alpha_rad, r.other_solutions[0].alpha_rad
    assert 14 * DEG < a < b < 18 * DEG  # a close pair, around the alpha of CL_max (about 16 deg)


def test_near_double_roots_at_a_given_throttle(aircraft):
    """Just above the least power level flight needs on the stalling wing: the fast and slow roots close in."""
    stall = aircraft["cessna182-stall"]
    P_min = _threshold(lambda P: solve_one(stall, TrimSpec.level(throttle=P)).n_solutions, 20.0, 150.0)
    # closer still, the pair is ill-conditioned: each solver's roots are good only to ~1e-16 / sqrt(factor - 1)
    for factor in (1.0 + 1e-7, 1.0 + 1e-5, 1.0 + 1e-3, 1.1):
        assert _same_as_batched(stall, TrimSpec.level(throttle=P_min * factor)) == 2
    assert _same_as_batched(stall, TrimSpec.level(throttle=P_min * (1.0 - 1e-6))) == 0


def _polar_table(ac: Aircraft) -> Aircraft:
    """The stalling wing without its CD column: the drag polar on the tabulated CL."""
    t = ac.aero.table
    assert t is not None
    a = ac.aero
    aero = Aero.from_table(AeroTable(t.alpha_rad, t.CL, t.CM), CD_min=0.0223, k=0.0554, CL_elevator=a.CL_elevator,
                           CL_alphadot=a.CL_alphadot, CL_q=a.CL_q, CM_elevator=a.CM_elevator,
                           CM_alphadot=a.CM_alphadot, CM_q=a.CM_q)
    return replace(ac, aero=aero)


def _variants(aircraft: dict[str, Aircraft]) -> list[Aircraft]:
    """Every branch of the equations: power and thrust models, thrust angle and arm, tables with and without
    CD, a cg off the zero-alpha line."""
    c, t, s = aircraft["cessna182"], aircraft["transport"], aircraft["cessna182-stall"]
    tilted = replace(c, propulsion=replace(c.propulsion, thrust_angle_rad=3 * DEG, thrust_moment_arm_ft=0.4))
    return [c.with_cm(0.1, 0.05), t.with_cm(-0.25, -0.1), tilted, s.with_cm(-0.05, 0.03), _polar_table(s)]


@pytest.mark.parametrize("exact", [False, True])
@pytest.mark.parametrize("load_factor", [1.0, 2.5])
def test_jacobian_is_the_complex_step_derivative_of_the_array_equations(aircraft, exact, load_factor):
    rng = np.random.default_rng(7)
    rho = 2.2e-3
    for ac in _variants(aircraft):
        power = ac.propulsion.model == "power"
        for unknowns in [("V", "elevator"), ("elevator", "throttle"), ("gamma", "elevator"), ("V", "gamma"),
                         ("V", "throttle"), ("gamma", "throttle")]:
            if load_factor != 1.0 and "gamma" in unknowns:
                continue  # a pull-up fixes gamma = 0
            given = {"V_ft_s": 180.0 if power else 500.0, "gamma_rad": 0.0 if load_factor != 1.0 else 0.03,
                     "elevator_rad": -0.04, "throttle": 90.0 if power else 0.4}
            names = {"V": "V_ft_s", "gamma": "gamma_rad", "elevator": "elevator_rad", "throttle": "throttle"}
            for name in unknowns:
                given[names[name]] = None  # type: ignore[assignment]
            spec = TrimSpec(**given, exact_moment=exact, load_factor=load_factor)  # type: ignore[arg-type]
            f = equations(ac, spec, rho, ac.x_cm)
            for _ in range(4):
                u = np.array([rng.uniform(-0.1, 0.3), *(_sample(rng, name, power) for name in unknowns)])
                r, J = f(*u)
                expected_r, expected_J = _complex_step(ac, spec, u, rho)
                scale = np.array([1.0, 1.0, ac.chord_ft]) * ac.weight_lb
                assert np.abs(np.array(r) - expected_r).max() <= 1e-12 * ac.weight_lb * ac.chord_ft
                J = np.array(J).reshape(3, 3)
                assert np.allclose(J / scale[:, None], expected_J / scale[:, None], rtol=1e-10, atol=1e-12), (
                    ac.name, spec, J, expected_J)


def _sample(rng: np.random.Generator, name: str, power: bool) -> float:
    return {"V": rng.uniform(100.0, 300.0) if power else rng.uniform(300.0, 800.0), "gamma": rng.uniform(-0.2, 0.2),
            "elevator": rng.uniform(-0.3, 0.1), "throttle": rng.uniform(10.0, 200.0) if power else
            rng.uniform(0.05, 1.0)}[name]


def _complex_step(ac: Aircraft, spec: TrimSpec, u: np.ndarray, rho: float) -> tuple[np.ndarray, np.ndarray]:
    """(4.17) from the array code and its Jacobian by complex step, h = 1e-30."""
    h = 1e-30

    def residual(v: np.ndarray) -> np.ndarray:
        values = dict(spec.fixed)
        values.update(zip(("alpha", *spec.unknowns), v))
        return np.array(trim_residuals(ac, values["V"], values["alpha"], values["gamma"], values["elevator"],
                                       values["throttle"], rho, spec.exact_moment, load_factor=spec.load_factor))

    columns = [residual(u + 1j * h * e).imag / h for e in np.eye(3)]
    return residual(u.astype(complex)).real, np.column_stack(columns)


def test_outside_the_table_is_no_number(aircraft):
    """As the array code, the tabulated wing has no data beyond its alpha range: NaN, not an extrapolation."""
    stall = aircraft["cessna182-stall"]
    f = equations(stall, TrimSpec.level(throttle=100.0), 2.377e-3, 0.0)
    r, _ = f(30 * DEG, 150.0, 0.0)
    assert all(math.isnan(v) for v in r)
    r, _ = f(20 * DEG, 150.0, 0.0)
    assert all(math.isfinite(v) for v in r)


def test_arithmetic_faults_are_refused_points(aircraft):
    """A speed of zero divides by zero in floats: the point reads NaN (refused), as numpy's inf/NaN would be."""
    f = equations(aircraft["cessna182"], TrimSpec.level(throttle=100.0), 2.377e-3, 0.0)
    r, J = f(0.05, 0.0, 0.0)
    assert all(math.isnan(v) for v in (*r, *J))


def test_a_spec_of_integers_gives_a_point_of_floats(aircraft):
    """TrimSpec(throttle=100, gamma_rad=0) holds ints: the point has floats, as the batched rows do."""
    p = trim(aircraft["cessna182"], TrimSpec(throttle=100, gamma_rad=0)).solution
    assert all(type(getattr(p, name)) is float for name in (*FIELDS, "q_rad_s"))
    assert all(type(v) is float for v in p.residual)

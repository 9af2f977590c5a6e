"""``trim_many``: many conditions solved together give, row by row, exactly what ``trim`` gives.

Each row is checked against the single-condition :func:`trim` (solution, warnings, other
solutions, or the NoSolutionError text), and independently against the equations (4.17)
written out here.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from aerotool.core.errors import NoSolutionError, ParameterError
from aerotool.core.trim import TrimRows, trim, trim_many
from aerotool.core.trim_spec import TrimSpec
from aerotool.model.loader import load_aircraft


@pytest.fixture(scope="module")
def cessna():
    return load_aircraft("cessna182")


@pytest.fixture(scope="module")
def transport():
    return load_aircraft("transport")


def equations_417(ac, V, alpha, gamma, el, P, rho, x_cm):
    """(4.17) for the Cessna's power model, written out: along, normal (lb), moment about the cm (lb ft)."""
    a = ac.aero
    qS = 0.5 * rho * V**2 * ac.wing_area_ft2
    CL = a.CL0 + a.CL_alpha * alpha + a.CL_elevator * el
    CD = a.CD_min + a.k * (CL - a.CL_at_CD_min) ** 2
    T = ac.propulsion.efficiency * 550.0 * P / V
    CM = a.CM0 + a.CM_alpha * alpha + a.CM_elevator * el - CL * x_cm
    W = ac.weight_lb
    return (T * np.cos(alpha) - qS * CD - W * np.sin(gamma), qS * CL + T * np.sin(alpha) - W * np.cos(gamma),
            qS * ac.chord_ft * CM)


def same_as_single(ac, rows: TrimRows, h_ft: float = 0.0) -> None:
    """Every row against trim() of its own condition."""
    for i in range(len(rows)):
        spec = rows.spec_of(i)
        one = ac.with_cm(float(rows.x_cm[i]))
        try:
            single = trim(one, spec, h_ft)
        except NoSolutionError as exc:
            assert not rows.solved[i]
            assert rows.reason[i] == str(exc)
            assert rows.point(i) is None
            continue
        assert rows.solved[i] and rows.reason[i] is None
        p, q = rows.point(i), single.solution
        assert p is not None
        for name in ("V_ft_s", "alpha_rad", "gamma_rad", "theta_rad", "elevator_rad", "throttle", "thrust_lb", "CL",
                     "CD", "L_over_D"):
            assert getattr(p, name) == pytest.approx(getattr(q, name), rel=1e-10, abs=1e-12), name
        assert rows.kind[i] == single.kind
        assert rows.warnings[i] == single.warnings
        assert len(rows.other_solutions[i]) == len(single.other_solutions)
        for a, b in zip(rows.other_solutions[i], single.other_solutions):
            assert a.alpha_rad == pytest.approx(b.alpha_rad, rel=1e-10, abs=1e-12)
        assert rows.static_margin[i] == pytest.approx(single.static_margin, rel=1e-12)


def test_speed_range_row_by_row(cessna):
    V = np.arange(60.0, 320.0, 20.0)
    rows = trim_many(cessna, TrimSpec.level(V_ft_s=150.0), {"V_ft_s": V})
    assert len(rows) == V.size and rows.solved.all()
    assert rows.V_ft_s == pytest.approx(V)
    same_as_single(cessna, rows)
    along, normal, moment = equations_417(cessna, rows.V_ft_s, rows.alpha_rad, rows.gamma_rad, rows.elevator_rad,
                                          rows.throttle, 2.377e-3, 0.0)
    assert np.abs(along).max() < 1e-8 and np.abs(normal).max() < 1e-8 and np.abs(moment).max() < 1e-8


def test_throttle_range_with_rows_that_have_no_trim(cessna):
    th = np.array([0.0, 20.0, 50.0, 65.0, 100.0, 200.0])
    rows = trim_many(cessna, TrimSpec.level(throttle=100.0), {"throttle": th})
    assert rows.solved.tolist() == [False, False, False, True, True, True]
    assert "at least" in (rows.reason[1] or "")
    assert rows.kind[0] == "glide" and rows.kind[4] == "level flight"
    assert math.isnan(rows.alpha_rad[0]) and rows.throttle[0] == 0.0  # given values stay
    same_as_single(cessna, rows)
    assert any(len(o) > 0 for o in rows.other_solutions)  # the slow branch of level flight


def test_x_cm_and_gamma_per_condition(transport):
    x = np.array([-0.3, -0.25, 0.0, 0.1])
    g = np.radians([-2.0, 0.0, 2.0, 3.0])
    rows = trim_many(transport, TrimSpec(throttle=0.3, gamma_rad=0.0), {"gamma_rad": g}, x_cm=x)
    assert rows.x_cm == pytest.approx(x)
    assert [rows.kind[i] for i in range(4)] == ["descent", "level flight", "climb", "climb"]
    same_as_single(transport, rows)


def test_height(cessna):
    from aerotool.core.atmosphere import Atmosphere

    isa = cessna.with_atmosphere(Atmosphere("isa"))
    rows = trim_many(isa, TrimSpec.level(V_ft_s=200.0), {"V_ft_s": [180.0, 200.0]}, h_ft=8000.0)
    assert rows.rho_slug_ft3 == pytest.approx(float(isa.atmosphere.density(8000.0)))
    same_as_single(isa, rows, 8000.0)


def test_many_chunks_and_progress(cessna):
    V = np.linspace(90.0, 250.0, 4500)  # three chunks
    calls = []
    rows = trim_many(cessna, TrimSpec.level(V_ft_s=150.0), {"V_ft_s": V}, progress=lambda d, t: calls.append((d, t)),
                     workers=1)
    assert calls[-1] == (4500, 4500) and len(calls) == 3
    assert rows.solved.all()
    for i in (0, 2222, 4499):
        single = trim(cessna, TrimSpec.level(V_ft_s=float(V[i])))
        assert rows.elevator_rad[i] == pytest.approx(single.solution.elevator_rad, rel=1e-10)


@pytest.mark.parametrize(("chunk", "workers"), [(2000, 2), (700, 3), (5000, 1)])
def test_threads_and_chunks_give_the_same_numbers(cessna, transport, monkeypatch, chunk, workers):
    """Chunks of other sizes, solved in threads: every array equal bit for bit to one whole batch's, every
    text equal (4100 conditions: one batch, or 4, 6 or 1 chunks)."""
    import aerotool.core.trim as core_trim

    V = np.linspace(60.0, 330.0, 4100)  # with a slow branch, rows without a trim and warnings
    for ac in (cessna, transport):
        spec = TrimSpec.level(V_ft_s=150.0)
        monkeypatch.setattr(core_trim, "CHUNK", 5000)
        one = trim_many(ac, spec, {"V_ft_s": V}, workers=1)
        monkeypatch.setattr(core_trim, "CHUNK", chunk)
        calls: list[int] = []
        many = trim_many(ac, spec, {"V_ft_s": V}, workers=workers, progress=lambda d, t, seen=calls: seen.append(d))
        assert calls == sorted(calls) and calls[-1] == V.size
        for name in ("V_ft_s", "alpha_rad", "elevator_rad", "throttle", "thrust_lb", "CL", "CD", "residual",
                     "static_margin", "n_solutions", "solved"):
            np.testing.assert_array_equal(getattr(many, name), getattr(one, name), err_msg=name)
        assert many.reason == one.reason and many.warnings == one.warnings and many.kind == one.kind
        assert [len(o) for o in many.other_solutions] == [len(o) for o in one.other_solutions]
    assert not one.solved.all() and any(one.warnings)  # the comparison covered both


def test_workers_below_one(cessna):
    with pytest.raises(ParameterError) as info:
        trim_many(cessna, TrimSpec.level(V_ft_s=150.0), {"V_ft_s": [100.0, 120.0]}, workers=0)
    assert info.value.parameter == "workers"


@pytest.mark.parametrize(("varying", "parameter"), [
    ({"throttle": [1.0]}, "varying"),                 # not fixed by the spec
    ({"V_ft_s": [100.0, -1.0]}, "V_ft_s"),
    ({"V_ft_s": [100.0, float("nan")]}, "V_ft_s"),
    ({"gamma_rad": [0.0, 0.1, 0.2], "V_ft_s": [100.0, 120.0]}, "varying"),
])
def test_bad_conditions_name_the_parameter(cessna, varying, parameter):
    with pytest.raises(ParameterError) as info:
        trim_many(cessna, TrimSpec(V_ft_s=150.0, gamma_rad=0.0), varying)
    assert info.value.parameter == parameter


"""Batched flights against single flights, and the pure-Python DOP853 against scipy's.

The reference of a batched flight is :func:`aerotool.core.simulate.simulate` of that flight
alone (a different code path: scalar derivative, Python-float stepper); the reference of the
pure-Python stepper is scipy's ``solve_ivp``/``DOP853`` on the same problem.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import DOP853, solve_ivp

import aerotool.core.simulate as sim
from aerotool.core.batch_flight import simulate_batch
from aerotool.core.errors import InputError, NoSolutionError, SimulationError
from aerotool.core.inputs import ControlInputs, Schedule, Signal
from aerotool.core.integration import Dop853, Work, integrate
from aerotool.core.simulate import StateStart, TrimStart, simulate
from aerotool.core.trajectory import Trajectory
from aerotool.core.trim_spec import TrimSpec
from aerotool.core.turbulence import Turbulence
from aerotool.core.wind import Gust, Wind
from aerotool.model.loader import load_aircraft

RAD = math.pi / 180.0


def _close(batch: Trajectory, single: Trajectory, rel: float = 1e-9) -> None:
    """Every state at every sample within `rel` of the state's scale over the flight (max |x|, or 1 ft, 1e-3 rad)."""
    assert np.array_equal(batch.t_s, single.t_s)
    floor = np.array([1.0, 1e-3, 1e-3, 1e-3, 1.0, 1.0])
    scale = np.maximum(np.abs(single.state).max(axis=0), floor)
    err = np.abs(batch.state - single.state) / scale
    assert err.max() < rel, err.max(axis=0)


def test_batched_flights_are_the_single_flights() -> None:
    ac = load_aircraft("cessna182")
    xs = [0.0, 0.05, 0.1]
    starts = [TrimStart(TrimSpec.level(throttle=th), 5000.0, (0.0, da * RAD, 0.0, 0.0, 0.0, 0.0))
              for th in (100.0, 150.0) for da in (1.0, -2.0)]
    inputs = [ControlInputs(elevator=(Signal("doublet", a * RAD, 2.0, 1.0),)) for a in (0.5, -1.0)]
    cases = [(s, i, x) for s in starts for i in inputs for x in xs][::3]
    out = simulate_batch(ac, [c[0] for c in cases], [c[1] for c in cases], [c[2] for c in cases], duration_s=30.0,
                         dt_s=0.05)
    for (start, signals, x), batch in zip(cases, out, strict=True):
        single = simulate(ac.with_cm(x, None), start, signals, duration_s=30.0, dt_s=0.05)
        assert isinstance(batch, Trajectory)
        _close(batch, single)
        assert batch.trim is not None and single.trim is not None
        assert batch.trim.solution.elevator_rad == pytest.approx(single.trim.solution.elevator_rad, rel=1e-12)
        assert batch.x_cm == x and batch.static_margin == pytest.approx(single.static_margin, rel=1e-12)


def test_a_flight_stopped_by_the_ground_leaves_the_others_flying() -> None:
    ac = load_aircraft("cessna182")
    glide = TrimSpec.glide(elevator_rad=0.0)
    kick = (0.0, 1.0 * RAD, 0.0, 0.0, 0.0, 0.0)
    starts = [TrimStart(glide, 300.0, kick), TrimStart(glide, 5000.0, kick),
              StateStart((180.0, 0.02, 0.02, 0.0, 0.0, 4000.0), 0.0, 100.0)]
    out = simulate_batch(ac, starts, duration_s=40.0, dt_s=0.1)
    singles = [simulate(ac, s, duration_s=40.0, dt_s=0.1) for s in starts]
    ground = singles[0].stopped
    assert ground is not None and ground.kind == "ground"
    stopped = out[0]
    assert isinstance(stopped, Trajectory) and stopped.stopped is not None
    assert stopped.stopped.kind == "ground"
    assert stopped.stopped.t_s == pytest.approx(ground.t_s, rel=1e-9)
    assert stopped.t_s[-1] < 40.0 and stopped.state[-1, 5] == 0.0
    for batch, single in zip(out, singles, strict=True):
        assert isinstance(batch, Trajectory)
        assert batch.t_s.size == single.t_s.size
        np.testing.assert_allclose(batch.t_s, single.t_s, rtol=1e-9, atol=0)
        floor = np.array([1.0, 1e-3, 1e-3, 1e-3, 1.0, 1.0])
        scale = np.maximum(np.abs(single.state).max(axis=0), floor)
        assert (np.abs(batch.state - single.state) / scale).max() < 1e-9
    assert out[1].stopped is None and out[1].t_s[-1] == 40.0  # type: ignore[union-attr]


def test_a_flight_without_trim_is_reported_and_the_others_fly() -> None:
    ac = load_aircraft("cessna182")
    starts = [TrimStart(TrimSpec.level(throttle=100.0), 5000.0), TrimStart(TrimSpec.level(V_ft_s=20.0), 5000.0)]
    out = simulate_batch(ac, starts, duration_s=5.0)
    assert isinstance(out[0], Trajectory)
    assert isinstance(out[1], NoSolutionError)
    with pytest.raises(NoSolutionError, match=str(out[1])[:20]):
        simulate(ac, starts[1], duration_s=5.0)


def test_the_python_stepper_matches_scipy_on_600_s_of_flight() -> None:
    """The pure-Python DOP853 against scipy's DOP853 (the integrator used before) on 600 s with a step input:
    final states within 1e-7 of each state's scale (the two differ in rounding, hence in their step sequences)."""
    ac = load_aircraft("cessna182")
    start = TrimStart(TrimSpec.level(throttle=100.0), 5000.0)
    inputs = ControlInputs(elevator=(Signal("step", -0.2 * RAD, 2.0),))
    ours = simulate(ac, start, inputs, duration_s=600.0)
    real = sim.integrate

    def with_scipy(*args, **kwargs):  # type: ignore[no-untyped-def]
        kwargs["floats"] = False
        return real(*args, **kwargs)

    try:
        sim.integrate = with_scipy  # type: ignore[assignment]
        theirs = simulate(ac, start, inputs, duration_s=600.0)
    finally:
        sim.integrate = real  # type: ignore[assignment]
    floor = np.array([1.0, 1e-3, 1e-3, 1e-3, 1.0, 1.0])
    scale = np.maximum(np.abs(theirs.state).max(axis=0), floor)
    assert (np.abs(ours.state[-1] - theirs.state[-1]) / scale).max() < 1e-7
    assert abs(ours.n_evaluations - theirs.n_evaluations) < 0.02 * theirs.n_evaluations


def test_the_python_stepper_is_scipys_algorithm() -> None:
    """y'' = -4 y: the same steps as scipy's DOP853 (to rounding), the samples and the events of solve_ivp."""
    def f(t: float, y: list[float]) -> tuple[float, float]:
        return (y[1], -4.0 * y[0])

    ours = Dop853(f, 0.0, [1.0, 0.0], 3.0, 1e-9, (1e-12, 1e-12))
    while ours.status == "running":
        ours.step()
    t_eval = np.linspace(0.0, 3.0, 31)
    ref = solve_ivp(f, (0.0, 3.0), [1.0, 0.0], method="DOP853", t_eval=t_eval, rtol=1e-9, atol=1e-12)
    theirs = DOP853(f, 0.0, np.array([1.0, 0.0]), 3.0, rtol=1e-9, atol=(1e-12, 1e-12))
    while theirs.status == "running":
        theirs.step()
    assert ours.nfev == theirs.nfev and ours.t == theirs.t == 3.0
    assert np.max(np.abs(np.array(ours.y) - theirs.y)) < 1e-11  # the same steps; sums in another order
    assert ours.y == pytest.approx([math.cos(6.0), -2 * math.sin(6.0)], abs=1e-8)
    seg = integrate(lambda t, y: (y[1], -4.0 * y[0]), (0.0, 3.0), np.array([1.0, 0.0]), t_eval,
                    [sim.Crossing(lambda t, y: float(y[0]), terminal=False, direction=0)], (1e-12, 1e-12), Work(3.0),
                    floats=True)
    assert np.max(np.abs(seg.y - ref.y)) < 1e-9  # rounding moves the steps by ~1e-10, the samples by as much
    assert seg.t_events[0] == pytest.approx([math.pi / 4, 3 * math.pi / 4], abs=1e-9)


# --------------------------------------------------------------------------- wind, turbulence, schedules, failures

def test_batched_flights_through_wind_shear_and_gusts_are_the_single_flights() -> None:
    """Each flight meets the wind as its single run does: a gust given as a length lasts as long as that flight
    takes to fly it (its own starting airspeed), the shear is counted from its own starting height."""
    ac = load_aircraft("cessna182")
    starts = [TrimStart(TrimSpec.level(throttle=th), h, (0.0, 0.5 * RAD, 0.0, 0.0, 0.0, 0.0))
              for th, h in ((90.0, 3000.0), (130.0, 3500.0), (170.0, 4000.0))]
    xs = [0.0, 0.05, 0.1]
    wind = Wind(headwind_ft_s=25.0, up_ft_s=-3.0, shear_1_s=0.002,
                gusts=(Gust("w", 15.0, 3.0, length_ft=400.0), Gust("u", -10.0, 8.0, duration_s=2.5)))
    out = simulate_batch(ac, starts, None, xs, duration_s=20.0, dt_s=0.05, wind=wind)
    durations = []
    for start, x, batch in zip(starts, xs, out, strict=True):
        single = simulate(ac.with_cm(x, None), start, duration_s=20.0, dt_s=0.05, wind=wind)
        assert isinstance(batch, Trajectory) and batch.wind is not None and single.wind is not None
        _close(batch, single)
        assert batch.wind.h_ref_ft == single.wind.h_ref_ft == start.h_ft
        gust = batch.wind.gusts[0]
        assert gust.duration_s == single.wind.gusts[0].duration_s == pytest.approx(400.0 / batch.state[0, 0])
        durations.append(gust.duration_s)
        for name in ("V_ground_ft_s", "headwind_ft_s", "up_ft_s", "u_gust_ft_s", "w_gust_ft_s", "nz"):
            np.testing.assert_allclose(getattr(batch, name), getattr(single, name), rtol=1e-9, atol=1e-9)
    assert len(set(durations)) == 3  # three airspeeds, three gust durations


@pytest.mark.parametrize("seed", [None, 7])
def test_a_turbulent_batch_flies_one_seed_and_each_flight_is_the_single_flight(seed: int | None) -> None:
    ac = load_aircraft("cessna182")
    starts = [TrimStart(TrimSpec.level(throttle=th), 3000.0) for th in (100.0, 150.0)]
    out = simulate_batch(ac, starts, None, [0.0, 0.1], duration_s=20.0, dt_s=0.05,
                         wind=Wind(turbulence=Turbulence("moderate", seed=seed)))
    seeds = {tr.wind.turbulence.seed for tr in out}  # type: ignore[union-attr]
    assert len(seeds) == 1 and (seed is None or seeds == {seed})
    used = Wind(turbulence=Turbulence("moderate", seed=seeds.pop()))
    for start, x, batch in zip(starts, (0.0, 0.1), out, strict=True):
        single = simulate(ac.with_cm(x, None), start, duration_s=20.0, dt_s=0.05, wind=used)
        assert isinstance(batch, Trajectory)
        _close(batch, single)
        assert batch.wind.turbulence.step_s == single.wind.turbulence.step_s  # type: ignore[union-attr]
        assert np.std(batch.w_gust_ft_s) > 1.0  # it is turbulent
    speeds = [tr.wind.turbulence.V_ft_s for tr in out]  # type: ignore[union-attr]
    assert speeds[0] != speeds[1]  # the same frozen field, flown at each flight's airspeed


def test_a_schedule_and_signals_are_flown_in_a_batch_as_in_a_single_flight() -> None:
    ac = load_aircraft("transport")
    sched = Schedule(np.array([0.0, 2.0, 2.0, 6.0, 12.0, 12.0, 30.0]),
                     elevator_rad=np.array([0.0, 0.0, -0.02, 0.01, 0.0, 0.015, 0.015]),
                     throttle=np.array([0.3, 0.3, 0.3, 0.36, 0.36, 0.24, 0.24]))
    starts = [TrimStart(TrimSpec.level(throttle=th), 3000.0) for th in (0.25, 0.3, 0.35)]
    inputs = [ControlInputs(elevator=(Signal("doublet", a * RAD, 1.0, 0.5),), throttle=(Signal("step", 0.03, 20.0),),
                            schedule=sched) for a in (0.5, -1.0, 2.0)]
    out = simulate_batch(ac, starts, inputs, [0.0, -0.1, 0.05], duration_s=25.0, dt_s=0.05)
    for start, signals, x, batch in zip(starts, inputs, (0.0, -0.1, 0.05), out, strict=True):
        single = simulate(ac.with_cm(x, None), start, signals, duration_s=25.0, dt_s=0.05)
        assert isinstance(batch, Trajectory)
        _close(batch, single)
        np.testing.assert_array_equal(batch.elevator_rad, single.elevator_rad)
        np.testing.assert_array_equal(batch.throttle, single.throttle)
    assert out[0].throttle[np.searchsorted(out[0].t_s, 13.0)] == pytest.approx(0.24)  # type: ignore[union-attr]


def test_failed_flights_keep_their_reasons_and_the_others_fly() -> None:
    """No trim, a start outside the model and a run past the work bound each fail alone, with the single run's
    reason; the calm flight beside them is its single flight."""
    ac = load_aircraft("cessna182")
    calm = TrimStart(TrimSpec.level(throttle=100.0), 5000.0)
    busy = ControlInputs(elevator=tuple(Signal("pulse", (-1) ** k * 2 * RAD, 0.5 * k, 0.25) for k in range(60)))
    starts = [calm, TrimStart(TrimSpec.level(V_ft_s=20.0), 5000.0), StateStart((3.0, 0.0, 0.0, 0.0, 0.0, 100.0)),
              calm]
    doublet = ControlInputs(elevator=(Signal("doublet", 2 * RAD, 2.0, 1.0),))
    out = simulate_batch(ac, starts, [doublet, ControlInputs(), ControlInputs(), busy], duration_s=30.0,
                         max_evaluations=2500)
    assert isinstance(out[0], Trajectory) and out[0].stopped is None
    _close(out[0], simulate(ac, calm, doublet, duration_s=30.0, max_evaluations=2500))
    assert isinstance(out[1], NoSolutionError)
    assert isinstance(out[2], InputError) and "must be above 5 ft/s" in str(out[2])
    with pytest.raises(InputError, match="must be above 5 ft/s"):
        simulate(ac, starts[2], duration_s=30.0)
    assert isinstance(out[3], SimulationError) and str(out[3]).startswith("work bound: ")
    with pytest.raises(SimulationError, match=r"^work bound: "):
        simulate(ac, calm, busy, duration_s=30.0, max_evaluations=2500)

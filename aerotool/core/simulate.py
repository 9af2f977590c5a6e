"""Integrating the longitudinal equations in time: free flight and the pivoted weathercock.

Free flight integrates (4.16) with the navigation equations (4.15) in the states
V, alpha, theta, q, p, h (the alpha-dot lift term solved, see
:func:`aerotool.core.dynamics.state_derivative`), from a trim or an explicit state, with
control inputs (:mod:`aerotool.core.inputs`). The integrator is scipy's adaptive
8th-order Runge-Kutta (DOP853) with a tight relative tolerance and absolute tolerances
per state; it is restarted at every input discontinuity rather than stepping across it.
It stops, and says so, at ground contact (h = 0) or where the state leaves the model
(V below :data:`V_MIN_FT_S`, |alpha| above :data:`ALPHA_MAX_RAD`, above the ISA model's
ceiling). A solver failure or a non-finite state raises :class:`SimulationError`.

The weathercock (3.36) is integrated for several pivot positions at once (one vector
state), and each case is classified against the linear prediction: oscillation about
alpha_e when O is ahead of the aerodynamic centre, divergence behind it, neutral at it.

scipy is imported inside the functions, so importing this module stays cheap.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from aerotool.core import aero as ae
from aerotool.core.aircraft import Aircraft
from aerotool.core.dynamics import flight_forces, pivot_derivative, scalar_state_derivative, state_derivative
from aerotool.core.errors import InputError, SimulationError
from aerotool.core.inputs import ControlInputs
from aerotool.core.trim import TrimResult, trim
from aerotool.core.trim_spec import TrimSpec

DEG = math.pi / 180.0

METHOD = "DOP853"
"""scipy.integrate.solve_ivp method: explicit Runge-Kutta of order 8 with dense output."""
RTOL = 1e-9
ATOL = (1e-8, 1e-11, 1e-11, 1e-11, 1e-6, 1e-7)
"""Absolute tolerances: V (ft/s), alpha, theta (rad), q (rad/s), p, h (ft)."""

V_MIN_FT_S = 5.0
"""Below this airspeed the model (thrust ~ 1/V, rates scaled by cbar/2V) is meaningless."""
ALPHA_MAX_RAD = 60.0 * DEG
"""|alpha| beyond this is far outside any linear aerodynamic model: the run stops."""
ISA_CEILING_FT = 65617.0
"""Top of the ISA model used (20 km)."""
PIVOT_ALPHA_STOP_RAD = 90.0 * DEG
"""A pivot whose |alpha| reaches this has diverged: its integration stops there."""
NEUTRAL_TOL_CBAR = 1e-3
"""A pivot within this distance of the aerodynamic centre (fraction of cbar) is neutral."""
MAX_SAMPLES = 5_000_000
MAX_PIVOTS = 100

Progress = Callable[[float], None]
"""Called with the fraction of the run done (0..1); the CLI draws it, the core never prints."""

STATE_KEYS = ("V", "alpha", "theta", "q", "p", "h")


@dataclass(frozen=True)
class TrimStart:
    """Start at the trim `spec` at height `h_ft`, plus `perturbation` (state units, rad).

    Attributes
    ----------
    spec : TrimSpec
    h_ft : float
    perturbation : tuple of 6 float
        Added to the trimmed (V, alpha, theta, q, p, h). Perturbing alpha alone keeps theta,
        so gamma changes by the opposite amount (a vertical gust).
    """

    spec: TrimSpec
    h_ft: float
    perturbation: tuple[float, float, float, float, float, float] = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


@dataclass(frozen=True)
class StateStart:
    """Start at an explicit state with fixed base controls.

    Attributes
    ----------
    state : tuple of 6 float
        V (ft/s), alpha (rad), theta (rad), q (rad/s), p (ft), h (ft).
    elevator_rad, throttle : float
        Controls before any input acts.
    perturbation : tuple of 6 float
        Added to `state`.
    """

    state: tuple[float, float, float, float, float, float]
    elevator_rad: float = 0.0
    throttle: float = 0.0
    perturbation: tuple[float, float, float, float, float, float] = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Event:
    """Something that happened during a run.

    Attributes
    ----------
    kind : str
        ``ground`` (h = 0), ``speed`` (V below the model's minimum), ``alpha`` (|alpha| too
        large), ``ceiling`` (above the ISA model), ``pivot_alpha`` (a pivot diverged).
    t_s : float
    state : tuple of float
        The state at the event (free flight: the six states; pivot: alpha, alpha').
    message : str
        Plain words, with the time.
    x_cm : float or None
        The pivot position concerned (pivot runs).
    """

    kind: str
    t_s: float
    state: tuple[float, ...]
    message: str
    x_cm: float | None = None

    @property
    def left_model(self) -> bool:
        """True if the run stopped because the state left the model's validity."""
        return self.kind in ("speed", "alpha", "ceiling", "pivot_alpha")


@dataclass(frozen=True, eq=False)
class Trajectory:
    """A free-flight run, sampled every `dt_s` (and at the stopping event).

    Attributes
    ----------
    aircraft : str
    start : {"trim", "state"}
    trim : TrimResult or None
        The trim started from.
    inputs : ControlInputs
    initial_state : ndarray, shape (6,)
        The state integrated from (after any perturbation).
    elevator0_rad, throttle0 : float
        Base controls (the trim's or the ones given).
    exact_moment : bool
    x_cm, z_cm, static_margin : float
    atmosphere : {"constant", "isa"}
    throttle_unit : str
    duration_s, dt_s : float
        What was asked for; the run may have stopped earlier (see `stopped`).
    t_s : ndarray, shape (n,)
    state : ndarray, shape (n, 6)
        V (ft/s), alpha (rad), theta (rad), q (rad/s), p (ft), h (ft).
    elevator_rad, throttle, thrust_lb, CL, CD : ndarray, shape (n,)
        Controls, thrust and coefficients (CL dynamic, 4.8; CD from the static CL, 4.9).
    events : tuple of Event
    warnings : tuple of str
    n_evaluations : int
        Derivative evaluations the integrator made.
    method : str
    rtol : float
    """

    aircraft: str
    start: str
    trim: TrimResult | None
    inputs: ControlInputs
    initial_state: NDArray
    elevator0_rad: float
    throttle0: float
    exact_moment: bool
    x_cm: float
    z_cm: float
    static_margin: float
    atmosphere: str
    throttle_unit: str
    duration_s: float
    dt_s: float
    t_s: NDArray
    state: NDArray
    elevator_rad: NDArray
    throttle: NDArray
    thrust_lb: NDArray
    CL: NDArray
    CD: NDArray
    events: tuple[Event, ...]
    warnings: tuple[str, ...]
    n_evaluations: int
    method: str = METHOD
    rtol: float = RTOL

    @property
    def V_ft_s(self) -> NDArray:
        return self.state[:, 0]

    @property
    def alpha_rad(self) -> NDArray:
        return self.state[:, 1]

    @property
    def theta_rad(self) -> NDArray:
        return self.state[:, 2]

    @property
    def q_rad_s(self) -> NDArray:
        return self.state[:, 3]

    @property
    def p_ft(self) -> NDArray:
        return self.state[:, 4]

    @property
    def h_ft(self) -> NDArray:
        return self.state[:, 5]

    @property
    def gamma_rad(self) -> NDArray:
        """Flight-path angle gamma = theta - alpha."""
        return self.state[:, 2] - self.state[:, 1]

    @property
    def stopped(self) -> Event | None:
        """The event that ended the run early, if any."""
        return self.events[-1] if self.events else None


@dataclass(frozen=True, eq=False)
class PivotRun:
    """The weathercock (3.36) for several pivot positions, integrated together.

    Attributes
    ----------
    aircraft : str
    V_ft_s, rho_slug_ft3, elevator_rad : float
    alpha0_rad, rate0_rad_s : float
        Initial alpha and alpha' of every case.
    CM_alphadot : float
        Per rad (the damping term of 3.35).
    J_slug_ft2 : float
    x_ac : float
        Aerodynamic centre CM_alpha / CL_alpha (3.25), fraction of cbar.
    duration_s, dt_s : float
    x_cm : ndarray, shape (k,)
        Pivot positions (fractions of cbar, + forward of R).
    t_s : ndarray, shape (n,)
    alpha_rad, rate_rad_s : ndarray, shape (k, n)
        NaN after a case stopped.
    alpha_e_rad : ndarray, shape (k,)
        Equilibrium CM(alpha_e) = 0 about O; NaN for a neutral case (no equilibrium).
    CM_alpha_O : ndarray, shape (k,)
        Stiffness dCM/dalpha about O (3.24), per rad.
    verdict : tuple of str
        ``oscillates`` (about alpha_e), ``returns`` (to alpha_e, overdamped), ``diverges``,
        ``neutral``.
    wn_rad_s, zeta, period_s : ndarray, shape (k,)
        Linear prediction: natural frequency, damping ratio, damped period (NaN where
        there is no oscillation).
    growth_1_s : ndarray, shape (k,)
        Linear prediction for a divergent case: the positive root (1/s); NaN otherwise.
    measured_period_s, measured_zeta : ndarray, shape (k,)
        From the simulated extrema of alpha (NaN with fewer than three extrema).
    stop_t_s : ndarray, shape (k,)
        When |alpha| reached :data:`PIVOT_ALPHA_STOP_RAD` (NaN if it did not).
    events : tuple of Event
    n_evaluations : int
    """

    aircraft: str
    V_ft_s: float
    rho_slug_ft3: float
    elevator_rad: float
    alpha0_rad: float
    rate0_rad_s: float
    CM_alphadot: float
    J_slug_ft2: float
    x_ac: float
    duration_s: float
    dt_s: float
    x_cm: NDArray
    t_s: NDArray
    alpha_rad: NDArray
    rate_rad_s: NDArray
    alpha_e_rad: NDArray
    CM_alpha_O: NDArray
    verdict: tuple[str, ...]
    wn_rad_s: NDArray
    zeta: NDArray
    period_s: NDArray
    growth_1_s: NDArray
    measured_period_s: NDArray
    measured_zeta: NDArray
    stop_t_s: NDArray
    events: tuple[Event, ...]
    n_evaluations: int


def sample_times(duration_s: float, dt_s: float) -> NDArray:
    """0, dt, 2 dt, ... up to `duration_s`, with `duration_s` itself as the last sample.

    Raises
    ------
    InputError
        Non-positive or non-finite duration or step, a step longer than the run, or more
        than :data:`MAX_SAMPLES` samples.
    """
    if not (math.isfinite(duration_s) and duration_s > 0):
        raise InputError(f"--duration: expected a positive time, got {duration_s:g} s")
    if not (math.isfinite(dt_s) and dt_s > 0):
        raise InputError(f"--dt: expected a positive time, got {dt_s:g} s")
    if dt_s > duration_s:
        raise InputError(f"--dt: {dt_s:g} s is longer than the run ({duration_s:g} s)")
    n = math.floor(duration_s / dt_s + 1e-9)
    if n + 1 > MAX_SAMPLES:
        raise InputError(f"--dt: {n + 1} samples is more than {MAX_SAMPLES}; use a larger --dt or a shorter run")
    t = np.round(dt_s * np.arange(n + 1), 12)  # 0.30000000000000004 -> 0.3 in the CSV
    if duration_s - t[-1] > 1e-9 * duration_s:
        t = np.append(t, duration_s)
    else:
        t[-1] = duration_s
    return t


def _starting_point(ac: Aircraft, start: TrimStart | StateStart,
                    exact_moment: bool) -> tuple[NDArray, float, float, TrimResult | None]:
    if isinstance(start, TrimStart):
        result = trim(ac, replace(start.spec, exact_moment=exact_moment), start.h_ft)
        p = result.solution
        y0 = np.array([p.V_ft_s, p.alpha_rad, p.theta_rad, 0.0, 0.0, start.h_ft])
        return y0 + np.asarray(start.perturbation, dtype=float), p.elevator_rad, p.throttle, result
    y0 = np.asarray(start.state, dtype=float) + np.asarray(start.perturbation, dtype=float)
    return y0, start.elevator_rad, start.throttle, None


V_MAX_START_FT_S = 3500.0
"""Largest starting airspeed accepted (ft/s)."""


def _check_start(ac: Aircraft, y0: NDArray) -> None:
    if y0.shape != (6,) or not np.all(np.isfinite(y0)):
        raise InputError("the starting state must be six finite numbers (V, alpha, theta, q, p, h)")
    if not y0[0] > V_MIN_FT_S:
        raise InputError(f"the starting airspeed V = {y0[0]:g} ft/s must be above {V_MIN_FT_S:g} ft/s")
    if not abs(y0[1]) < ALPHA_MAX_RAD:
        raise InputError(f"the starting alpha = {y0[1] / DEG:g} deg is beyond ±{ALPHA_MAX_RAD / DEG:g} deg")
    if not y0[5] > 0:
        raise InputError(f"the starting height h = {y0[5]:g} ft must be above the ground (h > 0)")
    if not y0[0] < V_MAX_START_FT_S:
        raise InputError(f"the starting airspeed V = {y0[0]:g} ft/s is beyond {V_MAX_START_FT_S:g} ft/s "
                         "(about Mach 3): the low-speed model does not apply")
    if ac.atmosphere.model == "isa" and not y0[5] < ISA_CEILING_FT:
        raise InputError(f"the starting height h = {y0[5]:g} ft is above the ISA model ({ISA_CEILING_FT:g} ft)")


def _flight_events(ac: Aircraft) -> list[Any]:
    def ground(t: float, y: NDArray) -> float:
        return float(y[5])

    def speed(t: float, y: NDArray) -> float:
        return float(y[0] - V_MIN_FT_S)

    def alpha(t: float, y: NDArray) -> float:
        return float(ALPHA_MAX_RAD - abs(y[1]))

    def ceiling(t: float, y: NDArray) -> float:
        return float(ISA_CEILING_FT - y[5])

    events: list[Any] = [ground, speed, alpha]
    if ac.atmosphere.model == "isa":
        events.append(ceiling)
    for e in events:
        e.terminal = True
        e.direction = -1
    return events


def _event_message(kind: str, t: float, y: NDArray) -> str:
    gamma = (y[2] - y[1]) / DEG
    if kind == "ground":
        return (f"ground contact (h = 0) at t = {t:.3f} s: V = {y[0]:.1f} ft/s, gamma = {gamma:.2f} deg, "
                f"sink rate {-y[0] * math.sin(y[2] - y[1]):.1f} ft/s, range p = {y[4]:.0f} ft")
    if kind == "speed":
        return (f"the airspeed fell to {V_MIN_FT_S:g} ft/s at t = {t:.3f} s: the state left the model's "
                "validity, the run stopped")
    if kind == "alpha":
        return (f"|alpha| reached {ALPHA_MAX_RAD / DEG:g} deg at t = {t:.3f} s: the state left the model's "
                "validity (linear aerodynamics), the run stopped")
    return (f"the height reached {ISA_CEILING_FT:g} ft at t = {t:.3f} s: above the ISA model, the run stopped")


def _non_finite(t: float, s: NDArray) -> str:
    return (f"the state derivative became non-finite (NaN or inf) at t = {t:.4g} s "
            f"(V = {s[0]:.4g} ft/s, alpha = {s[1] / DEG:.4g} deg, h = {s[5]:.4g} ft): numerical failure")


def _solve(fun: Callable[[float, NDArray], Any], span: tuple[float, float], y0: NDArray, t_eval: NDArray,
           events: Sequence[Any], atol: Any) -> Any:
    from scipy.integrate import solve_ivp

    try:
        with np.errstate(all="ignore"):
            sol = solve_ivp(fun, span, y0, method=METHOD, t_eval=t_eval, events=list(events) or None,
                            rtol=RTOL, atol=atol)
    except (ValueError, ZeroDivisionError, OverflowError, FloatingPointError) as exc:
        raise SimulationError(f"the integration failed near t = {span[0]:g} s: {exc}") from None
    if sol.status == -1:
        t_fail = sol.t[-1] if sol.t.size else span[0]
        raise SimulationError(f"the integrator failed after t = {t_fail:.4g} s: {sol.message}")
    if not np.all(np.isfinite(sol.y)):
        bad = int(np.argmax(~np.all(np.isfinite(sol.y), axis=0)))
        raise SimulationError(f"the state became non-finite (NaN or inf) at t = {sol.t[bad]:.4g} s")
    return sol


def _progress_hook(fun: Callable[[float, NDArray], Any], progress: Progress | None,
                   t_end: float) -> Callable[[float, NDArray], Any]:
    if progress is None:
        return fun
    step = t_end / 100.0
    mark = [step]

    def wrapped(t: float, y: NDArray) -> Any:
        if t >= mark[0]:
            mark[0] = (math.floor(t / step) + 1) * step
            progress(min(t / t_end, 1.0))
        return fun(t, y)

    return wrapped


def simulate(
    ac: Aircraft,
    start: TrimStart | StateStart,
    inputs: ControlInputs | None = None,
    duration_s: float = 100.0,
    dt_s: float = 0.1,
    exact_moment: bool = False,
    progress: Progress | None = None,
) -> Trajectory:
    """Fly the nonlinear longitudinal model (4.16 with 4.15) from `start`.

    Parameters
    ----------
    ac : Aircraft
        With its mass centre and atmosphere (with ISA the density follows h).
    start : TrimStart or StateStart
    inputs : ControlInputs, optional
        Elevator and throttle over time; none keeps the starting controls.
    duration_s, dt_s : float
        Length of the run and output sampling (s). The integrator's own steps are adaptive.
    exact_moment : bool
        Exact moment transfer (3.17) instead of (4.6), for the trim too.
    progress : callable, optional
        Called with the fraction done.

    Returns
    -------
    Trajectory

    Raises
    ------
    InputError
        Bad duration/step or a starting state outside the model.
    NoSolutionError
        No trim for a :class:`TrimStart`.
    SimulationError
        The integrator failed or the state became non-finite.
    """
    inputs = inputs or ControlInputs()
    t_eval = sample_times(duration_s, dt_s)
    y, el0, th0, trim_result = _starting_point(ac, start, exact_moment)
    _check_start(ac, y)
    initial = y.copy()
    f = scalar_state_derivative(ac, exact_moment)
    events = _flight_events(ac)
    kinds = ["ground", "speed", "alpha", "ceiling"]
    edges = [0.0, *inputs.breakpoints(duration_s), duration_s]
    ts: list[NDArray] = []
    ys: list[NDArray] = []
    found: list[Event] = []
    n_eval = 0
    for i, (a, b) in enumerate(itertools.pairwise(edges)):
        law = inputs.segment(a, b, el0, th0)

        def rhs(t: float, s: NDArray, law: Callable[[float], tuple[float, float]] = law) -> tuple[float, ...]:
            el, th = law(t)
            d = f(s[0], s[1], s[2], s[3], s[5], el, th)
            if not math.isfinite(d[0] + d[1] + d[2] + d[3] + d[4] + d[5]):
                raise SimulationError(_non_finite(t, s))
            return d

        last = i == len(edges) - 2
        inside = t_eval[(t_eval >= a) & ((t_eval <= b) if last else (t_eval < b))]
        te = inside if inside.size and inside[-1] == b else np.append(inside, b)
        sol = _solve(_progress_hook(rhs, progress, duration_s), (a, b), y, te, events, ATOL)
        n_eval += int(sol.nfev)
        keep = min(sol.t.size, inside.size)  # sol.t is a prefix of te = inside (+ b)
        t_seg = sol.t[:keep]
        y_seg = sol.y[:, :keep].T
        if sol.status == 1:
            which = next(j for j, te_j in enumerate(sol.t_events) if te_j.size)
            t_ev = float(sol.t_events[which][0])
            y_ev = np.asarray(sol.y_events[which][0], dtype=float)
            kind = kinds[which]
            if kind == "ground":
                y_ev[5] = 0.0  # the event is h = 0; the root finder leaves ~1e-13 ft
            found.append(Event(kind, t_ev, tuple(float(v) for v in y_ev), _event_message(kind, t_ev, y_ev)))
            mask = t_seg < t_ev
            t_seg = np.append(t_seg[mask], t_ev)
            y_seg = np.vstack([y_seg[mask], y_ev])
        ts.append(t_seg)
        ys.append(y_seg)
        if sol.status == 1:
            break
        y = sol.y[:, -1]
    if progress is not None:
        progress(1.0)
    t_all = np.concatenate(ts)
    state = np.vstack(ys)
    el_all, th_all = inputs.sample(t_all, el0, th0)
    V, alpha, q, h = state[:, 0], state[:, 1], state[:, 3], state[:, 5]
    alphadot = state_derivative(ac, state, el_all, th_all, exact_moment)[:, 1]
    forces = flight_forces(ac, V, alpha, el_all, th_all, ac.atmosphere.density(h), q_rad_s=q,
                           alphadot_rad_s=alphadot, exact_moment=exact_moment)
    return Trajectory(
        aircraft=ac.name, start="trim" if trim_result is not None else "state", trim=trim_result, inputs=inputs,
        initial_state=initial, elevator0_rad=float(el0), throttle0=float(th0), exact_moment=exact_moment,
        x_cm=ac.x_cm, z_cm=ac.z_cm, static_margin=float(ae.static_margin(ac.aero, ac.x_cm)),
        atmosphere=ac.atmosphere.model, throttle_unit=ac.propulsion.throttle_unit, duration_s=duration_s,
        dt_s=dt_s, t_s=t_all, state=state, elevator_rad=el_all, throttle=th_all,
        thrust_lb=np.asarray(forces.T, dtype=float) * np.ones_like(t_all), CL=np.asarray(forces.CL, dtype=float),
        CD=np.asarray(forces.CD, dtype=float), events=tuple(found),
        warnings=tuple(_flight_warnings(ac, t_all, state, el_all, th_all) + _late_inputs(inputs, duration_s)),
        n_evaluations=n_eval,
    )


def _late_inputs(inputs: ControlInputs, duration_s: float) -> list[str]:
    out = []
    for control, signals in (("elevator", inputs.elevator), ("throttle", inputs.throttle)):
        for s in signals:
            if s.start_s >= duration_s:
                out.append(f"the {control} {s.kind} at {s.start_s:g} s starts after the end of the run "
                           f"({duration_s:g} s): it has no effect")
    return out


def _first_outside(t: NDArray, values: NDArray, lo: float, hi: float) -> tuple[float, float] | None:
    out = (values < lo) | (values > hi)
    if not np.any(out):
        return None
    i = int(np.argmax(out))
    return float(t[i]), float(values[i])


def _flight_warnings(ac: Aircraft, t: NDArray, state: NDArray, el: NDArray, th: NDArray) -> list[str]:
    lim = ac.limits
    out = []
    hit = _first_outside(t, state[:, 1], *lim.alpha_rad)
    if hit is not None:
        peak = state[:, 1][np.argmax(np.abs(state[:, 1]))]
        beyond = " (beyond stall: the linear lift model does not hold there)" if peak > lim.alpha_rad[1] else ""
        out.append(f"alpha left the aircraft's limits [{lim.alpha_rad[0] / DEG:g}, {lim.alpha_rad[1] / DEG:g}] deg "
                   f"at t = {hit[0]:.2f} s (extreme {peak / DEG:.2f} deg){beyond}")
    hit = _first_outside(t, el, *lim.elevator_rad)
    if hit is not None:
        out.append(f"the elevator left the aircraft's limits [{lim.elevator_rad[0] / DEG:g}, "
                   f"{lim.elevator_rad[1] / DEG:g}] deg at t = {hit[0]:.2f} s ({hit[1] / DEG:.2f} deg)")
    th_lim = lim.throttle if lim.throttle is not None else (0.0, math.inf)
    hit = _first_outside(t, th, th_lim[0] - 1e-9, th_lim[1] + 1e-9)
    if hit is not None:
        unit = ac.propulsion.throttle_unit
        out.append(f"the throttle left [{th_lim[0]:g}, {th_lim[1]:g}] {unit} at t = {hit[0]:.2f} s "
                   f"({hit[1]:.4g} {unit}); the thrust model was used as it is")
    return out


# --------------------------------------------------------------------------- pivot (3.36)


def pivot_prediction(ac: Aircraft, V_ft_s: float, rho_slug_ft3: float, x_cm: ArrayLike,
                     elevator_rad: float = 0.0) -> dict[str, NDArray]:
    """Equilibria and linear behaviour of the weathercock (3.36) for each pivot position.

    With the linear coefficients CM(alpha) about O is linear, so (3.36) is a damped
    linear oscillator J a'' - d a' + k (a - alpha_e) = 0 with d = qbar S cbar^2/(2V)
    CM_alphadot and stiffness k = -qbar S cbar CM_alpha_O: oscillatory for k > 0 (O ahead
    of the aerodynamic centre), divergent for k < 0, neutral for k = 0.

    Returns
    -------
    dict of ndarray
        ``alpha_e_rad``, ``CM_alpha_O``, ``wn_rad_s``, ``zeta``, ``period_s``,
        ``growth_1_s`` and ``kind`` (codes 0 oscillates, 1 returns, 2 diverges, 3 neutral).
    """
    a = ac.aero
    x = np.atleast_1d(np.asarray(x_cm, dtype=float))
    slope = np.asarray(ae.moment_slope_at(a, x), dtype=float)
    cm_zero = np.asarray(ae.moment_coefficient(a, 0.0, elevator_rad, x, exact=False), dtype=float)
    neutral = np.abs(x - ae.neutral_point(a)) <= NEUTRAL_TOL_CBAR
    with np.errstate(divide="ignore", invalid="ignore"):
        alpha_e = np.where(neutral, np.nan, -cm_zero / slope)
    qS = 0.5 * rho_slug_ft3 * V_ft_s**2 * ac.wing_area_ft2
    J = ac.pitch_inertia_slug_ft2
    d = qS * ac.chord_ft**2 / (2.0 * V_ft_s) * a.CM_alphadot
    k = -qS * ac.chord_ft * slope
    with np.errstate(invalid="ignore", divide="ignore"):
        wn = np.where(k > 0, np.sqrt(np.abs(k) / J), np.nan)
        zeta = np.where(k > 0, -d / (2.0 * np.sqrt(np.abs(k) * J)), np.nan)
        wd = wn * np.sqrt(1.0 - zeta**2)
        period = np.where((k > 0) & (zeta < 1.0), 2.0 * np.pi / wd, np.nan)
        growth = np.where(k < 0, (d + np.sqrt(d * d - 4.0 * J * k)) / (2.0 * J), np.nan)
    kind = np.where(neutral, 3, np.where(k < 0, 2, np.where(zeta < 1.0, 0, 1)))
    return {"alpha_e_rad": alpha_e, "CM_alpha_O": slope, "wn_rad_s": np.where(neutral, np.nan, wn),
            "zeta": np.where(neutral, np.nan, zeta), "period_s": np.where(neutral, np.nan, period),
            "growth_1_s": np.where(neutral, np.nan, growth), "kind": kind}


VERDICTS = ("oscillates", "returns", "diverges", "neutral")


def _measure(t_ext: NDArray, a_ext: NDArray, alpha_e: float) -> tuple[float, float]:
    """Period and damping ratio from the extrema of a damped oscillation."""
    dev = a_ext - alpha_e
    if dev.size:
        big = np.abs(dev) > max(1e-6 * float(np.max(np.abs(dev))), 1e-10)
        t_ext, dev = t_ext[big], dev[big]
    if dev.size < 3:
        return math.nan, math.nan
    half = float(np.mean(np.diff(t_ext)))
    period = 2.0 * half
    sigma = float(np.polyfit(t_ext, np.log(np.abs(dev)), 1)[0])
    wd = 2.0 * math.pi / period
    return period, -sigma / math.hypot(sigma, wd)


def pivot(
    ac: Aircraft,
    V_ft_s: float,
    x_cm: ArrayLike,
    alpha0_rad: float = 5.0 * DEG,
    rate0_rad_s: float = 0.0,
    duration_s: float = 20.0,
    dt_s: float = 0.02,
    elevator_rad: float = 0.0,
    h_ft: float = 0.0,
    progress: Progress | None = None,
) -> PivotRun:
    """Integrate the pivoted weathercock (3.36) for every pivot position in `x_cm` together.

    Parameters
    ----------
    ac : Aircraft
        J is its pitch inertia, CM_alphadot its damping derivative (override with --set).
    V_ft_s : float
        The fixed wind speed.
    x_cm : array_like
        Pivot positions O (fractions of cbar, + forward of R).
    alpha0_rad, rate0_rad_s : float
        Initial alpha and alpha' of every case.
    duration_s, dt_s : float
    elevator_rad : float
    h_ft : float
        Height for the density.
    progress : callable, optional

    Returns
    -------
    PivotRun
        A case whose |alpha| reaches :data:`PIVOT_ALPHA_STOP_RAD` stops there (event);
        the others go on.

    Raises
    ------
    InputError
        Bad speed, positions, times or initial alpha.
    SimulationError
        The integrator failed.
    """
    x = np.atleast_1d(np.asarray(x_cm, dtype=float))
    if x.ndim != 1 or x.size == 0 or x.size > MAX_PIVOTS or not np.all(np.isfinite(x)):
        raise InputError(f"--x-cm: expected 1 to {MAX_PIVOTS} finite pivot positions")
    if not (math.isfinite(V_ft_s) and V_ft_s > 0):
        raise InputError(f"--speed: expected a positive speed, got {V_ft_s:g} ft/s")
    if not (math.isfinite(alpha0_rad) and abs(alpha0_rad) < PIVOT_ALPHA_STOP_RAD):
        raise InputError(f"--alpha0: expected |alpha0| below {PIVOT_ALPHA_STOP_RAD / DEG:g} deg")
    if not math.isfinite(rate0_rad_s):
        raise InputError("--rate0: expected a finite rate")
    t_eval = sample_times(duration_s, dt_s)
    rho = float(ac.atmosphere.density(h_ft))
    pred = pivot_prediction(ac, V_ft_s, rho, x, elevator_rad)
    k = x.size
    alpha = np.full((k, t_eval.size), np.nan)
    rate = np.full((k, t_eval.size), np.nan)
    ext_t: list[list[float]] = [[] for _ in range(k)]
    ext_a: list[list[float]] = [[] for _ in range(k)]
    stop_t = np.full(k, np.nan)
    found: list[Event] = []
    active = np.arange(k)
    y = np.tile([alpha0_rad, rate0_rad_s], k).astype(float)
    t0 = 0.0
    n_eval = 0
    atol = np.tile([1e-12, 1e-12], k)
    while active.size and t0 < duration_s:
        xa = x[active]

        def rhs(t: float, s: NDArray, xa: NDArray = xa) -> NDArray:
            d = pivot_derivative(ac, s.reshape(-1, 2), V_ft_s, rho, elevator_rad, x_cm=xa).ravel()
            if not np.all(np.isfinite(d)):
                raise SimulationError(f"the pivot's derivative became non-finite (NaN or inf) at t = {t:.4g} s")
            return d

        def diverged(t: float, s: NDArray) -> float:
            return float(PIVOT_ALPHA_STOP_RAD - np.max(np.abs(s[0::2])))

        diverged.terminal = True  # type: ignore[attr-defined]
        diverged.direction = -1  # type: ignore[attr-defined]
        extrema = [_rate_zero(j) for j in range(active.size)]
        inside = t_eval[t_eval >= t0]
        te = inside if inside.size and inside[-1] == duration_s else np.append(inside, duration_s)
        sol = _solve(_progress_hook(rhs, progress, duration_s), (t0, duration_s), y, te, [diverged, *extrema],
                     atol[: 2 * active.size])
        n_eval += int(sol.nfev)
        cols = np.searchsorted(t_eval, sol.t)
        ok = (cols < t_eval.size) & (t_eval[np.clip(cols, 0, t_eval.size - 1)] == sol.t)
        for j, c in enumerate(active.tolist()):
            alpha[c, cols[ok]] = sol.y[2 * j, ok]
            rate[c, cols[ok]] = sol.y[2 * j + 1, ok]
            ext_t[c] += sol.t_events[1 + j].tolist()
            ext_a[c] += [float(v[2 * j]) for v in sol.y_events[1 + j]]
        if sol.status != 1:
            break
        t0 = float(sol.t_events[0][0])
        y_ev = np.asarray(sol.y_events[0][0], dtype=float)
        j = int(np.argmax(np.abs(y_ev[0::2])))
        case = int(active[j])
        stop_t[case] = t0
        a_ev, r_ev = float(y_ev[2 * j]), float(y_ev[2 * j + 1])
        found.append(Event("pivot_alpha", t0, (a_ev, r_ev),
                           f"pivot at x = {x[case]:g} cbar: |alpha| reached {PIVOT_ALPHA_STOP_RAD / DEG:g} deg at "
                           f"t = {t0:.3f} s ({_why(int(pred['kind'][case]))}); its integration stopped there",
                           x_cm=float(x[case])))
        alpha[case, t_eval > t0] = np.nan
        rate[case, t_eval > t0] = np.nan
        keep = np.ones(active.size, dtype=bool)
        keep[j] = False
        y = y_ev.reshape(-1, 2)[keep].ravel()
        active = active[keep]
    if progress is not None:
        progress(1.0)
    measured = [_measure(np.array(ext_t[i]), np.array(ext_a[i]), float(pred["alpha_e_rad"][i]))
                if pred["kind"][i] == 0 else (math.nan, math.nan) for i in range(k)]
    return PivotRun(
        aircraft=ac.name, V_ft_s=V_ft_s, rho_slug_ft3=rho, elevator_rad=elevator_rad, alpha0_rad=alpha0_rad,
        rate0_rad_s=rate0_rad_s, CM_alphadot=ac.aero.CM_alphadot, J_slug_ft2=ac.pitch_inertia_slug_ft2,
        x_ac=ae.neutral_point(ac.aero), duration_s=duration_s, dt_s=dt_s, x_cm=x, t_s=t_eval, alpha_rad=alpha,
        rate_rad_s=rate, alpha_e_rad=pred["alpha_e_rad"], CM_alpha_O=pred["CM_alpha_O"],
        verdict=tuple(VERDICTS[int(c)] for c in pred["kind"]), wn_rad_s=pred["wn_rad_s"], zeta=pred["zeta"],
        period_s=pred["period_s"], growth_1_s=pred["growth_1_s"],
        measured_period_s=np.array([m[0] for m in measured]), measured_zeta=np.array([m[1] for m in measured]),
        stop_t_s=stop_t, events=tuple(found), n_evaluations=n_eval,
    )


def _why(kind: int) -> str:
    return {2: "diverged", 3: "neutral: no restoring moment, alpha drifted"}.get(kind, "large initial motion")


def _rate_zero(j: int) -> Callable[[float, NDArray], float]:
    def event(t: float, s: NDArray) -> float:
        return float(s[2 * j + 1])

    return event

"""Many free flights as one array integration: DOP853 on a stacked state, every flight with its own steps.

The flights of a batch share the aircraft's data but each has its own starting state,
controls, mass-centre position (the ``x_cm`` array override of
:func:`aerotool.core.dynamics.state_derivative`, 4.16 with 4.15, evaluated for all flights
in one call) and air mass. Each row is stepped exactly as one flight is by
:class:`aerotool.core.integration.Dop853` (the same tableau, initial step, error estimate
and step-size control), but all rows at once: a stage is one array call of the
derivative, each row at its own time. Independent steps rather than one common step
from the worst case: every flight is stepped by the rule it follows alone and no flight
pays for another's short period; a row that finishes, stops at an event or fails leaves
the arrays (masked) while the others continue. The array arithmetic rounds differently
from the scalar closure of a single run, and the step-size control turns that into step
sizes a little different from the single run's (a part in 1e7 at once, more over a long
smooth stretch), so a batched flight agrees with its single run to the integration's
accuracy: within 1e-9 of each state's range in the tests (restarted often, as in
turbulence, to about 1e-13), and up to about 1e-6 of a small pitch-rate range over 100 s
of a gently perturbed flight.

Each flight also has its own smooth segments (:mod:`aerotool.core.batch_laws`): it is
restarted where its own inputs jump, where its own gusts start and end and at the knots
of its own turbulence series, exactly where the single flight restarts. Wind, gusts,
turbulence and schedules are flown as the single flight flies them: one
:class:`~aerotool.core.wind.Wind` for the batch, turned into each flight's field at that
flight's starting height and airspeed (a gust given as a distance is flown at its
starting airspeed; the turbulence is the same seed, so the same frozen field, flown at its
airspeed: what the single flight with that seed meets).

Each flight stops at its own events (ground contact, leaving the model), located on its
dense output as the single-flight driver does. A flight that fails (no trim, a starting
state outside the model, a non-finite state, a step-size collapse, the work bound) gets
its error in place of a trajectory; the others fly on.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from aerotool.core.aircraft import Aircraft
from aerotool.core.batch_laws import BatchAir, BatchControls, batch_controls, segment_edges
from aerotool.core.dynamics import state_derivative
from aerotool.core.errors import AerotoolError, InputError, NoSolutionError, ParameterError, SimulationError
from aerotool.core.inputs import ControlInputs
from aerotool.core.integration import (
    DOP853_TABLEAU,
    MAX_FACTOR,
    MIN_FACTOR,
    MIN_STEP_S,
    PROJECT_AFTER,
    SAFETY,
    STIFF_STEPS,
    brentq,
    sample_times,
)
from aerotool.core.progress import Progress
from aerotool.core.simulate import (
    ALPHA_MAX_RAD,
    ATOL,
    ISA_CEILING_FT,
    MAX_EVALUATIONS,
    RTOL,
    V_MIN_FT_S,
    StateStart,
    TrimStart,
    _check_start,
    _describe,
    _Flight,
    _flight_crossings,
    _restart_allowance,
    _trajectory,
    make_event,
)
from aerotool.core.stall import alpha_range
from aerotool.core.trajectory import EventKind, Trajectory
from aerotool.core.trim import TrimResult, trim_many
from aerotool.core.wind import Wind, WindField

__all__ = ["BatchAir", "BatchControls", "BatchFlown", "fly_batch", "simulate_batch"]

_C = np.array(DOP853_TABLEAU["C"])
_A = [np.array(row) for row in DOP853_TABLEAU["A"]]
_B = np.array(DOP853_TABLEAU["B"])
_E3 = np.array(DOP853_TABLEAU["E3"])
_E5 = np.array(DOP853_TABLEAU["E5"])
_D = np.array(DOP853_TABLEAU["D"])
_N_STAGES = 12
_EXPONENT = -1.0 / 8.0

Guards = Callable[[NDArray], NDArray]
"""g(y) for states y (m, 6) -> (m, k): the k event functions of each row; a downward zero stops the row."""


@dataclass(frozen=True, eq=False)
class BatchFlown:
    """What :func:`fly_batch` returns, per flight.

    Attributes
    ----------
    t_s : list of ndarray
        The samples reached (and the stopping event's time last).
    state : list of ndarray, shape (m, 6)
    stop : list of (int, float, ndarray) or None
        The event (index into the guards, time, state) that stopped the flight.
    evaluations : ndarray of int, shape (n,)
        Derivative evaluations spent on each flight.
    failures : list of SimulationError or None
        Why a flight's integration failed (its samples then end where it failed).
    """

    t_s: list[NDArray]
    state: list[NDArray]
    stop: list[tuple[int, float, NDArray] | None]
    evaluations: NDArray
    failures: list[SimulationError | None]


@dataclass
class _Rows:
    """The stepping state of every flight (mutable; rows indexed by flight)."""

    t: NDArray
    y: NDArray
    f: NDArray
    h_abs: NDArray
    segment: NDArray
    running: NDArray
    nfev: NDArray
    small: NDArray
    g: NDArray
    next_sample: NDArray
    rejected: NDArray
    budget: NDArray


def fly_batch(ac: Aircraft, y0: NDArray, controls: BatchControls, t_eval: NDArray, atol: Sequence[float],
              rtol: float, guards: Guards, exact_moment: bool = False, x_cm: NDArray | None = None,
              budget: int | ArrayLike = MAX_EVALUATIONS, progress: Progress | None = None,
              air: BatchAir | None = None) -> BatchFlown:
    """Integrate the flights from `y0` (n, 6) over their segments (``controls.edges_s``), sampling each at `t_eval`.

    `budget` bounds each flight's derivative evaluations as one run's (one number, or one
    per flight); `air` is the flights' moving air (None: still air). A flight whose
    derivative is not finite at a segment start, whose state becomes non-finite, whose step
    size collapses (stiff) or which passes the work bound stops with its
    :class:`SimulationError` in ``failures``; the others continue.
    """
    n = y0.shape[0]
    xs = np.full(n, ac.x_cm) if x_cm is None else np.asarray(x_cm, dtype=float)
    atol_v = np.broadcast_to(np.asarray(atol, dtype=float), (6,))
    out_y = np.full((n, t_eval.size, 6), np.nan)
    stops: list[tuple[int, float, NDArray] | None] = [None] * n
    rows = _Rows(t=np.zeros(n), y=np.array(y0, dtype=float), f=np.zeros((n, 6)), h_abs=np.zeros(n),
                 segment=np.zeros(n, dtype=int), running=np.ones(n, dtype=bool), nfev=np.zeros(n, dtype=int),
                 small=np.zeros(n, dtype=int), g=guards(np.asarray(y0, dtype=float)),
                 next_sample=np.zeros(n, dtype=int), rejected=np.zeros(n, dtype=bool),
                 budget=np.broadcast_to(np.asarray(budget, dtype=int), (n,)).copy())
    stepper = _Stepper(ac, controls, air, xs, atol_v, rtol, exact_moment)
    duration = float(np.max(controls.edges_s[:, -1])) if n else 0.0
    reported = 0.0
    with np.errstate(all="ignore"):
        stepper.restart(rows, np.arange(n))
        while rows.running.any():
            idx = np.flatnonzero(rows.running)
            stepper.advance(rows, idx, t_eval, out_y, stops, guards)
            stepper.check_work(rows, idx[rows.running[idx]], duration)
            if progress is not None:
                done = float(np.min(np.where(rows.running, rows.t, duration)))
                if done >= reported + 0.01 * duration:
                    reported = done
                    progress(done, duration)
    ts, ys = [], []
    for i in range(n):
        count = int(rows.next_sample[i])
        t_i, y_i = t_eval[:count], out_y[i, :count]
        stop = stops[i]
        if stop is not None:
            keep = t_i < stop[1]
            t_i, y_i = np.append(t_i[keep], stop[1]), np.vstack([y_i[keep], stop[2]])
        ts.append(t_i)
        ys.append(y_i)
    return BatchFlown(ts, ys, stops, rows.nfev.copy(), stepper.failures)


class _Stepper:
    """One DOP853 step of every running row at once (each with its own step size, time and segment)."""

    def __init__(self, ac: Aircraft, controls: BatchControls, air: BatchAir | None, x_cm: NDArray, atol: NDArray,
                 rtol: float, exact_moment: bool) -> None:
        self.ac, self.controls, self.air, self.x_cm, self.atol, self.rtol = ac, controls, air, x_cm, atol, rtol
        self.exact = exact_moment
        self.failures: list[SimulationError | None] = [None] * x_cm.size

    def fail(self, rows: _Rows, rows_failed: NDArray, message: Callable[[int], str]) -> None:
        """Stop rows `rows_failed`, each with its :class:`SimulationError` (``message(i)``)."""
        for i in rows_failed.tolist():
            self.failures[i] = SimulationError(message(i))
            rows.running[i] = False

    def fun(self, idx: NDArray, seg: NDArray, t: NDArray, y: NDArray) -> NDArray:
        """dy/dt of rows `idx` (on their segments `seg`, at their times `t`) at states `y` (m, 6); NaN if undefined."""
        el, th = self.controls.at(idx, seg, t)
        air = None if self.air is None else self.air.air_mass(idx, seg, self.controls.edges_s, t, y)
        return state_derivative(self.ac, y, el, th, self.exact, x_cm=self.x_cm[idx], air_mass=air)

    def restart(self, rows: _Rows, idx: NDArray) -> None:
        """Start rows `idx` on their current segment: the derivative and scipy's initial step (Hairer II.4)."""
        seg, y, t = rows.segment[idx], rows.y[idx], rows.t[idx]
        f = self.fun(idx, seg, t, y)
        bad = ~np.isfinite(f).all(axis=1)
        if bad.any():
            self.fail(rows, idx[bad], lambda i: f"the state derivative is non-finite (NaN or inf) at t = "
                                                f"{rows.t[i]:.4g} s ({_describe(rows.y[i])}): numerical failure")
            good = ~bad
            idx, seg, y, t, f = idx[good], seg[good], y[good], t[good], f[good]
            if not idx.size:
                return
        span = self.controls.edges_s[idx, seg + 1] - t
        scale = self.atol + np.abs(y) * self.rtol
        d0, d1 = _rms(y / scale), _rms(f / scale)
        h0 = np.where((d0 < 1e-5) | (d1 < 1e-5), 1e-6, 0.01 * d0 / np.where(d1 > 0, d1, 1.0))
        h0 = np.minimum(h0, span)
        f1 = self.fun(idx, seg, t + h0, y + h0[:, None] * f)
        d2 = _rms((f1 - f) / scale) / h0
        h1 = np.where((d1 <= 1e-15) & (d2 <= 1e-15), np.maximum(1e-6, h0 * 1e-3),
                      (0.01 / np.maximum(np.maximum(d1, d2), 1e-300)) ** (1.0 / 8.0))
        rows.f[idx] = f
        rows.h_abs[idx] = np.minimum(np.minimum(100 * h0, h1), span)
        rows.nfev[idx] += 2
        rows.small[idx] = 0  # as the single flight, whose stiffness count starts again on each segment
        rows.rejected[idx] = False

    def advance(self, rows: _Rows, idx: NDArray, t_eval: NDArray, out_y: NDArray,
                stops: list[tuple[int, float, NDArray] | None], guards: Guards) -> None:
        """One attempt for every row in `idx`: accepted rows move on (samples, events, segment ends)."""
        seg, t, y = rows.segment[idx], rows.t[idx], rows.y[idx]
        end = self.controls.edges_s[idx, seg + 1]
        min_step = 10 * np.abs(np.nextafter(t, np.inf) - t)
        h_abs = np.maximum(rows.h_abs[idx], min_step)
        t_new = np.minimum(t + h_abs, end)
        h = t_new - t
        K, y_new, err = self._try(idx, seg, t, y, rows.f[idx], h)
        rows.nfev[idx] += _N_STAGES
        ok = err < 1
        factor = np.where(err == 0, MAX_FACTOR, np.minimum(MAX_FACTOR, SAFETY * err**_EXPONENT))
        shrink = np.where(np.isnan(err), MIN_FACTOR, np.maximum(MIN_FACTOR, SAFETY * err**_EXPONENT))
        factor = np.where(rows.rejected[idx], np.minimum(1.0, factor), factor)  # no growth right after a rejection
        rows.h_abs[idx] = np.abs(h) * np.where(ok, factor, shrink)
        rows.rejected[idx] = ~ok
        failed = ~ok & (rows.h_abs[idx] < min_step)
        if failed.any():
            self.fail(rows, idx[failed], lambda i: f"the integrator failed after t = {rows.t[i]:.4g} s: the step "
                                                   "size fell below the spacing of the numbers (the derivative is "
                                                   "not finite there, or the model is stiff)")
        if ok.any():
            self._accept(rows, idx[ok], K[:, ok], y[ok], y_new[ok], t[ok], h[ok], t_eval, out_y, stops, guards)

    def _try(self, idx: NDArray, seg: NDArray, t: NDArray, y: NDArray, f: NDArray,
             h: NDArray) -> tuple[NDArray, NDArray, NDArray]:
        """The 12 stages, the new states and the error norms of rows `idx` for steps `h` (each row its own)."""
        m = idx.size
        K = np.empty((len(_C), m, 6))
        K[0] = f
        hc = h[:, None]
        for s in range(1, _N_STAGES):
            K[s] = self.fun(idx, seg, t + _C[s] * h, y + np.tensordot(_A[s], K[:s], axes=1) * hc)
        y_new = y + hc * np.tensordot(_B, K[:_N_STAGES], axes=1)
        K[_N_STAGES] = self.fun(idx, seg, t + h, y_new)
        scale = self.atol + np.maximum(np.abs(y), np.abs(y_new)) * self.rtol
        e5 = np.tensordot(_E5, K[:_N_STAGES + 1], axes=1) / scale
        e3 = np.tensordot(_E3, K[:_N_STAGES + 1], axes=1) / scale
        n5, n3 = (e5 * e5).sum(axis=1), (e3 * e3).sum(axis=1)
        with np.errstate(all="ignore"):
            err = np.where((n5 == 0) & (n3 == 0), 0.0, np.abs(h) * n5 / np.sqrt((n5 + 0.01 * n3) * 6))
        return K, y_new, err

    def _accept(self, rows: _Rows, acc: NDArray, K: NDArray, y_old: NDArray, y_new: NDArray, t_old: NDArray,
                h: NDArray, t_eval: NDArray, out_y: NDArray, stops: list[tuple[int, float, NDArray] | None],
                guards: Guards) -> None:
        finite = np.isfinite(y_new).all(axis=1)
        if not finite.all():
            self.fail(rows, acc[~finite], lambda i: f"the state became non-finite (NaN or inf) near t = "
                                                    f"{rows.t[i]:.4g} s: numerical failure")
            acc, K, y_old, y_new, t_old, h = acc[finite], K[:, finite], y_old[finite], y_new[finite], \
                t_old[finite], h[finite]
            if not acc.size:
                return
        seg = rows.segment[acc]
        for s in range(_N_STAGES + 1, len(_C)):
            K[s] = self.fun(acc, seg, t_old + _C[s] * h, y_old + np.tensordot(_A[s], K[:s], axes=1) * h[:, None])
        rows.nfev[acc] += len(_C) - _N_STAGES - 1
        F = _dense_coefficients(K, y_old, y_new, K[_N_STAGES], h)
        t_new = t_old + h
        rows.t[acc], rows.y[acc], rows.f[acc] = t_new, y_new, K[_N_STAGES]
        rows.small[acc] = np.where(h < MIN_STEP_S, rows.small[acc] + 1, 0)
        g_new = guards(y_new)
        crossed = ((rows.g[acc] >= 0) & (g_new <= 0)).any(axis=1)
        rows.g[acc] = g_new
        t_stop = t_new.copy()
        for j in np.flatnonzero(crossed):
            i = int(acc[j])
            kind, t_ev, y_ev = _locate(guards, F[:, j], y_old[j], t_old[j], h[j])
            stops[i] = (kind, t_ev, y_ev)
            t_stop[j] = t_ev
            rows.running[i] = False
        _sample(rows, acc, t_stop, F, y_old, t_old, h, t_eval, out_y)
        edges = self.controls.edges_s
        at_end = rows.running[acc] & (t_new >= edges[acc, seg + 1])
        last = self.controls.segments[acc] - 1
        rows.running[acc[at_end & (seg == last)]] = False
        move = acc[at_end & (seg < last)]
        if move.size:
            rows.segment[move] += 1
            rows.t[move] = edges[move, rows.segment[move]]
            self.restart(rows, move)

    def check_work(self, rows: _Rows, idx: NDArray, duration: float) -> None:
        """The single run's work bound (:class:`aerotool.core.integration.Work`) and stiffness stop, per flight."""
        total, budget, t = rows.nfev[idx], rows.budget[idx], rows.t[idx]
        over = total > budget
        need = total * duration / np.where(t > 0, t, 1.0)
        runaway = ~over & (total >= np.minimum(PROJECT_AFTER, budget // 10)) & (t > 0) & (need > 1.5 * budget)
        stiff = ~over & ~runaway & (rows.small[idx] >= STIFF_STEPS)
        if over.any():
            self.fail(rows, idx[over], lambda i: f"work bound: more than {rows.budget[i]} derivative evaluations by "
                                                 f"t = {rows.t[i]:.4g} s of {duration:g} s; the motion is too fast "
                                                 "for a run this long (a shorter run, or check the mass and inertia)")
        if runaway.any():
            self.fail(rows, idx[runaway], lambda i: f"work bound: {rows.nfev[i]} derivative evaluations took the run "
                                                    f"only to t = {rows.t[i]:.4g} s; all {duration:g} s would need "
                                                    f"about {rows.nfev[i] * duration / rows.t[i]:.2g}, more than "
                                                    f"{rows.budget[i]} (a shorter run, or check the mass and inertia)")
        if stiff.any():
            self.fail(rows, idx[stiff], lambda i: f"stiff: the step size fell below {MIN_STEP_S:g} s at t = "
                                                  f"{rows.t[i]:.6g} s and stayed there for {STIFF_STEPS} steps; the "
                                                  "model has time scales far shorter than an aircraft's (check the "
                                                  "mass and inertia)")


def _rms(v: NDArray) -> NDArray:
    return np.sqrt((v * v).sum(axis=1) / v.shape[1])


def _dense_coefficients(K: NDArray, y_old: NDArray, y_new: NDArray, f_new: NDArray, h: NDArray) -> NDArray:
    """DOP853's interpolant (7, m, 6) over each row's step (scipy's ``_dense_output_impl``)."""
    hc = h[:, None]
    delta = y_new - y_old
    F = np.empty((7, *y_old.shape))
    F[0] = delta
    F[1] = hc * K[0] - delta
    F[2] = 2 * delta - hc * (f_new + K[0])
    F[3:] = hc * np.tensordot(_D, K, axes=1)
    return F


def _dense_at(F: NDArray, y_old: NDArray, x: NDArray) -> NDArray:
    """The interpolant at fractions `x` (k,) of one row's step (F: (7, 6)): states (k, 6)."""
    xc = x[:, None]
    y = np.zeros((x.size, 6))
    for i, f in enumerate(F[::-1]):
        y += f
        y *= xc if i % 2 == 0 else 1 - xc
    return y + y_old


def _sample(rows: _Rows, acc: NDArray, t_stop: NDArray, F: NDArray, y_old: NDArray, t_old: NDArray, h: NDArray,
            t_eval: NDArray, out_y: NDArray) -> None:
    """Every accepted row's samples in (its last sample, t_stop] from its interpolant."""
    first = rows.next_sample[acc]
    last = np.searchsorted(t_eval, t_stop, side="right")
    count = last - first
    have = np.flatnonzero(count > 0)
    if not have.size:
        return
    reps = count[have]
    which = np.repeat(have, reps)
    offsets = np.arange(reps.sum()) - np.repeat(np.cumsum(reps) - reps, reps)
    cols = first[which] + offsets
    x = ((t_eval[cols] - t_old[which]) / h[which])[:, None]
    Fw = F[:, which]
    y = np.zeros((which.size, 6))
    for i, f in enumerate(Fw[::-1]):
        y += f
        y *= x if i % 2 == 0 else 1 - x
    out_y[acc[which], cols] = y + y_old[which]
    rows.next_sample[acc[have]] = last[have]


def _locate(guards: Guards, F: NDArray, y_old: NDArray, t_old: float, h: float) -> tuple[int, float, NDArray]:
    """The earliest downward zero of the row's guards in its step (Brent on the interpolant, as the driver)."""
    eps = 4 * np.finfo(float).eps

    def state(t: float) -> NDArray:
        return _dense_at(F, y_old, np.array([(t - t_old) / h]))

    g0, g1 = guards(y_old[None, :])[0], guards(state(t_old + h))[0]
    best: tuple[float, int] | None = None

    def guard(k: int) -> Callable[[float], float]:
        return lambda s: float(guards(state(s))[0, k])

    for k in np.flatnonzero((g0 >= 0) & (g1 <= 0)).tolist():
        root = brentq(guard(k), t_old, t_old + h, eps, eps)
        if best is None or root < best[0]:
            best = (root, k)
    if best is None:  # the interpolant at the step's end did not cross (rounding): the end is the event
        best = (t_old + h, int(np.argmin(g1)))
    return best[1], best[0], state(best[0])[0]


# --------------------------------------------------------------------------- the public entry

def simulate_batch(
    ac: Aircraft,
    starts: Sequence[TrimStart | StateStart],
    inputs: Sequence[ControlInputs] | None = None,
    x_cm: ArrayLike | None = None,
    duration_s: float = 100.0,
    dt_s: float = 0.1,
    exact_moment: bool = False,
    progress: Progress | None = None,
    max_evaluations: int = MAX_EVALUATIONS,
    wind: Wind | None = None,
) -> tuple[Trajectory | AerotoolError, ...]:
    """Fly many free flights of one aircraft together (4.16 with 4.15), one array integration.

    Flight ``i`` starts from ``starts[i]`` with ``inputs[i]`` at mass centre ``x_cm[i]``
    (fractions of cbar; default the aircraft's) through `wind`, and is what
    :func:`aerotool.core.simulate.simulate` gives for it, to the integration's accuracy
    (each flight takes its own steps and restarts where the single flight restarts; see
    the module notes). The trims of all :class:`TrimStart` flights are solved together
    (:func:`aerotool.core.trim.trim_many`).

    Parameters
    ----------
    inputs : sequence of ControlInputs, optional
        Per flight (signals and schedules); None: no inputs.
    wind : Wind, optional
        The air mass every flight flies through, made into each flight's field at its
        starting height and airspeed as a single run does. Turbulence without a seed gets
        one drawn here, the same for every flight (each flight's trajectory reports it).
    duration_s, dt_s, exact_moment, progress, max_evaluations
        As :func:`~aerotool.core.simulate.simulate`; the work bound is per flight and
        `progress` reports the time reached by the slowest flight.

    Returns
    -------
    tuple
        Per flight its :class:`Trajectory`, or the error that kept it from one: the
        :class:`NoSolutionError` of its trim, the :class:`InputError` of a starting state
        outside the model, the :class:`SimulationError` of a failed integration. The others
        are flown either way.

    Raises
    ------
    ParameterError
        Mismatched lengths or bad times.
    """
    n = len(starts)
    flights_inputs = list(inputs) if inputs is not None else [ControlInputs()] * n
    xs = np.full(n, ac.x_cm) if x_cm is None else np.broadcast_to(np.asarray(x_cm, dtype=float), (n,)).copy()
    if len(flights_inputs) != n:
        raise ParameterError("inputs", f"expected one ControlInputs per flight ({n}), got {len(flights_inputs)}")
    t_eval = sample_times(duration_s, dt_s)
    aircraft = [ac.with_cm(float(x), None) for x in xs]
    out: list[Any] = _begun(aircraft, starts, flights_inputs, _trims(ac, starts, xs, exact_moment))
    flown = [i for i, f in enumerate(out) if isinstance(f, _Flight)]
    if flown:
        flights = _Batch(ac, [aircraft[i] for i in flown], [out[i] for i in flown], xs[flown], exact_moment,
                         (duration_s, dt_s), None if wind is None else wind.seeded())
        for i, result in zip(flown, flights.fly(t_eval, progress, max_evaluations), strict=True):
            out[i] = result
    if progress is not None:
        progress(duration_s, duration_s)
    return tuple(out)


@dataclass(frozen=True, eq=False)
class _Batch:
    """The flights of a batch that start (trimmed, starting state checked), ready to fly together."""

    ac: Aircraft
    aircraft: list[Aircraft]
    flights: list[_Flight]
    x_cm: NDArray
    exact_moment: bool
    times: tuple[float, float]
    wind: Wind | None

    def fields(self) -> list[WindField | None]:
        """Each flight's wind field, as its single run makes it (one per starting height and airspeed)."""
        if self.wind is None or self.wind.still:
            return [None] * len(self.flights)
        made: dict[tuple[float, float], WindField] = {}
        for f in self.flights:
            key = (float(f.y0[5]), float(f.y0[0]))
            if key not in made:
                made[key] = self.wind.field(key[0], key[1], self.times[0])
        return [made[(float(f.y0[5]), float(f.y0[0]))] for f in self.flights]

    def fly(self, t_eval: NDArray, progress: Progress | None,
            max_evaluations: int) -> list[Trajectory | SimulationError]:
        """Integrate them as one array; each flight's trajectory, or its integration's failure."""
        duration_s = self.times[0]
        fields = self.fields()
        edges = [segment_edges(f.inputs, field, duration_s) for f, field in zip(self.flights, fields, strict=True)]
        controls = batch_controls([(f.inputs, f.elevator0_rad, f.throttle0) for f in self.flights], edges)
        air = BatchAir.of([f for f in fields if f is not None]) if fields[0] is not None else None
        budgets = np.array([max_evaluations + _restart_allowance(field, duration_s) for field in fields])
        kinds, guards = _guards(self.ac)
        result = fly_batch(self.ac, np.array([f.y0 for f in self.flights]), controls, t_eval, ATOL, RTOL, guards,
                           self.exact_moment, self.x_cm, budgets, progress, air)
        table = alpha_range(self.ac.aero)
        out: list[Trajectory | SimulationError] = []
        for j, flight in enumerate(self.flights):
            failure = result.failures[j]
            if failure is not None:
                out.append(failure)
                continue
            stop = result.stop[j]
            events = () if stop is None else (make_event(kinds[stop[0]], stop[1], stop[2], table),)
            state = result.state[j]
            if events:
                state[-1] = events[0].state
            out.append(_trajectory(self.aircraft[j], flight, self.exact_moment, self.times, result.t_s[j], state,
                                   events, int(result.evaluations[j]), fields[j]))
        return out


def _begun(aircraft: Sequence[Aircraft], starts: Sequence[TrimStart | StateStart], inputs: Sequence[ControlInputs],
           trims: Sequence[TrimResult | NoSolutionError | None]) -> list[_Flight | AerotoolError]:
    """Each flight's start (:func:`_begin`), or why it has none: no trim, or a starting state outside the model."""
    out: list[_Flight | AerotoolError] = []
    for ac, start, signals, trim_result in zip(aircraft, starts, inputs, trims, strict=True):
        if isinstance(trim_result, NoSolutionError):
            out.append(trim_result)
            continue
        try:
            out.append(_begin(ac, start, trim_result, signals))
        except InputError as exc:
            out.append(exc)
    return out


def _begin(ac: Aircraft, start: TrimStart | StateStart, trim_result: TrimResult | None,
           inputs: ControlInputs) -> _Flight:
    """A flight's starting state and base controls (its trim already solved), checked as a single run's."""
    if isinstance(start, TrimStart):
        assert trim_result is not None
        p = trim_result.solution
        y0 = np.array([p.V_ft_s, p.alpha_rad, p.theta_rad, 0.0, 0.0, start.h_ft])
        y0 = y0 + np.asarray(start.perturbation, dtype=float)
        flight = _Flight(trim_result, inputs, y0, p.elevator_rad, p.throttle)
    else:
        y0 = np.asarray(start.state, dtype=float) + np.asarray(start.perturbation, dtype=float)
        flight = _Flight(None, inputs, y0, start.elevator_rad, start.throttle)
    _check_start(ac, flight.y0)
    return flight


def _trims(ac: Aircraft, starts: Sequence[TrimStart | StateStart], xs: NDArray,
           exact_moment: bool) -> list[TrimResult | NoSolutionError | None]:
    """Every TrimStart's trim, solved together per kind of spec and height (:func:`trim_many`)."""
    out: list[TrimResult | NoSolutionError | None] = [None] * len(starts)
    groups: dict[tuple[Any, ...], list[int]] = {}
    for i, s in enumerate(starts):
        if isinstance(s, TrimStart):
            key = (tuple(sorted(s.spec.fixed)), s.h_ft)
            groups.setdefault(key, []).append(i)
    fields = {"V": "V_ft_s", "gamma": "gamma_rad", "elevator": "elevator_rad", "throttle": "throttle"}
    for (names, h_ft), members in groups.items():
        specs = [replace(starts[i].spec, exact_moment=exact_moment) for i in members]  # type: ignore[union-attr]
        varying = {fields[k]: np.array([sp.fixed[k] for sp in specs]) for k in names}
        rows = trim_many(ac, specs[0], varying=varying, x_cm=xs[members], h_ft=h_ft)
        for j, i in enumerate(members):
            point = rows.point(j)
            if point is None:
                out[i] = NoSolutionError(rows.reason[j] or "no trim")
                continue
            out[i] = TrimResult(aircraft=rows.aircraft, kind=rows.kind[j], spec=rows.spec_of(j), solution=point,
                                other_solutions=rows.other_solutions[j], x_cm=float(rows.x_cm[j]),
                                static_margin=float(rows.static_margin[j]), h_ft=rows.h_ft,
                                rho_slug_ft3=rows.rho_slug_ft3, throttle_unit=rows.throttle_unit,
                                warnings=rows.warnings[j])
    return out


def _guards(ac: Aircraft) -> tuple[list[EventKind], Guards]:
    """The single run's stops (:func:`aerotool.core.simulate._flight_crossings`, same kinds, same order) on arrays."""
    kinds, _ = _flight_crossings(ac)
    edges = alpha_range(ac.aero)
    lo, hi = edges if edges is not None else (-math.inf, math.inf)
    columns: dict[str, Callable[[NDArray], NDArray]] = {
        "ground": lambda y: y[:, 5],
        "speed": lambda y: y[:, 0] - V_MIN_FT_S,
        "alpha": lambda y: ALPHA_MAX_RAD - np.abs(y[:, 1]),
        "table": lambda y: np.minimum(y[:, 1] - lo, hi - y[:, 1]),
        "ceiling": lambda y: ISA_CEILING_FT - y[:, 5],
    }
    chosen = [columns[k] for k in kinds]

    def guards(y: NDArray) -> NDArray:
        return np.stack([g(y) for g in chosen], axis=1)

    return kinds, guards

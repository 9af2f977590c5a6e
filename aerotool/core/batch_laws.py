"""The controls and the air of many flights at once, for the batched integration (:mod:`aerotool.core.batch_flight`).

Every flight of a batch has its own smooth segments: the times where its inputs jump,
where its gusts start and end (a gust given as a distance lasts as long as that flight
takes to fly it) and the knots of its turbulence series (generated for that flight's
starting height and airspeed). Between two of its breakpoints a flight's controls are a
constant (the signals of :mod:`aerotool.core.inputs` added to the base controls) plus,
with a schedule, the schedule's interpolant; its wind is the steady part, the shear,
the gusts active on that segment and the turbulence interpolant. This module evaluates
all of them for any rows of the batch at each row's own time, as arrays, with the
arithmetic of the single flight's :meth:`ControlInputs.segment
<aerotool.core.inputs.ControlInputs.segment>` and :meth:`WindField.evaluator
<aerotool.core.wind.WindField.evaluator>` (the same one-sided values at a segment's ends,
the same gust and Hermite formulas), so that a batched flight takes the single flight's steps.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from aerotool.core.dynamics import AirMass
from aerotool.core.inputs import ControlInputs, Schedule
from aerotool.core.wind import WindField


def segment_edges(inputs: ControlInputs, field: WindField | None, duration_s: float) -> NDArray:
    """0, every breakpoint of a flight's inputs and wind inside the run, and the end: its segments' edges."""
    breaks = set(inputs.breakpoints(duration_s)) | (set(field.breakpoints(duration_s)) if field is not None else set())
    return np.array([0.0, *sorted(breaks), duration_s])


@dataclass(frozen=True, eq=False)
class _Scheduled:
    """One schedule column driving one control of some flights: its knots and each segment's end values."""

    control: int
    """0: elevator, 1: throttle."""
    flights: NDArray
    """(n,) bool: the flights this column drives."""
    knots: NDArray
    values: NDArray
    start: NDArray
    """(n, k): the value at each segment's start, from the right (0 for flights it does not drive)."""
    end: NDArray
    """(n, k): the value at each segment's end, from the left."""


@dataclass(frozen=True, eq=False)
class BatchControls:
    """The controls of every flight on each of its smooth segments.

    Attributes
    ----------
    edges_s : ndarray, shape (n, k + 1)
        Per flight: 0, its breakpoints, the run's end; padded with the end after its last segment.
    segments : ndarray of int, shape (n,)
        How many segments each flight has.
    elevator_rad, throttle : ndarray, shape (n, k)
        The constant part of each control on each segment: the base control plus the
        signals, or the signals alone where a schedule gives that control.
    schedules : tuple
        The schedule columns that add to them (none without a schedule).
    """

    edges_s: NDArray
    segments: NDArray
    elevator_rad: NDArray
    throttle: NDArray
    schedules: tuple[_Scheduled, ...] = ()

    def at(self, idx: NDArray, seg: NDArray, t: NDArray) -> tuple[NDArray, NDArray]:
        """Elevator (rad) and throttle of rows `idx` on their segments `seg` at their times `t` (inside them)."""
        el, th = self.elevator_rad[idx, seg], self.throttle[idx, seg]
        if not self.schedules:
            return el, th
        el, th = el.copy(), th.copy()
        a, b = self.edges_s[idx, seg], self.edges_s[idx, seg + 1]
        for s in self.schedules:
            rows = s.flights[idx]
            if not rows.any():
                continue
            r, tr = idx[rows], t[rows]
            inner = np.interp(tr, s.knots, s.values)
            value = np.where(tr <= a[rows], s.start[r, seg[rows]], np.where(tr >= b[rows], s.end[r, seg[rows]], inner))
            (el if s.control == 0 else th)[rows] += value
        return el, th


def batch_controls(laws: Sequence[tuple[ControlInputs, float, float]], edges: Sequence[NDArray]) -> BatchControls:
    """:class:`BatchControls` of flights given as (inputs, base elevator, base throttle) with their segment edges."""
    n = len(laws)
    k = max((e.size - 1 for e in edges), default=1)
    E = np.empty((n, k + 1))
    for i, e in enumerate(edges):
        E[i, :e.size], E[i, e.size:] = e, e[-1]
    mids = 0.5 * (E[:, :-1] + E[:, 1:])
    el, th = np.empty((n, k)), np.empty((n, k))
    columns: dict[tuple[int, int], list[int]] = {}
    schedules: dict[int, Schedule] = {}
    for i, (inputs, el0, th0) in enumerate(laws):
        el_add, th_add = np.zeros(k), np.zeros(k)
        for s in inputs.elevator:
            el_add = el_add + s.values(mids[i])
        for s in inputs.throttle:
            th_add = th_add + s.values(mids[i])
        sched = inputs.schedule
        el_scheduled = sched is not None and sched.elevator_rad is not None
        th_scheduled = sched is not None and sched.throttle is not None
        el[i] = el_add if el_scheduled else el0 + el_add
        th[i] = th_add if th_scheduled else th0 + th_add
        if sched is not None:
            schedules[id(sched)] = sched
            for control, given in ((0, el_scheduled), (1, th_scheduled)):
                if given:
                    columns.setdefault((id(sched), control), []).append(i)
    parts = tuple(_scheduled(schedules[key], control, rows, E) for (key, control), rows in columns.items())
    return BatchControls(E, np.array([e.size - 1 for e in edges], dtype=int), el, th, parts)


def _scheduled(sched: Schedule, control: int, rows: list[int], E: NDArray) -> _Scheduled:
    """A schedule column with its one-sided values at the edges of the segments of flights `rows`."""
    values = np.asarray(sched.elevator_rad if control == 0 else sched.throttle, dtype=float)
    knots = np.asarray(sched.t_s, dtype=float)
    n, k = E.shape[0], E.shape[1] - 1
    flights = np.zeros(n, dtype=bool)
    flights[rows] = True
    start, end = np.zeros((n, k)), np.zeros((n, k))
    left, right = _limits(knots, values, E[rows])
    start[rows], end[rows] = right[:, :-1], left[:, 1:]
    return _Scheduled(control, flights, knots, values, start, end)


def _limits(knots: NDArray, values: NDArray, t: NDArray) -> tuple[NDArray, NDArray]:
    """Left and right limits of the interpolant at times `t` (:meth:`Schedule.limits`, on arrays)."""
    lo = np.searchsorted(knots, t, side="left")
    hi = np.searchsorted(knots, t, side="right")
    smooth = np.interp(t, knots, values)
    at_knot = lo < hi
    left = np.where(at_knot, values[np.minimum(lo, knots.size - 1)], smooth)
    right = np.where(at_knot, values[np.maximum(hi - 1, 0)], smooth)
    return left, right


@dataclass(frozen=True, eq=False)
class _Hermite:
    """Every flight's turbulence series and slopes: the C1 Hermite interpolant of each, on arrays.

    ``knots[i, k]`` holds flight i's (u, w) at its k-th sample and their slopes there
    (padded after its last sample).
    """

    knots: NDArray
    dt: NDArray
    last: NDArray

    def at(self, idx: NDArray, t: NDArray) -> tuple[NDArray, NDArray, NDArray, NDArray]:
        """u, w (ft/s) and their rates of rows `idx` at times `t` (the single flight's formulas, element-wise)."""
        dt, last = self.dt[idx], self.last[idx]
        x = np.minimum(np.maximum(t / dt, 0.0), last + 1.0)
        k = np.minimum(x.astype(int), last)
        s = x - k
        s2, s3 = s * s, s * s * s
        h00, h10, h01, h11 = 2 * s3 - 3 * s2 + 1, (s3 - 2 * s2 + s) * dt, -2 * s3 + 3 * s2, (s3 - s2) * dt
        d00, d10, d01, d11 = (6 * s2 - 6 * s) / dt, 3 * s2 - 4 * s + 1, (-6 * s2 + 6 * s) / dt, 3 * s2 - 2 * s
        a, b = self.knots[idx, k], self.knots[idx, k + 1]  # (m, 4): u, w, u', w' at the knots around t
        y0, m0, y1, m1 = a[:, :2], a[:, 2:], b[:, :2], b[:, 2:]
        value = h00[:, None] * y0 + h10[:, None] * m0 + h01[:, None] * y1 + h11[:, None] * m1
        rate = d00[:, None] * y0 + d10[:, None] * m0 + d01[:, None] * y1 + d11[:, None] * m1
        return value[:, 0], value[:, 1], rate[:, 0], rate[:, 1]


def _padded(rows: Sequence[NDArray]) -> NDArray:
    size = max(r.size for r in rows)
    out = np.empty((len(rows), size))
    for i, r in enumerate(rows):
        out[i, :r.size], out[i, r.size:] = r, r[-1]
    return out


@dataclass(frozen=True, eq=False)
class BatchAir:
    """The air mass of every flight (one :class:`WindField` each), evaluated for many rows at once.

    Attributes
    ----------
    headwind_ft_s, up_ft_s, shear_1_s, h_ref_ft : ndarray, shape (n,)
        Each flight's steady wind, shear and the height where the headwind is its steady value.
    gust_amplitude_ft_s, gust_start_s, gust_duration_s, gust_end_s : ndarray, shape (n, g)
        Each flight's discrete gusts (their durations flown at its starting airspeed).
    gust_horizontal : ndarray of bool, shape (g,)
        Which gusts are along the flight (u); the others are vertical (w).
    turbulence : _Hermite or None
    """

    headwind_ft_s: NDArray
    up_ft_s: NDArray
    shear_1_s: NDArray
    h_ref_ft: NDArray
    gust_amplitude_ft_s: NDArray
    gust_start_s: NDArray
    gust_duration_s: NDArray
    gust_end_s: NDArray
    gust_horizontal: NDArray
    turbulence: _Hermite | None = None

    @classmethod
    def of(cls, fields: Sequence[WindField]) -> BatchAir:
        """The batch of `fields` (one per flight, all made from one :class:`~aerotool.core.wind.Wind`)."""
        def per_flight(get: object) -> NDArray:
            return np.array([[getattr(g, str(get)) for g in f.gusts] for f in fields], dtype=float).reshape(
                len(fields), len(fields[0].gusts))

        series = [f.turbulence for f in fields]
        turbulence = None
        if all(s is not None for s in series):
            from aerotool.core.turbulence import hermite_slopes

            s_ok = [s for s in series if s is not None]
            knots = np.stack([_padded([s.u_ft_s for s in s_ok]), _padded([s.w_ft_s for s in s_ok]),
                              _padded([hermite_slopes(s.u_ft_s, s.step_s) for s in s_ok]),
                              _padded([hermite_slopes(s.w_ft_s, s.step_s) for s in s_ok])], axis=-1)
            turbulence = _Hermite(knots, np.array([s.step_s for s in s_ok]),
                                  np.array([s.u_ft_s.size - 2 for s in s_ok]))
        first = fields[0]
        return cls(np.array([f.wind.headwind_ft_s for f in fields]), np.array([f.wind.up_ft_s for f in fields]),
                   np.array([f.wind.shear_1_s for f in fields]), np.array([f.h_ref_ft for f in fields]),
                   per_flight("amplitude_ft_s"), per_flight("start_s"), per_flight("duration_s"), per_flight("end_s"),
                   np.array([g.axis == "u" for g in first.gusts], dtype=bool), turbulence)

    def at(self, idx: NDArray, seg: NDArray, edges_s: NDArray, t: NDArray,
           h: NDArray) -> tuple[NDArray, NDArray, NDArray, NDArray, NDArray]:
        """(H, W_up, dH/dt, dW_up/dt, dH/dh) of rows `idx` on their segments `seg` (of `edges_s`) at times `t`,
        heights `h`.

        As :meth:`WindField.evaluator <aerotool.core.wind.WindField.evaluator>`: a gust counts
        on a segment it overlaps, with its cosine shape and exact rate.
        """
        u, w, du, dw = (np.zeros(idx.size) for _ in range(4))
        if self.gust_horizontal.size:
            a, b = edges_s[idx, seg], edges_s[idx, seg + 1]
            start, dur = self.gust_start_s[idx], self.gust_duration_s[idx]
            on = (start < b[:, None]) & (self.gust_end_s[idx] > a[:, None])
            amp = np.where(on, self.gust_amplitude_ft_s[idx], 0.0)
            phase = 2.0 * math.pi * (t[:, None] - start) / dur
            value = 0.5 * amp * (1.0 - np.cos(phase))
            rate = math.pi * amp / dur * np.sin(phase)
            for j, horizontal in enumerate(self.gust_horizontal.tolist()):
                if horizontal:
                    u, du = u + value[:, j], du + rate[:, j]
                else:
                    w, dw = w + value[:, j], dw + rate[:, j]
        if self.turbulence is not None:
            tu, tw, tdu, tdw = self.turbulence.at(idx, t)
            u, w, du, dw = u + tu, w + tw, du + tdu, dw + tdw
        shear = self.shear_1_s[idx]
        return self.headwind_ft_s[idx] + shear * (h - self.h_ref_ft[idx]) + u, self.up_ft_s[idx] + w, du, dw, shear

    def air_mass(self, idx: NDArray, seg: NDArray, edges_s: NDArray, t: NDArray, y: NDArray) -> AirMass:
        """The :class:`~aerotool.core.dynamics.AirMass` of rows `idx` in states `y` (m, 6): the wind and its
        acceleration on each row's air-relative axes (:func:`aerotool.core.dynamics.scalar_wind_derivative`)."""
        H, up, dH_dt, dup_dt, dH_dh = self.at(idx, seg, edges_s, t, y[:, 5])
        gamma = y[:, 2] - y[:, 1]
        sg, cg = np.sin(gamma), np.cos(gamma)
        wx_dot = -(dH_dt + dH_dh * (y[:, 0] * sg + up))
        return AirMass(H, up, wx_dot * cg + dup_dt * sg, wx_dot * sg - dup_dt * cg)

"""The air mass the aircraft flies through: steady wind, linear shear, discrete 1-cos gusts, turbulence.

:class:`Wind` is the frozen description (what the user asked for); :meth:`Wind.field` turns
it into a :class:`WindField` for one run (the turbulence realized from its seed, lengths
given as distances turned into durations), which evaluates the wind at (t, h).

Components are in earth axes, in the vertical plane of the flight:

- ``headwind`` H (ft/s): the horizontal wind blowing AGAINST the direction of flight
  (the +p direction); the air moves at -H along p. A tailwind is a negative headwind.
- ``up`` (ft/s): the vertical wind, positive upwards (an updraft).

The total is H(t, h) = headwind + shear (h - h_ref) + u_gust(t) + u_turbulence(t) and
W_up(t) = up + w_gust(t) + w_turbulence(t). How it enters the equations of motion (the
state keeps V and alpha relative to the AIR) is in :mod:`aerotool.core.dynamics`
(:func:`~aerotool.core.dynamics.scalar_wind_derivative`) and docs/wind.md.

A discrete gust, MIL-F-8785C 3.7.4 (the "1 - cosine" shape), of amplitude A starting at t0
and lasting tau: g(t) = A/2 (1 - cos(2 pi (t - t0) / tau)) for t0 <= t <= t0 + tau, else 0;
it rises to A at half its length and returns to 0. A length given as a distance d is flown
at the starting airspeed V0 (the gust is frozen in the air mass): tau = d / V0.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from aerotool.core.errors import ParameterError
from aerotool.core.turbulence import Turbulence, TurbulenceSeries, realize

GustAxis = Literal["u", "w"]
"""u: horizontal (headwind +), w: vertical (up +)."""

WindSample = tuple[float, float, float, float, float]
"""(H, W_up, dH/dt at fixed h, dW_up/dt, dH/dh): headwind and updraft (ft/s), their rates (ft/s^2), the shear (1/s)."""


@dataclass(frozen=True)
class Gust:
    """A discrete 1-cos gust (MIL-F-8785C 3.7.4; module notes).

    Attributes
    ----------
    axis : {"u", "w"}
        Horizontal (headwind +) or vertical (up +).
    amplitude_ft_s : float
        Peak value (ft/s), reached half-way.
    start_s : float
        When the aircraft enters it (s, >= 0).
    duration_s : float or None
        Its whole length in time (s, > 0); or give `length_ft`. Given both, the duration
        is flown (the length is the distance it was made from, see :meth:`timed`).
    length_ft : float or None
        Its whole length as a distance (ft, > 0), flown at the starting airspeed.
    """

    axis: GustAxis
    amplitude_ft_s: float
    start_s: float
    duration_s: float | None = None
    length_ft: float | None = None

    def __post_init__(self) -> None:
        if self.axis not in ("u", "w"):
            raise ParameterError("gusts", f"expected the axis u or w, got {self.axis!r}")
        if not (math.isfinite(self.amplitude_ft_s) and math.isfinite(self.start_s)):
            raise ParameterError("gusts", "the amplitude and the start time must be finite")
        if self.start_s < 0:
            raise ParameterError("gusts", f"the start time must be >= 0 s, got {self.start_s:g} s")
        if self.duration_s is None and self.length_ft is None:
            raise ParameterError("gusts", "give the gust's length as a duration or as a distance")
        for size in (self.duration_s, self.length_ft):
            if size is not None and not (math.isfinite(size) and size > 0):
                raise ParameterError("gusts", f"the gust's length must be positive, got {size:g}")

    def timed(self, V0_ft_s: float) -> Gust:
        """The same gust with its duration (a distance is flown at `V0_ft_s`)."""
        if self.duration_s is not None:
            return self
        assert self.length_ft is not None
        return Gust(self.axis, self.amplitude_ft_s, self.start_s, self.length_ft / V0_ft_s, self.length_ft)

    @property
    def end_s(self) -> float:
        assert self.duration_s is not None
        return self.start_s + self.duration_s

    def values(self, t_s: ArrayLike) -> tuple[NDArray, NDArray]:
        """Value (ft/s) and rate (ft/s^2) at `t_s` (a timed gust)."""
        assert self.duration_s is not None
        t = np.asarray(t_s, dtype=float)
        phase = 2.0 * math.pi * (t - self.start_s) / self.duration_s
        on = (t >= self.start_s) & (t <= self.end_s)
        value = np.where(on, 0.5 * self.amplitude_ft_s * (1.0 - np.cos(phase)), 0.0)
        rate = np.where(on, math.pi * self.amplitude_ft_s / self.duration_s * np.sin(phase), 0.0)
        return value, rate


@dataclass(frozen=True)
class Wind:
    """The wind of a run, as asked for (frozen description; see the module notes for the signs).

    Attributes
    ----------
    headwind_ft_s : float
        Steady horizontal wind against the flight (+), at the height `h_ref_ft`.
    up_ft_s : float
        Steady vertical wind (+ up).
    shear_1_s : float
        dH/dh: the headwind's growth per foot of height (ft/s per ft = 1/s).
    h_ref_ft : float or None
        Where the headwind is `headwind_ft_s` (default: the starting height).
    gusts : tuple of Gust
    turbulence : Turbulence or None
    """

    headwind_ft_s: float = 0.0
    up_ft_s: float = 0.0
    shear_1_s: float = 0.0
    h_ref_ft: float | None = None
    gusts: tuple[Gust, ...] = ()
    turbulence: Turbulence | None = None

    def __post_init__(self) -> None:
        for name, value in (("wind_ft_s", self.headwind_ft_s), ("wind_ft_s", self.up_ft_s),
                            ("wind_shear", self.shear_1_s)):
            if not math.isfinite(value):
                raise ParameterError(name, f"expected a finite value, got {value:g}")

    @property
    def still(self) -> bool:
        """No wind at all: the run is the still-air one."""
        return (self.headwind_ft_s == 0 and self.up_ft_s == 0 and self.shear_1_s == 0 and not self.gusts
                and self.turbulence is None)

    def seeded(self) -> Wind:
        """This wind with its turbulence's seed fixed (one drawn if it has none), so that every run meets one field.

        Flights that should fly the same turbulence (a batch) take the wind seeded once.
        """
        t = self.turbulence
        if t is None or t.seed is not None:
            return self
        import secrets

        return replace(self, turbulence=replace(t, seed=secrets.randbelow(2**31)))

    def field(self, h0_ft: float, V0_ft_s: float, duration_s: float) -> WindField:
        """The wind of one run starting at height `h0_ft` and airspeed `V0_ft_s` (turbulence realized)."""
        series = None if self.turbulence is None else realize(self.turbulence, h0_ft, V0_ft_s, duration_s)
        return WindField(
            wind=self, h_ref_ft=h0_ft if self.h_ref_ft is None else self.h_ref_ft, V0_ft_s=V0_ft_s,
            gusts=tuple(g.timed(V0_ft_s) for g in self.gusts), turbulence=series,
        )


@dataclass(frozen=True, eq=False)
class WindField:
    """The wind of one run, evaluated at (t, h): steady + shear + gusts (timed) + a turbulence realization."""

    wind: Wind
    h_ref_ft: float
    V0_ft_s: float
    gusts: tuple[Gust, ...] = ()
    turbulence: TurbulenceSeries | None = field(default=None)

    @cached_property
    def _turbulence_at(self) -> Callable[[float], tuple[float, float, float, float]] | None:
        return self.turbulence.evaluator() if self.turbulence is not None else None

    def breakpoints(self, t_end_s: float) -> tuple[float, ...]:
        """Where the wind is not smooth, inside (0, t_end_s): gust starts and ends, the turbulence's knots.

        Between two of them the wind is analytic in t (a cosine, a cubic), so the integrator
        restarted at each takes full steps instead of resolving kinks.
        """
        times = {t for g in self.gusts for t in (g.start_s, g.end_s)}
        if self.turbulence is not None:
            step = self.turbulence.step_s
            times.update((step * np.arange(1, math.ceil(t_end_s / step))).tolist())
        return tuple(sorted(t for t in times if 0.0 < t < t_end_s))

    def gust_components(self, t_s: ArrayLike) -> tuple[NDArray, NDArray]:
        """The time-varying part (discrete gusts + turbulence), u (headwind +) and w (up +), ft/s."""
        t = np.asarray(t_s, dtype=float)
        u = np.zeros_like(t)
        w = np.zeros_like(t)
        for g in self.gusts:
            value = g.values(t)[0]
            if g.axis == "u":
                u = u + value
            else:
                w = w + value
        if self.turbulence is not None:
            tu, tw = self.turbulence.sample(t)
            u, w = u + tu, w + tw
        return u, w

    def sample(self, t_s: ArrayLike, h_ft: ArrayLike) -> tuple[NDArray, NDArray]:
        """Headwind H and updraft W_up (ft/s) at times `t_s` and heights `h_ft`."""
        u, w = self.gust_components(t_s)
        h = np.asarray(h_ft, dtype=float)
        wind = self.wind
        return wind.headwind_ft_s + wind.shear_1_s * (h - self.h_ref_ft) + u, wind.up_ft_s + w

    def at(self, t_s: ArrayLike, h_ft: ArrayLike) -> tuple[NDArray, NDArray, NDArray, NDArray, float]:
        """Vectorized :data:`WindSample` at times `t_s` and heights `h_ft` (the integrator's values, for outputs)."""
        t = np.asarray(t_s, dtype=float)
        u, w, du, dw = (np.zeros_like(t) for _ in range(4))
        for g in self.gusts:
            value, rate = g.values(t)
            if g.axis == "u":
                u, du = u + value, du + rate
            else:
                w, dw = w + value, dw + rate
        if self.turbulence is not None:
            tu, tw, tdu, tdw = self.turbulence.sample_with_rates(t)
            u, w, du, dw = u + tu, w + tw, du + tdu, dw + tdw
        wind = self.wind
        H = wind.headwind_ft_s + wind.shear_1_s * (np.asarray(h_ft, dtype=float) - self.h_ref_ft) + u
        return H, wind.up_ft_s + w, du, dw, wind.shear_1_s

    def evaluator(self, a: float, b: float) -> Callable[[float, float], WindSample]:
        """A fast scalar ``f(t, h) -> (H, W_up, dH/dt, dW_up/dt, dH/dh)`` on the smooth piece [a, b].

        [a, b] must lie between two :meth:`breakpoints`: the gusts overlapping it are then
        active on all of it. The rates are the exact derivatives of the gust shapes and of
        the turbulence interpolant.
        """
        wind = self.wind
        H0, up, shear, h_ref = wind.headwind_ft_s, wind.up_ft_s, wind.shear_1_s, self.h_ref_ft
        active = [(g.axis == "u", g.amplitude_ft_s, g.start_s, g.duration_s) for g in self.gusts
                  if g.start_s < b and g.end_s > a]
        turb = self._turbulence_at
        cos, sin, two_pi = math.cos, math.sin, 2.0 * math.pi

        def f(t: float, h: float) -> WindSample:
            u = w = du = dw = 0.0
            for horizontal, amp, t0, tau in active:
                phase = two_pi * (t - t0) / tau  # type: ignore[operator]
                value = 0.5 * amp * (1.0 - cos(phase))
                rate = math.pi * amp / tau * sin(phase)  # type: ignore[operator]
                if horizontal:
                    u += value
                    du += rate
                else:
                    w += value
                    dw += rate
            if turb is not None:
                tu, tw, tdu, tdw = turb(t)
                u, w, du, dw = u + tu, w + tw, du + tdu, dw + tdw
            return H0 + shear * (h - h_ref) + u, up + w, du, dw, shear

        return f

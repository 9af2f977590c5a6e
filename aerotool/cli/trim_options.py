"""The trim options as `trim`, `sweep-cm`, `simulate` and `linearize` all take them."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from aerotool.cli import parsing, ranges
from aerotool.cli.options import Moment
from aerotool.core.aircraft import Aircraft
from aerotool.core.constants import DEG_PER_RAD, FT_LB_S_PER_HP
from aerotool.core.errors import InputError
from aerotool.core.trim import ELEVATOR_DOMAIN_RAD, GAMMA_DOMAIN_RAD
from aerotool.core.trim_spec import MAX_LOAD_FACTOR, TrimSpec
from aerotool.model import units as u


@dataclass(frozen=True)
class TrimOptions:
    """Raw command-line text of the trim options."""

    throttle: str | None = None
    speed: str | None = None
    glide: bool = False
    elevator: str | None = None
    gamma: str | None = None
    moment: Moment = Moment.approx
    load_factor: str | None = None


def throttle_value(ac: Aircraft, text: str) -> float:
    """Throttle in the model's unit: hp for the power model (``100``, ``75kW``), else 0..1."""
    if ac.propulsion.model == "power":
        value = parsing.quantity("--throttle", text, u.POWER, "hp") / FT_LB_S_PER_HP
    else:
        value = parsing.number("--throttle", text)
    if value < 0:
        raise InputError(f"--throttle: expected a throttle >= 0, got {text!r}")
    return value


def _bounded_angle(option: str, text: str | None, limit_rad: float, what: str) -> float | None:
    if text is None:
        return None
    value = parsing.angle_rad(option, text)
    if not abs(value) < limit_rad:
        raise InputError(f"{option}: expected {what} between {-math.degrees(limit_rad):g} and "
                         f"{math.degrees(limit_rad):g} deg, got {text!r}")
    return value


def resolve_spec(
    speed_ft_s: float | None = None,
    gamma_rad: float | None = None,
    elevator_rad: float | None = None,
    throttle: float | None = None,
    glide: bool = False,
    exact_moment: bool = False,
    load_factor: float = 1.0,
) -> TrimSpec:
    """The command line's defaults: exactly two fixed trim variables from what was given.

    ``--glide`` fixes throttle = 0 (and elevator = 0 if nothing else is given); one of
    speed, throttle or elevator alone means level flight (gamma = 0).
    """
    throttle_option = "--glide" if glide else "--throttle"
    if glide:
        if throttle is not None:
            raise InputError("--glide means throttle 0; do not give --throttle with it")
        throttle = 0.0
        if speed_ft_s is None and gamma_rad is None and elevator_rad is None:
            elevator_rad = 0.0
    given = {"V": speed_ft_s, "gamma": gamma_rad, "elevator": elevator_rad, "throttle": throttle}
    fixed = [k for k, v in given.items() if v is not None]
    if len(fixed) == 1 and fixed[0] != "gamma":
        gamma_rad = 0.0
        fixed.append("gamma")
    if len(fixed) != 2:
        names = {"V": "--speed", "gamma": "--gamma", "elevator": "--elevator", "throttle": throttle_option}
        got = ", ".join(names[k] for k in fixed) or "nothing"
        raise InputError(
            "trim fixes two of --speed, --gamma, --elevator, --throttle (or one of --speed, "
            f"--elevator, --throttle for level flight, or --glide); got {got}"
        )
    return TrimSpec(speed_ft_s, gamma_rad, elevator_rad, throttle, exact_moment, load_factor)


def trim_spec(ac: Aircraft, o: TrimOptions) -> TrimSpec:
    """Parse the options into a :class:`TrimSpec` (exit 2 on bad or conflicting values)."""
    return resolve_spec(
        speed_ft_s=None if o.speed is None else parsing.speed_ft_s("--speed", o.speed),
        gamma_rad=_bounded_angle("--gamma", o.gamma, GAMMA_DOMAIN_RAD, "a flight-path angle"),
        elevator_rad=_bounded_angle("--elevator", o.elevator, ELEVATOR_DOMAIN_RAD[1], "an elevator deflection"),
        throttle=None if o.throttle is None else throttle_value(ac, o.throttle),
        glide=o.glide,
        exact_moment=o.moment == Moment.exact,
        load_factor=1.0 if o.load_factor is None else parsing.number("--load-factor", o.load_factor),
    )


# --- lists and ranges of the trim quantities ---------------------------------------------------------------------

TRIM_RANGE_OPTIONS = ("speed", "gamma", "elevator", "throttle")
"""The trim options that take a list or range, in the order their axes vary (the first slowest)."""


@dataclass(frozen=True)
class TrimGrid:
    """The trim conditions of a run with lists or ranges: one spec, and per-condition values.

    Attributes
    ----------
    spec : TrimSpec
        What is fixed, with the first condition's values.
    axes : tuple of Axis
        The swept trim quantities and ``--x-cm`` (row keys ``V_ft_s``, ``gamma_deg``,
        ``elevator_deg``, ``throttle``, ``x_cm``), in :data:`TRIM_RANGE_OPTIONS` order then x_cm.
    varying : dict
        Per condition (the product of the axes): TrimSpec field name -> values (internal units).
    x_cm : ndarray or None
        Per-condition mass centres, or None for the aircraft's.
    size : int
        Conditions per aircraft variant, height and load factor.
    load_factors : Axis or None
        The ``--load-factor`` list or range (row key ``load_factor``): each value is one batch of
        the conditions above, as each height is; None for the one load factor of `spec`.
    """

    spec: TrimSpec
    axes: tuple[ranges.Axis, ...]
    varying: dict[str, NDArray]
    x_cm: NDArray | None
    size: int
    load_factors: ranges.Axis | None = None

    def specs(self) -> list[TrimSpec]:
        """The spec of each load factor in turn (just `spec` without a ``--load-factor`` list)."""
        if self.load_factors is None:
            return [self.spec]
        return [replace(self.spec, load_factor=n) for n in self.load_factors.values.tolist()]

    @property
    def pull_up(self) -> bool:
        """Some trim of the grid is a pull-up (a load factor other than 1): its rows carry the pull-up keys."""
        return any(s.load_factor != 1.0 for s in self.specs())


def _within(limit: float) -> Callable[[NDArray], NDArray]:
    """A check of values: |v| < limit."""
    return lambda v: np.abs(v) < limit


def _trim_axes(ac: Aircraft, o: TrimOptions) -> list[ranges.Axis]:
    """An axis per trim option given as a list or range, values checked as a single value is."""
    axes = []
    if ranges.is_multi(o.speed):
        assert o.speed is not None
        axes.append(ranges.option_axis("--speed", "V_ft_s", "airspeed V [ft/s]", o.speed, u.SPEED, "ft/s",
                                       check=lambda v: v > 0, expected="positive speeds"))
    for name, text, limit, what in (("gamma", o.gamma, GAMMA_DOMAIN_RAD, "flight-path angles"),
                                    ("elevator", o.elevator, ELEVATOR_DOMAIN_RAD[1], "elevator deflections")):
        if ranges.is_multi(text):
            assert text is not None
            label = "flight-path angle gamma [deg]" if name == "gamma" else "elevator [deg]"
            axes.append(ranges.option_axis(
                f"--{name}", f"{name}_deg", label, text, u.ANGLE, "deg", factor=DEG_PER_RAD,
                check=_within(limit),
                expected=f"{what} between {-math.degrees(limit):g} and {math.degrees(limit):g} deg"))
    if ranges.is_multi(o.throttle):
        assert o.throttle is not None
        power = ac.propulsion.model == "power"
        axis = ranges.option_axis("--throttle", "throttle", "throttle [hp]" if power else "throttle [0..1]",
                                  o.throttle, u.POWER if power else u.DIMENSIONLESS, "hp" if power else "",
                                  factor=1.0 / FT_LB_S_PER_HP if power else 1.0, check=lambda v: v >= 0,
                                  expected="throttles >= 0")
        axes.append(ranges.Axis(axis.option, axis.key, axis.values, axis.label, axis.values))
    return axes


_FIELDS = {"V_ft_s": "V_ft_s", "gamma_deg": "gamma_rad", "elevator_deg": "elevator_rad", "throttle": "throttle"}


def _load_factor_axis(text: str | None) -> ranges.Axis | None:
    """The ``--load-factor`` list or range (None for a single value), each checked as a single one is."""
    if not ranges.is_multi(text):
        return None
    assert text is not None
    return ranges.option_axis("--load-factor", "load_factor", "load factor n [g]", text, u.DIMENSIONLESS, "",
                              check=lambda v: (v > 0) & (v <= MAX_LOAD_FACTOR),
                              expected=f"load factors above 0 and at most {MAX_LOAD_FACTOR:g}")


def _check_pull_ups(grid: TrimGrid) -> None:
    """Every pull-up of the grid is trimmed in level flight (gamma 0), as a single ``--load-factor`` is (exit 2)."""
    pull_ups = [s for s in grid.specs() if s.load_factor != 1.0]  # each a TrimSpec checked as one trim's
    gammas = [a.internal for a in grid.axes if a.key == "gamma_deg"]
    if pull_ups and gammas and np.any(gammas[0] != 0.0):
        replace(pull_ups[0], gamma_rad=float(gammas[0][gammas[0] != 0.0][0]))  # raises: gamma = 0 for a pull-up


def trim_grid(ac: Aircraft, o: TrimOptions, x_cm: str | None = None) -> TrimGrid:
    """The conditions of `o` where some options are lists or ranges (``--speed 120:240:10``).

    Single values are read exactly as :func:`trim_spec` reads them; which two quantities
    are fixed follows the same rules. `x_cm` is the ``--x-cm`` text when it is a list or range.
    """
    axes = _trim_axes(ac, o)
    load_factors = _load_factor_axis(o.load_factor)
    first = {a.key: a.values[0] for a in axes}

    def one(name: str, text: str | None) -> str | None:  # a ranged option's first value, as text
        key = {"speed": "V_ft_s", "gamma": "gamma_deg", "elevator": "elevator_deg", "throttle": "throttle"}[name]
        if key not in first:
            return text
        return repr(float(first[key])) + ("hp" if name == "throttle" and ac.propulsion.model == "power" else "")

    load_factor = o.load_factor if load_factors is None else repr(float(load_factors.values[0]))
    spec = trim_spec(ac, TrimOptions(one("throttle", o.throttle), one("speed", o.speed), o.glide,
                                     one("elevator", o.elevator), one("gamma", o.gamma), o.moment, load_factor))
    if x_cm is not None:
        xs = ranges.option_values("--x-cm", x_cm, u.DIMENSIONLESS, "")
        from aerotool.cli.common import check_cm

        check_cm("--x-cm", float(np.max(np.abs(xs))))
        axes.append(ranges.Axis("--x-cm", "x_cm", xs, "x_cm [cbar, + fwd of R]", xs))
    size = ranges.grid_size(axes)
    ranges.check_size(size * (1 if load_factors is None else load_factors.values.size))
    product = ranges.grid(axes)
    varying = {_FIELDS[k]: v for k, v in product.items() if k != "x_cm"}
    grid = TrimGrid(spec, tuple(axes), varying, product.get("x_cm"), size, load_factors)
    _check_pull_ups(grid)
    return grid


@dataclass(frozen=True)
class Conditions:
    """Every trim condition of a run with lists or ranges: the aircraft variants, heights and trim grid.

    Attributes
    ----------
    variants : ranges.Variants
    grid : TrimGrid
        The trim options' conditions (per variant and height).
    heights : ndarray
        Heights (ft), one or the ``--altitude`` range.
    axes : tuple of ranges.Axis
        Every swept quantity: the ``--set`` keys, ``--altitude``, ``--load-factor``, the trim quantities
        and ``--x-cm``.
    total : int
        Rows of the run.
    """

    variants: ranges.Variants
    grid: TrimGrid
    heights: NDArray
    axes: tuple[ranges.Axis, ...]
    total: int

    def chunks(self, size: int) -> Iterator[ranges.Chunk]:
        """The conditions in batches of at most `size`: variants slowest, then heights, then the grid's order.

        For grids of one load factor (the commands other than ``trim`` take no ``--load-factor`` list)."""
        assert self.grid.load_factors is None, "chunks() covers one load factor"
        trim_values = ranges.grid_values(self.grid.axes)
        height_swept = any(a.key == "h_ft" for a in self.axes)
        for ac, one in zip(self.variants.aircraft, self.variants.sets):
            for h in self.heights.tolist():
                fixed = {**one.values, **({"h_ft": h} if height_swept else {})}
                for start in range(0, self.grid.size, size):
                    part = slice(start, min(start + size, self.grid.size))
                    per_row = {k: v[part].tolist() for k, v in trim_values.items()}
                    n = part.stop - part.start
                    values = [{**fixed, **{k: v[i] for k, v in per_row.items()}} for i in range(n)]
                    yield ranges.Chunk(ac, h, {k: v[part] for k, v in self.grid.varying.items()},
                                None if self.grid.x_cm is None else self.grid.x_cm[part], values)


def trim_conditions(ref: str, o: TrimOptions, sets: Sequence[str] | None, x_cm: str | None = None,
                    z_cm: str | None = None, altitude: str | None = None, density: str | None = None) -> Conditions:
    """The conditions of a command that trims over lists and ranges as ``trim`` does.

    ``--set`` lists and ranges make aircraft variants (:func:`aerotool.cli.ranges.load_variants`), ``--altitude``
    a list of heights, the trim options and ``--x-cm`` the trim grid
    (:func:`aerotool.cli.trim_options.trim_grid`); the product is checked against :data:`MAX_ROWS`.
    """
    heights = ranges.altitude_axis(altitude)
    x_ranged = ranges.is_multi(x_cm)
    variants = ranges.load_variants(ref, sets, None if x_ranged else x_cm, z_cm,
                                    "0" if heights is not None else altitude, density)
    tg = trim_grid(variants.aircraft[0], o, x_cm if x_ranged else None)
    hs = heights.internal if heights is not None else np.array([variants.h_ft])
    loads = [] if tg.load_factors is None else [tg.load_factors]
    axes = (*variants.axes, *([heights] if heights is not None else []), *loads, *tg.axes)
    total = len(variants.aircraft) * hs.size * len(tg.specs()) * tg.size
    ranges.check_size(total)
    return Conditions(variants, tg, hs, axes, total)


def trim_title(cond: Conditions) -> str:
    """``level flight trims (throttle 100 hp)``: the kind of trim and its fixed quantities that are not swept."""
    return grid_title(cond.grid, cond.variants.aircraft[0].propulsion.throttle_unit)


def grid_title(grid: TrimGrid, throttle_unit: str) -> str:
    """The kind of the grid's trims and its fixed quantities that are not swept (``pull-up trims (n 2 g)``)."""
    from aerotool.output.trim_words import quantity_words

    spec = grid.spec
    given = {"V_ft_s": "V", "gamma_deg": "gamma", "elevator_deg": "elevator", "throttle": "throttle"}
    ranged = {given[a.key] for a in grid.axes if a.key in given}
    fixed = {k: v for k, v in spec.fixed.items() if k not in ranged}
    words = [quantity_words(k, v, throttle_unit) for k, v in fixed.items()]
    if "gamma" in fixed:
        kind = "level flight" if fixed["gamma"] == 0 else ("climb" if fixed["gamma"] > 0 else "descent")
    else:
        kind = "glide" if fixed.get("throttle") == 0.0 else "steady flight"
    if grid.load_factors is not None and grid.pull_up:
        kind = "pull-up"
    elif spec.load_factor != 1.0:
        kind, words = "pull-up", [f"n {spec.load_factor:g} g", *words]
    return f"{kind} trims" + (f" ({', '.join(words)})" if words else "")

"""A trim in words, for titles and captions: what was fixed, and where the trim is.

One place for the phrases every view uses about a trim: ``gamma 0 deg, throttle 0.3``
(the fixed quantities of a :class:`~aerotool.core.trim_spec.TrimSpec`) and ``V = 182.94
ft/s, alpha = ...`` (the solved point of a :class:`~aerotool.core.trim.TrimResult`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal

from aerotool.core.constants import DEG_PER_RAD
from aerotool.output import units
from aerotool.output.tables import fmt

if TYPE_CHECKING:
    from aerotool.core.trim import TrimResult
    from aerotool.core.trim_spec import TrimSpec

NumberStyle = Literal["table", "plain"]
"""How numbers are written: ``table`` with :func:`~aerotool.output.tables.fmt` (4 significant
digits, fixed decimals below 1: ``0.3000``), ``plain`` with ``.4g`` (``0.3``)."""

_QUANTITIES = {"gamma": ("gamma", DEG_PER_RAD, " deg"), "elevator": ("elevator", DEG_PER_RAD, " deg")}
"""Trim angle -> (label, factor from internal units, unit text)."""


def _shown(name: str, value: float, throttle_unit: str | None) -> tuple[str, float, str]:
    """Label, value and unit text of a trim variable in the units of the display (``V``, 45.72, `` m/s``)."""
    if name == "V":
        return "V", float(units.value(value, "speed")), " " + units.unit("speed")
    if name == "throttle":
        unit = f" {units.unit('power')}" if throttle_unit == "hp" else ""
        return "throttle", float(units.throttle(value, throttle_unit)), unit
    label, factor, unit = _QUANTITIES[name]
    return label, value * factor, unit


def quantity_words(name: str, value: float, throttle_unit: str | None = None, style: NumberStyle = "table") -> str:
    """One trim variable in words, in the units of the display: ``V 150 ft/s``, ``gamma 3 deg``,
    ``throttle 100 hp`` (``V 45.72 m/s``, ``throttle 74.57 kW`` in SI units).

    Parameters
    ----------
    name : {"V", "gamma", "elevator", "throttle"}
    value : float
        In internal units (ft/s, rad, throttle units).
    throttle_unit : str, optional
        ``hp`` writes the throttle with its unit (``throttle 100 hp``); anything else (or
        None) writes the bare number, as for a 0..1 fraction.
    style : {"table", "plain"}
        See :data:`NumberStyle`.
    """
    label, shown, unit = _shown(name, value, throttle_unit)
    number = fmt(shown) if style == "table" else f"{shown:.4g}"
    return f"{label} {number}{unit}"


def fixed_words(spec: TrimSpec, throttle_unit: str | None = None, style: NumberStyle = "table") -> str:
    """The fixed trim quantities in words, in the order V, gamma, elevator, throttle.

    ``fixed_words(spec)`` gives ``gamma 0 deg, throttle 0.3000`` (the sweep titles);
    ``fixed_words(spec, "hp", "plain")`` gives ``gamma 0 deg, throttle 100 hp`` (the
    simulation's starting condition).
    """
    return ", ".join(quantity_words(name, value, throttle_unit, style) for name, value in spec.fixed.items())


def point_words(result: TrimResult) -> str:
    """The solved trim point on two lines: ``V = ... ft/s, alpha = ... deg, gamma = ... deg,``
    then ``elevator = ... deg, throttle = ... hp, x_cm = ... cbar`` (throttle unit ``(0..1)``
    for a fraction; m/s and kW in SI units)."""
    p = result.solution
    unit = units.unit("power") if result.throttle_unit == "hp" else "(0..1)"
    return (f"V = {fmt(units.value(p.V_ft_s, 'speed'), 5)} {units.unit('speed')}, "
            f"alpha = {fmt(p.alpha_rad * DEG_PER_RAD)} deg, gamma = {fmt(p.gamma_rad * DEG_PER_RAD)} deg,\n"
            f"elevator = {fmt(p.elevator_rad * DEG_PER_RAD)} deg, "
            f"throttle = {fmt(units.throttle(p.throttle, result.throttle_unit), 5)} {unit}, "
            f"x_cm = {fmt(result.x_cm)} cbar")

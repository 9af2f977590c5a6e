"""The trim options as `trim`, `sweep-cm`, `simulate` and `linearize` all take them."""

from __future__ import annotations

import math
from dataclasses import dataclass

from aerotool.cli import parsing
from aerotool.cli.options import Moment
from aerotool.core.aircraft import HP_FT_LB_S, Aircraft
from aerotool.core.errors import InputError
from aerotool.core.trim import ELEVATOR_DOMAIN_RAD, GAMMA_DOMAIN_RAD
from aerotool.core.trim_spec import TrimSpec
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


def throttle_value(ac: Aircraft, text: str) -> float:
    """Throttle in the model's unit: hp for the power model (``100``, ``75kW``), else 0..1."""
    if ac.propulsion.model == "power":
        value = parsing.quantity("--throttle", text, u.POWER, "hp") / HP_FT_LB_S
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


def trim_spec(ac: Aircraft, o: TrimOptions) -> TrimSpec:
    """Parse the options into a :class:`TrimSpec` (exit 2 on bad or conflicting values)."""
    return TrimSpec.from_options(
        speed_ft_s=None if o.speed is None else parsing.speed_ft_s("--speed", o.speed),
        gamma_rad=_bounded_angle("--gamma", o.gamma, GAMMA_DOMAIN_RAD, "a flight-path angle"),
        elevator_rad=_bounded_angle("--elevator", o.elevator, ELEVATOR_DOMAIN_RAD[1], "an elevator deflection"),
        throttle=None if o.throttle is None else throttle_value(ac, o.throttle),
        glide=o.glide,
        exact_moment=o.moment == Moment.exact,
    )

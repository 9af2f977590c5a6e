"""Loading the aircraft with the options every command shares."""

from __future__ import annotations

from typing import Optional

from aerotool.cli import parsing
from aerotool.core.aircraft import Aircraft
from aerotool.core.atmosphere import Atmosphere
from aerotool.core.errors import InputError
from aerotool.model import units as u
from aerotool.model.loader import load_aircraft
from aerotool.model.plausibility import density_refusal, plausibility_warnings
from aerotool.model.quoting import excerpt
from aerotool.output.console import warn
from aerotool.output.units import use_throttle

MAX_CM_OFFSET = 2.0
"""|x_cm|, |z_cm| (fractions of cbar) beyond which a mass-centre position is refused."""


def check_cm(option: str, value: float) -> None:
    """Refuse a mass centre more than :data:`MAX_CM_OFFSET` chords from R (exit 2)."""
    if not abs(value) <= MAX_CM_OFFSET:
        raise InputError(f"{option}: expected a mass-centre offset within +-{MAX_CM_OFFSET:g} cbar of R, "
                         f"got {value:g}")


def load(
    ref: str,
    sets: Optional[list[str]] = None,
    x_cm: Optional[str] = None,
    z_cm: Optional[str] = None,
    altitude: Optional[str] = None,
    density: Optional[str] = None,
) -> tuple[Aircraft, float]:
    """The aircraft as the command line asks for it, and the flight height (ft).

    ``--altitude`` switches to the ISA atmosphere at that height; ``--density`` to a
    constant density; neither keeps the file's (default sea-level) constant density.
    """
    aircraft = load_aircraft(ref, sets or ())
    use_throttle(aircraft.propulsion.throttle_unit)
    for warning in plausibility_warnings(aircraft):
        warn(warning)
    for option, text in (("--x-cm", x_cm), ("--z-cm", z_cm)):
        if text is not None:
            check_cm(option, parsing.number(option, text))
    if x_cm is not None or z_cm is not None:
        aircraft = aircraft.with_cm(
            None if x_cm is None else parsing.number("--x-cm", x_cm),
            None if z_cm is None else parsing.number("--z-cm", z_cm),
        )
    return with_air(aircraft, altitude, density)


def with_air(aircraft: Aircraft, altitude: Optional[str], density: Optional[str]) -> tuple[Aircraft, float]:
    """``--altitude`` (ISA at that height) or ``--density`` (a constant), and the height (ft)."""
    if altitude is not None and density is not None:
        raise InputError("--altitude and --density: give one or the other, not both")
    h_ft = 0.0
    if altitude is not None:
        h_ft = parsing.quantity("--altitude", altitude, u.LENGTH, "ft")
        if not -1000.0 <= h_ft <= 65000.0:
            raise InputError(f"--altitude: expected a height from -1000 ft to 65000 ft, got {excerpt(altitude)}")
        aircraft = aircraft.with_atmosphere(Atmosphere("isa"))
    if density is not None:
        rho = parsing.quantity("--density", density, u.DENSITY, "slug/ft^3")
        if not rho > 0:
            raise InputError(f"--density: expected a positive density, got {excerpt(density)}")
        refusal = density_refusal(density, rho)
        if refusal is not None:
            raise InputError(f"--density: {refusal}")
        aircraft = aircraft.with_atmosphere(Atmosphere("constant", rho))
    return aircraft, h_ft

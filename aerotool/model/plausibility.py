"""Plausibility of an aircraft: values no real aircraft has, and the unit slip that likely made them.

A bare number in the aircraft file is in the key's documented unit (density in slug/ft^3,
gravity in ft/s^2, angles in radians), so an SI value written without its unit is read
silently as something else: ``density: 1.225`` is 515 times sea-level air, ``gravity: 9.81``
a third of a g, ``thrust_angle: 2`` 115 degrees. Two kinds of answer:

- **refusals** (the loader turns them into file errors, exit 2) where nothing physical fits:
  a density above :data:`MAX_DENSITY_SLUG_FT3`, an angle beyond :data:`MAX_ANGLE_RAD`;
- **warnings** (:func:`plausibility_warnings`, one line each, for stderr) where a value is far
  outside anything real but not impossible.

Every message names the key and the likely slip.
"""

from __future__ import annotations

import math

from aerotool.core.aircraft import Aircraft
from aerotool.core.constants import DEG_PER_RAD, FT_PER_M, RAD_PER_DEG, SEA_LEVEL_DENSITY_SLUG_FT3, SLUG_PER_KG
from aerotool.model import units as u
from aerotool.model.quoting import excerpt

MAX_DENSITY_SLUG_FT3 = 0.01
"""Densities above this (4.2x sea-level air, 5.2 kg/m^3) are refused: no atmosphere is that dense."""

DENSE_AIR_RATIO = 1.5
"""A density above this many times sea-level air is warned about (air on Earth stays below 1.3)."""

THIN_AIR_SLUG_FT3 = 1e-5
"""A density below this (0.4 % of sea-level air, above 100 000 ft) is warned about."""

MAX_ANGLE_RAD = math.pi
"""Angles (thrust angle, alpha and elevator limits) beyond half a turn are refused."""

WARN_ANGLE_RAD = 2.0
"""Angles from this (115 deg) up are warned about: most likely degrees written without ``deg``."""

GRAVITY_FT_S2 = (25.0, 40.0)
"""Gravity outside this range is warned about (Earth: 32.1 to 32.3 ft/s^2)."""

WING_LOADING_LB_FT2 = (1.0, 300.0)
"""Wing loading W/S outside this range is warned about (gliders ~5, airliners ~150 lb/ft^2)."""

ASPECT_S_CBAR2 = (0.3, 60.0)
"""S/cbar^2 (the aspect ratio of a plain wing) outside this range is warned about."""

MIN_CL_ALPHA_PER_RAD = 0.5
"""A lift slope below this (per rad) is warned about: most likely a per-degree value without ``/deg``."""

_KG_M3 = SLUG_PER_KG / FT_PER_M**3  # 1 kg/m^3 in slug/ft^3


def _number(text: str) -> float | None:
    """The number a quantity text starts with."""
    m = u.NUMBER_RE.match(text.strip())
    return float(m.group(0)) if m else None


def _is_bare(text: str) -> bool:
    return u.NUMBER_RE.fullmatch(text.strip()) is not None


def density_refusal(text: str, density_slug_ft3: float) -> str | None:
    """Why a file's density is refused (denser than any air), or None.

    >>> density_refusal("1.225", 1.225)
    "'1.225' (read as 1.225 slug/ft^3) is 515x sea-level air (bare numbers are slug/ft^3); did you mean '1.225 kg/m^3'?"

    What was written is quoted, so that it reads the same in any display units.
    """
    if not density_slug_ft3 > MAX_DENSITY_SLUG_FT3:
        return None
    ratio = density_slug_ft3 / SEA_LEVEL_DENSITY_SLUG_FT3
    shown = (f"{excerpt(text.strip())} (read as {density_slug_ft3:.6g} slug/ft^3)" if _is_bare(text)
             else excerpt(text.strip()))
    message = f"{shown} is {ratio:.0f}x sea-level air"
    number = _number(text)
    if _is_bare(text):
        message += " (bare numbers are slug/ft^3)"
    if number is not None and "kg" not in text and 0 < number * _KG_M3 <= MAX_DENSITY_SLUG_FT3:
        return f"{message}; did you mean '{number:g} kg/m^3'?"
    return f"{message}; nothing flies in air that dense (sea level: 2.377e-3 slug/ft^3)"


def angle_refusal(text: str, angle_rad: float) -> str | None:
    """Why a file's angle is refused (more than half a turn), or None.

    >>> angle_refusal("16", 16.0)
    '16 rad is 917 deg, more than half a turn (bare angles are radians); did you mean 16 deg?'
    """
    if abs(angle_rad) <= MAX_ANGLE_RAD:
        return None
    shown = f"{angle_rad:g} rad" if _is_bare(text) else excerpt(text.strip())
    message = f"{shown} is {angle_rad * DEG_PER_RAD:.0f} deg, more than half a turn"
    if _is_bare(text):
        return f"{message} (bare angles are radians); did you mean {_number(text):g} deg?"
    return message


def _angle_warning(key: str, angle_rad: float) -> str | None:
    if not WARN_ANGLE_RAD <= abs(angle_rad) <= MAX_ANGLE_RAD:
        return None
    return (f"{key}: {angle_rad:g} rad is {angle_rad * DEG_PER_RAD:.0f} deg; bare angles are radians: "
            f"did you mean {angle_rad:g} deg ({angle_rad * RAD_PER_DEG:.4g} rad)?")


def _density_warning(ac: Aircraft) -> str | None:
    rho = ac.atmosphere.density_slug_ft3
    if ac.atmosphere.model != "constant":
        return None
    ratio = rho / SEA_LEVEL_DENSITY_SLUG_FT3
    if ratio > DENSE_AIR_RATIO:
        return (f"environment.density: {rho:.4g} slug/ft^3 is {ratio:.1f}x sea-level air, denser than any air on "
                "Earth; is the unit right (bare numbers are slug/ft^3)?")
    if rho < THIN_AIR_SLUG_FT3:
        return (f"environment.density: {rho:.4g} slug/ft^3 is {100 * ratio:.2g} % of sea-level air (above "
                "100 000 ft); is the unit right (bare numbers are slug/ft^3)?")
    return None


def _gravity_warning(ac: Aircraft) -> str | None:
    g = ac.gravity_ft_s2
    low, high = GRAVITY_FT_S2
    if low <= g <= high:
        return None
    message = f"environment.gravity: {g:g} ft/s^2 is {g / 32.174:.2g} g (bare numbers are ft/s^2)"
    if low <= g * FT_PER_M <= high:
        return f"environment.gravity: '{g:g}' (read as {g:g} ft/s^2) is {g / 32.174:.2g} g (bare numbers are " \
               f"ft/s^2); did you mean '{g:g} m/s^2'?"
    return f"{message}; Earth's is 32.2 ft/s^2"


def _size_warnings(ac: Aircraft) -> list[str]:
    out = []
    loading = ac.weight_lb / ac.wing_area_ft2
    if not WING_LOADING_LB_FT2[0] <= loading <= WING_LOADING_LB_FT2[1]:
        out.append(f"mass.weight, geometry.wing_area: the wing loading W/S = {loading:.3g} lb/ft^2 is far outside "
                   f"{WING_LOADING_LB_FT2[0]:g}..{WING_LOADING_LB_FT2[1]:g} lb/ft^2 of real aircraft; check the "
                   "units of weight (bare numbers are lb) and wing_area (bare numbers are ft^2, not m^2)")
    aspect = ac.wing_area_ft2 / ac.chord_ft**2
    if not ASPECT_S_CBAR2[0] <= aspect <= ASPECT_S_CBAR2[1]:
        out.append(f"geometry.chord: a {ac.chord_ft:.4g} ft chord on a {ac.wing_area_ft2:.4g} ft^2 wing gives an "
                   f"aspect ratio S/cbar^2 = {aspect:.3g}, far outside {ASPECT_S_CBAR2[0]:g}..{ASPECT_S_CBAR2[1]:g}; "
                   "is the chord (bare numbers are ft) or the area (ft^2) in another unit (in, m, m^2)?")
    return out


def plausibility_warnings(aircraft: Aircraft) -> list[str]:
    """Warnings for values far outside anything real, each naming the key and the likely unit slip.

    Checks the air density (constant atmosphere), gravity, the thrust angle and the alpha
    and elevator limits (from :data:`WARN_ANGLE_RAD` up), the lift slope, the wing loading
    and the wing's aspect ratio, against the ranges documented in this module.

    Parameters
    ----------
    aircraft : Aircraft
        A loaded aircraft (what ``load_aircraft`` returns).

    Returns
    -------
    list of str
        One line each, without a ``warning:`` prefix; empty for a plausible aircraft.

    Examples
    --------
    >>> from aerotool.model.loader import load_aircraft
    >>> plausibility_warnings(load_aircraft("cessna182"))
    []
    >>> plausibility_warnings(load_aircraft("cessna182", ["environment.gravity=9.81"]))
    ["environment.gravity: '9.81' (read as 9.81 ft/s^2) is 0.3 g (bare numbers are ft/s^2); did you mean '9.81 m/s^2'?"]
    """
    found: list[str | None] = [_density_warning(aircraft), _gravity_warning(aircraft)]
    found.append(_angle_warning("propulsion.thrust_angle", aircraft.propulsion.thrust_angle_rad))
    for key, pair in (("limits.alpha", aircraft.limits.alpha_rad), ("limits.elevator", aircraft.limits.elevator_rad)):
        found.extend(_angle_warning(key, a) for a in pair)
    cl_alpha = aircraft.aero.CL_alpha
    if 0 < cl_alpha < MIN_CL_ALPHA_PER_RAD:
        found.append(f"aero.CL_alpha: {cl_alpha:g} /rad is a very weak lift slope (wings have 2..7 /rad); a per-degree "
                     f"value written without /deg? {cl_alpha:g} /deg is {cl_alpha * DEG_PER_RAD:.3g} /rad")
    return [w for w in found if w is not None] + _size_warnings(aircraft)

"""Why a trim does not exist, in flight terms (used when the solver finds no root of 4.17).

Each check below looks at one physical reason and returns its explanation, or ``None``
when that reason does not apply; :func:`explain_no_trim` takes the first that applies.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from aerotool.core import aero as ae
from aerotool.core.aircraft import Aircraft
from aerotool.core.constants import DEG_PER_RAD, KT_PER_FT_S
from aerotool.core.errors import NoSolutionError
from aerotool.core.stall import stall_speed, trimmed_stall_point
from aerotool.core.trim_batch import solve_batch
from aerotool.core.trim_domain import (
    ALPHA_DOMAIN_RAD,
    ELEVATOR_DOMAIN_RAD,
    GAMMA_DOMAIN_RAD,
    RESIDUAL_TOL,
    SPEED_DOMAIN_FT_S,
)
from aerotool.core.trim_spec import TrimSpec

SCAN_SPEEDS_FT_S = np.geomspace(SPEED_DOMAIN_FT_S[0], SPEED_DOMAIN_FT_S[1], 240)
"""Speeds at which the throttle a flight path needs is scanned (the searched speed range)."""

Check = Callable[[Aircraft, TrimSpec, float, str], str | None]
"""A reason check: (aircraft, spec, h_ft, closest-approach text) -> explanation or None."""


def explain_no_trim(ac: Aircraft, spec: TrimSpec, h_ft: float, closest: NDArray,
                    residual: NDArray, reverse_thrust: bool = False) -> NoSolutionError:
    """A :class:`NoSolutionError` whose message says why there is no equilibrium.

    Checks, in order: an equilibrium that needs reverse thrust; the pitching moment
    cannot vanish with the fixed elevator (cg at the neutral point, the elevator too
    weak, no lift or too much lift where it balances); a glide shallower than the best
    lift-to-drag ratio allows; a speed too low for the largest lift, or far too high for
    the model; a throttle too low
    for the flight path at every speed, or so high that the thrust beats the drag at
    every speed searched; otherwise the closest point the solver reached and its residuals.

    Parameters
    ----------
    ac : Aircraft
    spec : TrimSpec
    h_ft : float
        Height (ft) for the density.
    closest : ndarray, shape (3,)
        alpha and the two unknowns at the solver's closest approach (or the reverse-thrust root).
    residual : ndarray, shape (3,)
        The equations (4.17) there (lb, lb, lb*ft).
    reverse_thrust : bool
        An equilibrium exists but needs a negative throttle (`closest` is it).
    """
    with np.errstate(all="ignore"):
        if reverse_thrust:
            return NoSolutionError(_reverse_thrust(ac, spec, closest))
        closest_text = _closest(ac, spec, closest, residual)
        checks: tuple[Check, ...] = (_pitch_balance, _glide_too_shallow, _below_stall, _too_slow, _too_fast,
                                     _throttle_for_path)
        for check in checks:
            reason = check(ac, spec, h_ft, closest_text)
            if reason is not None:
                return NoSolutionError(reason)
        lo, hi = ALPHA_DOMAIN_RAD
        return NoSolutionError(
            f"no {spec.kind} trim with alpha in [{lo * DEG_PER_RAD:g}, {hi * DEG_PER_RAD:g}] deg, V up to "
            f"{SPEED_DOMAIN_FT_S[1]:g} ft/s (about Mach 0.9) and |gamma| < {GAMMA_DOMAIN_RAD * DEG_PER_RAD:g} deg: the "
            f"equations (4.17) have no root there. {closest_text}"
        )


def _rho(ac: Aircraft, h_ft: float) -> float:
    """Air density (slug/ft^3) at the trim height."""
    return float(ac.atmosphere.density(h_ft))


def _reverse_thrust(ac: Aircraft, spec: TrimSpec, closest: NDArray) -> str:
    """The equilibrium exists only with negative thrust (`closest` is it)."""
    th = float(closest[1 + spec.unknowns.index("throttle")])
    return (
        f"no {spec.kind} trim with the engine on: the equilibrium needs a throttle of {th:.4g} "
        f"{ac.propulsion.throttle_unit} (reverse thrust) at alpha = {closest[0] * DEG_PER_RAD:.2f} deg, i.e. the "
        "aircraft would accelerate even gliding; fly a shallower path or slower"
    )


def _pitch_balance(ac: Aircraft, spec: TrimSpec, h_ft: float, closest_text: str) -> str | None:
    """With the elevator fixed and no thrust moment: where (and whether) CM = 0 (4.18) allows a trim."""
    fixed = spec.fixed
    thrust_moment_free = fixed.get("throttle") == 0.0 or ac.propulsion.thrust_moment_arm_ft == 0.0
    if "elevator" not in fixed or not thrust_moment_free:
        return None
    el = fixed["elevator"]
    lo, hi = ALPHA_DOMAIN_RAD
    alphas = np.linspace(lo, hi, 601)
    cm = ae.moment_coefficient(ac.aero, alphas, el, ac.x_cm, ac.z_cm, spec.exact_moment)
    roots = np.nonzero(np.sign(cm[:-1]) != np.sign(cm[1:]))[0]
    if roots.size == 0:
        margin = float(ae.static_margin(ac.aero, ac.x_cm))
        if abs(margin) < 1e-6 and not spec.exact_moment:
            reason = (f"the cg is at the neutral point (x_cm = {ac.x_cm:.4f} cbar): the pitching moment about "
                      f"it does not change with alpha (CM = {float(cm[0]):.4f} at every alpha), so no alpha "
                      "makes CM = 0 (4.18)")
        else:
            i = int(np.argmin(np.abs(cm)))
            d = DEG_PER_RAD
            reason = (f"with elevator {el * d:.2f} deg the pitching moment about the cg never reaches zero "
                      f"for alpha in [{lo * d:g}, {hi * d:g}] deg (closest: CM = {float(cm[i]):.4f} at "
                      f"alpha = {alphas[i] * d:.1f} deg); move the cg or the elevator")
        return f"no {spec.kind} trim: {reason}"
    step = alphas[1] - alphas[0]
    alpha_roots = alphas[roots] - cm[roots] * step / (cm[roots + 1] - cm[roots])
    return _lift_where_balanced(ac, spec, h_ft, el, alpha_roots)


def _lift_where_balanced(ac: Aircraft, spec: TrimSpec, h_ft: float, el: float, alpha_roots: NDArray) -> str | None:
    """No lift to glide on, or more lift than the weight, at the alphas where the moment balances."""
    fixed = spec.fixed
    d = DEG_PER_RAD
    CL = ae.lift_coefficient(ac.aero, alpha_roots, el)
    if fixed.get("throttle") == 0.0 and (CL <= 0).all():
        return (f"no {spec.kind} trim: with elevator {el * d:.2f} deg the moment balances at alpha = "
                f"{alpha_roots[0] * d:.2f} deg (4.18), where CL = {float(CL[0]):.4f} is not positive: there is no "
                "lift to glide on; use less nose-down (positive) elevator")
    if "V" in fixed and ac.propulsion.thrust_moment_arm_ft == 0.0 and ac.propulsion.thrust_angle_rad == 0.0:
        lift = 0.5 * _rho(ac, h_ft) * np.square(fixed["V"]) * ac.wing_area_ft2 * CL
        if (lift > ac.weight_lb).all():
            return (f"no {spec.kind} trim: with elevator {el * d:.2f} deg the moment balances at alpha = "
                    f"{alpha_roots[0] * d:.2f} deg, where the lift at {fixed['V']:.1f} ft/s is {float(lift[0]):.0f} "
                    f"lb, more than the weight {ac.weight_lb:.0f} lb: no flight path balances it (cos(gamma) would "
                    "exceed 1); fly slower or move the elevator trailing edge down")
    return None


def _glide_too_shallow(ac: Aircraft, spec: TrimSpec, h_ft: float, closest_text: str) -> str | None:
    """A glide path shallower than the best lift-to-drag ratio allows (tan(gamma) = -CD/CL)."""
    fixed = spec.fixed
    if fixed.get("throttle") != 0.0 or "gamma" not in fixed:
        return None
    if ac.aero.table is not None:  # the best L/D of the tabulated wing, over its alpha range
        al = np.linspace(*ac.aero.table.alpha_range_rad, 4001)
        CL = ae.lift_coefficient(ac.aero, al)
        ld = CL / ae.drag_coefficient(ac.aero, CL, al)
    else:
        CL = np.linspace(0.01, 4.0, 4000)
        ld = CL / ae.drag_coefficient(ac.aero, CL)
    best = float(ld.max())
    shallowest = -math.atan(1.0 / best)
    if not fixed["gamma"] > shallowest:
        return None
    return (f"no glide at gamma = {fixed['gamma'] * DEG_PER_RAD:.2f} deg: the best lift-to-drag ratio is "
            f"{best:.2f}, so "
            f"the shallowest glide is {shallowest * DEG_PER_RAD:.2f} deg (tan(gamma) = -CD/CL, 4.3.3); a shallower "
            "path needs thrust")


def _below_stall(ac: Aircraft, spec: TrimSpec, h_ft: float, closest_text: str) -> str | None:
    """A tabulated wing at a fixed speed and path below the stall speed V_s sqrt(cos gamma)."""
    fixed = spec.fixed
    if ac.aero.table is None or "V" not in fixed or "gamma" not in fixed:
        return None
    point = trimmed_stall_point(ac)
    V_s = stall_speed(ac, _rho(ac, h_ft), point) * math.sqrt(max(math.cos(fixed["gamma"]), 0.0))
    if not fixed["V"] < V_s:
        return None
    return (f"no {spec.kind} trim at {fixed['V']:.1f} ft/s: below the stall speed V_s = {V_s:.1f} ft/s "
            f"({V_s * KT_PER_FT_S:.1f} kt, the wing's alone: thrust may carry a little weight just below it; "
            f"CL_max = {point.CL_max:.3f} at alpha = "
            f"{point.alpha_CL_max_rad * DEG_PER_RAD:.2f} deg with the elevator trimming it at "
            f"{point.elevator_rad * DEG_PER_RAD:.2f} deg); fly faster")


def _too_slow(ac: Aircraft, spec: TrimSpec, h_ft: float, closest_text: str) -> str | None:
    """Speed and path fixed: the lift the weight needs is more than the model gives anywhere searched."""
    fixed = spec.fixed
    if "V" not in fixed or "gamma" not in fixed:
        return None
    hi = ALPHA_DOMAIN_RAD[1]
    qS = 0.5 * _rho(ac, h_ft) * np.square(fixed["V"]) * ac.wing_area_ft2
    CL_needed = float(np.divide(ac.weight_lb * math.cos(fixed["gamma"]), qS))  # inf when qS underflows
    CL_top = float(ae.lift_coefficient(ac.aero, hi, ELEVATOR_DOMAIN_RAD[1]))
    if not CL_needed > CL_top:
        return None
    speed = f"{fixed['V']:.1f}" if fixed["V"] >= 0.05 else f"{fixed['V']:.3g}"
    return (f"no {spec.kind} trim at {speed} ft/s: holding the weight needs CL = {CL_needed:.4g}, "
            f"more than the model gives anywhere in the searched range (CL = {CL_top:.3f} at alpha = "
            f"{hi * DEG_PER_RAD:g} deg): the speed is too low; fly faster")


def _too_fast(ac: Aircraft, spec: TrimSpec, h_ft: float, closest_text: str) -> str | None:
    """A fixed speed far beyond the speeds searched, where the model does not hold."""
    V = spec.fixed.get("V")
    if V is None or not V > SPEED_DOMAIN_FT_S[1]:
        return None
    return (f"no {spec.kind} trim at {V:.4g} ft/s: that is above the speed range of the search (up to "
            f"{SPEED_DOMAIN_FT_S[1]:g} ft/s, about Mach 0.9), where the incompressible aerodynamic model does not "
            f"hold; fly slower. {closest_text}")


def _throttle_for_path(ac: Aircraft, spec: TrimSpec, h_ft: float, closest_text: str) -> str | None:
    """Throttle and path fixed: too little throttle at every speed, or more thrust than drag at every speed."""
    fixed = spec.fixed
    if "throttle" not in fixed or "gamma" not in fixed or not fixed["throttle"] > 0:
        return None
    speeds_ft_s = SCAN_SPEEDS_FT_S
    req = _required_throttle(ac, spec, speeds_ft_s, h_ft)
    if not np.isfinite(req).any():
        return None
    unit = ac.propulsion.throttle_unit
    th = fixed["throttle"]
    flight = "level flight" if fixed["gamma"] == 0 else f"a {fixed['gamma'] * DEG_PER_RAD:.2f} deg flight path"
    if th > np.nanmax(req):
        return _excess_thrust(spec, speeds_ft_s, req, th, unit, flight)
    i = int(np.nanargmin(req))
    # refine around the coarse minimum of the required-throttle curve
    around = speeds_ft_s[max(i - 1, 0)], speeds_ft_s[min(i + 1, speeds_ft_s.size - 1)]
    speeds_ft_s = np.linspace(*around, 201)
    req = _required_throttle(ac, spec, speeds_ft_s, h_ft)
    i = int(np.nanargmin(req))
    if not th < req[i]:
        return None
    return (f"no {spec.kind} trim: {flight} needs a throttle of at least {req[i]:.4g} {unit} "
            f"(at V = {speeds_ft_s[i]:.0f} ft/s); {th:.4g} {unit} is not enough. {closest_text}")


def _excess_thrust(spec: TrimSpec, speeds_ft_s: NDArray, req: NDArray, th: float, unit: str, flight: str) -> str:
    """The thrust beats drag (and weight along the path) at every speed with a trim: no equilibrium speed."""
    trimmed = np.isfinite(req)
    slowest, fastest = float(speeds_ft_s[trimmed][0]), float(speeds_ft_s[trimmed][-1])
    i = int(np.nanargmax(req))
    return (f"no {spec.kind} trim: at throttle {th:.4g} {unit} the thrust is more than {flight} needs at every "
            f"speed from {slowest:.0f} to {fastest:.0f} ft/s (at most {req[i]:.4g} {unit}, at V = "
            f"{speeds_ft_s[i]:.0f} ft/s), so the aircraft would keep accelerating past the speeds searched (up to "
            f"{SPEED_DOMAIN_FT_S[1]:g} ft/s, about Mach 0.9), where the incompressible aerodynamic model does not "
            "hold; reduce the throttle or climb")


def _required_throttle(ac: Aircraft, spec: TrimSpec, speeds_ft_s: NDArray, h_ft: float) -> NDArray:
    """Throttle needed to hold the fixed gamma at each speed (NaN where no such trim).

    It does not depend on the throttle asked about, so the rows of a throttle range that
    have no trim share one scan (remembered for the last few aircraft and paths).
    """
    key = (ac, spec.gamma_rad, spec.exact_moment, float(h_ft), speeds_ft_s.tobytes())
    cached = _SCANS.get(key)
    if cached is None:
        scan = TrimSpec(V_ft_s=float(speeds_ft_s[0]), gamma_rad=spec.gamma_rad, exact_moment=spec.exact_moment)
        batch = solve_batch(ac, scan, h_ft=h_ft, varying={"V": speeds_ft_s})
        cached = np.where(batch.n_solutions > 0, batch.throttle, np.nan)
        cached.flags.writeable = False
        if len(_SCANS) >= SCAN_CACHE_SIZE:
            _SCANS.pop(next(iter(_SCANS)))
        _SCANS[key] = cached
    return cached


SCAN_CACHE_SIZE = 16
"""Required-throttle scans remembered (a throttle range reuses its few scans for every unsolved row)."""
_SCANS: dict[tuple[object, ...], NDArray] = {}


def _closest(ac: Aircraft, spec: TrimSpec, u: NDArray, r: NDArray) -> str:
    """How close the solver came: the point and the residual of each equation, in words.

    An equation already satisfied to the solver's tolerance (RESIDUAL_TOL times the weight,
    or weight times cbar) reads 0: its digits would be rounding noise.
    """
    if not np.isfinite(r).all():
        return "The solver found no usable starting point."
    names = {"V": ("V", 1.0, "ft/s"), "gamma": ("gamma", DEG_PER_RAD, "deg"),
             "elevator": ("elevator", DEG_PER_RAD, "deg"), "throttle": ("throttle", 1.0, "")}
    parts = [f"alpha = {u[0] * DEG_PER_RAD:.2f} deg"]
    for value, name in zip(u[1:], spec.unknowns):
        label, factor, unit = names[name]
        parts.append(f"{label} = {value * factor:.4g}{' ' + unit if unit else ''}")
    tolerance = RESIDUAL_TOL * max(ac.weight_lb, 1.0) * np.array([1.0, 1.0, ac.chord_ft])
    along, normal, moment = np.where(np.abs(r) <= tolerance, 0.0, r)
    return (f"Closest it got ({', '.join(parts)}): residuals {along:.3g} lb along the path, {normal:.3g} lb normal "
            f"to it, {moment:.3g} lb*ft in pitch.")

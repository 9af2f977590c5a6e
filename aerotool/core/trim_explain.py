"""Why a trim does not exist, in flight terms (used when the solver finds no root)."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from aerotool.core import aero as ae
from aerotool.core.aircraft import Aircraft
from aerotool.core.errors import NoSolutionError
from aerotool.core.trim_spec import TrimSpec

DEG = 180.0 / math.pi


def explain_no_trim(ac: Aircraft, spec: TrimSpec, h_ft: float, closest: NDArray,
                    residual: NDArray, reverse_thrust: bool = False) -> NoSolutionError:
    """A :class:`NoSolutionError` whose message says why there is no equilibrium.

    Checks, in order: the pitching moment cannot vanish with the fixed elevator (cg at
    the neutral point, or the elevator too weak); level flight or the climb needs more
    throttle than given (minimum required throttle over the speed range); otherwise the
    closest point the solver reached and its residuals.
    """
    from aerotool.core.trim import ALPHA_DOMAIN_RAD, ELEVATOR_DOMAIN_RAD

    fixed = spec.fixed
    lo, hi = ALPHA_DOMAIN_RAD
    if reverse_thrust:
        th = float(closest[1 + spec.unknowns.index("throttle")])
        return NoSolutionError(
            f"no {spec.describe()} trim with the engine on: the equilibrium needs a throttle of {th:.4g} "
            f"{ac.propulsion.throttle_unit} (reverse thrust) at alpha = {closest[0] * DEG:.2f} deg, i.e. the "
            "aircraft would accelerate even gliding; fly a shallower path or slower"
        )
    closest_text = _closest(spec, closest, residual)
    thrust_moment_free = fixed.get("throttle") == 0.0 or ac.propulsion.thrust_moment_arm_ft == 0.0
    if "elevator" in fixed and thrust_moment_free:
        el = fixed["elevator"]
        alphas = np.linspace(lo, hi, 601)
        cm = ae.moment_coefficient(ac.aero, alphas, el, ac.x_cm, ac.z_cm, spec.exact_moment)
        if not (np.sign(cm[:-1]) != np.sign(cm[1:])).any():
            margin = float(ae.static_margin(ac.aero, ac.x_cm))
            if abs(margin) < 1e-6 and not spec.exact_moment:
                reason = (f"the cg is at the neutral point (x_cm = {ac.x_cm:.4f} cbar): the pitching moment about "
                          f"it does not change with alpha (CM = {float(cm[0]):.4f} at every alpha), so no alpha "
                          "makes CM = 0 (4.18)")
            else:
                i = int(np.argmin(np.abs(cm)))
                reason = (f"with elevator {el * DEG:.2f} deg the pitching moment about the cg never reaches zero "
                          f"for alpha in [{lo * DEG:g}, {hi * DEG:g}] deg (closest: CM = {float(cm[i]):.4f} at "
                          f"alpha = {alphas[i] * DEG:.1f} deg); move the cg or the elevator")
            return NoSolutionError(f"no {spec.describe()} trim: {reason}")
        roots = np.nonzero(np.sign(cm[:-1]) != np.sign(cm[1:]))[0]
        step = alphas[1] - alphas[0]
        alpha_roots = alphas[roots] - cm[roots] * step / (cm[roots + 1] - cm[roots])
        CL = ae.lift_coefficient(ac.aero, alpha_roots, el)
        if fixed.get("throttle") == 0.0 and (CL <= 0).all():
            return NoSolutionError(
                f"no {spec.describe()} trim: with elevator {el * DEG:.2f} deg the moment balances at alpha = "
                f"{alpha_roots[0] * DEG:.2f} deg (4.18), where CL = {float(CL[0]):.4f} is not positive: there is no "
                "lift to glide on; use less nose-down (positive) elevator"
            )
        if "V" in fixed and ac.propulsion.thrust_moment_arm_ft == 0.0 and ac.propulsion.thrust_angle_rad == 0.0:
            lift = 0.5 * rho_of(ac, h_ft) * fixed["V"] ** 2 * ac.wing_area_ft2 * CL
            if (lift > ac.weight_lb).all():
                return NoSolutionError(
                    f"no {spec.describe()} trim: with elevator {el * DEG:.2f} deg the moment balances at alpha = "
                    f"{alpha_roots[0] * DEG:.2f} deg, where the lift at {fixed['V']:.1f} ft/s is {float(lift[0]):.0f} "
                    f"lb, more than the weight {ac.weight_lb:.0f} lb: no flight path balances it (cos(gamma) would "
                    "exceed 1); fly slower or move the elevator trailing edge down"
                )
    if fixed.get("throttle") == 0.0 and "gamma" in fixed:
        CL = np.linspace(0.01, 4.0, 4000)
        ld = CL / ae.drag_coefficient(ac.aero, CL)
        best = float(ld.max())
        shallowest = -math.atan(1.0 / best)
        if fixed["gamma"] > shallowest:
            return NoSolutionError(
                f"no glide at gamma = {fixed['gamma'] * DEG:.2f} deg: the best lift-to-drag ratio is {best:.2f}, so "
                f"the shallowest glide is {shallowest * DEG:.2f} deg (tan(gamma) = -CD/CL, 4.3.3); a shallower "
                "path needs thrust"
            )
    if "V" in fixed and "gamma" in fixed:
        qS = 0.5 * rho_of(ac, h_ft) * fixed["V"] ** 2 * ac.wing_area_ft2
        CL_needed = ac.weight_lb * math.cos(fixed["gamma"]) / qS
        CL_top = float(ae.lift_coefficient(ac.aero, hi, ELEVATOR_DOMAIN_RAD[1]))
        if CL_needed > CL_top:
            return NoSolutionError(
                f"no {spec.describe()} trim at {fixed['V']:.1f} ft/s: holding the weight needs CL = {CL_needed:.3f}, "
                f"more than the model gives anywhere in the searched range (CL = {CL_top:.3f} at alpha = "
                f"{hi * DEG:g} deg): the speed is too low; fly faster"
            )
    if "throttle" in fixed and "gamma" in fixed and fixed["throttle"] > 0:
        speeds = np.geomspace(20.0, 2000.0, 200)
        req = _required_throttle(ac, spec, speeds, h_ft)
        if np.isfinite(req).any():
            i = int(np.nanargmin(req))
            # refine around the coarse minimum of the required-throttle curve
            speeds = np.linspace(speeds[max(i - 1, 0)], speeds[min(i + 1, speeds.size - 1)], 201)
            req = _required_throttle(ac, spec, speeds, h_ft)
            i = int(np.nanargmin(req))
            unit = ac.propulsion.throttle_unit
            flight = "level flight" if fixed["gamma"] == 0 else f"a {fixed['gamma'] * DEG:.2f} deg flight path"
            return NoSolutionError(
                f"no {spec.describe()} trim: {flight} needs a throttle of at least {req[i]:.4g} {unit} "
                f"(at V = {speeds[i]:.0f} ft/s); {fixed['throttle']:.4g} {unit} is not enough. {closest_text}"
            )
    from aerotool.core.trim import GAMMA_DOMAIN_RAD, SPEED_DOMAIN_FT_S

    return NoSolutionError(
        f"no {spec.describe()} trim with alpha in [{lo * DEG:g}, {hi * DEG:g}] deg, V up to "
        f"{SPEED_DOMAIN_FT_S[1]:g} ft/s (about Mach 0.9) and |gamma| < {GAMMA_DOMAIN_RAD * DEG:g} deg: the "
        f"equations (4.17) have no root there. {closest_text}"
    )


def rho_of(ac: Aircraft, h_ft: float) -> float:
    """Air density (slug/ft^3) at the trim height."""
    return float(ac.atmosphere.density(h_ft))


def _required_throttle(ac: Aircraft, spec: TrimSpec, speeds: NDArray, h_ft: float) -> NDArray:
    """Throttle needed to hold the fixed gamma at each speed (NaN where no such trim)."""
    from aerotool.core.trim import solve_batch

    scan = TrimSpec(V_ft_s=float(speeds[0]), gamma_rad=spec.gamma_rad, exact_moment=spec.exact_moment)
    batch = solve_batch(ac, scan, h_ft=h_ft, varying={"V": speeds})
    return np.where(batch.n_solutions > 0, batch.throttle, np.nan)


def _closest(spec: TrimSpec, u: NDArray, r: NDArray) -> str:
    if not np.isfinite(r).all():
        return "The solver found no usable starting point."
    names = {"V": ("V", 1.0, "ft/s"), "gamma": ("gamma", DEG, "deg"), "elevator": ("elevator", DEG, "deg"),
             "throttle": ("throttle", 1.0, "")}
    parts = [f"alpha = {u[0] * DEG:.2f} deg"]
    for value, name in zip(u[1:], spec.unknowns):
        label, factor, unit = names[name]
        parts.append(f"{label} = {value * factor:.4g}{' ' + unit if unit else ''}")
    return (f"Closest it got ({', '.join(parts)}): residuals {r[0]:.3g} lb along the path, {r[1]:.3g} lb normal "
            f"to it, {r[2]:.3g} lb*ft in pitch.")

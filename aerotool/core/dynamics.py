"""Forces, moments and the state derivative of longitudinal flight (notes 4.2-4.3).

Free flight: the equations (4.16) in the states V, alpha, theta, q with the navigation
equations (4.15) for range p and height h. The alpha-dot lift term of (4.8) makes the
alpha equation implicit; it is linear in alpha-dot and is solved exactly here.
Every array function broadcasts over leading array axes and is complex-step safe;
:func:`scalar_state_derivative` is the integrator's float-only fast path of the same equations.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from aerotool.core import aero as ae
from aerotool.core.aircraft import Aircraft
from aerotool.core.constants import FT_LB_S_PER_HP

STATE_NAMES = ("V", "alpha", "theta", "q", "p", "h")
"""Order of the free-flight state vector: ft/s, rad, rad, rad/s, ft, ft."""


@dataclass(frozen=True)
class FlightForces:
    """Forces (lb) and moment about the cm (lb*ft) at one flight condition.

    Attributes
    ----------
    L, D : ndarray
        Lift (dynamic CL, 4.8) and drag (CD from the static CL, 4.9).
    T : ndarray
        Thrust.
    M : ndarray
        Aerodynamic pitching moment about the cm (4.7 with the moment transfer).
    M_T : ndarray
        Thrust moment e_T T (4.10).
    CL, CD, CM : ndarray
        Coefficients (CL dynamic, CM about the cm).
    """

    L: NDArray
    D: NDArray
    T: NDArray
    M: NDArray
    M_T: NDArray
    CL: NDArray
    CD: NDArray
    CM: NDArray


def flight_forces(
    ac: Aircraft,
    V_ft_s: ArrayLike,
    alpha_rad: ArrayLike,
    elevator_rad: ArrayLike,
    throttle: ArrayLike,
    rho_slug_ft3: ArrayLike,
    q_rad_s: ArrayLike = 0.0,
    alphadot_rad_s: ArrayLike = 0.0,
    exact_moment: bool = False,
    x_cm: ArrayLike | None = None,
) -> FlightForces:
    """Aerodynamic and thrust forces and moments.

    Notes
    -----
    CL = CL(alpha, el) + cbar/2V (CL_alphadot alphadot + CL_q q)          (4.8)
    CD = CD_min + k (CL(alpha, el) - CL_at_CD_min)^2, static CL           (4.9)
         (or the tabulated CD(alpha))
    CM_R = CM(alpha, el) + cbar/2V (CM_alphadot alphadot + CM_q q)         (4.7)
    With a table (:mod:`aerotool.core.aero_table`) CL(alpha, 0) and CM(alpha, 0) are
    interpolated; NaN outside its alpha range.
    CM = CM_R - CL x (4.6), or CM_R + CZ x - CX z (3.17) with `exact_moment`.
    """
    a = ac.aero
    V = np.asarray(V_ft_s)
    alpha = np.asarray(alpha_rad)
    q = np.asarray(q_rad_s)
    alphadot = np.asarray(alphadot_rad_s)
    rate_scale = ac.chord_ft / (2.0 * V)
    CL_static = ae.lift_coefficient(a, alpha, elevator_rad)
    CL = CL_static + rate_scale * (a.CL_alphadot * alphadot + a.CL_q * q)
    CD = ae.drag_coefficient(a, CL_static, alpha)
    CM_R = ae.moment_coefficient_R(a, alpha, elevator_rad) + rate_scale * (a.CM_alphadot * alphadot + a.CM_q * q)
    x = ac.x_cm if x_cm is None else x_cm
    CM = ae.transfer_moment(CM_R, alpha, CL, CD, x, ac.z_cm, exact_moment)
    qbar_S = 0.5 * np.asarray(rho_slug_ft3) * V**2 * ac.wing_area_ft2
    T = ac.propulsion.thrust_lb(throttle, V)
    return FlightForces(
        L=qbar_S * CL,
        D=qbar_S * CD,
        T=T,
        M=qbar_S * ac.chord_ft * CM,
        M_T=ac.propulsion.thrust_moment_arm_ft * T,
        CL=CL,
        CD=CD,
        CM=CM,
    )


def trim_residuals(
    ac: Aircraft,
    V_ft_s: ArrayLike,
    alpha_rad: ArrayLike,
    gamma_rad: ArrayLike,
    elevator_rad: ArrayLike,
    throttle: ArrayLike,
    rho_slug_ft3: ArrayLike,
    exact_moment: bool = False,
    x_cm: ArrayLike | None = None,
    load_factor: float = 1.0,
) -> tuple[NDArray, NDArray, NDArray]:
    """The steady-flight equations (4.17): zero at a trim.

    `x_cm` (fractions of cbar) overrides the aircraft's, so a cg sweep is one array call.
    A `load_factor` n other than 1 is the steady pull-up at the bottom of the manoeuvre:
    (4.16) with alpha-dot = 0 and theta-dot = gamma-dot = q = (n - 1) g / V, so the normal
    equation gains -m V q = -W (n - 1) and lift and moment their q terms (4.7, 4.8).

    Returns
    -------
    along, normal : ndarray
        -D - W sin(gamma) + T cos(alpha - eps) and L - W cos(gamma) + T sin(alpha - eps), lb.
    moment : ndarray
        M + M_T about the cm, lb*ft.
    """
    q = (load_factor - 1.0) * ac.gravity_ft_s2 / np.asarray(V_ft_s) if load_factor != 1.0 else 0.0
    f = flight_forces(ac, V_ft_s, alpha_rad, elevator_rad, throttle, rho_slug_ft3, q_rad_s=q,
                      exact_moment=exact_moment, x_cm=x_cm)
    W = ac.weight_lb
    eps = ac.propulsion.thrust_angle_rad
    alpha = np.asarray(alpha_rad)
    gamma = np.asarray(gamma_rad)
    along = -f.D - W * np.sin(gamma) + f.T * np.cos(alpha - eps)
    normal = f.L - W * np.cos(gamma) + f.T * np.sin(alpha - eps) - W * (load_factor - 1.0)
    return along, normal, f.M + f.M_T


def trim_jacobian(
    ac: Aircraft,
    V_ft_s: ArrayLike,
    alpha_rad: ArrayLike,
    gamma_rad: ArrayLike,
    elevator_rad: ArrayLike,
    throttle: ArrayLike,
    rho_slug_ft3: ArrayLike,
    exact_moment: bool = False,
    x_cm: ArrayLike | None = None,
    load_factor: float = 1.0,
) -> tuple[NDArray, NDArray]:
    """The steady-flight equations (4.17) of :func:`trim_residuals` and their derivatives, written out.

    Parameters are those of :func:`trim_residuals` (real arrays, broadcast together).

    Returns
    -------
    r : ndarray, shape (..., 3)
        Along the path, normal to it (lb), moment about the cm (lb*ft).
    J : ndarray, shape (..., 3, 5)
        d r_i / d(alpha, V, gamma, elevator, throttle): exact, as a complex-step derivative
        of :func:`trim_residuals` is, at a fraction of its cost (the trim's Newton iteration
        evaluates it at every step). NaN where the equations are (outside a table).

    Notes
    -----
    The static coefficients' slopes are CL_alpha, CM_alpha (or the table's, 3.13, 3.30) and
    dCD/dCL = 2 k (CL - CL_at_CD_min) (3.14; a tabulated CD has its own slope); the pull-up's
    q terms (4.7, 4.8) scale with (cbar / 2V) q = cbar (n - 1) g / (2 V^2).
    """
    a, p = ac.aero, ac.propulsion
    V, alpha, gamma = np.asarray(V_ft_s), np.asarray(alpha_rad), np.asarray(gamma_rad)
    W, S, c, eps, e_T = ac.weight_lb, ac.wing_area_ft2, ac.chord_ft, p.thrust_angle_rad, p.thrust_moment_arm_ft
    x = np.asarray(ac.x_cm if x_cm is None else x_cm)
    CL, CL_a, CL_V, CD, CD_a, CD_e, CM_R, CM_a, CM_V = _coefficients_with_slopes(ac, V, alpha, elevator_rad,
                                                                                load_factor)
    CM = ae.transfer_moment(CM_R, alpha, CL, CD, x, ac.z_cm, exact_moment)
    if exact_moment:
        sa, ca, z = np.sin(alpha), np.cos(alpha), ac.z_cm
        CZ_a, CX_a = -CL_a * ca + CL * sa - CD_a * sa - CD * ca, CL_a * sa + CL * ca - CD_a * ca + CD * sa
        CMd_a = CM_a + CZ_a * x - CX_a * z
        CMd_V = CM_V - CL_V * ca * x - CL_V * sa * z
        CMd_e = a.CM_elevator + (-a.CL_elevator * ca - CD_e * sa) * x - (a.CL_elevator * sa - CD_e * ca) * z
    else:
        CMd_a, CMd_V, CMd_e = CM_a - CL_a * x, CM_V - CL_V * x, a.CM_elevator - a.CL_elevator * x
    qS = 0.5 * np.asarray(rho_slug_ft3) * V**2 * S
    qS_V, qSc = np.asarray(rho_slug_ft3) * S * V, qS * c
    T = p.thrust_lb(throttle, V)
    if p.model == "power":
        T_t = p.efficiency * FT_LB_S_PER_HP / V
        T_V = -T / V
    else:
        T_t, T_V = p.static_thrust_lb + p.thrust_slope_lb_s_ft * V, np.asarray(throttle) * p.thrust_slope_lb_s_ft
    s_t, c_t, s_g, c_g = np.sin(alpha - eps), np.cos(alpha - eps), np.sin(gamma), np.cos(gamma)
    r = [-(qS * CD) - W * s_g + T * c_t, qS * CL - W * c_g + T * s_t - W * (load_factor - 1.0), qSc * CM + e_T * T]
    rows = [[-qS * CD_a - T * s_t, -qS_V * CD + T_V * c_t, -W * c_g, -qS * CD_e, T_t * c_t],
            [qS * CL_a + T * c_t, qS_V * CL + qS * CL_V + T_V * s_t, W * s_g, qS * a.CL_elevator, T_t * s_t],
            [qSc * CMd_a, qS_V * c * CM + qSc * CMd_V + e_T * T_V, 0.0, qSc * CMd_e, e_T * T_t]]
    shape = np.broadcast_shapes(*(np.shape(v) for v in (*r, *rows[0], *rows[1], *rows[2])))
    J = np.empty((*shape, 3, 5))
    for i, row in enumerate(rows):
        for j, value in enumerate(row):
            J[..., i, j] = value
    out = np.empty((*shape, 3))
    for i, value in enumerate(r):
        out[..., i] = value
    return out, J


def _coefficients_with_slopes(ac: Aircraft, V: NDArray, alpha: NDArray, elevator_rad: ArrayLike,
                              load_factor: float) -> tuple[Any, ...]:
    """CL (with a pull-up's q term), dCL/dalpha, dCL/dV, CD, dCD/dalpha, dCD/del, CM_R (with its q term),
    dCM_R/dalpha and dCM_R/dV, as :func:`flight_forces` has the coefficients (alpha-dot = 0)."""
    a = ac.aero
    CL_static = ae.lift_coefficient(a, alpha, elevator_rad)
    CL_a = ae.lift_slope(a, alpha) if a.table is not None else a.CL_alpha
    CM_a = ae.moment_slope_R(a, alpha) if a.table is not None else a.CM_alpha
    CD = ae.drag_coefficient(a, CL_static, alpha)
    if a.table is not None and a.table.has_CD:
        CD_a, CD_e = a.table.curve("CD").slope(alpha), 0.0
    else:
        CD_CL = 2.0 * a.k * (CL_static - a.CL_at_CD_min)
        CD_a, CD_e = CD_CL * CL_a, CD_CL * a.CL_elevator
    CL, CM_R = CL_static, ae.moment_coefficient_R(a, alpha, elevator_rad)
    CL_V = CM_V = np.zeros(())
    if load_factor != 1.0:
        rate_scale = ac.chord_ft / (2.0 * V)
        q = (load_factor - 1.0) * ac.gravity_ft_s2 / V
        lift_q = rate_scale * (a.CL_alphadot * 0.0 + a.CL_q * q)
        moment_q = rate_scale * (a.CM_alphadot * 0.0 + a.CM_q * q)
        CL, CM_R, CL_V, CM_V = CL + lift_q, CM_R + moment_q, -2.0 * lift_q / V, -2.0 * moment_q / V
    return CL, CL_a, CL_V, CD, CD_a, CD_e, CM_R, CM_a, CM_V


def state_derivative(
    ac: Aircraft,
    state: ArrayLike,
    elevator_rad: ArrayLike,
    throttle: ArrayLike,
    exact_moment: bool = False,
    x_cm: ArrayLike | None = None,
    air_mass: AirMass | None = None,
) -> NDArray:
    """Time derivative of the free-flight state (4.16 with 4.15).

    Parameters
    ----------
    ac : Aircraft
    state : array_like, shape (..., 6)
        V (ft/s), alpha (rad), theta (rad), q (rad/s), p (ft), h (ft).
    elevator_rad, throttle : array_like
        Controls, broadcast against the leading axes of `state`.
    exact_moment : bool
        Exact moment transfer (3.17) instead of (4.6).
    x_cm : array_like, optional
        Mass-centre position(s) (fractions of cbar, + forward of R), broadcast against the
        leading axes of `state`; default ``ac.x_cm``. As in :func:`flight_forces`, so the
        dynamics at many cg positions are one array call.
    air_mass : AirMass, optional
        A moving air mass (:class:`AirMass`): V and alpha are then relative to the air, the
        wind's acceleration enters as an apparent force and p, h move with the wind. None
        (still air) is the notes' equations as they are.

    Returns
    -------
    ndarray, shape (..., 6)

    Notes
    -----
    m V' = -D - W sin(gamma) + T cos(alpha - eps)
    m V alpha' = -L + W cos(gamma) - T sin(alpha - eps) + m V q, with L containing
    (cbar/2V) CL_alphadot alpha' qbar S: solved for alpha' as
    alpha' (m V + qbar S cbar CL_alphadot / 2V) = -qbar S (CL_s + cbar/2V CL_q q) + ...
    theta' = q, J2 q' = M + M_T, p' = V cos(gamma), h' = V sin(gamma), gamma = theta - alpha.
    """
    x = np.asarray(state)
    V, alpha, theta, q, h = x[..., 0], x[..., 1], x[..., 2], x[..., 3], x[..., 5]
    m = ac.mass_slug
    W = ac.weight_lb
    eps = ac.propulsion.thrust_angle_rad
    rho = _complex_density(ac, h) if np.iscomplexobj(h) else ac.atmosphere.density(h)
    gamma = theta - alpha
    quasi = flight_forces(ac, V, alpha, elevator_rad, throttle, rho, q_rad_s=q, alphadot_rad_s=0.0,
                          exact_moment=exact_moment, x_cm=x_cm)
    qbar_S = 0.5 * rho * V**2 * ac.wing_area_ft2
    lift_per_alphadot = qbar_S * ac.chord_ft / (2.0 * V) * ac.aero.CL_alphadot
    normal = -quasi.L + W * np.cos(gamma) - quasi.T * np.sin(alpha - eps) + m * V * q
    if air_mass is not None:
        normal = normal - m * np.asarray(air_mass.a_normal)
    alphadot = normal / (m * V + lift_per_alphadot)
    full = flight_forces(ac, V, alpha, elevator_rad, throttle, rho, q_rad_s=q, alphadot_rad_s=alphadot,
                         exact_moment=exact_moment, x_cm=x_cm)
    Vdot = (-full.D - W * np.sin(gamma) + full.T * np.cos(alpha - eps)) / m
    qdot = (full.M + full.M_T) / ac.pitch_inertia_slug_ft2
    pdot, hdot = V * np.cos(gamma), V * np.sin(gamma)
    if air_mass is not None:
        Vdot = Vdot - np.asarray(air_mass.a_along)
        pdot, hdot = pdot - np.asarray(air_mass.headwind_ft_s), hdot + np.asarray(air_mass.up_ft_s)
    return np.stack([Vdot, alphadot, q, qdot, pdot, hdot], axis=-1)


@dataclass(frozen=True)
class AirMass:
    """The wind where the aircraft is, for :func:`state_derivative` (earth axes, arrays broadcast).

    Attributes
    ----------
    headwind_ft_s, up_ft_s : array_like
        H (against the flight, +) and W_up (+ up): the air moves at (-H, W_up) over the ground.
    a_along, a_normal : array_like
        The wind's acceleration dW/dt resolved on the air-relative path (ft/s^2): along it,
        a_along = Wx' cos(gamma) + Wh' sin(gamma); across it, a_normal = Wx' sin(gamma) -
        Wh' cos(gamma), with Wx = -H, Wh = W_up and gamma = theta - alpha (air-relative).
        See :func:`scalar_wind_derivative` for the equations.
    """

    headwind_ft_s: ArrayLike = 0.0
    up_ft_s: ArrayLike = 0.0
    a_along: ArrayLike = 0.0
    a_normal: ArrayLike = 0.0


def gust_state_derivative(
    ac: Aircraft,
    state: ArrayLike,
    elevator_rad: ArrayLike,
    throttle: ArrayLike,
    gust: tuple[ArrayLike, ArrayLike, ArrayLike, ArrayLike],
    exact_moment: bool = False,
) -> NDArray:
    """The state derivative in a uniform gust, with V and alpha relative to the GROUND (for the linear model).

    Parameters
    ----------
    state : array_like, shape (..., 6)
        V_g (ground speed), alpha_g = theta - gamma_g (gamma_g the ground path angle),
        theta, q, p, h.
    gust : tuple of 4 array_like
        u, w, du/dt, dw/dt: the wind, headwind (+ against the flight) and updraft (+ up),
        ft/s, and its rates, ft/s^2.

    Notes
    -----
    The air-relative velocity is the ground velocity minus the wind: with the ground
    components (V_g cos gamma_g, V_g sin gamma_g) and the wind (-u, w), the air-relative
    ones are (V_g cos gamma_g + u, V_g sin gamma_g - w), hence V_a and gamma_a =
    arctan(...) (no small-angle shortcut), alpha_a = theta - gamma_a. The air-relative
    rates are :func:`state_derivative` at (V_a, alpha_a, theta, q) with the wind's
    acceleration as the apparent force (:func:`scalar_wind_derivative`), so the
    CL_alphadot and CM_alphadot terms see alpha_a' (which contains the gust's rate); the
    ground acceleration is the air-relative one plus the wind's, and gives V_g', gamma_g'
    and alpha_g' = q - gamma_g'. With no gust this is :func:`state_derivative` (to
    rounding). Complex-step safe: its derivatives at a trim are the gust columns of B.
    """
    x = np.asarray(state)
    u, w, u_dot, w_dot = (np.asarray(g) for g in gust)
    Vg, ag, theta, q = x[..., 0], x[..., 1], x[..., 2], x[..., 3]
    gg = theta - ag
    vx, vh = Vg * np.cos(gg), Vg * np.sin(gg)
    ax, ah = vx + u, vh - w
    Va = np.sqrt(ax * ax + ah * ah)
    ga = np.arctan(ah / ax)
    wx_dot, wh_dot = -u_dot, w_dot
    air = np.stack([Va, theta - ga, theta, q, x[..., 4], x[..., 5]], axis=-1)
    mass = AirMass(u, w, wx_dot * np.cos(ga) + wh_dot * np.sin(ga), wx_dot * np.sin(ga) - wh_dot * np.cos(ga))
    d = state_derivative(ac, air, elevator_rad, throttle, exact_moment, air_mass=mass)
    Va_dot, ga_dot = d[..., 0], q - d[..., 1]  # gamma_a' = q - alpha_a'
    vx_dot = Va_dot * np.cos(ga) - Va * ga_dot * np.sin(ga) + wx_dot
    vh_dot = Va_dot * np.sin(ga) + Va * ga_dot * np.cos(ga) + wh_dot
    Vg_dot = (vx * vx_dot + vh * vh_dot) / Vg
    gg_dot = (vx * vh_dot - vh * vx_dot) / (Vg * Vg)
    return np.stack([Vg_dot, q - gg_dot, q, d[..., 3], vx, vh], axis=-1)


def _complex_density(ac: Aircraft, h: NDArray) -> NDArray:
    """Density with a complex-step derivative in h (central difference of the real model)."""
    step = 1e-3
    base = ac.atmosphere.density(h.real)
    slope = (ac.atmosphere.density(h.real + step) - ac.atmosphere.density(h.real - step)) / (2 * step)
    return base + slope * (h - h.real)


def pivot_derivative(
    ac: Aircraft,
    state: ArrayLike,
    V_ft_s: float,
    rho_slug_ft3: float,
    elevator_rad: float = 0.0,
    x_cm: ArrayLike | None = None,
) -> NDArray:
    """The pivoted weathercock (3.36): J alpha'' = qbar S cbar^2/(2V) CM_alphadot alpha' + qbar S cbar CM(alpha).

    Parameters
    ----------
    state : array_like, shape (..., 2)
        alpha (rad) and alpha' (rad/s).
    V_ft_s, rho_slug_ft3 : float
        The fixed wind speed and density.
    elevator_rad : float
        Fixed elevator deflection.
    x_cm : array_like, optional
        Position(s) of the pivot O from R (fractions of cbar, + forward), broadcast
        against the leading axes of `state`; default ``ac.x_cm``. One array call
        integrates several pivots together.

    Notes
    -----
    CM(alpha) = CM_R(alpha) - CL(alpha) x with the approximate transfer (3.20), as the
    notes' exercise 15 asks; J is the aircraft's pitch inertia. A table is continued
    linearly past its ends here (the run should stop at them).
    """
    x = np.asarray(state)
    alpha, rate = x[..., 0], x[..., 1]
    where = ac.x_cm if x_cm is None else np.asarray(x_cm)
    qbar_S = 0.5 * rho_slug_ft3 * V_ft_s**2 * ac.wing_area_ft2
    a = ac.aero
    if a.table is not None:  # continued past the table's ends, so a step may look beyond them (no NaN)
        CL = a.table.CL_at(alpha, extend=True) + a.CL_elevator * elevator_rad
        CM = a.table.CM_at(alpha, extend=True) + a.CM_elevator * elevator_rad - CL * where
    else:
        CM = ae.moment_coefficient(a, alpha, elevator_rad, where, exact=False)
    moment = qbar_S * ac.chord_ft * CM + qbar_S * ac.chord_ft**2 / (2.0 * V_ft_s) * ac.aero.CM_alphadot * rate
    return np.stack([rate, moment / ac.pitch_inertia_slug_ft2], axis=-1)


ScalarDerivative = Callable[[float, float, float, float, float, float, float], tuple[float, ...]]
"""f(V, alpha, theta, q, h, elevator, throttle) -> (V', alpha', theta', q', p', h')."""


def scalar_state_derivative(ac: Aircraft, exact_moment: bool = False) -> ScalarDerivative:
    """A fast scalar version of :func:`state_derivative` for the integrator.

    The integrator evaluates the derivative one state at a time; numpy's per-call cost
    dominates there, so this closure does the same arithmetic (4.7-4.10, 4.15, 4.16 with
    alpha' solved from its implicit equation) on Python floats with :mod:`math`, with the
    aircraft's constants bound once. It agrees with :func:`state_derivative` to rounding.

    Parameters
    ----------
    ac : Aircraft
    exact_moment : bool
        Exact moment transfer (3.17) instead of (4.6).

    Returns
    -------
    callable
        ``f(V_ft_s, alpha_rad, theta_rad, q_rad_s, h_ft, elevator_rad, throttle)`` returning
        the six derivatives in :data:`STATE_NAMES` order. The range p does not enter.

    Notes
    -----
    With a table the static CL, CM (and CD) come from :meth:`AeroTable.scalar
    <aerotool.core.aero_table.AeroTable.scalar>`, which continues linearly past the table's
    ends (the simulation stops at the edge by an event); the linear model's closure is
    the notes' formulas inline, as before.
    """
    if ac.aero.table is not None:
        return _scalar_table_derivative(ac, exact_moment)
    a = ac.aero
    m = ac.mass_slug
    W = ac.weight_lb
    S = ac.wing_area_ft2
    c = ac.chord_ft
    J = ac.pitch_inertia_slug_ft2
    x = ac.x_cm
    z = ac.z_cm
    prop = ac.propulsion
    eps = prop.thrust_angle_rad
    e_T = prop.thrust_moment_arm_ft
    power = prop.model == "power"
    k_power = prop.efficiency * FT_LB_S_PER_HP
    T0, TV = prop.static_thrust_lb, prop.thrust_slope_lb_s_ft
    CL0, CLa, CLe, CLad, CLq = a.CL0, a.CL_alpha, a.CL_elevator, a.CL_alphadot, a.CL_q
    CM0, CMa, CMe, CMad, CMq = a.CM0, a.CM_alpha, a.CM_elevator, a.CM_alphadot, a.CM_q
    CDm, kk, CLdm = a.CD_min, a.k, a.CL_at_CD_min
    constant = ac.atmosphere.model == "constant"
    rho_c = ac.atmosphere.density_slug_ft3
    density = ac.atmosphere.density
    sin, cos = math.sin, math.cos

    def f(V: float, alpha: float, theta: float, q: float, h: float, el: float, th: float) -> tuple[float, ...]:
        rho = rho_c if constant else float(density(h))
        qS = 0.5 * rho * V * V * S
        scale = c / (2.0 * V)
        CLs = CL0 + CLa * alpha + CLe * el
        CD = CDm + kk * (CLs - CLdm) ** 2
        gamma = theta - alpha
        T = k_power * th / V if power else th * (T0 + TV * V)
        s_t, c_t = sin(alpha - eps), cos(alpha - eps)
        alphadot = (-qS * (CLs + scale * CLq * q) + W * cos(gamma) - T * s_t + m * V * q) / (
            m * V + qS * scale * CLad
        )
        CL = CLs + scale * (CLad * alphadot + CLq * q)
        CM = CM0 + CMa * alpha + CMe * el + scale * (CMad * alphadot + CMq * q)
        if exact_moment:
            sa, ca = sin(alpha), cos(alpha)
            CM += (-CL * ca - CD * sa) * x - (CL * sa - CD * ca) * z
        else:
            CM -= CL * x
        Vdot = (-qS * CD - W * sin(gamma) + T * c_t) / m
        qdot = (qS * c * CM + e_T * T) / J
        return Vdot, alphadot, q, qdot, V * cos(gamma), V * sin(gamma)

    return f


WindAt = Callable[[float, float], tuple[float, float, float, float, float]]
"""f(t, h) -> (H, W_up, dH/dt at fixed h, dW_up/dt, dH/dh): see :class:`aerotool.core.wind.WindField`."""
WindDerivative = Callable[[float, float, float, float, float, float, float, float, WindAt], tuple[float, ...]]
"""f(t, V, alpha, theta, q, h, elevator, throttle, wind) -> the six derivatives."""


def scalar_wind_derivative(ac: Aircraft, exact_moment: bool = False) -> WindDerivative:
    """:func:`scalar_state_derivative` in a moving air mass (wind, shear, gusts, turbulence).

    The state stays (V, alpha, theta, q, p, h) with V and alpha relative to the AIR, so the
    aerodynamics (4.7-4.10), the alpha-dot and q terms included, see the air-relative
    velocity; p and h move with the ground-relative one.

    Notes
    -----
    With the air moving over the ground at W = (Wx, Wh) = (-H, W_up) (earth axes, x along
    +p, h up), the ground velocity is V_g = V_a + W, and Newton (4.12) m dV_g/dt = F gives
    m dV_a/dt = F - m dW/dt: the wind's acceleration is an apparent force. Resolved on
    the air-relative axes s1 (along V_a, at gamma = theta - alpha) and s3 (normal) as in
    the derivation of (4.14):

        m V'       = -D - W sin(gamma) + T cos(alpha - eps) - m (Wx' cos(gamma) + Wh' sin(gamma))
        m V alpha' = -L + W cos(gamma) - T sin(alpha - eps) + m V q - m (Wx' sin(gamma) - Wh' cos(gamma))
        p' = V cos(gamma) - H,   h' = V sin(gamma) + W_up

    with Wx' = -(dH/dt + dH/dh h') (the shear is felt through the climb rate) and Wh' =
    dW_up/dt. alpha' is solved from its implicit equation exactly as in still air (the
    CL_alphadot term is linear in alpha'). A steady uniform wind has W' = 0: the air-relative
    motion is the still-air one and only p, h drift with the wind.

    Returns
    -------
    callable
        ``f(t, V, alpha, theta, q, h, elevator, throttle, wind)`` with ``wind(t, h)`` as
        :data:`WindAt`. With a table, as :func:`scalar_state_derivative`.
    """
    if ac.aero.table is not None:
        return _scalar_table_wind_derivative(ac, exact_moment)
    a = ac.aero
    m, W, S, c, J = ac.mass_slug, ac.weight_lb, ac.wing_area_ft2, ac.chord_ft, ac.pitch_inertia_slug_ft2
    x, z = ac.x_cm, ac.z_cm
    prop = ac.propulsion
    eps, e_T = prop.thrust_angle_rad, prop.thrust_moment_arm_ft
    power = prop.model == "power"
    k_power = prop.efficiency * FT_LB_S_PER_HP
    T0, TV = prop.static_thrust_lb, prop.thrust_slope_lb_s_ft
    CL0, CLa, CLe, CLad, CLq = a.CL0, a.CL_alpha, a.CL_elevator, a.CL_alphadot, a.CL_q
    CM0, CMa, CMe, CMad, CMq = a.CM0, a.CM_alpha, a.CM_elevator, a.CM_alphadot, a.CM_q
    CDm, kk, CLdm = a.CD_min, a.k, a.CL_at_CD_min
    constant = ac.atmosphere.model == "constant"
    rho_c = ac.atmosphere.density_slug_ft3
    density = ac.atmosphere.density
    sin, cos = math.sin, math.cos

    def f(t: float, V: float, alpha: float, theta: float, q: float, h: float, el: float, th: float,
          wind: WindAt) -> tuple[float, ...]:
        H, up, dH_dt, dup_dt, dH_dh = wind(t, h)
        rho = rho_c if constant else float(density(h))
        qS = 0.5 * rho * V * V * S
        scale = c / (2.0 * V)
        CLs = CL0 + CLa * alpha + CLe * el
        CD = CDm + kk * (CLs - CLdm) ** 2
        gamma = theta - alpha
        sg, cg = sin(gamma), cos(gamma)
        hdot = V * sg + up
        wx_dot = -(dH_dt + dH_dh * hdot)
        T = k_power * th / V if power else th * (T0 + TV * V)
        s_t, c_t = sin(alpha - eps), cos(alpha - eps)
        alphadot = (-qS * (CLs + scale * CLq * q) + W * cg - T * s_t + m * V * q
                    - m * (wx_dot * sg - dup_dt * cg)) / (m * V + qS * scale * CLad)
        CL = CLs + scale * (CLad * alphadot + CLq * q)
        CM = CM0 + CMa * alpha + CMe * el + scale * (CMad * alphadot + CMq * q)
        if exact_moment:
            sa, ca = sin(alpha), cos(alpha)
            CM += (-CL * ca - CD * sa) * x - (CL * sa - CD * ca) * z
        else:
            CM -= CL * x
        Vdot = (-qS * CD - W * sg + T * c_t) / m - (wx_dot * cg + dup_dt * sg)
        qdot = (qS * c * CM + e_T * T) / J
        return Vdot, alphadot, q, qdot, V * cg - H, hdot

    return f


@dataclass(frozen=True)
class _Bound:
    """The constants a table closure binds once (see :func:`scalar_state_derivative`)."""

    m: float
    W: float
    S: float
    c: float
    J: float
    x: float
    z: float
    eps: float
    e_T: float
    power: bool
    k_power: float
    T0: float
    TV: float
    constant: bool
    rho_c: float


def _bound(ac: Aircraft) -> _Bound:
    prop = ac.propulsion
    return _Bound(ac.mass_slug, ac.weight_lb, ac.wing_area_ft2, ac.chord_ft, ac.pitch_inertia_slug_ft2, ac.x_cm,
                  ac.z_cm, prop.thrust_angle_rad, prop.thrust_moment_arm_ft, prop.model == "power",
                  prop.efficiency * FT_LB_S_PER_HP, prop.static_thrust_lb, prop.thrust_slope_lb_s_ft,
                  ac.atmosphere.model == "constant", ac.atmosphere.density_slug_ft3)


TableStatics = Callable[[float, float, float, float], tuple[float, float, float, float, float]]
"""f(V, alpha, el, th) -> (static CL, CD, static CM_R, thrust T, rate scale cbar/2V) on a table."""


def _table_statics(ac: Aircraft) -> TableStatics:
    """The static coefficients and the thrust at one state, for the table closures."""
    a = ac.aero
    assert a.table is not None
    coefficients = a.table.scalar()
    tabulated_drag = a.table.has_CD
    CLe, CMe, CDm, kk, CLdm = a.CL_elevator, a.CM_elevator, a.CD_min, a.k, a.CL_at_CD_min
    b = _bound(ac)
    power, k_power, T0, TV, c = b.power, b.k_power, b.T0, b.TV, b.c

    def statics(V: float, alpha: float, el: float, th: float) -> tuple[float, float, float, float, float]:
        CLt, CMt, CDt = coefficients(alpha)
        CLs = CLt + CLe * el
        CD = CDt if tabulated_drag else CDm + kk * (CLs - CLdm) ** 2
        T = k_power * th / V if power else th * (T0 + TV * V)
        return CLs, CD, CMt + CMe * el, T, c / (2.0 * V)

    return statics


def _scalar_table_derivative(ac: Aircraft, exact_moment: bool) -> ScalarDerivative:
    """:func:`scalar_state_derivative` on a table (same equations, static coefficients interpolated)."""
    a, b = ac.aero, _bound(ac)
    statics = _table_statics(ac)
    CLad, CLq, CMad, CMq = a.CL_alphadot, a.CL_q, a.CM_alphadot, a.CM_q
    m, W, S, c, J, x, z, eps, e_T = b.m, b.W, b.S, b.c, b.J, b.x, b.z, b.eps, b.e_T
    constant, rho_c, density = b.constant, b.rho_c, ac.atmosphere.density
    sin, cos = math.sin, math.cos

    def f(V: float, alpha: float, theta: float, q: float, h: float, el: float, th: float) -> tuple[float, ...]:
        rho = rho_c if constant else float(density(h))
        qS = 0.5 * rho * V * V * S
        CLs, CD, CMs, T, scale = statics(V, alpha, el, th)
        gamma = theta - alpha
        s_t, c_t = sin(alpha - eps), cos(alpha - eps)
        alphadot = (-qS * (CLs + scale * CLq * q) + W * cos(gamma) - T * s_t + m * V * q) / (
            m * V + qS * scale * CLad
        )
        CL = CLs + scale * (CLad * alphadot + CLq * q)
        CM = CMs + scale * (CMad * alphadot + CMq * q)
        if exact_moment:
            sa, ca = sin(alpha), cos(alpha)
            CM += (-CL * ca - CD * sa) * x - (CL * sa - CD * ca) * z
        else:
            CM -= CL * x
        Vdot = (-qS * CD - W * sin(gamma) + T * c_t) / m
        qdot = (qS * c * CM + e_T * T) / J
        return Vdot, alphadot, q, qdot, V * cos(gamma), V * sin(gamma)

    return f


def _scalar_table_wind_derivative(ac: Aircraft, exact_moment: bool) -> WindDerivative:
    """:func:`scalar_wind_derivative` on a table (same equations, static coefficients interpolated)."""
    a, b = ac.aero, _bound(ac)
    statics = _table_statics(ac)
    CLad, CLq, CMad, CMq = a.CL_alphadot, a.CL_q, a.CM_alphadot, a.CM_q
    m, W, S, c, J, x, z, eps, e_T = b.m, b.W, b.S, b.c, b.J, b.x, b.z, b.eps, b.e_T
    constant, rho_c, density = b.constant, b.rho_c, ac.atmosphere.density
    sin, cos = math.sin, math.cos

    def f(t: float, V: float, alpha: float, theta: float, q: float, h: float, el: float, th: float,
          wind: WindAt) -> tuple[float, ...]:
        H, up, dH_dt, dup_dt, dH_dh = wind(t, h)
        rho = rho_c if constant else float(density(h))
        qS = 0.5 * rho * V * V * S
        CLs, CD, CMs, T, scale = statics(V, alpha, el, th)
        gamma = theta - alpha
        sg, cg = sin(gamma), cos(gamma)
        hdot = V * sg + up
        wx_dot = -(dH_dt + dH_dh * hdot)
        s_t, c_t = sin(alpha - eps), cos(alpha - eps)
        alphadot = (-qS * (CLs + scale * CLq * q) + W * cg - T * s_t + m * V * q
                    - m * (wx_dot * sg - dup_dt * cg)) / (m * V + qS * scale * CLad)
        CL = CLs + scale * (CLad * alphadot + CLq * q)
        CM = CMs + scale * (CMad * alphadot + CMq * q)
        if exact_moment:
            sa, ca = sin(alpha), cos(alpha)
            CM += (-CL * ca - CD * sa) * x - (CL * sa - CD * ca) * z
        else:
            CM -= CL * x
        Vdot = (-qS * CD - W * sg + T * c_t) / m - (wx_dot * cg + dup_dt * sg)
        qdot = (qS * c * CM + e_T * T) / J
        return Vdot, alphadot, q, qdot, V * cg - H, hdot

    return f

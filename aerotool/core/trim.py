"""Equilibrium (trim) of the longitudinal equations, batched over conditions (4.17).

A trim fixes two of (V, gamma, elevator, throttle) and solves the three equations (4.17)
for alpha and the other two. The solver is a damped Newton iteration run on all
conditions and on a fan of starting angles of attack at once (numpy arrays of shape
(conditions, starts, 3)); the Jacobian is exact, by complex step. Every converged,
distinct root in the physical domain is kept, so the two level-flight solutions at a
given power (fast and slow) are both found; the one a pilot would fly is reported first.

scipy's root finders solve one system at a time; a cg sweep of 10 000 points is one
batched solve here, which is why this small Newton loop is written out.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from aerotool.core import aero as ae
from aerotool.core.aircraft import Aircraft
from aerotool.core.dynamics import trim_residuals
from aerotool.core.trim_spec import TrimSpec

RAD_PER_DEG = math.pi / 180.0

ALPHA_DOMAIN_RAD = (-20.0 * RAD_PER_DEG, 40.0 * RAD_PER_DEG)
"""Angles of attack searched for trims (rad). Outside the file's limits they are warned about."""
ELEVATOR_DOMAIN_RAD = (-60.0 * RAD_PER_DEG, 60.0 * RAD_PER_DEG)
SPEED_DOMAIN_FT_S = (1.0, 1000.0)
"""Speeds searched (ft/s): up to about Mach 0.9 at sea level; the aerodynamic model is
incompressible, so equilibria beyond it (a vertical dive at Mach 1.7) are not physical."""
GAMMA_DOMAIN_RAD = 60.0 * RAD_PER_DEG
STEEP_PATH_RAD = 30.0 * RAD_PER_DEG
"""|gamma| above which a trim is warned about as steep."""
MACH_08_FT_S = 0.8 * 1116.4
"""Mach 0.8 at sea level (ft/s), above which a trim is warned about."""
"""|gamma| searched: steeper equilibria are outside the conditions the data describe."""
ALPHA_GRID_RAD = np.arange(-20.0, 40.0 + 1e-9, 0.5) * RAD_PER_DEG
"""The alpha grid on which trims are bracketed before Newton's method refines them."""

RESIDUAL_TOL = 1e-9
"""Convergence: |force residual| < RESIDUAL_TOL * max(W, 1 lb) and |moment| likewise * cbar;
then a few more Newton steps take the residual down to rounding (~1e-10 lb)."""
MAX_ITER = 60
GUESS_SWEEPS = 4
SUBDIVISIONS = 12
REFINEMENTS = 2
POLISH_STEPS = 2
ROUNDING_FLOOR = 1e-14
"""Scaled residual at which a converged row stops polishing (rounding level), and at
most 1e-10 lb (lb*ft): the equations' own units, as the tests require 1e-9 there."""


@dataclass(frozen=True)
class TrimPoint:
    """One equilibrium (internal units).

    Attributes
    ----------
    V_ft_s, alpha_rad, gamma_rad, theta_rad, elevator_rad, throttle, thrust_lb : float
    CL, CD, L_over_D : float
    residual : tuple of float
        The equations (4.17) at the solution: along-path force (lb), normal force (lb),
        moment about the cm (lb*ft).
    """

    V_ft_s: float
    alpha_rad: float
    gamma_rad: float
    theta_rad: float
    elevator_rad: float
    throttle: float
    thrust_lb: float
    CL: float
    CD: float
    L_over_D: float
    residual: tuple[float, float, float]


@dataclass(frozen=True)
class TrimResult:
    """A trim: the preferred solution, the others, and what to be careful about.

    Attributes
    ----------
    aircraft : str
    kind : str
        ``level flight``, ``glide``, ``climb``, ``descent`` or ``steady flight``.
    spec : TrimSpec
    solution : TrimPoint
    other_solutions : tuple of TrimPoint
    x_cm, static_margin : float
        Mass centre and x_cm - x_np (fractions of cbar).
    h_ft, rho_slug_ft3 : float
    throttle_unit : str
    warnings : tuple of str
    """

    aircraft: str
    kind: str
    spec: TrimSpec
    solution: TrimPoint
    other_solutions: tuple[TrimPoint, ...]
    x_cm: float
    static_margin: float
    h_ft: float
    rho_slug_ft3: float
    throttle_unit: str
    warnings: tuple[str, ...]


@dataclass(frozen=True)
class BatchTrim:
    """Trims of many conditions solved together (rows; NaN where no trim).

    Attributes
    ----------
    x_cm : ndarray, shape (n,)
    V_ft_s, alpha_rad, gamma_rad, elevator_rad, throttle : ndarray, shape (n,)
        The preferred solution at each condition.
    residual : ndarray, shape (n, 3)
    n_solutions : ndarray of int, shape (n,)
        Distinct equilibria found in the domain (0: none).
    best_residual : ndarray, shape (n, 3)
        Where no trim converged: the smallest residuals reached (lb, lb, lb*ft).
    best_point : ndarray, shape (n, 3)
        Where no trim converged: alpha and the two unknowns at that closest point.
    others : list of ndarray
        Per condition, the other solutions' unknown vectors (k, 3): alpha, u1, u2.
    reverse_thrust : ndarray of bool, shape (n,)
        An equilibrium exists but needs a negative throttle (then `best_point` is it).
    """

    x_cm: NDArray
    V_ft_s: NDArray
    alpha_rad: NDArray
    gamma_rad: NDArray
    elevator_rad: NDArray
    throttle: NDArray
    residual: NDArray
    n_solutions: NDArray
    best_residual: NDArray
    best_point: NDArray
    others: list[NDArray]
    reverse_thrust: NDArray


def _full_vars(spec: TrimSpec, u: NDArray, fixed: dict[str, NDArray]) -> dict[str, NDArray]:
    u1, u2 = spec.unknowns
    values = dict(fixed)
    values["alpha"] = u[..., 0]
    values[u1] = u[..., 1]
    values[u2] = u[..., 2]
    return values


def _residual(ac: Aircraft, spec: TrimSpec, u: NDArray, fixed: dict[str, NDArray], rho: float,
              x_cm: NDArray) -> NDArray:
    v = _full_vars(spec, u, fixed)
    r = trim_residuals(ac, v["V"], v["alpha"], v["gamma"], v["elevator"], v["throttle"], rho,
                       spec.exact_moment, x_cm=x_cm)
    return np.stack(r, axis=-1)


def _guess(ac: Aircraft, spec: TrimSpec, alpha: NDArray, fixed: dict[str, NDArray], rho: float,
           x_cm: NDArray, branch: float = 1.0) -> tuple[NDArray, NDArray]:
    """Unknowns that satisfy two of the three equations approximately at each alpha.

    A few fixed-point sweeps in which each unknown satisfies "its" equation of (4.17)
    with the others held: the elevator the moment (approximate transfer 3.20 plus e_T T),
    the speed the normal force, the throttle (or gamma when the throttle is fixed) the
    along-path force; with V and elevator fixed, gamma comes from the normal force. The
    equation left over is the reduced residual: its sign changes along alpha bracket
    the trims.
    `branch` (+1 or -1) picks climb or descent where gamma comes from cos(gamma).

    Returns
    -------
    u : ndarray, shape (..., 3)
        alpha and the two unknowns.
    reduced : ndarray
        The left-over equation, scaled by W (or W cbar): along-path, normal or moment.
    """
    a = ac.aero
    p = ac.propulsion
    shape = np.broadcast(alpha, x_cm).shape
    alpha = np.broadcast_to(alpha, shape)
    W, S, c = ac.weight_lb, ac.wing_area_ft2, ac.chord_ft
    s_t, c_t = np.sin(alpha - p.thrust_angle_rad), np.cos(alpha - p.thrust_angle_rad)

    def given(name: str, default: float) -> NDArray:
        return np.broadcast_to(fixed[name], shape) if name in fixed else np.full(shape, default)

    el, gamma, th = given("elevator", 0.0), given("gamma", 0.0), given("throttle", 0.0)
    V = given("V", 0.0)
    if "V" not in fixed:
        V = np.sqrt(2.0 * W / (rho * S * ae.lift_coefficient(a, alpha, el)))
    # fixed-point sweeps: each unknown enforces "its" equation with the others held
    for _ in range(GUESS_SWEEPS):
        T = p.thrust_lb(th, V)
        qS = 0.5 * rho * V**2 * S
        if "elevator" not in fixed:  # CM about the cm (3.20) + e_T T = 0, linear in el
            denom = a.CM_elevator - a.CL_elevator * x_cm
            thrust_cm = p.thrust_moment_arm_ft * T / (qS * c)
            num = a.CM0 + a.CM_alpha * alpha - (a.CL0 + a.CL_alpha * alpha) * x_cm + thrust_cm
            el = -num / np.where(np.abs(denom) > 1e-12, denom, np.nan)
        CL = ae.lift_coefficient(a, alpha, el)
        CD = ae.drag_coefficient(a, CL)
        if "V" not in fixed:  # normal equation: qbar S CL = W cos(gamma) - T sin(alpha - eps)
            V = np.sqrt(2.0 * (W * np.cos(gamma) - T * s_t) / (rho * S * CL))
            qS = 0.5 * rho * V**2 * S
            T = p.thrust_lb(th, V)
        if "gamma" not in fixed and "throttle" in fixed:  # along-path equation
            gamma = np.arcsin((T * c_t - qS * CD) / W)
        elif "gamma" not in fixed:  # V and elevator fixed: the normal equation gives gamma
            gamma = branch * np.arccos((qS * CL + T * s_t) / W)
        if "throttle" not in fixed:  # along-path equation: T cos(alpha - eps) = D + W sin(gamma)
            th = p.throttle_for_thrust((qS * CD + W * np.sin(gamma)) / c_t, V)
    values = {"V": V, "gamma": gamma, "elevator": el, "throttle": th}
    u1, u2 = spec.unknowns
    u = np.stack([alpha, values[u1], values[u2]], axis=-1).astype(float)
    r = trim_residuals(ac, V, alpha, gamma, el, th, rho, spec.exact_moment, x_cm=x_cm)
    left_over = {("V", "elevator"): 0, ("elevator", "throttle"): 1, ("gamma", "elevator"): 1}.get(spec.unknowns, 2)
    reduced = r[left_over] / (W * (ac.chord_ft if left_over == 2 else 1.0))
    return u, reduced


def _starts(ac: Aircraft, spec: TrimSpec, fixed: dict[str, NDArray], rho: float, x_cm: NDArray,
            per_condition: int = 4) -> NDArray:
    """Newton starts near every sign change of the reduced residual along alpha.

    Returns an array (n, k, 3), NaN for unused slots; where a condition has no bracket,
    its last start is the grid point of smallest reduced residual, so that it still
    reports how close it came.
    """
    branches = (1.0, -1.0) if spec.unknowns == ("gamma", "throttle") else (1.0,)
    starts = []
    for branch in branches:
        with np.errstate(all="ignore"):
            u, red = _guess(ac, spec, ALPHA_GRID_RAD[None, :], fixed, rho, x_cm, branch)
        n, m = red.shape
        finite = np.isfinite(red) & _in_domain(spec, u)
        change = finite[:, :-1] & finite[:, 1:] & (np.sign(red[:, :-1]) != np.sign(red[:, 1:]))
        # the first `per_condition` sign changes of each row (by grid position)
        pos = np.where(change, np.arange(m - 1)[None, :], m)
        first = np.sort(pos, axis=1)[:, :per_condition]
        has = first < m
        j = np.minimum(first, m - 2)
        a0 = ALPHA_GRID_RAD[j]
        width = ALPHA_GRID_RAD[1] - ALPHA_GRID_RAD[0]
        r0 = np.take_along_axis(red, j, axis=1)
        frac = np.linspace(0.0, 1.0, SUBDIVISIONS + 1)
        # Where every condition has at most one bracket, Newton's method starts well from
        # the linear interpolation inside it. Where a condition has several, neighbouring
        # roots may share a hump of the reduced residual and an interpolated start can lead
        # to the wrong one: refine the brackets on a finer grid inside them (twice), all
        # brackets in one call.
        refine = bool((has.sum(axis=1) > 1).any())
        if not refine:
            w = np.where(has, r0 / (r0 - np.take_along_axis(red, j + 1, axis=1)), 0.0)[..., None]
            u0 = np.take_along_axis(u, j[..., None], axis=1)
            sc = u0 + w * (np.take_along_axis(u, (j + 1)[..., None], axis=1) - u0)
        for _ in range(REFINEMENTS if refine else 0):
            sub = a0[..., None] + width * frac
            with np.errstate(all="ignore"):
                _, rs = _guess(ac, spec, sub.reshape(n, -1), fixed, rho, x_cm, branch)
            rs = rs.reshape(sub.shape)
            flip = np.sign(rs[..., 1:]) != np.sign(r0[..., None])
            k = np.where(flip.any(axis=-1), np.argmax(flip, axis=-1), 0)
            a0 = np.take_along_axis(sub, k[..., None], axis=-1)[..., 0]
            r0 = np.take_along_axis(rs, k[..., None], axis=-1)[..., 0]
            width = width / SUBDIVISIONS
        if refine:
            with np.errstate(all="ignore"):
                sc, _ = _guess(ac, spec, a0 + 0.5 * width, fixed, rho, x_cm, branch)
        sc = np.where(has[..., None], sc, np.nan)
        # a pair of roots closer than the grid spacing shows no sign change, only a dip of
        # |reduced| towards zero: start from both neighbours of such a local minimum
        mag = np.where(finite, np.abs(red), np.inf)
        inner = mag[:, 1:-1]
        step = np.maximum(np.abs(red[:, 2:] - red[:, 1:-1]), np.abs(red[:, 1:-1] - red[:, :-2]))
        dip = ((inner < mag[:, :-2]) & (inner < mag[:, 2:]) & ((inner < 2.0 * step) | (inner < 1e-2))
               & ~change[:, 1:] & ~change[:, :-1])
        dpos = np.where(dip, np.arange(1, m - 1)[None, :], m)
        dj = np.sort(dpos, axis=1)[:, :1]
        dhas = dj < m
        dj = np.minimum(dj, m - 2)
        for shift in (-1, 1):
            nb = np.take_along_axis(u, (dj + shift)[..., None], axis=1)
            starts.append(np.where(dhas[..., None], nb, np.nan))
        has = has | dhas.any(axis=1, keepdims=True)
        # the closest-approach start only runs where no bracket was found
        closest = np.argmin(mag, axis=1)
        fallback = np.take_along_axis(u, closest[:, None, None], axis=1)
        if not np.isfinite(fallback).all():
            with np.errstate(all="ignore"):
                fallback = np.where(np.isfinite(fallback), fallback, _fallback_start(ac, spec, fixed, rho, x_cm))
        fallback = np.where(has.any(axis=1)[:, None, None], np.nan, fallback)
        starts.append(np.concatenate([sc, fallback], axis=1))
    return np.concatenate(starts, axis=1)


def _fallback_start(ac: Aircraft, spec: TrimSpec, fixed: dict[str, NDArray], rho: float, x_cm: NDArray) -> NDArray:
    """A finite start (alpha 5 deg, guessed unknowns, 100 ft/s) for a row with no usable grid point."""
    u, _ = _guess(ac, spec, np.array([[5.0 * RAD_PER_DEG]]), fixed, rho, x_cm)
    defaults = {"V": 100.0, "gamma": 0.0, "elevator": 0.0, "throttle": 0.0}
    for i, name in enumerate(spec.unknowns, start=1):
        u[..., i] = np.where(np.isfinite(u[..., i]), u[..., i], defaults[name])
    return u


def _in_domain(spec: TrimSpec, u: NDArray, physical: bool = True) -> NDArray:
    """Inside the searched domain; `physical` also requires throttle >= 0 (no reverse thrust)."""
    ok = (u[..., 0] > ALPHA_DOMAIN_RAD[0]) & (u[..., 0] < ALPHA_DOMAIN_RAD[1])
    for i, name in enumerate(spec.unknowns, start=1):
        if name == "V":
            ok &= (u[..., i] > SPEED_DOMAIN_FT_S[0]) & (u[..., i] < SPEED_DOMAIN_FT_S[1])
        elif name == "gamma":
            ok &= np.abs(u[..., i]) < GAMMA_DOMAIN_RAD
        elif name == "elevator":
            ok &= (u[..., i] > ELEVATOR_DOMAIN_RAD[0]) & (u[..., i] < ELEVATOR_DOMAIN_RAD[1])
        elif physical:
            ok &= u[..., i] >= -1e-9
    return ok


def solve_batch(
    ac: Aircraft,
    spec: TrimSpec,
    x_cm: ArrayLike | None = None,
    h_ft: float = 0.0,
    varying: dict[str, NDArray] | None = None,
) -> BatchTrim:
    """Trim at every mass-centre position in `x_cm` (fractions of cbar), all at once.

    Parameters
    ----------
    ac : Aircraft
    spec : TrimSpec
        What is fixed (two of V, gamma, elevator, throttle).
    x_cm : array_like, shape (n,), optional
        Mass-centre positions; default the aircraft's.
    h_ft : float
        Height (ft) for the density.
    varying : dict, optional
        Per-condition values (arrays of length n) of some fixed variables, replacing
        the spec's value: e.g. ``{"V": speeds}`` for a scan over speed.
    """
    xs = np.atleast_1d(np.asarray(ac.x_cm if x_cm is None else x_cm, dtype=float))
    varying = varying or {}
    n = max([xs.size, *(np.size(v) for v in varying.values())])
    xs = np.broadcast_to(xs, (n,)).copy()
    rho = float(ac.atmosphere.density(h_ft))
    fixed = {k: np.broadcast_to(np.asarray(varying.get(k, v), dtype=float), (n,)).reshape(n, 1)
             for k, v in spec.fixed.items()}
    x_grid = xs[:, None]
    u0 = _starts(ac, spec, fixed, rho, x_grid)
    s = u0.shape[1]
    scale = np.array([1.0, 1.0, ac.chord_ft]) * max(ac.weight_lb, 1.0)
    x_flat = np.broadcast_to(x_grid, (n, s)).reshape(-1)
    fixed_flat = {k: np.broadcast_to(v, (n, s)).reshape(-1) for k, v in fixed.items()}

    index = np.arange(n * s)

    def residual_rows(u: NDArray, rows_idx: NDArray) -> NDArray:
        f = {k: v[rows_idx] for k, v in fixed_flat.items()}
        return _residual(ac, spec, u, f, rho, x_flat[rows_idx])

    u, r = _newton_rows(residual_rows, u0.reshape(-1, 3), index, scale, lambda v: _in_domain(spec, v, False))
    u = u.reshape(n, s, 3)
    r = r.reshape(n, s, 3)
    return _collect(ac, spec, xs, u, r, scale, rho, {k: v[:, 0] for k, v in fixed.items()})


def _newton_rows(
    residual_rows: Callable[[NDArray, NDArray], NDArray],
    u0: NDArray,
    index: NDArray,
    scale: NDArray,
    valid: Callable[[NDArray], NDArray],
) -> tuple[NDArray, NDArray]:
    """Damped Newton on stacked 3-by-3 systems, each row with its own fixed parameters.

    The Jacobian is exact by complex step (J[:, :, j] = Im f(u + i h e_j) / h), and the
    same three complex evaluations give the residual (their real part, exact to O(h^2)),
    so every trial point costs one call and an accepted trial already carries the next
    Jacobian. A step is halved until the scaled residual norm decreases and the iterate
    stays in the domain. Rows stop when converged (|r| <= RESIDUAL_TOL * scale, then
    POLISH_STEPS more steps) or stalled.
    """
    current = {"rows": index}
    h = 1e-30
    eye = np.eye(3)

    def evaluate(x: NDArray) -> tuple[NDArray, NDArray]:
        rows = current["rows"]
        xc = (x[:, None, :] + 1j * h * eye[None, :, :]).reshape(-1, 3)
        f = residual_rows(xc, np.repeat(rows, 3)).reshape(x.shape[0], 3, 3)
        return f[:, 0, :].real, f.imag.transpose(0, 2, 1) / h

    u = u0.copy()
    r = np.full_like(u, np.nan)
    jac = np.zeros((u.shape[0], 3, 3))
    active = np.isfinite(u).all(axis=-1)
    polished = np.zeros(u.shape[0], dtype=int)
    with np.errstate(all="ignore"):
        current["rows"] = index[active]
        r[active], jac[active] = evaluate(u[active])
        for _ in range(MAX_ITER):
            idx = np.nonzero(active)[0]
            if idx.size == 0:
                break
            x = u[idx]
            rx = r[idx]
            J = jac[idx]
            singular = ~np.isfinite(J).all(axis=(1, 2))
            J[singular] = eye
            det = np.linalg.det(J / scale[None, :, None])
            singular |= ~np.isfinite(det) | (np.abs(det) < 1e-250)
            J[singular] = eye
            step = -np.linalg.solve(J, rx[..., None])[..., 0]
            norm0 = np.linalg.norm(rx / scale, axis=-1)
            lam = 1.0
            accepted = np.zeros(idx.size, dtype=bool)
            new_x, new_r, new_j = x.copy(), rx.copy(), J.copy()
            todo = np.arange(idx.size)
            for _ in range(14):
                trial = x[todo] + lam * step[todo]
                ok = valid(trial)
                rt = np.full_like(trial, np.inf)
                jt = np.zeros((todo.size, 3, 3))
                if ok.any():
                    current["rows"] = index[idx[todo[ok]]]
                    rt[ok], jt[ok] = evaluate(trial[ok])
                nt = np.linalg.norm(rt / scale, axis=-1)
                take = np.isfinite(nt) & (nt <= norm0[todo] * (1 - 1e-4 * lam))
                new_x[todo[take]] = trial[take]
                new_r[todo[take]] = rt[take]
                new_j[todo[take]] = jt[take]
                accepted[todo[take]] = True
                todo = todo[~take]
                if todo.size == 0:
                    break
                lam *= 0.5
            u[idx] = new_x
            r[idx] = new_r
            jac[idx] = new_j
            converged = (np.abs(new_r) <= RESIDUAL_TOL * scale).all(axis=-1)
            polished[idx] += converged
            # past convergence, keep stepping down to the rounding floor (a step that no
            # longer lowers the residual is refused and ends the row; so does reaching it)
            at_floor = (np.abs(new_r) <= np.minimum(ROUNDING_FLOOR * scale, 1e-10)).all(axis=-1)
            active[idx[(polished[idx] > POLISH_STEPS) | at_floor | ~accepted | singular]] = False
    return u, r


def _collect(ac: Aircraft, spec: TrimSpec, xs: NDArray, u: NDArray, r: NDArray, scale: NDArray,
             rho: float, fixed: dict[str, NDArray]) -> BatchTrim:
    n, s, _ = u.shape
    roots = (np.abs(r) <= RESIDUAL_TOL * scale).all(axis=-1) & _in_domain(spec, u, False)
    converged = roots & _in_domain(spec, u)
    reverse = roots & ~converged  # equilibria that need negative thrust
    # distinct roots: sort converged starts by alpha, drop near-duplicates
    key = np.where(converged, u[..., 0], np.inf)
    order = np.argsort(key, axis=1)
    us = np.take_along_axis(u, order[..., None], axis=1)
    cs = np.take_along_axis(converged, order, axis=1)
    diff = np.abs(np.diff(us, axis=1)) / (np.abs(us[:, 1:]) + np.array([1.0, 1.0, 1.0]))
    distinct = np.concatenate([cs[:, :1], cs[:, 1:] & (diff.max(axis=-1) > 1e-6)], axis=1)
    n_solutions = distinct.sum(axis=1)
    full = _full_vars(spec, us, {k: np.broadcast_to(v[:, None], (n, s)) for k, v in fixed.items()})
    score = _preference(ac, full) + np.where(distinct, 0.0, np.inf)
    best = np.argmin(score, axis=1)
    pick = np.take_along_axis(us, best[:, None, None], axis=1)[:, 0]
    has = n_solutions > 0
    nan3 = np.full(3, np.nan)
    chosen = np.where(has[:, None], pick, nan3)
    values = _full_vars(spec, chosen, fixed)
    res = np.where(has[:, None], _residual(ac, spec, pick, fixed, rho, xs), np.nan)
    # closest approach where nothing converged
    norm = np.where(np.isfinite(r).all(axis=-1), np.linalg.norm(r / scale, axis=-1), np.inf)
    norm = np.where(reverse, 0.0, norm)  # a reverse-thrust root is "closest" and explains the failure
    closest = np.argmin(norm, axis=1)
    best_r = np.take_along_axis(r, closest[:, None, None], axis=1)[:, 0]
    best_u = np.take_along_axis(u, closest[:, None, None], axis=1)[:, 0]
    others = [us[i][distinct[i] & (np.arange(s) != best[i])] for i in range(n)] if (n_solutions > 1).any() else [
        np.empty((0, 3))] * n
    return BatchTrim(
        x_cm=xs,
        V_ft_s=np.asarray(values["V"], dtype=float) * np.ones(n),
        alpha_rad=np.asarray(values["alpha"], dtype=float),
        gamma_rad=np.asarray(values["gamma"], dtype=float) * np.ones(n),
        elevator_rad=np.asarray(values["elevator"], dtype=float) * np.ones(n),
        throttle=np.asarray(values["throttle"], dtype=float) * np.ones(n),
        residual=res,
        n_solutions=n_solutions,
        best_residual=best_r,
        best_point=best_u,
        others=others,
        reverse_thrust=reverse.any(axis=1),
    )


def _preference(ac: Aircraft, v: dict[str, NDArray]) -> NDArray:
    """Lower is what a pilot would fly: inside the file's limits, positive lift, a moderate
    path and speed (each thing warned about counts against), then the lowest alpha."""
    lim = ac.limits
    alpha = v["alpha"]
    CL = ae.lift_coefficient(ac.aero, alpha, v["elevator"])
    warned = (CL < 0).astype(float) + (np.abs(v["gamma"]) > STEEP_PATH_RAD) + (v["V"] > MACH_08_FT_S)
    penalty = ((alpha < lim.alpha_rad[0]) | (alpha > lim.alpha_rad[1])).astype(float)
    el = v["elevator"]
    penalty += ((el < lim.elevator_rad[0]) | (el > lim.elevator_rad[1])).astype(float)
    if lim.throttle is not None:
        th = v["throttle"]
        penalty += ((th < lim.throttle[0] - 1e-9) | (th > lim.throttle[1] + 1e-9)).astype(float)
    return np.nan_to_num((penalty + warned) * 100.0 + alpha, nan=np.inf)


def _point(ac: Aircraft, spec: TrimSpec, u: NDArray, x_cm: float, rho: float) -> TrimPoint:
    v = _full_vars(spec, u[None, :], {k: np.array([val]) for k, val in spec.fixed.items()})
    V, alpha, gamma = float(v["V"][0]), float(v["alpha"][0]), float(v["gamma"][0])
    el, th = float(v["elevator"][0]), float(v["throttle"][0])
    r = trim_residuals(ac, V, alpha, gamma, el, th, rho, spec.exact_moment, x_cm=x_cm)
    CL = float(ae.lift_coefficient(ac.aero, alpha, el))
    CD = float(ae.drag_coefficient(ac.aero, CL))
    return TrimPoint(
        V_ft_s=V, alpha_rad=alpha, gamma_rad=gamma, theta_rad=alpha + gamma, elevator_rad=el, throttle=th,
        thrust_lb=float(ac.propulsion.thrust_lb(th, V)), CL=CL, CD=CD, L_over_D=CL / CD,
        residual=(float(r[0]), float(r[1]), float(r[2])),
    )


def _warnings(ac: Aircraft, p: TrimPoint, margin: float) -> list[str]:
    lim = ac.limits
    d = 180.0 / math.pi
    out = []
    if not lim.alpha_rad[0] <= p.alpha_rad <= lim.alpha_rad[1]:
        beyond = " (beyond stall: the linear lift model does not hold there)" if p.alpha_rad > lim.alpha_rad[1] else ""
        out.append(f"alpha = {p.alpha_rad * d:.2f} deg is outside the aircraft's limits "
                   f"[{lim.alpha_rad[0] * d:g}, {lim.alpha_rad[1] * d:g}] deg{beyond}")
    if not lim.elevator_rad[0] <= p.elevator_rad <= lim.elevator_rad[1]:
        out.append(f"elevator = {p.elevator_rad * d:.2f} deg is outside the aircraft's limits "
                   f"[{lim.elevator_rad[0] * d:g}, {lim.elevator_rad[1] * d:g}] deg")
    if lim.throttle is not None and not lim.throttle[0] - 1e-9 <= p.throttle <= lim.throttle[1] + 1e-9:
        out.append(f"throttle = {p.throttle:.4g} is outside the aircraft's limits "
                   f"[{lim.throttle[0]:g}, {lim.throttle[1]:g}] {ac.propulsion.throttle_unit}")
    if abs(p.gamma_rad) > STEEP_PATH_RAD:
        out.append(f"gamma = {p.gamma_rad * d:.1f} deg: a steep {'climb' if p.gamma_rad > 0 else 'dive'}, "
                   "far from the conditions the aerodynamic data describe")
    if p.V_ft_s > MACH_08_FT_S:
        out.append(f"V = {p.V_ft_s:.0f} ft/s is above Mach 0.8 at sea level: the incompressible "
                   "aerodynamic model does not hold there")
    if p.CL < 0:
        out.append(f"CL = {p.CL:.4f} is negative: this equilibrium flies with negative lift")
    if margin < -1e-12:
        out.append(f"the cg is behind the neutral point (static margin {margin:.4f} cbar): "
                   "this trim is statically unstable")
    return out


def _others_warning(ac: Aircraft, kind: str, others: tuple[TrimPoint, ...]) -> str:
    d = 180.0 / math.pi
    lim = ac.limits.alpha_rad
    parts = [f"V = {p.V_ft_s:.1f} ft/s, alpha = {p.alpha_rad * d:.2f} deg"
             + (" (outside the alpha limits)" if not lim[0] <= p.alpha_rad <= lim[1] else "") for p in others]
    return (f"{len(others) + 1} {kind} equilibria exist; reporting the one a pilot would fly (inside the limits, "
            f"lowest alpha); also: {'; '.join(parts)} (see other_solutions)")


def trim(ac: Aircraft, spec: TrimSpec, h_ft: float = 0.0) -> TrimResult:
    """The trim of one condition, with every other equilibrium and warnings.

    Parameters
    ----------
    ac : Aircraft
    spec : TrimSpec
        Two fixed variables of (V, gamma, elevator, throttle).
    h_ft : float
        Height (ft) for the density (matters with the ISA atmosphere).

    Raises
    ------
    NoSolutionError
        No equilibrium in the physical domain; the message says why in flight terms
        and how close the solver came (residual of each equation).
    """
    from aerotool.core.trim_explain import explain_no_trim

    batch = solve_batch(ac, spec, h_ft=h_ft)
    rho = float(ac.atmosphere.density(h_ft))
    kind = spec.describe()
    if batch.n_solutions[0] == 0:
        raise explain_no_trim(ac, spec, h_ft, batch.best_point[0], batch.best_residual[0],
                              bool(batch.reverse_thrust[0]))
    chosen = np.array([batch.alpha_rad[0], *(_unknown_values(spec, batch))])
    solution = _point(ac, spec, chosen, ac.x_cm, rho)
    others = tuple(_point(ac, spec, u, ac.x_cm, rho) for u in batch.others[0])
    margin = float(ae.static_margin(ac.aero, ac.x_cm))
    return TrimResult(
        aircraft=ac.name, kind=kind, spec=spec, solution=solution, other_solutions=others, x_cm=ac.x_cm,
        static_margin=margin, h_ft=h_ft, rho_slug_ft3=rho, throttle_unit=ac.propulsion.throttle_unit,
        warnings=tuple(_warnings(ac, solution, margin) + ([_others_warning(ac, kind, others)] if others else [])),
    )


def _unknown_values(spec: TrimSpec, b: BatchTrim) -> list[float]:
    columns = {"V": b.V_ft_s, "gamma": b.gamma_rad, "elevator": b.elevator_rad, "throttle": b.throttle}
    return [float(columns[name][0]) for name in spec.unknowns]

"""Trims of many conditions solved together: the batched solve of the equations (4.17).

A trim fixes two of (V, gamma, elevator, throttle) and solves the three equations (4.17)
for alpha and the other two. The solver is a damped Newton iteration
(:mod:`aerotool.core.trim_newton`) run on all conditions and on a fan of starting angles
of attack at once (:mod:`aerotool.core.trim_starts`; numpy arrays of shape (conditions,
starts, 3)); the Jacobian is exact, written out (:func:`aerotool.core.dynamics.trim_jacobian`).
Every converged, distinct root in the physical domain is kept, so the two level-flight
solutions at a given power (fast and slow) are both found; the one a pilot would fly is
reported first.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from aerotool.core import aero as ae
from aerotool.core.aircraft import Aircraft
from aerotool.core.dynamics import trim_jacobian, trim_residuals
from aerotool.core.last_axis import all_last, finite_last, max_last, norm_last
from aerotool.core.trim_domain import MACH_08_FT_S, RESIDUAL_TOL, STEEP_PATH_RAD, THROTTLE_TOL, in_domain
from aerotool.core.trim_newton import newton_rows
from aerotool.core.trim_spec import VARIABLES, TrimSpec
from aerotool.core.trim_starts import starts

DISTINCT_RELATIVE = 1e-6
"""Converged roots closer than this (relative, in every unknown) are one equilibrium."""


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


def full_vars(spec: TrimSpec, u: NDArray, fixed: dict[str, NDArray]) -> dict[str, NDArray]:
    """All five trim variables (``alpha``, ``V``, ``gamma``, ``elevator``, ``throttle``) from unknowns `u` (..., 3)."""
    u1, u2 = spec.unknowns
    values = dict(fixed)
    values["alpha"] = u[..., 0]
    values[u1] = u[..., 1]
    values[u2] = u[..., 2]
    return values


def _residual(ac: Aircraft, spec: TrimSpec, u: NDArray, fixed: dict[str, NDArray], rho: float,
              x_cm: NDArray) -> NDArray:
    """The equations (4.17) at unknowns `u`, stacked on the last axis (lb, lb, lb*ft)."""
    v = full_vars(spec, u, fixed)
    r = trim_residuals(ac, v["V"], v["alpha"], v["gamma"], v["elevator"], v["throttle"], rho,
                       spec.exact_moment, x_cm=x_cm, load_factor=spec.load_factor)
    return np.stack(r, axis=-1)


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

    Returns
    -------
    BatchTrim
        Conditions without an equilibrium in the domain are NaN rows with
        ``n_solutions == 0`` (overflowing or degenerate aircraft data end there too).
    """
    xs = np.atleast_1d(np.asarray(ac.x_cm if x_cm is None else x_cm, dtype=float))
    varying = varying or {}
    n = max([xs.size, *(np.size(v) for v in varying.values())])
    xs = np.broadcast_to(xs, (n,)).copy()
    rho = float(ac.atmosphere.density(h_ft))
    fixed = {k: np.broadcast_to(np.asarray(varying.get(k, v), dtype=float), (n,)).reshape(n, 1)
             for k, v in spec.fixed.items()}
    x_grid = xs[:, None]
    with np.errstate(all="ignore"):
        u0 = starts(ac, spec, fixed, rho, x_grid)
        s = u0.shape[1]
        scale = np.array([1.0, 1.0, ac.chord_ft]) * max(ac.weight_lb, 1.0)
        x_flat = np.broadcast_to(x_grid, (n, s)).reshape(-1)
        fixed_flat = {k: np.broadcast_to(v, (n, s)).reshape(-1) for k, v in fixed.items()}

        def residual_rows(u: NDArray, rows_idx: NDArray) -> NDArray:
            f = {k: v[rows_idx] for k, v in fixed_flat.items()}
            return _residual(ac, spec, u, f, rho, x_flat[rows_idx])

        def jacobian_rows(u: NDArray, rows_idx: NDArray) -> tuple[NDArray, NDArray]:
            v = full_vars(spec, u, {k: val[rows_idx] for k, val in fixed_flat.items()})
            r, J = trim_jacobian(ac, v["V"], v["alpha"], v["gamma"], v["elevator"], v["throttle"], rho,
                                 spec.exact_moment, x_cm=x_flat[rows_idx], load_factor=spec.load_factor)
            return r, J[..., columns]

        columns = [0, *(1 + VARIABLES.index(name) for name in spec.unknowns)]
        u = u0.reshape(-1, 3)
        r = np.full_like(u, np.nan)
        used = np.flatnonzero(finite_last(u))  # the other slots are NaN: never iterated
        u[used], r[used] = newton_rows(residual_rows, u[used], used, scale, lambda v: in_domain(spec, v, False),
                                       jacobian_rows)
        return _collect(ac, spec, xs, u.reshape(n, s, 3), r.reshape(n, s, 3), scale,
                        {k: v[:, 0] for k, v in fixed.items()})


def _collect(ac: Aircraft, spec: TrimSpec, xs: NDArray, u: NDArray, r: NDArray, scale: NDArray,
             fixed: dict[str, NDArray]) -> BatchTrim:
    """The preferred root, the other distinct roots and the closest approach of each condition.

    `r` holds the equations at `u` as the iteration left them: the residual of a root is its own.
    """
    n, s, _ = u.shape
    roots = all_last(np.abs(r) <= RESIDUAL_TOL * scale) & in_domain(spec, u, False)
    converged = roots & in_domain(spec, u)
    reverse = roots & ~converged  # equilibria that need negative thrust
    order, distinct = _distinct_roots(u, converged)
    rows = np.arange(n)[:, None]
    us = u[rows, order]
    n_solutions = distinct.sum(axis=1)
    full = full_vars(spec, us, {k: np.broadcast_to(v[:, None], (n, s)) for k, v in fixed.items()})
    score = _preference(ac, full) + np.where(distinct, 0.0, np.inf)
    best = np.argmin(score, axis=1)
    pick = us[rows[:, 0], best]
    has = n_solutions > 0
    chosen = np.where(has[:, None], pick, np.nan)
    values = full_vars(spec, chosen, fixed)
    res = np.where(has[:, None], r[rows[:, 0], order[rows[:, 0], best]], np.nan)
    # closest approach where nothing converged
    norm = np.where(finite_last(r), norm_last(r / scale), np.inf)
    norm = np.where(reverse, 0.0, norm)  # a reverse-thrust root is "closest" and explains the failure
    closest = np.argmin(norm, axis=1)
    others = ([us[i][distinct[i] & (np.arange(s) != best[i])] for i in np.flatnonzero(n_solutions > 1)]
              if (n_solutions > 1).any() else [])
    several = iter(others)
    return BatchTrim(
        x_cm=xs,
        V_ft_s=np.asarray(values["V"], dtype=float) * np.ones(n),
        alpha_rad=np.asarray(values["alpha"], dtype=float),
        gamma_rad=np.asarray(values["gamma"], dtype=float) * np.ones(n),
        elevator_rad=np.asarray(values["elevator"], dtype=float) * np.ones(n),
        throttle=np.asarray(values["throttle"], dtype=float) * np.ones(n),
        residual=res,
        n_solutions=n_solutions,
        best_residual=r[rows[:, 0], closest],
        best_point=u[rows[:, 0], closest],
        others=[next(several) if k > 1 else _NONE for k in n_solutions.tolist()],
        reverse_thrust=reverse.any(axis=1),
    )


_NONE = np.empty((0, 3))
_NONE.flags.writeable = False


def _distinct_roots(u: NDArray, converged: NDArray) -> tuple[NDArray, NDArray]:
    """The order of the starts by alpha (converged first) and which of them, so sorted, are distinct roots
    (near-duplicates dropped)."""
    key = np.where(converged, u[..., 0], np.inf)
    order = np.argsort(key, axis=1)
    rows = np.arange(u.shape[0])[:, None]
    us = u[rows, order]
    cs = converged[rows, order]
    diff = np.abs(np.diff(us, axis=1)) / (np.abs(us[:, 1:]) + np.array([1.0, 1.0, 1.0]))
    distinct = np.concatenate([cs[:, :1], cs[:, 1:] & (max_last(diff) > DISTINCT_RELATIVE)], axis=1)
    return order, distinct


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
        penalty += ((th < lim.throttle[0] - THROTTLE_TOL) | (th > lim.throttle[1] + THROTTLE_TOL)).astype(float)
    return np.nan_to_num((penalty + warned) * 100.0 + alpha, nan=np.inf)

"""Damped Newton iteration on many stacked 3-by-3 systems at once (the trim equations 4.17).

scipy's root finders solve one system at a time; a cg sweep of 10 000 points is one
batched solve here, which is why this small Newton loop is written out.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from aerotool.core.last_axis import all_last, finite_last, norm_last
from aerotool.core.trim_domain import RESIDUAL_TOL

MAX_ITER = 60
"""Newton steps at most per row."""
POLISH_STEPS = 2
"""Steps taken past convergence, towards the rounding floor."""
POLISH_PROGRESS = 0.5
"""Past POLISH_STEPS, polishing goes on while each step lowers the scaled residual norm at
least by this factor: near a close pair of roots (a fold, where the fast and slow
level-flight speeds meet) Newton's method converges only linearly, and the roots would
otherwise be left apart by the convergence tolerance rather than by rounding."""
MAX_POLISH_STEPS = 30
"""Steps past convergence at most."""
HALVINGS = 14
"""Step halvings tried before a row counts as stalled."""
ROUNDING_FLOOR = 1e-14
"""Scaled residual at which a converged row stops polishing (rounding level), and at
most 1e-10 lb (lb*ft): the equations' own units, as the tests require 1e-9 there."""
COMPLEX_STEP = 1e-30
"""h of the complex-step derivative."""

ResidualRows = Callable[[NDArray, NDArray], NDArray]
"""f(u, rows) -> residuals: u of shape (k, 3) (complex), the rows' indices (k,), result (k, 3)."""
JacobianRows = Callable[[NDArray, NDArray], tuple[NDArray, NDArray]]
"""f(u, rows) -> residuals (k, 3) and Jacobian (k, 3, 3), d r_i / d u_j, at real u (k, 3)."""


def newton_rows(
    residual_rows: ResidualRows,
    u0: NDArray,
    index: NDArray,
    scale: NDArray,
    valid: Callable[[NDArray], NDArray],
    jacobian_rows: JacobianRows | None = None,
) -> tuple[NDArray, NDArray]:
    """Damped Newton on stacked 3-by-3 systems, each row with its own fixed parameters.

    The Jacobian is exact: from `jacobian_rows` when given (the equations' derivatives
    written out), else by complex step (J[:, :, j] = Im f(u + i h e_j) / h), where the
    same three complex evaluations give the residual (their real part, exact to O(h^2)).
    Either way every trial point costs one call and an accepted trial already carries
    the next Jacobian. A step is halved until the scaled residual norm decreases and the
    iterate stays in the domain. Rows stop when converged (|r| <= RESIDUAL_TOL * scale,
    then POLISH_STEPS more steps) or stalled.

    Parameters
    ----------
    residual_rows : callable
        The equations of given rows, see :data:`ResidualRows`.
    u0 : ndarray, shape (k, 3)
        Starts; rows with a non-finite entry are not iterated.
    index : ndarray of int, shape (k,)
        The row index passed to `residual_rows` for each start.
    scale : ndarray, shape (3,)
        Units of the three equations (lb, lb, lb*ft) for convergence and step control.
    valid : callable
        u (k, 3) -> bool (k,): inside the domain the iterates must stay in.
    jacobian_rows : callable, optional
        The equations and their Jacobian at once, see :data:`JacobianRows`.

    Returns
    -------
    u, r : ndarray, shape (k, 3)
        The last iterate and its residual (NaN for rows never evaluated).
    """
    eye = np.eye(3)

    def evaluate(x: NDArray, rows: NDArray) -> tuple[NDArray, NDArray]:
        if jacobian_rows is not None:
            return jacobian_rows(x, rows)
        xc = (x[:, None, :] + 1j * COMPLEX_STEP * eye[None, :, :]).reshape(-1, 3)
        f = residual_rows(xc, np.repeat(rows, 3)).reshape(x.shape[0], 3, 3)
        return f[:, 0, :].real, f.imag.transpose(0, 2, 1) / COMPLEX_STEP

    u = u0.copy()
    r = np.full_like(u, np.nan)
    jac = np.zeros((u.shape[0], 3, 3))
    active = finite_last(u)
    polished = np.zeros(u.shape[0], dtype=int)
    with np.errstate(all="ignore"):
        r[active], jac[active] = evaluate(u[active], index[active])
        for _ in range(MAX_ITER):
            idx = np.nonzero(active)[0]
            if idx.size == 0:
                break
            J, singular = _safe_jacobian(jac[idx], scale)
            step = _newton_steps(J, r[idx], singular)
            before = norm_last(r[idx] / scale)
            new_x, new_r, new_j, accepted = _line_search(evaluate, valid, u[idx], r[idx], J, step, scale, index[idx])
            u[idx], r[idx], jac[idx] = new_x, new_r, new_j
            converged = all_last(np.abs(new_r) <= RESIDUAL_TOL * scale)
            polished[idx] += converged
            # past convergence, keep stepping down to the rounding floor (a step that no
            # longer lowers the residual is refused and ends the row; so does reaching it),
            # longer while the steps still halve the residual (a close pair of roots, where
            # Newton's method converges only linearly)
            slow = norm_last(new_r / scale) > POLISH_PROGRESS * before
            polished_enough = (polished[idx] > POLISH_STEPS) & (slow | (polished[idx] > MAX_POLISH_STEPS))
            at_floor = all_last(np.abs(new_r) <= np.minimum(ROUNDING_FLOOR * scale, 1e-10))
            active[idx[polished_enough | at_floor | ~accepted | singular]] = False
    return u, r


def _safe_jacobian(J: NDArray, scale: NDArray) -> tuple[NDArray, NDArray]:
    """The Jacobians with singular or non-finite ones replaced by the identity, and which those were."""
    eye = np.eye(3)
    singular = ~finite_last(J.reshape(J.shape[0], 9))
    J[singular] = eye
    det = np.linalg.det(J / scale[None, :, None])
    singular |= ~np.isfinite(det) | (np.abs(det) < 1e-250)
    J[singular] = eye
    return J, singular


def _newton_steps(J: NDArray, r: NDArray, singular: NDArray) -> NDArray:
    """Newton steps -J^-1 r of all rows at once; rows whose J is exactly singular get a zero
    step and are marked in `singular` (in place), so that they stop."""
    try:
        return -np.linalg.solve(J, r[..., None])[..., 0]
    except np.linalg.LinAlgError:  # rare: one singular matrix fails the whole batch, so go row by row
        steps = np.zeros_like(r)
        for i in range(r.shape[0]):
            try:
                steps[i] = -np.linalg.solve(J[i], r[i])
            except np.linalg.LinAlgError:
                singular[i] = True
        return steps


def _line_search(
    evaluate: Callable[[NDArray, NDArray], tuple[NDArray, NDArray]],
    valid: Callable[[NDArray], NDArray],
    x: NDArray,
    rx: NDArray,
    J: NDArray,
    step: NDArray,
    scale: NDArray,
    rows: NDArray,
) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """Halve each row's Newton step until the scaled residual norm decreases inside the domain.

    `evaluate(u, rows)` gives the residual and Jacobian of points `u` of the given `rows`.

    Returns
    -------
    x, r, J : ndarray
        Each row's accepted point, its residual and Jacobian (the old ones where refused).
    accepted : ndarray of bool
    """
    norm0 = norm_last(rx / scale)
    lam = 1.0
    accepted = np.zeros(x.shape[0], dtype=bool)
    new_x, new_r, new_j = x.copy(), rx.copy(), J.copy()
    todo = np.arange(x.shape[0])
    for _ in range(HALVINGS):
        trial = x[todo] + lam * step[todo]
        ok = valid(trial)
        rt = np.full_like(trial, np.inf)
        jt = np.zeros((todo.size, 3, 3))
        if ok.any():
            rt[ok], jt[ok] = evaluate(trial[ok], rows[todo[ok]])
        nt = norm_last(rt / scale)
        take = np.isfinite(nt) & (nt <= norm0[todo] * (1 - 1e-4 * lam))
        new_x[todo[take]] = trial[take]
        new_r[todo[take]] = rt[take]
        new_j[todo[take]] = jt[take]
        accepted[todo[take]] = True
        todo = todo[~take]
        if todo.size == 0:
            break
        lam *= 0.5
    return new_x, new_r, new_j, accepted

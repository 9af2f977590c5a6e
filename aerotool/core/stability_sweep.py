"""Static and dynamic stability over mass-centre positions (exercise 19 (b), notes chapter 5).

At every mass-centre position of a sweep the 4-state linear model (V, alpha, theta, q)
is taken about the trim and its eigenvalues are computed, all points at once:
:func:`trim_eigenvalues` evaluates one batched complex-step Jacobian over every trim (the
cg is an array argument of the dynamics) and one stacked eigenvalue solve. Where the
largest real part changes sign between neighbouring points, :func:`stability_sweep`
locates the crossing by bisection (all brackets together), re-trimming at each midpoint.

A long sweep can be taken in chunks: :func:`point_stability` per chunk of trims (the
per-position part), then :func:`dynamic_boundaries` once on every position's largest real
part (kept as one array), and :func:`join_stability` if the chunks are wanted together.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any, Literal, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from aerotool.core import aero as ae
from aerotool.core.aircraft import Aircraft
from aerotool.core.errors import ParameterError
from aerotool.core.linear import DEFAULT_STATES, jacobians, state_index
from aerotool.core.modes import OSCILLATORY_TOL
from aerotool.core.trim import solve_batch
from aerotool.core.trim_spec import TrimSpec

CHUNK = 2000
"""Trims per batched Jacobian (bounds the memory of very long sweeps; the numbers do not depend on it)."""

StableSide = Literal["forward", "aft"]
"""Which side of a boundary (in x_cm) is dynamically stable."""
Crossing = Literal["real", "oscillatory"]
"""How the largest real part crosses 0: a real root through the origin, or a pair across the axis."""


class SolvedTrims(Protocol):
    """Trims at many mass-centre positions: a :class:`aerotool.core.trim.BatchTrim` or a
    :class:`aerotool.core.sweep.CmSweep` of a full sweep (arrays of shape (n,), NaN and
    ``n_solutions == 0`` where no trim)."""

    @property
    def x_cm(self) -> NDArray: ...
    @property
    def V_ft_s(self) -> NDArray: ...
    @property
    def alpha_rad(self) -> NDArray: ...
    @property
    def gamma_rad(self) -> NDArray: ...
    @property
    def elevator_rad(self) -> NDArray: ...
    @property
    def throttle(self) -> NDArray: ...
    @property
    def n_solutions(self) -> NDArray: ...


@dataclass(frozen=True)
class StabilityBoundary:
    """A mass-centre position where the largest real part of the eigenvalues crosses 0.

    Attributes
    ----------
    x_cm : float
        The crossing (fraction of cbar, + forward of R), by bisection to within `xtol`.
    bracket : tuple of float
        The final bracket (aft end, forward end); max Re has opposite signs at its ends.
    stable_side : {"forward", "aft"}
        Which side of the boundary is dynamically stable.
    crossing : {"real", "oscillatory"}
        A real root through the origin (det A = 0), or a pair crossing the imaginary axis.
    frequency_rad_s : float
        |Im| of the crossing root at the boundary (0 for a real root).
    converged : bool
        False if a trim failed inside the bracket before `xtol` was reached.
    """

    x_cm: float
    bracket: tuple[float, float]
    stable_side: StableSide
    crossing: Crossing
    frequency_rad_s: float
    converged: bool


@dataclass(frozen=True)
class StabilitySweep:
    """Static and dynamic stability over mass-centre positions (exercise 19 (b)).

    Per-point arrays are in the order of the `x_cm` given; NaN (and `trimmed` False)
    where no trim exists.

    Attributes
    ----------
    aircraft : str
    spec : TrimSpec
        The trim solved at every x_cm.
    h_ft : float
    states : tuple of str
        The states of the linear models (V, alpha, theta, q).
    x_np : float
        Neutral point (3.25): the static boundary.
    x_cm : ndarray, shape (n,)
    trimmed : ndarray of bool, shape (n,)
    static_margin : ndarray, shape (n,)
        x_cm - x_np (+ = statically stable).
    V_ft_s, alpha_rad, elevator_rad, throttle : ndarray, shape (n,)
        The trim at each point.
    eigenvalues : ndarray of complex, shape (n, 4)
        Sorted by decreasing real part.
    max_real_rad_s : ndarray, shape (n,)
        Largest real part of the eigenvalues (< 0: dynamically stable).
    stable : ndarray of bool, shape (n,)
        Trimmed and max_real_rad_s < 0.
    boundaries : tuple of StabilityBoundary
        Every crossing between neighbouring trimmed points, forward to aft.
    boundary_x_cm : float
        The dynamic stability boundary: the most forward crossing that has the stable
        side forward (moving the cg aft of it makes the aircraft unstable); NaN if none.
    """

    aircraft: str
    spec: TrimSpec
    h_ft: float
    states: tuple[str, ...]
    x_np: float
    x_cm: NDArray[np.float64]
    trimmed: NDArray[np.bool_]
    static_margin: NDArray[np.float64]
    V_ft_s: NDArray[np.float64]
    alpha_rad: NDArray[np.float64]
    elevator_rad: NDArray[np.float64]
    throttle: NDArray[np.float64]
    eigenvalues: NDArray[np.complex128]
    max_real_rad_s: NDArray[np.float64]
    stable: NDArray[np.bool_]
    boundaries: tuple[StabilityBoundary, ...]
    boundary_x_cm: float

    def take(self, rows: ArrayLike) -> StabilitySweep:
        """The per-position arrays at the given rows only (indices or a boolean mask); the boundaries as they are."""
        idx = np.asarray(rows)
        idx = idx.astype(int) if idx.size == 0 else idx
        return replace(self, **{name: getattr(self, name)[idx] for name in POINT_FIELDS})


POINT_FIELDS = ("x_cm", "trimmed", "static_margin", "V_ft_s", "alpha_rad", "elevator_rad", "throttle", "eigenvalues",
                "max_real_rad_s", "stable")
"""The per-position arrays of a :class:`StabilitySweep`."""


def trim_eigenvalues(ac: Aircraft, trims: SolvedTrims, h_ft: float = 0.0, exact_moment: bool = False,
                     ) -> NDArray[np.complex128]:
    """Eigenvalues of the 4-state linear model (V, alpha, theta, q) at every solved trim.

    Parameters
    ----------
    ac : Aircraft
        The aircraft; its own mass centre is replaced by ``trims.x_cm``, point by point.
    trims : SolvedTrims
        A :class:`~aerotool.core.trim.BatchTrim` or the :class:`~aerotool.core.sweep.CmSweep`
        of a full sweep (reused as it is: nothing is trimmed again).
    h_ft : float
        Height of the trims (ft).
    exact_moment : bool
        Exact moment transfer (3.17), as the trims were solved.

    Returns
    -------
    ndarray of complex, shape (n, 4)
        Per trim, sorted by decreasing real part; NaN rows where no trim exists.

    Notes
    -----
    One complex-step Jacobian of :func:`aerotool.core.dynamics.state_derivative` over all
    trims together (in chunks of :data:`CHUNK`), with x_cm passed as an array, then one
    stacked ``np.linalg.eigvals``: the same numbers as one
    :func:`aerotool.core.linear.linearize_trim` per point.
    """
    ok = np.asarray(trims.n_solutions) > 0
    eig = np.full((ok.size, len(DEFAULT_STATES)), np.nan + 0j)
    idx = state_index(DEFAULT_STATES)
    rows = np.nonzero(ok)[0]
    for start in range(0, rows.size, CHUNK):
        r = rows[start:start + CHUNK]
        alpha = trims.alpha_rad[r]
        zero = np.zeros(r.size)
        x0 = np.stack([trims.V_ft_s[r], alpha, alpha + trims.gamma_rad[r], zero, zero, np.full(r.size, h_ft)],
                      axis=-1)
        A6, _ = jacobians(ac, x0, trims.elevator_rad[r], trims.throttle[r], exact_moment, x_cm=trims.x_cm[r])
        w = np.linalg.eigvals(A6[:, idx][:, :, idx])
        # decreasing real part; + 0j makes every zero +0.0: eigvals gives a real array when a batch has only real
        # roots, and the sign of their zero imaginary parts would otherwise depend on the batch
        eig[r] = -np.sort_complex(-w) + 0j
    return eig


def _trim_and_eigenvalues(ac: Aircraft, spec: TrimSpec, x_cm: NDArray, h_ft: float,
                          ) -> tuple[NDArray[np.complex128], NDArray[np.bool_]]:
    """Trim at every x_cm (one batched solve) and the eigenvalues there; and the trimmed mask."""
    b = solve_batch(ac, spec, x_cm=x_cm, h_ft=h_ft)
    return trim_eigenvalues(ac, b, h_ft, spec.exact_moment), np.asarray(b.n_solutions) > 0


@dataclass
class _Brackets:
    """Intervals (forward end, aft end) of x_cm across which max Re changes sign."""

    fwd: NDArray[np.float64]
    aft: NDArray[np.float64]
    fwd_stable: NDArray[np.bool_]
    converged: NDArray[np.bool_]


def _brackets(xs: NDArray, max_re: NDArray, ok: NDArray) -> _Brackets:
    """Neighbouring trimmed points (forward to aft) with max Re < 0 on one side and >= 0 on the other."""
    order = np.argsort(-xs, kind="stable")  # forward to aft
    xo, ro, oko = xs[order], max_re[order], ok[order]
    pair = oko[:-1] & oko[1:] & ((ro[:-1] < 0) != (ro[1:] < 0)) & (xo[:-1] != xo[1:])
    k = np.nonzero(pair)[0]
    return _Brackets(xo[k].copy(), xo[k + 1].copy(), ro[k] < 0, np.ones(k.size, dtype=bool))


def _bisect(ac: Aircraft, spec: TrimSpec, h_ft: float, br: _Brackets, xtol: float, max_iter: int) -> None:
    """Halve every bracket together until narrower than `xtol` (re-trimming at the midpoints)."""
    active = np.ones(br.fwd.size, dtype=bool)
    for _ in range(max_iter):
        active &= (br.fwd - br.aft) > xtol
        if not active.any():
            break
        i = np.nonzero(active)[0]
        mid = 0.5 * (br.fwd[i] + br.aft[i])
        e_mid, ok_mid = _trim_and_eigenvalues(ac, spec, mid, h_ft)
        failed = ~ok_mid
        br.converged[i[failed]] = False
        active[i[failed]] = False
        good = ~failed
        stable_mid = e_mid[:, 0].real < 0
        to_fwd = good & (stable_mid == br.fwd_stable[i])  # the crossing is aft of mid
        br.fwd[i[to_fwd]] = mid[to_fwd]
        br.aft[i[good & ~to_fwd]] = mid[good & ~to_fwd]


def _boundaries(ac: Aircraft, spec: TrimSpec, h_ft: float, br: _Brackets) -> tuple[StabilityBoundary, ...]:
    """The boundary at the middle of each final bracket, with the kind of its crossing root."""
    if not br.fwd.size:
        return ()
    xb = 0.5 * (br.fwd + br.aft)
    e_b, ok_b = _trim_and_eigenvalues(ac, spec, xb, h_ft)
    out = []
    for j in range(xb.size):
        lead = e_b[j, 0] if ok_b[j] else complex(np.nan, np.nan)
        freq = abs(float(lead.imag))
        oscillatory = freq > OSCILLATORY_TOL * max(abs(lead), 1e-300)
        out.append(StabilityBoundary(
            x_cm=float(xb[j]), bracket=(float(br.aft[j]), float(br.fwd[j])),
            stable_side="forward" if br.fwd_stable[j] else "aft",
            crossing="oscillatory" if oscillatory else "real",
            frequency_rad_s=freq if oscillatory else 0.0,
            converged=bool(br.converged[j]),
        ))
    return tuple(out)


def stability_sweep(
    ac: Aircraft,
    spec: TrimSpec,
    x_cm: ArrayLike,
    h_ft: float = 0.0,
    xtol: float = 1e-9,
    max_iter: int = 60,
    trims: SolvedTrims | None = None,
) -> StabilitySweep:
    """Static margin, eigenvalues and dynamic stability at each x_cm, and the boundary.

    At every mass-centre position the trim `spec` is solved (one batched solve, or the
    `trims` given), the 4-state model (V, alpha, theta, q) is linearized about it and the
    eigenvalues of all points are computed at once (:func:`trim_eigenvalues`). Wherever
    the largest real part changes sign between neighbouring points, the crossing is
    located by bisection (all brackets together), re-trimming at each midpoint.

    Parameters
    ----------
    ac : Aircraft
    spec : TrimSpec
        What the trim fixes (e.g. level flight at a throttle, exercise 19).
    x_cm : array_like, shape (n,)
        Mass-centre positions, fractions of cbar, + forward of R; any order.
    h_ft : float
        Height (ft) for the density.
    xtol : float
        Bisection stops when the bracket is narrower than this (fraction of cbar).
    max_iter : int
        At most this many bisection steps.
    trims : SolvedTrims, optional
        The trims of `spec` at exactly these `x_cm` and `h_ft`, already solved (the
        :class:`~aerotool.core.sweep.CmSweep` of :func:`aerotool.core.sweep.full_sweep`, or
        a :class:`~aerotool.core.trim.BatchTrim`): reused instead of trimming again.

    Returns
    -------
    StabilitySweep

    Raises
    ------
    ParameterError
        ``x_cm``: empty, not 1-D or not finite; ``trims``: solved at other positions.

    Notes
    -----
    The static boundary is the neutral point x_np = CM_alpha/CL_alpha (3.25), where the
    pitch stiffness dM/dalpha about the cm vanishes. The dynamic boundary is where the
    largest real part crosses 0; for these aircraft a real root passes through the
    origin there, i.e. det A = 0. With theta' = q and q' depending on alpha' only through
    CM_alphadot, expanding det A gives (level flight)

        det A  proportional to  M_alpha (V'_V alpha'_theta - V'_theta alpha'_V)
                                - M_V (V'_alpha alpha'_theta - V'_theta alpha'_alpha),

    with M_alpha, M_V the derivatives of the static pitching moment (aerodynamic plus
    thrust) about the cm. If M_V = 0 the root crosses exactly where M_alpha = 0, at the
    neutral point. That is the Cessna 182 (approximate transfer): CM = 0 at trim and no
    thrust moment, so dM/dV = 0. The transport has a thrust moment e_T T with T falling
    with speed, and a trimmed aerodynamic moment -e_T T that grows with dynamic pressure;
    its M_V < 0 (more speed, nose down) is destabilizing, so the dynamic boundary lies a
    little forward of the neutral point: a cg slightly ahead of x_np is statically stable
    yet has a slow divergent (speed) root. Stability also needs every oscillatory mode
    damped, which a real-root test alone does not check; the bisection tests the largest
    real part of all roots, so an oscillatory crossing is found too.
    """
    xs = _positions(x_cm)
    if trims is None:
        trims = solve_batch(ac, spec, x_cm=xs, h_ft=h_ft)
    elif not np.array_equal(np.asarray(trims.x_cm, dtype=float), xs):
        raise ParameterError("trims", "the trims given were solved at other mass-centre positions than x_cm")
    points = point_stability(ac, spec, trims, h_ft)
    boundaries, boundary = dynamic_boundaries(ac, spec, xs, points.max_real_rad_s, h_ft, xtol, max_iter)
    return replace(points, boundaries=boundaries, boundary_x_cm=boundary)


def _positions(x_cm: ArrayLike) -> NDArray:
    xs = np.atleast_1d(np.asarray(x_cm, dtype=float))
    if xs.ndim != 1 or xs.size == 0 or not np.isfinite(xs).all():
        raise ParameterError("x_cm", "expected one or more finite mass-centre positions")
    return xs


def point_stability(ac: Aircraft, spec: TrimSpec, trims: SolvedTrims, h_ft: float = 0.0) -> StabilitySweep:
    """The per-position part of :func:`stability_sweep` on trims already solved: no boundaries searched.

    Parameters
    ----------
    ac : Aircraft
    spec : TrimSpec
        What `trims` fixed.
    trims : SolvedTrims
        The trims at each position (a chunk of a sweep is fine).
    h_ft : float

    Returns
    -------
    StabilitySweep
        With ``boundaries = ()`` and ``boundary_x_cm`` NaN; :func:`dynamic_boundaries` finds them.
    """
    xs = np.asarray(trims.x_cm, dtype=float)
    ok = np.asarray(trims.n_solutions) > 0
    eig = trim_eigenvalues(ac, trims, h_ft, spec.exact_moment)
    max_re = np.where(ok, eig[:, 0].real, np.nan)

    def trimmed(values: NDArray) -> NDArray:
        return np.where(ok, values, np.nan)

    return StabilitySweep(
        aircraft=ac.name, spec=spec, h_ft=h_ft, states=DEFAULT_STATES,
        x_np=float(ae.neutral_point(ac.aero)), x_cm=xs, trimmed=ok,
        static_margin=np.asarray(ae.static_margin(ac.aero, xs), dtype=float),
        V_ft_s=trimmed(trims.V_ft_s), alpha_rad=trimmed(trims.alpha_rad),
        elevator_rad=trimmed(trims.elevator_rad), throttle=trimmed(trims.throttle),
        eigenvalues=eig, max_real_rad_s=max_re, stable=ok & (np.nan_to_num(max_re, nan=1.0) < 0),
        boundaries=(), boundary_x_cm=math.nan,
    )


def dynamic_boundaries(
    ac: Aircraft,
    spec: TrimSpec,
    x_cm: ArrayLike,
    max_real_rad_s: ArrayLike,
    h_ft: float = 0.0,
    xtol: float = 1e-9,
    max_iter: int = 60,
) -> tuple[tuple[StabilityBoundary, ...], float]:
    """Every crossing of the largest real part through 0 between neighbouring positions, and the boundary.

    Parameters
    ----------
    ac, spec, h_ft, xtol, max_iter
        As for :func:`stability_sweep`.
    x_cm : array_like, shape (n,)
        Every position of the sweep, any order.
    max_real_rad_s : array_like, shape (n,)
        The largest real part at each (NaN where no trim), as :func:`point_stability` gives it.

    Returns
    -------
    boundaries : tuple of StabilityBoundary
        Forward to aft, each located by bisection (re-trimming at the midpoints).
    boundary_x_cm : float
        The most forward crossing with the stable side forward; NaN if none.

    Raises
    ------
    ParameterError
        ``max_real_rad_s``: not one value per position.
    """
    xs = _positions(x_cm)
    max_re = np.asarray(max_real_rad_s, dtype=float)
    if max_re.shape != xs.shape:
        raise ParameterError("max_real_rad_s", f"expected one value per position ({xs.size}), got {max_re.shape}")
    br = _brackets(xs, max_re, np.isfinite(max_re))
    _bisect(ac, spec, h_ft, br, xtol, max_iter)
    boundaries = _boundaries(ac, spec, h_ft, br)
    forward_stable = [b.x_cm for b in boundaries if b.stable_side == "forward"]
    return boundaries, max(forward_stable) if forward_stable else math.nan


def join_stability(parts: Sequence[StabilitySweep], boundaries: tuple[StabilityBoundary, ...] = (),
                   boundary_x_cm: float = math.nan) -> StabilitySweep:
    """Chunks of one stability sweep (:func:`point_stability` per chunk) as one, with its boundaries.

    Raises
    ------
    ParameterError
        ``parts``: empty, or chunks of different sweeps.
    """
    if not parts:
        raise ParameterError("parts", "expected at least one chunk of a stability sweep")
    first = parts[0]
    if any((p.aircraft, p.spec, p.h_ft, p.x_np) != (first.aircraft, first.spec, first.h_ft, first.x_np) for p in parts):
        raise ParameterError("parts", "expected chunks of one stability sweep (the same aircraft, trim and height)")
    joined: dict[str, Any] = {name: np.concatenate([getattr(p, name) for p in parts]) for name in POINT_FIELDS}
    return replace(first, **joined, boundaries=boundaries, boundary_x_cm=boundary_x_cm)

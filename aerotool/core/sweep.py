"""Trim along a sweep of mass-centre positions (exercises 16 (l)-(o), 19 (b)).

Two kinds of sweep, both one array computation over every x_cm:

* static: thrust moment zero, elevator fixed; alpha_e from CM(alpha_e, el) = 0 about
  the cm (4.18, 3.29). With the approximate transfer (3.20) this is closed form,
  alpha_e = -(CM0 + CM_el el - CL(0, el) x) / (CM_alpha - CL_alpha x), singular at the
  neutral point x = x_np, where no trim exists.
* full: the complete trim (4.17) of :func:`aerotool.core.trim.solve_batch` at each x_cm.

A long sweep is computed a chunk of positions at a time (:func:`sweep_chunks`), so that
memory stays flat in the number of points; :func:`join_sweeps` puts chunks back together
and :meth:`CmSweep.take` picks rows. The numbers do not depend on the chunking.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass, replace
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from aerotool.core import aero as ae
from aerotool.core.aircraft import Aircraft
from aerotool.core.constants import DEG_PER_RAD
from aerotool.core.errors import ParameterError
from aerotool.core.progress import Progress
from aerotool.core.stall import alpha_range
from aerotool.core.trim import ALPHA_DOMAIN_RAD, solve_batch
from aerotool.core.trim_spec import TrimSpec

CHUNK = 2000
"""Conditions solved per batch in a full sweep, and roots searched per batch in an exact static sweep
(progress is reported between batches; the numbers do not depend on it)."""
SWEEP_CHUNK = 10_000
"""Positions per chunk of :func:`sweep_chunks` (what a caller streams at a time)."""

SweepKind = Literal["static", "full"]
"""The notes' static trim (thrust moment 0, elevator fixed) or the complete trim (4.17)."""


@dataclass(frozen=True)
class CmSweep:
    """Trim at each mass-centre position (NaN where no trim exists).

    Attributes
    ----------
    aircraft : str
    kind : {"static", "full"}
    x_np : float
        Neutral point (fraction of cbar).
    exact_moment : bool
    x_cm, static_margin : ndarray
        Fractions of cbar; static margin = x_cm - x_np (3.28).
    alpha_rad, CL, CD, L_over_D : ndarray
        At the trim.
    V_ft_s, gamma_rad, elevator_rad, throttle : ndarray
        At the trim; for a static sweep V and gamma are NaN (speed-independent trim)
        and the throttle is NaN (thrust moment zero by assumption).
    n_solutions : ndarray of int
        Distinct equilibria found (0 where no trim).
    spec : TrimSpec or None
        What a full sweep fixed.
    no_trim_reason : str
        Why rows without a trim have none (for a full sweep: no equilibrium in the searched
        range; :func:`aerotool.core.trim.trim` at one such x_cm explains why).
    alpha_limits_rad : tuple of float
        The aircraft's alpha limits, to mark trims beyond them (stall).
    """

    aircraft: str
    kind: SweepKind
    x_np: float
    exact_moment: bool
    x_cm: NDArray
    static_margin: NDArray
    alpha_rad: NDArray
    CL: NDArray
    CD: NDArray
    L_over_D: NDArray
    V_ft_s: NDArray
    gamma_rad: NDArray
    elevator_rad: NDArray
    throttle: NDArray
    n_solutions: NDArray
    spec: TrimSpec | None
    no_trim_reason: str
    alpha_limits_rad: tuple[float, float]

    @property
    def beyond_alpha_limits(self) -> NDArray:
        """Rows whose trim alpha lies outside the aircraft's alpha limits."""
        a = np.where(self.n_solutions > 0, self.alpha_rad, 0.0)
        return (self.n_solutions > 0) & ((a < self.alpha_limits_rad[0]) | (a > self.alpha_limits_rad[1]))

    def take(self, rows: ArrayLike) -> CmSweep:
        """The sweep at the given rows only (indices or a boolean mask), in that order."""
        idx = np.asarray(rows)
        idx = idx.astype(int) if idx.size == 0 else idx
        return replace(self, **{name: getattr(self, name)[idx] for name in POINT_FIELDS})


POINT_FIELDS = ("x_cm", "static_margin", "alpha_rad", "CL", "CD", "L_over_D", "V_ft_s", "gamma_rad", "elevator_rad",
                "throttle", "n_solutions")
"""The per-position arrays of a :class:`CmSweep` (the other fields describe the whole sweep)."""


def join_sweeps(parts: Sequence[CmSweep]) -> CmSweep:
    """Chunks of one sweep (same aircraft, kind and trim) as one sweep, positions in the order of `parts`.

    Raises
    ------
    ParameterError
        ``parts``: empty, or chunks of different sweeps.
    """
    if not parts:
        raise ParameterError("parts", "expected at least one chunk of a sweep")
    first = parts[0]
    if any((p.aircraft, p.kind, p.spec, p.exact_moment) != (first.aircraft, first.kind, first.spec,
                                                            first.exact_moment) for p in parts):
        raise ParameterError("parts", "expected chunks of one sweep (the same aircraft, kind and trim)")
    if len(parts) == 1:
        return first
    joined: dict[str, Any] = {name: np.concatenate([getattr(p, name) for p in parts]) for name in POINT_FIELDS}
    return replace(first, **joined)


def static_alpha_trim(ac: Aircraft, x_cm: NDArray, elevator_rad: float, exact: bool) -> tuple[NDArray, NDArray]:
    """alpha_e with CM(alpha_e, el) = 0 about each cm, and the number of roots in the domain.

    Approximate transfer: closed form (see module docstring). Exact transfer (3.17):
    roots bracketed on an alpha grid and refined by Newton's method with complex-step
    slopes, :data:`CHUNK` positions at a time; the root of smallest |alpha| is kept.
    """
    a = ac.aero
    lo, hi = ALPHA_DOMAIN_RAD
    if not exact and a.table is None:
        num = a.CM0 + a.CM_elevator * elevator_rad - (a.CL0 + a.CL_elevator * elevator_rad) * x_cm
        den = a.CM_alpha - a.CL_alpha * x_cm
        with np.errstate(divide="ignore", invalid="ignore"):
            alpha = -num / den
        ok = np.isfinite(alpha) & (alpha > lo) & (alpha < hi)
        return np.where(ok, alpha, np.nan), ok.astype(int)
    alpha = np.empty(x_cm.size)
    count = np.empty(x_cm.size, dtype=int)
    for start in range(0, x_cm.size, CHUNK):
        part = slice(start, start + CHUNK)
        alpha[part], count[part] = _moment_roots(ac, x_cm[part], elevator_rad, exact)
    return alpha, count


def _moment_roots(ac: Aircraft, x_cm: NDArray, elevator_rad: float, exact: bool) -> tuple[NDArray, NDArray]:
    """The root-finding of :func:`static_alpha_trim` for one batch of positions (a grid of 241 alphas each)."""
    a = ac.aero
    lo, hi = ALPHA_DOMAIN_RAD
    rng = alpha_range(a)  # a table has data over its own alpha range only
    grid = np.linspace(max(lo, rng[0]), min(hi, rng[1]), 241) if rng is not None else np.linspace(lo, hi, 241)
    cm = ae.moment_coefficient(a, grid[None, :], elevator_rad, x_cm[:, None], ac.z_cm, exact=exact)
    change = np.sign(cm[:, :-1]) != np.sign(cm[:, 1:])
    count = change.sum(axis=1)
    w = cm[:, :-1] / (cm[:, :-1] - np.where(change, cm[:, 1:], cm[:, :-1] - 1.0))
    guess = np.where(change, grid[:-1] + w * (grid[1] - grid[0]), np.nan)
    pick = np.nanargmin(np.where(change, np.abs(guess), np.inf), axis=1) if count.any() else np.zeros(x_cm.size, int)
    alpha = np.take_along_axis(guess, pick[:, None], axis=1)[:, 0]
    alpha = np.where(count > 0, alpha, np.nan)
    h = 1e-30
    with np.errstate(all="ignore"):
        for _ in range(30):
            f = ae.moment_coefficient(a, alpha + 1j * h, elevator_rad, x_cm, ac.z_cm, exact=exact)
            alpha = alpha - f.real / (f.imag / h)
    ok = np.isfinite(alpha) & (alpha > lo) & (alpha < hi)
    return np.where(ok, alpha, np.nan), np.where(ok, count, 0)


def static_sweep(ac: Aircraft, x_cm: ArrayLike, elevator_rad: float = 0.0, exact_moment: bool = False) -> CmSweep:
    """The notes' static trim at each x_cm: thrust moment zero, elevator fixed (4.18).

    Parameters
    ----------
    ac : Aircraft
    x_cm : array_like
        Mass-centre positions (fractions of cbar, + forward of R).
    elevator_rad : float
    exact_moment : bool
    """
    xs = np.atleast_1d(np.asarray(x_cm, dtype=float))
    alpha, count = static_alpha_trim(ac, xs, elevator_rad, exact_moment)
    CL = ae.lift_coefficient(ac.aero, alpha, elevator_rad)
    CD = ae.drag_coefficient(ac.aero, CL, alpha)
    nan = np.full(xs.size, np.nan)
    x_np = ae.neutral_point(ac.aero)
    lo, hi = (v * DEG_PER_RAD for v in ALPHA_DOMAIN_RAD)
    return CmSweep(
        aircraft=ac.name, kind="static", x_np=x_np, exact_moment=exact_moment, x_cm=xs,
        static_margin=ae.static_margin(ac.aero, xs), alpha_rad=alpha, CL=CL, CD=CD, L_over_D=CL / CD,
        V_ft_s=nan, gamma_rad=nan, elevator_rad=np.full(xs.size, float(elevator_rad)), throttle=nan,
        n_solutions=count, spec=None,
        no_trim_reason=(f"no alpha in [{lo:g}, {hi:g}] deg makes CM about the cm zero; at the neutral point "
                        f"(x_np = {x_np:.4f} cbar) CM does not depend on alpha at all"),
        alpha_limits_rad=ac.limits.alpha_rad,
    )


def full_sweep(
    ac: Aircraft,
    spec: TrimSpec,
    x_cm: ArrayLike,
    h_ft: float = 0.0,
    progress: Progress | None = None,
) -> CmSweep:
    """The complete trim (4.17) at each x_cm, in batches of :data:`CHUNK` conditions.

    Parameters
    ----------
    ac : Aircraft
    spec : TrimSpec
        Two fixed variables, as for :func:`aerotool.core.trim.trim`.
    x_cm : array_like
    h_ft : float
    progress : callable, optional
        ``progress(done, total)`` after each batch.
    """
    xs = np.atleast_1d(np.asarray(x_cm, dtype=float))
    parts = []
    for start in range(0, xs.size, CHUNK):
        parts.append(solve_batch(ac, spec, x_cm=xs[start:start + CHUNK], h_ft=h_ft))
        if progress is not None:
            progress(min(start + CHUNK, xs.size), xs.size)

    def cat(name: str) -> NDArray:
        return np.concatenate([getattr(p, name) for p in parts])

    alpha, el = cat("alpha_rad"), cat("elevator_rad")
    CL = ae.lift_coefficient(ac.aero, alpha, el)
    CD = ae.drag_coefficient(ac.aero, CL, alpha)
    return CmSweep(
        aircraft=ac.name, kind="full", x_np=ae.neutral_point(ac.aero), exact_moment=spec.exact_moment, x_cm=xs,
        static_margin=ae.static_margin(ac.aero, xs), alpha_rad=alpha, CL=CL, CD=CD, L_over_D=CL / CD,
        V_ft_s=cat("V_ft_s"), gamma_rad=cat("gamma_rad"), elevator_rad=el, throttle=cat("throttle"),
        n_solutions=cat("n_solutions"), spec=spec,
        no_trim_reason=f"no {spec.describe()} equilibrium with alpha in the searched range",
        alpha_limits_rad=ac.limits.alpha_rad,
    )


def cm_sweep(ac: Aircraft, x_cm: ArrayLike, spec: TrimSpec | None = None, h_ft: float = 0.0,
             elevator_rad: float = 0.0, exact_moment: bool = False, progress: Progress | None = None) -> CmSweep:
    """The full sweep of `spec` (:func:`full_sweep`) or, without one, the static sweep (:func:`static_sweep`).

    `elevator_rad` and `exact_moment` are the static sweep's (a spec carries its own).
    """
    if spec is not None:
        return full_sweep(ac, spec, x_cm, h_ft, progress)
    result = static_sweep(ac, x_cm, elevator_rad, exact_moment)
    if progress is not None:
        progress(result.x_cm.size, result.x_cm.size)
    return result


def sweep_chunks(
    ac: Aircraft,
    x_cm: ArrayLike,
    spec: TrimSpec | None = None,
    h_ft: float = 0.0,
    elevator_rad: float = 0.0,
    exact_moment: bool = False,
    chunk: int = SWEEP_CHUNK,
    progress: Progress | None = None,
) -> Iterator[CmSweep]:
    """The sweep of :func:`cm_sweep`, `chunk` positions at a time (in the order given).

    Parameters
    ----------
    ac, spec, h_ft, elevator_rad, exact_moment
        As for :func:`cm_sweep`.
    x_cm : array_like, shape (n,)
        Every position of the sweep.
    chunk : int
        Positions per chunk yielded: memory stays flat in n. :func:`join_sweeps` of the
        chunks is the one-chunk sweep, number for number.
    progress : callable, optional
        ``progress(done, n)``, positions of the whole sweep done.

    Yields
    ------
    CmSweep
        The sweep at ``x_cm[k * chunk : (k + 1) * chunk]``.

    Raises
    ------
    ParameterError
        ``chunk``: not a positive integer.
    """
    if not isinstance(chunk, (int, np.integer)) or isinstance(chunk, bool) or chunk < 1:
        raise ParameterError("chunk", f"expected a positive number of positions per chunk, got {chunk!r}")
    xs = np.atleast_1d(np.asarray(x_cm, dtype=float))
    for start in range(0, xs.size, chunk):
        part = xs[start:start + chunk]
        tick = None if progress is None else (lambda d, _t, base=start: progress(base + d, xs.size))
        yield cm_sweep(ac, part, spec, h_ft, elevator_rad, exact_moment, tick)

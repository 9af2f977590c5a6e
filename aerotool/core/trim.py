"""Equilibrium (trim) of the longitudinal equations (4.17): one condition, in full.

:func:`trim` solves one condition (the batched solver's algorithm in floats,
:mod:`aerotool.core.trim_scalar`) and returns every equilibrium found, the one a pilot
would fly first, with what to be careful about; when there is none it raises a
:class:`~aerotool.core.errors.NoSolutionError` that says why in flight terms
(:mod:`aerotool.core.trim_explain`). :func:`trim_many` solves many conditions as array
computations (:mod:`aerotool.core.trim_batch`), row by row the same answers.

The search domain (:mod:`aerotool.core.trim_domain`) and the batched solver are
re-exported here: ``from aerotool.core.trim import solve_batch, ELEVATOR_DOMAIN_RAD``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from aerotool.core import aero as ae
from aerotool.core.aircraft import Aircraft, ThrottleUnit
from aerotool.core.chunks import solve_chunks
from aerotool.core.constants import DEG_PER_RAD
from aerotool.core.dynamics import trim_residuals
from aerotool.core.errors import ParameterError
from aerotool.core.progress import Progress
from aerotool.core.stall import neutral_point_at
from aerotool.core.trim_batch import BatchTrim, full_vars, solve_batch
from aerotool.core.trim_domain import (
    ALPHA_DOMAIN_RAD,
    ALPHA_GRID_RAD,
    ELEVATOR_DOMAIN_RAD,
    GAMMA_DOMAIN_RAD,
    MACH_08_FT_S,
    RESIDUAL_TOL,
    SPEED_DOMAIN_FT_S,
    STEEP_PATH_RAD,
    THROTTLE_TOL,
)
from aerotool.core.trim_spec import TrimKind, TrimSpec

__all__ = [
    "ALPHA_DOMAIN_RAD",
    "ALPHA_GRID_RAD",
    "ELEVATOR_DOMAIN_RAD",
    "GAMMA_DOMAIN_RAD",
    "MACH_08_FT_S",
    "RESIDUAL_TOL",
    "SPEED_DOMAIN_FT_S",
    "STEEP_PATH_RAD",
    "BatchTrim",
    "TrimPoint",
    "TrimResult",
    "TrimRows",
    "solve_batch",
    "trim",
    "trim_many",
]


@dataclass(frozen=True)
class TrimPoint:
    """One equilibrium (internal units).

    Attributes
    ----------
    V_ft_s, alpha_rad, gamma_rad, theta_rad, elevator_rad, throttle, thrust_lb : float
    CL, CD, L_over_D : float
        L_over_D is infinite (or NaN) for a drag-free model.
    residual : tuple of float
        The equations (4.17) at the solution: along-path force (lb), normal force (lb),
        moment about the cm (lb*ft).
    q_rad_s : float
        Pitch rate: 0 in steady flight, (n - 1) g / V in a pull-up of load factor n.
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
    q_rad_s: float = 0.0


@dataclass(frozen=True)
class TrimResult:
    """A trim: the preferred solution, the others, and what to be careful about.

    Attributes
    ----------
    aircraft : str
    kind : {"level flight", "glide", "climb", "descent", "steady flight"}
    spec : TrimSpec
    solution : TrimPoint
    other_solutions : tuple of TrimPoint
    x_cm, static_margin : float
        Mass centre and x_cm - x_np (fractions of cbar).
    h_ft, rho_slug_ft3 : float
    throttle_unit : {"hp", "fraction"}
    warnings : tuple of str
    """

    aircraft: str
    kind: TrimKind
    spec: TrimSpec
    solution: TrimPoint
    other_solutions: tuple[TrimPoint, ...]
    x_cm: float
    static_margin: float
    h_ft: float
    rho_slug_ft3: float
    throttle_unit: ThrottleUnit
    warnings: tuple[str, ...]
    elevator_per_g_rad: float | None = None


def _point(ac: Aircraft, spec: TrimSpec, u: np.ndarray, x_cm: float, rho: float) -> TrimPoint:
    """The equilibrium at unknowns `u` (alpha and the spec's two unknowns), with its forces and residuals."""
    v = full_vars(spec, u[None, :], {k: np.array([val]) for k, val in spec.fixed.items()})
    V, alpha, gamma = float(v["V"][0]), float(v["alpha"][0]), float(v["gamma"][0])
    el, th = float(v["elevator"][0]), float(v["throttle"][0])
    with np.errstate(all="ignore"):
        r = trim_residuals(ac, V, alpha, gamma, el, th, rho, spec.exact_moment, x_cm=x_cm,
                           load_factor=spec.load_factor)
        CL = ae.lift_coefficient(ac.aero, alpha, el)
        CD = ae.drag_coefficient(ac.aero, CL, alpha)
        L_over_D = float(np.divide(CL, CD))  # inf (or NaN) without drag
    return TrimPoint(
        V_ft_s=V, alpha_rad=alpha, gamma_rad=gamma, theta_rad=alpha + gamma, elevator_rad=el, throttle=th,
        thrust_lb=float(ac.propulsion.thrust_lb(th, V)), CL=float(CL), CD=float(CD), L_over_D=L_over_D,
        residual=(float(r[0]), float(r[1]), float(r[2])),
        q_rad_s=(spec.load_factor - 1.0) * ac.gravity_ft_s2 / V,
    )


def _warnings(ac: Aircraft, p: TrimPoint, margin: float) -> list[str]:
    """What to be careful about at a trim: outside the file's limits or the model's validity, unstable."""
    return _point_warnings(ac, p.alpha_rad, p.elevator_rad, p.throttle, p.gamma_rad, p.V_ft_s, p.CL, margin)


def _point_warnings(ac: Aircraft, alpha_rad: float, elevator_rad: float, throttle: float, gamma_rad: float,
                    V_ft_s: float, CL: float, margin: float) -> list[str]:
    """:func:`_warnings` of a trim given by its numbers (rows of a batch need no :class:`TrimPoint` for it)."""
    lim = ac.limits
    d = DEG_PER_RAD
    out = []
    if not lim.alpha_rad[0] <= alpha_rad <= lim.alpha_rad[1]:
        beyond = (" (beyond stall: the linear lift model does not hold there)"
                  if alpha_rad > lim.alpha_rad[1] and ac.aero.table is None else "")
        value, lo, hi = _outside(alpha_rad * d, (lim.alpha_rad[0] * d, lim.alpha_rad[1] * d), decimals=2)
        out.append(f"alpha = {value} deg is outside the aircraft's limits [{lo}, {hi}] deg{beyond}")
    if not lim.elevator_rad[0] <= elevator_rad <= lim.elevator_rad[1]:
        value, lo, hi = _outside(elevator_rad * d, (lim.elevator_rad[0] * d, lim.elevator_rad[1] * d), decimals=2)
        out.append(f"elevator = {value} deg is outside the aircraft's limits [{lo}, {hi}] deg")
    if lim.throttle is not None and not lim.throttle[0] - THROTTLE_TOL <= throttle <= lim.throttle[1] + THROTTLE_TOL:
        unit = ac.propulsion.throttle_unit
        value, lo, hi = _outside(throttle, lim.throttle)
        out.append(f"throttle = {value}{' hp' if unit == 'hp' else ''} is outside the aircraft's limits "
                   f"[{lo}, {hi}] {unit}")
    if abs(gamma_rad) > STEEP_PATH_RAD:
        out.append(f"gamma = {gamma_rad * d:.1f} deg: a steep {'climb' if gamma_rad > 0 else 'dive'}, "
                   "far from the conditions the aerodynamic data describe")
    if V_ft_s > MACH_08_FT_S:
        out.append(f"V = {V_ft_s:.0f} ft/s is above Mach 0.8 at sea level: the incompressible "
                   "aerodynamic model does not hold there")
    if CL < 0:
        out.append(f"CL = {CL:.4f} is negative: this equilibrium flies with negative lift")
    if margin < -1e-12:
        out.append(f"the cg is behind the neutral point (static margin {margin:.4f} cbar): "
                   "this trim is statically unstable")
    return out


def _outside(value: float, limits: tuple[float, float], decimals: int | None = None) -> tuple[str, str, str]:
    """`value` and the `limits` it lies outside, as text that shows it: "230.004" outside "[0, 230.000]".

    The value has `decimals` decimals (else 4 significant digits), or more where fewer would
    round it onto or inside the limits; the limit it crosses then gets as many decimals, so
    that a conversion of the units shown keeps them apart. Limits print as ``{:g}`` otherwise.
    """
    lo, hi = limits
    above = value > hi
    for extra in range(16):
        text = f"{value:.{decimals + extra}f}" if decimals is not None else f"{value:.{4 + extra}g}"
        shown = float(text)
        if (shown > hi) if above else (shown < lo):
            break
    if extra == 0 or "e" in text:
        return text, f"{lo:g}", f"{hi:g}"
    places = len(text.partition(".")[2])
    return text, f"{lo:.{places}f}" if not above else f"{lo:g}", f"{hi:.{places}f}" if above else f"{hi:g}"


def _others_warning(ac: Aircraft, kind: TrimKind, others: tuple[TrimPoint, ...]) -> str:
    """The note that several equilibria exist, listing the ones not reported first."""
    d = DEG_PER_RAD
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

    Returns
    -------
    TrimResult
        The equilibrium a pilot would fly (inside the file's limits, lowest alpha), every
        other one found, and warnings.

    Raises
    ------
    NoSolutionError
        No equilibrium in the physical domain; the message says why in flight terms
        and how close the solver came (residual of each equation).

    Notes
    -----
    One condition is solved in floats (:mod:`aerotool.core.trim_scalar`): the batched
    solver's starts, iteration and choice of root, without the cost of array calls, so
    the answer is the row :func:`solve_batch` gives for it (to rounding).
    """
    from aerotool.core.trim_scalar import solve_one  # (the single trim's modules, not a batch's)

    one = solve_one(ac, spec, h_ft)
    rho = one.rho_slug_ft3
    kind = spec.kind
    if one.chosen is None:
        from aerotool.core.trim_explain import explain_no_trim

        raise explain_no_trim(ac, spec, h_ft, np.array(one.best_point), np.array(one.best_residual),
                              one.reverse_thrust)
    solution = _float_point(ac, spec, one.chosen, one.residual)
    others = tuple(_float_point(ac, spec, u, r) for u, r in zip(one.others, one.others_residual))
    margin = _float_margin(ac, solution.alpha_rad)
    return TrimResult(
        aircraft=ac.name, kind=kind, spec=spec, solution=solution, other_solutions=others, x_cm=ac.x_cm,
        static_margin=margin, h_ft=h_ft, rho_slug_ft3=rho, throttle_unit=ac.propulsion.throttle_unit,
        warnings=tuple(_warnings(ac, solution, margin) + ([_others_warning(ac, kind, others)] if others else [])),
        elevator_per_g_rad=None if spec.load_factor == 1.0 else _elevator_per_g(ac, spec, solution, h_ft),
    )


def _float_point(ac: Aircraft, spec: TrimSpec, u: tuple[float, float, float],
                 residual: tuple[float, float, float]) -> TrimPoint:
    """The equilibrium at unknowns `u` with its residuals `residual`, as :func:`_point` gives it, in floats."""
    from aerotool.core.trim_scalar import coefficients, thrust_lb

    v = dict(zip(("alpha", *spec.unknowns), u))
    v.update((k, float(x)) for k, x in spec.fixed.items())  # a spec may hold ints: the point has floats
    V, alpha, gamma, el, th = v["V"], v["alpha"], v["gamma"], v["elevator"], v["throttle"]
    CL, CD = coefficients(ac, alpha, el)
    return TrimPoint(
        V_ft_s=V, alpha_rad=alpha, gamma_rad=gamma, theta_rad=alpha + gamma, elevator_rad=el, throttle=th,
        thrust_lb=thrust_lb(ac, th, V), CL=CL, CD=CD, L_over_D=_ratio(CL, CD), residual=residual,
        q_rad_s=(spec.load_factor - 1.0) * ac.gravity_ft_s2 / V,
    )


def _ratio(a: float, b: float) -> float:
    """a / b with IEEE division by zero (inf with the quotient's sign, NaN for 0/0), as numpy divides."""
    try:
        return a / b
    except ZeroDivisionError:
        return math.nan if a == 0.0 or math.isnan(a) else math.copysign(math.inf, a) * math.copysign(1.0, b)


def _float_margin(ac: Aircraft, alpha_rad: float) -> float:
    """:func:`_margin` of the aircraft's cg at one trim."""
    if ac.aero.table is None:  # x_np = CM_alpha / CL_alpha (3.25), as aero.neutral_point divides
        return ac.x_cm - _ratio(ac.aero.CM_alpha, ac.aero.CL_alpha)
    with np.errstate(all="ignore"):
        return float(ac.x_cm - neutral_point_at(ac.aero, alpha_rad))


def _elevator_per_g(ac: Aircraft, spec: TrimSpec, pull_up: TrimPoint, h_ft: float) -> float | None:
    """Stick-fixed elevator per g at the pull-up's speed: (el(n) - el(1)) / (n - 1), both at that V.

    None when level flight at that speed has no trim (the slope is then undefined).
    """
    from aerotool.core.trim_scalar import solve_one

    level = replace(spec, V_ft_s=pull_up.V_ft_s, gamma_rad=0.0, elevator_rad=None, throttle=None, load_factor=1.0)
    one = solve_one(ac, level, h_ft)
    if one.chosen is None:
        return None
    return float((pull_up.elevator_rad - one.chosen[1]) / (spec.load_factor - 1.0))


# --- many conditions at once -------------------------------------------------------------------------------------

CHUNK = 2000
"""Conditions solved per call of :func:`solve_batch` in :func:`trim_many` (progress is reported between)."""

_FIELD_OF = {"V_ft_s": "V", "gamma_rad": "gamma", "elevator_rad": "elevator", "throttle": "throttle"}
"""TrimSpec field names (the public keys of `varying`) -> the solver's variable names."""


@dataclass(frozen=True)
class TrimRows:
    """Trims of many conditions of one aircraft at one height: one row per condition.

    Every array has one entry per condition. A row without an equilibrium has
    ``solved`` False, NaN in every solved quantity (the given ones keep their values)
    and its ``reason`` (the :class:`~aerotool.core.errors.NoSolutionError` text
    :func:`trim` would raise); a solved row has exactly the numbers :func:`trim` gives
    for that condition.

    Attributes
    ----------
    aircraft : str
    spec : TrimSpec
        What is fixed (the values are those of the first row).
    throttle_unit : {"hp", "fraction"}
    h_ft, rho_slug_ft3 : float
    kind : tuple of str
        Per row: level flight, glide, climb, descent or steady flight.
    V_ft_s, alpha_rad, gamma_rad, theta_rad, elevator_rad, throttle, thrust_lb : ndarray
    CL, CD, L_over_D : ndarray
    residual : ndarray, shape (n, 3)
        The equations (4.17) at the trim (lb, lb, lb*ft).
    x_cm, static_margin : ndarray
    n_solutions : ndarray of int
    solved : ndarray of bool
    reason : tuple of (str or None)
    warnings : tuple of tuple of str
    other_solutions : tuple of tuple of TrimPoint
    """

    aircraft: str
    spec: TrimSpec
    throttle_unit: ThrottleUnit
    h_ft: float
    rho_slug_ft3: float
    kind: tuple[TrimKind, ...]
    V_ft_s: np.ndarray
    alpha_rad: np.ndarray
    gamma_rad: np.ndarray
    theta_rad: np.ndarray
    elevator_rad: np.ndarray
    throttle: np.ndarray
    thrust_lb: np.ndarray
    CL: np.ndarray
    CD: np.ndarray
    L_over_D: np.ndarray
    residual: np.ndarray
    x_cm: np.ndarray
    static_margin: np.ndarray
    n_solutions: np.ndarray
    solved: np.ndarray
    reason: tuple[str | None, ...]
    warnings: tuple[tuple[str, ...], ...]
    other_solutions: tuple[tuple[TrimPoint, ...], ...]

    def __len__(self) -> int:
        return int(self.x_cm.size)

    def point(self, i: int) -> TrimPoint | None:
        """Row `i` as a :class:`TrimPoint` (None when it has no trim)."""
        if not self.solved[i]:
            return None
        r = self.residual[i]
        return TrimPoint(
            V_ft_s=float(self.V_ft_s[i]), alpha_rad=float(self.alpha_rad[i]), gamma_rad=float(self.gamma_rad[i]),
            theta_rad=float(self.theta_rad[i]), elevator_rad=float(self.elevator_rad[i]),
            throttle=float(self.throttle[i]), thrust_lb=float(self.thrust_lb[i]), CL=float(self.CL[i]),
            CD=float(self.CD[i]), L_over_D=float(self.L_over_D[i]), residual=(float(r[0]), float(r[1]), float(r[2])),
        )

    def spec_of(self, i: int) -> TrimSpec:
        """The :class:`TrimSpec` of row `i` (its own fixed values)."""
        columns = {"V_ft_s": self.V_ft_s, "gamma_rad": self.gamma_rad, "elevator_rad": self.elevator_rad,
                   "throttle": self.throttle}
        values: dict[str, Any] = {f: float(columns[f][i]) for f, name in _FIELD_OF.items() if name in self.spec.fixed}
        return replace(self.spec, **values)


def _varying(spec: TrimSpec, varying: Mapping[str, ArrayLike] | None, n0: int) -> dict[str, NDArray]:
    """Check `varying` (TrimSpec field names -> per-condition values) into the solver's names, as float arrays."""
    out: dict[str, NDArray] = {}
    for field, values in (varying or {}).items():
        name = _FIELD_OF.get(field)
        if name is None or name not in spec.fixed:
            raise ParameterError("varying", f"{field!r} is not one of the spec's fixed quantities "
                                 f"({', '.join(k for k, v in _FIELD_OF.items() if v in spec.fixed)})")
        v = np.atleast_1d(np.asarray(values, dtype=float))
        if v.ndim != 1 or not np.isfinite(v).all():
            raise ParameterError(field, "expected a one-dimensional array of finite numbers")
        if name == "V" and not (v > 0).all():
            raise ParameterError(field, "expected positive airspeeds")
        if name == "throttle" and not (v >= 0).all():
            raise ParameterError(field, "expected throttles >= 0 (no reverse thrust)")
        out[name] = v
    sizes = {n0, *(v.size for v in out.values())} - {1}
    if len(sizes) > 1:
        raise ParameterError("varying", f"the per-condition arrays have different lengths {sorted(sizes)}")
    return out


def _row_kinds(spec: TrimSpec, fixed: dict[str, NDArray], n: int) -> tuple[TrimKind, ...]:
    """The :attr:`TrimSpec.kind` of every row, from its own fixed values (vectorised)."""
    kinds = np.full(n, "steady flight", dtype=object)
    if "gamma" in fixed:
        g = np.broadcast_to(fixed["gamma"], (n,))
        kinds = np.where(g > 0, "climb", np.where(g < 0, "descent", "level flight")).astype(object)
    if "throttle" in fixed:
        kinds = np.where(np.broadcast_to(fixed["throttle"], (n,)) == 0.0, "glide", kinds)
    if spec.load_factor != 1.0:
        kinds = np.full(n, "pull-up", dtype=object)
    return tuple(kinds.tolist())


def trim_many(
    ac: Aircraft,
    spec: TrimSpec,
    varying: Mapping[str, ArrayLike] | None = None,
    x_cm: ArrayLike | None = None,
    h_ft: float = 0.0,
    progress: Progress | None = None,
    workers: int | None = None,
) -> TrimRows:
    """Trims of many conditions, solved as array computations of at most :data:`CHUNK` conditions each.

    Parameters
    ----------
    ac : Aircraft
    spec : TrimSpec
        What is fixed; its values are used where `varying` gives none.
    varying : mapping, optional
        Per-condition values of some fixed quantities, by :class:`TrimSpec` field name:
        ``{"V_ft_s": speeds}``, ``{"gamma_rad": ..., "throttle": ...}`` (equal lengths).
    x_cm : array_like, optional
        Per-condition mass-centre positions (fractions of cbar); default the aircraft's.
    h_ft : float
        Height (ft) for the density.
    progress : callable, optional
        ``progress(done, total)`` in conditions, after each chunk.
    workers : int, optional
        Threads solving chunks at once (:func:`aerotool.core.chunks.solve_chunks`); default
        the usable cores (up to 4) for big batches. The numbers do not depend on it.

    Returns
    -------
    TrimRows
        Row ``i`` is what :func:`trim` gives for condition ``i`` (the aircraft with
        ``x_cm[i]``, the spec with row ``i``'s values); rows without a trim carry the
        reason instead of stopping the others.

    Raises
    ------
    ParameterError
        A `varying` key that the spec does not fix, non-finite values, speeds <= 0,
        negative throttles, arrays of different lengths, or `workers` below 1.
    """
    xs0 = np.atleast_1d(np.asarray(ac.x_cm if x_cm is None else x_cm, dtype=float))
    if xs0.ndim != 1 or not np.isfinite(xs0).all():
        raise ParameterError("x_cm", "expected a one-dimensional array of finite numbers")
    fixed = _varying(spec, varying, xs0.size)
    n = max([xs0.size, *(v.size for v in fixed.values())])
    xs = np.broadcast_to(xs0, (n,))
    full = {k: np.broadcast_to(fixed.get(k, np.asarray([v])), (n,)) for k, v in spec.fixed.items()}
    def solve(part: slice) -> BatchTrim:
        return solve_batch(ac, spec, x_cm=xs[part], h_ft=h_ft, varying={k: v[part] for k, v in full.items()})

    return _rows(ac, spec, h_ft, xs.copy(), full, solve_chunks(n, solve, CHUNK, progress, workers))


def _margin(ac: Aircraft, xs: NDArray, alpha_rad: NDArray) -> NDArray:
    """x_cm - x_np: the linear model's neutral point (3.25), or a table's local one at the trim's alpha."""
    if ac.aero.table is None:
        return np.asarray(ae.static_margin(ac.aero, xs), dtype=float)
    with np.errstate(all="ignore"):
        return np.asarray(xs - neutral_point_at(ac.aero, alpha_rad), dtype=float)


def _flagged(ac: Aircraft, c: dict[str, NDArray], margin: NDArray, n_solutions: NDArray) -> NDArray:
    """Rows that :func:`_warnings` (or the several-equilibria note) has something to say about (vectorised)."""
    lim = ac.limits
    alpha, el, th = c["alpha"], c["elevator"], c["throttle"]
    flag = (alpha < lim.alpha_rad[0]) | (alpha > lim.alpha_rad[1]) | (el < lim.elevator_rad[0])
    flag |= el > lim.elevator_rad[1]
    if lim.throttle is not None:
        flag |= (th < lim.throttle[0] - THROTTLE_TOL) | (th > lim.throttle[1] + THROTTLE_TOL)
    flag |= (np.abs(c["gamma"]) > STEEP_PATH_RAD) | (c["V"] > MACH_08_FT_S) | (c["CL"] < 0) | (margin < -1e-12)
    return np.asarray(flag | (n_solutions > 1), dtype=bool)


def _rows(ac: Aircraft, spec: TrimSpec, h_ft: float, xs: NDArray, fixed: dict[str, NDArray],
          parts: list[BatchTrim]) -> TrimRows:
    """Assemble the rows of the solved chunks: the quantities of each trim, warnings, other solutions, reasons."""
    def cat(name: str) -> NDArray:
        return np.concatenate([getattr(p, name) for p in parts])

    n = xs.size
    rho = float(ac.atmosphere.density(h_ft))
    n_sol = cat("n_solutions")
    solved = n_sol > 0
    c = {"V": cat("V_ft_s"), "alpha": cat("alpha_rad"), "gamma": cat("gamma_rad"), "elevator": cat("elevator_rad"),
         "throttle": cat("throttle")}
    for k, v in fixed.items():  # a row without a trim still carries what it was given
        c[k] = np.array(v, dtype=float)
    with np.errstate(all="ignore"):
        c["CL"] = np.asarray(ae.lift_coefficient(ac.aero, c["alpha"], c["elevator"]), dtype=float)
        CD = np.asarray(ae.drag_coefficient(ac.aero, c["CL"], c["alpha"]), dtype=float)
        thrust = np.where(solved, ac.propulsion.thrust_lb(c["throttle"], c["V"]), np.nan)
        L_over_D = np.divide(c["CL"], CD)
    margin = _margin(ac, xs, c["alpha"])
    kinds = _row_kinds(spec, fixed, n)
    rows = TrimRows(
        aircraft=ac.name, spec=spec, throttle_unit=ac.propulsion.throttle_unit, h_ft=h_ft, rho_slug_ft3=rho,
        kind=kinds, V_ft_s=c["V"], alpha_rad=c["alpha"], gamma_rad=c["gamma"], theta_rad=c["alpha"] + c["gamma"],
        elevator_rad=c["elevator"], throttle=c["throttle"], thrust_lb=thrust, CL=c["CL"], CD=CD,
        L_over_D=L_over_D, residual=cat("residual"), x_cm=xs, static_margin=margin, n_solutions=n_sol,
        solved=solved, reason=(None,) * n, warnings=((),) * n, other_solutions=((),) * n,
    )
    return _annotate(ac, rows, parts, c, rho)


def _annotate(ac: Aircraft, rows: TrimRows, parts: list[BatchTrim], c: dict[str, NDArray], rho: float) -> TrimRows:
    """Add each row's other solutions and warnings (where flagged) and the reason of each row without a trim."""
    others_u = [u for p in parts for u in p.others]
    best_point, best_residual = (np.concatenate([getattr(p, a) for p in parts]) for a in ("best_point",
                                                                                          "best_residual"))
    reverse = np.concatenate([p.reverse_thrust for p in parts])
    reasons: list[str | None] = list(rows.reason)
    warnings: list[tuple[str, ...]] = list(rows.warnings)
    others: list[tuple[TrimPoint, ...]] = list(rows.other_solutions)
    flagged = _flagged(ac, c, rows.static_margin, rows.n_solutions) & rows.solved
    unsolved = np.flatnonzero(~rows.solved).tolist()
    if unsolved:
        from aerotool.core.trim_explain import explain_no_trim

        for i in unsolved:
            ac_i = ac.with_cm(float(rows.x_cm[i]))
            reasons[i] = str(explain_no_trim(ac_i, rows.spec_of(i), rows.h_ft, best_point[i], best_residual[i],
                                             bool(reverse[i])))
    shown = np.flatnonzero(flagged).tolist()
    values = zip(*(a[shown].tolist() for a in (rows.alpha_rad, rows.elevator_rad, rows.throttle, rows.gamma_rad,
                                               rows.V_ft_s, rows.CL, rows.static_margin)))
    for i, (alpha, el, th, gamma, V, CL, margin) in zip(shown, values):
        if len(others_u[i]):  # (the spec of the row only where it is needed: making one checks it)
            spec_i, x_i = rows.spec_of(i), float(rows.x_cm[i])
            others[i] = tuple(_point(ac, spec_i, u, x_i, rho) for u in others_u[i])
        found = _point_warnings(ac, alpha, el, th, gamma, V, CL, margin)
        warnings[i] = tuple(found + ([_others_warning(ac, rows.kind[i], others[i])] if others[i] else []))
    return replace(rows, reason=tuple(reasons), warnings=tuple(warnings), other_solutions=tuple(others))

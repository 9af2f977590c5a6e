"""Starting points for the trim Newton iteration: brackets of the trims along alpha (4.17).

At each alpha of a grid, the two trim unknowns are guessed so that two of the three
equations (4.17) hold approximately; the third, the "reduced residual", changes sign
near every trim. Starts are placed in each bracket (refined where brackets crowd), at
both sides of a dip of |reduced| that hides a close pair of roots, and, where nothing
brackets, at the closest approach, so that a failed trim still says how close it came.

A condition's starts depend on that condition alone, whether it is scanned alone (a
single trim, with loops in Python where arrays of one row would cost more than they
save) or in a batch: a single trim and the batch's row for it start from the same
points. The scan is the solver's main cost, so what does not change between sweeps is
computed once and the sweeps stop where another would only repeat the last (the tests
check that these shortcuts change no number).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from aerotool.core import aero as ae
from aerotool.core.aircraft import Aero, Aircraft, Propulsion
from aerotool.core.constants import FT_LB_S_PER_HP, RAD_PER_DEG
from aerotool.core.trim_domain import (
    ALPHA_DOMAIN_RAD,
    ALPHA_GRID_RAD,
    ELEVATOR_DOMAIN_RAD,
    GAMMA_DOMAIN_RAD,
    SPEED_DOMAIN_FT_S,
    THROTTLE_TOL,
)
from aerotool.core.trim_spec import TrimSpec

GUESS_SWEEPS = 4
"""Fixed-point sweeps of the guess at each alpha."""
SUBDIVISIONS = 12
"""Each bracket refinement splits a bracket into this many parts."""
REFINEMENTS = 2
"""Bracket refinements where a condition has several brackets."""
FALLBACK_DEFAULTS = {"V": 100.0, "gamma": 0.0, "elevator": 0.0, "throttle": 0.0}
"""Unknowns of the last-resort start (ft/s, rad, rad, throttle) where no guess is finite."""

_LEFT_OVER = {("V", "elevator"): 0, ("elevator", "throttle"): 1, ("gamma", "elevator"): 1}
"""Which equation of (4.17) the guess leaves over (0 along, 1 normal, 2 moment), by unknowns."""


def guess(ac: Aircraft, spec: TrimSpec, alpha: NDArray, fixed: Mapping[str, NDArray | float], rho: float,
          x_cm: NDArray | float, branch: float = 1.0) -> tuple[NDArray, NDArray]:
    """Unknowns that satisfy two of the three equations (4.17) approximately at each alpha.

    A few fixed-point sweeps in which each unknown satisfies "its" equation with the
    others held: the elevator the moment (approximate transfer 3.20 plus e_T T), the
    speed the normal force, the throttle (or gamma when the throttle is fixed) the
    along-path force; with V and elevator fixed, gamma comes from the normal force. The
    equation left over is the reduced residual: its sign changes along alpha bracket
    the trims.

    Parameters
    ----------
    ac : Aircraft
    spec : TrimSpec
    alpha : ndarray
        Angles of attack (rad), broadcast against `x_cm`.
    fixed : dict of str to ndarray or float
        The fixed variables (``V``, ``gamma``, ``elevator``, ``throttle``), per condition
        (arrays of shape (n, 1), or numbers for a single condition).
    rho : float
        Air density (slug/ft^3).
    x_cm : ndarray or float
        Mass-centre positions (fractions of cbar), per condition.
    branch : float
        +1 or -1: climb or descent where gamma comes from cos(gamma).

    Returns
    -------
    u : ndarray, shape (..., 3)
        alpha and the two unknowns.
    reduced : ndarray
        The left-over equation, scaled by W (or W cbar): along-path, normal or moment.

    Notes
    -----
    What does not change from sweep to sweep (the terms in alpha alone, a fixed speed's
    dynamic pressure, ...) is computed once, and the sweeps stop early where one changes
    nothing (then every later one would repeat it exactly): the same numbers as
    :data:`GUESS_SWEEPS` full sweeps, in fewer array operations.
    """
    alpha = np.asarray(alpha, dtype=float)
    fixed, x_cm = _ieee(fixed, x_cm)
    (v1, v2), reduced, _ = _scan(ac, spec, alpha, fixed, rho, x_cm, branch)
    u = np.empty((*reduced.shape, 3))
    u[..., 0] = alpha
    u[..., 1] = v1
    u[..., 2] = v2
    return u, reduced


def _ieee(fixed: Mapping[str, NDArray | float], x_cm: NDArray | float) -> tuple[dict[str, Any], Any]:
    """The per-condition values as numpy arrays or numpy floats: their arithmetic overflows to inf and divides by
    zero to inf or NaN (under :func:`numpy.errstate`), where Python floats would raise."""
    def ieee(v: Any) -> Any:
        return v if isinstance(v, np.ndarray) else np.float64(v)

    return {k: ieee(v) for k, v in fixed.items()}, ieee(x_cm)


def _scan(ac: Aircraft, spec: TrimSpec, alpha: NDArray, fixed: Mapping[str, NDArray | float], rho: float,
          x_cm: NDArray | float, branch: float) -> tuple[tuple[NDArray, NDArray], NDArray, NDArray]:
    """:func:`guess` as the two unknowns' arrays (not stacked with alpha), the reduced residual, and
    where the points lie inside the searched domain (:func:`in_domain`)."""
    sweeps = _Sweeps(ac, spec, alpha, fixed, rho, x_cm, branch)
    values = sweeps.run()
    reduced = sweeps.left_over(values)
    u1, u2 = spec.unknowns
    def full(v: NDArray) -> NDArray:
        return v if np.shape(v) == reduced.shape else np.broadcast_to(v, reduced.shape)

    unknowns = (full(values[u1]), full(values[u2]))
    return unknowns, reduced, sweeps.inside(values)


@dataclass(frozen=True)
class _AlphaTerms:
    """What the sweeps need of alpha alone (arrays shaped like alpha)."""

    s_t: NDArray
    c_t: NDArray
    CL_base: NDArray
    CM_base: NDArray
    CD_table: NDArray | None
    CM_R0: NDArray
    CL_0: NDArray
    inside: NDArray


def _alpha_terms(aero: Aero, eps: float, alpha: NDArray) -> _AlphaTerms:
    """sin and cos of the thrust line's angle to the path, CL(alpha, el) - CL_el el and CM_R(alpha, el) - CM_el el
    (as aero.lift_coefficient and aero.moment_coefficient_R add them), a tabulated CD, CM_R and CL at elevator 0,
    and alpha inside the domain."""
    thrust_angle = alpha - eps
    return _AlphaTerms(
        s_t=np.sin(thrust_angle), c_t=np.cos(thrust_angle),
        CL_base=aero.table.CL_at(alpha) if aero.table is not None else aero.CL0 + aero.CL_alpha * alpha,
        CM_base=aero.table.CM_at(alpha) if aero.table is not None else aero.CM0 + aero.CM_alpha * alpha,
        CD_table=aero.table.CD_at(alpha) if aero.table is not None and aero.table.has_CD else None,
        CM_R0=ae.moment_coefficient_R(aero, alpha), CL_0=ae.lift_coefficient(aero, alpha),
        inside=(alpha > ALPHA_DOMAIN_RAD[0]) & (alpha < ALPHA_DOMAIN_RAD[1]),
    )


@functools.lru_cache(maxsize=32)
def _grid_terms(aero: Aero, eps: float) -> _AlphaTerms:
    """:func:`_alpha_terms` on the scan's grid, remembered for the last few aircraft (one is trimmed many times)."""
    terms = _alpha_terms(aero, eps, _GRID)
    for value in vars(terms).values():
        if value is not None:
            value.flags.writeable = False
    return terms


_GRID = ALPHA_GRID_RAD[None, :]
_GRID.flags.writeable = False


class _Sweeps:
    """The fixed-point sweeps of :func:`guess` for one call: the invariant terms, bound once."""

    def __init__(self, ac: Aircraft, spec: TrimSpec, alpha: NDArray, fixed: Mapping[str, NDArray | float],
                 rho: float, x_cm: NDArray | float, branch: float) -> None:
        a, p = ac.aero, ac.propulsion
        self.ac, self.spec, self.alpha, self.fixed, self.rho, self.x_cm = ac, spec, alpha, fixed, rho, x_cm
        self.branch = branch
        self.free = frozenset(spec.unknowns)
        self.t = (_grid_terms(a, p.thrust_angle_rad) if alpha is _GRID
                  else _alpha_terms(a, p.thrust_angle_rad, alpha))
        n = spec.load_factor
        W = ac.weight_lb
        gamma = fixed.get("gamma")
        self.W_cos = None if gamma is None else W * (np.cos(gamma) + n - 1.0)
        self.W_sin = None if gamma is None else W * np.sin(gamma)
        V = fixed.get("V")
        self.qS = None if V is None else 0.5 * rho * V**2 * ac.wing_area_ft2
        if "elevator" in self.free:  # CM about the cm (3.20) + e_T T = 0, linear in el
            denom = a.CM_elevator - a.CL_elevator * x_cm
            self.denom = np.where(np.abs(denom) > 1e-12, denom, np.nan)
            self.num0 = self.t.CM_R0 - self.t.CL_0 * x_cm
        self.thrust = _thrust(p)
        self.last: tuple[Any, Any, Any, Any] = (None, None, None, None)  # CL, CD, qbar S, T: set by _sweep
        self.settled = False
        qSc = None if self.qS is None else self.qS * ac.chord_ft
        # one sweep reaches the fixed point where the speed and the thrust are fixed, or where the speed is and
        # the thrust has no moment (it then does not enter the elevator): see run()
        self.settles = self.free == {"gamma", "elevator"} or (
            self.free == {"elevator", "throttle"} and p.thrust_moment_arm_ft == 0.0 and qSc is not None
            and bool(np.all(np.isfinite(qSc) & (qSc != 0.0))))

    def _coefficients(self, el: NDArray | float) -> tuple[NDArray, NDArray]:
        """Static CL and CD at the elevator `el` (aero.lift_coefficient, aero.drag_coefficient)."""
        a = self.ac.aero
        CL = self.t.CL_base + a.CL_elevator * np.asarray(el)
        if self.t.CD_table is not None:
            return CL, self.t.CD_table + np.zeros_like(CL)
        return CL, a.CD_min + a.k * (CL - a.CL_at_CD_min) ** 2

    def run(self) -> dict[str, NDArray]:
        """The values after the sweeps: the fixed ones as given, the unknowns guessed."""
        ac, fixed = self.ac, self.fixed
        values: dict[str, NDArray | float] = {name: fixed.get(name, 0.0) for name in ("V", "gamma", "elevator",
                                                                                        "throttle")}
        if "V" not in fixed:
            CL = self.t.CL_base + ac.aero.CL_elevator * np.asarray(values["elevator"])
            values["V"] = np.sqrt(2.0 * self.spec.load_factor * ac.weight_lb / (self.rho * ac.wing_area_ft2 * CL))
        coefficients = None if "elevator" in self.free else self._coefficients(values["elevator"])
        self.settled = False
        for _ in range(GUESS_SWEEPS):
            self._sweep(values, coefficients)
            if self.settles and self._settled(values):
                self.settled = True
                break
        return values  # type: ignore[return-value]

    def _settled(self, values: dict[str, NDArray | float]) -> bool:
        """Whether another sweep would repeat this one exactly (so would every later one).

        With V and the throttle fixed, the thrust is fixed: the elevator, CL, CD and gamma
        come out the same. With V and gamma fixed and no thrust moment (e_T = 0), the
        thrust enters the elevator only as 0 * T / (qbar S cbar): zero again when T is
        finite (qbar S cbar is, by construction of :attr:`settles`), so the elevator,
        CL, CD and the throttle come out the same (up to the sign of a zero).
        """
        if self.free == {"gamma", "elevator"}:
            return True
        T = self.thrust(values["throttle"], values["V"])
        self.last = (*self.last[:3], T)  # the thrust at the final throttle, for left_over
        return bool(np.isfinite(T).all())

    def _sweep(self, values: dict[str, NDArray | float], coefficients: tuple[NDArray, NDArray] | None) -> None:
        """One fixed-point sweep: each unknown enforces "its" equation (updates `values`).

        A pull-up (load factor n) needs n W of lift and thrust normal to the path (its q
        terms are left to the Newton iteration).
        """
        ac, p, free, t = self.ac, self.ac.propulsion, self.free, self.t
        W, S, rho = ac.weight_lb, ac.wing_area_ft2, self.rho
        V, gamma, el, th = values["V"], values["gamma"], values["elevator"], values["throttle"]
        T = self.thrust(th, V)
        qS = self.qS if self.qS is not None else 0.5 * rho * V**2 * S
        if "elevator" in free:
            el = -(self.num0 + p.thrust_moment_arm_ft * T / (qS * ac.chord_ft)) / self.denom
        CL, CD = coefficients if coefficients is not None else self._coefficients(el)
        if "V" in free:  # normal equation: qbar S CL = W cos(gamma) - T sin(alpha - eps)
            W_cos = self.W_cos if self.W_cos is not None else W * (np.cos(gamma) + self.spec.load_factor - 1.0)
            V = np.sqrt(2.0 * (W_cos - T * t.s_t) / (rho * S * CL))
            qS = 0.5 * rho * V**2 * S
            T = self.thrust(th, V)
        self.last = CL, CD, qS, T
        if "gamma" in free and "throttle" not in free:  # along-path equation
            gamma = np.arcsin((T * t.c_t - qS * CD) / W)
        elif "gamma" in free:  # V and elevator fixed: the normal equation gives gamma
            gamma = self.branch * np.arccos((qS * CL + T * t.s_t) / W)
        if "throttle" in free:  # along-path equation: T cos(alpha - eps) = D + W sin(gamma)
            W_sin = self.W_sin if self.W_sin is not None else W * np.sin(gamma)
            th = p.throttle_for_thrust((qS * CD + W_sin) / t.c_t, V)
        values.update(V=V, gamma=gamma, elevator=el, throttle=th)

    def left_over(self, values: dict[str, NDArray]) -> NDArray:
        """The equation of (4.17) the sweeps leave over, scaled by W (or W cbar).

        The arithmetic of :func:`aerotool.core.dynamics.trim_residuals`, operation for
        operation (the same numbers), reusing the last sweep's CL, CD and qbar S.
        """
        ac, spec, t, a = self.ac, self.spec, self.t, self.ac.aero
        W, c, n = ac.weight_lb, ac.chord_ft, spec.load_factor
        left_over = _LEFT_OVER.get(spec.unknowns, 2)
        V, gamma, el, th = values["V"], values["gamma"], values["elevator"], values["throttle"]
        CL, CD, qS, T = self.last
        if "throttle" in self.free and not self.settled:  # the sweep's thrust was at the throttle it started from
            T = self.thrust(th, V)
        if left_over == 0:
            W_sin = self.W_sin if self.W_sin is not None else W * np.sin(np.asarray(gamma))
            return np.asarray(-(qS * CD) - W_sin + T * t.c_t) / W
        q = np.asarray((n - 1.0) * ac.gravity_ft_s2 / V if n != 1.0 else 0.0)
        rate_scale, alphadot = c / (2.0 * np.asarray(V)), np.asarray(0.0)
        CL_q = CL + rate_scale * (a.CL_alphadot * alphadot + a.CL_q * q)
        if left_over == 1:
            return np.asarray(qS * CL_q - W * np.cos(np.asarray(gamma)) + T * t.s_t - W * (n - 1.0)) / W
        CM_R = t.CM_base + a.CM_elevator * np.asarray(el) + rate_scale * (a.CM_alphadot * alphadot + a.CM_q * q)
        CM = ae.transfer_moment(CM_R, self.alpha, CL_q, CD, self.x_cm, ac.z_cm, spec.exact_moment)
        return np.asarray(qS * c * CM + ac.propulsion.thrust_moment_arm_ft * T) / (W * c)

    def inside(self, values: dict[str, NDArray]) -> NDArray:
        """:func:`aerotool.core.trim_domain.in_domain` of the guessed points (physical: no reverse thrust)."""
        ok = self.t.inside
        for name in self.spec.unknowns:
            v = values[name]
            if name == "V":
                ok = ok & (v > SPEED_DOMAIN_FT_S[0]) & (v < SPEED_DOMAIN_FT_S[1])
            elif name == "gamma":
                ok = ok & (np.abs(v) < GAMMA_DOMAIN_RAD)
            elif name == "elevator":
                ok = ok & (v > ELEVATOR_DOMAIN_RAD[0]) & (v < ELEVATOR_DOMAIN_RAD[1])
            else:
                ok = ok & (v >= -THROTTLE_TOL)
        return ok


def _thrust(p: Propulsion) -> Callable[[NDArray | float, NDArray | float], NDArray]:
    """:meth:`Propulsion.thrust_lb` (the same arithmetic) without its conversions."""
    if p.model == "power":
        k_power = p.efficiency * FT_LB_S_PER_HP
        return lambda th, V: k_power * th / V  # type: ignore[return-value]
    T0, TV = p.static_thrust_lb, p.thrust_slope_lb_s_ft
    return lambda th, V: th * (T0 + TV * V)  # type: ignore[return-value]


def starts(ac: Aircraft, spec: TrimSpec, fixed: Mapping[str, NDArray | float], rho: float, x_cm: NDArray | float,
           per_condition: int = 4) -> NDArray:
    """Newton starts near every sign change of the reduced residual along alpha.

    Parameters
    ----------
    ac, spec, fixed, rho :
        As for :func:`guess`; `fixed` holds arrays of shape (n, 1) (or floats: one condition).
    x_cm : ndarray, shape (n, 1), or float
    per_condition : int
        Brackets used per condition (the first ones along alpha).

    Returns
    -------
    ndarray, shape (n, k, 3)
        NaN for unused slots; where a condition has no bracket, its last start is the grid
        point of smallest reduced residual, so that it still reports how close it came.
        Per branch of gamma (one, or climb and descent), the slots are: the two
        neighbours of a dip, `per_condition` brackets, the closest approach.
    """
    branches = (1.0, -1.0) if spec.unknowns == ("gamma", "throttle") else (1.0,)
    width = per_condition + 3
    fixed, x_cm = _ieee(fixed, x_cm)
    out: NDArray | None = None
    for b, branch in enumerate(branches):
        with np.errstate(all="ignore"):
            (v1, v2), red, inside = _scan(ac, spec, _GRID, fixed, rho, x_cm, branch)
        n, m = red.shape
        if out is None:
            out = np.full((n, width * len(branches), 3), np.nan)
        slots = out[:, b * width:(b + 1) * width]
        finite = np.isfinite(red)
        finite &= inside
        sign = np.sign(red)
        change = finite[:, :-1] & finite[:, 1:]
        change &= sign[:, :-1] != sign[:, 1:]
        scanned = (red, _Points(m, v1.reshape(-1), v2.reshape(-1)), np.arange(0, n * m, m))
        mag = np.where(finite, np.abs(red), np.inf)
        if n == 1:  # one condition (a single trim): the same starts, with Python's loops instead of array calls
            has = np.array([_one_condition(ac, spec, fixed, rho, x_cm, branch, scanned, mag, change, slots[0])])
        else:
            has = _bracket_starts(ac, spec, fixed, rho, x_cm, branch, scanned, change, slots[:, 2:-1])
            has |= _dip_starts(scanned, mag, change, slots[:, :2])
        _closest_start(ac, spec, fixed, rho, x_cm, scanned, mag, has, slots[:, -1])
    assert out is not None
    return out


def _one_condition(ac: Aircraft, spec: TrimSpec, fixed: Mapping[str, NDArray | float], rho: float,
                   x_cm: NDArray | float, branch: float, scanned: Scanned, mag: NDArray, change: NDArray,
                   out: NDArray) -> bool:
    """:func:`_bracket_starts` and :func:`_dip_starts` of a single condition (the same numbers), into `out` (k, 3).

    Returns
    -------
    bool
        Whether it has a bracket or a dip.
    """
    red, points, _ = scanned
    brackets = np.flatnonzero(change[0])
    if brackets.size == 1:
        j = int(brackets[0])
        r0 = red[0, j]
        w = r0 / (r0 - red[0, j + 1])
        u0 = points.at(np.array(j))
        out[2] = u0 + w * (points.at(np.array(j + 1)) - u0)
    elif brackets.size:
        out[2:-1] = _refined(ac, spec, fixed, rho, x_cm, branch, red, change, out.shape[0] - 3)[0]
    dip = _first_dip(red[0].tolist(), mag[0], change[0])
    if dip is not None:
        out[0], out[1] = points.at(np.array(dip - 1)), points.at(np.array(dip + 1))
    return bool(brackets.size) or dip is not None


def _first_dip(red: list[float], mag: NDArray, change: NDArray) -> int | None:
    """The first dip of one row (as :func:`_dip_starts` finds it): its grid index, or None."""
    inner = mag[1:-1]
    for j in (np.flatnonzero((inner < mag[:-2]) & (inner < mag[2:])) + 1).tolist():
        a, b = abs(red[j + 1] - red[j]), abs(red[j] - red[j - 1])
        jump = math.nan if math.isnan(a) or math.isnan(b) else max(a, b)  # np.maximum: NaN wins
        lowest = float(mag[j])
        if (lowest < 2.0 * jump or lowest < 1e-2) and not (change[j] or change[j - 1]):
            return j
    return None


@dataclass(frozen=True)
class _Points:
    """The scanned points of one branch: grid columns `m`, the two unknowns flattened to (n m,)."""

    m: int
    v1: NDArray
    v2: NDArray

    def at(self, flat: NDArray) -> NDArray:
        """The points (alpha and the two unknowns) at flat indices `flat`, shape (*flat.shape, 3)."""
        return np.stack([ALPHA_GRID_RAD[flat % self.m], self.v1[flat], self.v2[flat]], axis=-1)


Scanned = tuple[NDArray, _Points, NDArray]
"""The scan of one branch: reduced (n, m), its points, the flat index of each row's start (n,)."""


def _bracket_starts(ac: Aircraft, spec: TrimSpec, fixed: Mapping[str, NDArray | float], rho: float,
                    x_cm: NDArray | float, branch: float, scanned: Scanned, change: NDArray,
                    out: NDArray) -> NDArray:
    """A start inside each of the first brackets of every row, written into `out` (n, k, 3; left NaN where none).

    Where a condition has one bracket, Newton's method starts well from the linear
    interpolation inside it. Where it has several, neighbouring roots may share a hump of
    the reduced residual and an interpolated start can lead to the wrong one: its
    brackets are refined on a finer grid inside them (twice), all such brackets of all
    conditions in one call. Each row's starts depend on that row alone, so a condition
    gets the same starts alone as in any batch.

    Returns
    -------
    ndarray of bool, shape (n,)
        Rows with at least one bracket.
    """
    red, points, rows = scanned
    count = change.sum(axis=1)
    one = np.flatnonzero(count == 1)
    if one.size:  # the first slot only: interpolate in the bracket
        j = rows[one] + np.argmax(change[one], axis=1)
        flat_red = red.reshape(-1)
        r0 = flat_red[j]
        w = (r0 / (r0 - flat_red[j + 1]))[:, None]
        u0 = points.at(j)
        out[one, 0] = u0 + w * (points.at(j + 1) - u0)
    several = np.flatnonzero(count > 1)
    if several.size:
        out[several] = _refined(ac, spec, _rows_of(fixed, several), rho, _rows_of(x_cm, several), branch,
                                red[several], change[several], out.shape[1])
    return np.asarray(count > 0)


def _rows_of(values: Any, rows: NDArray) -> Any:
    """Rows `rows` of per-condition values: arrays of shape (n, 1) (a mapping of them), floats as they are."""
    if isinstance(values, Mapping):
        return {k: _rows_of(v, rows) for k, v in values.items()}
    return values[rows] if np.ndim(values) else values


def _refined(ac: Aircraft, spec: TrimSpec, fixed: Mapping[str, NDArray | float], rho: float, x_cm: NDArray | float,
             branch: float, red: NDArray, change: NDArray, k: int) -> NDArray:
    """Starts in the first `k` brackets of conditions with several: each bracket refined on finer grids.

    Returns
    -------
    ndarray, shape (n, k, 3)
        NaN where a condition has fewer brackets.
    """
    n, m = red.shape
    pos = np.where(change, np.arange(m - 1)[None, :], m)
    first = np.sort(pos, axis=1)[:, :k]  # the first sign changes, by grid position
    has = first < m
    j = np.minimum(first, m - 2)
    a0 = ALPHA_GRID_RAD[j]
    width = ALPHA_GRID_RAD[1] - ALPHA_GRID_RAD[0]
    r0 = np.take_along_axis(red, j, axis=1)
    frac = np.linspace(0.0, 1.0, SUBDIVISIONS + 1)
    for _ in range(REFINEMENTS):
        sub = a0[..., None] + width * frac
        with np.errstate(all="ignore"):
            _, rs = guess(ac, spec, sub.reshape(n, -1), fixed, rho, x_cm, branch)
        rs = rs.reshape(sub.shape)
        flip = np.sign(rs[..., 1:]) != np.sign(r0[..., None])
        pick = np.where(flip.any(axis=-1), np.argmax(flip, axis=-1), 0)[..., None]
        a0 = np.take_along_axis(sub, pick, axis=-1)[..., 0]
        r0 = np.take_along_axis(rs, pick, axis=-1)[..., 0]
        width = width / SUBDIVISIONS
    with np.errstate(all="ignore"):
        sc, _ = guess(ac, spec, a0 + 0.5 * width, fixed, rho, x_cm, branch)
    return np.where(has[..., None], sc, np.nan)


def _dip_starts(scanned: Scanned, mag: NDArray, change: NDArray, out: NDArray) -> NDArray:
    """Starts at both neighbours of the first dip of |reduced| towards zero in each row, written into `out` (n, 2, 3).

    A pair of roots closer than the grid spacing shows no sign change, only such a local
    minimum.

    Returns
    -------
    ndarray of bool, shape (n,)
        Rows with a dip.
    """
    red, points, rows = scanned
    n, m = red.shape
    inner = mag[:, 1:-1]
    # local minima of |reduced| (few), then the other conditions there only
    at = np.flatnonzero((inner < mag[:, :-2]) & (inner < mag[:, 2:]))
    i, k = np.divmod(at, m - 2)
    j = rows[i] + k + 1  # the minimum, a flat index into the scan
    flat_red, flat_mag = red.reshape(-1), mag.reshape(-1)
    lowest = flat_mag[j]
    jump = np.maximum(np.abs(flat_red[j + 1] - flat_red[j]), np.abs(flat_red[j] - flat_red[j - 1]))
    flat_change = change.reshape(-1)  # (n, m - 1): the bracket starting at each grid point but the last
    c = i * (m - 1) + k
    dip = ((lowest < 2.0 * jump) | (lowest < 1e-2)) & ~(flat_change[c + 1] | flat_change[c])
    has = np.zeros(n, dtype=bool)
    if dip.any():
        i, j = i[dip], j[dip]
        first = np.flatnonzero(np.diff(i, prepend=-1))  # the first dip of each row (`at` is sorted)
        has[i[first]] = True
        for slot, shift in enumerate((-1, 1)):
            out[i[first], slot] = points.at(j[first] + shift)
    return has


def _closest_start(ac: Aircraft, spec: TrimSpec, fixed: Mapping[str, NDArray | float], rho: float,
                   x_cm: NDArray | float, scanned: Scanned, mag: NDArray, started: NDArray, out: NDArray) -> None:
    """The grid point of smallest |reduced| for rows without any other start, written into `out` (n, 3)."""
    if started.all():
        return
    _, points, rows = scanned
    fallback = points.at(rows + np.argmin(mag, axis=1))
    if not np.isfinite(fallback).all():
        with np.errstate(all="ignore"):
            fallback = np.where(np.isfinite(fallback), fallback,
                                _fallback_start(ac, spec, fixed, rho, x_cm).reshape(-1, 3))
    out[...] = np.where(started[:, None], np.nan, fallback)


def _fallback_start(ac: Aircraft, spec: TrimSpec, fixed: Mapping[str, NDArray | float], rho: float,
                    x_cm: NDArray | float) -> NDArray:
    """A finite start for a row with no usable grid point: alpha 5 deg, the guessed unknowns where
    finite, else :data:`FALLBACK_DEFAULTS`."""
    u, _ = guess(ac, spec, np.array([[5.0 * RAD_PER_DEG]]), fixed, rho, x_cm)
    for i, name in enumerate(spec.unknowns, start=1):
        u[..., i] = np.where(np.isfinite(u[..., i]), u[..., i], FALLBACK_DEFAULTS[name])
    return u

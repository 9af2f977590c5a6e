"""One trim condition solved in Python floats: the batched solver's algorithm, without array overhead.

:func:`aerotool.core.trim.trim` solves a single condition. The batched solver
(:mod:`aerotool.core.trim_batch`) spends most of its time there on numpy's cost per call,
not on arithmetic, so this module runs the same algorithm for one condition:

1. the same starts (:func:`aerotool.core.trim_starts.starts`, the vectorised scan of the
   alpha grid; a condition's starts do not depend on the others of a batch);
2. from each start, the same damped Newton iteration as
   :func:`aerotool.core.trim_newton.newton_rows` (same step halving, domain, convergence,
   polishing and stopping rules), on Python floats with :mod:`math`, with the same
   written-out Jacobian of the equations (4.17) as
   :func:`aerotool.core.dynamics.trim_jacobian`;
3. the same choice among the converged roots as :func:`aerotool.core.trim_batch.solve_batch`
   (distinct roots, preferred root, closest approach, reverse thrust).

So it finds the same roots, to rounding, as the batched path (the tests compare both
over many random conditions, and the Jacobian with the complex-step derivative of the
array equations).
"""

from __future__ import annotations

import bisect
import functools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from aerotool.core.aero_table import AeroTable
from aerotool.core.aircraft import Aircraft, Propulsion
from aerotool.core.constants import FT_LB_S_PER_HP
from aerotool.core.trim_batch import DISTINCT_RELATIVE
from aerotool.core.trim_domain import (
    ALPHA_DOMAIN_RAD,
    ELEVATOR_DOMAIN_RAD,
    GAMMA_DOMAIN_RAD,
    MACH_08_FT_S,
    RESIDUAL_TOL,
    SPEED_DOMAIN_FT_S,
    STEEP_PATH_RAD,
    THROTTLE_TOL,
)
from aerotool.core.trim_newton import (
    HALVINGS,
    MAX_ITER,
    MAX_POLISH_STEPS,
    POLISH_PROGRESS,
    POLISH_STEPS,
    ROUNDING_FLOOR,
)
from aerotool.core.trim_spec import VARIABLES, TrimSpec
from aerotool.core.trim_starts import starts

Vector = tuple[float, float, float]
"""alpha and the spec's two unknowns, or the three equations (lb, lb, lb*ft)."""
Matrix = tuple[float, float, float, float, float, float, float, float, float]
"""A 3-by-3 Jacobian, row by row: d(equation i)/d(unknown j)."""
Equations = Callable[[float, float, float], tuple[Vector, Matrix]]
"""f(alpha, u1, u2) -> the equations (4.17) and their Jacobian in (alpha, u1, u2)."""

_NAN3: Vector = (math.nan, math.nan, math.nan)
_NAN9: Matrix = (math.nan,) * 9  # type: ignore[assignment]


@dataclass(frozen=True)
class OneTrim:
    """What :func:`solve_one` finds for one condition (the fields of a batch row, in floats).

    Attributes
    ----------
    chosen : tuple of float or None
        The preferred root (alpha and the spec's two unknowns), None when there is none.
    residual : tuple of float
        The equations (4.17) at `chosen` (lb, lb, lb*ft).
    others, others_residual : tuple of tuple of float
        The other distinct roots, by increasing alpha, and their residuals.
    best_point, best_residual : tuple of float
        Where no root converged: the closest approach and its residuals.
    reverse_thrust : bool
        An equilibrium exists but needs a negative throttle (then `best_point` is it).
    rho_slug_ft3 : float
        The air density of the condition.
    """

    chosen: Vector | None
    residual: Vector
    others: tuple[Vector, ...]
    others_residual: tuple[Vector, ...]
    best_point: Vector
    best_residual: Vector
    reverse_thrust: bool
    rho_slug_ft3: float

    @property
    def n_solutions(self) -> int:
        """Distinct equilibria found in the domain (0: none)."""
        return 0 if self.chosen is None else 1 + len(self.others)


# --- the equations (4.17) and their Jacobian, in floats ---------------------------------------------------------

Statics = Callable[[float, float], tuple[float, float, float, float, float, float, float]]
"""f(alpha, el) -> static CL, dCL/dalpha, CM_R, dCM_R/dalpha, CD, dCD/dalpha, dCD/del."""
Thrust = Callable[[float, float], tuple[float, float, float]]
"""f(throttle, V) -> T, dT/dthrottle, dT/dV."""


@functools.lru_cache(maxsize=16)
def _table_evaluator(table: AeroTable) -> Callable[[float], tuple[float, ...]]:
    """CL, CM (and CD) of the table and their slopes at alpha; NaN outside the table, as :meth:`AeroTable.CL_at`.

    Remembered for the last few tables (an aircraft is trimmed many times in a row).
    """
    xs = [float(v) for v in table.alpha_rad]
    x0, xn, last = xs[0], xs[-1], len(xs) - 2
    names = ("CL", "CM", "CD") if table.has_CD else ("CL", "CM")
    rows = [[tuple(float(v) for v in row) for row in table.curve(name).coefficients] for name in names]  # type: ignore[arg-type]
    outside = (math.nan,) * (2 * len(names))

    def f(alpha: float) -> tuple[float, ...]:
        if not x0 <= alpha <= xn:
            return outside
        i = min(bisect.bisect_right(xs, alpha) - 1, last)
        s = alpha - xs[i]
        out: list[float] = []
        for r in rows:
            c0, c1, c2, c3 = r[i]
            out += (c0 + s * (c1 + s * (c2 + s * c3)), c1 + s * (2.0 * c2 + 3.0 * s * c3))
        return tuple(out)

    return f


def _statics(ac: Aircraft) -> Statics:
    """The static coefficients of :mod:`aerotool.core.aero` (3.13, 3.14, 3.30, 3.31, 4.9) with their derivatives."""
    a = ac.aero
    CL0, CLa, CLe, CM0, CMa, CMe = a.CL0, a.CL_alpha, a.CL_elevator, a.CM0, a.CM_alpha, a.CM_elevator
    CDm, kk, CLdm = a.CD_min, a.k, a.CL_at_CD_min
    table = a.table
    if table is None:
        def linear(alpha: float, el: float) -> tuple[float, float, float, float, float, float, float]:
            CL = CL0 + CLa * alpha + CLe * el
            d = CL - CLdm
            CD_CL = 2.0 * kk * d
            return CL, CLa, CM0 + CMa * alpha + CMe * el, CMa, CDm + kk * (d * d), CD_CL * CLa, CD_CL * CLe

        return linear
    at = _table_evaluator(table)
    if table.has_CD:
        def tabulated(alpha: float, el: float) -> tuple[float, float, float, float, float, float, float]:
            CLt, CLt_a, CMt, CMt_a, CDt, CDt_a = at(alpha)
            return CLt + CLe * el, CLt_a, CMt + CMe * el, CMt_a, CDt, CDt_a, 0.0

        return tabulated

    def polar(alpha: float, el: float) -> tuple[float, float, float, float, float, float, float]:
        CLt, CLt_a, CMt, CMt_a = at(alpha)
        CL = CLt + CLe * el
        d = CL - CLdm
        return CL, CLt_a, CMt + CMe * el, CMt_a, CDm + kk * (d * d), 2.0 * kk * d * CLt_a, 2.0 * kk * d * CLe

    return polar


def _thrust(p: Propulsion) -> Thrust:
    """The thrust of :meth:`Propulsion.thrust_lb` and its derivatives."""
    if p.model == "power":
        k_power = p.efficiency * FT_LB_S_PER_HP

        def power(th: float, V: float) -> tuple[float, float, float]:
            T = k_power * th / V
            return T, k_power / V, -T / V

        return power
    T0, TV = p.static_thrust_lb, p.thrust_slope_lb_s_ft

    def thrust(th: float, V: float) -> tuple[float, float, float]:
        base = T0 + TV * V
        return th * base, base, th * TV

    return thrust


def coefficients(ac: Aircraft, alpha_rad: float, elevator_rad: float) -> tuple[float, float]:
    """Static CL and CD (:func:`aerotool.core.aero.lift_coefficient`, ``drag_coefficient``) in floats."""
    CL, _, _, _, CD, _, _ = _statics(ac)(alpha_rad, elevator_rad)
    return CL, CD


def thrust_lb(ac: Aircraft, throttle: float, V_ft_s: float) -> float:
    """:meth:`Propulsion.thrust_lb` in floats."""
    return _thrust(ac.propulsion)(throttle, V_ft_s)[0]


Full = Callable[[float, float, float, float, float], tuple[Vector, tuple[float, ...]]]
"""f(alpha, V, gamma, el, th) -> the equations and their 15 partial derivatives (3 rows of 5)."""


def _full_equations(ac: Aircraft, spec: TrimSpec, rho: float, x: float) -> Full:
    """(4.17) at (alpha, V, gamma, el, th), as :func:`aerotool.core.dynamics.trim_residuals`, with every derivative.

    Rows: along the path, normal to it (lb), moment about the cm (lb*ft); columns alpha, V,
    gamma, elevator, throttle. A pull-up adds the q terms of (4.7, 4.8), q = (n - 1) g / V.
    """
    statics, thrust, moment = _statics(ac), _thrust(ac.propulsion), _transfer(ac, spec.exact_moment, x)
    a = ac.aero
    W, S, c = ac.weight_lb, ac.wing_area_ft2, ac.chord_ft
    eps, e_T = ac.propulsion.thrust_angle_rad, ac.propulsion.thrust_moment_arm_ft
    n = spec.load_factor
    half_rho, rho_S, W_n1, n1g = 0.5 * rho, rho * S, W * (n - 1.0), (n - 1.0) * ac.gravity_ft_s2
    CLad, CLq, CMad, CMq = a.CL_alphadot, a.CL_q, a.CM_alphadot, a.CM_q
    pull = n != 1.0
    sin, cos = math.sin, math.cos

    def f(alpha: float, V: float, gamma: float, el: float, th: float) -> tuple[Vector, tuple[float, ...]]:
        T, T_t, T_V = thrust(th, V)
        CL, CL_a, CM_R, CM_a, CD, CD_a, CD_e = statics(alpha, el)
        CL_V = CM_V = 0.0
        if pull:
            rate = c / (2.0 * V)
            lift_q, moment_q = rate * (CLad * 0.0 + CLq * (n1g / V)), rate * (CMad * 0.0 + CMq * (n1g / V))
            CL, CM_R, CL_V, CM_V = CL + lift_q, CM_R + moment_q, -2.0 * lift_q / V, -2.0 * moment_q / V
        CM, CMd_a, CMd_V, CMd_e = moment(alpha, CL, CL_a, CL_V, CM_R, CM_a, CM_V, CD, CD_a, CD_e)
        qS = half_rho * (V * V) * S
        qS_V, qSc = rho_S * V, qS * c
        s_t, c_t, s_g, c_g = sin(alpha - eps), cos(alpha - eps), sin(gamma), cos(gamma)
        r = (-(qS * CD) - W * s_g + T * c_t, qS * CL - W * c_g + T * s_t - W_n1, qSc * CM + e_T * T)
        return r, (-qS * CD_a - T * s_t, -qS_V * CD + T_V * c_t, -W * c_g, -qS * CD_e, T_t * c_t,
                   qS * CL_a + T * c_t, qS_V * CL + qS * CL_V + T_V * s_t, W * s_g, qS * a.CL_elevator, T_t * s_t,
                   qSc * CMd_a, qS_V * c * CM + qSc * CMd_V + e_T * T_V, 0.0, qSc * CMd_e, e_T * T_t)

    return f


Transfer = Callable[[float, float, float, float, float, float, float, float, float, float],
                    tuple[float, float, float, float]]
"""f(alpha, CL, CL_a, CL_V, CM_R, CM_R_a, CM_R_V, CD, CD_a, CD_e) -> CM about the cm and dCM/d(alpha, V, el)."""


def _transfer(ac: Aircraft, exact: bool, x: float) -> Transfer:
    """The moment transfer of :func:`aerotool.core.aero.transfer_moment` (3.20, or 3.17 exact) with derivatives."""
    z, CLe, CMe = ac.z_cm, ac.aero.CL_elevator, ac.aero.CM_elevator

    def approximate(alpha: float, CL: float, CL_a: float, CL_V: float, CM_R: float, CM_a: float, CM_V: float,
                    CD: float, CD_a: float, CD_e: float) -> tuple[float, float, float, float]:
        return CM_R - CL * x, CM_a - CL_a * x, CM_V - CL_V * x, CMe - CLe * x

    if not exact:
        return approximate
    sin, cos = math.sin, math.cos

    def exact_transfer(alpha: float, CL: float, CL_a: float, CL_V: float, CM_R: float, CM_a: float, CM_V: float,
                       CD: float, CD_a: float, CD_e: float) -> tuple[float, float, float, float]:
        sa, ca = sin(alpha), cos(alpha)
        CX, CZ = CL * sa - CD * ca, -CL * ca - CD * sa
        CX_a = CL_a * sa + CL * ca - CD_a * ca + CD * sa
        CZ_a = -CL_a * ca + CL * sa - CD_a * sa - CD * ca
        return (CM_R + CZ * x - CX * z, CM_a + CZ_a * x - CX_a * z, CM_V - CL_V * ca * x - CL_V * sa * z,
                CMe + (-CLe * ca - CD_e * sa) * x - (CLe * sa - CD_e * ca) * z)

    return exact_transfer


def equations(ac: Aircraft, spec: TrimSpec, rho: float, x_cm: float) -> Equations:
    """The equations (4.17) in the spec's unknowns (alpha, u1, u2) with their Jacobian, in floats.

    Arithmetic faults (a speed of 0, an overflow, the sine of infinity) give NaN, as the
    array code's IEEE arithmetic would: such a point is refused.
    """
    full = _full_equations(ac, spec, rho, x_cm)
    fixed = [spec.fixed.get(name, math.nan) for name in VARIABLES]
    i1, i2 = (VARIABLES.index(name) for name in spec.unknowns)
    columns = (0, 1 + i1, 1 + i2)
    pick = tuple(5 * row + col for row in range(3) for col in columns)

    def f(alpha: float, u1: float, u2: float) -> tuple[Vector, Matrix]:
        v = fixed.copy()
        v[i1], v[i2] = u1, u2
        try:
            r, d = full(alpha, v[0], v[1], v[2], v[3])
        except (ArithmeticError, ValueError):
            return _NAN3, _NAN9
        return r, tuple(d[k] for k in pick)  # type: ignore[return-value]

    return f


# --- the damped Newton iteration of trim_newton.newton_rows, one row ---------------------------------------------

Valid = Callable[[float, float, float], bool]
"""Whether (alpha, u1, u2) lies in the searched domain (:func:`aerotool.core.trim_domain.in_domain`)."""


@functools.lru_cache(maxsize=64)
def domain(unknowns: tuple[str, str], physical: bool = True) -> Valid:
    """:func:`aerotool.core.trim_domain.in_domain` for one point (open bounds, throttle >= -tolerance if physical)."""
    a_lo, a_hi = ALPHA_DOMAIN_RAD
    bounds = {"V": SPEED_DOMAIN_FT_S, "gamma": (-GAMMA_DOMAIN_RAD, GAMMA_DOMAIN_RAD), "elevator": ELEVATOR_DOMAIN_RAD,
              "throttle": (-THROTTLE_TOL if physical else -math.inf, math.inf)}
    (lo1, hi1), (lo2, hi2) = (bounds[name] for name in unknowns)
    closed1, closed2 = (name == "throttle" for name in unknowns)  # throttle >= -tol: a closed bound

    def valid(alpha: float, u1: float, u2: float) -> bool:
        return (a_lo < alpha < a_hi and (lo1 <= u1 if closed1 else lo1 < u1) and u1 < hi1
                and (lo2 <= u2 if closed2 else lo2 < u2) and u2 < hi2)

    return valid


def _norm(r: Vector, scale: Vector) -> float:
    """The scaled residual norm (as numpy's, overflowing to inf)."""
    a, b, c = r[0] / scale[0], r[1] / scale[1], r[2] / scale[2]
    return math.sqrt(a * a + b * b + c * c)


def _newton_step(J: Matrix, r: Vector, scale: Vector) -> tuple[Vector, bool]:
    """-J^-1 r and whether J counted as singular (then the step is -r, as with the identity).

    Singular, as :func:`aerotool.core.trim_newton._safe_jacobian` has it: a scaled
    determinant (rows divided by `scale`) that is not finite (a J with an entry that is
    not) or below 1e-250 in size. Otherwise Gaussian elimination with partial pivoting;
    an exactly zero pivot gives a zero step, also singular.
    """
    s0, s1, s2 = scale
    a, b, c, d, e, f, g, h, i = J
    det = (a / s0) * ((e / s1) * (i / s2) - (f / s1) * (h / s2)) - (b / s0) * ((d / s1) * (i / s2) - (f / s1) * (
        g / s2)) + (c / s0) * ((d / s1) * (h / s2) - (e / s1) * (g / s2))
    if not abs(det) >= 1e-250:  # NaN or inf entries make it NaN or inf
        return (-r[0], -r[1], -r[2]), True
    if not math.isfinite(det):
        return (-r[0], -r[1], -r[2]), True
    rows = sorted(((a, b, c, -r[0]), (d, e, f, -r[1]), (g, h, i, -r[2])), key=lambda row: -abs(row[0]))
    (p0, p1, p2, p3), (q0, q1, q2, q3), (t0, t1, t2, t3) = rows
    if p0 == 0.0:
        return (0.0, 0.0, 0.0), True
    m, n = q0 / p0, t0 / p0
    q1, q2, q3 = q1 - m * p1, q2 - m * p2, q3 - m * p3
    t1, t2, t3 = t1 - n * p1, t2 - n * p2, t3 - n * p3
    if abs(t1) > abs(q1):
        q1, q2, q3, t1, t2, t3 = t1, t2, t3, q1, q2, q3
    if q1 == 0.0:
        return (0.0, 0.0, 0.0), True
    m = t1 / q1
    t2, t3 = t2 - m * q2, t3 - m * q3
    if t2 == 0.0:
        return (0.0, 0.0, 0.0), True
    z = t3 / t2
    y = (q3 - q2 * z) / q1
    return ((p3 - p1 * y - p2 * z) / p0, y, z), False


def newton(f: Equations, u0: Vector, scale: Vector, valid: Valid) -> tuple[Vector, Vector]:
    """Damped Newton from one start, with the rules of :func:`aerotool.core.trim_newton.newton_rows`.

    Each Newton step is halved (at most HALVINGS times) until the scaled residual norm
    decreases inside the domain; the iteration stops when converged (then POLISH_STEPS
    more steps, more while each halves the residual, or at the rounding floor), when no
    step is accepted, or at a singular Jacobian.

    Returns
    -------
    u, r : tuple of float
        The last iterate and its residuals (NaN residuals for a start that is not finite).
    """
    isfinite = math.isfinite
    if not (isfinite(u0[0]) and isfinite(u0[1]) and isfinite(u0[2])):
        return u0, _NAN3
    u = u0
    r, J = f(*u)
    s0, s1, s2 = scale
    tol0, tol1, tol2 = RESIDUAL_TOL * s0, RESIDUAL_TOL * s1, RESIDUAL_TOL * s2
    fl0, fl1, fl2 = min(ROUNDING_FLOOR * s0, 1e-10), min(ROUNDING_FLOOR * s1, 1e-10), min(ROUNDING_FLOOR * s2, 1e-10)
    polished = 0
    for _ in range(MAX_ITER):
        step, singular = _newton_step(J, r, scale)
        norm0 = nt = _norm(r, scale)
        lam, accepted = 1.0, False
        for _ in range(HALVINGS):
            trial = (u[0] + lam * step[0], u[1] + lam * step[1], u[2] + lam * step[2])
            if valid(*trial):
                rt, Jt = f(*trial)
                nt = _norm(rt, scale)
                if isfinite(nt) and nt <= norm0 * (1 - 1e-4 * lam):
                    u, r, J, accepted = trial, rt, Jt, True
                    break
            lam *= 0.5
        r0, r1, r2 = abs(r[0]), abs(r[1]), abs(r[2])
        polished += r0 <= tol0 and r1 <= tol1 and r2 <= tol2
        slow = not (accepted and nt <= POLISH_PROGRESS * norm0)  # (numpy: the norm of the kept residual)
        if (polished > POLISH_STEPS and (slow or polished > MAX_POLISH_STEPS)) or (
                r0 <= fl0 and r1 <= fl1 and r2 <= fl2) or not accepted or singular:
            break
    return u, r


# --- the choice among the roots, as trim_batch._collect ------------------------------------------------------------

def _preference(ac: Aircraft, spec: TrimSpec, u: Vector) -> float:
    """:func:`aerotool.core.trim_batch._preference` of one root: lower is what a pilot would fly."""
    lim = ac.limits
    v = dict(zip(("alpha", *spec.unknowns), u))
    v.update(spec.fixed)
    alpha, el, th = v["alpha"], v["elevator"], v["throttle"]
    a = ac.aero
    CL = (float(a.table.CL_at(alpha)) if a.table is not None else a.CL0 + a.CL_alpha * alpha) + a.CL_elevator * el
    warned = (CL < 0) + (abs(v["gamma"]) > STEEP_PATH_RAD) + (v["V"] > MACH_08_FT_S)
    penalty = (not lim.alpha_rad[0] <= alpha <= lim.alpha_rad[1]) + (
        not lim.elevator_rad[0] <= el <= lim.elevator_rad[1])
    if lim.throttle is not None:
        penalty += not lim.throttle[0] - THROTTLE_TOL <= th <= lim.throttle[1] + THROTTLE_TOL
    score = (penalty + warned) * 100.0 + alpha
    return math.inf if math.isnan(score) else score


def _distinct(found: list[tuple[Vector, Vector]], converged: list[bool]) -> list[tuple[Vector, Vector]]:
    """The distinct converged roots (u, r) by increasing alpha, near-duplicates of the one before dropped."""
    order = sorted(range(len(found)), key=lambda i: found[i][0][0] if converged[i] else math.inf)
    out: list[tuple[Vector, Vector]] = []
    previous: Vector | None = None
    for i in order:
        if not converged[i]:
            break
        u = found[i][0]
        if previous is None or max(abs(u[j] - previous[j]) / (abs(u[j]) + 1.0) for j in range(3)) > DISTINCT_RELATIVE:
            out.append(found[i])
        previous = u
    return out


def collect(ac: Aircraft, spec: TrimSpec, found: list[tuple[Vector, Vector]], scale: Vector, rho: float) -> OneTrim:
    """The preferred root, the other distinct roots and the closest approach, from each start's (u, r)."""
    inside, physical = domain(spec.unknowns, physical=False), domain(spec.unknowns)
    t0, t1, t2 = RESIDUAL_TOL * scale[0], RESIDUAL_TOL * scale[1], RESIDUAL_TOL * scale[2]
    converged, reverse, norms = [], [], []
    for u, r in found:
        root = abs(r[0]) <= t0 and abs(r[1]) <= t1 and abs(r[2]) <= t2 and inside(*u)
        ok = root and physical(*u)
        converged.append(ok)
        reverse.append(root and not ok)
        finite = math.isfinite(r[0]) and math.isfinite(r[1]) and math.isfinite(r[2])
        norms.append(0.0 if root and not ok else _norm(r, scale) if finite else math.inf)
    ranked = _distinct(found, converged)
    best = -1
    if ranked:
        scores = [_preference(ac, spec, u) for u, _ in ranked]
        best = scores.index(min(scores))
    closest = norms.index(min(norms))
    rest = [root for k, root in enumerate(ranked) if k != best]
    return OneTrim(chosen=ranked[best][0] if ranked else None, residual=ranked[best][1] if ranked else _NAN3,
                   others=tuple(u for u, _ in rest), others_residual=tuple(r for _, r in rest),
                   best_point=found[closest][0], best_residual=found[closest][1], reverse_thrust=any(reverse),
                   rho_slug_ft3=rho)


def solve_one(ac: Aircraft, spec: TrimSpec, h_ft: float = 0.0) -> OneTrim:
    """Every equilibrium of one condition (the aircraft's x_cm), as :func:`aerotool.core.trim_batch.solve_batch`.

    Parameters
    ----------
    ac : Aircraft
    spec : TrimSpec
    h_ft : float
        Height (ft) for the density.

    Returns
    -------
    OneTrim
        The row :func:`~aerotool.core.trim_batch.solve_batch` gives for this condition, in floats.
    """
    rho = float(ac.atmosphere.density(h_ft))
    with np.errstate(all="ignore"):
        u0 = starts(ac, spec, spec.fixed, rho, ac.x_cm)[0].tolist()
    w = max(ac.weight_lb, 1.0)
    scale = (w, w, ac.chord_ft * w)
    f, valid = equations(ac, spec, rho, ac.x_cm), domain(spec.unknowns, physical=False)
    found = [newton(f, (u[0], u[1], u[2]), scale, valid) for u in u0]
    return collect(ac, spec, found, scale, rho)

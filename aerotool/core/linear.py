"""Linear models about a trim: Jacobians, eigenvalues, modes, stability (notes chapter 5).

The nonlinear longitudinal equations (4.16 with 4.15) are linearized about an
equilibrium (4.17): with x the state deviation and u the control deviation,

    x' = A x + B u,   A = df/dx,   B = df/du   at the trim point (chapter 5),

for the states x = (V, alpha, theta, q) by default, optionally with h, in any order,
and the inputs u = (elevator, throttle). The range p is never a state of the linear
model: no equation depends on it, so its column of A is zero and it would only add a
zero eigenvalue (p' = V cos(gamma) is a pure integrator).

How the derivatives are computed
--------------------------------
A and B are complex-step derivatives of
:func:`aerotool.core.dynamics.state_derivative`: ``df/dx_j = Im f(x + i h e_j) / h``
with h = 1e-30. There is no subtraction, so the result is exact to rounding (relative
error ~1e-16), with no step-size study needed. The implicit alpha-dot terms of (4.7)
and (4.8) are handled because `state_derivative` solves the alpha equation for alpha'
exactly, and the complex step differentiates through that solution (alpha' and hence
CM_alphadot alpha' in q'). The one exception is the density gradient with height
(ISA atmosphere), which `state_derivative` supplies as a central difference of the real
density model over +-1e-3 ft (relative error ~1e-13).

Units are the internal ones (ft/s, rad, rad/s, ft; elevator in rad, throttle in hp for
the ``power`` model or 0..1 for ``thrust``). :func:`with_angles` rescales to degrees by
the similarity A_deg = D A D^-1, B_deg = D B E^-1 (D, E diagonal unit factors); the
eigenvalues do not change.

Modes
-----
Named as a flight-dynamics engineer names them (see :func:`identify_modes`): two
oscillatory pairs are the short period (higher frequency) and the phugoid (lower, notes
4.3.4); a lone pair, or a real root, is named from its eigenvector (speed-dominated
phugoid-like, or angle-of-attack-dominated short-period-like motion); a positive real
root is a divergence, the ``pitch divergence`` when the cg is behind the neutral point;
with h, the extra root is the height (density) mode.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from aerotool.core import aero as ae
from aerotool.core.aircraft import Aircraft
from aerotool.core.dynamics import STATE_NAMES, state_derivative
from aerotool.core.errors import InputError
from aerotool.core.trim import TrimResult, solve_batch, trim
from aerotool.core.trim_spec import TrimSpec

DEG = 180.0 / math.pi

LINEAR_STATES = ("V", "alpha", "theta", "q", "h")
"""States a linear model may have, in any order and subset (p never: nothing depends on it)."""
DEFAULT_STATES = ("V", "alpha", "theta", "q")
"""The default state vector of the linear model."""
INPUT_NAMES = ("elevator", "throttle")
"""The inputs of the linear model, in this order."""

STATE_UNITS_RAD = {"V": "ft/s", "alpha": "rad", "theta": "rad", "q": "rad/s", "h": "ft"}
STATE_UNITS_DEG = {"V": "ft/s", "alpha": "deg", "theta": "deg", "q": "deg/s", "h": "ft"}
_ANGLE_STATES = ("alpha", "theta", "q")

COMPLEX_STEP = 1e-30
"""The imaginary step of the complex-step derivatives."""
OSCILLATORY_TOL = 1e-10
"""A root with |Im| <= OSCILLATORY_TOL |lambda| is treated as real (a double real root)."""
NEUTRAL_TOL = 1e-9
"""A root with |Re| <= NEUTRAL_TOL * (largest |lambda|) is neutral (neither decays nor grows)."""


@dataclass(frozen=True)
class Mode:
    """One mode of motion: an oscillatory pair or a real root (notes chapter 5).

    Attributes
    ----------
    name : str
        ``short period``, ``phugoid``, ``pitch subsidence``, ``pitch divergence``,
        ``speed subsidence``, ``speed divergence``, ``height mode``, ... (see
        :func:`identify_modes`).
    kind : {"oscillatory", "real"}
    eigenvalue : complex
        The root, rad/s; for a pair the one with Im > 0.
    wn_rad_s : float
        Natural frequency |lambda|.
    zeta : float
        Damping ratio -Re(lambda)/|lambda| (+1 a decaying real root, -1 a growing one;
        NaN for a zero root).
    period_s : float
        Damped period 2 pi / Im(lambda), oscillatory modes only (NaN for real roots).
    time_constant_s : float
        1/|Re(lambda)|: the e-folding time of the root or of the pair's envelope (NaN if 0).
    t_half_s, t_double_s : float
        Time to half amplitude ln 2 / -Re (decaying modes) or to double amplitude
        ln 2 / Re (growing modes); NaN otherwise.
    stability : {"stable", "unstable", "neutral"}
    """

    name: str
    kind: str
    eigenvalue: complex
    wn_rad_s: float
    zeta: float
    period_s: float
    time_constant_s: float
    t_half_s: float
    t_double_s: float
    stability: str


@dataclass(frozen=True)
class LinearModel:
    """The linear model x' = A x + B u about a trim (notes chapter 5).

    Attributes
    ----------
    aircraft : str
    trim : TrimResult
        The equilibrium linearized about (internal units).
    states : tuple of str
        State names, the order of the rows/columns of A.
    state_units : tuple of str
    inputs : tuple of str
        ``("elevator", "throttle")``: the columns of B.
    input_units : tuple of str
        Elevator rad (or deg), throttle hp (``power`` model) or ``fraction`` (0..1).
    angles : {"rad", "deg"}
        Unit of alpha, theta (q in it per second) and of the elevator in A and B.
    A : ndarray, shape (n, n)
        A[i, j] = d(x_i')/d(x_j), in (unit of x_i)/s per (unit of x_j).
    B : ndarray, shape (n, 2)
        B[i, k] = d(x_i')/d(u_k).
    eigenvalues : ndarray of complex, shape (n,)
        Eigenvalues of A (rad/s, the same in every unit system), ordered as the modes.
    modes : tuple of Mode
        Fastest first; an oscillatory pair is one mode.
    max_real_rad_s : float
        Largest real part of the eigenvalues.
    stability : {"stable", "unstable", "neutral"}
        Unstable if any mode grows; neutral if none grows but one neither decays nor grows
        (the height mode in constant density).
    method : str
        How A and B were obtained.
    """

    aircraft: str
    trim: TrimResult
    states: tuple[str, ...]
    state_units: tuple[str, ...]
    inputs: tuple[str, ...]
    input_units: tuple[str, ...]
    angles: str
    A: NDArray[np.float64]
    B: NDArray[np.float64]
    eigenvalues: NDArray[np.complex128]
    modes: tuple[Mode, ...]
    max_real_rad_s: float
    stability: str
    method: str = "complex step (exact to rounding)"


def check_states(states: Sequence[str]) -> tuple[str, ...]:
    """Validate a state list: any subset, in any order, of V, alpha, theta, q, h.

    Raises
    ------
    InputError
        Empty, unknown or repeated names, or p (range: nothing depends on it).
    """
    names = tuple(s.strip() for s in states)
    if not names or any(not s for s in names):
        raise InputError("--states: expected a comma-separated list from V, alpha, theta, q, h, "
                         f"such as V,alpha,theta,q; got {','.join(states)!r}")
    for s in names:
        if s == "p":
            raise InputError("--states: p (range) is not a state of the linear model: no equation depends on "
                             "it, so it would only add a zero eigenvalue; use any of V, alpha, theta, q, h")
        if s not in LINEAR_STATES:
            raise InputError(f"--states: unknown state {s!r}; expected names from V, alpha, theta, q, h")
    repeated = sorted({s for s in names if names.count(s) > 1})
    if repeated:
        raise InputError(f"--states: {', '.join(repeated)} given more than once")
    return names


def jacobians(
    ac: Aircraft,
    state: ArrayLike,
    elevator_rad: ArrayLike,
    throttle: ArrayLike,
    exact_moment: bool = False,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Full Jacobians of :func:`state_derivative` by complex step, batched.

    Parameters
    ----------
    ac : Aircraft
    state : array_like, shape (..., 6)
        V, alpha, theta, q, p, h (internal units), any leading axes.
    elevator_rad, throttle : array_like, shape (...)
        Controls, one per leading index.
    exact_moment : bool
        Exact moment transfer (3.17) instead of (4.6).

    Returns
    -------
    A : ndarray, shape (..., 6, 6)
        d f_i / d x_j over all six states (the p column is zero).
    B : ndarray, shape (..., 6, 2)
        d f_i / d elevator, d f_i / d throttle.

    Notes
    -----
    One call of `state_derivative` on a stack of 6 + 2 perturbed points per condition:
    rows 0..5 perturb the states by i h, rows 6 and 7 the elevator and the throttle.
    """
    x = np.asarray(state, dtype=float)
    lead = x.shape[:-1]
    h = COMPLEX_STEP
    el = np.broadcast_to(np.asarray(elevator_rad, dtype=float), lead)[..., None]
    th = np.broadcast_to(np.asarray(throttle, dtype=float), lead)[..., None]
    pert = np.zeros((8, 6), dtype=complex)
    pert[np.arange(6), np.arange(6)] = 1j * h
    xs = x[..., None, :] + pert  # (..., 8, 6)
    du = np.zeros((8, 2), dtype=complex)
    du[6, 0] = du[7, 1] = 1j * h
    f = state_derivative(ac, xs, el + du[:, 0], th + du[:, 1], exact_moment)  # (..., 8, 6)
    d = np.asarray(f).imag / h
    A = np.swapaxes(d[..., :6, :], -1, -2)
    B = np.swapaxes(d[..., 6:, :], -1, -2)
    return A, B


def _trim_state(result: TrimResult) -> NDArray[np.float64]:
    p = result.solution
    return np.array([p.V_ft_s, p.alpha_rad, p.theta_rad, 0.0, 0.0, result.h_ft])


def _index(states: Sequence[str]) -> NDArray[np.intp]:
    return np.array([STATE_NAMES.index(s) for s in states], dtype=np.intp)


def _mode(name: str, lam: complex, scale: float) -> Mode:
    re, im = float(lam.real), abs(float(lam.imag))
    wn = math.hypot(re, im)
    neutral = abs(re) <= NEUTRAL_TOL * scale
    oscillatory = im > 0.0
    nan = math.nan
    return Mode(
        name=name,
        kind="oscillatory" if oscillatory else "real",
        eigenvalue=complex(re, im),
        wn_rad_s=wn,
        zeta=-re / wn if wn > 0 and not (neutral and not oscillatory) else (0.0 if oscillatory else nan),
        period_s=2.0 * math.pi / im if oscillatory else nan,
        time_constant_s=nan if neutral else 1.0 / abs(re),
        t_half_s=math.log(2.0) / -re if re < 0 and not neutral else nan,
        t_double_s=math.log(2.0) / re if re > 0 and not neutral else nan,
        stability="neutral" if neutral else ("stable" if re < 0 else "unstable"),
    )


def _unique_names(names: list[str], order_key: list[float]) -> list[str]:
    """Repeated names get ``(fast)``/``(slow)`` (two) or ``1, 2, ...`` (more), fastest first."""
    out = list(names)
    for name in set(names):
        idx = [i for i, n in enumerate(names) if n == name]
        if len(idx) < 2:
            continue
        idx.sort(key=lambda i: -order_key[i])
        tags = ["(fast)", "(slow)"] if len(idx) == 2 else [str(k + 1) for k in range(len(idx))]
        for i, tag in zip(idx, tags):
            out[i] = f"{name} {tag}"
    return out


def _height_root(A: NDArray, w: NDArray, states: Sequence[str]) -> int | None:
    """Index in `w` of the height mode: the root of A not matched by a root of A without h.

    With h as a state the density gradient couples h weakly to the rest (and not at all
    with constant density, where the extra root is exactly the zero of the h column). The
    roots of the model without h are matched greedily to the nearest roots of the full
    model; the one left over is the height mode, if it is real.
    """
    if "h" not in states:
        return None
    k = list(states).index("h")
    if len(states) == 1:
        return 0
    keep = [i for i in range(len(states)) if i != k]
    wr = np.linalg.eigvals(A[np.ix_(keep, keep)])
    dist = np.abs(w[:, None] - wr[None, :])
    free_w, free_r = set(range(w.size)), set(range(wr.size))
    while free_r:
        i, j = min(((i, j) for i in free_w for j in free_r), key=lambda ij: dist[ij])
        free_w.discard(i)
        free_r.discard(j)
    left = free_w.pop()
    scale = max(float(np.abs(w).max()), 1e-300)
    return left if abs(w[left].imag) <= OSCILLATORY_TOL * scale else None


def identify_modes(
    A: NDArray[np.float64], states: Sequence[str], V_ft_s: float, statically_unstable: bool = False
) -> tuple[NDArray[np.complex128], tuple[Mode, ...]]:
    """Eigenvalues of A grouped into named modes (A in internal units: rad, ft/s).

    Parameters
    ----------
    A : ndarray, shape (n, n)
        The state matrix in internal units (the eigenvector test below compares a speed
        change as a fraction of `V_ft_s` with an angle-of-attack change in radians).
    states : sequence of str
        Names of the states of A.
    V_ft_s : float
        Trim speed.
    statically_unstable : bool
        The cg is behind the neutral point (negative static margin): the largest positive
        real root is then the ``pitch divergence``, whatever its eigenvector.

    Returns
    -------
    eigenvalues : ndarray of complex, shape (n,)
        Ordered as the modes (a pair as +Im then -Im).
    modes : tuple of Mode
        Fastest (largest |lambda|) first, the height mode last.

    Notes
    -----
    The rules, in order:

    1. With h, the root that the model without h does not have is the ``height mode``
       (the altitude/density mode: a slow real root, or exactly 0 in constant density).
    2. Two oscillatory pairs: the higher-frequency one is the ``short period``, the lower
       the ``phugoid`` (the classic longitudinal pair; the phugoid is the nearly constant
       alpha speed-height exchange of notes 4.3.4).
    3. Otherwise each pair or real root is named from its eigenvector v: speed-dominated
       if |v_V|/V_trim > |v_alpha| (phugoid-like motion at nearly constant alpha), else
       alpha-dominated (short-period-like). A lone pair is then the ``phugoid`` or the
       ``short period``; a real root is a ``speed ...`` or ``pitch ...`` ``subsidence``
       (decaying) or ``divergence`` (growing).
    4. A statically unstable aircraft (cg behind the neutral point) has a positive real
       root because it lacks pitch stiffness: det A changes sign with M_alpha (see
       :func:`stability_sweep`). Its largest positive real root is named the ``pitch
       divergence`` even where its eigenvector is mostly speed and attitude (just behind
       the neutral point, or on the transport). A divergent real root of a statically
       stable aircraft keeps the name of rule 3 (the transport's ``speed divergence``
       between its neutral point and its dynamic boundary).

    Without V or alpha among the states the names are ``oscillatory mode`` and
    ``real root``. Repeated names get ``(fast)``/``(slow)``.
    """
    states = list(states)
    w, v = np.linalg.eig(A)
    n = w.size
    scale = max(float(np.abs(w).max()), 1e-300)
    used = np.zeros(n, dtype=bool)
    height = _height_root(A, w, states)
    entries: list[tuple[str, complex, int | None]] = []  # name, eigenvalue, index of the conjugate
    if height is not None:
        used[height] = True
    # group pairs
    pairs, reals = [], []
    for i in range(n):
        if used[i]:
            continue
        if w[i].imag > OSCILLATORY_TOL * abs(w[i]):
            j = int(np.argmin(np.where(used, np.inf, np.abs(w - np.conj(w[i])))))
            used[i] = used[j] = True
            pairs.append((i, j))
        elif w[i].imag >= -OSCILLATORY_TOL * abs(w[i]):
            used[i] = True
            reals.append(i)
    # left-overs are -Im halves already consumed; nothing else remains
    iV = states.index("V") if "V" in states else None
    ia = states.index("alpha") if "alpha" in states else None

    def speed_dominated(i: int) -> bool | None:
        if iV is None or ia is None:
            return None
        return bool(abs(v[iV, i]) / V_ft_s > abs(v[ia, i]))

    names: list[str] = []
    keys: list[float] = []
    lams: list[complex] = []
    conj: list[int | None] = []
    if len(pairs) == 2:
        pairs.sort(key=lambda ij: -abs(w[ij[0]]))
        for (i, j), name in zip(pairs, ("short period", "phugoid")):
            names.append(name)
            lams.append(complex(w[i]))
            conj.append(j)
            keys.append(abs(w[i]))
    else:
        for i, j in pairs:
            s = speed_dominated(i)
            names.append("oscillatory mode" if s is None else ("phugoid" if s else "short period"))
            lams.append(complex(w[i]))
            conj.append(j)
            keys.append(abs(w[i]))
    for i in reals:
        s = speed_dominated(i)
        re = float(w[i].real)
        what = "subsidence" if re < -NEUTRAL_TOL * scale else ("divergence" if re > NEUTRAL_TOL * scale else "neutral")
        names.append("real root" if s is None else f"{'speed' if s else 'pitch'} {what}")
        lams.append(complex(re, 0.0))
        conj.append(None)
        keys.append(abs(w[i]))
    if statically_unstable:
        growing = [k for k in range(len(pairs), len(names)) if lams[k].real > NEUTRAL_TOL * scale]
        if growing:
            names[max(growing, key=lambda k: lams[k].real)] = "pitch divergence"
    names = _unique_names(names, keys)
    order = sorted(range(len(names)), key=lambda k: -keys[k])
    for k in order:
        entries.append((names[k], lams[k], conj[k]))
    if height is not None:
        entries.append(("height mode", complex(float(w[height].real), 0.0), None))
    eig: list[complex] = []
    modes: list[Mode] = []
    for name, lam, c in entries:
        modes.append(_mode(name, lam, scale))
        if c is None:
            eig.append(lam)
        else:
            eig += [complex(lam.real, abs(lam.imag)), complex(lam.real, -abs(lam.imag))]
    return np.array(eig, dtype=complex), tuple(modes)


def _stability(modes: Sequence[Mode]) -> str:
    kinds = {m.stability for m in modes}
    return "unstable" if "unstable" in kinds else ("neutral" if "neutral" in kinds else "stable")


def linearize_trim(result: TrimResult, ac: Aircraft, states: Sequence[str] = DEFAULT_STATES) -> LinearModel:
    """The linear model about an already solved trim `result` of `ac`.

    Parameters
    ----------
    result : TrimResult
        From :func:`aerotool.core.trim.trim` on the same aircraft.
    ac : Aircraft
    states : sequence of str
        Subset of V, alpha, theta, q, h in the order wanted. States left out are held at
        their trim values (their rows and columns are dropped).
    """
    names = check_states(states)
    p = result.solution
    A6, B6 = jacobians(ac, _trim_state(result), p.elevator_rad, p.throttle, result.spec.exact_moment)
    idx = _index(names)
    A = np.ascontiguousarray(A6[np.ix_(idx, idx)])
    B = np.ascontiguousarray(B6[idx, :])
    eig, modes = identify_modes(A, names, p.V_ft_s, statically_unstable=result.static_margin < 0)
    return LinearModel(
        aircraft=result.aircraft,
        trim=result,
        states=names,
        state_units=tuple(STATE_UNITS_RAD[s] for s in names),
        inputs=INPUT_NAMES,
        input_units=("rad", ac.propulsion.throttle_unit),
        angles="rad",
        A=A,
        B=B,
        eigenvalues=eig,
        modes=modes,
        max_real_rad_s=float(eig.real.max()),
        stability=_stability(modes),
    )


def linearize(ac: Aircraft, spec: TrimSpec, h_ft: float = 0.0, states: Sequence[str] = DEFAULT_STATES,
              angles: str = "rad") -> LinearModel:
    """Trim `ac` as `spec` says, then linearize about that equilibrium (notes chapter 5).

    Parameters
    ----------
    ac : Aircraft
    spec : TrimSpec
        The trim (two fixed of V, gamma, elevator, throttle; 4.17).
    h_ft : float
        Height of the trim (ft): the density, and the trim value of h.
    states : sequence of str
        Any subset, in any order, of V, alpha, theta, q, h (default V, alpha, theta, q).
    angles : {"rad", "deg"}
        Units of the angles in A and B (:func:`with_angles`).

    Raises
    ------
    InputError
        Bad state names or angle unit.
    NoSolutionError
        No trim (from :func:`aerotool.core.trim.trim`).
    """
    names = check_states(states)
    if angles not in ("rad", "deg"):
        raise InputError(f"--angles: expected rad or deg, got {angles!r}")
    model = linearize_trim(trim(ac, spec, h_ft), ac, names)
    return with_angles(model, angles)


def angle_scaling(states: Sequence[str], angles: str) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Diagonals of D (states) and E (inputs): x_out = D x_rad, u_out = E u_rad."""
    f = DEG if angles == "deg" else 1.0
    d = np.array([f if s in _ANGLE_STATES else 1.0 for s in states])
    e = np.array([f, 1.0])
    return d, e


def with_angles(model: LinearModel, angles: str) -> LinearModel:
    """The same model with angles (alpha, theta, q, elevator) in `angles` ("rad" or "deg").

    A_out = D A D^-1 and B_out = D B E^-1 with D = diag(180/pi for alpha, theta and q,
    1 for V and h) and E = diag(180/pi, 1) for (elevator, throttle), relative to radians.
    A similarity: the eigenvalues (rad/s) and the modes are unchanged.
    """
    if angles not in ("rad", "deg"):
        raise InputError(f"--angles: expected rad or deg, got {angles!r}")
    if angles == model.angles:
        return model
    d_old, e_old = angle_scaling(model.states, model.angles)
    d_new, e_new = angle_scaling(model.states, angles)
    d, e = d_new / d_old, e_new / e_old
    units = STATE_UNITS_DEG if angles == "deg" else STATE_UNITS_RAD
    return replace(
        model,
        A=d[:, None] * model.A / d[None, :],
        B=d[:, None] * model.B / e[None, :],
        angles=angles,
        state_units=tuple(units[s] for s in model.states),
        input_units=(angles, model.input_units[1]),
    )


# ----------------------------------------------------------------------------------------
# Stability over mass-centre positions (exercise 19 (b))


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
    stable_side: str
    crossing: str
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
        The trim re-solved at every x_cm.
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


def _batch_eigenvalues(ac: Aircraft, spec: TrimSpec, x_cm: NDArray, h_ft: float,
                       ) -> tuple[NDArray, NDArray, dict[str, NDArray]]:
    """Trim at every x_cm (one batched solve), linearize, eigenvalues of all at once.

    Returns eigenvalues (n, 4) sorted by decreasing real part (NaN rows where no trim),
    the trimmed mask and the trim columns.
    """
    b = solve_batch(ac, spec, x_cm=x_cm, h_ft=h_ft)
    ok = np.asarray(b.n_solutions) > 0
    n = x_cm.size
    theta = b.alpha_rad + b.gamma_rad
    x0 = np.stack([b.V_ft_s, b.alpha_rad, theta, np.zeros(n), np.zeros(n), np.full(n, h_ft)], axis=-1)
    idx = _index(DEFAULT_STATES)
    A = np.full((n, 4, 4), np.nan)
    # state_derivative takes the mass centre from the aircraft, so the Jacobians are one
    # call per point (8 perturbed states each); trim and eigenvalues are batched.
    for i in np.nonzero(ok)[0]:
        Ai, _ = jacobians(ac.with_cm(float(x_cm[i])), x0[i], b.elevator_rad[i], b.throttle[i], spec.exact_moment)
        A[i] = Ai[np.ix_(idx, idx)]
    eig = np.full((n, 4), np.nan + 0j)
    if ok.any():
        w = np.linalg.eigvals(A[ok])
        eig[ok] = -np.sort_complex(-w)  # decreasing real part
    cols = {"V": b.V_ft_s, "alpha": b.alpha_rad, "elevator": b.elevator_rad, "throttle": b.throttle}
    return eig, ok, cols


def stability_sweep(
    ac: Aircraft,
    spec: TrimSpec,
    x_cm: ArrayLike,
    h_ft: float = 0.0,
    xtol: float = 1e-9,
    max_iter: int = 60,
) -> StabilitySweep:
    """Static margin, eigenvalues and dynamic stability at each x_cm, and the boundary.

    At every mass-centre position the trim `spec` is solved (one batched solve), the
    4-state model (V, alpha, theta, q) is linearized about it and the eigenvalues of all
    points are computed at once (stacked ``np.linalg.eigvals``). Wherever the largest
    real part changes sign between neighbouring points, the crossing is located by
    bisection (all brackets together), re-trimming at each midpoint.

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

    Returns
    -------
    StabilitySweep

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
    xs = np.atleast_1d(np.asarray(x_cm, dtype=float))
    if xs.ndim != 1 or xs.size == 0 or not np.isfinite(xs).all():
        raise InputError("--x-cm: expected one or more finite mass-centre positions")
    eig, ok, cols = _batch_eigenvalues(ac, spec, xs, h_ft)
    max_re = np.where(ok, eig[:, 0].real, np.nan)
    order = np.argsort(-xs, kind="stable")  # forward to aft
    xo, ro, oko = xs[order], max_re[order], ok[order]
    # brackets: neighbouring trimmed points with max Re < 0 on one side and >= 0 on the other
    pair = oko[:-1] & oko[1:] & ((ro[:-1] < 0) != (ro[1:] < 0)) & (xo[:-1] != xo[1:])
    k = np.nonzero(pair)[0]
    fwd, aft = xo[k].copy(), xo[k + 1].copy()
    fwd_stable = ro[k] < 0
    active = np.ones(k.size, dtype=bool)
    converged = np.ones(k.size, dtype=bool)
    for _ in range(max_iter):
        active &= (fwd - aft) > xtol
        if not active.any():
            break
        i = np.nonzero(active)[0]
        mid = 0.5 * (fwd[i] + aft[i])
        e_mid, ok_mid, _ = _batch_eigenvalues(ac, spec, mid, h_ft)
        failed = ~ok_mid
        converged[i[failed]] = False
        active[i[failed]] = False
        good = ~failed
        stable_mid = e_mid[:, 0].real < 0
        to_fwd = good & (stable_mid == fwd_stable[i])  # the crossing is aft of mid
        fwd[i[to_fwd]] = mid[to_fwd]
        aft[i[good & ~to_fwd]] = mid[good & ~to_fwd]
    boundaries = []
    if k.size:
        xb = 0.5 * (fwd + aft)
        e_b, ok_b, _ = _batch_eigenvalues(ac, spec, xb, h_ft)
        for j in range(k.size):
            lead = e_b[j, 0] if ok_b[j] else complex(np.nan, np.nan)
            freq = abs(float(lead.imag))
            oscillatory = freq > OSCILLATORY_TOL * max(abs(lead), 1e-300)
            boundaries.append(StabilityBoundary(
                x_cm=float(xb[j]), bracket=(float(aft[j]), float(fwd[j])),
                stable_side="forward" if fwd_stable[j] else "aft",
                crossing="oscillatory" if oscillatory else "real",
                frequency_rad_s=freq if oscillatory else 0.0,
                converged=bool(converged[j]),
            ))
    forward_stable = [b.x_cm for b in boundaries if b.stable_side == "forward"]
    return StabilitySweep(
        aircraft=ac.name, spec=spec, h_ft=h_ft, states=DEFAULT_STATES,
        x_np=float(ae.neutral_point(ac.aero)), x_cm=xs, trimmed=ok,
        static_margin=np.asarray(ae.static_margin(ac.aero, xs), dtype=float),
        V_ft_s=np.where(ok, cols["V"], np.nan), alpha_rad=np.where(ok, cols["alpha"], np.nan),
        elevator_rad=np.where(ok, cols["elevator"], np.nan), throttle=np.where(ok, cols["throttle"], np.nan),
        eigenvalues=eig, max_real_rad_s=max_re, stable=ok & (np.nan_to_num(max_re, nan=1.0) < 0),
        boundaries=tuple(boundaries), boundary_x_cm=max(forward_stable) if forward_stable else math.nan,
    )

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
The eigenvalues are grouped and named in :mod:`aerotool.core.modes` (short period,
phugoid, divergences, the height mode); the stability over mass-centre positions is in
:mod:`aerotool.core.stability_sweep`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from aerotool.core.aircraft import Aircraft
from aerotool.core.constants import DEG_PER_RAD
from aerotool.core.dynamics import STATE_NAMES, state_derivative
from aerotool.core.errors import ParameterError
from aerotool.core.modes import Mode, Stability, identify_modes, overall_stability
from aerotool.core.trim import TrimPoint, TrimResult, trim
from aerotool.core.trim_spec import TrimSpec

AngleUnit = Literal["rad", "deg"]
"""The unit of alpha, theta, q (per second) and the elevator in A and B."""

LINEAR_STATES = ("V", "alpha", "theta", "q", "h")
"""States a linear model may have, in any order and subset (p never: nothing depends on it)."""
DEFAULT_STATES = ("V", "alpha", "theta", "q")
"""The default state vector of the linear model."""
INPUT_NAMES = ("elevator", "throttle")
"""The inputs of the linear model, in this order."""
GUST_INPUTS = ("u_gust", "w_gust", "u_gust_rate", "w_gust_rate")
"""The gust inputs a model may add after the controls: a uniform headwind (+ against the flight) and updraft (+ up),
ft/s, and their rates, ft/s^2 (see :func:`gust_columns`)."""
GUST_UNITS = ("ft/s", "ft/s", "ft/s^2", "ft/s^2")

STATE_UNITS_RAD = {"V": "ft/s", "alpha": "rad", "theta": "rad", "q": "rad/s", "h": "ft"}
STATE_UNITS_DEG = {"V": "ft/s", "alpha": "deg", "theta": "deg", "q": "deg/s", "h": "ft"}
_ANGLE_STATES = ("alpha", "theta", "q")

COMPLEX_STEP = 1e-30
"""The imaginary step of the complex-step derivatives."""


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
        ``("elevator", "throttle")``: the columns of B; with gust inputs also
        ``("u_gust", "w_gust", "u_gust_rate", "w_gust_rate")`` (:func:`gust_columns`).
    input_units : tuple of str
        Elevator rad (or deg), throttle hp (``power`` model) or ``fraction`` (0..1), gusts ft/s,
        gust rates ft/s^2.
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
    angles: AngleUnit
    A: NDArray[np.float64]
    B: NDArray[np.float64]
    eigenvalues: NDArray[np.complex128]
    modes: tuple[Mode, ...]
    max_real_rad_s: float
    stability: Stability
    method: str = "complex step (exact to rounding)"


def _quoted(text: str, most: int = 40) -> str:
    """A short quotation of a caller's text for a one-line message."""
    return repr(text if len(text) <= most else text[:most] + "...")


def check_states(states: Sequence[str]) -> tuple[str, ...]:
    """Validate a state list: any subset, in any order, of V, alpha, theta, q, h.

    Raises
    ------
    ParameterError
        ``states``: empty, unknown or repeated names, or p (range: nothing depends on it).
    """
    names = tuple(s.strip() for s in states)
    if not names or any(not s for s in names):
        raise ParameterError("states", "expected a comma-separated list from V, alpha, theta, q, h, "
                                       f"such as V,alpha,theta,q; got {_quoted(','.join(states))}")
    for s in names:
        if s == "p":
            raise ParameterError("states", "p (range) is not a state of the linear model: no equation depends on "
                                           "it, so it would only add a zero eigenvalue; use any of V, alpha, theta, "
                                           "q, h")
        if s not in LINEAR_STATES:
            raise ParameterError("states", f"unknown state {_quoted(s)}; expected names from V, alpha, theta, q, h")
    repeated = sorted({s for s in names if names.count(s) > 1})
    if repeated:
        raise ParameterError("states", f"{', '.join(repeated)} given more than once")
    return names


def check_angles(angles: str) -> AngleUnit:
    """Validate an angle unit: ``"rad"`` or ``"deg"``.

    Raises
    ------
    ParameterError
        ``angles``: anything else.
    """
    if angles == "rad":
        return "rad"
    if angles == "deg":
        return "deg"
    raise ParameterError("angles", f"expected rad or deg, got {_quoted(str(angles))}")


def jacobians(
    ac: Aircraft,
    state: ArrayLike,
    elevator_rad: ArrayLike,
    throttle: ArrayLike,
    exact_moment: bool = False,
    x_cm: ArrayLike | None = None,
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
    x_cm : array_like, shape (...), optional
        Mass-centre position per leading index (fractions of cbar); default ``ac.x_cm``.
        Many cg positions are then one call.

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
    where = None if x_cm is None else np.broadcast_to(np.asarray(x_cm, dtype=float), lead)[..., None]
    pert = np.zeros((8, 6), dtype=complex)
    pert[np.arange(6), np.arange(6)] = 1j * h
    xs = x[..., None, :] + pert  # (..., 8, 6)
    du = np.zeros((8, 2), dtype=complex)
    du[6, 0] = du[7, 1] = 1j * h
    f = state_derivative(ac, xs, el + du[:, 0], th + du[:, 1], exact_moment, x_cm=where)  # (..., 8, 6)
    d = np.asarray(f).imag / h
    A = np.swapaxes(d[..., :6, :], -1, -2)
    B = np.swapaxes(d[..., 6:, :], -1, -2)
    return A, B


def trim_state(point: TrimPoint, h_ft: float = 0.0) -> NDArray[np.float64]:
    """The free-flight state (V, alpha, theta, q, p, h) at a trim: q = 0, p = 0, h = `h_ft`.

    The state :func:`aerotool.core.dynamics.state_derivative` is at rest in (4.16, 4.15),
    in the order of :data:`aerotool.core.dynamics.STATE_NAMES`.
    """
    return np.array([point.V_ft_s, point.alpha_rad, point.theta_rad, 0.0, 0.0, h_ft])


def state_index(states: Sequence[str]) -> NDArray[np.intp]:
    """Positions of `states` in the full state vector (:data:`aerotool.core.dynamics.STATE_NAMES`)."""
    return np.array([STATE_NAMES.index(s) for s in states], dtype=np.intp)


def gust_columns(ac: Aircraft, point: TrimPoint, h_ft: float, exact_moment: bool = False) -> NDArray[np.float64]:
    """d(x')/d(u, w, u', w') at a trim, shape (6, 4): per ft/s of gust, per ft/s^2 of its rate (complex step).

    The derivatives of :func:`aerotool.core.dynamics.gust_state_derivative`. In a gust the
    linear model's V and alpha are the ground-relative ones (V_g, theta - gamma_g), which
    in still air are the air-relative V and alpha of A; the aerodynamics see the
    air-relative velocity, V_a = |V_g - W| and alpha_a = theta - arctan(...), without a
    small-angle shortcut. Exactly

        x' = A x + B_g g + B_rate g',   g = (u_gust, w_gust),

    the rate columns carrying the gust's rate into the CL_alphadot and CM_alphadot terms
    (they see the air-relative alpha'). At a level trim B_u = A[:, V] and B_w = A[:, alpha] / V.
    """
    from aerotool.core.dynamics import gust_state_derivative

    h = COMPLEX_STEP
    x = trim_state(point, h_ft)
    g = np.eye(4) * (1j * h)
    f = gust_state_derivative(ac, np.broadcast_to(x, (4, 6)), point.elevator_rad, point.throttle,
                              (g[:, 0], g[:, 1], g[:, 2], g[:, 3]), exact_moment)
    return np.ascontiguousarray((np.asarray(f).imag / h).T)


def linearize_trim(result: TrimResult, ac: Aircraft, states: Sequence[str] = DEFAULT_STATES,
                   gust_inputs: bool = False) -> LinearModel:
    """The linear model about an already solved trim `result` of `ac`.

    Parameters
    ----------
    result : TrimResult
        From :func:`aerotool.core.trim.trim` on the same aircraft.
    ac : Aircraft
    states : sequence of str
        Subset of V, alpha, theta, q, h in the order wanted. States left out are held at
        their trim values (their rows and columns are dropped).
    gust_inputs : bool
        Add the columns u_gust, w_gust (per ft/s) and u_gust_rate, w_gust_rate (per ft/s^2)
        to B (:func:`gust_columns`).
    """
    names = check_states(states)
    p = result.solution
    A6, B6 = jacobians(ac, trim_state(p, result.h_ft), p.elevator_rad, p.throttle, result.spec.exact_moment)
    if gust_inputs:
        B6 = np.hstack([B6, gust_columns(ac, p, result.h_ft, result.spec.exact_moment)])
    idx = state_index(names)
    A = np.ascontiguousarray(A6[np.ix_(idx, idx)])
    B = np.ascontiguousarray(B6[idx, :])
    eig, modes = identify_modes(A, names, p.V_ft_s, statically_unstable=result.static_margin < 0)
    return LinearModel(
        aircraft=result.aircraft,
        trim=result,
        states=names,
        state_units=tuple(STATE_UNITS_RAD[s] for s in names),
        inputs=INPUT_NAMES + (GUST_INPUTS if gust_inputs else ()),
        input_units=("rad", ac.propulsion.throttle_unit) + (GUST_UNITS if gust_inputs else ()),
        angles="rad",
        A=A,
        B=B,
        eigenvalues=eig,
        modes=modes,
        max_real_rad_s=float(eig.real.max()),
        stability=overall_stability(modes),
    )


def linearize(ac: Aircraft, spec: TrimSpec, h_ft: float = 0.0, states: Sequence[str] = DEFAULT_STATES,
              angles: str = "rad", gust_inputs: bool = False) -> LinearModel:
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
    gust_inputs : bool
        Add the gust columns u_gust, w_gust (per ft/s) and their rates (per ft/s^2) to B
        (:func:`gust_columns`).

    Raises
    ------
    ParameterError
        Bad state names (``states``) or angle unit (``angles``).
    NoSolutionError
        No trim (from :func:`aerotool.core.trim.trim`).
    """
    names = check_states(states)
    unit = check_angles(angles)
    model = linearize_trim(trim(ac, spec, h_ft), ac, names, gust_inputs)
    return with_angles(model, unit)


def angle_scaling(states: Sequence[str], angles: str,
                  inputs: Sequence[str] = INPUT_NAMES) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Diagonals of D (states) and E (inputs): x_out = D x_rad, u_out = E u_rad (only the elevator is an angle)."""
    f = DEG_PER_RAD if angles == "deg" else 1.0
    d = np.array([f if s in _ANGLE_STATES else 1.0 for s in states])
    e = np.array([f if name == "elevator" else 1.0 for name in inputs])
    return d, e


def with_angles(model: LinearModel, angles: str) -> LinearModel:
    """The same model with angles (alpha, theta, q, elevator) in `angles` ("rad" or "deg").

    A_out = D A D^-1 and B_out = D B E^-1 with D = diag(180/pi for alpha, theta and q,
    1 for V and h) and E = diag(180/pi, 1) for (elevator, throttle), relative to radians.
    A similarity: the eigenvalues (rad/s) and the modes are unchanged.

    Raises
    ------
    ParameterError
        ``angles``: neither ``"rad"`` nor ``"deg"``.
    """
    unit = check_angles(angles)
    if unit == model.angles:
        return model
    d_old, e_old = angle_scaling(model.states, model.angles, model.inputs)
    d_new, e_new = angle_scaling(model.states, unit, model.inputs)
    d, e = d_new / d_old, e_new / e_old
    units = STATE_UNITS_DEG if unit == "deg" else STATE_UNITS_RAD
    return replace(
        model,
        A=d[:, None] * model.A / d[None, :],
        B=d[:, None] * model.B / e[None, :],
        angles=unit,
        state_units=tuple(units[s] for s in model.states),
        input_units=(unit, *model.input_units[1:]),
    )


def rescaled(model: LinearModel, state_scale: Sequence[float], input_scale: Sequence[float],
             state_units: Sequence[str], input_units: Sequence[str]) -> LinearModel:
    """The same model with its states and inputs in other units: x_new = T x, u_new = S u.

    A_new = T A T^-1 and B_new = T B S^-1 with T = diag(`state_scale`) and S =
    diag(`input_scale`) (new units per old unit, e.g. 0.3048 m/s per ft/s): a similarity,
    so the eigenvalues (rad/s) and the modes are unchanged. The trim stays as it is
    (internal units).

    Raises
    ------
    ParameterError
        ``state_scale`` / ``input_scale``: not one positive finite factor per state / input,
        or ``state_units`` / ``input_units`` not one name per state / input.
    """
    t = np.asarray(state_scale, dtype=float)
    s = np.asarray(input_scale, dtype=float)
    for name, factors, n in (("state_scale", t, len(model.states)), ("input_scale", s, len(model.inputs))):
        if factors.shape != (n,) or not np.all(np.isfinite(factors)) or not np.all(factors > 0):
            raise ParameterError(name, f"expected {n} positive finite factors, got {factors.tolist()}")
    if len(state_units) != len(model.states) or len(input_units) != len(model.inputs):
        raise ParameterError("state_units", "expected one unit per state and one per input")
    return replace(
        model,
        A=t[:, None] * model.A / t[None, :],
        B=t[:, None] * model.B / s[None, :],
        state_units=tuple(state_units),
        input_units=tuple(input_units),
    )

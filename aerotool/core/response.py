"""How the aircraft answers a control input: transfer functions, Bode, step and impulse.

The linear model x' = A x + B u about a trim (:func:`aerotool.core.linear.linearize`,
notes chapter 5, internal units rad, ft/s, ft) with one output row y = C x + D u gives the
single-input single-output transfer function

    G(s) = C (s I - A)^-1 B + D = k prod(s - z_i) / prod(s - p_i),

its poles p_i (the eigenvalues of A), its zeros z_i (the finite generalized eigenvalues of
the Rosenbrock pencil [[A, B], [C, D]] - s [[I, 0], [0, 0]]) and the gain k (from G at one
point), in the units a user reads: angles deg, rates deg/s, V ft/s, h ft, nz g, elevator
deg, throttle hp (``power`` model) or 0..1 (``thrust`` model). The conversion from the
model's radians happens here, in the output row and the input column.

Outputs (all changes from the trim value):

- V, alpha, theta, q, h: the states; gamma = theta - alpha.
- nz, the load factor normal to the flight path in g: the lift and the thrust component
  normal to the path over the weight, nz = (L + T sin(alpha - eps)) / W. The alpha equation
  of (4.16), m V alpha' = -L + W cos(gamma) - T sin(alpha - eps) + m V q, gives
  L + T sin(alpha - eps) = W cos(gamma) + m V (q - alpha') = W cos(gamma) + m V gamma', so

      nz = cos(gamma) + (V / g) gamma'.

  About a trim (gamma' = 0): dnz = -sin(gamma0) dgamma + (V0 / g)(dq - dalpha'), and
  dalpha' is the alpha row of A x + B u; hence C_nz = (V0/g)(e_q - A_alpha) - sin(gamma0)
  (e_theta - e_alpha) and D_nz = -(V0/g) B_alpha. D_nz is not zero: an elevator with
  CL_elevator changes the lift at once.

The model has the states V, alpha, theta, q, and h when the output is h or the density
changes with height (ISA); h then adds the height mode (a pole at 0 in constant density:
h integrates the climb rate). Time responses propagate the state exactly between samples
(matrix exponential, zero-order hold: exact for steps). :func:`response` also flies the
same input through the nonlinear model (:func:`aerotool.core.simulate.simulate`) from the
same trim when asked.

Many trims at once (:func:`response_many`): the trims are solved in batches
(:func:`aerotool.core.trim.trim_many`) and each row is answered as one trim is
(:func:`answer` of a :class:`Question`), so row ``i`` is :func:`response` of condition ``i``.
:func:`scaled` gives a result in other units (SI: V in m/s, throttle in kW), G(s) scaled by the
output factor over the input factor.

scipy is imported inside the functions that need it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from aerotool.core.aircraft import Aircraft
from aerotool.core.constants import DEG_PER_RAD, RAD_PER_DEG
from aerotool.core.errors import ParameterError
from aerotool.core.linear import LinearModel, linearize, linearize_trim
from aerotool.core.progress import Progress
from aerotool.core.trim import TrimResult, TrimRows, trim_many
from aerotool.core.trim_spec import TrimSpec

InputName = Literal["elevator", "throttle", "u_gust", "w_gust"]
OutputName = Literal["V", "alpha", "theta", "q", "gamma", "h", "nz"]
INPUTS: tuple[InputName, ...] = ("elevator", "throttle", "u_gust", "w_gust")
GUSTS: tuple[InputName, ...] = ("u_gust", "w_gust")
"""Gust inputs (ft/s): a uniform headwind (+ against the flight) and updraft (+ up); see
:func:`aerotool.core.linear.gust_columns`. With them the model's V and alpha are ground-relative;
G(s) = C (sI - A)^-1 (B_g + s B_rate) + D, the gust's rate included (realized with the shifted state
z = x - B_rate g). nz alone has a further direct term in s (the CL_alphadot lift of the gust's rate,
-(V/g) B_rate[alpha]): it is left out of G(s) and named in the warnings."""
OUTPUTS: tuple[OutputName, ...] = ("V", "alpha", "theta", "q", "gamma", "h", "nz")
OUTPUT_UNITS: dict[str, str] = {"V": "ft/s", "alpha": "deg", "theta": "deg", "q": "deg/s", "gamma": "deg",
                                "h": "ft", "nz": "g"}
_OUTPUT_SCALE = {"V": 1.0, "alpha": DEG_PER_RAD, "theta": DEG_PER_RAD, "q": DEG_PER_RAD, "gamma": DEG_PER_RAD,
                 "h": 1.0, "nz": 1.0}

DEFAULT_FREQUENCIES_RAD_S = np.logspace(-2.0, 2.0, 201)
"""0.01 to 100 rad/s, 50 points a decade."""
DEFAULT_DURATION_S = 100.0
DEFAULT_DT_S = 0.02
MAX_SAMPLES = 1_000_000
MAX_DURATION_S = 1e6
"""Longest time response (s), as for ``simulate``."""
MAX_FREQUENCIES = 100_000
NONLINEAR_HEIGHT_FT = 5000.0
"""Starting height of the nonlinear comparison flight in constant density (the height
matters only for ground contact there; in ISA the trim's height is used)."""
SETTLING_BAND = 0.02
"""Settling: within 2 % of the steady state (or of the peak when the steady state is 0)."""
ZERO_SCALE = 1e-9
"""A steady state below this fraction of the largest |y| counts as 0."""


@dataclass(frozen=True)
class TransferFunction:
    """G(s) = output/input about a trim, in user units (see the module notes).

    Attributes
    ----------
    input_name, output_name : str
    input_unit, output_unit : str
        ``deg``, ``hp`` or ``0..1``; ``ft/s``, ``deg``, ``deg/s``, ``ft``, ``g``.
    states : tuple of str
        The states of the realisation (a, b, c, d).
    a : ndarray, shape (n, n)
        A in internal units (rad, rad/s, ft/s, ft).
    b : ndarray, shape (n,)
        The input's column of B per input unit.
    c : ndarray, shape (n,)
        The output row, output units per internal state unit.
    d : float
        Output units per input unit.
    num, den : ndarray
        Numerator and denominator coefficients in s, highest power first (den monic).
    poles, zeros : ndarray of complex
        rad/s.
    gain : float
        k of the factored form.
    dc_gain : float
        G(0), output units per input unit; inf when a pole at 0 is not cancelled.
    """

    input_name: str
    output_name: str
    input_unit: str
    output_unit: str
    states: tuple[str, ...]
    a: NDArray[np.float64]
    b: NDArray[np.float64]
    c: NDArray[np.float64]
    d: float
    num: NDArray[np.float64]
    den: NDArray[np.float64]
    poles: NDArray[np.complex128]
    zeros: NDArray[np.complex128]
    gain: float
    dc_gain: float

    @property
    def gain_unit(self) -> str:
        """The unit of G: ``deg/s per deg``, ``ft/s per hp``, ``g per 0..1``."""
        return f"{self.output_unit} per {self.input_unit}"

    def evaluate(self, s: ArrayLike) -> NDArray[np.complex128]:
        """G(s) from the factored form, at each complex `s`."""
        s = np.asarray(s, dtype=complex)
        value = self.gain * np.ones_like(s)
        for z in self.zeros:
            value = value * (s - z)
        for p in self.poles:
            value = value / (s - p)
        return np.asarray(value)


@dataclass(frozen=True)
class Bode:
    """Frequency response: magnitude in dB and continuous phase in deg at each frequency."""

    frequency_rad_s: NDArray[np.float64]
    magnitude_db: NDArray[np.float64]
    phase_deg: NDArray[np.float64]


@dataclass(frozen=True)
class StepInfo:
    """Characteristics of a time response; NaN where one does not exist.

    Attributes
    ----------
    steady_state : float
        The final value (DC gain times the amplitude for a step, 0 for an impulse) when
        every pole decays; NaN otherwise.
    rise_time_s : float
        From 10 % to 90 % of the steady state (steps with a nonzero steady state).
    peak, peak_time_s : float
        The extreme value (in the direction of the steady state, else of largest |y|) and when.
    overshoot_pct : float
        How far the peak goes beyond the steady state, % of |steady state| (0 if it does
        not; NaN without a nonzero steady state).
    settling_time_s : float
        After it, y stays within 2 % of |steady state| (of |peak| when that is 0) around
        the steady state; NaN if not within the run.
    remarks : tuple of str
        Why a value does not exist.
    """

    steady_state: float
    rise_time_s: float
    peak: float
    peak_time_s: float
    overshoot_pct: float
    settling_time_s: float
    remarks: tuple[str, ...] = ()


@dataclass(frozen=True)
class TimeResponse:
    """A linear step or impulse response.

    Attributes
    ----------
    kind : {"step", "impulse"}
    amplitude : float
        Step: input units. Impulse: input units times seconds (its area).
    t_s, y : ndarray, shape (n,)
        Times and the output's change from trim (output units).
    info : StepInfo
    """

    kind: Literal["step", "impulse"]
    amplitude: float
    t_s: NDArray[np.float64]
    y: NDArray[np.float64]
    info: StepInfo


@dataclass(frozen=True)
class NonlinearComparison:
    """The same input flown through the nonlinear model (4.16, 4.15) from the same trim.

    Attributes
    ----------
    t_s : ndarray
        The times flown (shorter than the linear run if the flight stopped).
    y_linear, y_nonlinear : ndarray
        Output change from trim: the linear model's response to the input the nonlinear
        model flew, and the nonlinear model's.
    max_difference : float
        max |y_nonlinear - y_linear| (output units), at `t_max_difference_s`.
    t_max_difference_s : float
    relative_difference : float
        max_difference / max |y_linear|.
    input : str
        What was flown, in words (an impulse is flown as a pulse one sample interval wide).
    stopped : str or None
        The event that ended the nonlinear run early.
    """

    t_s: NDArray[np.float64]
    y_linear: NDArray[np.float64]
    y_nonlinear: NDArray[np.float64]
    max_difference: float
    t_max_difference_s: float
    relative_difference: float
    input: str
    stopped: str | None


@dataclass(frozen=True)
class ResponseResult:
    """Everything ``response`` computes: the transfer function, Bode, time response, comparison."""

    aircraft: str
    trim: TrimResult
    model: LinearModel
    tf: TransferFunction
    bode: Bode | None
    time: TimeResponse | None
    comparison: NonlinearComparison | None
    warnings: tuple[str, ...]


def check_names(input_name: str, output_name: str) -> tuple[InputName, OutputName]:
    """Validate the input and output names (ParameterError names the parameter)."""
    if input_name not in INPUTS:
        raise ParameterError("input_name", f"expected elevator, throttle, u_gust or w_gust, got {input_name!r}")
    if output_name not in OUTPUTS:
        raise ParameterError("output_name", f"expected one of {', '.join(OUTPUTS)}, got {output_name!r}")
    return input_name, output_name  # type: ignore[return-value]


def model_states(output_name: str, atmosphere: str) -> tuple[str, ...]:
    """V, alpha, theta, q, plus h for the output h or an ISA atmosphere (density follows h)."""
    base = ("V", "alpha", "theta", "q")
    return (*base, "h") if output_name == "h" or atmosphere == "isa" else base


def output_row(model: LinearModel, output_name: str, g_ft_s2: float) -> tuple[NDArray, NDArray]:
    """C row (n,) and D row (one per input) of `output_name` in internal units (rad, rad/s, ft/s, ft, g).

    `model` must be in radians; nz uses the derivation in the module notes.
    """
    if model.angles != "rad":
        raise ParameterError("angles", f"the output rows need the model in rad, got {model.angles}")
    states = list(model.states)
    n = len(states)

    def e(name: str) -> NDArray:
        v = np.zeros(n)
        v[states.index(name)] = 1.0
        return v

    if output_name in ("V", "alpha", "theta", "q", "h"):
        if output_name not in states:
            raise ParameterError("output_name", f"the model has no state {output_name}")
        return e(output_name), np.zeros(model.B.shape[1])
    if output_name == "gamma":
        return e("theta") - e("alpha"), np.zeros(model.B.shape[1])
    if output_name == "nz":
        p = model.trim.solution
        k = p.V_ft_s / g_ft_s2
        ia = states.index("alpha")
        c = k * (e("q") - model.A[ia]) - math.sin(p.gamma_rad) * (e("theta") - e("alpha"))
        return c, -k * model.B[ia]
    raise ParameterError("output_name", f"expected one of {', '.join(OUTPUTS)}, got {output_name!r}")


def _input_unit(input_name: str, throttle_unit: str) -> tuple[str, float]:
    if input_name == "elevator":
        return "deg", RAD_PER_DEG
    if input_name in GUSTS:
        return "ft/s", 1.0
    return ("hp" if throttle_unit == "hp" else "0..1"), 1.0


def _relative_degree(a: NDArray, b: NDArray, c: NDArray, d: float) -> int:
    """0 if d != 0, else the smallest r with c A^(r-1) b != 0 (n + 1 if none: G = 0)."""
    n = a.shape[0]
    scale_a = max(float(np.linalg.norm(a, 2)), 1e-300)
    if abs(d) > 1e-13 * float(np.linalg.norm(c)) * float(np.linalg.norm(b)) * max(1.0, 1.0 / scale_a):
        return 0
    v = b.copy()
    for r in range(1, n + 1):
        if abs(float(c @ v)) > 1e-11 * float(np.linalg.norm(c)) * float(np.linalg.norm(v)):
            return r
        v = a @ v
    return n + 1


def transmission_zeros(a: NDArray, b: NDArray, c: NDArray, d: float) -> NDArray[np.complex128]:
    """The finite zeros of c (sI - a)^-1 b + d: the finite eigenvalues of the Rosenbrock pencil.

    The count is n - r for relative degree r; the n - r finite generalized eigenvalues of
    smallest magnitude are kept (the others are infinite, numerically huge or inf).
    """
    from scipy.linalg import eigvals

    n = a.shape[0]
    r = _relative_degree(a, b, c, d)
    if r > n:
        return np.zeros(0, dtype=complex)
    m = np.zeros((n + 1, n + 1))
    m[:n, :n], m[:n, n], m[n, :n], m[n, n] = a, b, c, d
    nn = np.zeros((n + 1, n + 1))
    nn[:n, :n] = np.eye(n)
    with np.errstate(all="ignore"):
        w = eigvals(m, nn)
    w = w[np.isfinite(w)]
    w = w[np.argsort(np.abs(w))][: n - r]
    w = np.where(np.abs(w.imag) <= 1e-10 * np.maximum(np.abs(w), 1e-300), w.real + 0j, w)
    scale = max(float(np.max(np.abs(np.linalg.eigvals(a)), initial=0.0)), 1e-300)
    w = np.where(np.abs(w) <= 1e-12 * scale, 0j, w)  # a zero at the origin comes out as ~1e-17
    return _conjugate_order(w)


def _conjugate_order(w: NDArray) -> NDArray[np.complex128]:
    """Sorted by decreasing real part, a pair as +Im then -Im (so that poly() is real)."""
    w = np.asarray(w, dtype=complex)
    return np.asarray(sorted(w, key=lambda z: (-round(z.real, 12), -z.imag)), dtype=complex)


def transfer_function(model: LinearModel, input_name: str, output_name: str, g_ft_s2: float) -> TransferFunction:
    """G(s) = output/input of `model` (states in rad) in user units: see the module notes.

    Raises
    ------
    ParameterError
        Unknown input or output, or an output the model's states do not give.
    """
    check_names(input_name, output_name)
    c_rad, d_rad = output_row(model, output_name, g_ft_s2)
    k_in = list(model.inputs).index(input_name)
    in_unit, in_scale = _input_unit(input_name, model.trim.throttle_unit)
    out_scale = _OUTPUT_SCALE[output_name]
    a = np.asarray(model.A, dtype=float)
    b_col, d_in = np.asarray(model.B[:, k_in], dtype=float), float(d_rad[k_in])
    if input_name in GUSTS:  # x' = A x + B_g g + B_rate g': z = x - B_rate g has z' = A z + (B_g + A B_rate) g
        k_rate = list(model.inputs).index(f"{input_name}_rate")
        rate = np.asarray(model.B[:, k_rate], dtype=float)
        b_col, d_in = b_col + a @ rate, d_in + float(c_rad @ rate)
    b = b_col * in_scale
    c = c_rad * out_scale
    d = float(d_in * in_scale * out_scale)
    poles = _conjugate_order(np.linalg.eigvals(a))
    zeros = transmission_zeros(a, b, c, d)
    spread = 1.0 + float(np.max(np.abs(poles), initial=0.0)) + float(np.max(np.abs(zeros), initial=0.0))
    s0 = complex(0.37 * spread, 1.13 * spread)  # not a pole or zero
    g0 = complex(c @ np.linalg.solve(s0 * np.eye(a.shape[0]) - a, b) + d)
    if _relative_degree(a, b, c, d) > a.shape[0]:
        gain = 0.0  # the output does not see the input at all
    else:
        gain = float(np.real(g0 * np.prod(s0 - poles) / np.prod(s0 - zeros)))
    return TransferFunction(
        input_name=input_name, output_name=output_name, input_unit=in_unit, output_unit=OUTPUT_UNITS[output_name],
        states=tuple(model.states), a=a, b=b, c=c, d=d,
        num=np.real(gain * np.poly(zeros)) if zeros.size else np.array([gain]),
        den=np.real(np.poly(poles)), poles=poles, zeros=zeros, gain=gain, dc_gain=_dc_gain(a, b, c, d),
    )


def _dc_gain(a: NDArray, b: NDArray, c: NDArray, d: float) -> float:
    """G(0) = d - c a^-1 b; inf when a is singular (a pole at 0, h integrating the climb rate)."""
    if np.linalg.cond(a) > 1e13:
        x = np.linalg.lstsq(a, b, rcond=None)[0]
        residual = np.linalg.norm(a @ x - b) / max(float(np.linalg.norm(b)), 1e-300)
        if not residual < 1e-9:
            return math.inf
    else:
        x = np.linalg.solve(a, b)
    gain = d - float(c @ x)
    scale = abs(d) + float(np.sum(np.abs(c * x)))
    return 0.0 if abs(gain) <= 1e-12 * scale else gain  # terms that cancel exactly leave rounding, not a gain


def _factor_phase_deg(s: NDArray, roots: NDArray) -> NDArray:
    """Sum over roots r of the phase of (s - r) for s = j w, continuous in w > 0.

    angle(x + j y) = 90 deg - atan2(x, y) has its branch cut on y < 0 at x = 0 only, and
    x = -Re r does not change with w: each factor is continuous (no unwrapping needed).
    """
    total = np.zeros(s.shape)
    for r in roots:
        f = s - r
        total += 90.0 - np.degrees(np.arctan2(f.real, f.imag))
    return total


def bode(tf: TransferFunction, frequencies_rad_s: ArrayLike | None = None) -> Bode:
    """Magnitude (dB) and continuous phase (deg) of G(j w) at each frequency.

    The phase is the sum of the factors' phases (each continuous in w), shifted by a
    multiple of 360 deg so that it lies in (-180, 180] at the lowest frequency.

    Raises
    ------
    ParameterError
        Frequencies not positive and finite, none, or too many.
    """
    w = check_frequencies(DEFAULT_FREQUENCIES_RAD_S if frequencies_rad_s is None else frequencies_rad_s)
    s = 1j * w
    with np.errstate(divide="ignore"):
        mag = 20.0 * np.log10(np.abs(tf.evaluate(s)))
    phase = (180.0 if tf.gain < 0 else 0.0) + _factor_phase_deg(s, tf.zeros) - _factor_phase_deg(s, tf.poles)
    first = phase[int(np.argmin(w))]
    phase = phase - 360.0 * math.ceil((first - 180.0) / 360.0)
    return Bode(frequency_rad_s=w, magnitude_db=mag, phase_deg=phase)


def check_frequencies(frequencies_rad_s: ArrayLike) -> NDArray[np.float64]:
    """A 1-D array of 1..MAX_FREQUENCIES positive finite frequencies (rad/s)."""
    w = np.atleast_1d(np.asarray(frequencies_rad_s, dtype=float))
    if w.ndim != 1 or w.size == 0 or w.size > MAX_FREQUENCIES:
        raise ParameterError("frequencies_rad_s", f"expected 1 to {MAX_FREQUENCIES} frequencies, got {w.size}")
    if not np.all(np.isfinite(w)) or not np.all(w > 0):
        raise ParameterError("frequencies_rad_s", "expected positive finite frequencies (rad/s)")
    return w


def time_grid(duration_s: float, dt_s: float) -> NDArray[np.float64]:
    """0, dt, 2 dt, ... and `duration_s` itself as the last sample."""
    if not (math.isfinite(duration_s) and duration_s > 0):
        raise ParameterError("duration_s", f"expected a positive time, got {duration_s:g} s")
    if not (math.isfinite(dt_s) and dt_s > 0):
        raise ParameterError("dt_s", f"expected a positive time, got {dt_s:g} s")
    if dt_s > duration_s:
        raise ParameterError("dt_s", f"{dt_s:g} s is longer than the run ({duration_s:g} s)")
    if duration_s > MAX_DURATION_S:
        raise ParameterError("duration_s", f"expected at most {MAX_DURATION_S:g} s, got {duration_s:g} s")
    if not duration_s / dt_s < MAX_SAMPLES:
        raise ParameterError("dt_s", f"{duration_s / dt_s + 1:.3g} samples is more than {MAX_SAMPLES}; use a larger "
                             "sampling interval or a shorter run")
    n = math.floor(duration_s / dt_s + 1e-9)
    if n + 1 > MAX_SAMPLES:
        raise ParameterError("dt_s", f"{n + 1} samples is more than {MAX_SAMPLES}; use a larger sampling interval "
                             "or a shorter run")
    t = np.round(dt_s * np.arange(n + 1), 12)
    if duration_s - t[-1] > 1e-9 * duration_s:
        return np.append(t, duration_s)
    t[-1] = duration_s
    return t


def propagate(tf: TransferFunction, t_s: NDArray, u: NDArray, x0: NDArray | None = None) -> NDArray:
    """y at `t_s` for an input held constant on [t_k, t_k+1) at u[k] (exact: zero-order hold).

    x_k+1 = e^(a dt) x_k + (integral_0^dt e^(a s) ds) b u_k, from the matrix exponential of
    [[a, b], [0, 0]] dt; y_k = c x_k + d u_k.
    """
    from scipy.linalg import expm

    n = tf.a.shape[0]
    big = np.zeros((n + 1, n + 1))
    big[:n, :n], big[:n, n] = tf.a, tf.b
    cache: dict[float, tuple[NDArray, NDArray]] = {}
    x = np.zeros(n) if x0 is None else np.asarray(x0, dtype=float)
    y = np.empty(t_s.size)
    for k in range(t_s.size):
        y[k] = tf.c @ x + tf.d * u[k]
        if k + 1 < t_s.size:
            dt = round(float(t_s[k + 1] - t_s[k]), 12)
            if dt not in cache:
                e = expm(big * dt)
                cache[dt] = (e[:n, :n], e[:n, n])
            phi, gamma = cache[dt]
            x = phi @ x + gamma * u[k]
    return y


def _crossing(t: NDArray, s: NDArray, level: float) -> float:
    """First time the normalised response s reaches `level` (linear interpolation)."""
    idx = np.nonzero(s >= level)[0]
    if idx.size == 0:
        return math.nan
    i = int(idx[0])
    if i == 0:
        return float(t[0])
    return float(t[i - 1] + (level - s[i - 1]) * (t[i] - t[i - 1]) / (s[i] - s[i - 1]))


def _settling(t: NDArray, y: NDArray, target: float, band: float) -> float:
    outside = np.nonzero(np.abs(y - target) > band)[0]
    if outside.size == 0:
        return float(t[0])
    i = int(outside[-1])
    if i == t.size - 1:
        return math.nan
    e0, e1 = abs(y[i] - target) - band, abs(y[i + 1] - target) - band
    return float(t[i] + e0 * (t[i + 1] - t[i]) / (e0 - e1)) if e0 != e1 else float(t[i + 1])


def step_info(t_s: NDArray, y: NDArray, steady_state: float, kind: str = "step") -> StepInfo:
    """Rise time, peak, overshoot, settling time of `y` towards `steady_state` (NaN: none)."""
    remarks: list[str] = []
    ymax = float(np.max(np.abs(y))) if y.size else 0.0
    ss = steady_state
    if math.isfinite(ss) and abs(ss) <= ZERO_SCALE * max(ymax, 1e-300):
        ss = 0.0
    nonzero = math.isfinite(ss) and ss != 0.0
    i_peak = int(np.argmax(np.sign(ss) * y)) if nonzero else int(np.argmax(np.abs(y)))
    peak, t_peak = float(y[i_peak]), float(t_s[i_peak])
    rise = overshoot = settle = math.nan
    if nonzero:
        s = y / ss
        rise = _crossing(t_s, s, 0.9) - _crossing(t_s, s, 0.1)
        overshoot = max(0.0, (peak - ss) / abs(ss) * 100.0)
        if not math.isfinite(rise):
            remarks.append("no rise time: the response does not reach 90 % of the steady state within the run")
    elif kind == "step" and ss == 0.0:
        remarks.append("the steady state is 0 (the output returns to trim): no rise time or overshoot")
    if math.isfinite(ss):
        band = SETTLING_BAND * (abs(ss) if nonzero else abs(peak))
        settle = _settling(t_s, y, ss, band) if band > 0 else math.nan
        if not math.isfinite(settle):
            remarks.append("not settled within 2 % by the end of the run: a longer duration may show it")
    return StepInfo(steady_state=ss, rise_time_s=rise, peak=peak, peak_time_s=t_peak, overshoot_pct=overshoot,
                    settling_time_s=settle, remarks=tuple(remarks))


def _steady_state(tf: TransferFunction, kind: str, amplitude: float) -> tuple[float, list[str]]:
    scale = max(float(np.max(np.abs(tf.poles), initial=0.0)), 1e-300)
    unstable = [p for p in tf.poles if p.real > 1e-9 * scale]
    if unstable:
        return math.nan, [f"no steady state: a pole grows (real part {max(p.real for p in unstable):.4g} rad/s)"]
    if any(abs(p) <= 1e-9 * scale for p in tf.poles) and not math.isfinite(tf.dc_gain):
        return math.nan, ["no steady state: a pole at 0 (the output integrates, as h integrates the climb rate)"]
    if kind == "impulse":
        return 0.0, []
    return tf.dc_gain * amplitude, []


def time_response(tf: TransferFunction, kind: Literal["step", "impulse"], amplitude: float,
                  duration_s: float = DEFAULT_DURATION_S, dt_s: float = DEFAULT_DT_S) -> TimeResponse:
    """The linear step (amplitude in input units) or impulse (area, input units times s) response.

    An impulse starts the state at b times the area; a direct feed-through d would add
    a Dirac pulse to y at t = 0, which is not part of the sampled curve.
    """
    parameter = "step_amplitude" if kind == "step" else "impulse_amplitude"
    if not (math.isfinite(amplitude) and amplitude != 0):
        raise ParameterError(parameter, f"expected a nonzero finite amplitude, got {amplitude:g}")
    t = time_grid(duration_s, dt_s)
    with np.errstate(over="ignore", invalid="ignore"):
        if kind == "step":
            y = propagate(tf, t, np.full(t.size, amplitude))
        else:
            y = propagate(tf, t, np.zeros(t.size), x0=tf.b * amplitude)
    if not np.all(np.isfinite(y)):
        raise ParameterError(parameter, f"the response to {amplitude:g} overflows the floating-point range; "
                             "expected a smaller amplitude")
    ss, remarks = _steady_state(tf, kind, amplitude)
    info = step_info(t, y, ss, kind)
    if kind == "impulse" and tf.d != 0:
        remarks.append("the direct feed-through adds a Dirac pulse at t = 0 that the samples do not show")
    return TimeResponse(kind=kind, amplitude=amplitude, t_s=t, y=y,
                        info=StepInfo(**{**info.__dict__, "remarks": tuple(remarks) + info.remarks}))


def _nonlinear_output(ac: Aircraft, traj: object, trim: TrimResult, output_name: str) -> NDArray:
    """The output's change from trim along a nonlinear trajectory (output units)."""
    p = trim.solution
    st = traj.state  # type: ignore[attr-defined]
    V, alpha, theta, q, h = st[:, 0], st[:, 1], st[:, 2], st[:, 3], st[:, 5]
    if output_name == "nz":
        eps = ac.propulsion.thrust_angle_rad
        rho = np.asarray(ac.atmosphere.density(h), dtype=float)
        lift = 0.5 * rho * V**2 * ac.wing_area_ft2 * traj.CL  # type: ignore[attr-defined]
        normal = lift + traj.thrust_lb * np.sin(alpha - eps)  # type: ignore[attr-defined]
        lift0 = 0.5 * trim.rho_slug_ft3 * p.V_ft_s**2 * ac.wing_area_ft2 * p.CL
        return (normal - (lift0 + p.thrust_lb * math.sin(p.alpha_rad - eps))) / ac.weight_lb
    values = {"V": V - p.V_ft_s, "alpha": alpha - p.alpha_rad, "theta": theta - p.theta_rad, "q": q,
              "gamma": (theta - alpha) - p.gamma_rad, "h": h - h[0]}
    return np.asarray(values[output_name] * _OUTPUT_SCALE[output_name], dtype=float)


def compare_nonlinear(ac: Aircraft, spec: TrimSpec, h_ft: float, tf: TransferFunction, linear: TimeResponse,
                      trim: TrimResult) -> NonlinearComparison:
    """Fly the input of `linear` through :func:`aerotool.core.simulate.simulate` from the trim.

    A step is flown as a step at t = 0; an impulse as a pulse of the same area one sample
    interval wide, and the linear curve compared is the linear response to that pulse.
    """
    from aerotool.core.inputs import ControlInputs, Signal
    from aerotool.core.simulate import TrimStart, simulate

    t = linear.t_s
    to_model = RAD_PER_DEG if tf.input_name == "elevator" else 1.0
    if linear.kind == "step":
        signal = Signal("step", linear.amplitude * to_model, 0.0)
        y_lin, words = linear.y, f"{tf.input_name} step of {linear.amplitude:g} {tf.input_unit} at t = 0"
    else:
        width = float(t[1] - t[0])
        height = linear.amplitude / width
        signal = Signal("pulse", height * to_model, 0.0, width)
        u = np.zeros(t.size)
        u[0] = height
        y_lin = propagate(tf, t, u)
        words = (f"{tf.input_name} pulse of {height:g} {tf.input_unit} for {width:g} s at t = 0 (area "
                 f"{linear.amplitude:g} {tf.input_unit} s)")
    inputs = ControlInputs(elevator=(signal,)) if tf.input_name == "elevator" else ControlInputs(throttle=(signal,))
    h0 = h_ft if ac.atmosphere.model == "isa" else NONLINEAR_HEIGHT_FT
    traj = simulate(ac, TrimStart(spec, h0), inputs, float(t[-1]), float(t[1] - t[0]), spec.exact_moment)
    y_nl_raw = _nonlinear_output(ac, traj, trim, tf.output_name)
    keep = t <= traj.t_s[-1] + 1e-12
    y_nl = np.interp(t[keep], traj.t_s, y_nl_raw)
    diff = np.abs(y_nl - y_lin[keep])
    i = int(np.argmax(diff))
    scale = float(np.max(np.abs(y_lin[keep])))
    stopped = traj.stopped.message if traj.stopped is not None else None
    return NonlinearComparison(
        t_s=t[keep], y_linear=y_lin[keep], y_nonlinear=y_nl, max_difference=float(diff[i]),
        t_max_difference_s=float(t[keep][i]), relative_difference=float(diff[i]) / scale if scale > 0 else math.nan,
        input=words, stopped=stopped,
    )


def _amplitude(step_amplitude: float | None, impulse_amplitude: float | None) -> tuple[str, float] | None:
    if step_amplitude is not None and impulse_amplitude is not None:
        raise ParameterError("impulse_amplitude", "give a step or an impulse amplitude, not both")
    if step_amplitude is not None:
        return "step", float(step_amplitude)
    if impulse_amplitude is not None:
        return "impulse", float(impulse_amplitude)
    return None


def response(
    ac: Aircraft,
    spec: TrimSpec,
    h_ft: float = 0.0,
    input_name: str = "elevator",
    output_name: str = "q",
    *,
    bode_frequencies_rad_s: ArrayLike | None = None,
    with_bode: bool = False,
    step_amplitude: float | None = None,
    impulse_amplitude: float | None = None,
    duration_s: float = DEFAULT_DURATION_S,
    dt_s: float = DEFAULT_DT_S,
    with_nonlinear: bool = False,
) -> ResponseResult:
    """Trim, linearize and answer: G(s), optionally Bode, a step or impulse, the nonlinear check.

    Parameters
    ----------
    ac : Aircraft
    spec : TrimSpec
    h_ft : float
        Trim height (ft).
    input_name : {"elevator", "throttle", "u_gust", "w_gust"}
        A gust input (ft/s) gives e.g. nz per ft/s of updraft; the model's V and alpha are
        then ground-relative (:func:`aerotool.core.linear.gust_columns`).
    output_name : {"V", "alpha", "theta", "q", "gamma", "h", "nz"}
    bode_frequencies_rad_s : array_like, optional
        Frequencies of the Bode plot (default 0.01..100 rad/s); giving them implies `with_bode`.
    with_bode : bool
    step_amplitude, impulse_amplitude : float, optional
        At most one: a step (input units) or an impulse (input units times s).
    duration_s, dt_s : float
        Length and sampling of the time response.
    with_nonlinear : bool
        Also fly the input through the nonlinear model (needs a step or an impulse).

    Raises
    ------
    ParameterError
        Bad names, frequencies, amplitudes or times.
    NoSolutionError
        No trim.
    SimulationError
        The nonlinear flight failed.
    """
    check_names(input_name, output_name)
    motion = _amplitude(step_amplitude, impulse_amplitude)
    if with_nonlinear and motion is None:
        raise ParameterError("step_amplitude", "the comparison with the nonlinear model needs a step or an impulse")
    if with_nonlinear and input_name in GUSTS:
        raise ParameterError("input_name", "the comparison with the nonlinear model flies control inputs; a gust "
                                           "step or impulse has no smooth nonlinear counterpart (fly a 1-cos gust "
                                           "in simulate instead)")
    question = Question(input_name, output_name, bode_frequencies_rad_s, with_bode, motion, duration_s, dt_s)
    question.check()
    model = linearize(ac, spec, h_ft, model_states(output_name, ac.atmosphere.model), gust_inputs=input_name in GUSTS)
    result = answer(ac, model, question)
    if not with_nonlinear or result.time is None:
        return result
    comparison = compare_nonlinear(ac, spec, h_ft, result.tf, result.time, model.trim)
    return replace(result, comparison=comparison,
                   warnings=_warnings(result.tf, comparison) + tuple(_gust_rate_remark(model, result.tf,
                                                                                      ac.gravity_ft_s2)))


@dataclass(frozen=True)
class Question:
    """What :func:`answer` computes about a linear model: the transfer function and, if asked, Bode and a motion.

    Attributes
    ----------
    input_name, output_name : str
    bode_frequencies_rad_s : array_like or None
        Bode frequencies (default 0.01..100 rad/s when `with_bode`); giving them implies Bode.
    with_bode : bool
    motion : ("step" or "impulse", amplitude) or None
        The time response asked for (input units; an impulse's area in input units times s).
    duration_s, dt_s : float
    """

    input_name: str
    output_name: str
    bode_frequencies_rad_s: ArrayLike | None = None
    with_bode: bool = False
    motion: tuple[str, float] | None = None
    duration_s: float = DEFAULT_DURATION_S
    dt_s: float = DEFAULT_DT_S

    def check(self) -> None:
        """Raise :class:`ParameterError` for bad names, times or frequencies before any work."""
        check_names(self.input_name, self.output_name)
        if self.motion is not None:
            time_grid(self.duration_s, self.dt_s)
        if self.bode_frequencies_rad_s is not None:
            check_frequencies(self.bode_frequencies_rad_s)

    @property
    def bode(self) -> bool:
        return self.with_bode or self.bode_frequencies_rad_s is not None


def answer(ac: Aircraft, model: LinearModel, question: Question) -> ResponseResult:
    """The transfer function of `model` (about its trim, states in rad) and the Bode plot and time response asked.

    No nonlinear comparison (that needs the trim's specification: :func:`response`).
    """
    tf = transfer_function(model, question.input_name, question.output_name, ac.gravity_ft_s2)
    fr = bode(tf, question.bode_frequencies_rad_s) if question.bode else None
    motion = question.motion
    tr = None if motion is None else time_response(tf, motion[0], motion[1],  # type: ignore[arg-type]
                                                   question.duration_s, question.dt_s)
    return ResponseResult(aircraft=ac.name, trim=model.trim, model=model, tf=tf, bode=fr, time=tr, comparison=None,
                          warnings=_warnings(tf, None) + tuple(_gust_rate_remark(model, tf, ac.gravity_ft_s2)))


def _gust_rate_remark(model: LinearModel, tf: TransferFunction, g_ft_s2: float) -> list[str]:
    if tf.input_name not in GUSTS or tf.output_name != "nz":
        return []
    k_rate = list(model.inputs).index(f"{tf.input_name}_rate")
    direct = -model.trim.solution.V_ft_s / g_ft_s2 * float(model.B[list(model.states).index("alpha"), k_rate])
    if direct == 0:
        return []
    return [f"nz also answers the gust's rate directly through CL_alphadot ({direct:.3g} g per ft/s^2 of "
            f"{tf.input_name} rate): a derivative term that G(s) leaves out (it would make G improper)"]


def _warnings(tf: TransferFunction, comparison: NonlinearComparison | None) -> tuple[str, ...]:
    out: list[str] = []
    scale = max(float(np.max(np.abs(tf.poles), initial=0.0)), 1e-300)
    growing = [p for p in tf.poles if p.real > 1e-9 * scale]
    if growing:
        out.append(f"the linear model is unstable (a pole at {max(p.real for p in growing):.4g} rad/s real part): "
                   "its responses grow without bound")
    if comparison is not None:
        if comparison.stopped:
            out.append(f"the nonlinear flight stopped early: {comparison.stopped}")
        if comparison.relative_difference > 0.1:
            out.append(f"the linear and nonlinear responses differ by {100 * comparison.relative_difference:.3g} % "
                       "of the response: the input is too large for the linear model")
    return tuple(out)



# --- other units -------------------------------------------------------------------------------------------------


def scaled_transfer_function(tf: TransferFunction, output_factor: float, input_factor: float, output_unit: str,
                             input_unit: str) -> TransferFunction:
    """`tf` with its output and input in other units: y_new = `output_factor` y, u_new = `input_factor` u.

    G_new = G output_factor / input_factor: the numerator, the gain and the DC gain scale by
    that ratio; the poles and zeros do not change. In the realisation the state stays
    (b / input_factor, c output_factor, d times the ratio).

    Raises
    ------
    ParameterError
        ``output_factor`` / ``input_factor``: not positive and finite.
    """
    for name, f in (("output_factor", output_factor), ("input_factor", input_factor)):
        if not (math.isfinite(f) and f > 0):
            raise ParameterError(name, f"expected a positive finite factor, got {f:g}")
    k = output_factor / input_factor
    return replace(tf, input_unit=input_unit, output_unit=output_unit, b=tf.b / input_factor,
                   c=tf.c * output_factor, d=tf.d * k, num=tf.num * k, gain=tf.gain * k, dc_gain=tf.dc_gain * k)


def scaled(r: ResponseResult, output_factor: float, input_factor: float, output_unit: str,
           input_unit: str) -> ResponseResult:
    """Everything of `r` with the output and input in other units (:func:`scaled_transfer_function`).

    The Bode magnitude moves by 20 log10(output_factor / input_factor) dB (the phase stays);
    a time response's amplitude scales by `input_factor`, its output, steady state and peak
    by `output_factor` (times, overshoot and settling do not change); so do both curves and
    the largest difference of a nonlinear comparison.
    """
    tf = scaled_transfer_function(r.tf, output_factor, input_factor, output_unit, input_unit)
    k = output_factor / input_factor
    fr = None if r.bode is None else replace(r.bode, magnitude_db=r.bode.magnitude_db + 20.0 * math.log10(k))
    tr = r.time
    if tr is not None:
        info = replace(tr.info, steady_state=tr.info.steady_state * output_factor, peak=tr.info.peak * output_factor)
        tr = replace(tr, amplitude=tr.amplitude * input_factor, y=tr.y * output_factor, info=info)
    c = r.comparison
    if c is not None:
        c = replace(c, y_linear=c.y_linear * output_factor, y_nonlinear=c.y_nonlinear * output_factor,
                    max_difference=c.max_difference * output_factor)
    return replace(r, tf=tf, bode=fr, time=tr, comparison=c)


# --- many trims at once -------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ResponseRows:
    """The answer of :func:`answer` at many trims of one aircraft at one height, one row per trim.

    Attributes
    ----------
    trims : TrimRows
        Row ``i`` of every field is condition ``i``.
    results : tuple of (ResponseResult or None)
        Row ``i``: what :func:`response` gives for condition ``i`` (without a nonlinear
        comparison); None where there is none.
    reasons : tuple of (str or None)
        Why a row has no result: the trim's reason, or why the response could not be
        computed (a time response beyond the floating-point range); None where answered.
    """

    trims: TrimRows
    results: tuple[ResponseResult | None, ...]
    reasons: tuple[str | None, ...]

    def __len__(self) -> int:
        return len(self.results)


def response_rows(ac: Aircraft, rows: TrimRows, question: Question, progress: Progress | None = None) -> ResponseRows:
    """:func:`answer` about every solved trim of `rows`: the linear model of each (its own mass centre), its
    transfer function, and the Bode plot and time response `question` asks for.

    Row ``i`` is what :func:`response` gives for condition ``i``. `progress` is called with
    the rows answered out of all.

    Raises
    ------
    ParameterError
        Bad names, times or frequencies in `question` (before any row is answered).
    """
    from aerotool.core.handling import row_trim

    question.check()
    states = model_states(question.output_name, ac.atmosphere.model)
    results: list[ResponseResult | None] = []
    reasons: list[str | None] = []
    n = len(rows)
    for i in range(n):
        result, reason = None, rows.reason[i]
        if rows.solved[i]:
            trim_i = row_trim(rows, i)
            ac_i = ac if trim_i.x_cm == ac.x_cm else ac.with_cm(trim_i.x_cm)
            model = linearize_trim(trim_i, ac_i, states, gust_inputs=question.input_name in GUSTS)
            try:
                result, reason = answer(ac_i, model, question), None
            except ParameterError as exc:  # a growing response beyond the floating-point range at this row
                reason = exc.detail
        results.append(result)
        reasons.append(reason)
        if progress is not None:
            progress(i + 1, n)
    return ResponseRows(rows, tuple(results), tuple(reasons))


def response_many(
    ac: Aircraft,
    spec: TrimSpec,
    varying: Mapping[str, ArrayLike] | None = None,
    x_cm: ArrayLike | None = None,
    h_ft: float = 0.0,
    question: Question | None = None,
    progress: Progress | None = None,
) -> ResponseRows:
    """Trim at many conditions (:func:`aerotool.core.trim.trim_many`, batched) and answer `question` about each.

    Parameters
    ----------
    ac, spec, varying, x_cm, h_ft
        As :func:`aerotool.core.trim.trim_many` takes them (``varying`` by TrimSpec field
        name, ``{"V_ft_s": speeds}``; ``x_cm`` per condition).
    question : Question
        Default: the transfer function q/elevator alone.
    progress : callable, optional
        Rows answered out of all (:func:`response_rows`).

    Raises
    ------
    ParameterError
        Bad per-condition values (from ``trim_many``) or a bad `question`.
    """
    q = question if question is not None else Question("elevator", "q")
    q.check()
    return response_rows(ac, trim_many(ac, spec, varying, x_cm, h_ft), q, progress)

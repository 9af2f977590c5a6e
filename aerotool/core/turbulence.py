"""Continuous turbulence: the Dryden forms of MIL-F-8785C (3.7.2, 3.7.3), generated as filtered white noise.

Spectra (one-sided, per rad/s of the temporal frequency omega = V Omega, so that their
integral over 0 < omega < inf is sigma^2; T = L / V, the time the aircraft takes to fly one
scale length at its airspeed V, Taylor's frozen field):

    Phi_u(omega) = sigma_u^2 (2 T_u / pi) / (1 + (T_u omega)^2)
    Phi_w(omega) = sigma_w^2 (T_w / pi) (1 + 3 (T_w omega)^2) / (1 + (T_w omega)^2)^2

They are the outputs of the forming filters H_u(s) = sigma_u sqrt(2 T_u) / (1 + T_u s) and
H_w(s) = sigma_w sqrt(T_w) (1 + sqrt(3) T_w s) / (1 + T_w s)^2 driven by unit white noise
(E n(t) n(t + tau) = delta(tau)). The filters are discretized EXACTLY at a fixed internal
step (the state transition e^(A dt) and the integrated noise covariance of Van Loan's
method), so the samples have exactly the covariance of the continuous Dryden process; a
C1 cubic (Catmull-Rom) interpolant between them gives the integrator a smooth,
deterministic function of time, with a continuous derivative (the wind's acceleration).

Scale lengths and intensities from the height h above the ground (ft), MIL-F-8785C:

- low altitude, h < 1000 ft: L_w = h, L_u = h / (0.177 + 0.000823 h)^1.2, sigma_w = 0.1 W20,
  sigma_u = sigma_w / (0.177 + 0.000823 h)^0.4, with the wind at 20 ft W20 = 15, 30, 45 kt
  for light, moderate, severe turbulence (h is taken as at least 10 ft);
- medium/high altitude, h >= 2000 ft: L_u = L_w = 1750 ft, sigma_u = sigma_w from the
  probability-of-exceedance curves (figure 10 of the specification), light 10^-2,
  moderate 10^-3, severe 10^-5, interpolated linearly in h in the table below (the
  digitized curve JSBSim uses in FGWinds.cpp);
- in between, sigma and L are interpolated linearly in h between their values at 1000 ft
  and at 2000 ft.

The parameters are taken at the starting height and airspeed and held for the run. The
gust components here are earth-axis: u positive as a headwind (against the direction of
flight), w positive upwards. The pitch-rate gust q_g of the specification is not modelled
(the vertical gust is uniform over the aircraft).

scipy is imported inside the functions that use it.
"""

from __future__ import annotations

import math
import secrets
from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal, get_args

import numpy as np
from numpy.typing import ArrayLike, NDArray

from aerotool.core.constants import FT_S_PER_KT
from aerotool.core.errors import ParameterError

Intensity = Literal["light", "moderate", "severe"]
INTENSITIES: tuple[Intensity, ...] = get_args(Intensity)
W20_KT: dict[str, float] = {"light": 15.0, "moderate": 30.0, "severe": 45.0}
"""Wind speed at 20 ft for the low-altitude model (MIL-F-8785C 3.7.3)."""
EXCEEDANCE: dict[str, float] = {"light": 1e-2, "moderate": 1e-3, "severe": 1e-5}
"""Probability of exceedance of each level at medium/high altitude."""
POE_HEIGHTS_FT = (500.0, 1750.0, 3750.0, 7500.0, 15000.0, 25000.0, 35000.0, 45000.0, 55000.0, 65000.0, 75000.0,
                  80000.0)
POE_SIGMA_FT_S: dict[str, tuple[float, ...]] = {
    "light": (6.6, 6.9, 7.4, 6.7, 4.6, 2.7, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0),
    "moderate": (8.6, 9.6, 10.6, 10.1, 8.0, 6.6, 5.0, 4.2, 2.7, 0.0, 0.0, 0.0),
    "severe": (15.6, 17.6, 23.0, 23.6, 22.1, 20.0, 16.0, 15.1, 12.1, 7.9, 6.2, 5.1),
}
"""sigma (ft/s) against height for the three probabilities of exceedance (MIL-F-8785C figure 10)."""
HIGH_SCALE_FT = 1750.0
LOW_LIMIT_FT = 1000.0
HIGH_LIMIT_FT = 2000.0
MIN_HEIGHT_FT = 10.0

MAX_STEP_S = 0.25
"""The internal step of the generated series, at most (s); also at most T / 20 for the shorter T = L / V
(the spectrum is then sampled to 10 times its corner frequency V / L, where it has fallen below 1/30 of its
low-frequency level)."""
MIN_STEP_S = 0.01
"""The internal step, at least (s): the integrator restarts at every sample of the series."""
MAX_SERIES = 4_000_000
"""Most samples generated (a very long run gets a coarser internal step)."""
BURN_IN = 40.0
"""The filters start at rest this many time constants before t = 0 (their memory is then e^-40)."""


@dataclass(frozen=True)
class Turbulence:
    """What turbulence to fly through: a level, or a vertical intensity, and the random seed.

    Attributes
    ----------
    intensity : {"light", "moderate", "severe"} or None
    sigma_w_ft_s : float or None
        Instead of a level: the vertical intensity (ft/s); sigma_u then follows from the
        height as in MIL-F-8785C (equal above 2000 ft, the low-altitude ratio below 1000 ft).
    seed : int or None
        The random generator's seed (numpy PCG64); None draws a fresh one (the run
        reports it).
    """

    intensity: Intensity | None = None
    sigma_w_ft_s: float | None = None
    seed: int | None = None

    def __post_init__(self) -> None:
        if (self.intensity is None) == (self.sigma_w_ft_s is None):
            raise ParameterError("turbulence", "give a level (light, moderate, severe) or an intensity, one of them")
        if self.intensity is not None and self.intensity not in INTENSITIES:
            raise ParameterError("turbulence", f"expected light, moderate or severe, got {self.intensity!r}")
        if self.sigma_w_ft_s is not None and not (math.isfinite(self.sigma_w_ft_s) and self.sigma_w_ft_s > 0):
            raise ParameterError("turbulence", f"expected a positive intensity, got {self.sigma_w_ft_s:g} ft/s")
        if self.seed is not None and not 0 <= self.seed < 2**63:
            raise ParameterError("seed", f"expected a whole number from 0 to 2^63 - 1, got {self.seed}")


@dataclass(frozen=True)
class DrydenParameters:
    """Intensities (ft/s) and scale lengths (ft) at one height, and which rule gave them."""

    sigma_u_ft_s: float
    sigma_w_ft_s: float
    L_u_ft: float
    L_w_ft: float
    h_ft: float
    regime: Literal["low altitude", "transition", "medium/high altitude"]


def _low(h: float, sigma_w: float | None, intensity: str | None) -> tuple[float, float, float, float]:
    h = max(h, MIN_HEIGHT_FT)
    base = 0.177 + 0.000823 * h
    s_w = sigma_w if sigma_w is not None else 0.1 * W20_KT[str(intensity)] * FT_S_PER_KT
    return s_w / base**0.4, s_w, h / base**1.2, h


def _high(h: float, sigma_w: float | None, intensity: str | None) -> tuple[float, float, float, float]:
    s = sigma_w if sigma_w is not None else float(np.interp(h, POE_HEIGHTS_FT, POE_SIGMA_FT_S[str(intensity)]))
    return s, s, HIGH_SCALE_FT, HIGH_SCALE_FT


def dryden_parameters(h_ft: float, turbulence: Turbulence) -> DrydenParameters:
    """sigma_u, sigma_w, L_u, L_w at height `h_ft` (MIL-F-8785C 3.7.2-3.7.3; see the module notes)."""
    if not (math.isfinite(h_ft) and h_ft > 0):
        raise ParameterError("h_ft", f"expected a height above the ground, got {h_ft:g} ft")
    s, lvl = turbulence.sigma_w_ft_s, turbulence.intensity
    if h_ft < LOW_LIMIT_FT:
        return DrydenParameters(*_low(h_ft, s, lvl), h_ft=h_ft, regime="low altitude")
    if h_ft >= HIGH_LIMIT_FT:
        return DrydenParameters(*_high(h_ft, s, lvl), h_ft=h_ft, regime="medium/high altitude")
    f = (h_ft - LOW_LIMIT_FT) / (HIGH_LIMIT_FT - LOW_LIMIT_FT)
    lo, hi = _low(LOW_LIMIT_FT, s, lvl), _high(HIGH_LIMIT_FT, s, lvl)
    su, sw, lu, lw = (a + f * (b - a) for a, b in zip(lo, hi, strict=True))
    return DrydenParameters(su, sw, lu, lw, h_ft=h_ft, regime="transition")


def dryden_psd_u(omega_rad_s: ArrayLike, sigma_ft_s: float, L_ft: float, V_ft_s: float) -> NDArray:
    """Phi_u(omega), one-sided, (ft/s)^2 per rad/s (module notes)."""
    T = L_ft / V_ft_s
    w = np.asarray(omega_rad_s, dtype=float)
    return np.asarray(sigma_ft_s**2 * 2.0 * T / math.pi / (1.0 + (T * w) ** 2))


def dryden_psd_w(omega_rad_s: ArrayLike, sigma_ft_s: float, L_ft: float, V_ft_s: float) -> NDArray:
    """Phi_w(omega), one-sided, (ft/s)^2 per rad/s (module notes)."""
    T = L_ft / V_ft_s
    x = T * np.asarray(omega_rad_s, dtype=float)
    return np.asarray(sigma_ft_s**2 * T / math.pi * (1.0 + 3.0 * x**2) / (1.0 + x**2) ** 2)


def forming_filter(component: Literal["u", "w"], sigma_ft_s: float, T_s: float) -> tuple[NDArray, NDArray, NDArray]:
    """(A, B, C) of the forming filter x' = A x + B n, y = C x (unit white noise n)."""
    a = 1.0 / T_s
    if component == "u":
        return np.array([[-a]]), np.array([1.0]), np.array([sigma_ft_s * math.sqrt(2.0 * T_s) * a])
    k = sigma_ft_s * math.sqrt(T_s) / T_s**2
    return (np.array([[0.0, 1.0], [-a * a, -2.0 * a]]), np.array([0.0, 1.0]),
            np.array([k, k * math.sqrt(3.0) * T_s]))


def discretize(A: NDArray, B: NDArray, dt_s: float) -> tuple[NDArray, NDArray]:
    """Exact sampling of x' = A x + B n: x_k+1 = Phi x_k + e_k, cov(e_k) = Q (Van Loan)."""
    from scipy.linalg import expm

    n = A.shape[0]
    m = np.zeros((2 * n, 2 * n))
    m[:n, :n], m[:n, n:], m[n:, n:] = -A, np.outer(B, B), A.T
    e = expm(m * dt_s)
    phi = e[n:, n:].T
    q = phi @ e[:n, n:]
    return phi, 0.5 * (q + q.T)


def _series(component: Literal["u", "w"], sigma: float, T: float, dt: float, n: int,
            noise: NDArray) -> NDArray:
    """The last `n` samples, every dt, of the exactly discretized forming filter started at rest.

    x_k+1 = Phi x_k + R n_k with R R^T = Q (the integrated noise covariance) and y_k = C x_k;
    `noise` (one column per filter state) is longer than `n` by the burn-in.
    """
    A, B, C = forming_filter(component, sigma, T)
    phi, q = discretize(A, B, dt)
    vals, vecs = np.linalg.eigh(q)
    root = vecs * np.sqrt(np.clip(vals, 0.0, None))  # e_k = root @ n_k
    drive = noise @ root.T  # (m, states)
    y = np.empty(noise.shape[0])
    if phi.shape[0] == 1:
        a, c, x = float(phi[0, 0]), float(C[0]), 0.0
        for k, e in enumerate(drive[:, 0].tolist()):
            y[k] = c * x
            x = a * x + e
        return y[-n:]
    (p11, p12), (p21, p22) = phi.tolist()
    c1, c2 = C.tolist()
    x1 = x2 = 0.0
    for k, (e1, e2) in enumerate(drive.tolist()):
        y[k] = c1 * x1 + c2 * x2
        x1, x2 = p11 * x1 + p12 * x2 + e1, p21 * x1 + p22 * x2 + e2
    return y[-n:]


@dataclass(frozen=True, eq=False)
class TurbulenceSeries:
    """One realization of the turbulence on a fixed grid, and its smooth interpolant.

    Attributes
    ----------
    turbulence : Turbulence
        As asked (with `seed` the seed actually used).
    parameters : DrydenParameters
    V_ft_s : float
        The airspeed that turns the spatial spectra into temporal ones.
    step_s : float
        Internal sampling step.
    u_ft_s, w_ft_s : ndarray
        The samples at 0, step, 2 step, ... (u headwind +, w up +).
    """

    turbulence: Turbulence
    parameters: DrydenParameters
    V_ft_s: float
    step_s: float
    u_ft_s: NDArray
    w_ft_s: NDArray

    @property
    def seed(self) -> int:
        assert self.turbulence.seed is not None
        return self.turbulence.seed

    def sample(self, t_s: ArrayLike) -> tuple[NDArray, NDArray]:
        """u and w at times `t_s` (the interpolant)."""
        t = np.asarray(t_s, dtype=float)
        return _hermite(self.u_ft_s, self.step_s, t)[0], _hermite(self.w_ft_s, self.step_s, t)[0]

    def sample_with_rates(self, t_s: ArrayLike) -> tuple[NDArray, NDArray, NDArray, NDArray]:
        """u, w and their time derivatives at `t_s` (the interpolant's)."""
        t = np.asarray(t_s, dtype=float)
        u, du = _hermite(self.u_ft_s, self.step_s, t)
        w, dw = _hermite(self.w_ft_s, self.step_s, t)
        return u, w, du, dw

    def evaluator(self) -> Callable[[float], tuple[float, float, float, float]]:
        """A fast scalar ``f(t) -> (u, w, du/dt, dw/dt)`` for the integrator (Python floats)."""
        return _ScalarHermite(self.u_ft_s, self.w_ft_s, self.step_s)


def hermite_slopes(y: NDArray, dt: float) -> NDArray:
    """The interpolant's slopes at the samples `y` (spacing `dt`): central differences, one-sided at the ends."""
    m = np.empty_like(y)
    m[1:-1] = (y[2:] - y[:-2]) / (2.0 * dt)
    m[0] = (y[1] - y[0]) / dt
    m[-1] = (y[-1] - y[-2]) / dt
    return m


def _hermite(y: NDArray, dt: float, t: NDArray) -> tuple[NDArray, NDArray]:
    """The C1 cubic Hermite interpolant with central-difference slopes, and its derivative."""
    m = hermite_slopes(y, dt)
    x = np.clip(t / dt, 0.0, y.size - 1.0)
    k = np.minimum(np.floor(x).astype(int), y.size - 2)
    s = x - k
    h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2
    value = h00 * y[k] + h10 * dt * m[k] + h01 * y[k + 1] + h11 * dt * m[k + 1]
    d00, d10, d01, d11 = 6 * s**2 - 6 * s, 3 * s**2 - 4 * s + 1, -6 * s**2 + 6 * s, 3 * s**2 - 2 * s
    rate = (d00 * y[k] + d01 * y[k + 1]) / dt + d10 * m[k] + d11 * m[k + 1]
    return value, rate


class _ScalarHermite:
    """The same interpolant as :func:`_hermite`, on Python floats (the integrator's per-call path)."""

    def __init__(self, u: NDArray, w: NDArray, dt: float) -> None:
        self.u, self.w = u.tolist(), w.tolist()
        self.mu, self.mw = hermite_slopes(u, dt).tolist(), hermite_slopes(w, dt).tolist()
        self.dt = dt
        self.last = len(self.u) - 2

    def __call__(self, t: float) -> tuple[float, float, float, float]:
        dt = self.dt
        x = min(max(t / dt, 0.0), self.last + 1.0)
        k = min(int(x), self.last)
        s = x - k
        s2, s3 = s * s, s * s * s
        h00, h10, h01, h11 = 2 * s3 - 3 * s2 + 1, (s3 - 2 * s2 + s) * dt, -2 * s3 + 3 * s2, (s3 - s2) * dt
        d00, d10, d01, d11 = (6 * s2 - 6 * s) / dt, 3 * s2 - 4 * s + 1, (-6 * s2 + 6 * s) / dt, 3 * s2 - 2 * s
        u, w, mu, mw = self.u, self.w, self.mu, self.mw
        return (h00 * u[k] + h10 * mu[k] + h01 * u[k + 1] + h11 * mu[k + 1],
                h00 * w[k] + h10 * mw[k] + h01 * w[k + 1] + h11 * mw[k + 1],
                d00 * u[k] + d10 * mu[k] + d01 * u[k + 1] + d11 * mu[k + 1],
                d00 * w[k] + d10 * mw[k] + d01 * w[k + 1] + d11 * mw[k + 1])


def internal_step(parameters: DrydenParameters, V_ft_s: float, duration_s: float) -> float:
    """The generation step: T/20 within [MIN_STEP_S, MAX_STEP_S], and coarse enough for MAX_SERIES samples."""
    T = min(parameters.L_u_ft, parameters.L_w_ft) / V_ft_s
    return max(min(MAX_STEP_S, max(MIN_STEP_S, T / 20.0)), duration_s / (MAX_SERIES - 3))


def realize(turbulence: Turbulence, h_ft: float, V_ft_s: float, duration_s: float,
            step_s: float | None = None) -> TurbulenceSeries:
    """Generate the u and w turbulence for 0 <= t <= `duration_s` (one realization, from the seed).

    Parameters
    ----------
    turbulence : Turbulence
    h_ft, V_ft_s : float
        The height (scale lengths and intensities) and the airspeed (spatial -> temporal).
    duration_s : float
    step_s : float, optional
        Internal step (default :func:`internal_step`).

    Notes
    -----
    Same seed, same numpy: the same samples, bit for bit. The random numbers are drawn in
    one fixed order (u's noise, then w's two noise columns) from ``numpy.random.default_rng(seed)``.
    """
    if not (math.isfinite(V_ft_s) and V_ft_s > 0):
        raise ParameterError("V_ft_s", f"expected a positive airspeed, got {V_ft_s:g} ft/s")
    seed = turbulence.seed if turbulence.seed is not None else secrets.randbelow(2**31)
    par = dryden_parameters(h_ft, turbulence)
    dt = internal_step(par, V_ft_s, duration_s) if step_s is None else float(step_s)
    n = math.ceil(duration_s / dt) + 3
    rng = np.random.default_rng(seed)
    T_u, T_w = par.L_u_ft / V_ft_s, par.L_w_ft / V_ft_s
    burn_u, burn_w = math.ceil(BURN_IN * T_u / dt), math.ceil(BURN_IN * T_w / dt)
    noise_u = rng.standard_normal((n + burn_u, 1))
    noise_w = rng.standard_normal((n + burn_w, 2))
    u = _series("u", par.sigma_u_ft_s, T_u, dt, n, noise_u) if par.sigma_u_ft_s > 0 else np.zeros(n)
    w = _series("w", par.sigma_w_ft_s, T_w, dt, n, noise_w) if par.sigma_w_ft_s > 0 else np.zeros(n)
    used = Turbulence(turbulence.intensity, turbulence.sigma_w_ft_s, seed)
    return TurbulenceSeries(turbulence=used, parameters=par, V_ft_s=V_ft_s, step_s=dt, u_ft_s=u, w_ft_s=w)

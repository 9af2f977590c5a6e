"""The start scan of the trim (``trim_starts``): its shortcuts change no number.

The scan guesses the trim unknowns on an alpha grid by fixed-point sweeps and brackets
the trims by the sign of the equation left over. Its shortcuts (terms computed once,
sweeps stopped where another would repeat the last one exactly, the left-over equation
from the last sweep's coefficients, a single condition given as floats) must give the
very numbers of the plain computation: checked here bit for bit against the plain
sweeps and against :func:`aerotool.core.dynamics.trim_residuals`.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from aerotool.core import trim_starts
from aerotool.core.dynamics import trim_residuals
from aerotool.core.trim_spec import TrimSpec
from aerotool.model.loader import load_aircraft

DEG = math.pi / 180
RHO = 2.2e-3
LEFT_OVER = {("V", "elevator"): 0, ("elevator", "throttle"): 1, ("gamma", "elevator"): 1}


def _aircraft():
    c, t, s = (load_aircraft(name) for name in ("cessna182", "transport", "cessna182-stall"))
    no_arm = replace(t, propulsion=replace(t.propulsion, thrust_moment_arm_ft=0.0))
    return [c.with_cm(0.05, 0.02), t.with_cm(-0.25), s, no_arm]


def _specs(power: bool) -> list[TrimSpec]:
    th, V = (100.0, 180.0) if power else (0.3, 500.0)
    return [TrimSpec.level(throttle=th), TrimSpec.level(V_ft_s=V), TrimSpec.glide(), TrimSpec.glide(gamma_rad=-4 * DEG),
            TrimSpec(V_ft_s=V, gamma_rad=2 * DEG, exact_moment=True), TrimSpec(throttle=th, gamma_rad=3 * DEG),
            TrimSpec(V_ft_s=V, gamma_rad=0.0, load_factor=2.5), TrimSpec(elevator_rad=-3 * DEG, throttle=th),
            TrimSpec(V_ft_s=V, elevator_rad=-2 * DEG), TrimSpec(gamma_rad=-3 * DEG, elevator_rad=-2 * DEG),
            TrimSpec(V_ft_s=V, throttle=th, exact_moment=True)]


def _conditions(spec: TrimSpec, n: int = 6) -> tuple[dict[str, np.ndarray], np.ndarray]:
    """`n` conditions around the spec's values (arrays of shape (n, 1)) and cg positions."""
    spread = np.linspace(0.8, 1.2, n)[:, None]
    fixed = {k: np.full((n, 1), v) * (spread if v else 1.0) + (0.0 if v else np.linspace(-0.02, 0.02, n)[:, None])
             for k, v in spec.fixed.items()}
    return fixed, np.linspace(-0.1, 0.1, n)[:, None]


def _cases():
    for ac in _aircraft():
        for spec in _specs(ac.propulsion.model == "power"):
            yield ac, spec


def test_reduced_residual_is_the_left_over_equation_of_trim_residuals():
    """At the guessed points, the reduced residual is (4.17)'s left-over equation over W (or W cbar), bit for bit."""
    for ac, spec in _cases():
        fixed, x = _conditions(spec)
        for branch in (1.0, -1.0):
            with np.errstate(all="ignore"):
                u, red = trim_starts.guess(ac, spec, trim_starts.ALPHA_GRID_RAD[None, :], fixed, RHO, x, branch)
                v = {k: np.broadcast_to(f, red.shape) for k, f in fixed.items()}
                v.update(zip(("alpha", *spec.unknowns), np.moveaxis(u, -1, 0)))
                r = trim_residuals(ac, v["V"], v["alpha"], v["gamma"], v["elevator"], v["throttle"], RHO,
                                   spec.exact_moment, x_cm=x, load_factor=spec.load_factor)
            k = LEFT_OVER.get(spec.unknowns, 2)
            expected = r[k] / (ac.weight_lb * (ac.chord_ft if k == 2 else 1.0))
            assert np.isfinite(red).sum() > 10, (ac.name, spec)
            assert np.array_equal(red, expected, equal_nan=True), (ac.name, spec)


def test_stopping_the_sweeps_early_changes_no_number(monkeypatch):
    """Where the sweeps stop because another would repeat the last, all GUESS_SWEEPS sweeps give the same bits."""
    with np.errstate(all="ignore"):
        short = [trim_starts.starts(ac, spec, *_args(spec)) for ac, spec in _cases()]
        monkeypatch.setattr(trim_starts._Sweeps, "_settled", lambda self, values: False)
        full = [trim_starts.starts(ac, spec, *_args(spec)) for ac, spec in _cases()]
    stopped = 0
    for a, b in zip(short, full):
        assert np.array_equal(a, b, equal_nan=True)
        stopped += 1
    assert stopped == len(full)


def _args(spec: TrimSpec) -> tuple[dict[str, np.ndarray], float, np.ndarray]:
    fixed, x = _conditions(spec)
    return fixed, RHO, x


def test_the_sweeps_do_stop_early_where_they_may():
    """The shortcut is taken: a fixed speed and a thrust without moment settle after one sweep."""
    ac = load_aircraft("cessna182")
    fixed, x = _conditions(TrimSpec.level(V_ft_s=150.0))
    for spec, settles in [(TrimSpec.level(V_ft_s=150.0), True), (TrimSpec(V_ft_s=150.0, throttle=90.0), True),
                          (TrimSpec.level(throttle=90.0), False)]:
        f = {k: fixed["V"] if k == "V" else np.full_like(fixed["V"], v) for k, v in spec.fixed.items()}
        sweeps = trim_starts._Sweeps(ac, spec, trim_starts.ALPHA_GRID_RAD[None, :], f, RHO, x, 1.0)
        with np.errstate(all="ignore"):
            sweeps.run()
        assert sweeps.settled is settles


def test_one_condition_as_floats_is_its_row_of_the_batch():
    """trim() scans one condition with floats for the fixed values; the batch has (n, 1) arrays: same starts."""
    for ac, spec in _cases():
        fixed, x = _conditions(spec)
        with np.errstate(all="ignore"):
            batch = trim_starts.starts(ac, spec, fixed, RHO, x)
            for i in range(x.shape[0]):
                one = trim_starts.starts(ac, spec, {k: float(v[i, 0]) for k, v in fixed.items()}, RHO, float(x[i, 0]))
                assert np.array_equal(one[0], batch[i], equal_nan=True), (ac.name, spec, i)


def test_a_close_pair_of_roots_gets_starts_on_both_sides_of_its_dip():
    """Just above the speed where the stalling wing's two level-flight roots merge (near CL_max, no sign change
    on the grid between them), the scan starts on both sides of the dip of |reduced|."""
    ac = load_aircraft("cessna182-stall")
    spec = TrimSpec.level(V_ft_s=94.07)
    with np.errstate(all="ignore"):
        s = trim_starts.starts(ac, spec, spec.fixed, 2.377e-3, 0.0)[0]
    dip = s[:2]
    assert np.isfinite(dip).all()
    assert 14 * DEG < dip[0, 0] < dip[1, 0] < 18 * DEG
    assert dip[1, 0] - dip[0, 0] == pytest.approx(1.0 * DEG)  # the grid neighbours of the minimum

"""cg sweeps in chunks (issue 12): the same numbers as one whole sweep, and the static roots checked directly.

References: the sweep computed in one piece (a different path: one batch, no joining), the
closed form of the approximate static trim, and the moment about the cm evaluated at the
roots the exact static sweep finds.
"""

from __future__ import annotations

import numpy as np
import pytest

from aerotool.core import aero as ae
from aerotool.core import sweep as sw
from aerotool.core.errors import ParameterError
from aerotool.core.sweep import cm_sweep, join_sweeps, static_sweep, sweep_chunks
from aerotool.core.trim_spec import TrimSpec

LEVEL_100HP = TrimSpec.level(throttle=100.0)


def assert_same(a: sw.CmSweep, b: sw.CmSweep) -> None:
    """Every per-position array equal bit for bit (NaN where the other is NaN), and the same description."""
    for name in sw.POINT_FIELDS:
        assert np.array_equal(getattr(a, name), getattr(b, name), equal_nan=True), name
    assert (a.aircraft, a.kind, a.x_np, a.spec, a.no_trim_reason) == (b.aircraft, b.kind, b.x_np, b.spec,
                                                                      b.no_trim_reason)


@pytest.mark.parametrize(("spec", "exact", "elevator"), [
    (None, False, 0.0),          # the closed form
    (None, True, 0.03),          # roots on a grid, refined
    (LEVEL_100HP, False, 0.0),   # the full trim
])
def test_chunks_joined_are_the_whole_sweep(cessna, spec, exact, elevator):
    xs = np.round(np.arange(-0.3, 0.3001, 0.013), 10)  # 47 positions, the neutral point among the gaps
    whole = cm_sweep(cessna, xs, spec, 0.0, elevator, exact)
    parts = list(sweep_chunks(cessna, xs, spec, 0.0, elevator, exact, chunk=5))
    assert [p.x_cm.size for p in parts] == [5] * 9 + [2]
    assert_same(join_sweeps(parts), whole)
    assert (whole.n_solutions > 0).any()
    assert (whole.n_solutions == 0).any() == (spec is None)  # the static trim has none at the neutral point


def test_the_exact_static_roots_do_not_depend_on_the_batch(cessna, monkeypatch):
    xs = np.linspace(-0.3, 0.3, 61)
    whole = static_sweep(cessna, xs, 0.0, exact_moment=True)
    monkeypatch.setattr(sw, "CHUNK", 7)
    batched = static_sweep(cessna, xs, 0.0, exact_moment=True)
    assert_same(batched, whole)
    ok = whole.n_solutions > 0
    # each root makes the exact moment about its cm (3.17) vanish
    cm = ae.moment_coefficient(cessna.aero, whole.alpha_rad[ok], 0.0, xs[ok], cessna.z_cm, exact=True)
    assert np.abs(cm).max() < 1e-12


def test_the_approximate_static_sweep_is_the_closed_form(cessna):
    xs = np.array([-0.1, 0.0, 0.2])
    a = cessna.aero
    (s,) = sweep_chunks(cessna, xs, chunk=10)
    expected = -(a.CM0 - a.CL0 * xs) / (a.CM_alpha - a.CL_alpha * xs)  # CM0 + CMa alpha - CL x = 0 (3.20)
    assert np.allclose(s.alpha_rad, expected, rtol=1e-14, atol=0)


def test_progress_counts_the_whole_sweep(cessna):
    calls: list[tuple[float, float]] = []
    xs = np.linspace(-0.1, 0.2, 23)
    list(sweep_chunks(cessna, xs, LEVEL_100HP, chunk=10, progress=lambda d, t: calls.append((d, t))))
    assert calls[-1] == (23, 23) and all(t == 23 for _, t in calls)
    assert [d for d, _ in calls] == sorted(d for d, _ in calls)


def test_take_picks_rows(cessna):
    s = static_sweep(cessna, np.array([0.0, 0.1, 0.2, 0.3]))
    part = s.take([3, 1])
    assert part.x_cm.tolist() == [0.3, 0.1]
    assert part.alpha_rad.tolist() == [s.alpha_rad[3], s.alpha_rad[1]]
    assert s.take(np.arange(0)).x_cm.size == 0 and s.take([]).x_np == s.x_np


def test_bad_chunks_name_the_parameter(cessna, transport):
    for bad in (0, -3, 2.5, True):
        with pytest.raises(ParameterError) as info:
            next(sweep_chunks(cessna, [0.0, 0.1], chunk=bad))
        assert info.value.parameter == "chunk"
    with pytest.raises(ParameterError) as info:
        join_sweeps([])
    assert info.value.parameter == "parts"
    with pytest.raises(ParameterError) as info:  # chunks of two different sweeps
        join_sweeps([static_sweep(cessna, [0.0]), static_sweep(transport, [0.0])])
    assert info.value.parameter == "parts"

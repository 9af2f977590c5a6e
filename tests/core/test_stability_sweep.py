"""The batched eigenvalue path of the stability sweep, and the reuse of a sweep's trims.

References are independent of the batched complex-step path: single-point trims of the
aircraft moved to each cg (``with_cm``), central-difference Jacobians of the state
derivative written here, and numpy's eigenvalues of those.
"""

from __future__ import annotations

import numpy as np
import pytest

from aerotool.core import stability_sweep as ss
from aerotool.core.dynamics import state_derivative
from aerotool.core.errors import ParameterError
from aerotool.core.stability_sweep import stability_sweep, trim_eigenvalues
from aerotool.core.sweep import full_sweep
from aerotool.core.trim import solve_batch, trim
from aerotool.core.trim_spec import TrimSpec

TRANSPORT_LEVEL = TrimSpec(gamma_rad=0.0, throttle=0.3)
CESSNA_CLIMB = TrimSpec(V_ft_s=200.0, gamma_rad=0.05, exact_moment=True)


def fd_eigenvalues(ac, spec):
    """Eigenvalues of the 4-state model by central differences about a single-point trim."""
    p = trim(ac, spec).solution
    x0 = np.array([p.V_ft_s, p.alpha_rad, p.theta_rad, 0.0, 0.0, 0.0])
    steps = np.array([1e-4 * x0[0], 1e-6, 1e-6, 1e-6])
    A = np.empty((4, 4))
    for j in range(4):
        d = np.zeros(6)
        d[j] = steps[j]
        f_plus = state_derivative(ac, x0 + d, p.elevator_rad, p.throttle, spec.exact_moment)
        f_minus = state_derivative(ac, x0 - d, p.elevator_rad, p.throttle, spec.exact_moment)
        A[:, j] = (f_plus - f_minus)[:4] / (2 * steps[j])
    return np.linalg.eigvals(A)


@pytest.mark.parametrize(("name", "spec", "xs"), [
    ("transport", TRANSPORT_LEVEL, [-0.3, -0.25, -0.1, 0.05]),
    ("cessna182", CESSNA_CLIMB, [-0.2, 0.0, 0.2]),
])
def test_batched_eigenvalues_match_single_point_models(request, name, spec, xs):
    ac = request.getfixturevalue("cessna" if name == "cessna182" else "transport")
    b = solve_batch(ac, spec, x_cm=np.array(xs))
    eig = trim_eigenvalues(ac, b, 0.0, spec.exact_moment)
    assert eig.shape == (len(xs), 4)
    for k, x in enumerate(xs):
        ref = fd_eigenvalues(ac.with_cm(x), spec)
        assert np.allclose(np.sort_complex(eig[k]), np.sort_complex(ref), rtol=1e-5, atol=1e-7)
        assert np.all(np.diff(eig[k].real) <= 0)  # sorted by decreasing real part


def test_rows_without_a_trim_are_nan(cessna):
    glide = TrimSpec(throttle=0.0, elevator_rad=0.0)
    b = solve_batch(cessna, glide, x_cm=np.array([0.1, -0.613 / 4.41]))  # no glide at the neutral point
    eig = trim_eigenvalues(cessna, b)
    assert np.isfinite(eig[0]).all() and np.isnan(eig[1]).all()


def test_chunks_do_not_change_the_numbers(transport, monkeypatch):
    b = solve_batch(transport, TRANSPORT_LEVEL, x_cm=np.linspace(-0.4, 0.1, 11))
    whole = trim_eigenvalues(transport, b)
    monkeypatch.setattr(ss, "CHUNK", 3)
    assert np.array_equal(trim_eigenvalues(transport, b), whole)


def test_the_batch_does_not_change_the_sign_of_a_zero(transport, monkeypatch):
    """x_cm = -0.25 has four real roots: alone in a batch, eigvals gives a real array; zeros stay +0.0."""
    b = solve_batch(transport, TRANSPORT_LEVEL, x_cm=np.array([-0.3, -0.25, 0.0]))
    whole = trim_eigenvalues(transport, b)
    monkeypatch.setattr(ss, "CHUNK", 1)
    alone = trim_eigenvalues(transport, b)
    assert (alone[1].imag == 0).all()
    for e in (whole, alone):
        assert not np.signbit(e.real[e.real == 0]).any() and not np.signbit(e.imag[e.imag == 0]).any()


def test_the_sweep_reuses_the_trims_it_is_given(transport, monkeypatch):
    xs = np.arange(-0.4, 0.1001, 0.02)
    own = stability_sweep(transport, TRANSPORT_LEVEL, xs)
    sweep = full_sweep(transport, TRANSPORT_LEVEL, xs)
    sizes: list[int] = []
    real_solve = ss.solve_batch

    def counting(ac, spec, x_cm=None, h_ft=0.0, varying=None):
        sizes.append(np.size(x_cm))
        return real_solve(ac, spec, x_cm=x_cm, h_ft=h_ft, varying=varying)

    monkeypatch.setattr(ss, "solve_batch", counting)
    reused = stability_sweep(transport, TRANSPORT_LEVEL, xs, trims=sweep)
    # only the bisection midpoints (one bracket) and the boundary are trimmed: never the sweep's points
    assert sizes and max(sizes) == 1
    assert np.array_equal(reused.eigenvalues, own.eigenvalues, equal_nan=True)
    assert reused.boundaries == own.boundaries
    assert reused.boundary_x_cm == own.boundary_x_cm


def test_trims_at_other_positions_are_refused(transport):
    sweep = full_sweep(transport, TRANSPORT_LEVEL, [-0.3, -0.2])
    with pytest.raises(ParameterError) as info:
        stability_sweep(transport, TRANSPORT_LEVEL, [-0.3, -0.1], trims=sweep)
    assert info.value.parameter == "trims"


def test_bad_positions_name_the_parameter(transport):
    for bad in ([], [0.0, np.nan], [[0.0, 0.1]]):
        with pytest.raises(ParameterError) as info:
            stability_sweep(transport, TRANSPORT_LEVEL, bad)
        assert info.value.parameter == "x_cm" and "--" not in str(info.value)


def test_chunks_then_boundaries_are_the_whole_stability_sweep(transport):
    """What sweep-cm streams: per-chunk eigenvalues, then the boundary from every position's max Re."""
    from aerotool.core.stability_sweep import dynamic_boundaries, join_stability, point_stability
    from aerotool.core.sweep import sweep_chunks

    xs = np.round(np.arange(-0.4, 0.1001, 0.02), 10)
    whole = stability_sweep(transport, TRANSPORT_LEVEL, xs)
    parts = [point_stability(transport, TRANSPORT_LEVEL, s) for s in sweep_chunks(transport, xs, TRANSPORT_LEVEL,
                                                                                   chunk=4)]
    assert all(p.boundaries == () and np.isnan(p.boundary_x_cm) for p in parts)
    max_re = np.concatenate([p.max_real_rad_s for p in parts])
    boundaries, boundary = dynamic_boundaries(transport, TRANSPORT_LEVEL, xs, max_re)
    assert boundaries == whole.boundaries and boundary == whole.boundary_x_cm
    assert boundary == pytest.approx(-0.2481, abs=1e-4)  # exercise 19 (b), docs/exercises.md
    joined = join_stability(parts, boundaries, boundary)
    for name in ss.POINT_FIELDS:
        assert np.array_equal(getattr(joined, name), getattr(whole, name), equal_nan=True), name
    assert joined.take([0, 2]).x_cm.tolist() == [xs[0], xs[2]]


def test_boundaries_need_one_max_re_per_position(transport):
    from aerotool.core.stability_sweep import dynamic_boundaries, join_stability

    with pytest.raises(ParameterError) as info:
        dynamic_boundaries(transport, TRANSPORT_LEVEL, [-0.3, -0.2], [0.1])
    assert info.value.parameter == "max_real_rad_s"
    with pytest.raises(ParameterError) as info:
        join_stability([])
    assert info.value.parameter == "parts"

"""The short-axis reductions give what numpy's own reductions give, bit for bit."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from aerotool.core.last_axis import all_last, finite_last, max_last, norm_last

FLOATS = st.floats(allow_nan=True, allow_infinity=True, width=64) | st.sampled_from([0.0, -0.0, 1e308, 5e-324])
ARRAYS = hnp.arrays(np.float64, hnp.array_shapes(min_dims=1, max_dims=3, min_side=1, max_side=5), elements=FLOATS)


@given(ARRAYS)
def test_like_numpy(a):
    with np.errstate(all="ignore"):
        np.testing.assert_array_equal(all_last(a > 0), (a > 0).all(axis=-1))
        np.testing.assert_array_equal(finite_last(a), np.isfinite(a).all(axis=-1))
        got, expected = np.atleast_1d(max_last(a)), np.atleast_1d(a.max(axis=-1))
        both_nan = np.isnan(got) & np.isnan(expected)
        np.testing.assert_array_equal(np.isnan(got), np.isnan(expected))
        np.testing.assert_array_equal(got.view(np.int64)[~both_nan], expected.view(np.int64)[~both_nan])  # -0.0


@given(hnp.arrays(np.float64, st.tuples(st.integers(1, 50), st.just(3)),
                  elements=st.floats(-1e150, 1e150) | st.sampled_from([np.inf, -np.inf, np.nan, 0.0, -0.0])))
def test_norm_sums_in_order(a):
    """The order of trim_scalar's norm (a0^2 + a1^2) + a2^2, and numpy's norm to rounding."""
    with np.errstate(all="ignore"):
        got = norm_last(a)
        expected = np.sqrt((a[:, 0] * a[:, 0] + a[:, 1] * a[:, 1]) + a[:, 2] * a[:, 2])
        np.testing.assert_array_equal(got.view(np.int64), expected.view(np.int64))  # bit for bit (NaN: the same)
        np.testing.assert_allclose(got, np.linalg.norm(a, axis=-1), rtol=1e-15)  # numpy's, to rounding


def test_an_empty_last_axis_is_refused():
    with pytest.raises(ValueError, match="last axis"):
        all_last(np.zeros((3, 0), dtype=bool))

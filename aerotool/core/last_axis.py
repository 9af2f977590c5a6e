"""Reductions over a short last axis (a trim's three equations, or its three unknowns), column by column.

numpy reduces a short last axis one tiny reduction per row: ``b.all(axis=-1)`` of an
``(n, 3)`` array costs ten times the three element-wise operations on its columns that give
the same answer. The trim solver reduces such arrays at every Newton step, so it uses these.
The boolean reductions and the maximum give exactly what numpy's give (NaN propagates
through the maximum, signed zeros as numpy keeps them). The norm sums the squares left to
right, as :mod:`aerotool.core.trim_scalar` does for one condition (numpy's own may add them in
another order, a rounding apart); it overflows to inf as numpy's does. For real arrays.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


def _columns(a: NDArray) -> list[NDArray]:
    if a.ndim == 0 or a.shape[-1] == 0:
        raise ValueError("a: expected an array with a last axis of at least one element")
    return [a[..., i] for i in range(a.shape[-1])]


def all_last(b: NDArray) -> NDArray:
    """``b.all(axis=-1)`` of a boolean array."""
    columns = _columns(np.asarray(b, dtype=bool))
    out = columns[0].copy()
    for c in columns[1:]:
        out &= c
    return out


def finite_last(a: NDArray) -> NDArray:
    """``np.isfinite(a).all(axis=-1)``."""
    columns = _columns(np.asarray(a))
    out = np.isfinite(columns[0])
    for c in columns[1:]:
        out &= np.isfinite(c)
    return out


def max_last(a: NDArray) -> NDArray:
    """``a.max(axis=-1)`` (NaN where any element is NaN)."""
    columns = _columns(np.asarray(a))
    out = columns[0].copy()
    for c in columns[1:]:
        np.maximum(out, c, out=out)
    return out


def norm_last(a: NDArray) -> NDArray:
    """The Euclidean norm over the last axis, sqrt(a0^2 + a1^2 + ...) summed left to right."""
    columns = _columns(np.asarray(a, dtype=float))
    out = columns[0] * columns[0]
    for c in columns[1:]:
        out += c * c
    return np.sqrt(out)

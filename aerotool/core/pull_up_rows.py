"""The pull-up quantities of many trims at once: the pitch rate and the elevator per g of each row.

A steady pull-up at the bottom of the manoeuvre (notes 4.16 with alpha-dot = 0, gamma = 0)
flies at the pitch rate q = (n - 1) g / V. Its elevator per g at the row's speed is the
elevator change from level flight (1 g) to n g at that same V, divided by n - 1: what
:func:`aerotool.core.trim.trim` reports as ``elevator_per_g_rad`` for one condition, here
for every row of a :class:`~aerotool.core.trim.TrimRows` with one batched level-flight solve.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from aerotool.core.aircraft import Aircraft
from aerotool.core.trim import CHUNK, TrimRows, solve_batch


@dataclass(frozen=True)
class PullUpRows:
    """Per row of a trim of many conditions: load factor, pitch rate, elevator per g (internal units).

    Attributes
    ----------
    load_factor : float
        n (g), the same for every row.
    q_rad_s : ndarray
        (n - 1) g / V; NaN where the row has no trim.
    elevator_per_g_rad : ndarray
        (el(n) - el(1)) / (n - 1) at the row's V; NaN where the row has no trim, where level
        flight at that speed has none, and at n = 1 (no pull-up: the slope is not defined by one point).
    """

    load_factor: float
    q_rad_s: NDArray
    elevator_per_g_rad: NDArray


def pull_up_rows(ac: Aircraft, rows: TrimRows, h_ft: float = 0.0) -> PullUpRows:
    """The pitch rate and elevator per g of every row of `rows` (trims of `ac` at height `h_ft`).

    Parameters
    ----------
    ac : Aircraft
        The aircraft `rows` were trimmed for (its mass centre where ``rows.x_cm`` is the same).
    rows : TrimRows
        Trims with the load factor ``rows.spec.load_factor`` (gamma 0 when it is not 1).
    h_ft : float
        The height of the trims (ft), for the density of the level-flight trims.

    Returns
    -------
    PullUpRows
        Row ``i`` holds what :func:`aerotool.core.trim.trim` gives for that one condition
        (``solution.q_rad_s`` and ``elevator_per_g_rad``).
    """
    n_g = float(rows.spec.load_factor)
    V = np.where(rows.solved, rows.V_ft_s, np.nan)
    with np.errstate(all="ignore"):
        q = (n_g - 1.0) * ac.gravity_ft_s2 / V
    per_g = np.full(len(rows), np.nan)
    todo = np.flatnonzero(rows.solved) if n_g != 1.0 else np.empty(0, dtype=int)
    if todo.size:
        level = replace(rows.spec, V_ft_s=float(V[todo[0]]), gamma_rad=0.0, elevator_rad=None, throttle=None,
                        load_factor=1.0)
        for start in range(0, todo.size, CHUNK):
            part = todo[start:start + CHUNK]
            batch = solve_batch(ac, level, x_cm=rows.x_cm[part], h_ft=h_ft, varying={"V": V[part]})
            el_level = np.where(batch.n_solutions > 0, batch.elevator_rad, np.nan)
            per_g[part] = (rows.elevator_rad[part] - el_level) / (n_g - 1.0)
    return PullUpRows(n_g, q, per_g)

"""Pull-up quantities of many trims at once against the single trim and the closed form (issue 12).

Each row's pitch rate and elevator per g must be what ``trim()`` gives for that one
condition (a different code path: one condition solved at a time, with its own level-flight
trim), and the elevator per g must follow the linear closed form of
``core.manoeuvre.elevator_per_g`` to the small thrust terms it neglects.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from aerotool.core.aircraft import Aircraft
from aerotool.core.manoeuvre import elevator_per_g
from aerotool.core.pull_up_rows import pull_up_rows
from aerotool.core.trim import trim, trim_many
from aerotool.core.trim_spec import TrimSpec


@pytest.mark.parametrize("n_g", [0.5, 2.0, 3.5])
def test_every_row_is_the_single_trim(cessna: Aircraft, n_g: float) -> None:
    V = np.array([40.0, 150.0, 190.0, 240.0])
    x = np.array([0.0, 0.1, -0.05, 0.0])
    spec = TrimSpec(V_ft_s=150.0, gamma_rad=0.0, load_factor=n_g)
    rows = trim_many(cessna, spec, {"V_ft_s": V}, x, h_ft=3000.0)
    pull = pull_up_rows(cessna, rows, 3000.0)
    assert pull.load_factor == n_g
    for i in range(V.size):
        if not rows.solved[i]:  # 40 ft/s: no trim, nothing to report
            assert math.isnan(pull.q_rad_s[i]) and math.isnan(pull.elevator_per_g_rad[i])
            continue
        one = trim(replace(cessna, x_cm=float(x[i])), replace(spec, V_ft_s=float(V[i])), 3000.0)
        assert pull.q_rad_s[i] == pytest.approx(one.solution.q_rad_s, rel=1e-14)
        assert pull.q_rad_s[i] == pytest.approx((n_g - 1.0) * 32.2 / V[i], rel=1e-14)
        assert one.elevator_per_g_rad is not None
        assert pull.elevator_per_g_rad[i] == pytest.approx(one.elevator_per_g_rad, rel=1e-9, abs=1e-12)
    assert not rows.solved[0] and rows.solved[1:].all()


def test_elevator_per_g_follows_the_closed_form(cessna: Aircraft) -> None:
    """d el/dn = CL_alpha (W / qbar S)(x_cm - x_mp) / (CL_alpha CM_el - CM_alpha CL_el), thrust terms aside."""
    V = np.linspace(150.0, 250.0, 6)
    rows = trim_many(cessna, TrimSpec(V_ft_s=150.0, gamma_rad=0.0, load_factor=2.0), {"V_ft_s": V})
    pull = pull_up_rows(cessna, rows)
    closed = elevator_per_g(cessna, V)
    assert pull.elevator_per_g_rad == pytest.approx(closed, rel=0.05)
    assert (pull.elevator_per_g_rad < 0).all()  # trailing edge up per g: the cg is ahead of the manoeuvre point


def test_one_g_has_no_elevator_per_g(cessna: Aircraft) -> None:
    rows = trim_many(cessna, TrimSpec.level(V_ft_s=150.0), {"V_ft_s": np.array([150.0, 200.0])})
    pull = pull_up_rows(cessna, rows)
    assert (pull.q_rad_s == 0.0).all() and np.isnan(pull.elevator_per_g_rad).all()

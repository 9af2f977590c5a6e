"""``rescaled``: the linear model in other units, against the matrices converted entry by entry here."""

from __future__ import annotations

import numpy as np
import pytest
from si_support import FT, HP_KW

from aerotool.core.aircraft import Aircraft
from aerotool.core.errors import ParameterError
from aerotool.core.linear import linearize, rescaled
from aerotool.core.trim_spec import TrimSpec

LEVEL_100HP = TrimSpec(gamma_rad=0.0, throttle=100.0)


def test_si_model_is_the_imperial_model_converted_entry_by_entry(cessna: Aircraft) -> None:
    m = linearize(cessna, LEVEL_100HP, 0.0, ("V", "alpha", "theta", "q", "h"), gust_inputs=True)
    per_state = {"V": FT, "alpha": 1.0, "theta": 1.0, "q": 1.0, "h": FT}  # m/s per ft/s, m per ft
    per_input = {"elevator": 1.0, "throttle": HP_KW, "u_gust": FT, "w_gust": FT, "u_gust_rate": FT,
                 "w_gust_rate": FT}
    si = rescaled(m, [per_state[s] for s in m.states], [per_input[k] for k in m.inputs],
                  ["m/s", "rad", "rad", "rad/s", "m"], ["rad", "kW", "m/s", "m/s", "m/s^2", "m/s^2"])
    for i, row in enumerate(m.states):
        for j, col in enumerate(m.states):  # d(row')/d(col): row's unit up, col's unit down
            assert si.A[i, j] == pytest.approx(m.A[i, j] * per_state[row] / per_state[col], rel=1e-14, abs=0)
        for k, u in enumerate(m.inputs):
            assert si.B[i, k] == pytest.approx(m.B[i, k] * per_state[row] / per_input[u], rel=1e-14, abs=0)
    # the V' row against theta: g in either unit system
    assert m.A[0, 2] == pytest.approx(-32.2, rel=1e-12)
    assert si.A[0, 2] == pytest.approx(-32.2 * FT, rel=1e-12)
    assert si.state_units[0] == "m/s" and si.input_units[1] == "kW"
    eig_si = np.sort_complex(np.linalg.eigvals(si.A))
    assert np.allclose(eig_si, np.sort_complex(m.eigenvalues), rtol=1e-10, atol=1e-12)
    assert si.eigenvalues is m.eigenvalues and si.modes == m.modes and si.trim is m.trim


def test_bad_factors_are_refused(cessna: Aircraft) -> None:
    m = linearize(cessna, LEVEL_100HP)
    with pytest.raises(ParameterError, match="state_scale"):
        rescaled(m, [1.0, 1.0], [1.0, 1.0], m.state_units, m.input_units)
    with pytest.raises(ParameterError, match="input_scale"):
        rescaled(m, [1.0] * 4, [1.0, 0.0], m.state_units, m.input_units)
    with pytest.raises(ParameterError, match="state_units"):
        rescaled(m, [1.0] * 4, [1.0, 1.0], m.state_units[:2], m.input_units)

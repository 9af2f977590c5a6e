"""Responses in other units and at many trims: ``scaled`` against G evaluated here, rows against ``response``."""

from __future__ import annotations

import math

import numpy as np
import pytest
from si_support import FT, HP_KW

from aerotool.core.aircraft import Aircraft
from aerotool.core.errors import ParameterError
from aerotool.core.response import Question, response, response_many, scaled, scaled_transfer_function
from aerotool.core.trim_spec import TrimSpec

LEVEL_100HP = TrimSpec(throttle=100.0, gamma_rad=0.0)


def test_scaled_response_is_the_imperial_one_times_the_factors(cessna: Aircraft) -> None:
    r = response(cessna, LEVEL_100HP, 0.0, "throttle", "V", with_bode=True, step_amplitude=10.0, duration_s=30.0,
                 dt_s=0.1)
    si = scaled(r, FT, HP_KW, "m/s", "kW")
    k = FT / HP_KW  # (m/s per kW) per (ft/s per hp)
    s = np.array([0.05j, 0.3 + 1j, 2.0j])
    assert np.allclose(si.tf.evaluate(s), k * r.tf.evaluate(s), rtol=1e-12)
    # G(s) from the realisation (b, c, d), which the factored form does not use
    for z in s:
        g = si.tf.c @ np.linalg.solve(z * np.eye(si.tf.a.shape[0]) - si.tf.a, si.tf.b) + si.tf.d
        assert g == pytest.approx(k * r.tf.evaluate(np.array([z]))[0], rel=1e-9)
    assert si.tf.dc_gain == pytest.approx(k * r.tf.dc_gain, rel=1e-12)
    assert np.array_equal(si.tf.poles, r.tf.poles) and np.array_equal(si.tf.zeros, r.tf.zeros)
    assert (si.tf.output_unit, si.tf.input_unit, si.tf.gain_unit) == ("m/s", "kW", "m/s per kW")
    assert r.bode is not None and si.bode is not None
    assert np.allclose(si.bode.magnitude_db, r.bode.magnitude_db + 20 * math.log10(k), rtol=0, atol=1e-12)
    assert np.array_equal(si.bode.phase_deg, r.bode.phase_deg)
    assert r.time is not None and si.time is not None
    assert si.time.amplitude == pytest.approx(10.0 * HP_KW, rel=1e-15)
    assert np.allclose(si.time.y, r.time.y * FT, rtol=1e-15, atol=0)
    assert si.time.info.peak == pytest.approx(r.time.info.peak * FT, rel=1e-15)
    assert si.time.info.rise_time_s == r.time.info.rise_time_s
    assert si.time.info.overshoot_pct == r.time.info.overshoot_pct


def test_factors_must_be_positive(cessna: Aircraft) -> None:
    r = response(cessna, LEVEL_100HP)
    with pytest.raises(ParameterError, match="output_factor"):
        scaled_transfer_function(r.tf, 0.0, 1.0, "x", "y")
    with pytest.raises(ParameterError, match="input_factor"):
        scaled_transfer_function(r.tf, 1.0, math.inf, "x", "y")


def test_every_row_is_the_single_response(cessna: Aircraft) -> None:
    speeds = np.array([40.0, 150.0, 200.0])  # 40 ft/s: below any level trim
    x_cm = np.array([0.1, -0.05, 0.0])
    spec = TrimSpec(V_ft_s=150.0, gamma_rad=0.0)
    q = Question("elevator", "theta", None, True, ("step", -1.0), 20.0, 0.05)
    rows = response_many(cessna, spec, {"V_ft_s": speeds}, x_cm, 0.0, q)
    assert len(rows) == 3
    assert rows.results[0] is None and rows.reasons[0]
    for i in (1, 2):
        one = response(cessna.with_cm(float(x_cm[i])), TrimSpec(V_ft_s=float(speeds[i]), gamma_rad=0.0), 0.0,
                       "elevator", "theta", with_bode=True, step_amplitude=-1.0, duration_s=20.0, dt_s=0.05)
        row = rows.results[i]
        assert row is not None and row.tf.states == one.tf.states
        assert np.allclose(row.tf.poles, one.tf.poles, rtol=1e-9)
        assert np.allclose(row.tf.num, one.tf.num, rtol=1e-9)
        assert row.tf.dc_gain == pytest.approx(one.tf.dc_gain, rel=1e-9)
        assert row.bode is not None and one.bode is not None
        assert np.allclose(row.bode.magnitude_db, one.bode.magnitude_db, rtol=0, atol=1e-9)
        assert row.time is not None and one.time is not None
        assert np.allclose(row.time.y, one.time.y, rtol=1e-9, atol=1e-12)
        assert row.trim.x_cm == pytest.approx(float(x_cm[i]))


def test_a_bad_question_is_refused_before_any_trim(cessna: Aircraft) -> None:
    with pytest.raises(ParameterError, match="dt_s"):
        response_many(cessna, LEVEL_100HP, None, None, 0.0, Question("elevator", "q", motion=("step", 1.0), dt_s=-1))
    with pytest.raises(ParameterError, match="output_name"):
        response_many(cessna, LEVEL_100HP, None, None, 0.0, Question("elevator", "p"))

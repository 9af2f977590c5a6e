"""Coefficient tables and neutral-point reports (exercises 14, 16 (a)-(k), 17).

Expectations are hand calculations from the notes' formulas, written out in the test.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from aerotool.core.aircraft import Aero, Aircraft
from aerotool.core.curves import (
    NEUTRAL_TOLERANCE,
    X_CP_CLIP,
    coefficient_table,
    neutral_point_report,
    stability_verdict,
)

DEG = math.pi / 180.0

TRANSPORT = Aircraft(
    name="Transport",
    weight_lb=162000.0,
    pitch_inertia_slug_ft2=4.1e6,
    wing_area_ft2=2170.0,
    chord_ft=17.5,
    aero=Aero(CL0=0.2, CL_alpha=0.085 / DEG, CD_min=0.016, k=0.042, CM0=0.05, CM_alpha=-0.022 / DEG,
              CM_elevator=-0.016 / DEG),
)
CESSNA = Aircraft(
    name="Cessna 182",
    weight_lb=2650.0,
    pitch_inertia_slug_ft2=1346.0,
    wing_area_ft2=174.0,
    chord_ft=4.9,
    aero=Aero(CL0=0.307, CL_alpha=4.41, CL_elevator=0.43, CD_min=0.0223, k=0.0554, CM0=0.04, CM_alpha=-0.613,
              CM_elevator=-1.122),
)


def by_hand(ac: Aircraft, a: float, el: float, x: float, z: float) -> dict[str, float]:
    """Every column of the table at one alpha, straight from the notes."""
    p = ac.aero
    CL = p.CL0 + p.CL_alpha * a + p.CL_elevator * el  # (3.31)
    CD = p.CD_min + p.k * (CL - p.CL_at_CD_min) ** 2  # (3.14)
    CMR = p.CM0 + p.CM_alpha * a + p.CM_elevator * el  # (3.30)
    CX = CL * math.sin(a) - CD * math.cos(a)  # (3.12)
    CZ = -CL * math.cos(a) - CD * math.sin(a)
    x_cp = CMR / CL  # (3.22)
    return {
        "CL": CL, "CD": CD, "L_over_D": CL / CD, "CX": CX, "CZ": CZ, "CM_R": CMR,
        "x_cp": x_cp,
        "CMalpha_cp": p.CM_alpha - p.CL_alpha * x_cp,  # (3.24) at x_cp
        "CM_exact": CMR + CZ * x - CX * z,  # (3.17)
        "CM_approx": CMR - CL * x,  # (3.20)
    }


@pytest.mark.parametrize(
    ("ac", "xs"),
    [(TRANSPORT, [0.25, 0.0, -0.2588, -0.5]), (CESSNA, [0.25, 0.0, -0.1390, -0.25])],
    ids=["exercise-14", "exercise-16"],
)
@pytest.mark.parametrize("el_deg", [0.0, -3.0])
@pytest.mark.parametrize("z", [0.0, 0.08])
def test_table_columns(ac: Aircraft, xs: list[float], el_deg: float, z: float) -> None:
    alphas_deg = np.arange(-5.0, 20.01, 0.5)
    el = el_deg * DEG
    t = coefficient_table(ac, alphas_deg * DEG, xs, z, el)
    assert t.aircraft == ac.name
    assert t.elevator_rad == el
    assert t.CM_exact.shape == t.CM_approx.shape == (len(xs), alphas_deg.size)
    assert list(t.x) == xs and list(t.z) == [z] * len(xs)
    for i, a_deg in enumerate(alphas_deg):
        for j, x in enumerate(xs):
            ref = by_hand(ac, a_deg * DEG, el, x, z)
            for name in ("CL", "CD", "L_over_D", "CX", "CZ", "CM_R"):
                assert getattr(t, name)[i] == pytest.approx(ref[name], rel=1e-11, abs=1e-14), (name, a_deg)
            assert t.CM_exact[j, i] == pytest.approx(ref["CM_exact"], rel=1e-11, abs=1e-14)
            assert t.CM_approx[j, i] == pytest.approx(ref["CM_approx"], rel=1e-11, abs=1e-14)
            if abs(ref["x_cp"]) <= X_CP_CLIP:
                assert t.x_cp[i] == pytest.approx(ref["x_cp"], rel=1e-11)
                assert t.CMalpha_cp[i] == pytest.approx(ref["CMalpha_cp"], rel=1e-10, abs=1e-12)
            else:
                assert np.isnan(t.x_cp[i]) and np.isnan(t.CMalpha_cp[i])


def test_x_cp_clipped_only_near_zero_lift() -> None:
    """Transport, CL = 0 at alpha = -0.2/0.085 = -2.353 deg: there |x_cp| > 5 and is dropped."""
    alphas_deg = np.array([-2.5, -2.36, -2.34, -1.8, 0.0, 10.0])
    t = coefficient_table(TRANSPORT, alphas_deg * DEG, [0.0])
    # by hand: x_cp = (0.05 - 0.022 a) / (0.2 + 0.085 a), a in deg
    x_cp = (0.05 - 0.022 * alphas_deg) / (0.2 + 0.085 * alphas_deg)
    dropped = np.abs(x_cp) > X_CP_CLIP
    assert dropped.tolist() == [True, True, True, False, False, False]
    assert np.isnan(t.x_cp[dropped]).all()
    np.testing.assert_allclose(t.x_cp[~dropped], x_cp[~dropped], rtol=1e-12)
    assert t.x_cp_clip == X_CP_CLIP


def test_x_cp_approaches_the_neutral_point() -> None:
    """x_cp = (CM0 + CMa a)/(CL0 + CLa a) -> CMa/CLa = x_np as alpha grows (figure 3.41, 3.42)."""
    t = coefficient_table(CESSNA, np.array([10.0, 20.0, 80.0]) * DEG, [0.0])
    x_np = -0.613 / 4.41
    gaps = np.abs(t.x_cp - x_np)
    assert gaps[0] > gaps[1] > gaps[2]


def test_approximate_cm_about_the_neutral_point_is_flat() -> None:
    """Exercise 14 (e): about x = x_np the approximate CM is constant at CM_np."""
    x_np = -0.022 / 0.085
    t = coefficient_table(TRANSPORT, np.arange(-5.0, 20.0, 1.0) * DEG, [x_np])
    np.testing.assert_allclose(t.CM_approx[0], 0.05 - 0.2 * x_np, rtol=1e-12)


@pytest.mark.parametrize(
    ("ac", "x_np_notes"), [(CESSNA, -0.1390), (TRANSPORT, -0.2588)], ids=["cessna", "transport"]
)
def test_neutral_point_report(ac: Aircraft, x_np_notes: float) -> None:
    xs = [0.25, 0.0, x_np_notes, -0.5]
    r = neutral_point_report(ac, xs)
    assert r.aircraft == ac.name
    assert r.x_np == pytest.approx(x_np_notes, abs=5e-5)  # the notes' 4-decimal value
    x_np = ac.aero.CM_alpha / ac.aero.CL_alpha  # (3.25)
    assert r.CM_np == pytest.approx(ac.aero.CM0 - ac.aero.CL0 * x_np, rel=1e-13)
    np.testing.assert_allclose(r.static_margin, np.array(xs) - x_np, atol=1e-15)  # (3.28)
    np.testing.assert_allclose(r.CM_alpha_cm, -ac.aero.CL_alpha * (np.array(xs) - x_np), atol=1e-13)
    assert r.verdict == ("stable", "stable", "neutral", "unstable")


def test_report_elevator() -> None:
    """CM_np with elevator: CM0 + CMel el - (CL0 + CLel el) x_np (3.20, 3.30, 3.31)."""
    el = 5 * DEG
    r = neutral_point_report(CESSNA, [0.0], el)
    x_np = -0.613 / 4.41
    assert r.elevator_rad == el
    assert r.CM_np == pytest.approx(0.04 - 1.122 * el - (0.307 + 0.43 * el) * x_np, rel=1e-13)
    assert r.x_np == pytest.approx(x_np, rel=1e-14)  # the elevator does not move the np


def test_verdict_thresholds() -> None:
    assert stability_verdict(0.1) == "stable"
    assert stability_verdict(-0.1) == "unstable"
    assert stability_verdict(0.0) == "neutral"
    assert stability_verdict(NEUTRAL_TOLERANCE * 0.9) == "neutral"
    assert stability_verdict(-NEUTRAL_TOLERANCE * 0.9) == "neutral"
    assert stability_verdict(NEUTRAL_TOLERANCE * 1.1) == "stable"
    assert stability_verdict(-NEUTRAL_TOLERANCE * 1.1) == "unstable"


@given(x_cm=st.floats(-1.0, 1.0))
def test_report_x_np_independent_of_x_cm(x_cm: float) -> None:
    """The file's (or --x-cm) mass centre changes the margin, never x_np or CM_np."""
    base = neutral_point_report(CESSNA, [0.0])
    moved = neutral_point_report(CESSNA.with_cm(x_cm), [x_cm])
    assert moved.x_np == base.x_np
    assert moved.CM_np == base.CM_np
    assert moved.static_margin[0] == pytest.approx(x_cm - base.x_np, abs=1e-15)


@given(offset=st.floats(2 * NEUTRAL_TOLERANCE, 1.0))
def test_verdict_flips_at_the_neutral_point(offset: float) -> None:
    x_np = -0.022 / 0.085
    r = neutral_point_report(TRANSPORT, [x_np + offset, x_np - offset])
    assert r.verdict == ("stable", "unstable")
    assert r.static_margin[0] > 0 > r.static_margin[1]
    assert r.CM_alpha_cm[0] < 0 < r.CM_alpha_cm[1]

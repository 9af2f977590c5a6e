"""``simulate --png``: time histories and trajectory (exercises 18, 19), pivot alpha(t) (exercise 15).

The figures are rendered to bytes in memory (:mod:`aerotool.output.figures`, matplotlib
imported there, lazily); the command writes them with the other outputs once all are ready.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from aerotool.core.constants import DEG_PER_RAD
from aerotool.core.trajectory import PivotRun, Trajectory
from aerotool.output import units
from aerotool.output.figures import figure_bytes, new_figure, style_axes
from aerotool.output.records import x_label
from aerotool.output.simulate_view import air_text, condition_text, input_texts, key_value, speed_text

SHEET_NAME = "time_histories.png"
TRAJECTORY_NAME = "trajectory.png"
GUSTS_NAME = "gusts.png"
FLIGHT_FIGURE_NAMES = (SHEET_NAME, TRAJECTORY_NAME, GUSTS_NAME)
"""The files ``simulate --png DIR`` writes in DIR (gusts.png only when the air moves)."""
ALPHA_STOPS_NOTE = ("free flight stops at |alpha| = 60 deg: there it leaves the model's validity (linear lift, drag "
                    "and moment far beyond stall); the pivot's 90 deg is not a validity limit but only marks a "
                    "diverged case (the weathercock broadside to the wind), whose verdict comes from the "
                    "stiffness sign, not from the curve")
"""Why the two simulations stop at different angles of attack (see aerotool.core.simulate.ALPHA_MAX_RAD and
aerotool.core.pivot.PIVOT_ALPHA_STOP_RAD)."""
PIVOT_FIGURE_NAME = "pivot.png"
"""The file ``simulate --pivot --png DIR`` writes in DIR (a --png FILE is written as named)."""


def _flat_limits(ax: Any, values: Any) -> None:
    """Give a nearly constant curve a readable range instead of a magnified rounding error."""
    v = np.asarray(values, dtype=float)
    lo, hi = float(np.min(v)), float(np.max(v))
    span = hi - lo
    floor = 1e-6 * max(1.0, abs(lo), abs(hi))
    if span < floor:
        mid = 0.5 * (lo + hi)
        pad = max(0.01 * abs(mid), 0.01)
        ax.set_ylim(mid - pad, mid + pad)


def _titles(tr: Trajectory) -> str:
    text = (f"{tr.aircraft}: flight from {condition_text(tr)}, x_cm = {tr.x_cm:.4g} cbar "
            f"(static margin {tr.static_margin:.4g} cbar)")
    air = air_text(tr)
    if air:
        text += "\n" + _wrap(f"air: {air}", 150)
    inputs = input_texts(tr)
    if inputs:
        text += "\ninputs: " + "; ".join(inputs)
    stop = tr.stopped
    if stop is not None:
        text += f"\n{units.words(stop.message)}"
    return text


def flight_figures(tr: Trajectory) -> dict[str, bytes]:
    """The time-history sheet and the trajectory plot, as PNG bytes by file name.

    The sheet has V, alpha, gamma, theta, q and h against time (and elevator and throttle
    when they move): what exercises 18 and 19 ask to plot. The trajectory is h against
    the range p. A stopping event (ground contact, leaving the model) is marked.
    """
    out = {SHEET_NAME: figure_bytes(_time_histories(tr), "png"), TRAJECTORY_NAME: figure_bytes(_trajectory(tr), "png")}
    if tr.wind is not None:
        out[GUSTS_NAME] = figure_bytes(_gusts(tr), "png")
    return out


def _panels(tr: Trajectory) -> list[tuple[str, Any, str]]:
    deg = DEG_PER_RAD
    air = " (air-relative)" if tr.wind is not None else ""
    speed, length = units.unit("speed"), units.unit("length")
    panels: list[tuple[str, Any, str]] = [
        ("airspeed V" + air, units.value(tr.V_ft_s, "speed"), f"V [{speed}]"),
        ("angle of attack alpha" + air, tr.alpha_rad * deg, "alpha [deg]"),
        ("flight-path angle gamma" + air, tr.gamma_rad * deg, "gamma [deg]"),
        ("pitch angle theta", tr.theta_rad * deg, "theta [deg]"),
        ("pitch rate q", tr.q_rad_s * deg, "q [deg/s]"),
        ("height h", units.value(tr.h_ft, "length"), f"h [{length}]"),
    ]
    if np.ptp(tr.elevator_rad) > 0:
        panels.append(("elevator (+ trailing edge down)", tr.elevator_rad * deg, "elevator [deg]"))
    if np.ptp(tr.throttle) > 0:
        panels.append(("throttle", units.throttle(tr.throttle, tr.throttle_unit),
                       f"throttle [{units.throttle_unit(tr.throttle_unit)}]"))
    return panels


def _time_histories(tr: Trajectory) -> Any:
    panels = _panels(tr)
    rows = (len(panels) + 1) // 2
    fig, axes = new_figure(rows, 2, (14, 3.3 * rows + 1.2), sharex=True, squeeze=False)
    stop = tr.stopped
    for ax, (title, values, ylabel) in zip(axes.ravel(), panels, strict=False):
        ax.plot(tr.t_s, values, color="C0", lw=1.4)
        style_axes(ax, title, "time t [s]", ylabel)
        _flat_limits(ax, values)
        if stop is not None:
            ax.axvline(stop.t_s, color="C3", ls="--", lw=1.0)
    for ax in axes.ravel()[len(panels):]:
        ax.set_visible(False)
    for ax in axes.ravel():
        ax.xaxis.set_tick_params(labelbottom=True)
    fig.suptitle(_titles(tr), fontsize=12)
    _stop_legend(fig, tr)
    return fig


def _wrap(text: str, width: int) -> str:
    import textwrap

    return "\n".join(textwrap.wrap(text, width))


def _stop_legend(fig: Any, tr: Trajectory) -> None:
    """The stopping event, once for the whole sheet (the dashed line in every panel), with why the run stopped."""
    stop = tr.stopped
    if stop is None:
        return
    from matplotlib.lines import Line2D

    label = f"dashed: {stop.kind} at t = {stop.t_s:.4g} s"
    if stop.kind == "alpha":
        label += "\n" + _wrap(f"({ALPHA_STOPS_NOTE})", 140)
    fig.legend([Line2D([], [], color="C3", ls="--", lw=1.0)], [label], loc="outside lower center", fontsize=9,
               frameon=False, ncol=1)


def _gusts(tr: Trajectory) -> Any:
    """The air the aircraft met and what it did to it: wind, gusts, nz, airspeed and ground speed."""
    fig, axes = new_figure(2, 2, (14, 8.5), sharex=True, squeeze=False)
    t = tr.t_s
    speed = units.unit("speed")
    ax = axes[0, 0]
    ax.plot(t, units.value(tr.headwind_ft_s, "speed"), color="C0", lw=1.2, label="headwind H (+ against the flight)")
    ax.plot(t, units.value(tr.up_ft_s, "speed"), color="C1", lw=1.2, label="updraft W_up (+ up)")
    style_axes(ax, "total wind at the aircraft (earth axes)", "time t [s]", f"wind [{speed}]")
    ax.legend(fontsize=9, loc="best")
    ax = axes[0, 1]
    ax.plot(t, units.value(tr.u_gust_ft_s, "speed"), color="C0", lw=1.2, label="u gust (headwind +)")
    ax.plot(t, units.value(tr.w_gust_ft_s, "speed"), color="C1", lw=1.2, label="w gust (up +)")
    style_axes(ax, "gusts and turbulence (the time-varying part)", "time t [s]", f"gust [{speed}]")
    ax.legend(fontsize=9, loc="best")
    ax = axes[1, 0]
    nz = np.asarray(tr.nz, dtype=float)
    mean, std = float(np.mean(nz)), float(np.std(nz))
    ax.plot(t, nz, color="C2", lw=1.2, label=f"nz: mean {mean:.4f} g, std {std:.3g} g, max {float(np.max(nz)):.4f} g")
    ax.axhline(mean, color="0.4", lw=0.8, ls=":")
    style_axes(ax, "load factor nz = (L + T sin(alpha - eps)) / W", "time t [s]", "nz [g]")
    _flat_limits(ax, nz)
    ax.legend(fontsize=9, loc="best")
    ax = axes[1, 1]
    ax.plot(t, units.value(tr.V_ft_s, "speed"), color="C0", lw=1.2, label="airspeed V (air-relative)")
    ax.plot(t, units.value(tr.V_ground_ft_s, "speed"), color="C3", lw=1.2, label="ground speed")
    style_axes(ax, "airspeed and ground speed", "time t [s]", f"speed [{speed}]")
    ax.legend(fontsize=9, loc="best")
    for a in axes.ravel():
        a.xaxis.set_tick_params(labelbottom=True)
        if tr.stopped is not None:
            a.axvline(tr.stopped.t_s, color="C3", ls="--", lw=1.0)
    fig.suptitle(_titles(tr), fontsize=11)
    _stop_legend(fig, tr)
    return fig


def _trajectory(tr: Trajectory) -> Any:
    stop = tr.stopped
    fig, ax = new_figure(1, 1, (11, 5.5))
    p, h, length = units.value(tr.p_ft, "length"), units.value(tr.h_ft, "length"), units.unit("length")
    ax.plot(p, h, color="C0", lw=1.6, label="flight path")
    ax.plot(p[0], h[0], "o", color="C2", label=f"start (t = 0, h = {h[0]:.0f} {length})")
    end_label = (f"{stop.kind} at t = {stop.t_s:.4g} s" if stop is not None else f"end (t = {tr.t_s[-1]:.4g} s)")
    ax.plot(p[-1], h[-1], "s" if stop is None else "X", color="C3", ms=8,
            label=f"{end_label}, h = {h[-1]:.0f} {length}")
    style_axes(ax, "trajectory: height h vs range p (4.15)", f"range p [{length}]", f"height h [{length}]")
    _flat_limits(ax, h)
    ax.legend(fontsize=9, loc="best")
    fig.suptitle(_titles(tr), fontsize=12)
    return fig


_VERDICT_LEGEND = {
    "oscillates": "oscillates",
    "returns": "returns (overdamped)",
    "diverges": "diverges",
    "neutral": "neutral (no restoring moment)",
}


def pivot_figure(r: PivotRun, fmt: str = "png") -> bytes:
    """alpha(t) for every pivot position on one axis (exercise 15), as bytes in format `fmt`.

    Each case is labelled with its position and verdict; alpha_e is drawn dotted in the
    case's colour; a case stopped at |alpha| = 90 deg ends with a cross. When divergent
    and oscillating cases are mixed, a second panel zooms on the oscillating ones, whose
    few degrees would otherwise be lost on the 90-degree scale.
    """
    stable = [i for i, v in enumerate(r.verdict) if v in ("oscillates", "returns")]
    zoom = bool(stable) and len(stable) < r.x_cm.size
    fig, grid = new_figure(2 if zoom else 1, 1, (12, 10.5 if zoom else 6.5), squeeze=False)
    axes = grid[:, 0]
    ax = axes[0]
    for i, x in enumerate(r.x_cm):
        ax.plot(r.t_s, r.alpha_rad[i] * DEG_PER_RAD, color=f"C{i % 10}", lw=1.6, label=_pivot_label(r, i, float(x)))
        if i in stable:
            ax.axhline(r.alpha_e_rad[i] * DEG_PER_RAD, color=f"C{i % 10}", ls=":", lw=1.0)
    for e in r.events:
        i = int(np.argmin(np.abs(r.x_cm - (e.x_cm if e.x_cm is not None else np.nan))))
        ax.plot(e.t_s, e.state[0] * DEG_PER_RAD, "X", color=f"C{i % 10}", ms=9)
    if r.events:
        ax.plot([], [], "X", color="0.3", ms=9, label="stopped: |alpha| reached 90 deg")
    ax.axhline(0.0, color="0.4", lw=0.8)
    style_axes(ax, "angle of attack alpha(t) about each pivot O (dotted: equilibrium alpha_e)", "time t [s]",
           "alpha [deg]")
    _pivot_limits(ax, r.alpha_rad)
    ax.set_xlim(0.0, r.duration_s)
    ax.legend(fontsize=9, loc="best")
    if zoom:
        ax = axes[1]
        for i in stable:
            ax.plot(r.t_s, r.alpha_rad[i] * DEG_PER_RAD, color=f"C{i % 10}", lw=1.6,
                    label=_pivot_label(r, i, float(r.x_cm[i])))
            ax.axhline(r.alpha_e_rad[i] * DEG_PER_RAD, color=f"C{i % 10}", ls=":", lw=1.0)
            if math.isfinite(r.measured_period_s[i]):
                ax.plot([], [], " ", label=f"   period {r.measured_period_s[i]:.3g} s, "
                                           f"damping ratio {r.measured_zeta[i]:.3g}")
        ax.axhline(0.0, color="0.4", lw=0.8)
        style_axes(ax, "zoom: the pivots ahead of the aerodynamic centre, oscillating about alpha_e", "time t [s]",
               "alpha [deg]")
        _pivot_limits(ax, r.alpha_rad[stable])
        ax.set_xlim(0.0, r.duration_s)
        ax.legend(fontsize=9, loc="best")
    fig.suptitle(f"{r.aircraft} pivoted about O (3.36): V = {speed_text(r.V_ft_s)}, CM_alphadot = "
                 f"{r.CM_alphadot:.4g} /rad, J = {units.value(r.J_slug_ft2, 'inertia'):.3g} {units.unit('inertia')}, "
                 f"alpha0 = {r.alpha0_rad * DEG_PER_RAD:.3g} deg\n"
                 + f"x = pivot position x_cm, fraction of cbar, + forward of R; aerodynamic centre x_ac = {r.x_ac:.4f} "
                 "cbar", fontsize=12)
    if r.events:
        note = "X: " + ALPHA_STOPS_NOTE.replace("free flight", "a free flight (simulate without --pivot)")
        fig.supxlabel(_wrap(note, 150), fontsize=8.5)
    return figure_bytes(fig, fmt)


def _legend(values: dict[str, float]) -> str:
    """A flight's legend entry: ``x_cm = 0.05, V_ft_s = 150``, ``mass.weight = 8896.44 N`` (SI keys and values in SI
    units; a ``--set`` key with its unit, to enough digits to tell neighbouring values apart)."""
    from aerotool.output.units import key_unit

    def entry(k: str, v: float) -> str:
        name, shown = key_value(k, v)
        if "." not in k:
            return f"{name} = {shown:.4g}"
        unit = key_unit(k, "")
        return f"{name} = {shown:.6g}{' ' + unit if unit else ''}"

    return ", ".join(entry(k, v) for k, v in values.items())


def _pivot_label(r: PivotRun, i: int, x: float) -> str:
    verdict = _VERDICT_LEGEND[r.verdict[i]]
    if r.verdict[i] == "oscillates" and r.zeta[i] < 0:
        verdict = "oscillates, growing (anti-damped)"
    label = f"x = {x_label(x)} cbar: {verdict}"
    if math.isfinite(r.alpha_e_rad[i]):
        label += f", alpha_e = {r.alpha_e_rad[i] * DEG_PER_RAD:.3g} deg"
    return label


def _pivot_limits(ax: Any, alpha_rad: Any) -> None:
    finite = np.asarray(alpha_rad)[np.isfinite(alpha_rad)] * DEG_PER_RAD
    if finite.size:
        lo, hi = float(finite.min()), float(finite.max())
        pad = 0.06 * (hi - lo) if hi > lo else 1.0
        ax.set_ylim(max(lo - pad, -100.0), min(hi + pad, 100.0))


def batch_figure(aircraft: str, flights: list[tuple[dict[str, float], Any]], keys: tuple[str, ...],
                 headers: tuple[str, ...] = (), fmt: str = "png") -> bytes:
    """``--png DIR`` of a batch: alpha, q, theta, V and h against t for every flight, overlaid (in the units shown).

    Coloured by the first swept value (a colour bar when there are more than 8 flights, a
    legend naming each otherwise); a flight stopped by an event ends with a cross.
    `headers` are the swept keys' table headers (the colour bar's label).
    """
    from aerotool.output.figures import pyplot

    flown = [(v, tr) for v, tr in flights if isinstance(tr, Trajectory)]
    fig, axes = new_figure(5, 1, (9.0, 12.0), sharex=True)
    key = keys[0] if keys else ""
    values = np.array([key_value(key, v.get(key, 0.0))[1] for v, _ in flown])
    lo, hi = (float(values.min()), float(values.max())) if values.size else (0.0, 1.0)
    norm = pyplot().Normalize(lo, hi if hi > lo else lo + 1.0)
    cmap = pyplot().get_cmap("viridis")
    panels = [("alpha [deg]", lambda tr: tr.alpha_rad * DEG_PER_RAD), ("pitch rate q [deg/s]",
              lambda tr: tr.q_rad_s * DEG_PER_RAD), ("pitch theta [deg]", lambda tr: tr.theta_rad * DEG_PER_RAD),
              (f"airspeed V [{units.unit('speed')}]", lambda tr: units.value(tr.V_ft_s, "speed")),
              (f"height h [{units.unit('length')}]", lambda tr: units.value(tr.h_ft, "length"))]
    many = len(flown) > 8
    for ax, (label, pick) in zip(axes, panels, strict=True):
        for (v, tr), colour_value in zip(flown, values, strict=True):
            colour = cmap(norm(colour_value))
            y = pick(tr)
            ax.plot(tr.t_s, y, color=colour, lw=0.8, label=None if many else _legend(v))
            if tr.stopped is not None:
                ax.plot(tr.t_s[-1], y[-1], "x", color=colour, ms=6)
        style_axes(ax, "", "", label)
    axes[-1].set_xlabel("time t [s]")
    stopped = sum(1 for _, tr in flown if tr.stopped is not None)
    missing = len(flights) - len(flown)
    axes[0].set_title(f"{aircraft}: {len(flown)} flights, every combination of the swept values"
                      f"{f'; {stopped} stopped early (x)' if stopped else ''}"
                      f"{f'; {missing} not flown (no trim or failed)' if missing else ''}", fontsize=10)
    if many:
        bar = fig.colorbar(pyplot().cm.ScalarMappable(norm=norm, cmap=cmap), ax=list(axes), shrink=0.6, pad=0.01)
        bar.set_label(headers[0].replace("\n", " ") if headers else key_value(key, 0.0)[0])
    else:
        axes[0].legend(fontsize=7, loc="best")
    return figure_bytes(fig, fmt)

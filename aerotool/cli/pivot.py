"""``aerotool simulate --pivot``: the pivoted weathercock (3.36) for one or several pivot positions.

The same shape as the free flight (:mod:`aerotool.cli.simulate`): check the outputs, parse,
one core call (:func:`aerotool.core.pivot.pivot`), render everything, then write.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from aerotool.cli import common, parsing
from aerotool.cli.options import Moment
from aerotool.cli.simulate_options import SimulateOptions, folder_target, outputs_plan
from aerotool.core.constants import RAD_PER_DEG
from aerotool.core.errors import InputError
from aerotool.core.trajectory import PivotRun
from aerotool.model import units as u
from aerotool.model.quoting import excerpt
from aerotool.output.files import FIGURE_SUFFIXES, Plan, Target

PIVOT_FIGURE = "pivot.png"
"""What ``--pivot --png DIR`` writes in DIR."""


def pivot_plan(opts: SimulateOptions) -> Plan:
    """--png a figure file (.png, .svg, .pdf), or a folder for pivot.png; --csv a file or '-'."""
    out = opts.outputs
    png: Target | None = None
    if out.png is not None:
        if Path(out.png).suffix.lower() in FIGURE_SUFFIXES:
            png = Target("--png", out.png, "file", suffixes=FIGURE_SUFFIXES)
        else:
            png = folder_target("--png", out.png, (PIVOT_FIGURE,))
    return outputs_plan([None if out.csv is None else Target("--csv", out.csv), png], out.json, (PIVOT_FIGURE,),
                        (opts.run.aircraft,))


def _refuse_flight_options(opts: SimulateOptions) -> None:
    trim, flight = opts.trim, opts.flight
    bad = [name for name, given in (
        ("--throttle", trim.throttle is not None), ("--glide", trim.glide), ("--gamma", trim.gamma is not None),
        ("--initial", flight.initial is not None), ("--perturb", flight.perturb is not None),
        ("--height", flight.height is not None), ("--elevator-input", bool(flight.elevator_input)),
        ("--throttle-input", bool(flight.throttle_input)), ("--schedule", flight.schedule is not None),
        ("--z-cm", flight.z_cm is not None), ("--moment exact", trim.moment == Moment.exact)) if given]
    if bad:
        verb = "does" if len(bad) == 1 else "do"
        raise InputError(f"--pivot: {', '.join(bad)} {verb} not apply to the pivoted weathercock (it takes "
                         "--speed, --x-cm, --alpha0, --rate0, --elevator, --set, --altitude/--density)")
    if trim.speed is None:
        raise InputError("--pivot needs --speed: the fixed wind speed, e.g. --speed 400")


def _one_aircraft(sets: list[str] | None) -> None:
    """The pivot swings one aircraft: a ``--set`` list or range is refused by name (its positions are --x-cm)."""
    from aerotool.model.overrides import swept_override

    for s in sets or ():
        if swept_override(s) is not None:
            raise InputError(f"--set {s}: --pivot swings one aircraft, so --set takes one value here; the pivot "
                             "positions are a list in --x-cm")


def run_pivot(opts: SimulateOptions) -> None:
    """Check, parse, integrate (3.36), render, write."""
    outputs = pivot_plan(opts)
    duration_s, dt_s = opts.times()
    _refuse_flight_options(opts)
    assert opts.trim.speed is not None
    run = opts.run
    _one_aircraft(run.sets)
    ac, h_ft = common.load(run.aircraft, run.sets, None, None, run.altitude, run.density)
    xs = np.array([ac.x_cm]) if run.x_cm is None else parsing.values("--x-cm", run.x_cm)
    common.check_cm("--x-cm", float(np.max(np.abs(xs))))
    p = opts.pivot
    elevator = opts.trim.elevator
    from aerotool.core.pivot import pivot
    from aerotool.output.progress import progress_bar

    with progress_bar("simulating", "s") as progress:
        result = pivot(
            ac, parsing.speed_ft_s("--speed", opts.trim.speed), xs,
            alpha0_rad=5.0 * RAD_PER_DEG if p.alpha0 is None else parsing.angle_rad("--alpha0", p.alpha0),
            rate0_rad_s=0.0 if p.rate0 is None else _rate0(p.rate0),
            duration_s=duration_s, dt_s=dt_s,
            elevator_rad=0.0 if elevator is None else parsing.angle_rad("--elevator", elevator),
            h_ft=h_ft, progress=progress,
        )
    _render(result, outputs, opts.outputs.json)


MAX_RATE0_DEG_S = 3600.0
"""Largest starting pitch rate of the pivot (ten turns a second)."""


def _rate0(text: str) -> float:
    rate = parsing.quantity("--rate0", text, u.ANGULAR_RATE, "deg/s")
    if not abs(rate) <= MAX_RATE0_DEG_S * RAD_PER_DEG:
        raise InputError(f"--rate0: expected a rate within +-{MAX_RATE0_DEG_S:g} deg/s, got {excerpt(text)}")
    return rate


def _render(result: PivotRun, outputs: Plan, json: bool) -> None:
    """Messages on stderr; every output rendered to memory, then written; then the tables or JSON."""
    from aerotool.output.console import info, warn
    from aerotool.output.files import csv_bytes, write_all
    from aerotool.output.render import show
    from aerotool.output.simulate_view import pivot_columns, pivot_record, pivot_tables

    for w in result.warnings:
        warn(w)
    contents: dict[str, bytes | dict[str, bytes]] = {}
    if outputs.target("--csv") is not None:
        contents["--csv"] = csv_bytes(*pivot_columns(result))
    png = outputs.target("--png")
    if png is not None:
        from aerotool.output.figures import figure_format
        from aerotool.output.simulate_figures import pivot_figure

        contents["--png"] = (pivot_figure(result, figure_format(png.path)) if png.kind == "file"
                             else {PIVOT_FIGURE: pivot_figure(result, "png")})
    write_all(outputs, contents)
    for e in result.events:  # what happened, once the outputs are safely written
        info(e.message)
    if not outputs.uses_stdout:
        show(result, json, pivot_record, pivot_tables)

"""``sweep-cm --stability --png``: the largest real part of the eigenvalues against x_cm.

The static boundary (the neutral point, 3.25) and the dynamic boundary (where the
largest real part crosses 0, from :func:`aerotool.core.linear.stability_sweep`) are
marked; the unstable region (max Re > 0) is tinted. matplotlib is imported inside the
function only (Figure + Agg canvas, no pyplot).
"""

from __future__ import annotations

import io
import math
from pathlib import Path

import numpy as np

from aerotool.core.linear import StabilitySweep
from aerotool.output.files import write_atomic
from aerotool.output.tables import fmt

DEG = 180.0 / math.pi
SYMLOG_RATIO = 20.0
"""Use a symlog y axis when the largest |max Re| is this many times the median one."""


def _spec_words(s: StabilitySweep) -> str:
    f = s.spec.fixed
    parts = []
    if "V" in f:
        parts.append(f"V = {fmt(f['V'], 4)} ft/s")
    if "gamma" in f:
        parts.append(f"gamma = {fmt(f['gamma'] * DEG, 3)} deg")
    if "elevator" in f:
        parts.append(f"elevator = {fmt(f['elevator'] * DEG, 4)} deg")
    if "throttle" in f:
        parts.append(f"throttle = {fmt(f['throttle'], 4)}")
    return f"{s.spec.describe()} trim re-solved at each x_cm ({', '.join(parts)})"


def save_stability_figure(sweep: StabilitySweep, path: Path) -> None:
    """Render max Re(eigenvalues) against x_cm, with both boundaries, as a PNG at `path`.

    Parameters
    ----------
    sweep : StabilitySweep
        From :func:`aerotool.core.linear.stability_sweep`.
    path : Path
        The PNG to write (atomically; nothing is written if rendering fails).

    Notes
    -----
    x_cm increases to the right (forward of R). Points without a trim are left out (the
    curve is broken there). The static boundary is a dashed vertical line at x_np; each
    dynamic boundary is a solid line at its x_cm, labelled with its value; the most
    forward one with the stable side forward (`sweep.boundary_x_cm`) is emphasized.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    order = np.argsort(sweep.x_cm)
    x = sweep.x_cm[order]
    r = np.where(sweep.trimmed[order], sweep.max_real_rad_s[order], np.nan)
    fig = Figure(figsize=(10, 6), dpi=110, layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    ax.axhline(0.0, color="0.3", lw=0.8)
    finite = np.isfinite(r)
    ax.plot(x, r, color="C0", lw=1.8, marker="." if x.size <= 60 else None,
            label="largest real part of the eigenvalues")
    if finite.any():
        top = max(float(np.nanmax(r)), 0.0)
        bottom = min(float(np.nanmin(r)), 0.0)
        pad = 0.08 * (top - bottom if top > bottom else 1.0)
        ax.set_ylim(bottom - pad, top + pad)
        size = np.abs(r[finite])
        typical = float(np.median(size))
        if typical > 0 and size.max() > SYMLOG_RATIO * typical:
            # a few large values would flatten the rest against 0: linear near 0, log beyond
            ax.set_yscale("symlog", linthresh=10 ** math.ceil(math.log10(typical)), linscale=1.5)
            ax.set_ylabel("largest real part of the eigenvalues  [rad/s]  (symlog scale)")
        ax.axhspan(0.0, top + pad, color="C3", alpha=0.08, lw=0, label="max Re > 0: dynamically unstable")
    ax.axvline(sweep.x_np, color="C2", ls="--", lw=1.5,
               label=f"static boundary: neutral point x_np = {fmt(sweep.x_np, 4)}")
    for b in sweep.boundaries:
        main = math.isfinite(sweep.boundary_x_cm) and b.x_cm == sweep.boundary_x_cm
        what = "real root" if b.crossing == "real" else f"oscillatory, {fmt(b.frequency_rad_s, 3)} rad/s"
        ax.axvline(b.x_cm, color="C3", lw=2.0 if main else 1.0,
                   label=f"dynamic boundary x_cm = {fmt(b.x_cm, 5)} ({what}; stable {b.stable_side})")
    if (~sweep.trimmed).any():
        ax.plot([], [], " ", label=f"{int((~sweep.trimmed).sum())} positions without a trim (left out)")
    ax.set_xlabel("mass-centre position x_cm  [fraction of cbar, + forward of R]")
    if ax.get_yscale() == "linear":
        ax.set_ylabel("largest real part of the eigenvalues  [rad/s]")
    ax.grid(True, alpha=0.35)
    marks = [float(x[0]), float(x[-1]), sweep.x_np, *(b.x_cm for b in sweep.boundaries)]
    span = max(marks) - min(marks)
    ax.set_xlim(min(marks) - 0.03 * span, max(marks) + 0.03 * span)
    ax.legend(fontsize=9, loc="best", framealpha=0.9)
    ax.set_title(f"{sweep.aircraft}: static and dynamic stability against the mass-centre position\n"
                 f"{_spec_words(sweep)}\nlinear model states ({', '.join(sweep.states)})", fontsize=11)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": "aerotool"})
    write_atomic(path, buf.getvalue())

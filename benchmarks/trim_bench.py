"""Trim speed: one trim, batches of trims, a 10 000-point cg sweep, and JSBSim's c182 trim in the same run.

Prints figures; asserts nothing. Run: python benchmarks/trim_bench.py [--rounds N]
Goals (issues 3 and 12): one trim in process at least 10x faster than JSBSim's c182 trim
(``do_simple_trim``), measured here in the same run; 10 000 trims of a speed range well
under a second of core time; a 10 000-point sweep under 1 s.

Each figure is the median over `rounds` rounds of the best of a few calls, the rounds of
aerotool and JSBSim interleaved so that a busy machine slows both alike.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable

import numpy as np
from bench_support import c182_ready  # this folder's (the scripts run from here)

from aerotool.core.stability_sweep import stability_sweep
from aerotool.core.sweep import full_sweep
from aerotool.core.trim import solve_batch, trim, trim_many
from aerotool.core.trim_spec import TrimSpec
from aerotool.model.loader import load_aircraft


def best_of(fn: Callable[[], object], repeat: int = 5) -> float:
    """Best wall time of `repeat` calls, seconds."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def jsbsim_trimmer() -> Callable[[], None] | None:
    """One JSBSim c182 steady trim as a call (None if jsbsim is not installed or its trim fails)."""
    fdm = c182_ready()
    if fdm is None:
        return None

    def one() -> None:
        fdm.run_ic()
        fdm["simulation/do_simple_trim"] = 1  # raises when its trim does not converge

    try:
        one()
    except Exception:
        return None
    return one


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5, help="rounds of every measurement (median reported)")
    rounds = parser.parse_args().rounds
    cessna = load_aircraft("cessna182")
    spec = TrimSpec.level(throttle=100.0)
    trim(cessna, spec)  # warm up
    batch_x = np.linspace(-0.05, 0.3, 1000)
    speeds = np.arange(100.0, 300.0, 0.02)  # what `trim cessna182 --speed 100:300:0.02` solves: 10 000 trims
    sweep_x = np.linspace(-0.3, 0.3, 10_000)
    js = jsbsim_trimmer()
    figures: dict[str, list[float]] = {k: [] for k in ("single", "batch", "speeds", "sweep", "stability", "jsbsim")}

    def with_stability() -> None:  # what sweep-cm --stability computes: the eigenvalues on the sweep's trims
        stability_sweep(cessna, spec, sweep_x, trims=full_sweep(cessna, spec, sweep_x))

    for _ in range(rounds):
        figures["single"].append(best_of(lambda: trim(cessna, spec), 20))
        if js is not None:
            figures["jsbsim"].append(best_of(js, 10))
        figures["batch"].append(best_of(lambda: solve_batch(cessna, spec, x_cm=batch_x), 3) / batch_x.size)
        figures["speeds"].append(best_of(lambda: trim_many(cessna, TrimSpec.level(V_ft_s=150.0),
                                                           {"V_ft_s": speeds}), 2))
        figures["sweep"].append(best_of(lambda: full_sweep(cessna, spec, sweep_x), 2))
        figures["stability"].append(best_of(with_stability, 2))
    m = {k: statistics.median(v) if v else None for k, v in figures.items()}
    print(f"median of {rounds} rounds (each the best of a few calls)")
    print(f"one trim (Cessna, level flight at 100 hp), single call: {m['single'] * 1e3:8.3f} ms")
    print(f"one trim, amortised in a batch of 1000 conditions:      {m['batch'] * 1e3:8.3f} ms")
    print(f"trim_many core, 10 000 speeds (level, 100:300:0.02):    {m['speeds']:8.3f} s")
    print(f"sweep-cm core, 10 000 x_cm points with full trim:       {m['sweep']:8.3f} s   (goal < 1 s)")
    print(f"  the same with --stability (eigenvalues, boundary):     {m['stability']:8.3f} s")
    if m["jsbsim"] is None:
        print("JSBSim: not installed (pip install jsbsim) or its trim failed; no comparison")
        return
    print(f"JSBSim c182 trim (do_simple_trim), one:                  {m['jsbsim'] * 1e3:8.3f} ms")
    ratios = [j / s for j, s in zip(figures["jsbsim"], figures["single"])]
    print(f"ratio JSBSim / aerotool: single call {m['jsbsim'] / m['single']:6.1f}x (goal >= 10x; per round "
          f"{min(ratios):.1f}x to {max(ratios):.1f}x), batched {m['jsbsim'] / m['batch']:8.1f}x")


if __name__ == "__main__":
    main()

"""Benchmark: simulate against JSBSim's c182, whole process, and batched flights against one flight.

Run with ``python benchmarks/simulate_bench.py`` (``--runs N``). It prints figures and
asserts nothing (tests never assert wall time). Every figure is a whole process, start-up
included, the median of N runs, measured in this one run on this machine (bytecode cached
by a warm-up run, as after ``pip install``):

1. ``aerotool simulate cessna182 --throttle 100 --elevator-input step:-0.2deg@2s --duration 600
   --dt 0.01 --json`` (the 100 hp level trim, a 0.2 deg nose-up elevator step at 2 s, DOP853 at
   rtol 1e-9 stepped in pure Python, 60 001 samples) against a Python script that imports
   ``jsbsim``, loads the bundled ``c182``, trims it in level cruise at about the same speed and
   height, moves the elevator command at 2 s and steps 72 000 times at dt = 1/120 s (the same
   600 s). Printed: the ratio JSBSim / aerotool (above 1: aerotool is faster).
2. ``aerotool simulate cessna182 --throttle 100 --perturb alpha=1 --set mass.x_cm=-0.1:0.1:0.002
   --json`` (101 flights of 100 s, one batched integration) against the same command with
   ``--x-cm -0.1`` (one flight). Printed: the ratio (goal <= 5).
3. The same 101 flights and the one flight through a vertical 1-cosine gust (``--gust
   1-cos:15ft/s@5s,300ft``): each flight restarts where its own gust starts and ends. Printed:
   the ratio, for reference (no goal: the batch only saves the per-flight start-up there).

Also the in-process core time of the single flight, for reference.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import subprocess
import sys
import time

from bench_support import aerotool_argv  # this folder's (the scripts run from here)

DURATION_S = 600.0
JSBSIM_DT_S = 1.0 / 120.0
SINGLE = ["simulate", "cessna182", "--throttle", "100", "--elevator-input", "step:-0.2deg@2s", "--duration", "600",
          "--dt", "0.01", "--json"]
BATCH = ["simulate", "cessna182", "--throttle", "100", "--perturb", "alpha=1", "--set", "mass.x_cm=-0.1:0.1:0.002",
         "--json"]
ONE_OF_BATCH = ["simulate", "cessna182", "--throttle", "100", "--perturb", "alpha=1", "--x-cm", "-0.1", "--json"]
GUST = ["--gust", "1-cos:15ft/s@5s,300ft"]

JSBSIM_SCRIPT = f"""
import os, sys
import jsbsim
sys.stdout.flush()
saved, devnull = os.dup(1), os.open(os.devnull, os.O_WRONLY)
os.dup2(devnull, 1)
fdm = jsbsim.FGFDMExec(jsbsim.get_default_root_dir())
fdm.set_debug_level(0)
ok = fdm.load_model("c182")
os.dup2(saved, 1)
assert ok, "JSBSim could not load c182"
fdm.set_dt({JSBSIM_DT_S!r})
fdm["ic/h-sl-ft"] = 5000.0
fdm["ic/vc-kts"] = 108.0  # the Cessna's 100 hp trim speed in aerotool
fdm["ic/gamma-deg"] = 0.0
fdm.run_ic()
fdm["propulsion/set-running"] = -1
fdm["fcs/throttle-cmd-norm"] = 0.8
fdm["fcs/mixture-cmd-norm"] = 0.87
for _ in range(10):
    fdm.run()
try:
    fdm.do_trim(1)
except Exception:
    print("NOT trimmed", file=sys.stderr)
steps = round({DURATION_S!r} / {JSBSIM_DT_S!r})
step_at = round(2.0 / {JSBSIM_DT_S!r})
for i in range(steps):
    if i == step_at:  # the same 0.2 deg nose-up step: about -0.01 of the normalised command
        fdm["fcs/elevator-cmd-norm"] = fdm["fcs/elevator-cmd-norm"] - 0.01
    fdm.run()
print(f"{{fdm.get_sim_time():.3f}} s, {{fdm['velocities/vc-kts']:.1f}} kt, h = {{fdm['position/h-sl-ft']:.0f}} ft")
"""


def median_wall(argv: list[str], runs: int) -> float:
    """Median wall time (s) of `runs` runs of `argv` after one warm-up (which caches bytecode); raises on failure."""
    env = dict(os.environ)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def core_time() -> tuple[float, int]:
    """In-process time (s) of the single flight's core call (imports and trim warm), and its evaluations."""
    from aerotool.core.inputs import ControlInputs, Signal
    from aerotool.core.simulate import TrimStart, simulate
    from aerotool.core.trim_spec import TrimSpec
    from aerotool.model.loader import load_aircraft

    ac = load_aircraft("cessna182")
    start = TrimStart(TrimSpec.level(throttle=100.0), 5000.0)
    inputs = ControlInputs(elevator=(Signal("step", math.radians(-0.2), 2.0),))
    simulate(ac, start, inputs, duration_s=5.0, dt_s=0.01)
    times = []
    for _ in range(3):
        t0 = time.perf_counter()
        tr = simulate(ac, start, inputs, duration_s=DURATION_S, dt_s=0.01)
        times.append(time.perf_counter() - t0)
    return statistics.median(times), tr.n_evaluations


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=7, help="timed runs of each process (the median is printed)")
    args = parser.parse_args()
    ours = aerotool_argv()

    core, evaluations = core_time()
    print(f"aerotool core call: {DURATION_S:g} s of Cessna flight with an elevator step, 60001 samples, "
          f"{evaluations} derivative evaluations: {core * 1e3:.0f} ms")
    single = median_wall([*ours, *SINGLE], args.runs)
    print(f"aerotool {' '.join(SINGLE)}: {single:.3f} s whole process (median of {args.runs})")
    try:
        import jsbsim  # noqa: F401
    except ImportError as exc:
        print(f"JSBSim: skipped: jsbsim not importable ({exc})")
    else:
        theirs = median_wall([sys.executable, "-c", JSBSIM_SCRIPT], args.runs)
        print(f"JSBSim c182, the same 600 s at dt = 1/120 s in Python: {theirs:.3f} s whole process "
              f"(median of {args.runs})")
        print(f"ratio (JSBSim / aerotool, whole process): {theirs / single:.2f} "
              f"({'aerotool faster' if theirs > single else 'aerotool SLOWER'})")
    batch = median_wall([*ours, *BATCH], args.runs)
    one = median_wall([*ours, *ONE_OF_BATCH], args.runs)
    print(f"batched flights: 101 flights {batch:.3f} s, one flight {one:.3f} s (whole process, median of "
          f"{args.runs}): ratio {batch / one:.2f} (goal <= 5: {'met' if batch / one <= 5 else 'NOT met'})")
    batch = median_wall([*ours, *BATCH, *GUST], args.runs)
    one = median_wall([*ours, *ONE_OF_BATCH, *GUST], args.runs)
    print(f"batched flights through a gust: 101 flights {batch:.3f} s, one flight {one:.3f} s (whole process, "
          f"median of {args.runs}): ratio {batch / one:.2f}")


if __name__ == "__main__":
    main()

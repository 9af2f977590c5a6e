"""Whole-process time of a 10 000-point trim range, against JSBSim's cost of 10 000 single trims.

``aerotool trim cessna182 --speed 100:300:0.02`` (10 001 level-flight trims) run as a
fresh process, with each output: ``--csv FILE``, ``--jsonl FILE``, ``--json`` and the plain
table. The goal (issue 12) is at least 100x faster than JSBSim's per-trim cost times 10 000:
JSBSim's c182 trim (``do_simple_trim``) is timed in the same run, on the same machine.

Usage::

    python benchmarks/trim_range_bench.py              # median of 5 runs each
    python benchmarks/trim_range_bench.py --runs 9 --outputs csv

Prints figures; asserts nothing (tests never time anything). The median is printed with
the CPU time (user + system) of the process, which another busy program on the machine
disturbs less than the wall time. JSBSim is timed again just before each run (20 trims), and
the ratio is the median of the runs' own ratios: a machine whose speed drifts during the
benchmark (a shared one does, by up to 2x) slows both sides of each ratio alike.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import tempfile
import time
from typing import Any

from bench_support import aerotool_argv, c182_ready  # this folder's (the scripts run from here)

POINTS = 10_000
COMMAND = ["trim", "cessna182", "--speed", "100:300:0.02"]
OUTPUTS = {"csv": ["--csv", "{dir}/rows.csv"], "jsonl": ["--jsonl", "{dir}/rows.jsonl"], "json": ["--json"],
           "table": []}
GOAL = 100.0


def jsbsim_trim_seconds(fdm: Any, n: int = 20) -> tuple[float, float] | None:
    """Mean wall and CPU time of one JSBSim c182 steady trim over `n` (None if its trim did not converge).

    The same measurement as ``benchmarks/trim_bench.py`` (which gives the wall time only).
    """
    t0, c0 = time.perf_counter(), time.process_time()
    ok = 0
    for _ in range(n):
        fdm.run_ic()
        try:
            fdm["simulation/do_simple_trim"] = 1
            ok += 1
        except Exception:  # JSBSim raises when its trim does not converge
            pass
    return ((time.perf_counter() - t0) / n, (time.process_time() - c0) / n) if ok else None


def timed(argv: list[str], runs: int, fdm: Any) -> dict[str, list[float]]:
    """Wall and CPU times (user + system, s) of `runs` runs of `argv` (after one warm-up run), each after a
    JSBSim sample (its per-trim wall and CPU time) when `fdm` is given.

    Bytecode is written (a ``PYTHONDONTWRITEBYTECODE`` of the caller is dropped), so the warm-up
    caches it as an installed package has it, and no run pays for compiling the sources.
    """
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    out: dict[str, list[float]] = {"wall": [], "cpu": [], "js_wall": [], "js_cpu": []}
    for _ in range(runs):
        js = None if fdm is None else jsbsim_trim_seconds(fdm)
        if js is not None:
            out["js_wall"].append(js[0])
            out["js_cpu"].append(js[1])
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
        out["wall"].append(time.perf_counter() - start)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        out["cpu"].append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runs", type=int, default=5, help="timed runs per output (the median is printed)")
    parser.add_argument("--outputs", default=",".join(OUTPUTS), help="which outputs: csv,jsonl,json,table")
    args = parser.parse_args()
    print(f"aerotool {' '.join(COMMAND)} ({POINTS + 1} trims), whole process, median of {args.runs}:")
    fdm = c182_ready()
    if fdm is None or jsbsim_trim_seconds(fdm) is None:
        print("JSBSim: not installed (pip install jsbsim) or its trim failed; no comparison")
        fdm = None
    base = aerotool_argv()
    med = statistics.median
    with tempfile.TemporaryDirectory() as folder:
        for name in args.outputs.split(","):
            argv = [*base, *COMMAND, *(a.format(dir=folder) for a in OUTPUTS[name])]
            t = timed(argv, args.runs, fdm)
            line = f"{name:5s}: median {med(t['wall']):6.3f} s wall, {med(t['cpu']):6.3f} s CPU"
            if t["js_wall"] and len(t["js_wall"]) == len(t["wall"]):
                wall = med([j * POINTS / w for j, w in zip(t["js_wall"], t["wall"])])
                cpu = med([j * POINTS / c for j, c in zip(t["js_cpu"], t["cpu"])])
                line += (f"; JSBSim one trim {med(t['js_wall']) * 1e3:.2f} ms (x {POINTS} = "
                         f"{med(t['js_wall']) * POINTS:.1f} s); JSBSim x {POINTS} / this: {wall:6.1f}x wall, "
                         f"{cpu:6.1f}x CPU (goal {GOAL:g}x)")
            print(line)


if __name__ == "__main__":
    main()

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
disturbs less than the wall time.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import tempfile
import time

from bench_support import aerotool_argv, c182_ready  # this folder's (the scripts run from here)

POINTS = 10_000
COMMAND = ["trim", "cessna182", "--speed", "100:300:0.02"]
OUTPUTS = {"csv": ["--csv", "{dir}/rows.csv"], "jsonl": ["--jsonl", "{dir}/rows.jsonl"], "json": ["--json"],
           "table": []}
GOAL = 100.0


def jsbsim_trim_seconds(n: int = 20) -> tuple[float, float] | None:
    """Mean wall and CPU time of one JSBSim c182 steady trim (None if jsbsim is not installed).

    The same measurement as ``benchmarks/trim_bench.py`` (which gives the wall time only).
    """
    fdm = c182_ready()
    if fdm is None:
        return None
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


def timed(argv: list[str], runs: int) -> tuple[float, float]:
    """Median wall time and median CPU time (user + system, s) of `runs` runs of `argv` (after one warm-up run).

    Bytecode is written (a ``PYTHONDONTWRITEBYTECODE`` of the caller is dropped), so the warm-up
    caches it as an installed package has it, and no run pays for compiling the sources.
    """
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    walls, cpus = [], []
    for _ in range(runs):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
        walls.append(time.perf_counter() - start)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpus.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return statistics.median(walls), statistics.median(cpus)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runs", type=int, default=5, help="timed runs per output (the median is printed)")
    parser.add_argument("--outputs", default=",".join(OUTPUTS), help="which outputs: csv,jsonl,json,table")
    args = parser.parse_args()
    print(f"aerotool {' '.join(COMMAND)} ({POINTS + 1} trims), whole process, median of {args.runs}:")
    js = jsbsim_trim_seconds()
    if js is None:
        print("JSBSim: not installed (pip install jsbsim) or its trim failed; no comparison")
    else:
        budget = js[0] * POINTS / GOAL
        print(f"JSBSim c182 trim, one: {js[0] * 1e3:.3f} ms wall ({js[1] * 1e3:.3f} ms CPU); x {POINTS} = "
              f"{js[0] * POINTS:.1f} s; the goal ({GOAL:g}x faster) is a whole run within {budget:.3f} s")
    base = aerotool_argv()
    with tempfile.TemporaryDirectory() as folder:
        for name in args.outputs.split(","):
            argv = [*base, *COMMAND, *(a.format(dir=folder) for a in OUTPUTS[name])]
            wall, cpu = timed(argv, args.runs)
            ratio = "" if js is None else (f"   JSBSim x {POINTS} / this: {js[0] * POINTS / wall:6.1f}x wall, "
                                           f"{js[1] * POINTS / cpu:6.1f}x CPU (goal {GOAL:g}x)")
            print(f"{name:5s}: median {wall:6.3f} s wall, {cpu:6.3f} s CPU{ratio}")


if __name__ == "__main__":
    main()

"""Start-up time of ``aerotool neutral-point cessna182 --json`` against ``import numpy``.

The goal (issue 2) is at most twice the time of ``python -c "import numpy"``: a command
that prints one number should cost little more than the numeric library it needs.

Usage::

    python benchmarks/startup.py             # best of 15 runs each, and the ratio
    python benchmarks/startup.py --runs 30 --imports 15

``--imports N`` also lists the N slowest top-level imports of the aerotool command
(from ``python -X importtime``), to see what to make lazy when the ratio is too high.
Prints figures only; exit code 0 unless a command fails (``--check`` exits 1 above 2x).
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import time

from bench_support import aerotool_argv  # this folder's (the scripts run from here)

GOAL = 2.0
COMMAND = ["neutral-point", "cessna182", "--json"]


def run_env(bytecode: bool) -> dict[str, str]:
    """The environment for the timed runs.

    With `bytecode`, PYTHONDONTWRITEBYTECODE is dropped so that the warm-up run caches
    aerotool's bytecode (``__pycache__``, git-ignored), as a ``pip install`` does; otherwise
    an editable checkout under PYTHONDONTWRITEBYTECODE=1 recompiles every module each run.
    """
    env = dict(os.environ)
    if bytecode:
        env.pop("PYTHONDONTWRITEBYTECODE", None)
    return env


def best_of(argv: list[str], runs: int, env: dict[str, str] | None = None) -> float:
    """Smallest wall time (s) of `runs` runs of `argv`, output discarded; raises on failure."""
    best = float("inf")
    for _ in range(runs):
        start = time.perf_counter()
        subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
        best = min(best, time.perf_counter() - start)
    return best


def slowest_imports(argv: list[str], count: int, env: dict[str, str]) -> list[tuple[float, str]]:
    """The `count` slowest imports (cumulative ms, module) one or two levels deep."""
    env = {**env, "PYTHONPROFILEIMPORTTIME": "1"}
    proc = subprocess.run(argv, capture_output=True, text=True, env=env, check=True)
    rows = []
    for line in proc.stderr.splitlines():
        m = re.match(r"import time:\s+\d+ \|\s+(\d+) \|( *)(\S+)", line)
        if m and len(m.group(2)) <= 3:
            rows.append((int(m.group(1)) / 1000.0, m.group(3)))
    return sorted(rows, reverse=True)[:count]


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print its figures."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=15, help="runs per command; the best is kept (default 15)")
    parser.add_argument("--imports", type=int, default=0, metavar="N", help="also list the N slowest imports")
    parser.add_argument("--check", action="store_true", help=f"exit 1 if the ratio is above {GOAL:g}")
    parser.add_argument("--no-bytecode", action="store_true",
                        help="keep PYTHONDONTWRITEBYTECODE as it is (default: cache bytecode like an install)")
    args = parser.parse_args(argv)

    env = run_env(bytecode=not args.no_bytecode)
    baseline_argv = [sys.executable, "-c", "import numpy"]
    tool_argv = [*aerotool_argv(), *COMMAND]
    best_of(tool_argv, 1, env)  # warm the file cache and the bytecode
    best_of(baseline_argv, 1, env)
    baseline = best_of(baseline_argv, args.runs, env)
    tool = best_of(tool_argv, args.runs, env)
    ratio = tool / baseline
    print(f"python -c 'import numpy'       {baseline * 1000:8.1f} ms  (best of {args.runs})")
    print(f"{' '.join(['aerotool', *COMMAND]):30s} {tool * 1000:8.1f} ms  (best of {args.runs}; {tool_argv[0]})")
    verdict = "met" if ratio <= GOAL else "NOT met"
    print(f"ratio                          {ratio:8.2f} x  (goal <= {GOAL:g} x: {verdict})")
    print(f"bytecode cached: {'no (PYTHONDONTWRITEBYTECODE kept)' if args.no_bytecode else 'yes'}")
    if args.imports:
        print(f"\nslowest imports of the aerotool command (cumulative ms, {sys.executable} -X importtime):")
        for ms, module in slowest_imports(tool_argv, args.imports, env):
            print(f"  {ms:8.1f}  {module}")
    return 1 if args.check and ratio > GOAL else 0


if __name__ == "__main__":
    sys.exit(main())

"""What the benchmarks share: the aerotool command to time, and JSBSim's c182 ready to trim.

Imported by the scripts of this folder (run as ``python benchmarks/NAME.py``, so this folder
is on ``sys.path``).
"""

from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path
from typing import Any


def aerotool_argv() -> list[str]:
    """The installed console script next to this interpreter, else ``python -m aerotool``."""
    script = Path(sys.executable).with_name("aerotool")
    if script.is_file() and os.access(script, os.X_OK):
        return [str(script)]
    found = shutil.which("aerotool")
    if found and Path(found).resolve().parent == Path(sys.executable).resolve().parent:
        return [found]
    return [sys.executable, "-m", "aerotool"]


def c182_ready() -> Any | None:
    """A JSBSim FDM with the c182 loaded, initialised and run 20 frames (None if jsbsim is not installed)."""
    try:
        import jsbsim  # type: ignore[import-not-found]
    except ImportError:
        return None
    fdm = jsbsim.FGFDMExec(jsbsim.get_default_root_dir())
    fdm.set_debug_level(0)
    fdm.load_model("c182")
    fdm["ic/h-sl-ft"] = 5000
    fdm["ic/vc-kts"] = 110
    fdm["ic/gamma-deg"] = 0
    fdm.run_ic()
    fdm["propulsion/set-running"] = -1
    fdm["fcs/mixture-cmd-norm"] = 1.0
    fdm["fcs/throttle-cmd-norm"] = 0.8
    for _ in range(20):
        fdm.run()
    return fdm

"""What the SI-output tests share: the exact conversion factors, and how to find imperial units in keys."""

from __future__ import annotations

import re
from typing import Any

FT = 0.3048  # m, exact by definition
LBF = 4.4482216152605  # N, exact by definition
SLUG = LBF / FT  # kg: 1 lbf / (1 ft/s^2)
HP_KW = 550 * FT * LBF / 1000  # 1 hp = 550 ft*lbf/s, in kW

TOKEN = re.compile(r"(?:^|_)(?:ft|ft2|ft3|lb|slug|hp)(?:_|$)")
"""An imperial unit in a key name (``V_ft_s``, ``thrust_lb``, ``density_slug_ft3``)."""


def keys(obj: Any) -> set[str]:
    """Every key of a JSON value, nested ones included."""
    if isinstance(obj, dict):
        return set(obj) | {k for v in obj.values() for k in keys(v)}
    if isinstance(obj, list):
        return {k for v in obj for k in keys(v)}
    return set()

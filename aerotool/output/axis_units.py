"""Swept quantities in the units shown: their values, and labels that end in ``[unit]``.

The ranged commands (``linearize``, ``handling``, ``response`` with lists or ranges) carry
each swept quantity under its row key (``V_ft_s``, ``h_ft``, ``throttle``, a ``--set`` key
such as ``mass.weight``), its values in that key's unit, and label it with the unit in
brackets (``airspeed V [ft/s]``, ``mass.weight [lb]``). Tables and figures show them
through :func:`key_factor` and :func:`label_shown`: in SI units (``--units si``) the values
are scaled as the JSON and CSV scale that key (:func:`aerotool.output.units.columns`) and
the unit is renamed (:func:`aerotool.output.units.key_unit`); units without a dimension to
convert (``deg``, ``cbar``, ``0..1``, ``1/rad``) stay as they are.
"""

from __future__ import annotations

import re
from typing import Any

import numpy as np

from aerotool.output import units

_BRACKET = re.compile(r"\[(?P<unit>[^\],]+)(?P<rest>[^\]]*)\]$")


def key_factor(key: str) -> float:
    """The factor on the values of a row key in the units shown (``V_ft_s``: 0.3048 in SI, 1 in imperial)."""
    return units.columns([key])[1][0]


def label_shown(key: str, label: str) -> str:
    """A label ending in ``[unit]`` (or ``[unit, words]``) with the unit of `key` in the units shown.

    >>> label_shown("V_ft_s", "airspeed V [ft/s]")  # imperial units shown
    'airspeed V [ft/s]'
    """
    m = _BRACKET.search(label)
    if m is None:
        return label
    return f"{label[:m.start()]}[{units.key_unit(key, m.group('unit').strip())}{m.group('rest')}]"


def axis_shown(key: str, label: str, values: Any) -> tuple[str, Any]:
    """A swept quantity's label and values (an array) in the units shown."""
    return label_shown(key, label), np.asarray(values, dtype=float) * key_factor(key)

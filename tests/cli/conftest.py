"""Fixtures of the command-line tests."""

from __future__ import annotations

from collections.abc import Iterator

import pytest


@pytest.fixture
def close_figures() -> Iterator[None]:
    """Close the figures a test kept instead of rendering (pyplot holds them otherwise)."""
    yield
    import matplotlib.pyplot as plt

    plt.close("all")

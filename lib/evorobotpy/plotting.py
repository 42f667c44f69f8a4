"""Shared by the plot scripts: show a figure where a display exists, else save a PNG."""
from __future__ import annotations

from typing import Any

from evorobotpy import display


def pyplot() -> Any:
    """matplotlib.pyplot, drawing off-screen (Agg) where there is no display."""
    import matplotlib
    if not display.available():
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def show_or_save(plt: Any, png_path: str) -> None:
    """Show the figure in a window, or save it as `png_path` without a display."""
    if plt.get_backend().lower() == "agg":
        plt.savefig(png_path, dpi=100)
        print(f"no display: plot saved to {png_path}")
    else:
        plt.show()

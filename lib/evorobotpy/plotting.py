"""Shared by the plot scripts: show a figure where a display exists, else save a PNG."""
from evorobotpy import display


def pyplot():
    import matplotlib
    if not display.available():
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def show_or_save(plt, png_path):
    if plt.get_backend().lower() == "agg":
        plt.savefig(png_path, dpi=100)
        print(f"no display: plot saved to {png_path}")
    else:
        plt.show()

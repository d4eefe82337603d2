"""matplotlib with the Agg backend (no display), and saving a figure as PNG + SVG. The figures themselves are drawn
by the functions in wheelset_py.figures; the entry points (plot_*, study) create and save them here."""
import os
import sys

try:
    import matplotlib
except ImportError:  # the tool prints its warning when this exits non-zero
    sys.exit("wheelset_py: matplotlib is not installed (Debian: python3-matplotlib); no figures drawn")
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

__all__ = ["plt", "save"]


def save(fig, folder, stem, dpi, tight=True):
    """Writes folder/stem.png and .svg at `dpi` (after tight_layout unless `tight` is False, for figures with a
    layout engine of their own) and closes the figure."""
    if tight:
        fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(folder, f"{stem}.{ext}"), dpi=dpi)
    plt.close(fig)

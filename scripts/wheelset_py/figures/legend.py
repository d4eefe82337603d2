"""Legends placed where they hide no data, and a figure's set-up description as a wrapped suptitle."""
import numpy as np
from matplotlib.font_manager import FontProperties

# Legend positions tried inside the axes, in order; the first one whose box covers no drawn point is used.
_INSIDE = ("lower right", "upper left", "upper right", "lower left", "center right", "center left",
           "lower center", "upper center")
_NO_LINE = ("None", "none", "", " ")


def _sampled(xy):
    """Points along the segments of a polyline (n + 1 per segment, n = 60 times its longer side in axes fraction,
    at least 1), so that a legend box between two vertices is seen too."""
    if len(xy) < 2:
        return np.empty((0, 2))
    d = xy[1:] - xy[:-1]
    span = np.fmax(np.abs(d[:, 0]), np.abs(d[:, 1]))
    n = np.maximum(1, np.floor(60 * np.nan_to_num(span, nan=0.0))).astype(int)
    seg = np.repeat(np.arange(len(d)), n + 1)
    k = np.arange(len(seg)) - np.repeat(np.cumsum(n + 1) - (n + 1), n + 1)
    return xy[:-1][seg] + (d[seg] * k[:, None]) / n[seg][:, None]


def drawn_points(ax):
    """Axes-fraction coordinates (an n x 2 array) of what is drawn in `ax`: the points of its collections and
    points along its lines (NaN points, gaps in lines, left out)."""
    to_axes = ax.transAxes.inverted()
    pts = [np.empty((0, 2))]
    for coll in ax.collections:
        offs = coll.get_offsets()
        if len(offs):
            pts.append(to_axes.transform(coll.get_offset_transform().transform(offs)))
    for line in ax.lines:
        xy = to_axes.transform(line.get_transform().transform(line.get_xydata()))
        pts.append(xy if len(xy) == 1 or line.get_linestyle() in _NO_LINE else _sampled(xy))
    pts = np.concatenate(pts)
    return pts[~np.isnan(pts).any(axis=1)]


def place_legend(fig, ax, below=-0.14, **kw):
    """A legend inside the axes at a place where it hides no drawn point and no line; below the axes (outside,
    `below` in axes fraction) when every place inside would. Call it once the figure is complete (titles
    included), as it draws the figure to measure the legend."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    to_axes = ax.transAxes.inverted()
    pts = drawn_points(ax)
    x, y = pts[:, 0], pts[:, 1]
    margin = 0.03  # axes fraction, for markers' size and a later change of the layout
    for loc in _INSIDE:
        leg = ax.legend(loc=loc, **kw)
        box = leg.get_window_extent(renderer).transformed(to_axes)
        x0, y0, x1, y1 = box.x0 - margin, box.y0 - margin, box.x1 + margin, box.y1 + margin
        if not np.any((x0 <= x) & (x <= x1) & (y0 <= y) & (y <= y1)):
            return leg
        leg.remove()
    ncol = min(3, len(ax.get_legend_handles_labels()[0]))
    return ax.legend(loc="upper center", bbox_to_anchor=(0.5, below), ncol=ncol, frameon=False, **kw)


SETUP_FONTSIZE = 8


def setup_title(fig, setup):
    """The set-up description as the figure's suptitle: one line per '; '-separated part, each wrapped at word
    boundaries to the figure's width as measured with the renderer, so that no line is clipped (the constrained
    layout engine keeps it clear of the axes titles)."""
    if not setup.strip():
        return
    renderer = fig.canvas.get_renderer()
    font = FontProperties(size=SETUP_FONTSIZE)
    avail = 0.96 * fig.get_figwidth() * fig.dpi

    def width(text):
        return renderer.get_text_width_height_descent(text, font, ismath=False)[0]

    lines = []
    for part in setup.split("; "):
        cur = ""
        for word in part.split():
            trial = f"{cur} {word}" if cur else word
            if cur and width(trial) > avail:
                lines.append(cur)
                cur = word
            else:
                cur = trial
        if cur:
            lines.append(cur)
    fig.suptitle("\n".join(lines), fontsize=SETUP_FONTSIZE, color="0.25")

#!/usr/bin/python3
"""Root locus of a `wheelset stability --out DIR` directory: DIR/root_locus.png (and .svg).

The critical speed is read from DIR/stability.json (keys critical_speed, critical_frequency) when that file exists."""
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from wheelset_csv import read_csv  # noqa: E402

# Legend positions tried inside the axes, in order; the first one whose box covers no drawn point is used.
_INSIDE = ("lower right", "upper left", "upper right", "lower left", "center right", "center left",
           "lower center", "upper center")


def hunting_branch(d):
    """The hunting-mode eigenvalue at each speed, sorted by speed: [(speed, real, frequency)]. Where a speed has
    several hunting rows (repeated rows), the one with the largest real part is kept."""
    best = {}
    for v, h, re, f in zip(d["speed"], d["hunting"], d["real"], d["frequency"]):
        if h == 1 and (v not in best or re > best[v][0]):
            best[v] = (re, f)
    return [(v, re, f) for v, (re, f) in sorted(best.items())]


def hunting_at(d, speed):
    """(real, frequency) of the hunting mode at `speed`, interpolated linearly between the two computed speeds
    around it (the nearest computed speed when it is outside the range). None without hunting rows."""
    b = hunting_branch(d)
    if not b:
        return None
    if speed <= b[0][0]:
        return b[0][1], b[0][2]
    if speed >= b[-1][0]:
        return b[-1][1], b[-1][2]
    for (v0, r0, f0), (v1, r1, f1) in zip(b, b[1:]):
        if v0 <= speed <= v1:
            w = (speed - v0) / (v1 - v0) if v1 > v0 else 0.0
            return r0 + w * (r1 - r0), f0 + w * (f1 - f0)
    return None


def _drawn_points(ax):
    """Axes-fraction coordinates of what is drawn in `ax`: the points of its collections and points along its
    lines (each segment sampled, so that a legend box between two vertices is seen too)."""
    to_axes = ax.transAxes.inverted()
    pts = []
    for coll in ax.collections:
        offs = coll.get_offsets()
        if len(offs):
            pts.extend(to_axes.transform(coll.get_offset_transform().transform(offs)))
    for line in ax.lines:
        xy = to_axes.transform(line.get_transform().transform(line.get_xydata()))
        if len(xy) == 1 or line.get_linestyle() in ("None", "none", "", " "):
            pts.extend(xy)
            continue
        for (x0, y0), (x1, y1) in zip(xy, xy[1:]):
            n = max(1, int(60 * max(abs(x1 - x0), abs(y1 - y0))))
            pts.extend((x0 + (x1 - x0) * k / n, y0 + (y1 - y0) * k / n) for k in range(n + 1))
    return [(x, y) for x, y in pts if x == x and y == y]  # drop NaN (gaps in lines)


def place_legend(fig, ax, below=-0.14, **kw):
    """A legend inside the axes at a place where it hides no drawn point and no line; below the axes (outside,
    `below` in axes fraction) when every place inside would. Call it once the figure is complete (titles
    included), as it draws the figure to measure the legend."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    to_axes = ax.transAxes.inverted()
    pts = _drawn_points(ax)
    margin = 0.03  # axes fraction, for markers' size and a later change of the layout
    for loc in _INSIDE:
        leg = ax.legend(loc=loc, **kw)
        box = leg.get_window_extent(renderer).transformed(to_axes)
        x0, y0, x1, y1 = box.x0 - margin, box.y0 - margin, box.x1 + margin, box.y1 + margin
        if not any(x0 <= x <= x1 and y0 <= y <= y1 for x, y in pts):
            return leg
        leg.remove()
    ncol = min(3, len(ax.get_legend_handles_labels()[0]))
    return ax.legend(loc="upper center", bbox_to_anchor=(0.5, below), ncol=ncol, frameon=False, **kw)


def draw(fig, ax, d, critical_speed=None, critical_frequency=None):
    """Eigenvalues (real part vs frequency), the hunting mode coloured by speed, and the hunting eigenvalue at the
    critical speed when `critical_speed` is given (its frequency interpolated from the hunting rows unless
    `critical_frequency` is given). The legend lists only what is drawn and hides no data."""
    hunt = [i for i, h in enumerate(d["hunting"]) if h == 1]
    other = [i for i, h in enumerate(d["hunting"]) if h == 0 and abs(d["real"][i]) < 60]
    if other:
        ax.scatter([d["real"][i] for i in other], [d["frequency"][i] for i in other], s=6, c="0.7",
                   label="other modes")
    if hunt:
        sc = ax.scatter([d["real"][i] for i in hunt], [d["frequency"][i] for i in hunt], s=12,
                        c=[d["speed"][i] for i in hunt], cmap="viridis", label="hunting mode")
        fig.colorbar(sc, ax=ax, label="speed [m/s]")
    ax.axvline(0, color="k", lw=0.8)
    if critical_speed is not None:
        at = hunting_at(d, critical_speed)
        if at is not None:
            re, f = at
            if critical_frequency is not None:
                f = critical_frequency
            ax.scatter([re], [f], s=140, marker="*", c="red", edgecolors="k", linewidths=0.6, zorder=5,
                       label=f"critical speed {critical_speed:.3g} m/s, {f:.3g} Hz")
    ax.set_xlabel("real part [1/s]")
    ax.set_ylabel("frequency [Hz]")
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        place_legend(fig, ax, fontsize=9)


def main(folder):
    d, _ = read_csv(os.path.join(folder, "eigenvalues.csv"))
    crit = {}
    jpath = os.path.join(folder, "stability.json")
    if os.path.exists(jpath):
        with open(jpath) as f:
            crit = json.load(f)
    fig, ax = plt.subplots(figsize=(7, 5))
    draw(fig, ax, d, critical_speed=crit.get("critical_speed"), critical_frequency=crit.get("critical_frequency"))
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(folder, f"root_locus.{ext}"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main(sys.argv[1])

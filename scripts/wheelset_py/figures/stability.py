"""The root locus of a stability sweep (d: the columns of eigenvalues.csv) and the hunting branch in it."""
import numpy as np

from .legend import place_legend


def hunting_branch(d):
    """The hunting-mode eigenvalue at each speed, sorted by speed: arrays (speed, real, frequency). Where a speed
    has several hunting rows (repeated rows), the first one with the largest real part is kept."""
    hunt = np.flatnonzero(d["hunting"] == 1)
    speeds = np.unique(d["speed"][hunt])
    keep = []
    for v in speeds:
        rows = hunt[d["speed"][hunt] == v]
        keep.append(rows[np.argmax(d["real"][rows])])
    keep = np.array(keep, dtype=int)
    return speeds, d["real"][keep], d["frequency"][keep]


def hunting_at(d, speed):
    """(real, frequency) of the hunting mode at `speed`, interpolated linearly between the two computed speeds
    around it (the nearest computed speed when it is outside the range). None without hunting rows."""
    v, re, f = hunting_branch(d)
    if not len(v):
        return None
    if speed <= v[0]:
        return re[0], f[0]
    if speed >= v[-1]:
        return re[-1], f[-1]
    j = int(np.searchsorted(v, speed, side="left"))  # v[j - 1] < speed <= v[j]
    w = (speed - v[j - 1]) / (v[j] - v[j - 1]) if v[j] > v[j - 1] else 0.0
    return re[j - 1] + w * (re[j] - re[j - 1]), f[j - 1] + w * (f[j] - f[j - 1])


def root_locus(ax, d, critical_speed=None, critical_frequency=None):
    """Eigenvalues (real part vs frequency), the hunting mode coloured by speed, and the hunting eigenvalue at the
    critical speed when `critical_speed` is given (its frequency interpolated from the hunting rows unless
    `critical_frequency` is given). The legend lists only what is drawn and hides no data; it is placed from the
    figure as drawn, so a title set afterwards is not taken into account."""
    fig = ax.figure
    hunt = d["hunting"] == 1
    other = (d["hunting"] == 0) & (np.abs(d["real"]) < 60)
    if other.any():
        ax.scatter(d["real"][other], d["frequency"][other], s=6, c="0.7", label="other modes")
    if hunt.any():
        sc = ax.scatter(d["real"][hunt], d["frequency"][hunt], s=12, c=d["speed"][hunt], cmap="viridis",
                        label="hunting mode")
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

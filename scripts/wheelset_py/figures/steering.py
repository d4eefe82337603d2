"""Steady-state steering: normalised yaw moment versus normalised lateral force (the paper's Figures 10 and 11)."""
import matplotlib.pyplot as plt
import numpy as np


def steady_steering(axs, st, two_point, radii=(0.0, 500.0)):
    """One panel per track radius [m] (0: tangent track). st: the columns of steady.csv, one line per lateral
    displacement (dashed where a flange touches); two_point: {"left"/"right": the columns of
    steady_two_point_<wheel>.csv}, one dotted line per yaw with the applied lateral force swept. Rows that are not
    steady states (not converged, or a wheel that would lift) are left out."""
    ys = np.unique(st["y"])
    colours = plt.cm.coolwarm(np.arange(len(ys)) / max(1, len(ys) - 1))
    lifts = np.minimum(st["N_left"], st["N_right"]) < 0
    for ax, R in zip(axs, radii):
        for y, colour in zip(ys, colours):
            rows = (st["radius"] == R) & (st["y"] == y) & (st["converged"] == 1) & ~lifts
            if not rows.any():
                continue
            flange = bool(np.any((st["flange_left"][rows] != 0) | (st["flange_right"][rows] != 0)))
            ax.plot(st["lateral_force_norm"][rows], st["yaw_moment_norm"][rows], "--" if flange else "-",
                    color=colour, label=f"y = {1e3 * y:+.0f} mm" + (" (flange)" if flange else ""))
        labelled = False
        for wheel, marker in (("left", "^"), ("right", "v")):
            tp = two_point[wheel]
            for yaw in np.unique(tp["yaw"]):
                rows = (tp["radius"] == R) & (tp["yaw"] == yaw) & (tp["converged"] == 1)
                if not rows.any():
                    continue
                ax.plot(tp["lateral_force_norm"][rows], tp["yaw_moment_norm"][rows], ":", color="0.25", lw=0.6,
                        marker=marker, ms=3.5, mfc="none",
                        label=None if labelled else "tread + flange (two-point), lateral force swept at each yaw")
                labelled = True
        ax.set_title("tangent track" if R == 0 else f"curve R = {R:.0f} m")
        ax.set_xlabel("normalised lateral force [-]"); ax.grid(alpha=0.3)
    axs[0].set_ylabel("normalised yaw moment [-]")
    axs[1].legend(fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))

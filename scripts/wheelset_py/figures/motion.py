"""The study's figures of what the motion does: return map of the cycle amplitudes, bifurcation diagram, basin map.
Their data are the tool's JSON outputs (lists of dicts, as read with json.load)."""
import matplotlib.pyplot as plt
import numpy as np

from ..words import MOTION

OUTCOME_STYLE = {"limit_cycle": ("o", "C0"), "growth": ("^", "C2"), "decay": ("v", "C7"), "irregular": ("*", "C3"),
                 "not_settled": ("s", "C4"), "wheel_lift": ("x", "C1"), "wheel_climb": ("P", "C5"), "failure": ("X", "k")}


def _column(entries, key):
    return np.array([e[key] for e in entries], dtype=float)


def return_map(ax, cycles):
    """Each cycle's amplitude against the previous one for every run of limit_cycles.json (marker: initial offset,
    colour: speed), with the diagonal."""
    speeds = np.unique(_column(cycles, "speed"))
    offsets = np.unique(_column(cycles, "initial_y"))
    markers = dict(zip(offsets, "osD^v<>"))
    cmap = plt.cm.viridis
    colour = {v: cmap(i / max(1, len(speeds) - 1)) for i, v in enumerate(speeds)}
    for e in cycles:
        amp = 1e3 * np.array([c[1] for c in e["cycles"]], dtype=float)
        if len(amp) > 1:
            ax.plot(amp[:-1], amp[1:], markers[e["initial_y"]], color=colour[e["speed"]], ms=3.5, mfc="none", ls="")
    lim = [0, 8.5]
    ax.plot(lim, lim, "k:", lw=0.8)
    ax.set_xlabel("amplitude of cycle k [mm]"); ax.set_ylabel("amplitude of cycle k+1 [mm]"); ax.grid(alpha=0.3)
    for y0, m in markers.items():
        ax.plot([], [], m, color="0.3", mfc="none", ls="", label=f"from {1e3 * y0:g} mm")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.25, 1.0))
    if len(speeds):
        sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(speeds.min(), speeds.max()))
        ax.figure.colorbar(sm, ax=ax, label="speed [m/s]")
    ax.set_title("Return map of the cycle amplitudes")


def bifurcation(axs, bif, eig, critical_speed, flange_clearance):
    """The attractor followed down and up in speed (bif: the output of `wheelset bifurcation`): amplitude with its
    range over the cycles (axs[0]) and frequency against the linear hunting mode (axs[1]; eig: the columns of
    eigenvalues.csv); the linear critical speed and the flange clearance [m] marked."""
    for branch, marker, colour in (("down", "v", "C0"), ("up", "^", "C1")):
        pts = bif[branch]
        v = _column(pts, "speed")
        axs[0].vlines(v, 1e3 * _column(pts, "amplitude_min"), 1e3 * _column(pts, "amplitude_max"), color=colour, lw=1)
        axs[0].plot(v, 1e3 * _column(pts, "amplitude"), marker, color=colour, ms=4, ls="",
                    label=f"speed stepped {branch}")
        axs[1].plot(v, _column(pts, "frequency"), marker, color=colour, ms=4, ls="",
                    label=f"limit cycle, speed stepped {branch}")
    hunt = eig["hunting"] == 1
    axs[1].plot(eig["speed"][hunt], eig["frequency"][hunt], "k-", lw=1, label="linear hunting mode")
    for ax in axs:
        if critical_speed is not None:
            ax.axvline(critical_speed, color="r", ls="--", lw=1, label=f"linear critical speed {critical_speed:.2f} m/s")
        ax.set_xlabel("speed [m/s]"); ax.grid(alpha=0.3)
    axs[0].axhline(1e3 * flange_clearance, color="0.4", ls=":", lw=1, label="flange clearance")
    axs[0].set_ylabel("amplitude of y [mm] (bars: range over the cycles)"); axs[0].set_ylim(bottom=0)
    axs[1].set_ylabel("frequency [Hz]")
    axs[0].legend(fontsize=8, loc="lower right"); axs[1].legend(fontsize=8, loc="upper left")
    axs[0].set_title("Amplitude of the attractor"); axs[1].set_title("Non-linear and linear hunting frequency")


def basin(ax, entries, critical_speed, distance):
    """The class of the motion after a run of `distance` [m] from each initial offset and speed (entries: the
    output of `wheelset limit-cycle`)."""
    outcome = np.array([e["outcome"] for e in entries], dtype=str)
    speed, y0 = _column(entries, "speed"), 1e3 * _column(entries, "initial_y")
    for name, (marker, colour) in OUTCOME_STYLE.items():
        rows = outcome == name
        if rows.any():
            ax.plot(speed[rows], y0[rows], marker, color=colour, ms=9, ls="", label=MOTION[name])
    if critical_speed is not None:
        ax.axvline(critical_speed, color="r", ls="--", lw=1, label="linear critical speed")
    ax.set_xlabel("speed [m/s]"); ax.set_ylabel("initial lateral offset [mm]"); ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.01, 0.5))
    ax.set_title(f"What the motion does after {distance} m, by initial offset and speed")

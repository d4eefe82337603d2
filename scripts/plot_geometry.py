#!/usr/bin/python3
"""Figures of a contact table written by `wheelset geometry --out DIR`: rolling-radius difference, contact angles,
roll and height, conicity, and the contact points drawn on the wheel and rail profiles (PNG in DIR)."""
import csv
import json
import math
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.font_manager import FontProperties

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_stability import place_legend  # noqa: E402


def read_csv(path):
    with open(path) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    head = [h.split(" [")[0].strip() for h in rows[0]]
    cols = {h: [] for h in head}
    for r in rows[1:]:
        for h, v in zip(head, r):
            cols[h].append(float(v) if v.strip() else math.nan)
    return cols


def branches(t):
    """Split the rows of the table at branch changes so that lines do not join across contact jumps."""
    out, cur, last = [], [], None
    for i, b in enumerate(t["branch"]):
        if last is not None and b != last:
            out.append(cur)
            cur = []
        cur.append(i)
        last = b
    out.append(cur)
    return out


def mm(v):
    return [x * 1e3 for x in v]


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


def save(fig, folder, stem):
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(folder, f"{stem}.{ext}"), dpi=120)
    plt.close(fig)


def main(folder):
    t = read_csv(os.path.join(folder, "contact_table.csv"))
    with open(os.path.join(folder, "summary.json")) as f:
        summary = json.load(f)
    setup = summary.get("setup", "")
    parts = branches(t)
    y = mm(t["y"])

    def branch_plot(ax, values, **kw):
        for k, idx in enumerate(parts):
            ax.plot([y[i] for i in idx], [values[i] for i in idx], **(kw if k == 0 else {**kw, "label": None}))

    # Rolling-radius difference.
    fig, ax = plt.subplots(figsize=(8, 5), layout="constrained")
    dr = [(a - b) * 1e3 for a, b in zip(t["r_L"], t["r_R"])]
    branch_plot(ax, dr, color="C0", label="r_L - r_R")
    ax.set_xlabel("lateral displacement y [mm] (left +)")
    ax.set_ylabel("rolling-radius difference r_L - r_R [mm]")
    ax.grid(True, alpha=0.3)
    ax.set_title("Rolling-radius difference versus lateral displacement", fontsize=11)
    setup_title(fig, setup)
    save(fig, folder, "delta_r")

    # Contact angles (relative to the axle) of the active and second contacts.
    fig, ax = plt.subplots(figsize=(8, 5.5), layout="constrained")
    for s, c in (("L", "C0"), ("R", "C3")):
        branch_plot(ax, [math.degrees(v) for v in t["delta_" + s]], color=c, label=f"$\\delta_{s}$, active contact")
        sec = [math.degrees(v) if g <= 1e-5 else math.nan for v, g in zip(t["delta2_" + s], t["gap2_" + s])]
        if any(not math.isnan(v) for v in sec):
            ax.plot(y, sec, "o", ms=4, color=c, label=f"$\\delta_{s}$, second contact touching (two-point)")
    onset_label = "flange-contact onset"
    for key in ("left", "right"):
        yf = summary.get("flange_contact_y", {}).get(key)
        if yf is not None:
            ax.axvline(yf * 1e3, color="gray", ls=":", lw=1, label=onset_label)
            onset_label = None
    ax.set_xlabel("lateral displacement y [mm]")
    ax.set_ylabel("contact angle relative to the axle [deg]")
    ax.grid(True, alpha=0.3)
    # below the axes, so that it covers no curve
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=3, frameon=False)
    ax.set_title("Contact angles versus lateral displacement", fontsize=11)
    setup_title(fig, setup)
    save(fig, folder, "contact_angles")

    # Roll and height.
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 7), sharex=True, layout="constrained")
    branch_plot(a1, [v * 1e3 for v in t["phi"]], color="C2", label="phi")
    a1.set_ylabel("roll phi [mrad] (left wheel up +)")
    a1.grid(True, alpha=0.3)
    branch_plot(a2, [v * 1e3 for v in t["z"]], color="C1", label="z")
    a2.set_ylabel("centre height z [mm]")
    a2.set_xlabel("lateral displacement y [mm]")
    a2.grid(True, alpha=0.3)
    a1.set_title("Wheelset roll and height from the rigid contact constraint", fontsize=11)
    setup_title(fig, setup)
    save(fig, folder, "roll")

    # Contact points on the profiles.
    prof_rows = []
    with open(os.path.join(folder, "profiles.csv")) as f:
        for r in csv.reader(line for line in f if not line.startswith("#")):
            prof_rows.append(r)
    prof = {}
    for side, kind, x, z in prof_rows[1:]:
        prof.setdefault((side, kind), ([], []))
        prof[(side, kind)][0].append(float(x) * 1e3)
        prof[(side, kind)][1].append(float(z) * 1e3)
    fig, axes = plt.subplots(2, 2, figsize=(12, 8.5), layout="constrained")
    cmap = plt.get_cmap("viridis")
    ymin, ymax = min(y), max(y)
    norm = matplotlib.colors.Normalize(vmin=ymin, vmax=ymax)
    for col, (side, s) in enumerate((("left", "L"), ("right", "R"))):
        aw, ar = axes[0][col], axes[1][col]
        wx, wz = prof[(side, "wheel")]
        aw.plot(wx, wz, "k-", lw=1)
        # wheel contact points at their local coordinate
        import bisect
        def wheel_z(x):
            i = bisect.bisect_left(wx, x)
            i = min(max(i, 1), len(wx) - 1)
            w = (x - wx[i - 1]) / (wx[i] - wx[i - 1]) if wx[i] != wx[i - 1] else 0
            return wz[i - 1] + w * (wz[i] - wz[i - 1])
        px = mm(t["wheel_local_" + s])
        sc = aw.scatter(px, [wheel_z(x) for x in px], c=y, cmap=cmap, norm=norm, s=6)
        aw.set_title(f"{side.capitalize()} wheel profile with contact points\n(local t: field side +, z up)", fontsize=10)
        aw.set_xlabel("t [mm] from the taping line")
        aw.set_ylabel("z [mm]")
        aw.grid(True, alpha=0.3)
        aw.set_aspect("equal", adjustable="datalim")
        rx, rz = prof[(side, "rail")]
        ar.plot(rx, rz, "k-", lw=1)
        ux = mm(t["y_rail_" + s])
        def rail_z(x):
            i = bisect.bisect_left(rx, x)
            i = min(max(i, 1), len(rx) - 1)
            w = (x - rx[i - 1]) / (rx[i] - rx[i - 1]) if rx[i] != rx[i - 1] else 0
            return rz[i - 1] + w * (rz[i] - rz[i - 1])
        ar.scatter(ux, [rail_z(x) for x in ux], c=y, cmap=cmap, norm=norm, s=6)
        ar.set_title(f"{side.capitalize()} rail with contact points\n(track frame: y left +, z up)", fontsize=10)
        ar.set_xlabel("y [mm]")
        ar.set_ylabel("z [mm]")
        ar.grid(True, alpha=0.3)
        ar.set_aspect("equal", adjustable="datalim")
    fig.colorbar(sc, ax=axes, label="wheelset displacement y [mm]", shrink=0.8)
    setup_title(fig, setup)
    save(fig, folder, "contact_points")

    # Conicity.
    cpath = os.path.join(folder, "conicity.csv")
    if os.path.exists(cpath):
        c = read_csv(cpath)
        if c.get("amplitude"):
            fig, ax = plt.subplots(figsize=(8, 5), layout="constrained")
            ax.plot(mm(c["amplitude"]), c["conicity_en15302"], "o-", label=r"EN 15302 (roll-free $\Delta r$)")
            ax.plot(mm(c["amplitude"]), c["conicity_rolled"], "s--", label=r"rolled rigid wheelset $\Delta r$")
            ax.set_xlabel("amplitude [mm]")
            ax.set_ylabel(r"equivalent conicity $\tan\gamma_e$ [-]")
            ax.grid(True, alpha=0.3)
            ax.set_title("Equivalent conicity versus amplitude (EN 15302 Annex B)", fontsize=11)
            setup_title(fig, setup)
            place_legend(fig, ax, below=-0.12, fontsize=9)  # inside where it covers no curve, else below
            save(fig, folder, "conicity")
    print(f"wrote {folder}/delta_r.png, contact_angles.png, roll.png, contact_points.png, conicity.png")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "results/geometry")

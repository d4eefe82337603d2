"""Figures of a contact table written by `wheelset geometry --out DIR` (t: the columns of contact_table.csv):
rolling-radius difference, contact angles, roll and height, the contact points on the profiles, conicity. Each
puts the set-up description (summary.json's "setup") as the figure's suptitle; the figures use the constrained
layout."""
import matplotlib
import matplotlib.pyplot as plt
import numpy as np

from .legend import place_legend, setup_title


def branches(t):
    """The row indices of the table split at branch changes, so that lines do not join across contact jumps."""
    b = t["branch"]
    return np.split(np.arange(len(b)), np.flatnonzero(b[1:] != b[:-1]) + 1)


def _branch_plot(ax, t, values, **kw):
    y = 1e3 * t["y"]
    for k, idx in enumerate(branches(t)):
        ax.plot(y[idx], values[idx], **(kw if k == 0 else {**kw, "label": None}))


def delta_r(ax, t, setup):
    _branch_plot(ax, t, (t["r_L"] - t["r_R"]) * 1e3, color="C0", label="r_L - r_R")
    ax.set_xlabel("lateral displacement y [mm] (left +)")
    ax.set_ylabel("rolling-radius difference r_L - r_R [mm]")
    ax.grid(True, alpha=0.3)
    ax.set_title("Rolling-radius difference versus lateral displacement", fontsize=11)
    setup_title(ax.figure, setup)


def contact_angles(ax, t, flange_contact_y, setup):
    """Contact angles (relative to the axle) of the active and second contacts; flange_contact_y: summary.json's
    {"left": y, "right": y} of the flange-contact onset (either may be missing)."""
    y = 1e3 * t["y"]
    for s, c in (("L", "C0"), ("R", "C3")):
        _branch_plot(ax, t, np.degrees(t["delta_" + s]), color=c, label=f"$\\delta_{s}$, active contact")
        sec = np.where(t["gap2_" + s] <= 1e-5, np.degrees(t["delta2_" + s]), np.nan)
        if np.any(~np.isnan(sec)):
            ax.plot(y, sec, "o", ms=4, color=c, label=f"$\\delta_{s}$, second contact touching (two-point)")
    onset_label = "flange-contact onset"
    for key in ("left", "right"):
        yf = flange_contact_y.get(key)
        if yf is not None:
            ax.axvline(yf * 1e3, color="gray", ls=":", lw=1, label=onset_label)
            onset_label = None
    ax.set_xlabel("lateral displacement y [mm]")
    ax.set_ylabel("contact angle relative to the axle [deg]")
    ax.grid(True, alpha=0.3)
    # below the axes, so that it covers no curve
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=3, frameon=False)
    ax.set_title("Contact angles versus lateral displacement", fontsize=11)
    setup_title(ax.figure, setup)


def roll(axs, t, setup):
    """Roll (axs[0]) and centre height (axs[1]) from the rigid contact constraint."""
    a1, a2 = axs
    _branch_plot(a1, t, t["phi"] * 1e3, color="C2", label="phi")
    a1.set_ylabel("roll phi [mrad] (left wheel up +)")
    a1.grid(True, alpha=0.3)
    _branch_plot(a2, t, t["z"] * 1e3, color="C1", label="z")
    a2.set_ylabel("centre height z [mm]")
    a2.set_xlabel("lateral displacement y [mm]")
    a2.grid(True, alpha=0.3)
    a1.set_title("Wheelset roll and height from the rigid contact constraint", fontsize=11)
    setup_title(a1.figure, setup)


def profile_curves(p):
    """{(side, kind): (x [mm], z [mm])} from the columns of profiles.csv (side left/right, kind wheel/rail)."""
    out = {}
    for side in ("left", "right"):
        for kind in ("wheel", "rail"):
            rows = (p["side"] == side) & (p["kind"] == kind)
            out[(side, kind)] = (p["x"][rows] * 1e3, p["z"][rows] * 1e3)
    return out


def _profile_z(px, pz, x):
    """The profile's height at x: linear between the points around it, extended by the end segments."""
    i = np.clip(np.searchsorted(px, x, side="left"), 1, len(px) - 1)
    dx = px[i] - px[i - 1]
    w = np.where(dx != 0, (x - px[i - 1]) / np.where(dx != 0, dx, 1.0), 0.0)
    return pz[i - 1] + w * (pz[i] - pz[i - 1])


def contact_points(axes, t, profiles, setup):
    """The contact points on the wheel profiles (axes[0][0], axes[0][1]: left, right) and the rails (axes[1][...]),
    coloured by the wheelset's displacement; profiles: profile_curves()."""
    y = 1e3 * t["y"]
    cmap = plt.get_cmap("viridis")
    norm = matplotlib.colors.Normalize(vmin=y.min(), vmax=y.max())
    for col, (side, s) in enumerate((("left", "L"), ("right", "R"))):
        aw, ar = axes[0][col], axes[1][col]
        wx, wz = profiles[(side, "wheel")]
        aw.plot(wx, wz, "k-", lw=1)
        px = 1e3 * t["wheel_local_" + s]  # wheel contact points at their local coordinate
        sc = aw.scatter(px, _profile_z(wx, wz, px), c=y, cmap=cmap, norm=norm, s=6)
        aw.set_title(f"{side.capitalize()} wheel profile with contact points\n(local t: field side +, z up)", fontsize=10)
        aw.set_xlabel("t [mm] from the taping line")
        aw.set_ylabel("z [mm]")
        aw.grid(True, alpha=0.3)
        aw.set_aspect("equal", adjustable="datalim")
        rx, rz = profiles[(side, "rail")]
        ar.plot(rx, rz, "k-", lw=1)
        ux = 1e3 * t["y_rail_" + s]
        ar.scatter(ux, _profile_z(rx, rz, ux), c=y, cmap=cmap, norm=norm, s=6)
        ar.set_title(f"{side.capitalize()} rail with contact points\n(track frame: y left +, z up)", fontsize=10)
        ar.set_xlabel("y [mm]")
        ar.set_ylabel("z [mm]")
        ar.grid(True, alpha=0.3)
        ar.set_aspect("equal", adjustable="datalim")
    fig = axes[0][0].figure
    fig.colorbar(sc, ax=axes, label="wheelset displacement y [mm]", shrink=0.8)
    setup_title(fig, setup)


def conicity(ax, c, setup):
    """Equivalent conicity versus amplitude (c: the columns of conicity.csv)."""
    a = 1e3 * c["amplitude"]
    ax.plot(a, c["conicity_en15302"], "o-", label=r"EN 15302 (roll-free $\Delta r$)")
    ax.plot(a, c["conicity_rolled"], "s--", label=r"rolled rigid wheelset $\Delta r$")
    ax.set_xlabel("amplitude [mm]")
    ax.set_ylabel(r"equivalent conicity $\tan\gamma_e$ [-]")
    ax.grid(True, alpha=0.3)
    ax.set_title("Equivalent conicity versus amplitude (EN 15302 Annex B)", fontsize=11)
    setup_title(ax.figure, setup)
    place_legend(ax.figure, ax, below=-0.12, fontsize=9)  # inside where it covers no curve, else below

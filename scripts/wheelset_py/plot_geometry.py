"""Figures of a contact table written by `wheelset geometry --out DIR`: rolling-radius difference, contact angles,
roll and height, conicity, and the contact points drawn on the wheel and rail profiles (PNG and SVG in DIR).
Usage: python3 -m wheelset_py.plot_geometry [DIR] (default results/geometry)"""
import json
import os
import sys

from .plotting import plt, save
from .figures import geometry
from .tables import read_csv


def draw(folder):
    """Draws every figure of the folder; returns the file stems written."""
    t, _ = read_csv(os.path.join(folder, "contact_table.csv"))
    with open(os.path.join(folder, "summary.json")) as f:
        summary = json.load(f)
    setup = summary.get("setup", "")
    written = []

    def out(fig, stem):
        save(fig, folder, stem, dpi=120, tight=False)  # constrained layout
        written.append(stem)

    fig, ax = plt.subplots(figsize=(8, 5), layout="constrained")
    geometry.delta_r(ax, t, setup)
    out(fig, "delta_r")

    fig, ax = plt.subplots(figsize=(8, 5.5), layout="constrained")
    geometry.contact_angles(ax, t, summary.get("flange_contact_y", {}), setup)
    out(fig, "contact_angles")

    fig, axs = plt.subplots(2, 1, figsize=(8, 7), sharex=True, layout="constrained")
    geometry.roll(axs, t, setup)
    out(fig, "roll")

    profiles = geometry.profile_curves(read_csv(os.path.join(folder, "profiles.csv"))[0])
    fig, axes = plt.subplots(2, 2, figsize=(12, 8.5), layout="constrained")
    geometry.contact_points(axes, t, profiles, setup)
    out(fig, "contact_points")

    cpath = os.path.join(folder, "conicity.csv")
    if os.path.exists(cpath):
        c, _ = read_csv(cpath)
        if len(c.get("amplitude", ())):
            fig, ax = plt.subplots(figsize=(8, 5), layout="constrained")
            geometry.conicity(ax, c, setup)
            out(fig, "conicity")
    return written


def main(folder):
    written = draw(folder)
    print(f"wrote in {folder}: " + ", ".join(f"{stem}.png" for stem in written))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "results/geometry")

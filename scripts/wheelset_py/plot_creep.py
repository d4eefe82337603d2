"""Force-creepage curves of every creep law, from the CSV files <law>_<xi|eta|spin>.csv written by scripts/main:
DIR/creep_curves.png (and .svg). Usage: python3 -m wheelset_py.plot_creep [DIR] (default results/contact)"""
import glob
import os
import sys

from .plotting import plt, save
from .figures.creep import PANELS, creep_curves
from .tables import read_csv

TITLE = "Creep force laws: N = 72 kN, a = 6.5 mm, b = 4.5 mm, mu = 0.375"


def main(folder):
    sweeps = {}
    for key, *_ in PANELS:
        for path in sorted(glob.glob(os.path.join(folder, f"*_{key}.csv"))):
            law = os.path.basename(path).rsplit("_", 1)[0]
            sweeps.setdefault(key, []).append((law, read_csv(path)[0]))
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    creep_curves(axes, sweeps, TITLE)
    save(fig, folder, "creep_curves", dpi=120)
    print(f"wrote {folder}/creep_curves.png")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "results/contact")

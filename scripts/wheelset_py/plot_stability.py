"""Root locus of a `wheelset stability --out DIR` directory: DIR/root_locus.png (and .svg). The critical speed is
read from DIR/stability.json (keys critical_speed, critical_frequency) when that file exists.
Usage: python3 -m wheelset_py.plot_stability DIR"""
import json
import os
import sys

from .plotting import plt, save
from .figures.stability import root_locus
from .tables import read_csv


def main(folder):
    d, _ = read_csv(os.path.join(folder, "eigenvalues.csv"))
    crit = {}
    jpath = os.path.join(folder, "stability.json")
    if os.path.exists(jpath):
        with open(jpath) as f:
            crit = json.load(f)
    fig, ax = plt.subplots(figsize=(7, 5))
    root_locus(ax, d, critical_speed=crit.get("critical_speed"), critical_frequency=crit.get("critical_frequency"))
    save(fig, folder, "root_locus", dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__.rsplit("\n", 1)[-1])
    main(sys.argv[1])

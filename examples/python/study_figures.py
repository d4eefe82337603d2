"""Two figures of the study (results/haque1996, scripts/main) from Python: the root locus of the linear stability
analysis and the lateral displacement at 30 and 35 m/s, drawn by the study's own figure functions from the module's
results. Cells (`# %%`) run one by one in Jupyter, VS Code or Spyder, or the file as a script:

    PYTHONPATH=build/release/python:scripts /usr/bin/python3 examples/python/study_figures.py [OUT_DIR]
"""

# %% Set-up: the module, the study's figure functions, the paper's cg-load case.
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import wheelset
from wheelset_py.figures import runs as run_figures
from wheelset_py.figures.stability import root_locus

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CASE = os.path.join(ROOT, "cases", "haque1996", "cg_load.toml")
OUT = sys.argv[1] if len(sys.argv) > 1 and __name__ == "__main__" else "."
END_TIME = float(os.environ.get("EXAMPLE_END_TIME", "4.0"))  # the study's; the test shortens it

# %% Figure 1, the root locus: eigenvalues of the linearised free wheelset from 0.2 to 40 m/s (80 speeds).
speeds = [0.2 + (40 - 0.2) * k / 79 for k in range(80)]
st = wheelset.stability(CASE, speeds)
print(f"critical speed {st['critical_speed']:.3f} m/s, hunting at {st['critical_frequency']:.3f} Hz")
fig, ax = plt.subplots(figsize=(7, 5))
root_locus(ax, st["modes"], critical_speed=st["critical_speed"], critical_frequency=st["critical_frequency"])
ax.set_title("Root locus, free wheelset (classical linear analysis)")
fig.savefig(os.path.join(OUT, "root_locus.png"), dpi=110)

# %% Figure 2, the lateral displacement at 30 and 35 m/s: one case loaded per speed, run, columns by name.
runs, terminations = {}, {}
for v in (30, 35):
    r = wheelset.run(CASE, {"simulation.speed": float(v), "simulation.end_time": END_TIME})
    runs[v], terminations[v] = r.columns(), r.termination
    print(r.line)
fig, ax = plt.subplots(figsize=(8, 4))
run_figures.lateral_displacements(ax, runs, terminations)
fig.savefig(os.path.join(OUT, "y_vs_time_30_35.png"), dpi=110)

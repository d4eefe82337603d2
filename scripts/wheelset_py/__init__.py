"""wheelset's Python side: reading the tool's tables, drawing its figures and the study of Haque, McGirt & Nagurka
(1996) with its report.

Run a module with the folder above this one (scripts/) on the path, e.g.
``PYTHONPATH=scripts /usr/bin/python3 -m wheelset_py.study --out DIR``:

- ``tables``: the one reader of the tool's CSV outputs (numpy arrays per column, units).
- ``figures``: one function per figure, drawing into given matplotlib ``Axes`` (no figure created or saved there).
- ``plotting``: the Agg backend, and saving a figure as PNG + SVG.
- ``plot_run``, ``plot_geometry``, ``plot_stability``, ``plot_creep``: the figures of one output folder of
  ``wheelset run|geometry|stability --plot`` and of the creep sweeps (``python3 -m wheelset_py.plot_run DIR``).
- ``study``: the main job (runs the tool, draws every figure, writes the report); ``report``: the report's Markdown,
  HTML (python3-markdown) and JSON; ``check``: the check of a study folder; ``test_*.py``: its pytest tests.
"""

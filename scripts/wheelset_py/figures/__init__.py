"""One function per figure: each draws into the matplotlib Axes it is given (one Axes, or a list or array of them
for a figure of several panels) from data already read, and neither creates nor saves the figure. A function may
add to the Axes' figure what belongs to the figure as a whole: a colour bar, a suptitle.

Modules by topic: run (one `wheelset run` folder), geometry (contact geometry), stability (root locus), creep
(force-creepage curves), motion (return map, bifurcation diagram, basin map), runs (the study's runs), steering
(steady-state steering); legend (legend placement that hides no data, and the set-up suptitle)."""
from .. import plotting  # noqa: F401,E402  (the Agg backend before any pyplot import)

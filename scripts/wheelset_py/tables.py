"""Reading wheelset's CSV outputs: '#' comment lines, then a header of 'name [unit]' columns (a column without a
unit, such as the profiles' side and kind, has the unit ''), then the rows. This is the one reader of those files."""
import csv

import numpy as np


def read_csv(path):
    """The columns of a CSV output: ({name without unit: numpy array}, {name: unit}). A column whose every value is
    a number (or empty, read as NaN) is a float array; any other column is an array of str."""
    with open(path, newline="") as f:
        rows = list(csv.reader(line for line in f if not line.startswith("#")))
    if not rows:
        raise ValueError(f"{path}: no header")
    names, units = [], {}
    for h in rows[0]:
        name, _, unit = h.partition(" [")
        name = name.strip()
        names.append(name)
        units[name] = unit.rstrip("]").strip()
    data = [r for r in rows[1:] if r]
    cols = {}
    for k, name in enumerate(names):
        values = [r[k].strip() if k < len(r) else "" for r in data]
        cols[name] = _column(values)
    return cols, units


def _column(values):
    try:
        return np.array([float(v) if v else np.nan for v in values], dtype=float)
    except ValueError:
        return np.array(values, dtype=str)


def wheel_normal_forces(d):
    """Total normal force on each wheel [N] from a time series: during two-point contact (contact_mode 1 or 2) the
    wheel's column N_<w> holds its flange contact and N_second its tread contact."""
    mode = d["contact_mode"]
    left = d["N_left"] + np.where(mode == 1, d["N_second"], 0.0)
    right = d["N_right"] + np.where(mode == 2, d["N_second"], 0.0)
    return left, right


def flange_normal_force(d):
    """Normal force of the flange contact in two-point contact (0 in one-point contact) [N]."""
    mode = d["contact_mode"]
    return np.where(mode == 1, d["N_left"], np.where(mode == 2, d["N_right"], 0.0))

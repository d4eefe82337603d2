#!/usr/bin/python3
"""The regression tier: the paper's cases and the examples, run with the tool and compared with blessed outputs
(tests/regression/blessed/*.json: key numbers and a decimated time series), each quantity with its own tolerance.

Usage: regression.py check --exe PATH   (exit 1 listing every difference beyond its tolerance)
       regression.py bless --exe PATH   (rewrite the blessed files from the current tool: only after a change of
                                         results that is understood and stated in the commit message)

Tolerances: the runs are integrated to rtol 1e-6, atol 1e-9; a change that only reorders floating-point
operations moves them by about the integration tolerance. The tolerances below allow a thousand times that and lie
far below any physical change (the flange clearance is 8 mm, the axle load 89 kN)."""
import argparse
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
from wheelset_py.tables import read_csv  # noqa: E402

BLESSED = os.path.join(ROOT, "tests", "regression", "blessed")
CG = "cases/haque1996/cg_load.toml"
WL = "cases/haque1996/wheel_load.toml"
NO_IMPULSE = ["--set", "contact.two_point=false", "--set", "contact.jump_impact=false"]

# name -> (case, overrides) of `wheelset run`
RUNS = {
    "cg_load_30": (CG, []),
    "cg_load_35": (CG, ["--set", "simulation.speed=35"]),
    "wheel_load_110": (WL, []),
    "cg_load_35_no_impulse": (CG, ["--set", "simulation.speed=35"] + NO_IMPULSE),
    "flexible_rails": ("cases/examples/flexible_rails.toml", ["--set", "simulation.end_time=2"]),
    "suspended_curve": ("cases/examples/suspended_curve.toml", []),
}
# name -> arguments of a command with --json output
QUERIES = {
    "stability": ["stability", CG, "--speeds", "0.2:40:80"],
    "limit_cycle": ["limit-cycle", CG, "--speeds", "10,30", "--initial-y", "0.007", "--distance", "300"],
    "steady": ["steady", CG, "--y", "0.004", "--yaw", "0.002"],
    "steady_two_point": ["steady", CG, "--two-point", "left", "--lateral-force", "40000"],
}
SERIES = {"y": 1e-6, "psi": 1e-6, "yd": 1e-5, "N_left": 50.0, "N_right": 50.0, "LV_left": 1e-3, "LV_right": 1e-3}
SERIES_STEP = 0.05  # s between the kept samples
# Relative tolerances of the key numbers (absolute where the value may be 0).
RELATIVE = {"termination_time": 1e-6, "max_abs_y": 1e-6, "max_LV": 1e-4, "min_N": 1e-4, "impact_energy": 1e-3,
            "critical_speed": 1e-6, "critical_frequency": 1e-6, "amplitude": 1e-6, "frequency": 1e-4,
            "beta": 1e-6, "required_lateral_force": 1e-5, "required_yaw_moment": 1e-5}
ABSOLUTE_FLOOR = {"impact_energy": 1e-3, "required_lateral_force": 1e-3, "required_yaw_moment": 1e-3, "beta": 1e-9}


def tool(exe, args):
    p = subprocess.run([exe] + args, capture_output=True, text=True, cwd=ROOT)
    if p.returncode not in (0, 4):
        raise SystemExit(f"regression: {' '.join(args)} failed ({p.returncode}): {p.stderr}")
    return p.stdout


def outputs(exe):
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, (case, sets) in RUNS.items():
            d = os.path.join(tmp, name)
            tool(exe, ["run", case, "--out", d] + sets)
            s = json.load(open(os.path.join(d, "summary.json")))
            cols, _ = read_csv(os.path.join(d, "timeseries.csv"))
            ts = {c: cols[c].tolist() for c in ["t"] + list(SERIES)}  # plain floats for the JSON
            keep = [i for i, t in enumerate(ts["t"]) if abs(t / SERIES_STEP - round(t / SERIES_STEP)) < 1e-6]
            out[name] = {
                "termination": s["termination"], "termination_time": s["termination_time"],
                "events": [e["kind"] + ":" + e["wheel"] for e in s["events"]],
                "max_abs_y": s["max_abs_y"], "max_LV": s["max_LV"], "min_N": s["min_N"],
                "impact_energy": s["impact_energy"],
                "series": {"t": [ts["t"][i] for i in keep], **{c: [ts[c][i] for i in keep] for c in SERIES}},
            }
    for name, args in QUERIES.items():
        j = json.loads(tool(exe, args + ["--json"]))
        if name == "stability":
            out[name] = {k: j[k] for k in ("critical_speed", "critical_frequency")}
        elif name == "limit_cycle":
            out[name] = [{k: e[k] for k in ("speed", "outcome", "amplitude", "frequency")} for e in j]
        else:
            out[name] = {k: j[k] for k in ("converged", "beta", "required_lateral_force", "required_yaw_moment")
                         if k in j}
    return out


def compare(path, blessed, now, problems, key=None):
    """Appends to problems every difference beyond its tolerance; key: the quantity whose tolerance applies."""
    if isinstance(blessed, dict):
        for k, v in blessed.items():
            if k not in now:
                problems.append(f"{path}.{k}: missing")
            elif k == "series":
                for c, tol in SERIES.items():
                    a, b = v[c], now[k][c]
                    if len(a) != len(b):
                        problems.append(f"{path}.series.{c}: {len(b)} samples, blessed {len(a)}")
                        continue
                    worst = max((abs(x - y) for x, y in zip(a, b)), default=0.0)
                    if worst > tol:
                        problems.append(f"{path}.series.{c}: differs by {worst:.3g} (tolerance {tol:g})")
            else:
                compare(f"{path}.{k}", v, now[k], problems, k if k in RELATIVE else key)
        return
    if isinstance(blessed, list):
        if len(blessed) != len(now):
            first = next((i for i, (a, b) in enumerate(zip(blessed, now)) if a != b), min(len(blessed), len(now)))
            problems.append(f"{path}: {len(now)} entries, blessed {len(blessed)}; first difference at entry {first}")
            return
        for i, (a, b) in enumerate(zip(blessed, now)):
            compare(f"{path}[{i}]", a, b, problems, key)
        return
    if isinstance(blessed, (int, float)) and not isinstance(blessed, bool) and blessed is not None:
        rel = RELATIVE.get(key, 1e-9)  # speeds and counts: exact
        tol = max(rel * abs(blessed), ABSOLUTE_FLOOR.get(key, 0.0))
        if now is None or abs(now - blessed) > tol:
            problems.append(f"{path}: {now!r}, blessed {blessed!r} (tolerance {tol:.3g})")
        return
    if blessed != now:
        problems.append(f"{path}: {now!r}, blessed {blessed!r}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mode", choices=("check", "bless"))
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "release", "apps", "wheelset", "wheelset"))
    a = ap.parse_args()
    now = outputs(a.exe)
    if a.mode == "bless":
        os.makedirs(BLESSED, exist_ok=True)
        for name, v in now.items():
            with open(os.path.join(BLESSED, f"{name}.json"), "w") as f:
                json.dump(v, f, indent=1)
                f.write("\n")
        print(f"regression: blessed {len(now)} outputs in {os.path.relpath(BLESSED, ROOT)}")
        return 0
    problems = []
    for name in now:
        p = os.path.join(BLESSED, f"{name}.json")
        if not os.path.isfile(p):
            problems.append(f"{name}: no blessed output (run regression.py bless)")
            continue
        compare(name, json.load(open(p)), now[name], problems)
    for p in problems:
        print("regression:", p)
    print(f"regression: {len(now)} outputs compared, {len(problems)} differences beyond tolerance")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())

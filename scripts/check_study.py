#!/usr/bin/python3
"""Checks a study directory (the test of issue 6): every artefact exists and is non-empty, and the numbers in
report.md equal those in the JSON outputs they come from."""
import json
import os
import re
import sys

from study import TERMINATION, no_impulse_row, table_row


def main(folder):
    errors = []
    need = ["report.md", "report.html", "report.json", "steady.csv", "steady_two_point_left.csv",
            "steady_two_point_right.csv", "stability/eigenvalues.csv",
            "stability/stability.json", "limit_cycles/limit_cycles.json", "limit_cycles/limit_cycles.csv",
            "bifurcation/bifurcation.json", "bifurcation/bifurcation.csv", "basin/limit_cycles.json"]
    for v in (30, 35, 110):
        need += [f"run_{v}/timeseries.csv", f"run_{v}/summary.json", f"no_impulse_{v}/summary.json"]
    md = open(os.path.join(folder, "report.md")).read()
    for stem in re.findall(r"!\[[^\]]*\]\(([^)]+)\.png\)", md):
        need += [f"{stem}.png", f"{stem}.svg"]
    for f in need:
        p = os.path.join(folder, f)
        if not os.path.isfile(p) or os.path.getsize(p) == 0:
            errors.append(f"missing or empty: {f}")
    if len(re.findall(r"!\[", md)) < 8:
        errors.append("fewer than 8 figures in the report")
    # Numbers: each run's termination and times, and the limit-cycle table, as printed from the JSON outputs.
    for v in (30, 35, 110):
        s = json.load(open(os.path.join(folder, f"run_{v}", "summary.json")))
        row = f"| {v} m/s | {TERMINATION[s['termination']]} | {s['termination_time']:.4f} | {1e3 * s['max_abs_y']:.3f} |"
        if row not in md:
            errors.append(f"report row for {v} m/s does not match summary.json: {row}")
    for v in (30, 35, 110):
        s = json.load(open(os.path.join(folder, f"no_impulse_{v}", "summary.json")))
        row = no_impulse_row(v, s)
        if row not in md:
            errors.append(f"report row for {v} m/s without impulse does not match its summary.json: {row}")
    report = json.load(open(os.path.join(folder, "report.json")))
    linear = {h["speed"]: h["frequency"] for h in report["linear_at_table_speeds"]["hunting"]}
    for e in json.load(open(os.path.join(folder, "limit_cycles", "limit_cycles.json"))):
        row = table_row(e, linear.get(e["speed"]))
        if row not in md:
            errors.append(f"limit-cycle row does not match limit_cycles.json: {row}")
    g = json.load(open(os.path.join(folder, "geometry", "summary.json")))
    if f"flange contact at ±{1e3 * g['flange_contact_y']['left']:.3f} mm" not in md:
        errors.append("flange onset in the report differs from geometry/summary.json")
    st = json.load(open(os.path.join(folder, "stability", "stability.json")))
    if st["critical_speed"] is not None and f"{st['critical_speed']:.3f} m/s" not in md:
        errors.append("critical speed in the report differs from stability.json")
    # The steady-steering figure's tread + flange branch: two-point steady states with all three contacts pressing,
    # on tangent track and on the curve, at the flange jump of that wheel.
    for wheel in ("left", "right"):
        p = os.path.join(folder, f"steady_two_point_{wheel}.csv")
        if not os.path.isfile(p):
            continue
        rows = [line.split(",") for line in open(p) if line[0].isdigit() or line[0] == "-"]
        ok = [r for r in rows if r[3] == "1"]
        for radius in ("0", "500"):
            if not any(r[0] == radius for r in ok):
                errors.append(f"steady_two_point_{wheel}.csv: no two-point steady state at radius {radius}")
        for r in ok:
            if min(float(r[8]), float(r[9]), float(r[10])) <= 0 or (float(r[1]) > 0) != (wheel == "left"):
                errors.append(f"steady_two_point_{wheel}.csv: a converged row is not a two-point state: {','.join(r)}")
                break
    if "data:image/png;base64," not in open(os.path.join(folder, "report.html")).read():
        errors.append("report.html does not embed its figures")
    for e in errors:
        print("check_study:", e)
    print(f"check_study: {len(need)} artefacts, {len(errors)} problems")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))

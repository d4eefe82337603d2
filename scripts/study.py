#!/usr/bin/python3
"""The paper's studies (Haque, McGirt & Nagurka 1996) with one command: runs the wheelset tool on the case files in
cases/haque1996/, draws every figure (PNG + SVG, data as CSV beside it) and writes DIR/report.md and a
self-contained DIR/report.html. Usage: study.py [--out DIR] [--quick] [--exe PATH]. --quick shortens every run
(for the test that checks the artefacts); the numbers in the report are always read from the JSON outputs."""
import argparse
import base64
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)

import matplotlib  # noqa: E402
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from wheelset_csv import read_csv, wheel_normal_forces  # noqa: E402
import plot_stability  # noqa: E402

CASES = os.path.join(ROOT, "cases", "haque1996")
LIMIT_CYCLE_SPEEDS = [2, 5, 10, 15, 20, 22.5, 25, 27.5, 30]
LIMIT_CYCLE_OFFSETS = [0.001, 0.004, 0.007]  # m
BASIN_SPEEDS = [2, 5, 10, 15, 20, 25, 30]
BASIN_OFFSETS = [0.0005, 0.001, 0.002, 0.003, 0.004, 0.005, 0.006, 0.007, 0.0079]
# Words for the report instead of program identifiers.
MOTION = {"limit_cycle": "limit cycle", "decay": "decays", "growth": "still growing", "irregular": "irregular",
          "wheel_lift": "wheel lift", "wheel_climb": "wheel climb", "not_settled": "not settled", "failure": "failed"}
TERMINATION = {"end_time": "no derailment to the end", "wheel_lift": "wheel lift", "wheel_climb": "wheel climb",
               "integrator_failure": "integration failed", "model_failure": "model evaluation failed",
               "monitor": "stopped"}
OUTCOME_STYLE = {"limit_cycle": ("o", "C0"), "growth": ("^", "C2"), "decay": ("v", "C7"), "irregular": ("*", "C3"),
                 "not_settled": ("s", "C4"), "wheel_lift": ("x", "C1"), "wheel_climb": ("P", "C5"), "failure": ("X", "k")}
CASE_COLOUR = {30: "C0", 35: "C1", 110: "C2"}  # one colour per run across all figures


class Study:
    def __init__(self, exe, out, quick):
        self.exe, self.out, self.quick = exe, out, quick
        self.times = {}
        self.figures = []  # (file stem, caption)
        self.tty = sys.stderr.isatty()
        os.makedirs(out, exist_ok=True)

    def progress(self, text):
        if self.tty:
            sys.stderr.write(f"\r\033[Kstudy: {text}")
            sys.stderr.flush()
        else:
            print(f"study: {text}", file=sys.stderr)

    def tool(self, step, args, json_out=True):
        self.progress(step)
        t0 = time.monotonic()
        cmd = [self.exe] + args + (["--json"] if json_out else [])
        p = subprocess.run(cmd, capture_output=True, text=True)
        self.times[step] = time.monotonic() - t0
        if p.returncode not in (0,):
            raise SystemExit(f"study: '{' '.join(cmd)}' failed with exit code {p.returncode}:\n{p.stderr}")
        return json.loads(p.stdout) if json_out else p.stdout

    def save(self, fig, stem, caption):
        fig.tight_layout()
        for ext in ("png", "svg"):
            fig.savefig(os.path.join(self.out, f"{stem}.{ext}"), dpi=110)
        plt.close(fig)
        self.figures.append((stem, caption))

    def end_time(self, full):
        return ["--set", f"simulation.end_time={0.6 if self.quick else full}"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "haque1996"))
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "release", "apps", "wheelset", "wheelset"))
    a = ap.parse_args()
    s = Study(a.exe, a.out, a.quick)
    t_start = time.monotonic()
    cg = os.path.join(CASES, "cg_load.toml")
    wl = os.path.join(CASES, "wheel_load.toml")
    r = {}

    # 0. Contact geometry of the profiles used (AAR 1:20 on 136RE, 8 mm flange clearance).
    r["geometry"] = s.tool("contact geometry", ["geometry", "--case", cg, "--out", os.path.join(a.out, "geometry")])
    subprocess.run(["/usr/bin/python3", os.path.join(HERE, "plot_geometry.py"), os.path.join(a.out, "geometry")],
                   check=True, capture_output=True)
    for stem, cap in (("delta_r", "Rolling-radius difference versus lateral displacement"),
                      ("contact_angles", "Contact angles versus lateral displacement"),
                      ("roll", "Wheelset roll versus lateral displacement"),
                      ("contact_points", "Contact points drawn on the profiles")):
        s.figures.append((f"geometry/{stem}", f"{cap} (AAR 1:20 on 136RE, reconstructions)."))

    # 1. Linear stability (classical linear analysis: Kalker linear creep, coefficients at the static load).
    speeds = "0.2:40:20" if s.quick else "0.2:40:80"
    r["stability"] = s.tool("linear stability", ["stability", cg, "--speeds", speeds, "--out", os.path.join(a.out, "stability")])
    r["stability_30"] = s.tool("hunting frequency at 30 m/s", ["stability", cg, "--speeds", "30,30.5"])
    d, _ = read_csv(os.path.join(a.out, "stability", "eigenvalues.csv"))
    fig, ax = plt.subplots(figsize=(7, 5))
    plot_stability.draw(fig, ax, d, critical_speed=r["stability"]["critical_speed"],
                        critical_frequency=r["stability"]["critical_frequency"])
    ax.set_title("Root locus, free wheelset (classical linear analysis)")
    s.save(fig, "root_locus", "Eigenvalues of the linearised free wheelset versus speed (hunting mode coloured by speed).")

    # 2. What the motion does at each speed from several initial offsets (runs of a fixed distance, so that the slow
    # low-speed motions get as many cycles as the fast ones), the linear hunting frequency beside it.
    distance = ["--distance", "20" if s.quick else "300"]
    lc_speeds = LIMIT_CYCLE_SPEEDS[::4] if s.quick else LIMIT_CYCLE_SPEEDS
    lc_offsets = LIMIT_CYCLE_OFFSETS[2:] if s.quick else LIMIT_CYCLE_OFFSETS
    r["limit_cycles"] = s.tool("limit cycles", ["limit-cycle", cg, "--speeds", ",".join(f"{v:g}" for v in lc_speeds),
                                                "--initial-y", ",".join(f"{y:g}" for y in lc_offsets),
                                                "--out", os.path.join(a.out, "limit_cycles")] + distance)
    r["linear_at_table_speeds"] = s.tool("linear hunting frequencies", ["stability", cg, "--speeds",
                                                                        ",".join(f"{v:g}" for v in lc_speeds)])
    cycles = json.load(open(os.path.join(a.out, "limit_cycles", "limit_cycles.json")))
    fig, ax = plt.subplots(figsize=(8, 5.5))
    speeds = sorted({e["speed"] for e in cycles})
    offsets = sorted({e["initial_y"] for e in cycles})
    markers = dict(zip(offsets, "osD^v<>"))
    cmap = plt.cm.viridis
    colour = {v: cmap(i / max(1, len(speeds) - 1)) for i, v in enumerate(speeds)}
    for e in cycles:
        amp = [1e3 * c[1] for c in e["cycles"]]
        if len(amp) > 1:
            ax.plot(amp[:-1], amp[1:], markers[e["initial_y"]], color=colour[e["speed"]], ms=3.5, mfc="none", ls="")
    lim = [0, 8.5]
    ax.plot(lim, lim, "k:", lw=0.8)
    ax.set_xlabel("amplitude of cycle k [mm]"); ax.set_ylabel("amplitude of cycle k+1 [mm]"); ax.grid(alpha=0.3)
    for y0, m in markers.items():
        ax.plot([], [], m, color="0.3", mfc="none", ls="", label=f"from {1e3 * y0:g} mm")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.25, 1.0))
    if speeds:
        sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(min(speeds), max(speeds)))
        fig.colorbar(sm, ax=ax, label="speed [m/s]")
    ax.set_title("Return map of the cycle amplitudes")
    s.save(fig, "return_map", "Return map: each cycle's amplitude against the previous one for every run of the table. "
           "A limit cycle is a point on the diagonal (8 mm: the flange clearance); growth climbs above it; an "
           "irregular motion would scatter.")

    # 2b. The bifurcation diagram: the attractor followed down and up in speed, each run from the previous one's state.
    down, up = ("30,20", "30,35") if s.quick else ("30:0.5:60", "30:40:5")
    r["bifurcation"] = s.tool("bifurcation diagram", ["bifurcation", cg, "--down", down, "--up", up, "--initial-y",
                                                      "0.007", "--out", os.path.join(a.out, "bifurcation")] + distance)
    d_eig, _ = read_csv(os.path.join(a.out, "stability", "eigenvalues.csv"))
    fig, axs = plt.subplots(1, 2, figsize=(12, 4.8))
    for branch, marker, colour in (("down", "v", "C0"), ("up", "^", "C1")):
        pts = r["bifurcation"][branch]
        v = [e["speed"] for e in pts]
        lo = [1e3 * e["amplitude_min"] for e in pts]
        hi = [1e3 * e["amplitude_max"] for e in pts]
        axs[0].vlines(v, lo, hi, color=colour, lw=1)
        axs[0].plot(v, [1e3 * e["amplitude"] for e in pts], marker, color=colour, ms=4, ls="",
                    label=f"speed stepped {branch}")
        axs[1].plot(v, [e["frequency"] for e in pts], marker, color=colour, ms=4, ls="",
                    label=f"limit cycle, speed stepped {branch}")
    hunt = [i for i, h in enumerate(d_eig["hunting"]) if h == 1]
    axs[1].plot([d_eig["speed"][i] for i in hunt], [d_eig["frequency"][i] for i in hunt], "k-", lw=1,
                label="linear hunting mode")
    crit = r["stability"]["critical_speed"]
    for ax in axs:
        if crit is not None:
            ax.axvline(crit, color="r", ls="--", lw=1, label=f"linear critical speed {crit:.2f} m/s")
        ax.set_xlabel("speed [m/s]"); ax.grid(alpha=0.3)
    axs[0].axhline(1e3 * r["geometry"]["flange_clearance_target"], color="0.4", ls=":", lw=1, label="flange clearance")
    axs[0].set_ylabel("amplitude of y [mm] (bars: range over the cycles)"); axs[0].set_ylim(bottom=0)
    axs[1].set_ylabel("frequency [Hz]")
    axs[0].legend(fontsize=8, loc="lower right"); axs[1].legend(fontsize=8, loc="upper left")
    axs[0].set_title("Amplitude of the attractor"); axs[1].set_title("Non-linear and linear hunting frequency")
    s.save(fig, "bifurcation", "Bifurcation diagram: the motion followed from 30 m/s down and up in speed, each run "
           "starting from the previous one's state as y crosses its midline upwards; amplitude (left) and frequency "
           "(right) against the linear analysis.")

    # 2c. Basin map: what the motion does from each initial offset at each speed.
    bs, bo = ((BASIN_SPEEDS[::3], BASIN_OFFSETS[::4]) if s.quick else (BASIN_SPEEDS, BASIN_OFFSETS))
    r["basin"] = s.tool("basin map", ["limit-cycle", cg, "--speeds", ",".join(f"{v:g}" for v in bs), "--initial-y",
                                      ",".join(f"{y:g}" for y in bo), "--out", os.path.join(a.out, "basin")] + distance)
    fig, ax = plt.subplots(figsize=(8, 4.8))
    for outcome, (marker, colour) in OUTCOME_STYLE.items():
        pts = [e for e in r["basin"] if e["outcome"] == outcome]
        if pts:
            ax.plot([e["speed"] for e in pts], [1e3 * e["initial_y"] for e in pts], marker, color=colour, ms=9,
                    ls="", label=MOTION[outcome])
    if crit is not None:
        ax.axvline(crit, color="r", ls="--", lw=1, label="linear critical speed")
    ax.set_xlabel("speed [m/s]"); ax.set_ylabel("initial lateral offset [mm]"); ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.01, 0.5))
    ax.set_title(f"What the motion does after {distance[1]} m, by initial offset and speed")
    s.save(fig, "basin", "Basin map: the class of the motion after a run of a fixed distance from each initial lateral "
           "offset (at rest otherwise) and speed.")

    # 3. cg-load runs at 30 and 35 m/s.
    runs = {}
    for v in (30, 35):
        d_ = os.path.join(a.out, f"run_{v}")
        r[f"run_{v}"] = s.tool(f"run at {v} m/s", ["run", cg, "--out", d_, "--set", f"simulation.speed={v}"] + s.end_time(4.0))
        runs[v], _ = read_csv(os.path.join(d_, "timeseries.csv"))
    fig, ax = plt.subplots(figsize=(8, 4))
    for v, d_ in runs.items():
        ax.plot(d_["t"], [1e3 * y for y in d_["y"]], color=CASE_COLOUR[v],
                label=f"{v} m/s: {TERMINATION[r[f'run_{v}']['termination']]}")
    ax.set_xlabel("time [s]"); ax.set_ylabel("lateral displacement y [mm]"); ax.grid(alpha=0.3)
    ax.set_ylim(-11, 13); ax.legend(loc="upper right", ncol=2, fontsize=8)
    s.save(fig, "y_vs_time_30_35", "Lateral displacement versus time at 30 and 35 m/s (cg load 72,280 N).")
    d30 = runs[30]
    fig, axs = plt.subplots(1, 2, figsize=(11, 4.5))
    axs[0].plot([1e3 * y for y in d30["y"]], [1e3 * p for p in d30["psi"]])
    axs[0].set_xlabel("lateral displacement y [mm]"); axs[0].set_ylabel("yaw [mrad]")
    axs[1].plot([1e3 * y for y in d30["y"]], d30["yd"])
    axs[1].set_xlabel("lateral displacement y [mm]"); axs[1].set_ylabel("lateral velocity [m/s]")
    for ax in axs:
        ax.grid(alpha=0.3)
    fig.suptitle("30 m/s: yaw and lateral velocity versus lateral displacement")
    s.save(fig, "phase_30", "Yaw and lateral velocity versus lateral displacement at 30 m/s.")
    fig, axs = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    nl, nr = wheel_normal_forces(d30)
    axs[0].plot(d30["t"], [n / 1e3 for n in nl], label="left wheel")
    axs[0].plot(d30["t"], [n / 1e3 for n in nr], label="right wheel")
    flange = [nlf if m == 1 else (nrf if m == 2 else 0.0)
              for nlf, nrf, m in zip(d30["N_left"], d30["N_right"], d30["contact_mode"])]
    axs[0].plot(d30["t"], [n / 1e3 for n in flange], label="flange contact (two-point)", lw=0.8)
    axs[0].set_ylabel("normal force [kN]"); axs[0].legend(fontsize=8, loc="center left", bbox_to_anchor=(1.01, 0.5))
    axs[1].plot(d30["t"], d30["LV_left"], label="L/V left")
    axs[1].plot(d30["t"], d30["LV_right"], label="L/V right")
    axs[1].plot(d30["t"], d30["nadal_limit"], "k--", label="Nadal limit")
    axs[1].set_xlabel("time [s]"); axs[1].set_ylabel("L/V [-]")
    axs[1].legend(fontsize=8, loc="center left", bbox_to_anchor=(1.01, 0.5))
    for ax in axs:
        ax.grid(alpha=0.3)
    s.save(fig, "forces_30", "Normal force of each wheel (tread + flange) and of the flange in two-point contact, and L/V with the Nadal limit, at 30 m/s.")
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    ax.plot([1e3 * y for y in d30["y"]], d30["lateral_force_norm"], d30["yaw_moment_norm"], lw=0.8)
    ax.set_xlabel("y [mm]"); ax.set_ylabel("normalised lateral force [-]"); ax.set_zlabel("normalised yaw moment [-]")
    s.save(fig, "normalised_3d_30", "Normalised lateral force and yaw moment versus lateral displacement at 30 m/s.")

    # 4. Wheel-climb study at 110 m/s with 292,410 N on each wheel.
    d_ = os.path.join(a.out, "run_110")
    r["run_110"] = s.tool("wheel-climb run at 110 m/s", ["run", wl, "--out", d_] + s.end_time(2.0))
    d110, _ = read_csv(os.path.join(d_, "timeseries.csv"))
    fig, axs = plt.subplots(4, 1, figsize=(10, 10), sharex=True)
    axs[0].plot(d110["t"], [1e3 * y for y in d110["y"]], color=CASE_COLOUR[110]); axs[0].set_ylabel("y [mm]")
    nl, nr = wheel_normal_forces(d110)
    axs[1].plot(d110["t"], [n / 1e3 for n in nl], label="left wheel")
    axs[1].plot(d110["t"], [n / 1e3 for n in nr], label="right wheel"); axs[1].set_ylabel("normal force [kN]")
    axs[1].legend(fontsize=8, loc="center left", bbox_to_anchor=(1.01, 0.5))
    axs[2].plot(d110["t"], d110["LV_left"], label="L/V left")
    axs[2].plot(d110["t"], d110["LV_right"], label="L/V right")
    axs[2].plot(d110["t"], d110["nadal_limit"], "k--", label="Nadal limit (flanging wheel)")
    axs[2].set_ylabel("L/V [-]"); axs[2].legend(fontsize=8, loc="center left", bbox_to_anchor=(1.01, 0.5))
    axs[3].plot(d110["t"], d110["spin_rate"], color=CASE_COLOUR[110]); axs[3].set_ylabel("spin rate [rad/s]")
    axs[3].set_xlabel("time [s]")
    for ax in axs:
        ax.grid(alpha=0.3)
    fig.suptitle(f"110 m/s, 292,410 N per wheel: {TERMINATION[r['run_110']['termination']]}")
    s.save(fig, "run_110", "Lateral displacement, normal forces, L/V with the Nadal limit and spin rate at 110 m/s "
           "(wheel loads 292,410 N).")

    # 4b. The paper's derailment predictions and the flange strike without impulse (docs/model.md §10): one contact
    # per wheel, and the contact crosses the tread -> flange kink with y' and psi' unchanged.
    no_impulse = ["--set", "contact.two_point=false", "--set", "contact.jump_impact=false"]
    noimp = {}
    for v, case in ((30, cg), (35, cg), (110, wl)):
        d_ = os.path.join(a.out, f"no_impulse_{v}")
        speed = ["--set", f"simulation.speed={v}"] if case == cg else []
        r[f"no_impulse_{v}"] = s.tool(f"run at {v} m/s, flange strike without impulse",
                                      ["run", case, "--out", d_] + speed + no_impulse + s.end_time(4.0 if case == cg else 2.0))
        noimp[v], _ = read_csv(os.path.join(d_, "timeseries.csv"))
    fig, axs = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for v in (30, 35):
        axs[0].plot(runs[v]["t"], [1e3 * y for y in runs[v]["y"]], color=CASE_COLOUR[v],
                    label=f"{v} m/s, plastic strike + two-point contact")
        axs[0].plot(noimp[v]["t"], [1e3 * y for y in noimp[v]["y"]], "--", color=CASE_COLOUR[v], lw=2,
                    label=f"{v} m/s, no impulse: {TERMINATION[r[f'no_impulse_{v}']['termination']]}")
        nl, nr = wheel_normal_forces(noimp[v])
        # The last sample of a lift after a contact change holds the force the rigid contact would need (negative).
        axs[1].plot(noimp[v]["t"], [min(a_, b_) / 1e3 for a_, b_ in zip(nl, nr)], color=CASE_COLOUR[v],
                    label=f"{v} m/s, no impulse")
    axs[0].set_ylabel("lateral displacement y [mm]"); axs[0].set_ylim(-11, 15)
    axs[0].legend(fontsize=7, loc="upper right", ncol=2)
    axs[1].set_ylabel("smaller wheel normal force [kN]"); axs[1].set_xlabel("time [s]")
    axs[1].legend(fontsize=7, loc="lower right")
    for ax in axs:
        ax.grid(alpha=0.3)
    s.save(fig, "no_impulse_30_35", "Lateral displacement at 30 and 35 m/s with the flange strike as a plastic impact into "
           "two-point contact (solid) and crossing the tread-to-flange kink without impulse (dashed), and the smaller "
           "wheel normal force of the latter; its last point is the force the flange contact would need after the "
           "crossing (negative: the wheel lifts there).")

    # 5. Steady-state steering on tangent and curved track (the paper's Figures 10 and 11).
    yaw_grid = "-0.01:0.01:5" if s.quick else "-0.01:0.01:21"
    grid = ["--y-grid", "-0.012:0.012:7" if s.quick else "-0.012:0.012:13", "--yaw-grid", yaw_grid, "--radii", "0,500"]
    r["steady"] = s.tool("steady-state steering", ["steady", cg, "--out", os.path.join(a.out, "steady.csv")] + grid)
    st, _ = read_csv(os.path.join(a.out, "steady.csv"))
    # Tread + flange (two-point) contact: at each yaw the wheelset sits at the flange jump and the applied lateral
    # force is swept; points where tread or flange would pull are not steady states (converged = 0) and are left out.
    two_point = {}
    for wheel in ("left", "right"):
        f = os.path.join(a.out, f"steady_two_point_{wheel}.csv")
        r[f"steady_two_point_{wheel}"] = s.tool(
            f"steady-state steering, tread + flange ({wheel})",
            ["steady", cg, "--two-point", wheel, "--lateral-force-grid",
             "-90000:90000:7" if s.quick else "-90000:90000:19", "--yaw-grid", yaw_grid, "--radii", "0,500", "--out", f])
        two_point[wheel], _ = read_csv(f)
    fig, axs = plt.subplots(1, 2, figsize=(15, 5.5), sharey=True)
    ys = sorted(set(st["y"]))
    colours = plt.cm.coolwarm([i / max(1, len(ys) - 1) for i in range(len(ys))])
    for ax, R in zip(axs, (0.0, 500.0)):
        for y, colour in zip(ys, colours):
            # A steady state with a normal force < 0 (a wheel would lift) is not one: left out.
            idx = [i for i in range(len(st["y"])) if st["radius"][i] == R and st["y"][i] == y and st["converged"][i] == 1
                   and min(st["N_left"][i], st["N_right"][i]) >= 0]
            if not idx:
                continue
            flange = any(st["flange_left"][i] or st["flange_right"][i] for i in idx)
            ax.plot([st["lateral_force_norm"][i] for i in idx], [st["yaw_moment_norm"][i] for i in idx],
                    "--" if flange else "-", color=colour, label=f"y = {1e3 * y:+.0f} mm" + (" (flange)" if flange else ""))
        labelled = False
        for wheel, marker in (("left", "^"), ("right", "v")):
            tp = two_point[wheel]
            for yaw in sorted(set(tp["yaw"])):
                idx = [i for i in range(len(tp["yaw"]))
                       if tp["radius"][i] == R and tp["yaw"][i] == yaw and tp["converged"][i] == 1]
                if not idx:
                    continue
                ax.plot([tp["lateral_force_norm"][i] for i in idx], [tp["yaw_moment_norm"][i] for i in idx], ":",
                        color="0.25", lw=0.6, marker=marker, ms=3.5, mfc="none",
                        label=None if labelled else "tread + flange (two-point), lateral force swept at each yaw")
                labelled = True
        ax.set_title("tangent track" if R == 0 else f"curve R = {R:.0f} m")
        ax.set_xlabel("normalised lateral force [-]"); ax.grid(alpha=0.3)
    axs[0].set_ylabel("normalised yaw moment [-]")
    axs[1].legend(fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))
    s.save(fig, "steady_steering", "Normalised yaw moment versus normalised lateral force, yaw -10..10 mrad, for each "
           "lateral displacement (dashed: flange contact), tangent track and a 500 m curve; open triangles: tread + "
           "flange (two-point) contact at the flange jump (▲ left, ▼ right wheel), one dotted line per yaw with the "
           "applied lateral force swept over the range where tread and flange both press.")

    r["total_time"] = time.monotonic() - t_start
    write_report(s, r)
    s.progress(f"done in {r['total_time']:.1f} s\n")


def versions(exe):
    v = {"wheelset": subprocess.run([exe, "--version"], capture_output=True, text=True).stdout.strip()}
    for pkg in ("libeigen3-dev", "libsundials-dev", "libtomlplusplus-dev", "libcli11-dev", "libfmt-dev",
                "nlohmann-json3-dev", "python3-matplotlib"):
        p = subprocess.run(["dpkg-query", "-W", "-f=${Version}", pkg], capture_output=True, text=True)
        v[pkg] = p.stdout.strip() or "?"
    return v


def headline(r):
    """The answer in one sentence, built from the runs: does the paper's wheelset derail, against the paper."""
    runs = [(v, r[f"run_{v}"]) for v in (30, 35, 110)]
    derailed = [f"{v} m/s ({TERMINATION[j['termination']]} at {j['termination_time']:.2f} s)" for v, j in runs
                if j["termination"] in ("wheel_lift", "wheel_climb")]
    lv = max(max(j["max_LV"].values()) for _, j in runs)
    if derailed:
        ours = "the wheelset derails at " + ", ".join(derailed)
    else:
        ours = (f"no run derails: at 30 and 35 m/s (cg load) and at 110 m/s (wheel loads) the wheelset strikes its "
                f"flanges in a limit cycle to the end of the run, with L/V at most {lv:.2f}")
    ni = [(v, r[f"no_impulse_{v}"]) for v in (30, 35, 110)]
    ni_text = ", ".join(f"{v} m/s: {TERMINATION[j['termination']]} at {j['termination_time']:.2f} s" for v, j in ni)
    return (f"**Derailment.** With the flange strike as a plastic impact into tread + flange contact, {ours}; the paper "
            f"reports wheel lift for the cg-loaded wheelset at higher speed and wheel climb at 110 m/s. Crossing the "
            f"strike without impulse, as the paper appears to have done (energy is created, not physics), gives "
            f"{ni_text}.")


def write_report(s, r):
    st = r["stability"]
    h30 = r["stability_30"]["hunting"][0] if r["stability_30"]["hunting"] else None
    lines = ["# wheelset: the studies of Haque, McGirt & Nagurka (1996)", ""]
    if s.quick:
        lines += ["**Quick run (shortened simulations): numbers are not converged results.**", ""]
    lines += ["Free wheelset of the paper's Table 1 (1751 kg, spin inertia 200 kg m², yaw inertia 761 kg m², r0 0.42 m, "
              "μ 0.375, flange clearance 0.008 m), AAR 1:20 wheel on 136RE rail (parametric reconstructions), rigid "
              "tangent track; case files in `cases/haque1996/`.", "", headline(r), "",
              "## Predictions in one sentence each", ""]
    crit = st["critical_speed"]
    g = r["geometry"]
    conicity = [c["en15302"] for c in g["equivalent_conicity"] if c["en15302"] is not None]
    lines.append(f"- **Linear critical speed** ({st['method']} analysis): "
                 + (f"{crit:.3f} m/s, hunting frequency there {st['critical_frequency']:.3f} Hz." if crit is not None
                    else f"none found: {st['message']}.")
                 + " A free wheelset has nothing that holds it in yaw: no suspension stiffness, only the gravitational "
                   "stiffness and the creep forces. The creep forces damp the kinematic oscillation less as the speed "
                   "rises (as 1/V) while the inertia forces grow, so it hunts from a walking pace on; a vehicle owes its "
                   "critical speed to the yaw stiffness of its primary suspension.")
    if conicity:
        lines.append(f"- **Equivalent conicity** (EN 15302, amplitudes 1–7 mm): {min(conicity):.4f} to "
                     f"{max(conicity):.4f}: the 1:20 tread is a cone up to the flange root.")
    if h30:
        lines.append(f"- **Hunting at 30 m/s** (linear): {h30['frequency']:.3f} Hz, real part {h30['real']:.3f} 1/s.")
    lc = [e for e in r["limit_cycles"] if e["outcome"] == "limit_cycle"]
    if lc:
        amps = sorted({round(1e3 * e["amplitude"], 3) for e in lc})
        lines.append(f"- **Amplitude of the flange-to-flange motion**: {', '.join(f'{a:g}' for a in amps)} mm, the flange "
                     f"clearance ({1e3 * g['flange_clearance_target']:g} mm): the flanges, not the creep forces, bound "
                     f"the hunting of a free wheelset.")
    bif = r["bifurcation"]
    low = bif["lowest_sustained_speed"]
    tried = min(e["speed"] for e in bif["down"]) if bif["down"] else None
    if low is not None:
        below = "" if crit is None or low >= crit else f", below the linear critical speed {crit:.2f} m/s"
        lines.append(f"- **Non-linear critical speed**: following the motion down in speed from 30 m/s, it is sustained "
                     f"down to {low:g} m/s{below}" + (" (the lowest speed tried)" if low == tried else "") + ".")
    lines.append("- **Motion at each speed**: see the table; " + "; ".join(
        f"{e['speed']:g} m/s from {1e3 * e['initial_y']:g} mm: {MOTION[e['outcome']]}" for e in r["limit_cycles"]) + ".")
    for v in (30, 35, 110):
        j = r[f"run_{v}"]
        lines.append(f"- **Run at {v} m/s**: {TERMINATION[j['termination']]} (t = {j['termination_time']:.3f} s); max |y| = "
                     f"{1e3 * j['max_abs_y']:.2f} mm, max L/V left/right = {j['max_LV']['left']:.3f}/{j['max_LV']['right']:.3f}.")
    lines.append(f"- **Contact geometry**: flange-back spacing {1e3 * g['flange_back_spacing']:.2f} mm for the 8 mm "
                 f"clearance; flange contact at ±{1e3 * g['flange_contact_y']['left']:.3f} mm; maximum flange angle "
                 f"{g['max_contact_angle']['left'] * 57.29577951308232:.2f}°.")
    linear = {h["speed"]: h["frequency"] for h in r["linear_at_table_speeds"]["hunting"]}
    lines += ["", "## What the motion does (runs of a fixed distance from several initial offsets)", "",
              "Classification (docs/model.md §8): a *limit cycle* repeats its amplitude, period and offset 4 times "
              "within 0.2 %; *decays* needs the amplitude to fall in each of 4 cycles to below 10 µm; *still growing* "
              "is a run that ends with the amplitude rising in each of its last 4 cycles; *irregular*, 8 cycles after "
              "the first second that neither repeat nor rise or fall steadily and turn back and forth; otherwise *not settled*.", "",
              "| speed [m/s] | initial y [mm] | motion | amplitude [mm] | frequency [Hz] | linear frequency [Hz] | "
              "flange strikes | decided at [s] |", "|---|---|---|---|---|---|---|---|"]
    for e in r["limit_cycles"]:
        lin = linear.get(e["speed"])
        lines.append(table_row(e, lin))
    lines += ["", "## Runs", "", "| run | outcome | time [s] | max abs y [mm] | max L/V left | max L/V right | steps | RHS evaluations | wall [s] |",
              "|---|---|---|---|---|---|---|---|---|"]
    for v in (30, 35, 110):
        j = r[f"run_{v}"]
        lines.append(f"| {v} m/s | {TERMINATION[j['termination']]} | {j['termination_time']:.4f} | {1e3 * j['max_abs_y']:.3f} | "
                     f"{j['max_LV']['left']:.3f} | {j['max_LV']['right']:.3f} | {j['counts']['steps']} | "
                     f"{j['counts']['rhs_evaluations']} | {j['wall_time']:.3f} |")
    lines += ["", "## The paper's derailment predictions and the flange strike", "",
              "The paper reports wheel lift for the cg-loaded wheelset at higher speed and wheel climb for the wheel-loaded "
              "one at 110 m/s; the runs above, with the flange strike a plastic impact into tread + flange contact, reach "
              "their end as limit cycles. A model with vertical "
              "and roll from the contact constraints and no impact law, as the paper's appears to be, crosses the kink of "
              "z(y), φ(y) at the tread-to-flange jump with y' and ψ' unchanged: the constraint velocities jump and kinetic "
              "energy is created. With that treatment (one contact per wheel, the strike crossed without impulse; a "
              "reading of the paper's method, not physics) the flange contact would have to pull right after the "
              "crossing, so the wheel lifts at the first strike:", "",
              "| run | outcome | time [s] | energy gained at strikes [J] | max L/V left | max L/V right |", "|---|---|---|---|---|---|"]
    for v in (30, 35, 110):
        j = r[f"no_impulse_{v}"]
        lines.append(no_impulse_row(v, j))
    lines += ["", "## Figures", ""]
    for stem, cap in s.figures:
        lines += [f"![{cap}]({stem}.png)", "", f"*{cap}* (data: CSV files in this folder)", ""]
    lines += ["## Run times", "", "| step | wall time [s] |", "|---|---|"]
    lines += [f"| {k} | {v:.2f} |" for k, v in s.times.items()]
    lines += [f"| **total** | {r['total_time']:.2f} |", "", "## Versions", "", "| component | version |", "|---|---|"]
    lines += [f"| {k} | {v} |" for k, v in versions(s.exe).items()]
    lines += ["", "Parameters: `cases/haque1996/cg_load.toml` and `wheel_load.toml`; model: `docs/model.md`.", ""]
    md = "\n".join(lines)
    with open(os.path.join(s.out, "report.md"), "w") as f:
        f.write(md)
    with open(os.path.join(s.out, "report.json"), "w") as f:
        json.dump(r, f, indent=1)
    with open(os.path.join(s.out, "report.html"), "w") as f:
        f.write(to_html(md, s.out))


def table_row(e, linear_frequency):
    """One row of the motion table (check_study.py rebuilds it from limit_cycles.json)."""
    amp = f"{1e3 * e['amplitude']:.3f}"
    if e["outcome"] == "irregular":
        amp = f"{1e3 * e['amplitude_min']:.3f} to {1e3 * e['amplitude_max']:.3f}"
    lin = "" if linear_frequency is None else f"{linear_frequency:.3f}"
    return (f"| {e['speed']:g} | {1e3 * e['initial_y']:g} | {MOTION[e['outcome']]} | {amp} | {e['frequency']:.3f} | "
            f"{lin} | {e['flange_strikes']} | {e['time']:.1f} |")


def no_impulse_row(v, j):
    return (f"| {v} m/s | {TERMINATION[j['termination']]} | {j['termination_time']:.4f} | {0.0 - j['impact_energy']:.1f} | "
            f"{j['max_LV']['left']:.3f} | {j['max_LV']['right']:.3f} |")


def to_html(md, folder):
    """A small Markdown subset to self-contained HTML (figures embedded as base64)."""
    out, in_table = [], False
    for line in md.split("\n"):
        if line.startswith("|"):
            cells = [c.strip() for c in line.strip("|").split("|")]
            if all(set(c) <= set("-") for c in cells):
                continue
            if not in_table:
                out.append("<table>")
                in_table = True
            out.append("<tr>" + "".join(f"<td>{inline(c)}</td>" for c in cells) + "</tr>")
            continue
        if in_table:
            out.append("</table>")
            in_table = False
        if line.startswith("!["):
            cap, src = line[2:].split("](")
            with open(os.path.join(folder, src.rstrip(")")), "rb") as img:
                data = base64.b64encode(img.read()).decode()
            out.append(f'<figure><img src="data:image/png;base64,{data}" alt="{cap}" style="max-width:100%"></figure>')
        elif line.startswith("## "):
            out.append(f"<h2>{inline(line[3:])}</h2>")
        elif line.startswith("# "):
            out.append(f"<h1>{inline(line[2:])}</h1>")
        elif line.startswith("- "):
            out.append(f"<li>{inline(line[2:])}</li>")
        elif line.strip():
            out.append(f"<p>{inline(line)}</p>")
    return ("<!DOCTYPE html><html><head><meta charset='utf-8'><title>wheelset report</title><style>"
            "body{font-family:sans-serif;max-width:60em;margin:auto}td{border:1px solid #ccc;padding:2px 6px}"
            "table{border-collapse:collapse}</style></head><body>" + "\n".join(out) + "</body></html>")


def inline(t):
    import re
    t = t.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    t = re.sub(r"\*\*(.+?)\*\*", r"<b>\1</b>", t)
    t = re.sub(r"\*(.+?)\*", r"<i>\1</i>", t)
    return re.sub(r"`(.+?)`", r"<code>\1</code>", t)


if __name__ == "__main__":
    main()

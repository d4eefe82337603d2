"""The paper's studies (Haque, McGirt & Nagurka 1996) with one command: runs the wheelset tool on the case files in
cases/haque1996/, draws every figure (PNG + SVG, data as CSV beside it) and writes DIR/report.md, a
self-contained DIR/report.html and DIR/report.json. --quick shortens every run (for the test that checks the
artefacts); the numbers in the report are always read from the JSON outputs.

Usage: python3 -m wheelset_py.study [--out DIR] [--quick] [--exe PATH]"""
import argparse
import json
import os
import subprocess
import sys
import time

import wheelset

from .plotting import plt, save
from .figures import motion, runs as run_figures, steering
from .figures.runs import CASE_COLOUR
from .figures.stability import root_locus
from . import climb, plot_geometry, report
from .tables import read_csv
from .words import TERMINATION

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
CASES = os.path.join(ROOT, "cases", "haque1996")
CG = os.path.join(CASES, "cg_load.toml")
WL = os.path.join(CASES, "wheel_load.toml")
LIMIT_CYCLE_SPEEDS = [2, 5, 10, 15, 20, 22.5, 25, 27.5, 30]
LIMIT_CYCLE_OFFSETS = [0.001, 0.004, 0.007]  # m
BASIN_SPEEDS = [2, 5, 10, 15, 20, 25, 30]
BASIN_OFFSETS = [0.0005, 0.001, 0.002, 0.003, 0.004, 0.005, 0.006, 0.007, 0.0079]
NO_IMPULSE = ["--set", "contact.two_point=false", "--set", "contact.jump_impact=false"]
STRICT = ["--set", "contact.hop_tolerance=0.0"]
ELASTIC = ["--set", 'contact.normal="elastic"', "--set", "simulation.output_interval=0.0005"]
GEOMETRY_FIGURES = (("delta_r", "Rolling-radius difference versus lateral displacement"),
                    ("contact_angles", "Contact angles versus lateral displacement"),
                    ("roll", "Wheelset roll versus lateral displacement"),
                    ("contact_points", "Contact points drawn on the profiles"))
VERSIONS_OF = ("libeigen3-dev", "libsundials-dev", "libtomlplusplus-dev", "libcli11-dev", "libfmt-dev",
               "nlohmann-json3-dev", "python3-matplotlib")


class Study:
    """The state of one study: where the tool and the outputs are, the results r (report.json), the time series
    read (data), the figures drawn [(stem, caption)] and the wall time of each step of the tool."""

    def __init__(self, exe, out, quick):
        self.exe, self.out, self.quick = exe, out, quick
        self.r = {}
        self.data = {}
        self.times = {}
        self.figures = []
        self.tty = sys.stderr.isatty()
        os.makedirs(out, exist_ok=True)

    def path(self, *parts):
        return os.path.join(self.out, *parts)

    def progress(self, text):
        if self.tty:
            sys.stderr.write(f"\r\033[Kstudy: {text}")
            sys.stderr.flush()
        else:
            print(f"study: {text}", file=sys.stderr)

    def tool(self, step, args, json_out=True, exit_codes=(0,)):
        """Runs the tool (its --json output parsed unless json_out is False), timed as `step`; an exit code outside
        `exit_codes` ends the study (4: a run whose integration failed, its summary written, docs/cli.md)."""
        self.progress(step)
        t0 = time.monotonic()
        cmd = [self.exe] + args + (["--json"] if json_out else [])
        p = subprocess.run(cmd, capture_output=True, text=True)
        self.times[step] = time.monotonic() - t0
        if p.returncode not in exit_codes:
            raise SystemExit(f"study: '{' '.join(cmd)}' failed with exit code {p.returncode}:\n{p.stderr}")
        return json.loads(p.stdout) if json_out else p.stdout

    def call(self, step, fn, *args, **kwargs):
        """Calls a function of the Python module wheelset (the same C++ code as the tool), timed as `step`; its
        errors end the study with the tool's message."""
        self.progress(step)
        t0 = time.monotonic()
        try:
            out = fn(*args, **kwargs)
        except (wheelset.InputError, wheelset.IoError) as e:
            raise SystemExit(f"study: {step} failed: {e}")
        self.times[step] = time.monotonic() - t0
        return out

    def save(self, fig, stem, caption):
        save(fig, self.out, stem, dpi=110)
        self.figures.append((stem, caption))

    def end_time(self, full):
        return ["--set", f"simulation.end_time={0.6 if self.quick else full}"]

    def distance(self):
        return "20" if self.quick else "300"


def contact_geometry(s):
    """0. Contact geometry of the profiles used (AAR 1:20 on 136RE, 8 mm flange clearance), with its figures."""
    folder = s.path("geometry")
    s.r["geometry"] = s.tool("contact geometry", ["geometry", "--case", CG, "--out", folder])
    plot_geometry.draw(folder)
    for stem, cap in GEOMETRY_FIGURES:
        s.figures.append((f"geometry/{stem}", f"{cap} (AAR 1:20 on 136RE, reconstructions)."))


def linear_summary(s, step, speeds):
    """The linear analysis at a few speeds, from the Python module: what `wheelset stability --json` prints."""
    out = s.call(step, wheelset.stability, CG, speeds)
    out.pop("modes")  # every eigenvalue as arrays; the report needs only the hunting mode
    return out


def linear_stability(s):
    """1. Linear stability (classical linear analysis: Kalker linear creep, coefficients at the static load)."""
    speeds = "0.2:40:20" if s.quick else "0.2:40:80"
    s.r["stability"] = s.tool("linear stability", ["stability", CG, "--speeds", speeds, "--out", s.path("stability")])
    s.r["stability_30"] = linear_summary(s, "hunting frequency at 30 m/s", [30, 30.5])
    s.data["eigenvalues"], _ = read_csv(s.path("stability", "eigenvalues.csv"))
    fig, ax = plt.subplots(figsize=(7, 5))
    root_locus(ax, s.data["eigenvalues"], critical_speed=s.r["stability"]["critical_speed"],
               critical_frequency=s.r["stability"]["critical_frequency"])
    ax.set_title("Root locus, free wheelset (classical linear analysis)")
    s.save(fig, "root_locus", "Eigenvalues of the linearised free wheelset versus speed (hunting mode coloured by speed).")


def limit_cycles(s):
    """2. What the motion does at each speed from several initial offsets (runs of a fixed distance, so that the
    slow low-speed motions get as many cycles as the fast ones), the linear hunting frequency beside it."""
    speeds = LIMIT_CYCLE_SPEEDS[::4] if s.quick else LIMIT_CYCLE_SPEEDS
    offsets = LIMIT_CYCLE_OFFSETS[2:] if s.quick else LIMIT_CYCLE_OFFSETS
    s.r["limit_cycles"] = s.tool("limit cycles", ["limit-cycle", CG, "--speeds", ",".join(f"{v:g}" for v in speeds),
                                                  "--initial-y", ",".join(f"{y:g}" for y in offsets),
                                                  "--out", s.path("limit_cycles"), "--distance", s.distance()])
    s.r["linear_at_table_speeds"] = linear_summary(s, "linear hunting frequencies", speeds)
    with open(s.path("limit_cycles", "limit_cycles.json")) as f:
        cycles = json.load(f)
    fig, ax = plt.subplots(figsize=(8, 5.5))
    motion.return_map(ax, cycles)
    s.save(fig, "return_map", "Return map: each cycle's amplitude against the previous one for every run of the table. "
           "A limit cycle is a point on the diagonal (8 mm: the flange clearance); growth climbs above it; an "
           "irregular motion would scatter.")


def bifurcation(s):
    """2b. The bifurcation diagram: the attractor followed down and up in speed, each run from the previous one's
    state."""
    down, up = ("30,20", "30,35") if s.quick else ("30:0.5:60", "30:40:5")
    s.r["bifurcation"] = s.tool("bifurcation diagram", ["bifurcation", CG, "--down", down, "--up", up, "--initial-y",
                                                        "0.007", "--out", s.path("bifurcation"),
                                                        "--distance", s.distance()])
    fig, axs = plt.subplots(1, 2, figsize=(12, 4.8))
    motion.bifurcation(axs, s.r["bifurcation"], s.data["eigenvalues"], s.r["stability"]["critical_speed"],
                       s.r["geometry"]["flange_clearance_target"])
    s.save(fig, "bifurcation", "Bifurcation diagram: the motion followed from 30 m/s down and up in speed, each run "
           "starting from the previous one's state as y crosses its midline upwards; amplitude (left) and frequency "
           "(right) against the linear analysis.")


def basin(s):
    """2c. Basin map: what the motion does from each initial offset at each speed."""
    speeds, offsets = (BASIN_SPEEDS[::3], BASIN_OFFSETS[::4]) if s.quick else (BASIN_SPEEDS, BASIN_OFFSETS)
    s.r["basin"] = s.tool("basin map", ["limit-cycle", CG, "--speeds", ",".join(f"{v:g}" for v in speeds),
                                        "--initial-y", ",".join(f"{y:g}" for y in offsets), "--out", s.path("basin"),
                                        "--distance", s.distance()])
    fig, ax = plt.subplots(figsize=(8, 4.8))
    motion.basin(ax, s.r["basin"], s.r["stability"]["critical_speed"], s.distance())
    s.save(fig, "basin", "Basin map: the class of the motion after a run of a fixed distance from each initial lateral "
           "offset (at rest otherwise) and speed.")


def cg_load_runs(s):
    """3. cg-load runs at 30 and 35 m/s."""
    runs = {}
    for v in (30, 35):
        folder = s.path(f"run_{v}")
        s.r[f"run_{v}"] = s.tool(f"run at {v} m/s", ["run", CG, "--out", folder, "--set", f"simulation.speed={v}"]
                                 + s.end_time(4.0))
        runs[v], _ = read_csv(os.path.join(folder, "timeseries.csv"))
    s.data["runs"] = runs
    fig, ax = plt.subplots(figsize=(8, 4))
    run_figures.lateral_displacements(ax, runs, {v: s.r[f"run_{v}"]["termination"] for v in runs})
    s.save(fig, "y_vs_time_30_35", "Lateral displacement versus time at 30 and 35 m/s (cg load 72,280 N).")
    fig, axs = plt.subplots(1, 2, figsize=(11, 4.5))
    run_figures.phase(axs, runs[30], 30)
    s.save(fig, "phase_30", "Yaw and lateral velocity versus lateral displacement at 30 m/s.")
    fig, axs = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    run_figures.forces(axs, runs[30])
    s.save(fig, "forces_30", "Normal force of each wheel (tread + flange) and of the flange in two-point contact, and "
           "L/V with the Nadal limit, at 30 m/s.")
    fig = plt.figure(figsize=(7, 6))
    run_figures.normalised_3d(fig.add_subplot(projection="3d"), runs[30])
    s.save(fig, "normalised_3d_30", "Normalised lateral force and yaw moment versus lateral displacement at 30 m/s.")


def wheel_climb_run(s):
    """4. Wheel-climb study at 110 m/s with 292,410 N on each wheel."""
    folder = s.path("run_110")
    s.r["run_110"] = s.tool("wheel-climb run at 110 m/s", ["run", WL, "--out", folder] + s.end_time(2.0))
    d, _ = read_csv(os.path.join(folder, "timeseries.csv"))
    fig, axs = plt.subplots(4, 1, figsize=(10, 10), sharex=True)
    run_figures.run_panels(axs, d, CASE_COLOUR[110],
                           f"110 m/s, 292,410 N per wheel: {TERMINATION[s.r['run_110']['termination']]}")
    s.save(fig, "run_110", "Lateral displacement, normal forces, L/V with the Nadal limit and spin rate at 110 m/s "
           "(wheel loads 292,410 N).")


def paper_runs(s, prefix, what, overrides):
    """The paper's three runs (cg load at 30 and 35 m/s, wheel loads at 110 m/s) with other settings: each run's
    summary in s.r[f"{prefix}_{v}"], its folder returned by speed."""
    folders = {}
    for v, case in ((30, CG), (35, CG), (110, WL)):
        folders[v] = s.path(f"{prefix}_{v}")
        speed = ["--set", f"simulation.speed={v}"] if case == CG else []
        s.r[f"{prefix}_{v}"] = s.tool(f"run at {v} m/s, {what}", ["run", case, "--out", folders[v]] + speed + overrides
                                      + s.end_time(4.0 if case == CG else 2.0))
    return folders


def no_impulse_runs(s):
    """4b. The paper's derailment predictions and the flange strike without impulse (docs/model.md §10): one
    contact per wheel, and the contact crosses the tread -> flange kink with y' and psi' unchanged."""
    folders = paper_runs(s, "no_impulse", "flange strike without impulse", NO_IMPULSE)
    noimp = {v: read_csv(os.path.join(f, "timeseries.csv"))[0] for v, f in folders.items()}
    runs = s.data["runs"]
    fig, axs = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    run_figures.no_impulse(axs, runs, noimp, {v: s.r[f"no_impulse_{v}"]["termination"] for v in runs})
    s.save(fig, "no_impulse_30_35", "Lateral displacement at 30 and 35 m/s with the flange strike as a plastic impact into "
           "two-point contact (solid) and crossing the tread-to-flange kink without impulse (dashed), and the smaller "
           "wheel normal force of the latter; its last point is the force the flange contact would need after the "
           "crossing (negative: the wheel lifts there).")


def strict_runs(s):
    """4c. The unilateral flange strike read strictly (docs/model.md §5.6): any hop of the impact, however small, is a
    wheel lift and the rigid model ends there (contact.hop_tolerance = 0)."""
    paper_runs(s, "strict", "every hop a lift", STRICT)


def elastic_runs(s):
    """4d. The paper's three runs on the elastic normal contact (docs/model.md §5.8): Hertz patches from the
    profiles' gap, vertical and roll free, a wheel may fly and land; nothing is locked or neglected at a strike."""
    folders = paper_runs(s, "elastic", "elastic normal contact", ELASTIC)
    data = {v: read_csv(os.path.join(f, "timeseries.csv"))[0] for v, f in folders.items()}
    fig, axs = plt.subplots(len(data), 2, figsize=(13, 3.2 * len(data)), squeeze=False)
    run_figures.elastic_contact(axs, data, {v: s.r[f"elastic_{v}"]["termination"] for v in data})
    s.save(fig, "elastic_contact", "Elastic normal contact, the paper's three runs: each wheel's height above its rail "
           "(its lowest gap; negative: the Hertz overlap in contact, positive: in flight) and where each wheel's "
           "patches lie on its profile (profile coordinate t from the taping line; the flange at t < -20 mm).")


IRREGULAR_CLASSES = (6, 4)


def irregular_runs(s):
    """4e. The 30 m/s cg-load run on the elastic contact on irregular track (docs/model.md §5.10): FRA class 6 and
    class 4 spectra, seed 1, beside the smooth run of 4d."""
    for c in IRREGULAR_CLASSES:
        s.r[f"irregular_{c}"] = s.tool(f"run at 30 m/s, elastic, FRA class {c} track",
                                       ["run", CG, "--out", s.path(f"irregular_{c}"), "--set", "simulation.speed=30",
                                        "--set", f"irregularity.fra_class={c}"] + ELASTIC + s.end_time(4.0),
                                       exit_codes=(0, 4))


def steady_steering(s):
    """5. Steady-state steering on tangent and curved track (the paper's Figures 10 and 11), and tread + flange
    (two-point) contact: at each yaw the wheelset sits at the flange jump and the applied lateral force is swept;
    points where tread or flange would pull are not steady states (converged = 0) and are left out."""
    yaw_grid = "-0.01:0.01:5" if s.quick else "-0.01:0.01:21"
    grid = ["--y-grid", "-0.012:0.012:7" if s.quick else "-0.012:0.012:13", "--yaw-grid", yaw_grid, "--radii", "0,500"]
    s.r["steady"] = s.tool("steady-state steering", ["steady", CG, "--out", s.path("steady.csv")] + grid)
    st, _ = read_csv(s.path("steady.csv"))
    two_point = {}
    for wheel in ("left", "right"):
        f = s.path(f"steady_two_point_{wheel}.csv")
        s.r[f"steady_two_point_{wheel}"] = s.tool(
            f"steady-state steering, tread + flange ({wheel})",
            ["steady", CG, "--two-point", wheel, "--lateral-force-grid",
             "-90000:90000:7" if s.quick else "-90000:90000:19", "--yaw-grid", yaw_grid, "--radii", "0,500", "--out", f])
        two_point[wheel], _ = read_csv(f)
    fig, axs = plt.subplots(1, 2, figsize=(15, 5.5), sharey=True)
    steering.steady_steering(axs, st, two_point)
    s.save(fig, "steady_steering", "Normalised yaw moment versus normalised lateral force, yaw -10..10 mrad, for each "
           "lateral displacement (dashed: flange contact), tangent track and a 500 m curve; open triangles: tread + "
           "flange (two-point) contact at the flange jump (▲ left, ▼ right wheel), one dotted line per yaw with the "
           "applied lateral force swept over the range where tread and flange both press.")


STEPS = (contact_geometry, linear_stability, limit_cycles, bifurcation, basin, cg_load_runs, wheel_climb_run,
         no_impulse_runs, strict_runs, elastic_runs, irregular_runs, steady_steering, climb.run)


def versions(exe):
    """{component: version} of the tool and the Debian packages it and the figures are built with."""
    v = {"wheelset": subprocess.run([exe, "--version"], capture_output=True, text=True).stdout.strip()}
    for pkg in VERSIONS_OF:
        p = subprocess.run(["dpkg-query", "-W", "-f=${Version}", pkg], capture_output=True, text=True)
        v[pkg] = p.stdout.strip() or "?"
    return v


def write_report(s):
    md = report.markdown_text(s.r, s.figures, s.times, versions(s.exe), s.quick)
    report.write(s.out, md, s.r)


def parse_args(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m wheelset_py.study", description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "haque1996"), help="output folder")
    ap.add_argument("--quick", action="store_true", help="shortened runs (for the test of the artefacts)")
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "release", "apps", "wheelset", "wheelset"),
                    help="the wheelset tool")
    return ap.parse_args(argv)


def main(argv=None):
    a = parse_args(argv)
    s = Study(a.exe, a.out, a.quick)
    t_start = time.monotonic()
    for step in STEPS:
        step(s)
    s.r["total_time"] = time.monotonic() - t_start
    write_report(s)
    s.progress(f"done in {s.r['total_time']:.1f} s\n")


if __name__ == "__main__":
    main()

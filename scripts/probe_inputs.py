#!/usr/bin/python3
"""Malformed inputs, tried as a new user would (issue 16): each class is one command of the tool with a bad file,
flag or value; each must end with its documented exit code and a message that names the cause, within a time
limit, without a crash, an internal error or a partial result left looking complete. A test (ctest
malformed_inputs, also under the sanitizers); `--table` prints the markdown table of docs/hardening.md.

Usage: probe_inputs.py --exe PATH [--table] [--jobs N]"""
import argparse
import concurrent.futures
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CG = os.path.join(ROOT, "cases", "haque1996", "cg_load.toml")
WHEEL = os.path.join(ROOT, "data", "profiles", "wheel_AAR_1in20_reconstruction.txt")

# (class, arguments, exit code, a part of the message); {tmp} is a scratch folder with the files of FILES,
# {out} a fresh output folder that must hold no result set afterwards unless the exit code is 0.
RUN = ["run", CG, "--out", "{out}"]
PROBES = [
    # case-file values and overrides
    ("unknown key", RUN + ["--set", "simulation.speedy=3"], 2, "unknown key 'simulation.speedy'"),
    ("unknown section", RUN + ["--set", "wheelsets.mass=3"], 2, "unknown"),
    ("wrong type", RUN + ["--set", "wheelset.mass=\"heavy\""], 2, "must be a number in kg"),
    ("negative mass", RUN + ["--set", "wheelset.mass=-5.0"], 2, "must be in [1, 100000]"),
    ("mass 1e9 kg", RUN + ["--set", "wheelset.mass=1e9"], 2, "must be in [1, 100000]"),
    ("speed 1e-9 m/s (a hang before)", RUN + ["--set", "simulation.speed=1e-9"], 2, "must be in [0.01, 200]"),
    ("speed 1e6 m/s", RUN + ["--set", "simulation.speed=1e6"], 2, "must be in [0.01, 200]"),
    ("speed 1e400", RUN + ["--set", "simulation.speed=1e400"], 2, "beyond the range of a double"),
    ("speed nan", RUN + ["--set", "simulation.speed=nan"], 2, "simulation.speed"),
    ("speed inf", RUN + ["--set", "simulation.speed=inf"], 2, "simulation.speed"),
    ("end time 1e9 s (a hang before)", RUN + ["--set", "simulation.end_time=1e9"], 2, "more than max_samples"),
    ("output interval 1e-12 s (bad_alloc before)", RUN + ["--set", "simulation.output_interval=1e-12"], 2,
     "more than max_samples"),
    ("max_samples 0", RUN + ["--set", "simulation.max_samples=0"], 2, "must be between 1 and 100000000"),
    ("negative end time", RUN + ["--set", "simulation.end_time=-1.0"], 2, "simulation.end_time"),
    ("unknown method", RUN + ["--set", "simulation.method=\"euler\""], 2, "rkf45"),
    ("rtol 0", RUN + ["--set", "simulation.rtol=0.0"], 2, "simulation.rtol"),
    ("r0 1 um", RUN + ["--set", "geometry.r0=1e-6"], 2, "must be in [0.1, 1]"),
    ("flange clearance 1 m", RUN + ["--set", "geometry.flange_clearance=1.0"], 2, "must be in [0.0001, 0.03]"),
    ("flange clearance 1 nm", RUN + ["--set", "geometry.flange_clearance=1e-9"], 2, "must be in [0.0001, 0.03]"),
    ("mu 1e6", RUN + ["--set", "contact.mu_tread=1e6"], 2, "must be in [0, 2]"),
    ("normal tolerance 1e10 (a wheel lift before)", RUN + ["--set", "contact.normal_tolerance=1e10"], 2,
     "must be in [1e-15, 0.001]"),
    ("max_iterations 9999999999 (wrapped before)", RUN + ["--set", "contact.max_iterations=9999999999"], 2,
     "must be between 1 and 10000"),
    ("max_iterations 1e20", RUN + ["--set", "contact.max_iterations=99999999999999999999"], 2, "must be an integer"),
    ("Poisson's ratio 0.7", RUN + ["--set", "contact.poisson_ratio=0.7"], 2, "contact.poisson_ratio"),
    ("unknown creep law", RUN + ["--set", "contact.law=\"magic\""], 2, "mvj"),
    ("unknown normal model", RUN + ["--set", "contact.normal=\"soft\""], 2, "elastic"),
    ("restitution 2", RUN + ["--set", "contact.restitution=2.0"], 2, "contact.restitution"),
    ("rail stiffness 1e15 N/m", RUN + ["--set", "rails.flexible=true", "--set", "rails.stiffness=1e15",
                                       "--set", "rails.mass=100.0", "--set", "rails.damping=1e5"], 2,
     "must be in [10000, 100000000000]"),
    ("newline smuggling a second key", RUN + ["--set", "simulation.speed=30\nsimulation.end_time=9"], 2,
     "must be on one line"),
    ("control character in a value (found by fuzzing)", RUN + ["--set", "case.title=a\x01b"], 2,
     "neither a TOML value nor a bare word"),
    ("--set without =", RUN + ["--set", "novalue"], 2, "expected key=value"),
    ("--set into a number", RUN + ["--set", "simulation.speed.x=1"], 2, "is not a table"),
    ("FRA class 9", RUN + ["--set", "irregularity.fra_class=9"], 2, "irregularity.fra_class"),
    ("initial y beyond the flange", RUN + ["--set", "initial.y=0.05"], 2, "beyond"),
    ("--out empty (wrote into the current folder before)", ["run", CG, "--out", ""], 2, "--out must name"),
    ("case file missing", ["run", "{tmp}/nothing.toml", "--out", "{out}"], 2, "nothing.toml"),
    ("case file not TOML", ["run", "{tmp}/broken.toml", "--out", "{out}"], 2, "broken.toml:1:"),
    ("case file binary", ["run", "{tmp}/binary.toml", "--out", "{out}"], 2, "binary.toml"),
    ("case file empty", ["run", "{tmp}/empty.toml", "--out", "{out}"], 2, "needs a [geometry] section"),
    # profiles and tables
    ("a directory as a profile", RUN + ["--set", "geometry.wheel=\"{tmp}\""], 2, "is a directory, not a file"),
    ("a profile of 3 points", RUN + ["--set", "geometry.wheel=\"{tmp}/three_points.txt\""], 2, "at least 10 points"),
    ("a profile with text in a row", RUN + ["--set", "geometry.wheel=\"{tmp}/text_row.txt\""], 2, "text_row.txt:"),
    ("a rail file given as the wheel", RUN + ["--set", "geometry.wheel=\"" +
                                              os.path.join(ROOT, "data", "profiles", "rail_AREMA_136RE_reconstruction.txt") + "\""],
     2, "the file is a rail profile, given as a wheel"),
    ("a cone with a bad taper", ["geometry", "--wheel", "cone:abc", "--rail", "136re", "--out", "{out}"], 2,
     "the taper after 'cone:' must be a number"),
    ("unknown built-in rail", ["geometry", "--wheel", "aar-1in20", "--rail", "137re", "--out", "{out}"], 2, "137re"),
    ("a contact table of 2 rows", ["run", "{tmp}/two_rows.toml", "--out", "{out}"], 2,
     "two_rows.csv: the contact table covers y from"),
    ("a contact table with z = 1e300", ["run", "{tmp}/huge_z.toml", "--out", "{out}"], 2,
     "beyond a wheelset on its rails"),
    ("geometry step 1e-9 m (a hang before)", ["geometry", "--wheel", "aar-1in20", "--rail", "136re", "--step", "1e-9",
                                            "--out", "{out}"], 2, "--step must be in [1e-06, 0.001] m"),
    ("geometry --step beside a case that sets it", ["geometry", "--case", CG, "--set", "geometry.step=1e-4", "--step",
                                                    "2e-4", "--out", "{out}"], 2, "the case file sets geometry.step"),
    ("geometry --gauge beside a case", ["geometry", "--case", CG, "--gauge", "1.44", "--out", "{out}"], 2,
     "--set geometry.gauge=VALUE"),
    ("an irregularity file with stations going back", RUN + ["--set", "irregularity.file=\"{tmp}/back.csv\""], 2,
     "back.csv:"),
    ("an irregularity file without its columns", RUN + ["--set", "irregularity.file=\"{tmp}/nocols.csv\""], 2,
     "nocols.csv"),
    # command-line flags and lists
    ("unknown command", ["simulate", CG], 2, "unknown command 'simulate'"),
    ("unknown flag", ["run", CG, "--out", "{out}", "--fast"], 2, "--fast"),
    ("--speeds with N 1e10 (a crash before)", ["stability", CG, "--speeds", "1:40:1e10"], 2, "N must be at most 1000000"),
    ("--speeds ,,", ["stability", CG, "--speeds", ",,"], 2, "--speeds"),
    ("--speeds 1:40", ["stability", CG, "--speeds", "1:40"], 2, "expected FROM:TO:N"),
    ("--speeds with N 2.5", ["stability", CG, "--speeds", "1:40:2.5"], 2, "N must be a positive integer"),
    ("--speeds negative", ["stability", CG, "--speeds", "-5,10"], 2, "must be > 0"),
    ("--speeds decreasing", ["stability", CG, "--speeds", "30,10"], 2, "must increase (10 m/s after 30 m/s)"),
    ("limit-cycle: a million runs (a hang before)", ["limit-cycle", CG, "--speeds", "1:40:1000000",
                                                      "--initial-y", "0.001"], 2, "more than 10000"),
    ("limit-cycle at 1e-9 m/s", ["limit-cycle", CG, "--speeds", "1e-9", "--initial-y", "0.001"], 2,
     "must be in [0.01, 200]"),
    ("steady grid with N 1e10 (an empty CSV before)", ["steady", CG, "--y-grid", "0:0.001:1e10", "--out", "{out}/s.csv"],
     2, "N must be at most 1000000"),
    ("steady grid of 1e6 points (a hang before)", ["steady", CG, "--y-grid", "0:0.001:1000000", "--out", "{out}/s.csv"],
     2, "more than 100000"),
    ("steady y = 1 m beyond the table (\"converged\" before)", ["steady", CG, "--y", "1.0"], 2,
     "beyond the contact geometry"),
    ("creep --points 1e9 (bad_alloc before)", ["creep", "--load", "1", "--a", "0.01", "--b", "0.01", "--sweep", "xi",
                                               "--from", "0", "--to", "1", "--points", "1000000000", "--out", "{out}/c.csv"],
     2, "--points must be between 2 and 1000000"),
    ("creep xi 1e150 (0 N before)", ["creep", "--load", "72000", "--a", "0.0065", "--b", "0.0045", "--xi", "1e150"], 2,
     "must be within +-1"),
    ("creep xi 1e300 on FASTSIM (NaN before)", ["creep", "--law", "fastsim", "--load", "72000", "--a", "0.0065",
                                                 "--b", "0.0045", "--xi", "1e300"], 2, "must be within +-1"),
    ("creep spin 1e6 1/m", ["creep", "--load", "72000", "--a", "0.0065", "--b", "0.0045", "--spin", "1e6"], 2,
     "must be within +-1000"),
    ("creep without --a", ["creep", "--load", "72000", "--b", "0.0045"], 2, "--a"),
    ("hertz --load 1e300", ["hertz", "--load", "1e300", "--A", "1", "--B", "1"], 2, "at most 1e7 N"),
    ("hertz --A without --B", ["hertz", "--load", "1", "--A", "1"], 2, "give both --A and --B"),
    ("hertz conformal contact", ["hertz", "--load", "1", "--A", "-1", "--B", "0.5"], 2, "not Hertzian"),
    ("hertz --E and --G", ["hertz", "--load", "1", "--A", "1", "--B", "1", "--E", "2e11", "--G", "8e10"], 2,
     "either --G or --E"),
    ("sweep --out empty", ["sweep", CG, "--out", "", "--vary", "simulation.speed=10,20"], 2, "--out must name"),
    ("sweep of an unknown key", ["sweep", CG, "--out", "{out}", "--vary", "simulation.sped=10,20"], 2, "sped"),
    ("sweep shard 3/2", ["sweep", CG, "--out", "{out}", "--vary", "simulation.speed=10,20", "--shard", "3/2"], 2,
     "--shard"),
    # where the output cannot go
    ("--out inside a file", ["run", CG, "--out", "{tmp}/broken.toml/x", "--set", "simulation.end_time=0.1"], 3,
     "broken.toml"),
    ("plot with a quote in --out (a shell injection before)", ["run", CG, "--out", "{out}/x'; touch {tmp}/PWNED; echo '",
                                                               "--plot", "--set", "simulation.end_time=0.05"], 0, None),
]

FILES = {
    "broken.toml": "[wheelset\nmass = 1\n",
    "binary.toml": "\x00\x01\x02\xff\xfe garbage",
    "empty.toml": "",
    "three_points.txt": "#@ kind = wheel\n#@ units = mm\n0 0\n1 0.1\n2 0.2\n",
    "text_row.txt": "#@ kind = wheel\n#@ units = mm\n" + "".join(f"{i} {0.01 * i * i}\n" for i in range(20)) + "abc def\n",
    "back.csv": "s [m],left_lateral [mm],right_lateral [mm],left_vertical [mm],right_vertical [mm]\n0,0,0,0,0\n1,0,0,0,0\n"
                "0.5,0,0,0,0\n2,0,0,0,0\n",
    "nocols.csv": "s [m],lateral [mm]\n0,0\n1,0\n",
}


def prepare(tmp):
    for name, text in FILES.items():
        with open(os.path.join(tmp, name), "w", encoding="latin-1") as f:
            f.write(text)
    # a contact table of two rows: the tool's own table cut short
    exe = os.environ["PROBE_EXE"]
    subprocess.run([exe, "geometry", "--case", CG, "--out", os.path.join(tmp, "geo")], check=True, capture_output=True)
    with open(os.path.join(tmp, "geo", "contact_table.csv")) as f:
        lines = f.read().splitlines()
    head = [l for l in lines if l.startswith("#")]
    body = [l for l in lines if not l.startswith("#")]
    with open(os.path.join(tmp, "two_rows.csv"), "w") as f:
        f.write("\n".join(head + body[:3]) + "\n")
    z = body[0].split(",").index("z [m]")
    huge = [",".join(c if k != z else "1e300" for k, c in enumerate(r.split(","))) for r in body[1:]]
    with open(os.path.join(tmp, "huge_z.csv"), "w") as f:
        f.write("\n".join(head + body[:1] + huge) + "\n")
    # case files on those tables: the paper's case with [geometry] replaced
    with open(CG) as f:
        case = f.read()
    start = case.index("[geometry]")
    end = case.index("\n[", start + 1)
    for name in ("two_rows", "huge_z"):
        with open(os.path.join(tmp, name + ".toml"), "w") as f:
            f.write(case[:start] + f'[geometry]\ntable = "{name}.csv"\n' + case[end:])


def probe(exe, tmp, k, item):
    name, args, code, text = item
    out = os.path.join(tmp, f"out{k}")
    argv = [exe] + [a.replace("{tmp}", tmp).replace("{out}", out) for a in args]
    try:
        p = subprocess.run(argv, capture_output=True, text=True, timeout=120, errors="replace")
        got, err = p.returncode, p.stderr.strip()
    except subprocess.TimeoutExpired:
        got, err = "timeout", ""
    problems = []
    if got != code:
        problems.append(f"exit {got}, expected {code}")
    if text is not None and text not in err:
        problems.append(f"message lacks '{text}'")
    if "internal error" in err or (isinstance(got, int) and got < 0):
        problems.append("crash or internal error")
    if code != 0 and os.path.isdir(out) and any(f in os.listdir(out) for f in ("summary.json", "timeseries.csv")):
        problems.append("a result left behind")
    if os.path.exists(os.path.join(tmp, "PWNED")):
        problems.append("the shell ran an injected command")
    first = err.splitlines()[0] if err else ""
    return name, got, first, problems


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", required=True)
    ap.add_argument("--table", action="store_true", help="print the markdown table")
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args(argv)
    os.environ["PROBE_EXE"] = a.exe
    tmp = tempfile.mkdtemp(prefix="wheelset_probe_")
    try:
        prepare(tmp)
        with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
            results = list(pool.map(lambda ki: probe(a.exe, tmp, *ki), enumerate(PROBES)))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    failed = [r for r in results if r[3]]
    if a.table:
        print("| # | malformed input | exit | message (first line) |\n|---|---|---|---|")
        for k, (name, got, first, _) in enumerate(results, 1):
            msg = first.replace("|", "\\|").replace(tmp, "TMP").replace(ROOT, "ROOT")
            msg = "".join(ch if ch >= " " else f"\\x{ord(ch):02x}" for ch in msg)  # (a control character shown)
            print(f"| {k} | {name} | {got} | {msg[:160]} |")
    for name, got, first, problems in failed:
        print(f"probe_inputs: {name}: {'; '.join(problems)} ({first})", file=sys.stderr)
    print(f"probe_inputs: {len(results)} malformed-input classes, {len(failed)} with problems", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

"""The Python module against the command-line tool on the same case (the same C++ code: the numbers must be equal),
its errors, its threads, and the examples (docs/python.md). Run by ctest (python_module) with the module's build
folder on PYTHONPATH and WHEELSET_EXE set to the tool."""

import json
import os
import subprocess
import sys
import threading

import numpy as np
import pytest

import wheelset as ws

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CG = os.path.join(ROOT, "cases", "haque1996", "cg_load.toml")
EXE = os.environ.get("WHEELSET_EXE", os.path.join(ROOT, "build", "release", "apps", "wheelset", "wheelset"))


def cli(*args, check=True):
    p = subprocess.run([EXE, *args], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"{args}: exit {p.returncode}: {p.stderr}")
    return p


def without_timing(summary):
    # wall time of the integration: the only field that differs between two identical runs
    return {k: v for k, v in summary.items() if k != "wall_time"}


@pytest.mark.parametrize("contact", ["rigid", "elastic"])
def test_a_run_equals_the_tool_s_run(tmp_path, contact):
    overrides = {"simulation.speed": 30.0, "simulation.end_time": 0.8, "contact.normal": contact}
    r = ws.run(CG, overrides)
    sets = sum((["--set", f"{k}={ws.toml_value(v)}"] for k, v in overrides.items()), [])
    cli("run", CG, "--out", str(tmp_path), "--npy", *sets)
    with open(tmp_path / "summary.json") as f:
        summary = json.load(f)
    assert without_timing(r.summary) == without_timing(summary)
    series = np.load(tmp_path / "timeseries.npy")
    assert r.series.dtype == series.dtype
    assert r.series.tobytes() == series.tobytes()  # bit for bit
    assert r.series.shape[0] == 401  # 0.8 s at the 2 ms output interval, both ends
    crit = ws._criteria_columns((tmp_path / "criteria.csv").read_text())
    assert set(crit) == set(r.criteria)
    for k in crit:
        np.testing.assert_array_equal(crit[k], r.criteria[k])


def test_the_time_series_as_a_data_frame():
    pandas = pytest.importorskip("pandas")
    r = ws.run(CG, {"simulation.end_time": 0.1})
    df = r.frame()
    assert isinstance(df, pandas.DataFrame)
    assert list(df.columns) == list(r.series.dtype.names)
    np.testing.assert_array_equal(df["y [m]"].to_numpy(), r.series["y [m]"])


def test_a_case_loaded_once_runs_many_times_with_the_same_result():
    c = ws.load_case(CG, {"simulation.end_time": 0.3})
    assert c.end_time == 0.3 and c.contact_model == "rigid" and c.speed > 0
    a, b = ws.run(c), ws.run(c)
    assert a.series.tobytes() == b.series.tobytes()


def test_stability_equals_the_tool_s():
    s = ws.stability(CG, np.linspace(0.5, 5, 11))
    j = json.loads(cli("stability", CG, "--speeds", "0.5:5:11", "--json").stdout)
    assert {k: v for k, v in s.items() if k != "modes"} == j
    assert 1 < s["critical_speed"] < 3  # the free wheelset hunts above 1.63 m/s (docs/model.md)
    hunting = s["modes"]["hunting"] == 1
    assert np.count_nonzero(hunting) == 11  # one hunting mode per speed


def test_steady_state_equals_the_tool_s():
    s = ws.steady(CG, y=0.004, yaw=0.002)
    j = json.loads(cli("steady", CG, "--y", "0.004", "--yaw", "0.002", "--json").stdout)
    assert s == j
    two = ws.steady(CG, two_point="left", lateral_force=40000)
    j = json.loads(cli("steady", CG, "--two-point", "left", "--lateral-force", "40000", "--json").stdout)
    assert two == j


def test_a_limit_cycle_equals_the_tool_s(tmp_path):
    r = ws.limit_cycle(CG, 30.0, 0.005, distance=60)
    cli("limit-cycle", CG, "--speeds", "30", "--initial-y", "0.005", "--distance", "60", "--out", str(tmp_path))
    with open(tmp_path / "limit_cycles.json") as f:
        assert r == json.load(f)[0]


def test_creep_and_hertz_equal_the_tool_s():
    contact = dict(load=72000.0, a=0.0065, b=0.0045, mu=0.375)
    for law in ws.creep_laws():
        f = ws.creep(law, 0.001, -0.0005, 0.2, **contact)
        j = json.loads(cli("creep", "--law", law, "--load", "72000", "--a", "0.0065", "--b", "0.0045", "--mu", "0.375",
                           "--xi", "0.001", "--eta", "-0.0005", "--spin", "0.2", "--json").stdout)
        assert (f["Fx"], f["Fy"], f["Mz"]) == (j["Fx"], j["Fy"], j["Mz"]), law
    many = ws.creep("mvj", np.linspace(-0.01, 0.01, 21), 0.0, 0.0, **contact)
    assert many["Fx"].shape == (21,)
    np.testing.assert_allclose(many["Fx"], -many["Fx"][::-1], atol=1e-9)  # odd in xi
    assert abs(many["Fx"][-1]) <= 0.375 * 72000  # saturates at mu N
    h = ws.hertz(72000.0, *ws.curvatures(0.42, float("inf"), 0.3))
    j = json.loads(cli("hertz", "--load", "72000", "--wheel-radius", "0.42", "--wheel-transverse-radius", "inf",
                       "--rail-transverse-radius", "0.3", "--json").stdout)
    assert h == pytest.approx(j, rel=0, abs=0)


def test_the_contact_table_is_the_tool_s(tmp_path):
    cli("geometry", "--case", CG, "--out", str(tmp_path))
    rows = [l for l in (tmp_path / "contact_table.csv").read_text().splitlines() if not l.startswith("#")]
    header = rows[0].split(",")
    table = np.array([[float(x) if x else np.nan for x in r.split(",")] for r in rows[1:]])
    col = {h.split(" [")[0]: table[:, k] for k, h in enumerate(header)}
    nodes = col["y"][np.abs(col["y"]) < 0.006][::7]  # on the tread: one branch per y
    t = ws.contact_table(CG, nodes)
    pick = np.isin(col["y"], nodes)
    np.testing.assert_allclose(t["z"], col["z"][pick], rtol=0, atol=1e-12)
    np.testing.assert_allclose(t["r_left"], col["r_L"][pick], rtol=0, atol=1e-12)
    # symmetric profiles: z even, phi odd in y
    s = ws.contact_table(CG, [-0.004, 0.004])
    assert s["z"][0] == pytest.approx(s["z"][1], abs=1e-12)
    assert s["phi"][0] == pytest.approx(-s["phi"][1], abs=1e-12)


def test_errors_are_the_tool_s_messages_as_exceptions(tmp_path):
    p = cli("run", CG, "--out", str(tmp_path), "--set", "simulation.speedy=3", check=False)
    assert p.returncode == 2
    with pytest.raises(ws.InputError) as e:
        ws.load_case(CG, {"simulation.speedy": 3})
    assert str(e.value) in p.stderr
    assert isinstance(e.value, ValueError)
    with pytest.raises(ws.IoError):
        ws.load_case(tmp_path / "missing.toml")
    with pytest.raises(ws.InputError, match="speed"):
        ws.load_case(CG, {"simulation.speed": -1.0})
    with pytest.raises(ws.InputError, match="overrides apply when a case is loaded"):
        ws.run(ws.load_case(CG), {"simulation.speed": 3.0})
    with pytest.raises(TypeError):
        ws.load_case(CG, {"simulation.speed": object()})
    with pytest.raises(ws.InputError, match="two_point"):
        ws.steady(CG, two_point="middle")


def test_a_value_with_a_newline_cannot_smuggle_a_second_key():
    c = ws.load_case(CG, {"case.title": "x\nsimulation.speed = 1"})  # written as one escaped TOML string
    assert c.title == "x\nsimulation.speed = 1" and c.speed != 1.0


def test_runs_release_the_interpreter():
    # While one thread is inside the C++ run (10 s of simulated motion, some 0.1 s), the other keeps executing
    # Python. With the GIL held it runs only until the worker enters the call: measured 1,500-2,000 loop iterations
    # without the release, 650,000 with it over a 3 s run.
    c = ws.load_case(CG, {"simulation.end_time": 10.0})
    inside, returned = threading.Event(), threading.Event()

    def work():
        inside.set()
        ws._core.run(c._native)
        returned.set()

    t = threading.Thread(target=work)
    interval = sys.getswitchinterval()
    sys.setswitchinterval(1e-6)  # the hand-off to the worker before its call takes microseconds, not 5 ms
    try:
        t.start()
        inside.wait()
        n = 0
        while not returned.is_set():
            n += 1
        t.join()
    finally:
        sys.setswitchinterval(interval)
    assert n > 100000, f"the main thread ran {n} loop iterations during the run"


EXAMPLES = os.path.join(ROOT, "examples", "python")


def test_the_notebook_example_draws_the_study_s_two_figures(tmp_path):
    env = dict(os.environ, EXAMPLE_END_TIME="0.5",
               PYTHONPATH=os.pathsep.join([os.path.dirname(os.path.dirname(ws.__file__)), os.path.join(ROOT, "scripts")]))
    p = subprocess.run([sys.executable, os.path.join(EXAMPLES, "study_figures.py"), str(tmp_path)], env=env,
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert "critical speed 1.632 m/s" in p.stdout
    for png in ("root_locus.png", "y_vs_time_30_35.png"):
        assert (tmp_path / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_dask_sweep_on_a_local_cluster_equals_the_points_run_here():
    pytest.importorskip("distributed")
    sys.path.insert(0, EXAMPLES)
    import dask_sweep

    pts = dask_sweep.points(speeds=(25.0, 35.0), lateral_forces=(0.0, 20000.0), end_time=0.4)
    pts.append({"simulation.speed": -1.0})  # a failed point is that point's row
    rows = dask_sweep.sweep(dask_sweep.CASE, pts, workers=2)
    assert rows == [dask_sweep.run_point(dask_sweep.CASE, p) for p in pts]
    assert rows[-1]["termination"] == "error" and "must be in [0.01, 200]" in rows[-1]["error"]
    assert [r["termination"] for r in rows[:-1]] == ["end_time"] * 4
